/*
 * mc_load.c - the one input path of every command and of the public API
 * that runs, checks or predicts a scene (mc_load.h), and the data folder.
 */
#define _XOPEN_SOURCE 700 /* realpath */
#include "mc_load.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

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

/* The scene's trajectory, read and with its gravity. */
static ins_status load_trajectory(const char *scene_path, const mc_scene *scene, traj **tr,
                                  ins_err *err)
{
    ins_err e;
    ins_status st = traj_read_csv(scene->trajectory_path, tr, &e);
    if (st != INS_OK) {
        ins_err_set(err, "%s\n  (trajectory of scene %s)", e.msg, scene_path);
        return st == INS_ERR_NOMEM ? INS_ERR_NOMEM : INS_ERR_INPUT;
    }
    st = traj_apply_gravity(*tr, (traj_gravity)scene->gravity_on, &e);
    if (st != INS_OK) {
        traj_free(*tr);
        *tr = NULL;
        ins_err_set(err, "%s: %s", scene->path, e.msg);
    }
    return st;
}

ins_status mc_load_inputs(const char *scene_path, const mc_scene_sets *sets, mc_scene *scene,
                          traj **tr, traj_nav_input *nav, ins_err *err)
{
    *tr = NULL;
    ins_status st = mc_scene_read_set(scene_path, sets, scene, err);
    if (st != INS_OK) {
        return st == INS_ERR_NOMEM ? st : INS_ERR_INPUT;
    }
    st = load_trajectory(scene_path, scene, tr, err);
    if (st != INS_OK || nav == NULL) {
        return st;
    }
    st = traj_nav_input_make(*tr, (traj_gravity)scene->gravity_on, nav, err);
    if (st != INS_OK) {
        traj_free(*tr);
        *tr = NULL;
    }
    return st;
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
