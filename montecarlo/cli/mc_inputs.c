/*
 * mc_inputs.c - the one input path of every command that runs, checks or
 * predicts a scene (mc_cli_load_inputs, mc_cli.h): the scene, its
 * trajectory with the scene's gravity applied once (traj_geo.h), and the
 * prepared navigation input (traj_nav.h).
 */
#include <stdio.h>

#include "mc_cli.h"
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

int mc_cli_load_inputs(const char *scene_path, const mc_scene_sets *sets, mc_scene *scene,
                       traj **tr, traj_nav_input *nav)
{
    ins_err e;
    ins_status st = mc_scene_read_set(scene_path, sets, scene, &e);
    if (st != INS_OK) {
        return mc_cli_fail(st == INS_ERR_NOMEM ? st : INS_ERR_INPUT, &e);
    }
    int rc = load_trajectory(scene_path, scene, tr);
    if (rc != 0 || nav == NULL) {
        return rc;
    }
    st = traj_nav_input_make(*tr, (traj_gravity)scene->gravity_on, nav, &e);
    if (st != INS_OK) {
        traj_free(*tr);
        *tr = NULL;
        return mc_cli_fail(st, &e);
    }
    return 0;
}

int mc_cli_open_scene(mc_cli_common *co, mc_cli_inputs *in)
{
    in->tr = NULL;
    return mc_cli_load_inputs(mc_cli_scene_path(co), &co->sets, &in->scene, &in->tr, &in->nav);
}

void mc_cli_inputs_free(mc_cli_inputs *in)
{
    traj_nav_input_free(&in->nav);
    traj_free(in->tr);
    in->tr = NULL;
}
