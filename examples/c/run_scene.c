/*
 * run_scene.c - a program of its own against the installed libstrapsim
 * (strapsim.h): open a scene, run a short Monte Carlo, print the final
 * cross-track 1 sigma beside the exact linear prediction.
 *
 *   make                  (pkg-config --cflags --libs strapsim, see Makefile)
 *   ./run_scene [SCENE [ITERATIONS]]     SCENE defaults to the default scene
 *
 * Exit status: 0 ok, 2 bad input, 1 other failure (as strapsim's).
 */
#include <stdio.h>
#include <stdlib.h>

#include <strapsim.h>

int main(int argc, char **argv)
{
    char path[4096];
    if (argc > 1) {
        snprintf(path, sizeof path, "%s", argv[1]);
    } else if (strapsim_default_scene(path, sizeof path) < 0) {
        fprintf(stderr, "run_scene: the default scene's path is too long\n");
        return 1;
    }
    strapsim_error err;
    strapsim_scene *scene = NULL;
    if (strapsim_scene_open(path, &scene, &err) != STRAPSIM_OK) {
        fprintf(stderr, "run_scene: error: %s\n", err.message);
        return err.status == STRAPSIM_ERR_INPUT ? 2 : 1;
    }
    strapsim_run_options opt = {.iterations = argc > 2 ? atol(argv[2]) : 100};
    strapsim_run_result r;
    if (strapsim_run(scene, &opt, &r, &err) != STRAPSIM_OK) {
        fprintf(stderr, "run_scene: error: %s\n", err.message);
        strapsim_scene_free(scene);
        return err.status == STRAPSIM_ERR_INPUT ? 2 : 1;
    }
    printf("%s (libstrapsim %s): %ld iterations, %.1f s\n", strapsim_scene_name(scene),
           strapsim_version(), r.iterations, r.t_s);
    for (int a = 0; a < STRAPSIM_N_AXES; ++a) {
        printf("  %-6s 1 sigma %.4f m  [%.4f, %.4f]  exact linear %.4f m\n", strapsim_axis_name(a),
               r.sigma_m[a], r.sigma_ci95_lo_m[a], r.sigma_ci95_hi_m[a], r.lin_sigma_m[a]);
    }
    strapsim_scene_free(scene);
    return 0;
}
