/*
 * traj.c - the trajectory type (traj.h): allocation, the odometry columns,
 * the specific force and the gravity magnitude. Its CSV reader and writer
 * are in traj_csv.c.
 */
#include "traj.h"

#include <math.h>
#include <stdlib.h>

/* Default gravity magnitude of a trajectory (m/s², doc/DESIGN.md). */
#define TRAJ_DEFAULT_G_MPS2 9.81

/*
 * traj_alloc - a zeroed trajectory of n samples.
 * Given n (samples, >= 2). Returned: the trajectory with every array zeroed,
 * gravity_mps2 = 9.81, no origin, empty texts; NULL when n < 2, when the
 * sizes would overflow or when memory is short (nothing is leaked then).
 */
traj *traj_alloc(size_t n)
{
    if (n < 2 || n > TRAJ_MAX_SAMPLES) {
        return NULL;
    }
    traj *tr = calloc(1, sizeof *tr);
    if (tr == NULL) {
        return NULL;
    }
    tr->n = n;
    tr->gravity_mps2 = TRAJ_DEFAULT_G_MPS2;
    tr->t_s = calloc(n, sizeof(double));
    tr->p_n_m = calloc(3 * n, sizeof(double));
    tr->v_n_mps = calloc(3 * n, sizeof(double));
    tr->att_rad = calloc(3 * n, sizeof(double));
    tr->gyro_radps = calloc(3 * n, sizeof(double));
    tr->acc_mps2 = calloc(3 * n, sizeof(double));
    tr->grav_mps2 = calloc(3 * n, sizeof(double));
    if (tr->t_s == NULL || tr->p_n_m == NULL || tr->v_n_mps == NULL || tr->att_rad == NULL ||
        tr->gyro_radps == NULL || tr->acc_mps2 == NULL || tr->grav_mps2 == NULL) {
        traj_free(tr);
        return NULL;
    }
    return tr;
}

/*
 * traj_free - release a trajectory and its arrays; traj_free(NULL) does
 * nothing.
 */
void traj_free(traj *tr)
{
    if (tr == NULL) {
        return;
    }
    free(tr->t_s);
    free(tr->p_n_m);
    free(tr->v_n_mps);
    free(tr->att_rad);
    free(tr->gyro_radps);
    free(tr->acc_mps2);
    free(tr->grav_mps2);
    free(tr->wheel_rear_mps);
    free(tr->wheel_front_mps);
    free(tr->road_wheel_rad);
    free(tr->steer_wheel_rad);
    free(tr);
}

ins_status traj_alloc_odometry(traj *tr, ins_err *err)
{
    if (traj_has_odometry(tr)) {
        return INS_OK;
    }
    double **cols[TRAJ_N_ODO_COLUMNS] = {&tr->wheel_rear_mps, &tr->wheel_front_mps,
                                         &tr->road_wheel_rad, &tr->steer_wheel_rad};
    int ok = 1;
    for (int c = 0; c < TRAJ_N_ODO_COLUMNS; c++) {
        *cols[c] = calloc(tr->n, sizeof(double));
        ok &= *cols[c] != NULL;
    }
    if (!ok) {
        for (int c = 0; c < TRAJ_N_ODO_COLUMNS; c++) {
            free(*cols[c]);
            *cols[c] = NULL;
        }
        ins_err_set(err, "odometry columns of %zu samples: out of memory", tr->n);
        return INS_ERR_NOMEM;
    }
    return INS_OK;
}

int traj_has_odometry(const traj *tr)
{
    return tr->wheel_rear_mps != NULL;
}

/*
 * traj_specific_force - the accelerometer's ideal output at sample k:
 * f_b = a_b − g_b (m/s²), i.e. acc − grav (doc/DESIGN.md). k must be < tr->n.
 */
void traj_specific_force(const traj *tr, size_t k, double f_mps2[3])
{
    for (int i = 0; i < 3; i++) {
        f_mps2[i] = tr->acc_mps2[3 * k + i] - tr->grav_mps2[3 * k + i];
    }
}

ins_status traj_set_gravity(traj *tr, double g_mps2, ins_err *err)
{
    if (!(isfinite(g_mps2) && g_mps2 > 0.0)) {
        ins_err_set(err, "traj_set_gravity: %g m/s2 (expected a finite value > 0)", g_mps2);
        return INS_ERR_INPUT;
    }
    const double scale = g_mps2 / tr->gravity_mps2;
    for (size_t i = 0; i < 3 * tr->n; i++) {
        tr->grav_mps2[i] *= scale;
    }
    tr->gravity_mps2 = g_mps2;
    return INS_OK;
}
