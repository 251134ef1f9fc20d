/*
 * mc_inputs.c - the command line's side of the one input path
 * (mc_load_inputs, mc_load.h): the loader's message printed, the exit code.
 */
#include <stdio.h>

#include "mc_cli.h"
#include "mc_load.h"

int mc_cli_load_inputs_ex(const char *scene_path, const mc_scene_sets *sets, mc_scene *scene,
                          traj **tr, traj_nav_input *nav, int consistency)
{
    ins_err e;
    const ins_status st = mc_load_inputs_ex(scene_path, sets, scene, tr, nav, consistency, &e);
    return st == INS_OK ? 0 : mc_cli_fail(st, &e);
}

int mc_cli_load_inputs(const char *scene_path, const mc_scene_sets *sets, mc_scene *scene,
                       traj **tr, traj_nav_input *nav)
{
    return mc_cli_load_inputs_ex(scene_path, sets, scene, tr, nav, 1);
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
