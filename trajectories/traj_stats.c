/* traj_stats.c - peak accelerations, jerk, distance and stop of a trajectory (traj_stats.h). */
#include "traj_stats.h"

#include <math.h>

static double speed_h(const traj *tr, size_t k)
{
    return hypot(tr->v_n_mps[3 * k], tr->v_n_mps[3 * k + 1]);
}

static double max_abs(double m, double v)
{
    return fabs(v) > m ? fabs(v) : m;
}

void traj_drive_stats_of(const traj *tr, traj_drive_stats *s)
{
    *s = (traj_drive_stats){.stop_t_s = -1.0};
    int moved = speed_h(tr, 0) >= TRAJ_STANDSTILL_MPS;
    for (size_t k = 0; k < tr->n; ++k) {
        s->peak_long_mps2 = max_abs(s->peak_long_mps2, tr->acc_mps2[3 * k]);
        s->peak_lat_mps2 = max_abs(s->peak_lat_mps2, tr->acc_mps2[3 * k + 1]);
        if (k == 0) {
            continue;
        }
        const double dt = tr->t_s[k] - tr->t_s[k - 1];
        s->peak_jerk_long_mps3 =
            max_abs(s->peak_jerk_long_mps3, (tr->acc_mps2[3 * k] - tr->acc_mps2[3 * k - 3]) / dt);
        s->peak_jerk_lat_mps3 = max_abs(s->peak_jerk_lat_mps3,
                                        (tr->acc_mps2[3 * k + 1] - tr->acc_mps2[3 * k - 2]) / dt);
        s->distance_m += 0.5 * (speed_h(tr, k) + speed_h(tr, k - 1)) * dt;
        const double v = speed_h(tr, k);
        if (moved && v < TRAJ_STANDSTILL_MPS && s->stop_t_s < 0.0) {
            s->stop_t_s = tr->t_s[k] - tr->t_s[0];
            s->stop_distance_m = s->distance_m;
        }
        moved |= v >= TRAJ_STANDSTILL_MPS;
    }
    if (s->stop_t_s < 0.0) {
        s->stop_distance_m = s->distance_m;
    }
}
