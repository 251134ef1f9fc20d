/*
 * test_pink_filter.c - the fast 1/f generator (ins/ins_pink_filter.h)
 * against the FFT reference (ins/ins_noise.h), seed eq A.37 over a sweep of
 * record lengths, and the integrated 1/f angle against seed eq A.61.
 *
 * Where the expected values come from (derivations: ins/PINK.md):
 *  - FFT reference, exact: a linear functional Σ_j w_j x_j of a record has
 *    variance Σ_k v_k |W_k|² (W = DFT of w, v_k = ins_noise_pink_bin_variance;
 *    the idea of bis_exact_sigma in test_mc.c), its Allan variance is the
 *    ins/NOISE.md sum, its record variance Σ_k v_k;
 *  - filter bank, exact: autocovariance B²·Σ_i s_i²·a_i^|d| (sections from
 *    ins_pink_filter_section), so Var Σ w_j x_j = B²Σ_i s_i²Σ_{j,l} w_j w_l
 *    a_i^|j−l|, summed in O(M) per section by a recursion;
 *  - seed eq A.37 (record variance) and eq A.61 (integrated 1/f angle), with
 *    the γ excess of a discrete spectrum (ins/NOISE.md, ins/PINK.md).
 * Monte-Carlo checks use fixed seeds and tolerances of a stated number of
 * standard errors: σ̂ of a zero-mean Gaussian from R draws has relative SE
 * 1/√(2R); means of other statistics use their sample SE.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cmocka.h>
#include <fftw3.h>

#include "ins_allan.h"
#include "ins_noise.h"
#include "ins_pink_filter.h"
#include "ins_rng.h"
#include "ins_units.h"
#include "test_main.h"
#include "test_util.h"

#define EULER_GAMMA 0.57721566490153286061
/* σ_BIS = 5 dph (seed Table 2.2), B = σ_BIS/0.664 (eq 2.12). */
#define SIGMA_BIS_RADPS (5.0 * INS_RADPS_PER_DPH)
#define B_RADPS (SIGMA_BIS_RADPS / INS_BIS_FLOOR_PER_B)
/* The brief's reference geometry: 540 s record at 200 Hz (108000 samples), 180 s pre-period. */
#define FS_HZ 200.0
#define T_REC_S 540.0
#define T_PRE_S 180.0

static ins_noise_cfg make_cfg(double fs, double t_rec, double t_pre, size_t nav)
{
    ins_noise_cfg cfg;
    ins_err e;
    assert_int_equal(ins_noise_cfg_init(&cfg, fs, t_rec, t_pre, nav, &e), INS_OK);
    return cfg;
}

/* ---- exact second moments ---- */

/* Σ_k v_k |W_k|² for weights w[0..M) over the record (FFT reference, exact). */
static double fft_exact_var(const ins_noise_cfg *cfg, double b, const double *w)
{
    const size_t m = cfg->record_samples;
    double *x = fftw_malloc(m * sizeof *x);
    fftw_complex *wk = fftw_malloc((m / 2 + 1) * sizeof *wk);
    assert_non_null(x);
    assert_non_null(wk);
    fftw_plan p = fftw_plan_dft_r2c_1d((int)m, x, wk, FFTW_ESTIMATE);
    memcpy(x, w, m * sizeof *x);
    fftw_execute(p);
    double var = 0.0;
    for (size_t k = 1; k <= m / 2; k++) {
        var += ins_noise_pink_bin_variance(cfg, b, k) * (wk[k][0] * wk[k][0] + wk[k][1] * wk[k][1]);
    }
    fftw_destroy_plan(p);
    fftw_free(x);
    fftw_free(wk);
    return var;
}

/* Σ_{j,l} w_j w_l a^|j−l| over w[0..n): Σ w_j² + 2Σ_j w_j h_j, h_j = a(h_{j−1} + w_{j−1}). */
static double ar1_quad(const double *w, size_t n, double a)
{
    double s = 0.0, h = 0.0;
    for (size_t j = 0; j < n; j++) {
        if (j > 0) {
            h = a * (h + w[j - 1]);
        }
        s += w[j] * w[j] + 2.0 * w[j] * h;
    }
    return s;
}

/* Var Σ_j w_j x_j of the filter bank (exact, stationary sections). */
static double bank_exact_var(const ins_pink_filter *pf, double b, const double *w, size_t n)
{
    double var = 0.0;
    for (size_t i = 0; i < ins_pink_filter_sections(pf); i++) {
        double a, tau, s2;
        assert_int_equal(ins_pink_filter_section(pf, i, &a, &tau, &s2), INS_OK);
        var += b * b * s2 * ar1_quad(w, n, a);
    }
    return var;
}

/* Stationary variance of the bank: B²Σ s_i². */
static double bank_total_var(const ins_pink_filter *pf, double b)
{
    double v = 0.0;
    for (size_t i = 0; i < ins_pink_filter_sections(pf); i++) {
        double a, tau, s2;
        assert_int_equal(ins_pink_filter_section(pf, i, &a, &tau, &s2), INS_OK);
        v += b * b * s2;
    }
    return v;
}

/*
 * Integrated-angle weights over the record: θ(k) = τ0·Σ_{j<k}(x_{n_pre+j} − pre-mean)
 * (rectangle rule), w zero elsewhere. w has record_samples entries.
 */
static void angle_weights(const ins_noise_cfg *cfg, size_t k, double *w)
{
    const double tau0 = 1.0 / cfg->fs_hz;
    memset(w, 0, cfg->record_samples * sizeof *w);
    for (size_t j = 0; j < k; j++) {
        w[cfg->pre_samples + j] = tau0;
    }
    for (size_t j = 0; j < cfg->pre_samples; j++) {
        w[j] = -(double)k * tau0 / (double)cfg->pre_samples;
    }
}

/* Allan weights at cluster m: (ȳ2 − ȳ1)/√2 over samples [0, 2m); AVAR = Var Σ w x. */
static void allan_weights(size_t m, size_t n, double *w)
{
    memset(w, 0, n * sizeof *w);
    for (size_t j = 0; j < m; j++) {
        w[j] = -1.0 / ((double)m * sqrt(2.0));
        w[j + m] = 1.0 / ((double)m * sqrt(2.0));
    }
}

/* FFT reference record variance Σ_k v_k (its record mean is exactly zero). */
static double fft_record_var(const ins_noise_cfg *cfg, double b)
{
    double v = 0.0;
    for (size_t k = 1; k <= cfg->record_samples / 2; k++) {
        v += ins_noise_pink_bin_variance(cfg, b, k);
    }
    return v;
}

/* Bank record variance about its own mean: B²Σs_i² − Var(x̄) (A.37: "mean removed"). */
static double bank_record_var(const ins_pink_filter *pf, const ins_noise_cfg *cfg, double b)
{
    const size_t m = cfg->record_samples;
    double *w = malloc(m * sizeof *w);
    assert_non_null(w);
    for (size_t j = 0; j < m; j++) {
        w[j] = 1.0 / (double)m;
    }
    double v = bank_total_var(pf, b) - bank_exact_var(pf, b, w, m);
    free(w);
    return v;
}

/*
 * Design check, deterministic (no random numbers): at the reference geometry
 * the bank's exact integrated-angle σ at 10 s and 20 s after the pre-period
 * subtraction, its Allan deviation over τ = 0.04 .. 41 s, and its record
 * variance (mean removed) are within 3 % of the FFT reference's exact values
 * (the requirement). Also at two other geometries that keep
 * pre-period + window within half the record (ins/PINK.md states that bound).
 */
static void test_design_matches_fft(void **state)
{
    (void)state;
    static const double geo[][3] = {
        {FS_HZ, T_REC_S, T_PRE_S}, {100.0, 540.0, 60.0}, {200.0, 1080.0, 180.0}};
    for (size_t g = 0; g < sizeof geo / sizeof geo[0]; g++) {
        const double fs = geo[g][0];
        ins_noise_cfg cfg = make_cfg(fs, geo[g][1], geo[g][2], (size_t)(20.0 * fs));
        ins_pink_filter *pf = ins_pink_filter_new(&cfg, NULL);
        assert_non_null(pf);
        const size_t m = cfg.record_samples;
        double *w = malloc(m * sizeof *w);
        assert_non_null(w);
        for (int t = 10; t <= 20; t += 10) {
            angle_weights(&cfg, (size_t)(t * fs), w);
            double r = sqrt(bank_exact_var(pf, B_RADPS, w, m) / fft_exact_var(&cfg, B_RADPS, w));
            print_message("  %g Hz, %g/%g s: angle sigma at %d s, bank/FFT %.4f\n", fs, geo[g][1],
                          geo[g][2], t, r);
            assert_rel_close(r, 1.0, 0.03);
        }
        for (size_t c = 8; 2 * c <= m / 16; c *= 4) {
            allan_weights(c, m, w);
            double r =
                sqrt(bank_exact_var(pf, B_RADPS, w, 2 * c) / fft_exact_var(&cfg, B_RADPS, w));
            assert_rel_close(r, 1.0, 0.03);
        }
        double rv = bank_record_var(pf, &cfg, B_RADPS) / fft_record_var(&cfg, B_RADPS);
        print_message("  record variance bank/FFT %.4f, %zu sections\n", rv,
                      ins_pink_filter_sections(pf));
        assert_rel_close(rv, 1.0, 0.03);
        free(w);
        ins_pink_filter_free(pf);
    }
}

/* ---- Monte Carlo: the generator against its exact statistics ---- */

/* CPU time of this process (s): the machine may be loaded; the test is single-threaded. */
static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/*
 * Integrated angle at 10 s and 20 s, R = 3000 windows of the filter at the
 * reference geometry: σ̂ within 3 SE (3/√(2R) = 3.9 %) of the bank's exact σ
 * and of the FFT reference's exact σ (the design gap is 0.2 %, far inside),
 * so a 10 % error of either fails. Also times both generators per iteration
 * (window of 20 s; the FFT draws the whole 108000-sample record).
 */
static void test_mc_angle_and_speed(void **state)
{
    (void)state;
    enum { R = 3000, R_FFT = 100 };
    ins_noise_cfg cfg = make_cfg(FS_HZ, T_REC_S, T_PRE_S, (size_t)(20.0 * FS_HZ));
    ins_pink_filter *pf = ins_pink_filter_new(&cfg, NULL);
    ins_noise_gen *gen = ins_noise_gen_new(&cfg, 1, NULL);
    assert_non_null(pf);
    assert_non_null(gen);
    const size_t n = cfg.nav_samples, k10 = (size_t)(10.0 * FS_HZ);
    double *x = malloc(n * sizeof *x);
    double *w = malloc(cfg.record_samples * sizeof *w);
    assert_non_null(x);
    assert_non_null(w);
    double ss10 = 0.0, ss20 = 0.0;
    const double t0 = now_s();
    for (int r = 0; r < R; r++) {
        ins_rng rng;
        ins_rng_init(&rng, 5, (uint64_t)r, ins_rng_stream_id(INS_SENSOR_GYRO, 0, INS_SOURCE_BIS));
        memset(x, 0, n * sizeof *x);
        ins_pink_filter_add(pf, &rng, B_RADPS, x);
        double th = 0.0;
        for (size_t j = 0; j < n; j++) {
            th += x[j] / FS_HZ;
            if (j + 1 == k10) {
                ss10 += th * th;
            }
        }
        ss20 += th * th;
    }
    const double t_filter = (now_s() - t0) / R;
    const double t1 = now_s();
    for (int r = 0; r < R_FFT; r++) {
        ins_rng rng;
        ins_rng_init(&rng, 6, (uint64_t)r, ins_rng_stream_id(INS_SENSOR_GYRO, 0, INS_SOURCE_BIS));
        memset(x, 0, n * sizeof *x);
        assert_int_equal(ins_noise_add_pink(gen, &rng, B_RADPS, x), INS_OK);
    }
    const double t_fft = (now_s() - t1) / R_FFT;
    print_message("  per iteration: filter %.3g ms, FFT %.3g ms: speed-up %.1fx\n", 1e3 * t_filter,
                  1e3 * t_fft, t_fft / t_filter);
    const double tol = 3.0 / sqrt(2.0 * R);
    const double ss[2] = {ss10, ss20};
    for (int i = 0; i < 2; i++) {
        angle_weights(&cfg, (i + 1) * k10, w);
        const double bank = sqrt(bank_exact_var(pf, B_RADPS, w, cfg.record_samples));
        const double fft = sqrt(fft_exact_var(&cfg, B_RADPS, w));
        const double mc = sqrt(ss[i] / R);
        print_message("  angle at %d s: MC %.5g, bank exact %.5g, FFT exact %.5g rad\n",
                      10 * (i + 1), mc, bank, fft);
        assert_rel_close(mc, bank, tol);
        assert_rel_close(mc, fft, tol);
    }
    free(x);
    free(w);
    ins_noise_gen_free(gen);
    ins_pink_filter_free(pf);
}

/*
 * Allan floor and record variance of long filter records (no pre-period:
 * the whole record is the window), 2^17 samples at 100 Hz, 24 records:
 * the mean Allan variance at τ = 0.64, 2.56, 10.24 s within 4 sample SE of
 * the FFT reference's exact Allan variance (ins/NOISE.md) and within 3 % + 4 SE
 * of σ_BIS² (eq 2.12); the mean record variance (mean removed) within 4 SE
 * of the bank's exact value, and that within 3 % of the FFT's Σv_k (checked
 * deterministically above). The SEs come from the spread over the records.
 */
static void test_mc_allan_floor_and_record(void **state)
{
    (void)state;
    enum { R = 24, N_TAU = 3 };
    const double fs = 100.0;
    const size_t m = (size_t)1 << 17;
    ins_noise_cfg cfg = make_cfg(fs, (double)m / fs, 0.0, m);
    ins_pink_filter *pf = ins_pink_filter_new(&cfg, NULL);
    assert_non_null(pf);
    double *x = malloc(m * sizeof *x);
    assert_non_null(x);
    static const size_t cl[N_TAU] = {64, 256, 1024};
    double s[N_TAU] = {0}, s2[N_TAU] = {0}, rv = 0.0, rv2 = 0.0;
    for (int r = 0; r < R; r++) {
        ins_rng rng;
        ins_rng_init(&rng, 7, (uint64_t)r, ins_rng_stream_id(INS_SENSOR_ACCEL, 2, INS_SOURCE_BIS));
        memset(x, 0, m * sizeof *x);
        ins_pink_filter_add(pf, &rng, B_RADPS, x);
        for (int i = 0; i < N_TAU; i++) {
            double a = ins_allan_overlapping(x, m, fs, cl[i]);
            s[i] += a * a;
            s2[i] += a * a * a * a;
        }
        double mean = 0.0, sq = 0.0;
        for (size_t j = 0; j < m; j++) {
            mean += x[j];
        }
        mean /= (double)m;
        for (size_t j = 0; j < m; j++) {
            sq += (x[j] - mean) * (x[j] - mean);
        }
        rv += sq / (double)m;
        rv2 += (sq / (double)m) * (sq / (double)m);
    }
    double *w = malloc(m * sizeof *w);
    assert_non_null(w);
    for (int i = 0; i < N_TAU; i++) {
        const double mean = s[i] / R, se = sqrt((s2[i] / R - mean * mean) / (R - 1));
        allan_weights(cl[i], m, w);
        const double fft = fft_exact_var(&cfg, B_RADPS, w);
        print_message(
            "  Allan tau %.2f s: MC %.5g (SE %.2g %%), FFT exact %.5g, sigma_BIS^2 %.5g\n",
            (double)cl[i] / fs, mean, 100.0 * se / mean, fft, SIGMA_BIS_RADPS * SIGMA_BIS_RADPS);
        assert_close(mean, fft, 4.0 * se);
        assert_close(mean, SIGMA_BIS_RADPS * SIGMA_BIS_RADPS,
                     0.03 * SIGMA_BIS_RADPS * SIGMA_BIS_RADPS + 4.0 * se);
    }
    const double rv_mean = rv / R, rv_se = sqrt((rv2 / R - rv_mean * rv_mean) / (R - 1));
    const double bank = bank_record_var(pf, &cfg, B_RADPS);
    print_message("  record variance: MC %.5g (SE %.2g %%), bank exact %.5g, FFT %.5g\n", rv_mean,
                  100.0 * rv_se / rv_mean, bank, fft_record_var(&cfg, B_RADPS));
    assert_close(rv_mean, bank, 4.0 * rv_se);
    free(w);
    free(x);
    ins_pink_filter_free(pf);
}

/*
 * Eight decades and more (the stress band): 1000 Hz, a 10^5 s record
 * (f_lo = 10^-6 Hz to 500 Hz, 8.7 decades), 180 s pre-period, 10 s window.
 * The longest section has τ ≈ 5·10^4 s = 5·10^7 samples, 1 − a ≈ 2·10^-8:
 * forward Euler or closed forms in 1 − a would be visibly wrong there. The
 * MC angle σ at 10 s (R = 600, 3 SE = 8.7 %) matches the bank's exact σ.
 */
static void test_mc_wide_band(void **state)
{
    (void)state;
    enum { R = 600 };
    const double fs = 1000.0;
    ins_noise_cfg cfg = make_cfg(fs, 1e5, 180.0, (size_t)(10.0 * fs));
    ins_pink_filter *pf = ins_pink_filter_new(&cfg, NULL);
    assert_non_null(pf);
    assert_true(ins_pink_filter_sections(pf) >= 9);
    const size_t n = cfg.nav_samples, span = cfg.pre_samples + n;
    double *x = malloc(n * sizeof *x), *w = malloc(span * sizeof *w);
    assert_non_null(x);
    assert_non_null(w);
    double ss = 0.0;
    for (int r = 0; r < R; r++) {
        ins_rng rng;
        ins_rng_init(&rng, 8, (uint64_t)r, ins_rng_stream_id(INS_SENSOR_GYRO, 1, INS_SOURCE_BIS));
        memset(x, 0, n * sizeof *x);
        ins_pink_filter_add(pf, &rng, B_RADPS, x);
        double th = 0.0;
        for (size_t j = 0; j < n; j++) {
            th += x[j] / fs;
        }
        ss += th * th;
    }
    for (size_t j = 0; j < span; j++) {
        w[j] = j < cfg.pre_samples ? -(double)n / fs / (double)cfg.pre_samples : 1.0 / fs;
    }
    const double exact = sqrt(bank_exact_var(pf, B_RADPS, w, span));
    print_message("  8.7 decades: angle at 10 s MC %.5g, exact %.5g rad\n", sqrt(ss / R), exact);
    assert_rel_close(sqrt(ss / R), exact, 3.0 / sqrt(2.0 * R));
    free(x);
    free(w);
    ins_pink_filter_free(pf);
}

/* ---- the innovations form of the window (ins/PINK.md) ---- */

/*
 * Exactness of the representation, deterministic (no statistics): at the
 * reference rate and record (K from the design) with a short window
 * (n_nav = 60), the window given its start state x⁰ is, by the innovations
 * form, y_j = μ_j + Σ_{l≤j} L_jl z_l (j, l = 1..n−1) with, from the
 * precomputed (s_j, k_j) of ins_pink_filter_innovation,
 *   L_jj = s_j,   L_jl = Σ_i a_i^{j−l} k_{l,i} (l < j),   μ_j = Σ_i a_i^j x⁰_i.
 * Checked against the original model's exact conditional moments, computed
 * here independently from the sections alone (ins_pink_filter_section):
 *  - L Lᵀ = Cov(y_j, y_l | x⁰) = Σ_i s_i²(a_i^|j−l| − a_i^{j+l}) (per unit B;
 *    AR(1) with x_j = a^j x⁰ + e_j) to 1e-10 of √(C_jj C_ll): the
 *    recursion is long double and the table double, so any error in s_j or
 *    k_j beyond rounding (a wrong gain, a missing symmetric term, a
 *    shifted index) fails by orders of magnitude;
 *  - the generator's output through ins_pink_filter_add with a copy of its
 *    stream: the normals in the documented order (3 per section, then the
 *    n − 1 innovations), x⁰_i = a_i^{n_pre} s_i z_{3i} + s_i √(1 − a_i^{2n_pre})
 *    z_{3i+1} (the exact AR(1) transition over the pre-period), and
 *    y_j − y_0 = B(μ_j − Σ x⁰_i + (L z)_j) (the pre-period mean cancels) to
 *    1e-12 of B·√Σs_i² (rounding of 60 steps).
 */
static void test_innovations_exact(void **state)
{
    (void)state;
    enum { N = 60 };
    ins_noise_cfg cfg = make_cfg(FS_HZ, T_REC_S, T_PRE_S, N);
    ins_pink_filter *pf = ins_pink_filter_new(&cfg, NULL);
    assert_non_null(pf);
    const size_t k = ins_pink_filter_sections(pf), n_pre = cfg.pre_samples;
    assert_true(k >= 2 && k <= INS_PINK_FILTER_MAX_SECTIONS);
    assert_int_equal(ins_pink_filter_variates(pf), 3 * k + N - 1);
    double a[INS_PINK_FILTER_MAX_SECTIONS], v[INS_PINK_FILTER_MAX_SECTIONS], tot = 0.0;
    for (size_t i = 0; i < k; i++) {
        double tau;
        assert_int_equal(ins_pink_filter_section(pf, i, &a[i], &tau, &v[i]), INS_OK);
        tot += v[i];
    }
    static double l[N][N], kj[N][INS_PINK_FILTER_MAX_SECTIONS];
    memset(l, 0, sizeof l);
    for (size_t j = 1; j < N; j++) {
        assert_int_equal(ins_pink_filter_innovation(pf, j, &l[j][j], kj[j]), INS_OK);
    }
    for (size_t j = 2; j < N; j++) {
        for (size_t c = 1; c < j; c++) {
            for (size_t i = 0; i < k; i++) {
                l[j][c] += pow(a[i], (double)(j - c)) * kj[c][i];
            }
        }
    }
    double worst = 0.0;
    for (size_t j = 1; j < N; j++) {
        for (size_t c = 1; c <= j; c++) {
            double llt = 0.0, cov = 0.0, cjj = 0.0, ccc = 0.0;
            for (size_t q = 1; q <= c; q++) {
                llt += l[j][q] * l[c][q];
            }
            for (size_t i = 0; i < k; i++) {
                cov += v[i] * (pow(a[i], (double)(j - c)) - pow(a[i], (double)(j + c)));
                cjj += v[i] * (1.0 - pow(a[i], 2.0 * (double)j));
                ccc += v[i] * (1.0 - pow(a[i], 2.0 * (double)c));
            }
            const double tol = 1e-10 * sqrt(cjj * ccc);
            worst = fmax(worst, fabs(llt - cov) / sqrt(cjj * ccc));
            assert_close(llt, cov, tol);
        }
    }
    print_message("  innovations: max |L L^T - Cov| / sqrt(C_jj C_ll) = %.2g over %d samples, "
                  "%zu sections\n",
                  worst, N, k);

    ins_rng rng, copy;
    ins_rng_init(&rng, 11, 3, ins_rng_stream_id(INS_SENSOR_GYRO, 1, INS_SOURCE_BIS));
    copy = rng;
    double z[3 * INS_PINK_FILTER_MAX_SECTIONS + N], y[N] = {0}, x0[INS_PINK_FILTER_MAX_SECTIONS];
    ins_rng_gauss_fill(&copy, z, 3 * k + N - 1);
    ins_pink_filter_add(pf, &rng, B_RADPS, y);
    double sum_x0 = 0.0;
    for (size_t i = 0; i < k; i++) {
        const double an = pow(a[i], (double)n_pre), sd = sqrt(v[i]);
        x0[i] = an * sd * z[3 * i] + sd * sqrt(1.0 - an * an) * z[3 * i + 1];
        sum_x0 += x0[i];
    }
    const double *zi = z + 3 * k - 1; /* zi[j] = z_j */
    for (size_t j = 1; j < N; j++) {
        double e = -sum_x0;
        for (size_t i = 0; i < k; i++) {
            e += pow(a[i], (double)j) * x0[i];
        }
        for (size_t c = 1; c <= j; c++) {
            e += l[j][c] * zi[c];
        }
        assert_close(y[j] - y[0], B_RADPS * e, 1e-12 * B_RADPS * sqrt(tot));
    }
    ins_pink_filter_free(pf);
}

/*
 * The innovations path over the full default geometry (200 Hz, 540 s
 * record, 180 s pre-period, 10 s = 2000-sample window), R = 4000 records,
 * against the bank's exact statistics (ins/PINK.md, "bank:"):
 *  - the integrated window θ = τ0 Σ_j y_j (pre-period mean removed, as the
 *    generator returns it): sample variance within 3 SE, SE = var·√(2/(R−1))
 *    (3 SE = 6.7 % in variance, so a 10 % error in σ, 21 % in variance, fails);
 *  - the last window sample y_{n−1} (the innovations' end, 2000 steps from
 *    the start): sample variance within 3 SE, same SE, exact value the bank
 *    formula with w = 1 there and −1/n_pre over the pre-period;
 *  - the mean squared first difference (1/(n−1)) Σ_j (y_j − y_{j−1})², whose
 *    expectation is exactly 2B²Σ_i s_i²(1 − a_i) (stationary sections; the
 *    pre-period mean cancels): within 3 sample SE (spread over the records)
 *    -- this one is carried by the fast sections, i.e. by s_j and k_j.
 */
static void test_mc_window_innovations(void **state)
{
    (void)state;
    enum { R = 4000 };
    ins_noise_cfg cfg = make_cfg(FS_HZ, T_REC_S, T_PRE_S, (size_t)(10.0 * FS_HZ));
    ins_pink_filter *pf = ins_pink_filter_new(&cfg, NULL);
    assert_non_null(pf);
    const size_t n = cfg.nav_samples, n_pre = cfg.pre_samples, span = n_pre + n;
    assert_int_equal(ins_pink_filter_variates(pf), 3 * ins_pink_filter_sections(pf) + n - 1);
    double *x = malloc(n * sizeof *x), *w = malloc(cfg.record_samples * sizeof *w);
    assert_non_null(x);
    assert_non_null(w);
    double th_s = 0.0, th_ss = 0.0, yl_s = 0.0, yl_ss = 0.0, d_s = 0.0, d_ss = 0.0;
    for (int r = 0; r < R; r++) {
        ins_rng rng;
        ins_rng_init(&rng, 12, (uint64_t)r, ins_rng_stream_id(INS_SENSOR_ACCEL, 0, INS_SOURCE_BIS));
        memset(x, 0, n * sizeof *x);
        ins_pink_filter_add(pf, &rng, B_RADPS, x);
        double th = x[0] / FS_HZ, d2 = 0.0;
        for (size_t j = 1; j < n; j++) {
            th += x[j] / FS_HZ;
            d2 += (x[j] - x[j - 1]) * (x[j] - x[j - 1]);
        }
        d2 /= (double)(n - 1);
        th_s += th;
        th_ss += th * th;
        yl_s += x[n - 1];
        yl_ss += x[n - 1] * x[n - 1];
        d_s += d2;
        d_ss += d2 * d2;
    }
    const double se_rel = sqrt(2.0 / (R - 1));
    angle_weights(&cfg, n, w);
    const double th_exact = bank_exact_var(pf, B_RADPS, w, span);
    const double th_var = (th_ss - th_s * th_s / R) / (R - 1);
    for (size_t j = 0; j < span; j++) {
        w[j] = j < n_pre ? -1.0 / (double)n_pre : (j == span - 1 ? 1.0 : 0.0);
    }
    const double yl_exact = bank_exact_var(pf, B_RADPS, w, span);
    const double yl_var = (yl_ss - yl_s * yl_s / R) / (R - 1);
    double d_exact = 0.0;
    for (size_t i = 0; i < ins_pink_filter_sections(pf); i++) {
        double a, tau, s2;
        assert_int_equal(ins_pink_filter_section(pf, i, &a, &tau, &s2), INS_OK);
        d_exact += 2.0 * B_RADPS * B_RADPS * s2 * (1.0 - a);
    }
    const double d_mean = d_s / R, d_se = sqrt((d_ss / R - d_mean * d_mean) / (R - 1));
    print_message("  window (innovations), %d records: Var theta MC %.5g, exact %.5g (3 SE %.1f "
                  "%%); Var y_last MC %.5g, exact %.5g; E dy^2 MC %.5g, exact %.5g (SE %.2g %%)\n",
                  R, th_var, th_exact, 300.0 * se_rel, yl_var, yl_exact, d_mean, d_exact,
                  100.0 * d_se / d_exact);
    assert_close(th_var, th_exact, 3.0 * se_rel * th_exact);
    assert_close(yl_var, yl_exact, 3.0 * se_rel * yl_exact);
    assert_close(d_mean, d_exact, 3.0 * d_se);
    free(x);
    free(w);
    ins_pink_filter_free(pf);
}

/* Bad geometry → NULL with a message; b = 0 adds and draws nothing. */
static void test_bad_and_zero(void **state)
{
    (void)state;
    ins_noise_cfg cfg = make_cfg(100.0, 10.0, 2.0, 100);
    ins_noise_cfg bad = cfg;
    bad.record_samples = 1;
    ins_err e = {{0}};
    assert_null(ins_pink_filter_new(&bad, &e));
    assert_true(strstr(e.msg, "geometry") != NULL);
    ins_pink_filter *pf = ins_pink_filter_new(&cfg, NULL);
    assert_non_null(pf);
    double a, tau, s2;
    assert_int_equal(ins_pink_filter_section(pf, ins_pink_filter_sections(pf), &a, &tau, &s2),
                     INS_ERR_INPUT);
    double s_j = -1.0, k_j[INS_PINK_FILTER_MAX_SECTIONS] = {0};
    assert_int_equal(ins_pink_filter_innovation(pf, 0, &s_j, k_j), INS_ERR_INPUT);
    assert_int_equal(ins_pink_filter_innovation(pf, cfg.nav_samples, &s_j, k_j), INS_ERR_INPUT);
    assert_true(s_j == -1.0 && k_j[0] == 0.0);
    assert_int_equal(ins_pink_filter_innovation(pf, cfg.nav_samples - 1, &s_j, k_j), INS_OK);
    assert_true(s_j > 0.0);
    double x[100] = {0};
    ins_rng rng, before;
    ins_rng_init(&rng, 1, 0, 0);
    before = rng;
    ins_pink_filter_add(pf, &rng, 0.0, x);
    assert_memory_equal(&rng, &before, sizeof rng);
    for (int i = 0; i < 100; i++) {
        assert_true(x[i] == 0.0);
    }
    ins_pink_filter_free(pf);
    ins_pink_filter_free(NULL);
}

/* ---- seed eq A.37 over a sweep of record lengths ---- */

/* Seed eq A.37: σ_1/f² ≈ σ_BIS²/(2 ln2)·ln(T/(2τ0)). */
static double a37(double t_s, double fs)
{
    return SIGMA_BIS_RADPS * SIGMA_BIS_RADPS / (2.0 * log(2.0)) * log(t_s * fs / 2.0);
}

/*
 * Record lengths 10 s .. 3600 s at 100 Hz (M = 10^3 .. 3.6·10^5):
 *  - the FFT reference's exact record variance Σv_k is A.37·(1 + γ/ln(M/2))
 *    to 1e-6 (ins/NOISE.md: the remainder is O(1/(n² ln n)));
 *  - the mean of R records' variances is within 4 SE of Σv_k, the SE from
 *    the exact per-record relative SD √(Σv_k² + v_N²)/Σv_k (ins/NOISE.md) over
 *    √R; R is chosen to give an SE near 1.2 %, so a 10 % error fails;
 *  - the filter bank's exact record variance (mean removed) is within 3 %
 *    of Σv_k at every length (its band is tied to the record, like A.37's).
 */
static void test_a37_sweep(void **state)
{
    (void)state;
    static const double t_rec[] = {10.0, 60.0, 540.0, 3600.0};
    static const int n_rec[] = {300, 200, 120, 60};
    const double fs = 100.0;
    for (size_t i = 0; i < sizeof t_rec / sizeof t_rec[0]; i++) {
        ins_noise_cfg cfg = make_cfg(fs, t_rec[i], 0.0, 1);
        const size_t m = cfg.record_samples;
        const double exact = fft_record_var(&cfg, B_RADPS);
        assert_rel_close(exact / a37(t_rec[i], fs), 1.0 + EULER_GAMMA / log((double)(m / 2)), 1e-6);
        double v2 = 0.0;
        for (size_t k = 1; k <= m / 2; k++) {
            const double v = ins_noise_pink_bin_variance(&cfg, B_RADPS, k);
            v2 += (k == m / 2 && m % 2 == 0) ? 2.0 * v * v : v * v;
        }
        const double se = sqrt(v2) / sqrt((double)n_rec[i]);
        ins_noise_gen *gen = ins_noise_gen_new(&cfg, 1, NULL);
        assert_non_null(gen);
        double *x = malloc(m * sizeof *x);
        assert_non_null(x);
        double s = 0.0;
        for (int r = 0; r < n_rec[i]; r++) {
            ins_rng rng;
            ins_rng_init(&rng, 9, (uint64_t)r,
                         ins_rng_stream_id(INS_SENSOR_GYRO, 2, INS_SOURCE_BIS));
            assert_int_equal(ins_noise_pink_record(gen, &rng, B_RADPS, x), INS_OK);
            double sq = 0.0;
            for (size_t j = 0; j < m; j++) {
                sq += x[j] * x[j];
            }
            s += sq / (double)m;
        }
        ins_pink_filter *pf = ins_pink_filter_new(&cfg, NULL);
        assert_non_null(pf);
        const double bank = bank_record_var(pf, &cfg, B_RADPS);
        print_message("  T = %6.0f s: A.37 %.5g, exact %.5g (+%.2f %%), MC %.5g (SE %.2f %%), "
                      "bank %.5g\n",
                      t_rec[i], a37(t_rec[i], fs), exact, 100.0 * (exact / a37(t_rec[i], fs) - 1.0),
                      s / n_rec[i], 100.0 * se / exact, bank);
        assert_close(s / n_rec[i], exact, 4.0 * se);
        assert_rel_close(bank, exact, 0.03);
        ins_pink_filter_free(pf);
        free(x);
        ins_noise_gen_free(gen);
    }
}

/* ---- seed eq A.61: the angle of integrated 1/f noise for several T1 ---- */

/*
 * Seed eq A.61 in its clean form (ins/PINK.md): 1/f noise from 1/T1 to 1/(2τ0),
 * integrated over N samples (t = Nτ0), no offset removed,
 *   Var θ = (B²/π)·[t²(−γ + ln(T1/(2πτ0))) − 2τ0² Σ_{d=1}^{N−1} (N − d) ln d].
 * t1_s is T1 (s).
 */
static double a61_var(double b, double t1_s, double tau0_s, size_t n)
{
    long double sum = 0.0L;
    for (size_t d = 1; d < n; d++) {
        sum += (long double)(n - d) * logl((long double)d);
    }
    const double t = (double)n * tau0_s;
    return b * b / INS_PI *
           (t * t * (-EULER_GAMMA + log(t1_s / (2.0 * INS_PI * tau0_s))) -
            2.0 * tau0_s * tau0_s * (double)sum);
}

/*
 * T1 = 200, 800, 3200 s (the span of seed Fig. A.2), record = T1 (Fig. A.1:
 * T_end = T1), 20 Hz, no pre-period, t = 10 s and 20 s:
 *  - the FFT reference's exact Var θ equals A.61 with T1 replaced by
 *    T1·e^γ (ins/PINK.md: the discrete spectrum's autocovariance exceeds A.53
 *    by (B²/π)γ at every lag, the γ excess of ins/NOISE.md) within 2 % in
 *    variance (the neglected terms: the diagonal, A.57 → A.58; sin x ≈ x in
 *    the lag d/M ≤ t/T1 = 0.1; the Ci(2πτf2) tail);
 *  - raw A.61 is below it by a factor printed here (about 8-12 % in σ);
 *  - the MC σ over R = 800 records is within 3 SE (3/√1600 = 7.5 %) of the
 *    γ-corrected A.61 plus its 1 % model tolerance in σ.
 */
static void test_a61_integrated_angle(void **state)
{
    (void)state;
    enum { R = 800 };
    static const double t1[] = {200.0, 800.0, 3200.0};
    const double fs = 20.0, tau0 = 1.0 / fs;
    for (size_t i = 0; i < sizeof t1 / sizeof t1[0]; i++) {
        ins_noise_cfg cfg = make_cfg(fs, t1[i], 0.0, 1);
        const size_t m = cfg.record_samples;
        double *w = malloc(m * sizeof *w), *x = malloc(m * sizeof *x);
        assert_non_null(w);
        assert_non_null(x);
        ins_noise_gen *gen = ins_noise_gen_new(&cfg, 1, NULL);
        assert_non_null(gen);
        double ss[2] = {0.0, 0.0};
        for (int r = 0; r < R; r++) {
            ins_rng rng;
            ins_rng_init(&rng, 10, (uint64_t)r,
                         ins_rng_stream_id(INS_SENSOR_GYRO, 0, INS_SOURCE_BIS));
            assert_int_equal(ins_noise_pink_record(gen, &rng, B_RADPS, x), INS_OK);
            double th = 0.0;
            for (size_t j = 0; j < (size_t)(20.0 * fs); j++) {
                th += x[j] * tau0;
                if (j + 1 == (size_t)(10.0 * fs)) {
                    ss[0] += th * th;
                }
            }
            ss[1] += th * th;
        }
        for (int q = 0; q < 2; q++) {
            const size_t n = (size_t)(10.0 * (q + 1) * fs);
            memset(w, 0, m * sizeof *w);
            for (size_t j = 0; j < n; j++) {
                w[j] = tau0;
            }
            const double exact = fft_exact_var(&cfg, B_RADPS, w);
            const double a61 = a61_var(B_RADPS, t1[i], tau0, n);
            const double a61g = a61_var(B_RADPS, t1[i] * exp(EULER_GAMMA), tau0, n);
            const double mc = sqrt(ss[q] / R);
            print_message("  T1 = %4.0f s, t = %2d s: sigma exact %.5g, A.61(T1 e^g) %.5g, "
                          "A.61 %.5g (exact/A.61 %.3f), B t %.5g, MC %.5g rad\n",
                          t1[i], 10 * (q + 1), sqrt(exact), sqrt(a61g), sqrt(a61),
                          sqrt(exact / a61), B_RADPS * 10.0 * (q + 1), mc);
            assert_rel_close(exact, a61g, 0.02);
            assert_rel_close(mc, sqrt(a61g), 0.01 + 3.0 / sqrt(2.0 * R));
        }
        ins_noise_gen_free(gen);
        free(w);
        free(x);
    }
}

TEST_MAIN(cmocka_unit_test(test_design_matches_fft), cmocka_unit_test(test_mc_angle_and_speed),
          cmocka_unit_test(test_mc_allan_floor_and_record), cmocka_unit_test(test_mc_wide_band),
          cmocka_unit_test(test_innovations_exact), cmocka_unit_test(test_mc_window_innovations),
          cmocka_unit_test(test_bad_and_zero), cmocka_unit_test(test_a37_sweep),
          cmocka_unit_test(test_a61_integrated_angle))
