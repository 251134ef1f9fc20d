/* traj_odo.c - the odometry columns of a trajectory from its kinematics (traj_odo.h). */
#include "traj_odo.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ins_odo.h"

/* Rounding at a standstill (m/s): 1e-9 m/s moves the wheel 1e-8 m in 10 s, a millionth of a
 * 2 cm tick: not a motion, so it is written as 0; anything more negative is driving backwards. */
#define TRAJ_ODO_STANDSTILL_MPS 1e-9

static int geometry_ok(const traj_odo_geometry *g)
{
    return isfinite(g->cg_to_front_m) && g->cg_to_front_m > 0.0 && isfinite(g->cg_to_rear_m) &&
           g->cg_to_rear_m > 0.0 && isfinite(g->steering_ratio) && g->steering_ratio > 0.0;
}

/* The notes lines of g after tr's notes; 0, or -1 when they do not fit. */
static int append_notes(traj *tr, const traj_odo_geometry *g)
{
    const size_t len = strlen(tr->notes);
    const int w = snprintf(tr->notes + len, sizeof tr->notes - len,
                           "odometry_cg_to_front_m: %.17g\nodometry_cg_to_rear_m: %.17g\n"
                           "odometry_steering_ratio: %.17g\n",
                           g->cg_to_front_m, g->cg_to_rear_m, g->steering_ratio);
    if (w < 0 || (size_t)w >= sizeof tr->notes - len) {
        tr->notes[len] = '\0';
        return -1;
    }
    return 0;
}

/* A rolling speed as a column: rounding at standstill to 0, a backwards wheel refused (-1). */
static int wheel_column(double v_mps, double *out)
{
    if (v_mps < -TRAJ_ODO_STANDSTILL_MPS) {
        return -1;
    }
    *out = v_mps < 0.0 ? 0.0 : v_mps;
    return 0;
}

static ins_status fill_columns(traj *tr, const ins_odo_truth *t, ins_err *err)
{
    for (size_t k = 0; k < tr->n; ++k) {
        if (wheel_column(t->wheel_mps[INS_ODO_REAR][k], &tr->wheel_rear_mps[k]) != 0 ||
            wheel_column(t->wheel_mps[INS_ODO_FRONT][k], &tr->wheel_front_mps[k]) != 0) {
            ins_err_set(err,
                        "odometry columns: the vehicle moves backwards at t = %.6g s (wheel "
                        "speeds %.6g, %.6g m/s; expected forward driving, a wheel speed >= 0)",
                        tr->t_s[k], t->wheel_mps[INS_ODO_REAR][k], t->wheel_mps[INS_ODO_FRONT][k]);
            return INS_ERR_INPUT;
        }
        tr->road_wheel_rad[k] = t->delta_rad[k];
        tr->steer_wheel_rad[k] = t->steer_wheel_rad[k];
    }
    return INS_OK;
}

ins_status traj_odo_attach(traj *tr, const traj_odo_geometry *g, ins_err *err)
{
    if (!geometry_ok(g)) {
        ins_err_set(err,
                    "odometry columns: geometry cg_to_front_m %g, cg_to_rear_m %g, "
                    "steering_ratio %g (expected finite numbers > 0)",
                    g->cg_to_front_m, g->cg_to_rear_m, g->steering_ratio);
        return INS_ERR_INPUT;
    }
    if (traj_has_odometry(tr)) {
        ins_err_set(err, "odometry columns: the trajectory has them already");
        return INS_ERR_INPUT;
    }
    ins_odo_model m;
    ins_odo_model_default(&m);
    m.cg_to_front_m = g->cg_to_front_m;
    m.cg_to_rear_m = g->cg_to_rear_m;
    m.steering_ratio = g->steering_ratio;
    ins_odo_truth t;
    ins_status st =
        ins_odo_truth_make(&m, tr->n, tr->dt_s, tr->v_n_mps, tr->att_rad, tr->gyro_radps, &t, err);
    if (st != INS_OK) {
        return st;
    }
    char notes[TRAJ_NOTES_BYTES];
    memcpy(notes, tr->notes, sizeof notes);
    st = traj_alloc_odometry(tr, err);
    if (st == INS_OK) {
        st = fill_columns(tr, &t, err);
    }
    if (st == INS_OK && append_notes(tr, g) != 0) {
        ins_err_set(err,
                    "odometry columns: the trajectory's notes are full (expected at most %d "
                    "bytes of metadata)",
                    TRAJ_NOTES_BYTES - 1);
        st = INS_ERR_INPUT;
    }
    ins_odo_truth_free(&t);
    if (st != INS_OK && traj_has_odometry(tr)) {
        double **cols[TRAJ_N_ODO_COLUMNS] = {&tr->wheel_rear_mps, &tr->wheel_front_mps,
                                             &tr->road_wheel_rad, &tr->steer_wheel_rad};
        for (int c = 0; c < TRAJ_N_ODO_COLUMNS; c++) {
            free(*cols[c]);
            *cols[c] = NULL;
        }
        memcpy(tr->notes, notes, sizeof notes);
    }
    return st;
}
