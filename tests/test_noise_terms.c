/*
 * test_noise_terms.c - the wider noise library (ins/ins_noise_terms.h) and
 * its use in the Monte Carlo (redundancy, temperature drift, RRW).
 *
 * Where the expected values come from:
 *  - RRW window variance Var(D) + (i+1)·K²τ0 with
 *    Var(D) = K²τ0·(n−1)(2n−1)/(6n) (independent increments; ins_noise_terms.h);
 *  - quantization: rate (e_{j+1} − e_j)·fs with Var e = Qn²: per-sample
 *    variance 2Qn²fs², Allan √3·Qn/τ (white angle noise, IEEE 952), and with
 *    a pre-period window sample 0 has variance Qn²fs²(1 + (1 + 1/p)² + 1/p²);
 *  - turn-on bias: variance b² without pre-period, exactly 0 with one;
 *  - the ramp: slope·i/fs exactly (eq A.62);
 *  - Monte Carlo: temperature drift's mean cross-track error against eq A.64
 *    (deterministic: one iteration, tolerance 0.1 % for the small-angle and
 *    flat-earth linearisation), RRW position σ against K·g·√(t⁷/252) without
 *    pre-period, and redundancy N = 4 halving σ (seed §A.6), both within
 *    3 Monte-Carlo standard errors (σ̂ has relative SE 1/√(2(N−1))).
 * Sample statistics use 4000 draws: 4 SE of a variance is 4·√(2/4000) = 9 %.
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

#include "ins_allan.h"
#include "ins_closed_form.h"
#include "ins_noise_terms.h"
#include "ins_units.h"
#include "mc_run.h"
#include "test_mc_fixture.h"
#include "test_util.h"

#define SEED 777u
#define DRAWS 4000

static ins_noise_gen *make_gen(ins_noise_cfg *cfg, double fs, size_t pre, size_t nav)
{
    assert_int_equal(
        ins_noise_cfg_init(cfg, fs, (double)(pre + nav) / fs, (double)pre / fs, nav, NULL), INS_OK);
    ins_noise_gen *g = ins_noise_gen_new(cfg, 0, NULL);
    assert_non_null(g);
    return g;
}

typedef void (*add_fn)(ins_noise_gen *, ins_rng *, double, double *);

/* Sample variance over DRAWS draws of window sample i of term fn. */
static double sample_var(ins_noise_gen *g, size_t nav, add_fn fn, double level, size_t i)
{
    double *x = malloc(nav * sizeof *x), s = 0, s2 = 0;
    for (int d = 0; d < DRAWS; d++) {
        ins_rng rng;
        ins_rng_init(&rng, SEED, (uint64_t)d, 42);
        memset(x, 0, nav * sizeof *x);
        fn(g, &rng, level, x);
        s += x[i], s2 += x[i] * x[i];
    }
    free(x);
    return (s2 - s * s / DRAWS) / (DRAWS - 1);
}

static void test_rrw_variance(void **state)
{
    (void)state;
    ins_noise_cfg cfg;
    const double fs = 100.0, k = 1e-4;
    const size_t pre = 1000, nav = 200;
    ins_noise_gen *g = make_gen(&cfg, fs, pre, nav);
    const double s2 = k * k / fs, n = (double)pre;
    const double var_d = s2 * (n - 1.0) * (2.0 * n - 1.0) / (6.0 * n);
    const double tol = 4.0 * sqrt(2.0 / DRAWS);
    assert_rel_close(sample_var(g, nav, ins_noise_add_rrw, k, 0), var_d + s2, tol);
    assert_rel_close(sample_var(g, nav, ins_noise_add_rrw, k, nav - 1), var_d + nav * s2, tol);
    ins_noise_gen_free(g);
    /* no pre-period: (i+1)·K²τ0 */
    g = make_gen(&cfg, fs, 0, nav);
    assert_rel_close(sample_var(g, nav, ins_noise_add_rrw, k, nav - 1), nav * s2, tol);
    ins_noise_gen_free(g);
}

static void test_turn_on(void **state)
{
    (void)state;
    ins_noise_cfg cfg;
    ins_noise_gen *g = make_gen(&cfg, 100.0, 0, 50);
    assert_rel_close(sample_var(g, 50, ins_noise_add_turn_on, 2.0, 7), 4.0,
                     4.0 * sqrt(2.0 / DRAWS));
    double x[50] = {0};
    ins_rng rng;
    ins_rng_init(&rng, SEED, 0, 1);
    ins_noise_add_turn_on(g, &rng, 2.0, x);
    for (int i = 1; i < 50; i++) {
        assert_true(x[i] == x[0]); /* a constant */
    }
    ins_noise_gen_free(g);
    g = make_gen(&cfg, 100.0, 10, 50);
    memset(x, 0, sizeof x);
    ins_noise_add_turn_on(g, &rng, 2.0, x);
    for (int i = 0; i < 50; i++) {
        assert_true(x[i] == 0.0); /* removed by the pre-period, exactly */
    }
    ins_noise_gen_free(g);
}

static void test_quant(void **state)
{
    (void)state;
    ins_noise_cfg cfg;
    const double fs = 100.0, qn = 1e-5, tol = 4.0 * sqrt(2.0 / DRAWS);
    const size_t p = 20;
    ins_noise_gen *g = make_gen(&cfg, fs, p, 10);
    const double r = 1.0 + 1.0 / p;
    assert_rel_close(sample_var(g, 10, ins_noise_add_quant, qn, 0),
                     qn * qn * fs * fs * (1.0 + r * r + 1.0 / (p * p)), tol);
    ins_noise_gen_free(g);
    /* Allan √3·Qn/τ on a long record (no pre-period), within 2 × the 68 % interval */
    const size_t n = (size_t)1 << 18;
    g = make_gen(&cfg, fs, 0, n);
    double *x = calloc(n, sizeof *x);
    ins_rng rng;
    ins_rng_init(&rng, SEED, 0, 3);
    ins_noise_add_quant(g, &rng, qn, x);
    const size_t m[4] = {1, 4, 16, 64};
    ins_allan_point pt[4];
    assert_int_equal(ins_allan_curve(x, n, fs, m, 4, 1, 0.683, pt, NULL), INS_OK);
    for (int i = 0; i < 4; i++) {
        assert_close(pt[i].adev, sqrt(3.0) * qn / pt[i].tau_s, 2.0 * (pt[i].ci_hi - pt[i].ci_lo));
        assert_int_equal(pt[i].noise, INS_ALLAN_WHITE_ANGLE);
    }
    free(x);
    ins_noise_gen_free(g);
}

static void test_ramp(void **state)
{
    (void)state;
    ins_noise_cfg cfg;
    ins_noise_gen *g = make_gen(&cfg, 200.0, 5, 100);
    double x[100] = {0};
    ins_noise_add_ramp(g, NULL, 0.3, x);
    for (int i = 0; i < 100; i++) {
        assert_close(x[i], 0.3 * i / 200.0, 1e-16);
    }
    ins_noise_gen_free(g);
}

/* ---- Monte Carlo ---- */

static mc_scene quiet_scene(void)
{
    return quiet_scene_named("test_noise_terms", 1, 99);
}

/* σ of channel ch at the last sample from an MC of `it` iterations. */
static double mc_sigma(const mc_scene *s, const traj *tr, long it, int ch, double *mean)
{
    mc_run_cfg cfg = {.scene = s,
                      .tr = tr,
                      .iterations = it,
                      .seed = s->seed,
                      .threads = 2,
                      .progress = 0,
                      .nav = NULL};
    mc_result res = {0};
    ins_err e;
    assert_int_equal(mc_run(&cfg, &res, &e), INS_OK);
    const double *mu, *m2;
    mc_acc_moments(res.acc, &mu, &m2);
    size_t idx = (tr->n - 1) * MC_N_CHAN + (size_t)ch;
    double sd = sqrt(m2[idx] / (double)(it - 1));
    if (mean) {
        *mean = mu[idx];
    }
    mc_result_free(&res);
    return sd;
}

/*
 * Gyro x drift k_T·ΔT (0.001 dps/K, 5 K over 10 s, seed A.66): roll error →
 * cross-track (east for heading north) position of +k_T·ΔT·g·t⁴/(24 T_end)
 * (A.64; a positive roll tilts the specific force to +y, i.e. east).
 */
static void test_temperature_drift(void **state)
{
    (void)state;
    traj *tr = stationary();
    mc_scene s = quiet_scene();
    s.imu.value[INS_SENSOR_GYRO][INS_KIND_TEMP][0] = 0.001 * INS_RAD_PER_DEG;
    s.imu.delta_temp_k = 5.0;
    double *err = malloc(tr->n * MC_N_CHAN * sizeof *err);
    mc_run_cfg cfg = {.scene = &s,
                      .tr = tr,
                      .iterations = 1,
                      .seed = s.seed,
                      .threads = 1,
                      .progress = 0,
                      .nav = NULL};
    assert_int_equal(mc_iteration_errors(&cfg, 0, err, NULL), INS_OK);
    double want = ins_cf_temp_drift_position(s.imu.value[INS_SENSOR_GYRO][INS_KIND_TEMP][0], 5.0,
                                             T_NAV_S, G, T_NAV_S);
    double got = err[(tr->n - 1) * MC_N_CHAN + MC_CHAN_EAST];
    print_message("temperature drift: east %.6g m, A.64 %.6g m\n", got, want);
    assert_rel_close(fabs(got), want, 1e-3);
    free(err);
    traj_free(tr);
}

/* RRW on gyro x, no pre-period: σ_east(10 s) = K·g·√(t⁷/252) within 3 SE (2000 it.). */
static void test_rrw_position(void **state)
{
    (void)state;
    traj *tr = stationary();
    mc_scene s = quiet_scene();
    s.pre_period_s = 0.0;
    s.imu.value[INS_SENSOR_GYRO][INS_KIND_RRW][0] =
        50e-6 * INS_RAD_PER_DEG * 100.0; /* 5 mdps/√s: visible in 10 s */
    const long it = 2000;
    double sd = mc_sigma(&s, tr, it, MC_CHAN_EAST, NULL);
    double want = ins_cf_rrw_position(s.imu.value[INS_SENSOR_GYRO][INS_KIND_RRW][0], G, T_NAV_S);
    print_message("RRW: MC %.6g m, closed form %.6g m\n", sd, want);
    assert_rel_close(sd, want, 3.0 / sqrt(2.0 * (it - 1)));
    traj_free(tr);
}

/*
 * Redundancy: 4 sensors with ARW + BIS on gyro x; σ_east(10 s) of N = 4
 * over σ of N = 1 is 1/2 (seed §A.6, √N law) within the combined 3 SE of
 * the two estimates, 3·√2/√(2(N−1)) = 6.7 % for 2000 iterations, so a 10 %
 * error fails (copies 1-3 draw their own streams; copy 0 shares N = 1's
 * stream, which correlates the two positively and only makes this bound
 * conservative). A 40 s record with a 20 s pre-period (as test_mc.c's
 * full_scene) keeps the 1/f FFTs short: the √N law does not depend on the
 * record geometry.
 */
static void test_redundancy(void **state)
{
    (void)state;
    traj *tr = stationary();
    mc_scene s = quiet_scene();
    s.record_s = 40.0;
    s.pre_period_s = 20.0;
    s.imu.value[INS_SENSOR_GYRO][INS_KIND_WHITE][0] = 5.0 * INS_RAD_RTS_PER_MDPS_RTHZ;
    s.imu.value[INS_SENSOR_GYRO][INS_KIND_BIS][0] = 5.0 * INS_RADPS_PER_DPH;
    const long it = 2000;
    double one = mc_sigma(&s, tr, it, MC_CHAN_EAST, NULL);
    s.imu.redundancy = 4;
    double four = mc_sigma(&s, tr, it, MC_CHAN_EAST, NULL);
    print_message("redundancy 4: sigma ratio %.4f (expected 0.5)\n", four / one);
    assert_rel_close(four / one, 0.5, 3.0 * sqrt(2.0) / sqrt(2.0 * (it - 1)));
    traj_free(tr);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rrw_variance),
        cmocka_unit_test(test_turn_on),
        cmocka_unit_test(test_quant),
        cmocka_unit_test(test_ramp),
        cmocka_unit_test(test_temperature_drift),
        cmocka_unit_test(test_rrw_position),
        cmocka_unit_test(test_redundancy),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
