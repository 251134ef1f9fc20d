/*
 * test_outage.c - a drive before the outage (scene outage_s, mc_load.h;
 * trajectories/drives/highway_drive_then_in_lane_stop.yaml).
 *
 * Known answer: the maneuver is 120 s of cruise at 130 km/h with four lane
 * changes, then from t = 120 s the stop of aggressive_in_lane_stop.yaml (the
 * same speed profile shifted by 120 s). The lane changes end 1.3 km before
 * the stop and the driver model's lateral modes (ζ = 0.9 at 2 rad/s) have
 * decayed by e^(−1.8·30) long before it, so the part after the outage is the
 * shipped stop sample for sample but for its position (4.3 km further north,
 * on the same lane): velocity, attitude, body rates and acceleration agree
 * with trajectories/aggressive_in_lane_stop_10s.csv to round-off, and the
 * seed scene's exact
 * prediction (position-free in the flat frame) is the same.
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

#include "mc_load.h"
#include "mc_predict.h"
#include "mc_scene.h"
#include "test_drive.h"
#include "test_main.h"
#include "test_util.h"
#include "traj.h"

/* The shipped drive, generated once into the fixture's directory. */
static int setup(void **state)
{
    return test_drive_setup(state, "outage", TEST_DRIVE_SHIPPED, NULL, 0, "drive.csv");
}

/* A scene file in the fixture's directory: the seed's default scene on traj with extra. */
static void write_scene(const test_drive *f, const char *name, const char *traj_path,
                        const char *extra, char *path, size_t size)
{
    snprintf(path, size, "%s/%s", f->dir, name);
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    fprintf(fp, "trajectory: %s\n" TEST_DRIVE_SEED_IMU "%s", traj_path, extra);
    assert_int_equal(fclose(fp), 0);
}

/* The largest |a − b| of the 3n values of one vector column. */
static double max_diff(const double *a, const double *b, size_t n3)
{
    double m = 0.0;
    for (size_t i = 0; i < n3; ++i) {
        m = fmax(m, fabs(a[i] - b[i]));
    }
    return m;
}

/*
 * The loader cuts the drive at outage_s: 120: 2001 samples, time from 0 to
 * 10 s, and the stop's columns within the tolerances below (measured:
 * velocity 6e-14 m/s, angles 6e-16 rad, rates 3e-15 rad/s, acceleration
 * 2e-13 m/s²: round-off, the drive was integrated from 120 s earlier; a
 * lateral mode left from the lane changes, or a cut one sample off, would
 * be 1e-3 and more). The exact prediction of the seed's
 * noise at 10 s: the same within 1e-9 relative on every channel. Without
 * outage_s the drive is navigated whole (26001 samples).
 */
static void test_drive_then_stop(void **state)
{
    test_drive *f = *state;
    char path[256], stop_path[256];
    write_scene(f, "drive.yaml", f->drive_csv, "outage_s: 120\n", path, sizeof path);
    write_scene(f, "stop.yaml", SOURCE_ROOT "/trajectories/aggressive_in_lane_stop_10s.csv", "",
                stop_path, sizeof stop_path);
    mc_scene sd, ss;
    traj *td = NULL, *ts = NULL;
    ins_err e;
    if (mc_load_inputs(path, NULL, &sd, &td, NULL, &e) != INS_OK ||
        mc_load_inputs(stop_path, NULL, &ss, &ts, NULL, &e) != INS_OK) {
        fail_msg("%s", e.msg);
    }
    assert_int_equal(td->n, ts->n);
    assert_true(td->t_s[0] == 0.0);
    assert_rel_close(td->t_s[td->n - 1], 10.0, 1e-12);
    const size_t n3 = 3 * td->n;
    print_message("drive cut at 120 s against the stop: v %.3g m/s, att %.3g rad, gyro %.3g rad/s, "
                  "acc %.3g m/s^2; north offset %.1f m\n",
                  max_diff(td->v_n_mps, ts->v_n_mps, n3), max_diff(td->att_rad, ts->att_rad, n3),
                  max_diff(td->gyro_radps, ts->gyro_radps, n3),
                  max_diff(td->acc_mps2, ts->acc_mps2, n3), td->p_n_m[0] - ts->p_n_m[0]);
    assert_true(max_diff(td->v_n_mps, ts->v_n_mps, n3) < 1e-10);
    assert_true(max_diff(td->att_rad, ts->att_rad, n3) < 1e-12);
    assert_true(max_diff(td->gyro_radps, ts->gyro_radps, n3) < 1e-12);
    assert_true(max_diff(td->acc_mps2, ts->acc_mps2, n3) < 1e-10);
    assert_true(td->p_n_m[0] - ts->p_n_m[0] > 4000.0); /* it is the drive's end, not the file */
    mc_predict pd, ps;
    assert_int_equal(mc_predict_run(&sd, td, &pd, &e), INS_OK);
    assert_int_equal(mc_predict_run(&ss, ts, &ps, &e), INS_OK);
    for (int c = 0; c < MC_N_CHAN; ++c) {
        assert_rel_close(mc_predict_sigma_total(&pd, td->n - 1, c),
                         mc_predict_sigma_total(&ps, ts->n - 1, c), 1e-9);
    }
    mc_predict_free(&pd);
    mc_predict_free(&ps);
    traj_free(td);
    traj_free(ts);
    write_scene(f, "whole.yaml", f->drive_csv, "", path, sizeof path);
    assert_int_equal(mc_load_inputs(path, NULL, &sd, &td, NULL, &e), INS_OK);
    assert_int_equal(td->n, 26001);
    traj_free(td);
}

/*
 * outage_s before the end but with one sample left, and past the end: refused at the key's
 * line naming the trajectory's span; nothing is returned.
 */
static void test_outage_outside(void **state)
{
    test_drive *f = *state;
    static const char *const bad[2] = {"outage_s: 130\n", "outage_s: 131\n"};
    for (int i = 0; i < 2; ++i) {
        char path[256];
        write_scene(f, "bad.yaml", f->drive_csv, bad[i], path, sizeof path);
        mc_scene s;
        traj *tr = NULL;
        ins_err e;
        assert_int_equal(mc_load_inputs(path, NULL, &s, &tr, NULL, &e), INS_ERR_INPUT);
        assert_null(tr);
        char want[320];
        snprintf(want, sizeof want, "%s:5: outage_s %s s is outside the trajectory", path,
                 i == 0 ? "130" : "131");
        assert_non_null(strstr(e.msg, want));
        assert_non_null(strstr(e.msg, "(t = 0 to 130 s;"));
    }
}

TEST_MAIN_WITH(setup, test_drive_teardown, cmocka_unit_test(test_drive_then_stop),
               cmocka_unit_test(test_outage_outside))
