/*
 * test_gnss_sweep.c - the outputs of navigation mode ekf_gnss beside its hand-over
 * (doc/gnss.md): the hand-over correlations (mc_gnss_handover_corr), the bridging time
 * (mc_gnss_bridging) and the outage start sweep (mc_gnss_sweep.h), with their refusals.
 *
 * Known answers: on accumulators filled with values whose moments the test computes itself
 * (two-pass sample moments, independent of the accumulator's Welford update), and on the
 * first 40 s of the shipped drive (trajectories/drives/highway_drive_then_in_lane_stop.yaml:
 * cruise with lane changes) with the seed's MEMS and an RTK receiver, outage at 30 s.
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

#include "ins_rng.h"
#include "mc_ekf.h"
#include "mc_gnss_sweep.h"
#include "mc_load.h"
#include "mc_run.h"
#include "mc_scene.h"
#include "mc_stats.h"
#include "test_drive.h"
#include "test_main.h"
#include "test_util.h"
#include "traj.h"

enum { NS = MC_GNSS_N_STATES };

/* The accumulator channels of an ekf_gnss run: the errors, then the mode's own. */
#define N_CHAN (MC_N_CHAN + MC_GNSS_N_EXTRA)
#define X0 MC_N_CHAN

/* The first 40 s of the shipped drive (8001 samples at 200 Hz: cruise and lane changes). */
static int setup(void **state)
{
    return test_drive_setup(state, "gnss_sweep", TEST_DRIVE_SHIPPED, NULL, 8001, "drive40.csv");
}

/* A scene of the fixture's drive, the seed's MEMS, an RTK receiver, gnss: extra keys, then
 * body. */
static void write_scene(const test_drive *f, const char *gnss_extra, const char *body, char *path,
                        size_t size)
{
    test_drive_scene(f, "scene.yaml", path, size,
                     TEST_DRIVE_SEED_IMU "navigation: {mode: ekf_gnss}\n"
                                         "gnss: {preset: rtk, lever_arm_m: [1.0, 0.0, -1.2]%s}\n"
                                         "outage_s: 30\n%s",
                     gnss_extra, body);
}

/* The two-pass sample covariance (n − 1) of a[0..n) and b[0..n). */
static double cov2(const double *a, const double *b, size_t n)
{
    double ma = 0.0, mb = 0.0, s = 0.0;
    for (size_t i = 0; i < n; ++i) {
        ma += a[i] / (double)n;
        mb += b[i] / (double)n;
    }
    for (size_t i = 0; i < n; ++i) {
        s += (a[i] - ma) * (b[i] - mb);
    }
    return s / (double)(n - 1);
}

/* One iteration's row of n_s samples, the outage at k_out: errors err[9] there, its P[NS²]
 * made up (a known pattern times 1 + 0.1·f) into p, their cross moments into the slots. */
static void made_up_row(double *row, size_t n_s, size_t k_out, const double *err, double *p,
                        double f)
{
    memset(row, 0, n_s * N_CHAN * sizeof *row);
    for (size_t k = 0; k < n_s; ++k) {
        row[N_CHAN * k + X0 + MC_GNSS_X_AIDED] = k < k_out ? 1.0 : 0.0;
    }
    double *x = row + N_CHAN * k_out + X0;
    for (size_t i = 0; i < NS; ++i) {
        for (size_t j = 0; j < NS; ++j) {
            p[NS * i + j] = (i == j ? 2.0 : 0.5 / (1.0 + (double)(i + j))) * (1.0 + 0.1 * f);
        }
        x[MC_GNSS_X_VAR + i] = p[NS * i + i];
    }
    for (size_t i = 0; i < NS; ++i) {
        if (i < MC_GNSS_N_NAV) {
            x[MC_GNSS_X_ERR + i] = err[i];
        }
        for (size_t j = i + 1; j < NS; ++j) {
            row[N_CHAN * mc_gnss_pair(i, j, NS) + X0 + MC_GNSS_X_PCOV] = p[NS * i + j];
            if (j < MC_GNSS_N_NAV) {
                row[N_CHAN * mc_gnss_pair(i, j, MC_GNSS_N_NAV) + X0 + MC_GNSS_X_XPROD] =
                    err[i] * err[j];
            }
        }
    }
}

/*
 * The correlations from the slots: 200 iterations of made-up hand-overs at sample 150 of 200,
 * errors δx = A·z (z standard normal, A lower triangular with a known pattern, so that the
 * pairs have correlations of both signs and every size), P_ij made-up per iteration. Expected:
 * the two-pass covariance of the same numbers, and the mean of P; tolerance 1e-12 relative
 * (the accumulator's running update against two passes: rounding only).
 */
static void test_corr_slots(void **state)
{
    (void)state;
    enum { N_IT = 200, N_S = 200, K_OUT = 150 };
    mc_acc *acc = mc_acc_new(N_S, N_CHAN);
    assert_non_null(acc);
    double *row = calloc((size_t)N_S * N_CHAN, sizeof *row);
    double(*err)[MC_GNSS_N_NAV] = calloc(N_IT, sizeof *err);
    double(*p)[NS * NS] = calloc(N_IT, sizeof *p);
    assert_true(row != NULL && err != NULL && p != NULL);
    ins_rng rng;
    ins_rng_init(&rng, 7, 0, 0);
    for (size_t it = 0; it < N_IT; ++it) {
        double z[MC_GNSS_N_NAV];
        ins_rng_gauss_fill(&rng, z, MC_GNSS_N_NAV);
        for (size_t i = 0; i < MC_GNSS_N_NAV; ++i) {
            err[it][i] = 0.0;
            for (size_t j = 0; j <= i; ++j) {
                err[it][i] += (j == i ? 1.0 : (i + j) % 3 == 0 ? -0.8 : 0.3) * z[j];
            }
            err[it][i] *= pow(10.0, -(double)i / 3.0); /* metres to milliradians */
        }
        made_up_row(row, N_S, K_OUT, err[it], p[it], (double)it / N_IT);
        mc_acc_add(acc, row);
    }
    assert_int_equal(mc_gnss_outage_sample(acc, X0), K_OUT);
    double cov_mc[NS * NS], rho_mc[NS * NS], cov_f[NS * NS], rho_f[NS * NS];
    mc_gnss_handover_corr(acc, X0, K_OUT, cov_mc, rho_mc, cov_f, rho_f);
    double a[N_IT], b[N_IT], pm[NS * NS] = {0};
    for (size_t it = 0; it < N_IT; ++it) {
        for (size_t i = 0; i < NS * NS; ++i) {
            pm[i] += p[it][i] / N_IT;
        }
    }
    for (size_t i = 0; i < NS; ++i) {
        for (size_t j = 0; j < NS; ++j) {
            const double pf = pm[NS * i + j];
            assert_close(cov_f[NS * i + j], pf, 1e-12 * fabs(pf));
            assert_close(rho_f[NS * i + j], pf / sqrt(pm[NS * i + i] * pm[NS * j + j]), 1e-12);
            if (i >= MC_GNSS_N_NAV || j >= MC_GNSS_N_NAV) {
                assert_true(isnan(cov_mc[NS * i + j]) && isnan(rho_mc[NS * i + j]));
                continue;
            }
            for (size_t it = 0; it < N_IT; ++it) {
                a[it] = err[it][i];
                b[it] = err[it][j];
            }
            const double c = cov2(a, b, N_IT), r = c / sqrt(cov2(a, a, N_IT) * cov2(b, b, N_IT));
            assert_close(cov_mc[NS * i + j], c, 1e-12 * sqrt(cov2(a, a, N_IT) * cov2(b, b, N_IT)));
            assert_close(rho_mc[NS * i + j], r, 1e-12);
        }
    }
    /* the pattern gives pairs of both signs, so that a sign or slot mix-up shows: ρ_01 =
     * 0.3/√1.09 = +0.29 and ρ_12 = (0.09 − 0.8)/√(1.09·1.73) = −0.52 (the rows of A; the
     * sample's standard error at N = 200 is about 0.06) */
    assert_true(rho_mc[NS * 1 + 2] < -0.35 && rho_mc[NS * 0 + 1] > 0.15);
    free(p);
    free(err);
    free(row);
    mc_acc_free(acc);
}

/* The scene at path loaded, run (iters iterations, seed 1, 2 threads) into *res. */
static void run_scene(const char *path, long iters, mc_scene *sc, traj **tr, mc_result *res)
{
    ins_err e;
    if (mc_load_inputs(path, NULL, sc, tr, NULL, &e) != INS_OK) {
        fail_msg("%s", e.msg);
    }
    mc_run_cfg cfg = {.scene = sc, .tr = *tr, .iterations = iters, .seed = 1, .threads = 2};
    if (mc_run_resumable(&cfg, NULL, res, &e) != INS_OK) {
        fail_msg("%s", e.msg);
    }
}

/*
 * The hand-over correlations of a real run against the iterations run one by one: the position
 * errors N, E, D at the outage sample of each of 8 iterations (mc_iteration_errors, the same
 * numbers as the run's iterations; estimate − truth, whose pairs have the correlations of
 * truth − estimate) give the actual covariance of the three position pairs by two passes;
 * tolerance 1e-9 of σ_i·σ_j (rounding of the accumulator's update). The filter's ρ lie in
 * [−1, 1] and its P's diagonal gives ρ_ii = 1 exactly.
 */
static void test_corr_run(void **state)
{
    test_drive *f = *state;
    char path[256];
    write_scene(f, "", "", path, sizeof path);
    enum { N_IT = 8 };
    mc_scene sc;
    traj *tr = NULL;
    mc_result res;
    run_scene(path, N_IT, &sc, &tr, &res);
    size_t n = 0, nc = 0;
    mc_acc_shape(res.acc, &n, &nc);
    const size_t x0 = nc - MC_GNSS_N_EXTRA, k = mc_gnss_outage_sample(res.acc, x0);
    assert_int_equal(k, 6000); /* 30 s at 200 Hz */
    double cov_mc[NS * NS], rho_mc[NS * NS], cov_f[NS * NS], rho_f[NS * NS];
    mc_gnss_handover_corr(res.acc, x0, k, cov_mc, rho_mc, cov_f, rho_f);
    double *e_it = malloc(n * MC_N_CHAN * sizeof *e_it), pos[3][N_IT];
    assert_non_null(e_it);
    mc_run_cfg cfg = {.scene = &sc, .tr = tr, .iterations = N_IT, .seed = 1, .threads = 1};
    ins_err e;
    for (long it = 0; it < N_IT; ++it) {
        if (mc_iteration_errors(&cfg, it, e_it, &e) != INS_OK) {
            fail_msg("%s", e.msg);
        }
        for (int a = 0; a < 3; ++a) {
            pos[a][it] = e_it[MC_N_CHAN * k + (size_t)a];
        }
    }
    for (size_t i = 0; i < 3; ++i) {
        for (size_t j = 0; j < 3; ++j) {
            const double c = cov2(pos[i], pos[j], N_IT);
            const double s = sqrt(cov2(pos[i], pos[i], N_IT) * cov2(pos[j], pos[j], N_IT));
            print_message("pos %zu-%zu: cov %.6g (run) %.6g (one by one), rho %.4f, filter %.4f\n",
                          i, j, cov_mc[NS * i + j], c, rho_mc[NS * i + j], rho_f[NS * i + j]);
            assert_close(cov_mc[NS * i + j], c, 1e-9 * s);
        }
    }
    for (size_t i = 0; i < NS; ++i) {
        assert_close(rho_f[NS * i + i], 1.0, 1e-15);
        for (size_t j = 0; j < NS; ++j) {
            assert_true(fabs(rho_f[NS * i + j]) <= 1.0 + 1e-12);
            assert_close(rho_f[NS * i + j], rho_f[NS * j + i], 1e-15);
        }
    }
    free(e_it);
    mc_result_free(&res);
    traj_free(tr);
}

/*
 * The filter's tilt against accelerometer bias, known sign: level, heading north at constant
 * speed, the corrected specific force along body x holds δb_x + g·δθ (δ: truth − estimate,
 * pitch θ: the mechanism resolves f_z = −g through the estimated pitch θ − δθ) and along body
 * y δb_y − g·δφ (roll φ), so the velocity errors grow with −(δb_x + g·δθ) and −(δb_y − g·δφ):
 * a straight drive observes only these combinations (g·δθ = −δf), and the filter's P holds
 * ρ(pitch, ba_x) < 0, ρ(roll, ba_y) > 0, the crossed pairs near 0. A 60 s straight cruise at
 * 130 km/h, a white RTK receiver, the seed's MEMS with a 1 mg turn-on accelerometer bias (a
 * prior for the filter to correlate), outage at 50 s, 4 iterations (P barely depends on the
 * noise). Measured ±0.66 and 4e-5; the bounds: |ρ| > 0.5 with its sign, the crossed < 0.05.
 */
static void test_tilt_bias_sign(void **state)
{
    test_drive *f = *state;
    test_drive straight = *f; /* the same directory, another drive */
    char path[256];
    snprintf(straight.drive_csv, sizeof straight.drive_csv, "%s/straight.csv", f->dir);
    assert_int_equal(test_drive_generate_text(f->dir, "straight.yaml",
                                              "name: straight\nfs_hz: 200\nduration_s: 60\n"
                                              "road: {heading_deg: 0}\nspeed: {v0_kmh: 130}\n",
                                              0, straight.drive_csv),
                     0);
    test_drive_scene(&straight, "straight_scene.yaml", path, sizeof path,
                     "imu:\n  gyro: {arw_mdps_rthz: 5, bis_dph: 5}\n"
                     "  accel: {vrw_ug_rthz: 200, bis_ug: 50, turn_on_bias_mg: 1}\n"
                     "navigation: {mode: ekf_gnss}\n"
                     "gnss: {preset: rtk, gm_sigma_h_m: 1e-6, gm_sigma_v_m: 1e-6}\noutage_s: 50\n");
    traj *tr = NULL;
    mc_scene sc;
    mc_result res;
    run_scene(path, 4, &sc, &tr, &res);
    size_t n = 0, nc = 0;
    mc_acc_shape(res.acc, &n, &nc);
    const size_t x0 = nc - MC_GNSS_N_EXTRA;
    double cov_mc[NS * NS], rho_mc[NS * NS], cov_f[NS * NS], rho_f[NS * NS];
    mc_gnss_handover_corr(res.acc, x0, mc_gnss_outage_sample(res.acc, x0), cov_mc, rho_mc, cov_f,
                          rho_f);
    enum { ROLL = 6, PITCH = 7, BA_X = 12, BA_Y = 13 };
    print_message("filter rho: pitch-ba_x %+.4f roll-ba_y %+.4f pitch-ba_y %+.2e roll-ba_x %+.2e\n",
                  rho_f[NS * PITCH + BA_X], rho_f[NS * ROLL + BA_Y], rho_f[NS * PITCH + BA_Y],
                  rho_f[NS * ROLL + BA_X]);
    assert_true(rho_f[NS * PITCH + BA_X] < -0.5);
    assert_true(rho_f[NS * ROLL + BA_Y] > 0.5);
    assert_true(fabs(rho_f[NS * PITCH + BA_Y]) < 0.05 && fabs(rho_f[NS * ROLL + BA_X]) < 0.05);
    mc_result_free(&res);
    traj_free(tr);
}

/*
 * The bridging time, known answer: a free-inertial navigation whose only error after T0 is an
 * initial velocity error δv across a straight path has cross(t) = δv·t since T0, so 3σ passes
 * the margin m at t* = m/(3σ_v); with a hand-over position error c as well, the absolute
 * cross c + δv·t passes it where 9·(var c + 2t·cov(c, δv) + t²·var δv) = m² (its positive
 * root). 400 iterations of δv ~ N(0, 0.03 m/s), c ~ N(0, 0.05 m) + 0.5·δv·(1 s), 1000
 * samples at 100 Hz, the outage at sample 200; σ, var, cov by two passes over the same
 * draws. Expected: the first sample after each crossing, so within one sample (0.01 s)
 * above it; a margin 1 m beyond the window (t* = 11.1 s > 7.99 s): not reached; a margin
 * 0.1 m below the hand-over's own 3σ (about 0.15 m): 0 for the absolute error.
 */
static void test_bridging_known(void **state)
{
    (void)state;
    enum { N_IT = 400, N_S = 1000, K_OUT = 200 };
    const double dt = 0.01;
    mc_acc *acc = mc_acc_new(N_S, N_CHAN);
    double *row = calloc((size_t)N_S * N_CHAN, sizeof *row), v[N_IT], c[N_IT];
    assert_true(acc != NULL && row != NULL);
    ins_rng rng;
    ins_rng_init(&rng, 11, 0, 0);
    for (size_t it = 0; it < N_IT; ++it) {
        v[it] = 0.03 * ins_rng_gauss(&rng);
        c[it] = 0.05 * ins_rng_gauss(&rng) + 0.5 * v[it];
        for (size_t k = 0; k < N_S; ++k) {
            const double t = k < K_OUT ? 0.0 : (double)(k - K_OUT) * dt;
            double *x = row + N_CHAN * k;
            x[MC_CHAN_CROSS] = c[it] + v[it] * t;
            x[X0 + MC_GNSS_X_REL + 1] = v[it] * t;
            x[X0 + MC_GNSS_X_AIDED] = k < K_OUT ? 1.0 : 0.0;
        }
        mc_acc_add(acc, row);
    }
    const double vv = cov2(v, v, N_IT), cc = cov2(c, c, N_IT), cv = cov2(c, v, N_IT);
    mc_gnss_bridge b;
    ins_err e;
    const double m = 0.5, t_rel = m / (3.0 * sqrt(vv));
    const double q = m * m / 9.0, t_abs = (-cv + sqrt(cv * cv - vv * (cc - q))) / vv;
    assert_int_equal(mc_gnss_bridging(acc, 5.0, dt, m, &b, &e), INS_OK);
    print_message("bridging 0.5 m: since T0 %.4f s (t* %.4f), absolute %.4f s (root %.4f)\n",
                  b.since_s, t_rel, b.abs_s, t_abs);
    assert_close(b.t0_s, 5.0 + K_OUT * dt, 1e-12);
    assert_close(b.window_s, (N_S - 1 - K_OUT) * dt, 1e-12);
    assert_true(b.since_s >= t_rel && b.since_s < t_rel + dt + 1e-12);
    assert_true(b.abs_s >= t_abs && b.abs_s < t_abs + dt + 1e-12);
    assert_close(b.cross3_t0_m, 3.0 * sqrt(cc), 1e-12);
    assert_int_equal(mc_gnss_bridging(acc, 5.0, dt, 1.0, &b, &e), INS_OK);
    assert_true(isnan(b.since_s) && isnan(b.abs_s)); /* 1/(3σ_v) = 11 s > the 7.99 s window */
    assert_int_equal(mc_gnss_bridging(acc, 5.0, dt, 0.1, &b, &e), INS_OK);
    assert_close(b.abs_s, 0.0, 0.0); /* the hand-over alone: 3σ ≈ 0.15 m > 0.1 m */
    assert_true(b.since_s > 0.0 && b.since_s < 1.2); /* 0.1/(3·0.03) = 1.1 s */
    free(row);
    mc_acc_free(acc);
}

/* The margin: the key's, else the lane's smaller side, else 0.5 m. */
static void test_margin_source(void **state)
{
    (void)state;
    mc_scene sc;
    memset(&sc, 0, sizeof sc);
    const char *src = NULL;
    assert_close(mc_gnss_margin_m(&sc, &src), 0.5, 0.0);
    assert_string_equal(src, "default");
    sc.lane.on = 1;
    sc.lane.margin_left_m = 0.4;
    sc.lane.margin_right_m = 0.3;
    assert_close(mc_gnss_margin_m(&sc, &src), 0.3, 0.0);
    assert_string_equal(src, "lane");
    sc.gnss.bridging_margin_m = 0.7;
    assert_close(mc_gnss_margin_m(&sc, &src), 0.7, 0.0);
    assert_string_equal(src, "gnss.bridging_margin_m");
}

/*
 * The sweep, known answer: its start at the scene's outage (30 s) is the scene's own run (the
 * same scene, seed, iterations, trajectory: the window 30 .. 40 s is the whole rest), so its
 * 3σ equal the run's at the last sample bit for bit; every window is 10 s (the stop's
 * duration, 40 − 30); the worst is the row of the largest 3σ cross.
 */
static void test_sweep_run(void **state)
{
    test_drive *f = *state;
    char path[256];
    write_scene(f, ", sweep_s: [10, 30, 10]", "", path, sizeof path);
    mc_scene sc;
    traj *tr = NULL;
    mc_result res;
    run_scene(path, 4, &sc, &tr, &res);
    assert_int_equal(mc_gnss_sweep_count(&sc), 3);
    mc_gnss_sweep_row rows[3];
    mc_run_cfg cfg = {.scene = &sc, .tr = tr, .iterations = 4, .seed = 1, .threads = 2};
    ins_err e;
    if (mc_gnss_sweep_run(&cfg, rows, &e) != INS_OK) {
        fail_msg("%s", e.msg);
    }
    size_t n = 0, nc = 0;
    mc_acc_shape(res.acc, &n, &nc);
    const size_t rel = nc - MC_GNSS_N_EXTRA + MC_GNSS_X_REL;
    for (int i = 0; i < 3; ++i) {
        print_message("start %.0f s: 3 sigma along %.4f cross %.4f, since %.4f %.4f m\n",
                      rows[i].start_s, rows[i].along3_m, rows[i].cross3_m, rows[i].since_along3_m,
                      rows[i].since_cross3_m);
        assert_close(rows[i].start_s, 10.0 * (i + 1), 1e-12);
        assert_close(rows[i].end_s - rows[i].start_s, 10.0, 1e-9);
        assert_true(rows[i].cross3_m > 0.0 && rows[i].since_cross3_m > 0.0);
    }
    assert_true(rows[2].along3_m == 3.0 * mc_acc_sigma(res.acc, n - 1, MC_CHAN_ALONG));
    assert_true(rows[2].cross3_m == 3.0 * mc_acc_sigma(res.acc, n - 1, MC_CHAN_CROSS));
    assert_true(rows[2].since_cross3_m == 3.0 * mc_acc_sigma(res.acc, n - 1, rel + 1));
    const size_t w = mc_gnss_sweep_worst(rows, 3);
    for (int i = 0; i < 3; ++i) {
        assert_true(rows[w].cross3_m >= rows[i].cross3_m);
    }
    mc_result_free(&res);
    traj_free(tr);
}

/* A refused sweep: the loader's message holds want. */
static void expect_refused(const test_drive *f, const char *gnss_extra, const char *want)
{
    char path[256];
    write_scene(f, gnss_extra, "", path, sizeof path);
    mc_scene sc;
    traj *tr = NULL;
    ins_err e;
    assert_int_equal(mc_load_inputs(path, NULL, &sc, &tr, NULL, &e), INS_ERR_INPUT);
    assert_null(tr);
    print_message("%s\n", e.msg);
    assert_non_null(strstr(e.msg, want));
}

/* Bad sweeps and margins, at their line (6: the gnss: section). */
static void test_sweep_refused(void **state)
{
    test_drive *f = *state;
    expect_refused(f, ", sweep_s: [10, 40, 10]",
                   "scene.yaml:6: gnss.sweep_s: the last start 40 s and its window of 10 s");
    expect_refused(f, ", sweep_s: [30, 10, 5]", "scene.yaml:6: gnss.sweep_s: [30, 10, 5]");
    expect_refused(f, ", sweep_s: [10, 30]", "scene.yaml:6: gnss.sweep_s: list of 2 values");
    expect_refused(f, ", sweep_s: [1, 2000, 1]", "gnss.sweep_s: [1, 2000, 1]");
    expect_refused(f, ", bridging_margin_m: 0", "scene.yaml:6: gnss.bridging_margin_m: 0");
}

TEST_MAIN_WITH(setup, test_drive_teardown, cmocka_unit_test(test_corr_slots),
               cmocka_unit_test(test_corr_run), cmocka_unit_test(test_tilt_bias_sign),
               cmocka_unit_test(test_bridging_known), cmocka_unit_test(test_margin_source),
               cmocka_unit_test(test_sweep_run), cmocka_unit_test(test_sweep_refused))
