/* mc_odo_truth.c - the true odometry of a scene's run from the trajectory's columns
 * (mc_odo_truth.h). */
#include "mc_odo_truth.h"

#include <math.h>
#include <string.h>

/* 1 when the row reads the odometry. */
static int odo_needed(const mc_mode *mode)
{
    return mode != NULL && (mode->needs & MC_NEEDS_ODO) != 0;
}

/* The file line of sample k (1 when the reader did not count it). */
static size_t row_line(const traj *tr, size_t k)
{
    return tr->first_row_line > 0 ? tr->first_row_line + k : 1;
}

static ins_status missing_columns(const mc_mode *mode, const traj *tr, ins_err *err)
{
    ins_err_set(err,
                "%s:%zu: navigation mode %s needs the odometry columns wheel_rear_mps, "
                "wheel_front_mps, road_wheel_rad, steer_wheel_rad after the 19 (write them with "
                "strapsim generate MANEUVER.yaml, or strapsim import --odometry-vehicle; see "
                "trajectories/README.md \"Odometry columns\")",
                tr->source, tr->first_row_line > 1 ? tr->first_row_line - 1 : 1, mode->name);
    return INS_ERR_INPUT;
}

/* The first column value of sample k that disagrees with the kinematics t, or -1. */
static int disagreeing(const traj *tr, const ins_odo_truth *t, size_t k, double col[4],
                       double kin[4])
{
    col[0] = tr->wheel_rear_mps[k];
    col[1] = tr->wheel_front_mps[k];
    col[2] = tr->road_wheel_rad[k];
    col[3] = tr->steer_wheel_rad[k];
    kin[0] = t->wheel_mps[INS_ODO_REAR][k];
    kin[1] = t->wheel_mps[INS_ODO_FRONT][k];
    kin[2] = t->delta_rad[k];
    kin[3] = t->steer_wheel_rad[k];
    for (int c = 0; c < TRAJ_N_ODO_COLUMNS; c++) {
        if (!(fabs(col[c] - kin[c]) <= MC_ODO_COLUMN_RTOL * fmax(1.0, fabs(kin[c])))) {
            return c;
        }
    }
    return -1;
}

/* Every sample's columns against the kinematics t of model m. */
static ins_status check_against(const ins_odo_model *m, const traj *tr, const ins_odo_truth *t,
                                ins_err *err)
{
    static const char *const what[TRAJ_N_ODO_COLUMNS] = {"v_x", "v_x cos δ + (v_y + a·r) sin δ",
                                                         "atan(L·r/v_x)", "steering_ratio·δ"};
    for (size_t k = 0; k < t->n; k++) {
        double col[4], kin[4];
        const int c = disagreeing(tr, t, k, col, kin);
        if (c >= 0) {
            ins_err_set(
                err,
                "%s:%zu: %s %.9g disagrees with the kinematics of the scene's vehicle "
                "(%.9g from %s of v_n, attitude and gyro at t = %.6g s, cg_to_front_m "
                "%g, cg_to_rear_m %g, steering_ratio %g of the scene's odometry:; "
                "expected within %g·max(1, |value|): the scene's vehicle must be the one the "
                "columns were made with, see the file's odometry_* header lines)",
                tr->source, row_line(tr, k), traj_odo_column_names[c], col[c], kin[c], what[c],
                tr->t_s[k], m->cg_to_front_m, m->cg_to_rear_m, m->steering_ratio,
                MC_ODO_COLUMN_RTOL);
            return INS_ERR_INPUT;
        }
    }
    return INS_OK;
}

/* The kinematic truth of n samples, checked against the columns and replaced by them. */
static ins_status truth_from_columns(const ins_odo_model *m, const traj *tr, size_t n,
                                     ins_odo_truth *t, ins_err *err)
{
    ins_status st =
        ins_odo_truth_make(m, n, tr->dt_s, tr->v_n_mps, tr->att_rad, tr->gyro_radps, t, err);
    if (st != INS_OK || !traj_has_odometry(tr)) {
        return st;
    }
    st = check_against(m, tr, t, err);
    if (st != INS_OK) {
        ins_odo_truth_free(t);
        return st;
    }
    const size_t bytes = n * sizeof(double);
    memcpy(t->wheel_mps[INS_ODO_REAR], tr->wheel_rear_mps, bytes);
    memcpy(t->wheel_mps[INS_ODO_FRONT], tr->wheel_front_mps, bytes);
    memcpy(t->delta_rad, tr->road_wheel_rad, bytes);
    memcpy(t->steer_wheel_rad, tr->steer_wheel_rad, bytes);
    return INS_OK;
}

ins_status mc_odo_columns_check(const mc_mode *mode, const ins_odo_model *m, const traj *tr,
                                ins_err *err)
{
    if (!odo_needed(mode) || (!traj_has_odometry(tr) && tr->source[0] == '\0')) {
        return INS_OK;
    }
    if (!traj_has_odometry(tr)) {
        return missing_columns(mode, tr, err);
    }
    ins_odo_truth t;
    ins_status st = truth_from_columns(m, tr, tr->n, &t, err);
    if (st == INS_OK) {
        ins_odo_truth_free(&t);
    }
    return st;
}

ins_status mc_odo_truth_of(const mc_mode *mode, const ins_odo_model *m, const traj *tr, size_t n,
                           ins_odo_truth *out, ins_err *err)
{
    if (!traj_has_odometry(tr) && tr->source[0] != '\0') {
        return missing_columns(mode, tr, err);
    }
    return truth_from_columns(m, tr, n < tr->n ? n : tr->n, out, err);
}
