/*
 * test_stats.c - streaming statistics: Welford/Chan against a two-pass
 * computation, determinism of the merge order, and the χ² confidence
 * interval of σ against tabulated quantiles.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "mc_stats.h"
#include "test_main.h"
#include "test_util.h"

enum { N_IT = 1000, N_STEPS = 7, N_CHAN = 3 };

/* Deterministic test data with a large offset (1e6) to expose the
 * cancellation a naive Σx² − n·mean² would suffer. */
static double datum(size_t it, size_t i)
{
    const double u = sin(12.9898 * (double)(it * 31 + i) + 78.233) * 43758.5453;
    return 1e6 + (double)i + (u - floor(u) - 0.5);
}

static void fill(size_t it, double *x)
{
    for (size_t i = 0; i < N_STEPS * N_CHAN; ++i) {
        x[i] = datum(it, i);
    }
}

/* Against two passes (mean, then Σ(x−mean)²) in long double. Each of the n
 * updates rounds the mean by at most ε·|mean|, so the mean is within n·ε
 * relative (n = 1000: 1.1e-13). σ ≈ 0.29 is built from deviations of that
 * size; the Welford update keeps their relative error near n·ε·|x|/σ ≈ 4e-7
 * in the worst case, typically √n smaller; 1e-9 holds with margin here and
 * would catch a naive Σx² − n·mean² (relative error ~ε·|x|²/σ² ≈ 1e-3). */
static void test_welford_two_pass(void **state)
{
    (void)state;
    mc_acc *acc = mc_acc_new(N_STEPS, N_CHAN);
    assert_non_null(acc);
    double x[N_STEPS * N_CHAN];
    for (size_t it = 0; it < N_IT; ++it) {
        fill(it, x);
        mc_acc_add(acc, x);
    }
    assert_int_equal(mc_acc_count(acc), N_IT);
    for (size_t s = 0; s < N_STEPS; ++s) {
        for (size_t c = 0; c < N_CHAN; ++c) {
            const size_t i = s * N_CHAN + c;
            long double m = 0, v = 0;
            for (size_t it = 0; it < N_IT; ++it) {
                m += datum(it, i);
            }
            m /= N_IT;
            for (size_t it = 0; it < N_IT; ++it) {
                v += (datum(it, i) - m) * (datum(it, i) - m);
            }
            const double sd = (double)sqrtl(v / (N_IT - 1));
            assert_rel_close(mc_acc_mean(acc, s, c), (double)m, 1.2e-13);
            assert_rel_close(mc_acc_sigma(acc, s, c), sd, 1e-9);
        }
    }
    mc_acc_free(acc);
}

/* Chan's merge of blocks equals the single pass (mean within the n·ε bound
 * above, σ to 1e-9 relative), and the
 * same merge order gives the same bits twice (what makes runs reproducible
 * for any thread count). */
static void test_merge(void **state)
{
    (void)state;
    mc_acc *whole = mc_acc_new(N_STEPS, N_CHAN), *total[2], *block = mc_acc_new(N_STEPS, N_CHAN);
    total[0] = mc_acc_new(N_STEPS, N_CHAN);
    total[1] = mc_acc_new(N_STEPS, N_CHAN);
    double x[N_STEPS * N_CHAN];
    for (size_t it = 0; it < N_IT; ++it) {
        fill(it, x);
        mc_acc_add(whole, x);
    }
    for (int rep = 0; rep < 2; ++rep) {
        for (size_t b0 = 0; b0 < N_IT; b0 += 64) {
            mc_acc_reset(block);
            for (size_t it = b0; it < b0 + 64 && it < N_IT; ++it) {
                fill(it, x);
                mc_acc_add(block, x);
            }
            mc_acc_merge(total[rep], block);
        }
    }
    assert_int_equal(mc_acc_count(total[0]), N_IT);
    for (size_t s = 0; s < N_STEPS; ++s) {
        for (size_t c = 0; c < N_CHAN; ++c) {
            assert_rel_close(mc_acc_mean(total[0], s, c), mc_acc_mean(whole, s, c), 2.4e-13);
            assert_rel_close(mc_acc_sigma(total[0], s, c), mc_acc_sigma(whole, s, c), 1e-9);
            assert_true(mc_acc_sigma(total[0], s, c) == mc_acc_sigma(total[1], s, c));
            assert_true(mc_acc_mean(total[0], s, c) == mc_acc_mean(total[1], s, c));
        }
    }
    mc_acc_free(whole);
    mc_acc_free(block);
    mc_acc_free(total[0]);
    mc_acc_free(total[1]);
}

/* 95 % interval of σ for n = 11 (10 degrees of freedom): tabulated
 * χ²_0.025(10) = 3.24697, χ²_0.975(10) = 20.4832 (NIST/SEMATECH e-Handbook,
 * table 1.3.6.7.4), so [√(10/20.4832), √(10/3.24697)] = [0.698713, 1.754934].
 * Tolerance 2e-6 from the 6-digit table. For n = 3000 the interval must be
 * close to the normal approximation σ·(1 ± 1.95996/√(2(n−1))) (to 1e-3). */
static void test_sigma_ci(void **state)
{
    (void)state;
    double lo, hi;
    mc_sigma_ci(1.0, 11, 0.95, &lo, &hi);
    assert_close(lo, sqrt(10.0 / 20.4832), 2e-6);
    assert_close(hi, sqrt(10.0 / 3.24697), 2e-6);
    mc_sigma_ci(2.0, 3000, 0.95, &lo, &hi);
    const double h = 1.959964 / sqrt(2.0 * 2999.0);
    assert_close(lo, 2.0 * (1 - h), 2e-3);
    assert_close(hi, 2.0 * (1 + h), 2e-3);
    mc_sigma_ci(1.0, 1, 0.95, &lo, &hi);
    assert_true(lo == 0.0 && isinf(hi));
}

/* Beyond GSL's χ² inversion (it returns NaN at 99999 and at 1e9 degrees of
 * freedom: "inverse failed to converge") the interval stays finite, from
 * the Wilson–Hilferty approximation. Known values, computed independently
 * by root-finding the regularised incomplete gamma in mpmath (30 digits):
 * χ²_0.025(99999) = 99124.3776832787, χ²_0.975(99999) = 100877.410923034;
 * the approximation is within 2e-9 relative of both (tolerance on σ's
 * bound: 1e-9 relative). At 1e9 + 1 iterations it must still be finite and
 * straddle σ by the normal half-width h = 1.96/√(2·1e9) (to 1e-3 h: the
 * next term is O(1/n)). */
static void test_sigma_ci_large_n(void **state)
{
    (void)state;
    double lo = 0.0, hi = 0.0;
    mc_sigma_ci(1.0, 100000, 0.95, &lo, &hi);
    assert_close(lo, sqrt(99999.0 / 100877.410923034), 1e-9);
    assert_close(hi, sqrt(99999.0 / 99124.3776832787), 1e-9);
    mc_sigma_ci(1.0, 1000000001, 0.95, &lo, &hi);
    const double h = 1.959964 / sqrt(2e9);
    assert_close(lo, 1.0 - h, 1e-3 * h);
    assert_close(hi, 1.0 + h, 1e-3 * h);
}

static void test_free_null(void **state)
{
    (void)state;
    mc_acc_free(NULL);
    assert_null(mc_acc_new(0, 3));
    assert_null(mc_acc_new(SIZE_MAX / 2, 3));
}

TEST_MAIN(cmocka_unit_test(test_welford_two_pass), cmocka_unit_test(test_merge),
          cmocka_unit_test(test_sigma_ci), cmocka_unit_test(test_sigma_ci_large_n),
          cmocka_unit_test(test_free_null))
