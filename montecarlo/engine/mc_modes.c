/* mc_modes.c - the table of navigation modes (mc_mode.h): one row per mode, each in its file. */
#include "mc_mode.h"

#include <math.h>

/* The GNSS-aided drive before the outage (modes/ekf_gnss.c). */
extern const mc_mode mc_mode_ekf_gnss;

const mc_mode *const mc_modes[] = {&mc_mode_free_inertial, &mc_mode_dead_reckoning, &mc_mode_ekf,
                                   &mc_mode_ekf_gnss};
const size_t mc_n_modes = sizeof mc_modes / sizeof mc_modes[0];

const mc_mode *mc_mode_of(mc_nav_mode id)
{
    for (size_t i = 0; i < mc_n_modes; ++i) {
        if (mc_modes[i]->id == id) {
            return mc_modes[i];
        }
    }
    return NULL;
}

unsigned mc_mode_flags(const mc_mode *mode, const mc_scene *scene)
{
    return mode->scene_flags != NULL ? mode->scene_flags(scene, mode->flags) : mode->flags;
}

const mc_mode *mc_mode_of_cfg(const mc_run_cfg *cfg)
{
    return cfg->mode != NULL ? cfg->mode : mc_mode_of(cfg->scene->nav_mode);
}

size_t mc_mode_stop_first(const mc_mode *mode, const mc_scene *scene, const traj *tr)
{
    if (mode == NULL || !(mode->flags & MC_MODE_DRIVE) || tr->n < 1) {
        return 0;
    }
    const double k = (scene->outage_s - tr->t_s[0]) / tr->dt_s;
    return (size_t)llround(fmax(0.0, fmin(k, (double)(tr->n - 1))));
}

size_t mc_mode_n_chan(const mc_mode *mode, const mc_run_stats *st)
{
    return mc_run_n_chan(st) + mode->n_extra;
}
