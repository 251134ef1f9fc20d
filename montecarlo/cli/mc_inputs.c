/*
 * mc_inputs.c - the one input path of every command that runs, checks or
 * predicts a scene (mc_cli_load_inputs, mc_cli.h): the scene, its
 * trajectory with the scene's gravity applied once (traj_geo.h), and the
 * prepared navigation input (traj_nav.h).
 */
#include <stdio.h>

#include "mc_check.h"
#include "mc_cli.h"
#include "mc_limits.h"
#include "mc_scene.h"
#include "traj.h"
#include "traj_geo.h"
#include "traj_nav.h"

/* mc_scene.gravity_on holds a traj_gravity. */
_Static_assert(MC_GRAVITY_WGS84 == TRAJ_GRAVITY_WGS84, "gravity: wgs84 is one value");
_Static_assert(TRAJ_GRAVITY_ON == 1 && TRAJ_GRAVITY_OFF == 0, "gravity: on | off are 1 | 0");

/* The scene's trajectory, read and with its gravity; 0 or an exit code (printed). */
static int load_trajectory(const char *scene_path, const mc_scene *scene, traj **tr)
{
    ins_err e;
    ins_status st = traj_read_csv(scene->trajectory_path, tr, &e);
    if (st != INS_OK) {
        fprintf(stderr, "strapsim: error: %s\n  (trajectory of scene %s)\n", e.msg, scene_path);
        return st == INS_ERR_NOMEM ? MC_EXIT_FAILURE : MC_EXIT_BAD_INPUT;
    }
    const double fs = 1.0 / (*tr)->dt_s;
    if (!(fs >= MC_MIN_SAMPLE_RATE_HZ && fs <= MC_MAX_SAMPLE_RATE_HZ)) {
        /* the words of mc_limits_check, which judges it again before a run */
        fprintf(stderr,
                "strapsim: error: %s: sample rate %.6g Hz (time step %.6g s) is out of range "
                "(expected an IMU rate from %g Hz to %g kHz%s)\n  (trajectory of scene %s)\n",
                scene->trajectory_path, fs, (*tr)->dt_s, MC_MIN_SAMPLE_RATE_HZ,
                MC_MAX_SAMPLE_RATE_HZ / 1e3,
                fs < MC_MIN_SAMPLE_RATE_HZ && fs * 1e3 >= MC_MIN_SAMPLE_RATE_HZ
                    ? "; t_s is in seconds: time stamps in milliseconds?"
                    : "",
                scene_path);
        traj_free(*tr);
        *tr = NULL;
        return MC_EXIT_BAD_INPUT;
    }
    st = traj_apply_gravity(*tr, (traj_gravity)scene->gravity_on, &e);
    if (st != INS_OK) {
        traj_free(*tr);
        *tr = NULL;
        ins_err msg;
        ins_err_set(&msg, "%s: %s", scene->path, e.msg);
        return mc_cli_fail(st, &msg);
    }
    return 0;
}

/*
 * The trajectory's IMU columns against its positions (mc_cli.h): the largest
 * position error of the noise-free mechanism over nav. 0, or an exit code
 * (printed). A mechanism that refuses (the Euler singularity) is left to
 * the run, which reports it in its own words.
 */
static int check_consistent(const char *scene_path, const mc_scene *scene,
                            const traj_nav_input *nav)
{
    mc_check_errors ce;
    ins_err e;
    ins_status st = mc_check_noise_free(scene, nav, 1, nav->tr->n, &ce, &e);
    if (st != INS_OK) {
        return mc_cli_fail(st, &e);
    }
    if (ce.ok && !(ce.pos_max_m <= MC_CLI_TRAJ_CONSISTENT_M)) {
        fprintf(stderr,
                "strapsim: error: %s: the IMU columns contradict the positions: integrated "
                "without noise they drift %.4g m from them (largest at t = %.6g s; expected at "
                "most %g m: gyro_*/acc_* must be the body rates and specific force of the "
                "motion in p_*, v_*, roll/pitch/yaw; see strapsim check)\n"
                "  (trajectory of scene %s)\n",
                scene->trajectory_path, ce.pos_max_m, ce.t_pos_max_s, MC_CLI_TRAJ_CONSISTENT_M,
                scene_path);
        return MC_EXIT_BAD_INPUT;
    }
    return 0;
}

int mc_cli_load_inputs_ex(const char *scene_path, mc_scene *scene, traj **tr, traj_nav_input *nav,
                          int consistency)
{
    ins_err e;
    ins_status st = mc_scene_read(scene_path, scene, &e);
    if (st != INS_OK) {
        return mc_cli_fail(st == INS_ERR_NOMEM ? st : INS_ERR_INPUT, &e);
    }
    int rc = load_trajectory(scene_path, scene, tr);
    if (rc != 0 || (nav == NULL && !consistency)) {
        return rc;
    }
    traj_nav_input local;
    traj_nav_input *use = nav != NULL ? nav : &local;
    st = traj_nav_input_make(*tr, (traj_gravity)scene->gravity_on, use, &e);
    if (st != INS_OK) {
        traj_free(*tr);
        *tr = NULL;
        return mc_cli_fail(st, &e);
    }
    rc = consistency ? check_consistent(scene_path, scene, use) : 0;
    if (rc != 0 || nav == NULL) {
        traj_nav_input_free(use);
    }
    if (rc != 0) {
        traj_free(*tr);
        *tr = NULL;
    }
    return rc;
}

int mc_cli_load_inputs(const char *scene_path, mc_scene *scene, traj **tr, traj_nav_input *nav)
{
    return mc_cli_load_inputs_ex(scene_path, scene, tr, nav, 1);
}

int mc_cli_open_scene(mc_cli_common *co, mc_cli_inputs *in)
{
    in->tr = NULL;
    return mc_cli_load_inputs(mc_cli_scene_path(co), &in->scene, &in->tr, &in->nav);
}

void mc_cli_inputs_free(mc_cli_inputs *in)
{
    traj_nav_input_free(&in->nav);
    traj_free(in->tr);
    in->tr = NULL;
}
