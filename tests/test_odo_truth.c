/*
 * test_odo_truth.c - the aided modes' odometry truth from the trajectory's columns
 * (montecarlo/engine/mc_odo_truth.h, trajectories/traj_odo.h).
 *
 * Trajectory: the shipped steering ramp's maneuver generated in memory (it turns: δ up to a
 * few degrees, so a geometry change shows). Expected values: the columns themselves (the
 * truth must be them, not a recomputation: a perturbation inside the tolerance must come
 * through), and the tolerance of MC_ODO_COLUMN_RTOL (1e-9·max(1, |value|)) from either side.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "ins_odo.h"
#include "mc_odo_truth.h"
#include "traj.h"
#include "traj_maneuver.h"

#include "test_main.h"

static traj *steering_ramp(void)
{
    traj_maneuver m;
    ins_err e = {{0}};
    assert_int_equal(
        traj_maneuver_read(SOURCE_ROOT "/trajectories/maneuvers/steering_ramp.yaml", &m, &e),
        INS_OK);
    traj *tr = NULL;
    assert_int_equal(traj_generate_maneuver(&m, &tr, &e), INS_OK);
    assert_true(traj_has_odometry(tr));
    return tr;
}

/* The sample of the largest road-wheel angle (where a geometry shows most). */
static size_t turning_sample(const traj *tr)
{
    size_t best = 0;
    for (size_t k = 0; k < tr->n; k++) {
        best = fabs(tr->road_wheel_rad[k]) > fabs(tr->road_wheel_rad[best]) ? k : best;
    }
    assert_true(fabs(tr->road_wheel_rad[best]) > 0.01);
    return best;
}

/* The truth is the columns: bit for bit, and a change inside the tolerance comes through. */
static void test_truth_is_the_columns(void **state)
{
    (void)state;
    traj *tr = steering_ramp();
    ins_odo_model m;
    ins_odo_model_default(&m); /* the maneuver's mid-size car: 1.2, 1.5, 16 */
    const size_t k = turning_sample(tr);
    tr->wheel_front_mps[k] *= 1.0 + 0.5e-9; /* half the tolerance */
    tr->steer_wheel_rad[k] += 0.5e-9 * fmax(1.0, fabs(tr->steer_wheel_rad[k]));
    ins_odo_truth t;
    ins_err e = {{0}};
    assert_int_equal(mc_odo_truth_of(mc_mode_of(MC_NAV_DEAD_RECKONING), &m, tr, tr->n, &t, &e),
                     INS_OK);
    const size_t bytes = tr->n * sizeof(double);
    assert_memory_equal(t.wheel_mps[INS_ODO_REAR], tr->wheel_rear_mps, bytes);
    assert_memory_equal(t.wheel_mps[INS_ODO_FRONT], tr->wheel_front_mps, bytes);
    assert_memory_equal(t.delta_rad, tr->road_wheel_rad, bytes);
    assert_memory_equal(t.steer_wheel_rad, tr->steer_wheel_rad, bytes);
    ins_odo_truth_free(&t);
    traj_free(tr);
}

/* Beyond the tolerance, or another vehicle: refused, naming the column and the geometry. */
static void test_disagreement_refused(void **state)
{
    (void)state;
    traj *tr = steering_ramp();
    snprintf(tr->source, sizeof tr->source, "ramp.csv");
    tr->first_row_line = 40;
    ins_odo_model m;
    ins_odo_model_default(&m);
    const size_t k = turning_sample(tr);
    const double keep = tr->wheel_front_mps[k];
    tr->wheel_front_mps[k] = keep * (1.0 + 2e-9); /* twice the tolerance (|v| > 1) */
    ins_err e = {{0}};
    assert_int_equal(mc_odo_columns_check(mc_mode_of(MC_NAV_EKF), &m, tr, &e), INS_ERR_INPUT);
    char want[64];
    snprintf(want, sizeof want, "ramp.csv:%zu: wheel_front_mps ", 40 + k);
    assert_non_null(strstr(e.msg, want));
    assert_non_null(strstr(e.msg, "disagrees with the kinematics of the scene's vehicle"));
    tr->wheel_front_mps[k] = keep;
    assert_int_equal(mc_odo_columns_check(mc_mode_of(MC_NAV_EKF), &m, tr, &e), INS_OK);
    /* a 1 % steering-ratio error: δ_sw off by 0.16·δ, far beyond 1e-9 where it turns */
    m.steering_ratio = 16.16;
    assert_int_equal(mc_odo_columns_check(mc_mode_of(MC_NAV_DEAD_RECKONING), &m, tr, &e),
                     INS_ERR_INPUT);
    assert_non_null(strstr(e.msg, "steer_wheel_rad"));
    assert_non_null(strstr(e.msg, "steering_ratio 16.16"));
    /* free inertial reads no odometry: never checked */
    assert_int_equal(mc_odo_columns_check(mc_mode_of(MC_NAV_FREE_INERTIAL), &m, tr, &e), INS_OK);
    traj_free(tr);
}

/* No columns: a file's trajectory is refused at its header line; one made in memory keeps the
 * kinematics (ins_odo_truth_make's numbers, bit for bit). */
static void test_missing_columns(void **state)
{
    (void)state;
    traj *tr = steering_ramp();
    ins_odo_model m;
    ins_odo_model_default(&m);
    ins_odo_truth kin, t;
    ins_err e = {{0}};
    assert_int_equal(
        ins_odo_truth_make(&m, tr->n, tr->dt_s, tr->v_n_mps, tr->att_rad, tr->gyro_radps, &kin, &e),
        INS_OK);
    double **cols[4] = {&tr->wheel_rear_mps, &tr->wheel_front_mps, &tr->road_wheel_rad,
                        &tr->steer_wheel_rad};
    for (int c = 0; c < 4; c++) {
        free(*cols[c]);
        *cols[c] = NULL;
    }
    assert_int_equal(mc_odo_truth_of(mc_mode_of(MC_NAV_DEAD_RECKONING), &m, tr, tr->n, &t, &e),
                     INS_OK);
    assert_memory_equal(t.wheel_mps[INS_ODO_FRONT], kin.wheel_mps[INS_ODO_FRONT],
                        tr->n * sizeof(double));
    ins_odo_truth_free(&t);
    ins_odo_truth_free(&kin);
    snprintf(tr->source, sizeof tr->source, "ramp.csv");
    tr->first_row_line = 33;
    assert_int_equal(mc_odo_columns_check(mc_mode_of(MC_NAV_DEAD_RECKONING), &m, tr, &e),
                     INS_ERR_INPUT);
    assert_non_null(strstr(e.msg, "ramp.csv:32: navigation mode dead_reckoning needs the "
                                  "odometry columns"));
    assert_int_equal(mc_odo_truth_of(mc_mode_of(MC_NAV_EKF), &m, tr, tr->n, &t, &e), INS_ERR_INPUT);
    assert_non_null(strstr(e.msg, "navigation mode ekf needs"));
    assert_int_equal(mc_odo_columns_check(mc_mode_of(MC_NAV_FREE_INERTIAL), &m, tr, &e), INS_OK);
    traj_free(tr);
}

TEST_MAIN(cmocka_unit_test(test_truth_is_the_columns), cmocka_unit_test(test_disagreement_refused),
          cmocka_unit_test(test_missing_columns))
