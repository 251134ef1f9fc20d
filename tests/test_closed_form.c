/*
 * test_closed_form.c - the closed-form predictions against independent
 * computations: brute-force sums of the discrete integrals of seed §A.1 and
 * the definitions of the terms.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "ins_closed_form.h"
#include "ins_noise_kinds.h"
#include "ins_units.h"
#include "test_main.h"
#include "test_util.h"

/*
 * Seed eqs A.1-A.3: w3[N] = τ0 Σ w2, w2 = τ0 Σ w1, w1 = τ0 Σ w with white
 * samples of variance σw² = Q²/τ0. The weight of sample k in w3[N] is τ0³
 * times the number of index pairs k <= i <= j <= N, counted here by explicit
 * loops, so Var(w3) = σw²·Σ_k weight_k². Eq 2.23 (with g = 1) must equal its
 * square root to 1e-12 relative (rounding of ~10^4 terms).
 */
static double brute_force_triple_sum(size_t n, double tau0, double q)
{
    double var = 0.0;
    for (size_t k = 1; k <= n; ++k) {
        double pairs = 0.0;
        for (size_t i = k; i <= n; ++i) {
            pairs += (double)(n - i + 1); /* j = i..n */
        }
        const double w = tau0 * tau0 * tau0 * pairs;
        var += w * w * q * q / tau0;
    }
    return sqrt(var);
}

static void test_arw_position_discrete(void **state)
{
    (void)state;
    const double q = 5.0 * INS_RAD_RTS_PER_MDPS_RTHZ;
    const size_t ns[] = {1, 2, 7, 100, 2000};
    const double taus[] = {0.005, 0.01, 0.1};
    for (size_t i = 0; i < sizeof ns / sizeof ns[0]; ++i) {
        for (size_t j = 0; j < sizeof taus / sizeof taus[0]; ++j) {
            const double t = (double)ns[i] * taus[j];
            const double ref = brute_force_triple_sum(ns[i], taus[j], q);
            assert_rel_close(ins_cf_arw_position(q, 1.0, t, taus[j]), ref, 1e-12);
        }
    }
    /* continuous limit: q·g·√(t⁵/20) */
    assert_rel_close(ins_cf_arw_position(q, 9.81, 10.0, 0.0), q * 9.81 * sqrt(1e5 / 20.0), 1e-15);
}

/*
 * VRW: position = τ0 Σ τ0 Σ n with σn² = N²/τ0: weight of sample k is
 * τ0²·(N−k+1), Var = N²τ0³ Σ m² → N²t³/3 as τ0 → 0; the relative difference
 * is (3/2)(τ0/t) + O((τ0/t)²), so at t/τ0 = 2000 it is below 1e-3.
 */
static void test_vrw_position_limit(void **state)
{
    (void)state;
    const double nv = 200.0 * INS_MPS_RTS_PER_UG_RTHZ, tau0 = 0.005;
    const size_t n = 2000;
    double var = 0.0;
    for (size_t m = 1; m <= n; ++m) {
        const double w = tau0 * tau0 * (double)m;
        var += w * w * nv * nv / tau0;
    }
    const double t = (double)n * tau0;
    assert_rel_close(ins_cf_vrw_position(nv, t), sqrt(var), 1e-3);
    assert_rel_close(ins_cf_vrw_position(nv, t), nv * sqrt(t * t * t / 3.0), 1e-15);
}

/* Definitions: BIS angle B·t and position B·g·t³/6 with B = σ_BIS/0.664
 * (seed eqs 2.12, 2.22, A.42); the accelerometer analogue B·t²/2; the
 * pre-period offset q/√T_pre. Tolerances: a few ulp. */
static void test_definitions(void **state)
{
    (void)state;
    const double s = 5.0 * INS_RADPS_PER_DPH, b = s / sqrt(2.0 * log(2.0) / INS_PI);
    assert_rel_close(ins_cf_bis_angle(s, 10.0), b * 10.0, 4e-16);
    assert_rel_close(ins_cf_bis_position(s, 9.81, 10.0), b * 9.81 * 1000.0 / 6.0, 4e-16);
    const double sa = 50.0 * INS_MPS2_PER_UG, ba = sa / sqrt(2.0 * log(2.0) / INS_PI);
    assert_rel_close(ins_cf_accel_bis_position(sa, 20.0), ba * 200.0, 4e-16);
    assert_rel_close(ins_cf_white_offset_sigma(2.0, 180.0), 2.0 / sqrt(180.0), 4e-16);
    assert_true(ins_cf_white_offset_sigma(2.0, 0.0) == 0.0);
    /* the seed's memory aid (§2.3.1): 1 mdps/√Hz ARW and 1 dph BIS give
     * roughly the same position error after 10 s (within a factor 1.5) */
    const double arw = ins_cf_arw_position(INS_RAD_RTS_PER_MDPS_RTHZ, 9.81, 10.0, 0.0);
    const double bis = ins_cf_bis_position(INS_RADPS_PER_DPH, 9.81, 10.0);
    assert_true(arw / bis > 1.0 / 1.5 && arw / bis < 1.5);
}

/* The along/cross/down mapping of ins_imu_model_cf_position: each single term
 * lands on its axis only and equals its own formula; all terms add as RSS. */
static void test_axis_mapping(void **state)
{
    (void)state;
    const double t = 10.0, tau0 = 0.005, g = 9.81;
    ins_imu_model z, s;
    memset(&z, 0, sizeof z);
    double sig[3];
    s = z;
    s.value[INS_SENSOR_GYRO][INS_KIND_WHITE][0] = 1e-4;
    ins_imu_model_cf_position(&s, g, t, tau0, sig);
    assert_true(sig[0] == 0.0 && sig[2] == 0.0);
    assert_rel_close(sig[1], ins_cf_arw_position(1e-4, g, t, tau0), 1e-15);
    s = z;
    s.value[INS_SENSOR_GYRO][INS_KIND_BIS][1] = 2e-5;
    ins_imu_model_cf_position(&s, g, t, tau0, sig);
    assert_true(sig[1] == 0.0 && sig[2] == 0.0);
    assert_rel_close(sig[0], ins_cf_bis_position(2e-5, g, t), 1e-15);
    s = z;
    s.value[INS_SENSOR_ACCEL][INS_KIND_WHITE][2] = 1e-3;
    s.value[INS_SENSOR_ACCEL][INS_KIND_BIS][2] = 4e-4;
    ins_imu_model_cf_position(&s, g, t, tau0, sig);
    assert_true(sig[0] == 0.0 && sig[1] == 0.0);
    assert_rel_close(
        sig[2], hypot(ins_cf_vrw_position(1e-3, t), ins_cf_accel_bis_position(4e-4, t)), 1e-15);
    /* gravity off: gyro terms vanish */
    s = z;
    s.value[INS_SENSOR_GYRO][INS_KIND_WHITE][0] = 1e-4;
    s.value[INS_SENSOR_GYRO][INS_KIND_BIS][1] = 1e-4;
    ins_imu_model_cf_position(&s, 0.0, t, tau0, sig);
    assert_true(sig[0] == 0.0 && sig[1] == 0.0 && sig[2] == 0.0);
}

/*
 * The rough 3σ tilt (seed eqs 2.21, A.42) by hand: ARW alone, Q = 2e-3
 * rad/√s on x after 100 s: 3·Q·√t = 0.06 rad; BIS alone, σ_BIS =
 * 0.6643·1e-4 rad/s on y (B = 1e-4 rad/s): 3·B·t = 0.03 rad; both on one
 * axis: 3·√(Q²t + (Bt)²); the z gyro (heading) does not tilt and is not
 * counted, however large; the worse of x and y is taken.
 */
static void test_tilt_3sigma(void **state)
{
    (void)state;
    struct {
        double gyro_arw_rad_rts[3], gyro_bis_radps[3];
    } s;
    memset(&s, 0, sizeof s);
    s.gyro_arw_rad_rts[2] = 1.0;
    s.gyro_bis_radps[2] = 1.0;
    assert_true(ins_cf_tilt_3sigma_rad(s.gyro_arw_rad_rts, s.gyro_bis_radps, 100.0) == 0.0);
    s.gyro_arw_rad_rts[0] = 2e-3;
    assert_close(ins_cf_tilt_3sigma_rad(s.gyro_arw_rad_rts, s.gyro_bis_radps, 100.0), 0.06, 1e-15);
    s.gyro_bis_radps[1] = INS_BIS_FLOOR_PER_B * 1e-4;
    assert_close(ins_cf_tilt_3sigma_rad(s.gyro_arw_rad_rts, s.gyro_bis_radps, 100.0), 0.06,
                 1e-15); /* x is the worse */
    s.gyro_arw_rad_rts[0] = 0.0;
    assert_close(ins_cf_tilt_3sigma_rad(s.gyro_arw_rad_rts, s.gyro_bis_radps, 100.0), 0.03, 1e-15);
    s.gyro_arw_rad_rts[1] = 2e-3;
    assert_close(ins_cf_tilt_3sigma_rad(s.gyro_arw_rad_rts, s.gyro_bis_radps, 100.0),
                 3.0 * sqrt(4e-6 * 100.0 + 1e-4), 1e-15);
}

/*
 * The braking closed forms against an independent integration: the error
 * chain of each, stepped by explicit Euler sums at 1 µs (a constant
 * acceleration error c·a integrated twice; a roll rate G·a integrated to a
 * tilt, g·tilt integrated twice). Euler sums of polynomial integrands
 * converge as O(h): at h = 1e-6 s over 10 s the relative error is < 1e-5,
 * the tolerance used.
 */
static void test_braking(void **state)
{
    (void)state;
    const double c = 1e-3, a = 3.8, gs = 2.4e-4, g = 9.81, t_end = 10.0, h = 1e-6;
    double v = 0.0, p = 0.0, tilt = 0.0, vy = 0.0, py = 0.0;
    for (long i = 0; i < (long)(t_end / h + 0.5); ++i) {
        p += v * h;
        v += c * a * h;
        py += vy * h;
        vy += g * tilt * h;
        tilt += gs * a * h;
    }
    assert_close(ins_cf_braking_linear(c, a, t_end), p, 1e-5 * p);
    assert_close(ins_cf_braking_gsens(gs, a, g, t_end), py, 1e-5 * py);
}

TEST_MAIN(cmocka_unit_test(test_arw_position_discrete), cmocka_unit_test(test_vrw_position_limit),
          cmocka_unit_test(test_definitions), cmocka_unit_test(test_axis_mapping),
          cmocka_unit_test(test_tilt_3sigma), cmocka_unit_test(test_braking))
