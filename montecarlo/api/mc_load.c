/*
 * mc_load.c - the one input path of every command and of the public API
 * that runs, checks or predicts a scene (mc_load.h), and the data folder.
 */
#define _XOPEN_SOURCE 700 /* realpath */
#include "mc_load.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "mc_check.h"
#include "mc_gnss_sweep.h"
#include "mc_limits.h"
#include "mc_odo_truth.h"
#include "traj_geo.h"

/* Fixed at configuration (montecarlo/meson.build); these defaults only for other builds. */
#ifndef STRAPSIM_DATA_DIR
#define STRAPSIM_DATA_DIR "/usr/local/share/strapsim"
#endif
#ifndef STRAPSIM_SOURCE_ROOT
#define STRAPSIM_SOURCE_ROOT "."
#endif
#ifndef STRAPSIM_BUILD_EXE_DIR
#define STRAPSIM_BUILD_EXE_DIR ""
#endif

/* mc_scene.gravity_on holds a traj_gravity. */
_Static_assert(MC_GRAVITY_WGS84 == TRAJ_GRAVITY_WGS84, "gravity: wgs84 is one value");
_Static_assert(TRAJ_GRAVITY_ON == 1 && TRAJ_GRAVITY_OFF == 0, "gravity: on | off are 1 | 0");

/* The sample of t nearest to scene->outage_s (0 when it is before the first), where the stop
 * starts. */
static size_t outage_sample(const mc_scene *scene, const traj *t)
{
    return (size_t)llround(fmax((scene->outage_s - t->t_s[0]) / t->dt_s, 0.0));
}

/*
 * A drive before the outage (scene outage_s, mc_scene.h): *tr replaced by its samples from
 * the one nearest to outage_s on, its time since then; refused, at the key's place, when
 * outage_s lies before the first sample or leaves fewer than 2 samples after it. Mode
 * ekf_gnss navigates the drive too (its filter is GNSS-aided up to outage_s): *tr is kept
 * whole, and its receiver's rate is judged against the trajectory's (at the rate's place).
 */
static ins_status cut_at_outage(const char *scene_path, const mc_scene *scene, traj **tr,
                                ins_err *err)
{
    const traj *t = *tr;
    if (!(scene->outage_s > 0.0)) {
        return INS_OK;
    }
    const double t0 = t->t_s[0], t_end = t->t_s[t->n - 1];
    const double k = (scene->outage_s - t0) / t->dt_s;
    if (!(k >= -0.5 && k + 0.5 < (double)(t->n - 1))) {
        ins_err_set(err,
                    "%s: outage_s %g s is outside the trajectory %s (t = %g to %g s; expected "
                    "a time with at least 2 samples from it to the end)\n  (scene %s)",
                    scene->outage_at, scene->outage_s, scene->trajectory_path, t0, t_end,
                    scene_path);
        return INS_ERR_INPUT;
    }
    if (scene->nav_mode == MC_NAV_EKF_GNSS) {
        size_t stride = 0, lat = 0;
        ins_err why;
        if (ins_gnss_timing(&scene->gnss.model, t->dt_s, &stride, &lat, &why) != INS_OK) {
            ins_err_set(err, "%s: %s (trajectory %s)\n  (scene %s)", scene->gnss.rate_at, why.msg,
                        scene->trajectory_path, scene_path);
            return INS_ERR_INPUT;
        }
        if (mc_gnss_sweep_check(scene, t, &why) != INS_OK) {
            ins_err_set(err, "%s\n  (scene %s)", why.msg, scene_path);
            return INS_ERR_INPUT;
        }
        return INS_OK;
    }
    const size_t k0 = outage_sample(scene, t);
    if (k0 == 0) {
        return INS_OK;
    }
    traj *cut = traj_from_sample(t, k0);
    if (cut == NULL) {
        ins_err_set(err, "%s: the trajectory after outage_s: out of memory", scene_path);
        return INS_ERR_NOMEM;
    }
    traj_free(*tr);
    *tr = cut;
    return INS_OK;
}

/* The scene's trajectory, read and with its gravity. */
static ins_status load_trajectory(const char *scene_path, const mc_scene *scene, traj **tr,
                                  ins_err *err)
{
    ins_err e;
    double rows = 0.0, size_bytes = 0.0;
    ins_status st = traj_csv_estimate_rows(scene->trajectory_path, &rows, &size_bytes, &e);
    if (st == INS_OK) {
        st = mc_limits_check_rows(scene->trajectory_path, rows, size_bytes, &e);
    }
    if (st == INS_OK) {
        st = traj_read_csv(scene->trajectory_path, tr, &e);
    }
    if (st != INS_OK) {
        ins_err_set(err, "%s\n  (trajectory of scene %s)", e.msg, scene_path);
        return st == INS_ERR_NOMEM ? INS_ERR_NOMEM : INS_ERR_INPUT;
    }
    const double fs = 1.0 / (*tr)->dt_s;
    if (!(fs >= MC_MIN_SAMPLE_RATE_HZ && fs <= MC_MAX_SAMPLE_RATE_HZ)) {
        /* the words of mc_limits_check, which judges it again before a run */
        ins_err_set(err,
                    "%s: sample rate %.6g Hz (time step %.6g s) is out of range (expected an "
                    "IMU rate from %g Hz to %g kHz%s)\n  (trajectory of scene %s)",
                    scene->trajectory_path, fs, (*tr)->dt_s, MC_MIN_SAMPLE_RATE_HZ,
                    MC_MAX_SAMPLE_RATE_HZ / 1e3,
                    fs < MC_MIN_SAMPLE_RATE_HZ && fs * 1e3 >= MC_MIN_SAMPLE_RATE_HZ
                        ? "; t_s is in seconds: time stamps in milliseconds?"
                        : "",
                    scene_path);
        traj_free(*tr);
        *tr = NULL;
        return INS_ERR_INPUT;
    }
    st = cut_at_outage(scene_path, scene, tr, err);
    if (st != INS_OK) {
        traj_free(*tr);
        *tr = NULL;
        return st;
    }
    st = traj_apply_gravity(*tr, (traj_gravity)scene->gravity_on, &e);
    if (st != INS_OK) {
        traj_free(*tr);
        *tr = NULL;
        ins_err_set(err, "%s: %s", scene->path, e.msg);
        return st;
    }
    /* the ABS cycle read at the samples: ten at least per cycle (ins_odo_axle_slip) */
    const double abs_hz_max = 0.1 / (*tr)->dt_s;
    const mc_mode *mode = mc_mode_of(scene->nav_mode);
    if ((mode->needs & MC_NEEDS_ODO) && scene->odo.abs_threshold > 0.0 &&
        scene->odo.abs_cycle_hz > abs_hz_max) {
        traj_free(*tr);
        *tr = NULL;
        ins_err_set(err,
                    "%s: odometry.abs_cycle_hz %g is above a tenth of the trajectory's sample "
                    "rate %g Hz (expected at most %g Hz: ten samples per ABS cycle)",
                    scene_path, scene->odo.abs_cycle_hz, 10.0 * abs_hz_max, abs_hz_max);
        return INS_ERR_INPUT;
    }
    /* an aided mode's truth: the odometry columns, consistent with the scene's vehicle */
    st = mc_odo_columns_check(mode, &scene->odo, *tr, &e);
    if (st != INS_OK) {
        traj_free(*tr);
        *tr = NULL;
        ins_err_set(err, "%s\n  (trajectory of scene %s)", e.msg, scene_path);
    }
    return st;
}

/*
 * The trajectory's IMU columns against its positions (mc_load.h): the
 * largest position error of the noise-free mechanism over nav. A mechanism
 * that refuses (the Euler singularity) is left to the run, which reports it
 * in its own words.
 */
static ins_status check_consistent(const char *scene_path, const mc_scene *scene,
                                   const traj_nav_input *nav, ins_err *err)
{
    mc_check_errors ce;
    ins_status st = mc_check_noise_free(scene, nav, 1, nav->tr->n, &ce, err);
    if (st == INS_OK && ce.ok && !(ce.pos_max_m <= MC_LOAD_TRAJ_CONSISTENT_M)) {
        ins_err_set(err,
                    "%s: the IMU columns contradict the positions: integrated without noise "
                    "they drift %.4g m from them (largest at t = %.6g s; expected at most %g m: "
                    "gyro_*/acc_* must be the body rates and specific force of the motion in "
                    "p_*, v_*, roll/pitch/yaw; see strapsim check)\n  (trajectory of scene %s)",
                    scene->trajectory_path, ce.pos_max_m, ce.t_pos_max_s, MC_LOAD_TRAJ_CONSISTENT_M,
                    scene_path);
        st = INS_ERR_INPUT;
    }
    return st;
}

ins_status mc_load_inputs_ex(const char *scene_path, const mc_scene_sets *sets, mc_scene *scene,
                             traj **tr, traj_nav_input *nav, int consistency, ins_err *err)
{
    *tr = NULL;
    ins_status st = mc_scene_read_set(scene_path, sets, scene, err);
    if (st != INS_OK) {
        return st == INS_ERR_NOMEM ? st : INS_ERR_INPUT;
    }
    st = load_trajectory(scene_path, scene, tr, err);
    if (st != INS_OK || (nav == NULL && !consistency)) {
        return st;
    }
    traj_nav_input local;
    traj_nav_input *use = nav != NULL ? nav : &local;
    st = traj_nav_input_make(*tr, (traj_gravity)scene->gravity_on, use, err);
    if (st != INS_OK) {
        traj_free(*tr);
        *tr = NULL;
        return st;
    }
    st = consistency ? check_consistent(scene_path, scene, use, err) : INS_OK;
    if (st != INS_OK || nav == NULL) {
        traj_nav_input_free(use);
    }
    if (st != INS_OK) {
        traj_free(*tr);
        *tr = NULL;
    }
    return st;
}

ins_status mc_load_inputs(const char *scene_path, const mc_scene_sets *sets, mc_scene *scene,
                          traj **tr, traj_nav_input *nav, ins_err *err)
{
    return mc_load_inputs_ex(scene_path, sets, scene, tr, nav, 1, err);
}

static int is_dir(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0 && S_ISDIR(sb.st_mode);
}

/* 1 when this process is the strapsim executable of the build tree (not an installed copy). */
static int is_build_tree_exe(void)
{
    char exe[PATH_MAX], dir[PATH_MAX];
    const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n <= 0 || STRAPSIM_BUILD_EXE_DIR[0] == '\0' ||
        realpath(STRAPSIM_BUILD_EXE_DIR, dir) == NULL) {
        return 0;
    }
    exe[n] = '\0';
    const size_t len = strlen(dir);
    return strncmp(exe, dir, len) == 0 && exe[len] == '/' && strchr(exe + len + 1, '/') == NULL;
}

const char *mc_data_dir(char *buf, size_t size)
{
    const char *env = getenv("STRAPSIM_DATA_DIR");
    const char *dir = STRAPSIM_DATA_DIR;
    if (env != NULL && env[0] != '\0') {
        dir = env;
    } else if (is_build_tree_exe()) {
        dir = STRAPSIM_SOURCE_ROOT;
    } else if (!is_dir(STRAPSIM_DATA_DIR "/scenarios") &&
               is_dir(STRAPSIM_SOURCE_ROOT "/scenarios")) {
        dir = STRAPSIM_SOURCE_ROOT;
    }
    snprintf(buf, size, "%s", dir);
    return buf;
}

const char *mc_default_scene(char *buf, size_t size)
{
    struct stat sb;
    snprintf(buf, size, "scenarios/%s", MC_DEFAULT_SCENE);
    if (stat(buf, &sb) != 0) {
        char dir[PATH_MAX];
        snprintf(buf, size, "%s/scenarios/%s", mc_data_dir(dir, sizeof dir), MC_DEFAULT_SCENE);
    }
    return buf;
}

ins_status mc_load_stop(const mc_scene *scene, const traj *drive, traj **stop, traj_nav_input *nav,
                        ins_err *err)
{
    /* as cut_at_outage for a scene of another mode, after the gravity: it scales every
       sample by one factor, so cutting before or after gives the same samples */
    traj *t = traj_from_sample(drive, outage_sample(scene, drive));
    if (t == NULL) {
        ins_err_set(err, "%s: the stop after outage_s: out of memory", scene->path);
        return INS_ERR_NOMEM;
    }
    ins_status st = traj_nav_input_make(t, (traj_gravity)scene->gravity_on, nav, err);
    if (st != INS_OK) {
        traj_free(t);
        return st;
    }
    *stop = t;
    return INS_OK;
}
