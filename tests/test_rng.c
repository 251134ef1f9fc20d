/*
 * test_rng.c - tests of ins/ins_rng (Philox4x64-10 Gaussian streams).
 *
 * Where the expected values come from:
 *  - Philox4x64-10 block values: the known-answer vectors published with
 *    Random123 (D. E. Shaw Research, file tests/kat_vectors of the Random123
 *    distribution, lines "philox4x64 10 ..."; the same three vectors are
 *    reproduced by independent ports, e.g. the Rust/Julia/C# test suites
 *    that cite "Random123 tests/kat_vectors"), plus two from the extended
 *    table examples/kat_vectors of girving/random123-manual.
 *  - Gaussian moments: N(0,1) has mean 0, variance 1, E z^4 = 3 and
 *    P(|z| > 3) = erfc(3/√2) = 0.0026997960632601866; tolerances are 4
 *    standard errors of the estimate for the stated number of draws, fixed
 *    seed (STYLE.md habits 8, 9).
 */
#include <float.h>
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

#include <Random123/philox.h>

#include "ins_rng.h"
#include "ins_units.h"

/*
 * assert_near - fail unless |got − want| <= tol, printing both in full
 * precision (cmocka 1.1's assert_float_equal converts to float).
 */
#define assert_near(got, want, tol) assert_near_at((got), (want), (tol), #got, __FILE__, __LINE__)

static void assert_near_at(double got, double want, double tol, const char *what, const char *file,
                           int line)
{
    if (!(fabs(got - want) <= tol)) {
        print_error("%s = %.17g, expected %.17g within %.3g (off by %.3g)\n", what, got, want, tol,
                    got - want);
        _fail(file, line);
    }
}

/* One known-answer vector: counter, key, expected output block. */
typedef struct kat {
    uint64_t ctr[4];
    uint64_t key[2];
    uint64_t out[4];
} kat;

static const kat kat_philox4x64_10[] = {
    /* Random123 tests/kat_vectors: all-zero counter and key. */
    {{0, 0, 0, 0},
     {0, 0},
     {0x16554d9eca36314cULL, 0xdb20fe9d672d0fdcULL, 0xd7e772cee186176bULL, 0x7e68b68aec7ba23bULL}},
    /* Random123 tests/kat_vectors: all-ones counter and key. */
    {{UINT64_MAX, UINT64_MAX, UINT64_MAX, UINT64_MAX},
     {UINT64_MAX, UINT64_MAX},
     {0x87b092c3013fe90bULL, 0x438c3c67be8d0224ULL, 0x9cc7d7c69cd777b6ULL, 0xa09caebf594f0ba0ULL}},
    /* Random123 tests/kat_vectors: counter and key = hex digits of π. */
    {{0x243f6a8885a308d3ULL, 0x13198a2e03707344ULL, 0xa4093822299f31d0ULL, 0x082efa98ec4e6c89ULL},
     {0x452821e638d01377ULL, 0xbe5466cf34e90c6cULL},
     {0xa528f45403e61d95ULL, 0x38c72dbd566e9788ULL, 0xa5a1610e72fd18b5ULL, 0x57bd43b5e52b7fe6ULL}},
    /* girving/random123-manual examples/kat_vectors: ctr = (1,0,0,0), key = (1,0). */
    {{1, 0, 0, 0},
     {1, 0},
     {0x4db6a27b756282dfULL, 0xd944fa03babe0e2fULL, 0x27f872e577060d32ULL, 0x07f697696a0482a2ULL}},
    /* girving/random123-manual examples/kat_vectors: ctr = (0,1,0,0), key = (0,1). */
    {{0, 1, 0, 0},
     {0, 1},
     {0x5f173f0fc52df6eeULL, 0x8e8e9c9688aed89eULL, 0xabdae5020b0cb568ULL, 0x48f2b1309feded50ULL}},
};

/* The block function itself against the published vectors (exact). */
static void test_philox_kat(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof kat_philox4x64_10 / sizeof kat_philox4x64_10[0]; i++) {
        const kat *t = &kat_philox4x64_10[i];
        philox4x64_ctr_t c = {{t->ctr[0], t->ctr[1], t->ctr[2], t->ctr[3]}};
        philox4x64_key_t k = {{t->key[0], t->key[1]}};
        philox4x64_ctr_t r = philox4x64_R(10, c, k);
        for (int j = 0; j < 4; j++) {
            assert_int_equal(r.v[j], t->out[j]);
        }
    }
}

/*
 * Box–Muller of one block as documented in ins_rng.c (u = ((w>>11)+1)·2^-53,
 * pairs (u0,u1), (u2,u3)), recomputed here independently of the library.
 */
static void reference_normals(const uint64_t w[4], double z[4])
{
    double u[4];
    for (int i = 0; i < 4; i++) {
        u[i] = (double)((w[i] >> 11) + 1) / 9007199254740992.0;
    }
    double r0 = sqrt(-2.0 * log(u[0]));
    double r1 = sqrt(-2.0 * log(u[2]));
    z[0] = r0 * cos(2.0 * INS_PI * u[1]);
    z[1] = r0 * sin(2.0 * INS_PI * u[1]);
    z[2] = r1 * cos(2.0 * INS_PI * u[3]);
    z[3] = r1 * sin(2.0 * INS_PI * u[3]);
}

/*
 * The stream really is Philox keyed by (seed, iteration) with counter
 * (stream, block): key 0, stream 0, block 0 is the all-zero KAT vector, and
 * block 2 of another stream matches philox4x64_R(10, {s, 2, 0, 0}, {seed, it}).
 * Tolerance: 4 ulp of max(1, |z|) (same formula, libm may round sin/cos/log
 * differently only if inlined differently; in practice the values are equal).
 */
static void test_stream_layout(void **state)
{
    (void)state;
    double got[12];
    double want[4];
    ins_rng rng;

    ins_rng_init(&rng, 0, 0, 0);
    ins_rng_gauss_fill(&rng, got, 4);
    reference_normals(kat_philox4x64_10[0].out, want);
    for (int i = 0; i < 4; i++) {
        assert_near(got[i], want[i], 4.0 * DBL_EPSILON * fmax(1.0, fabs(want[i])));
    }

    uint64_t seed = 12345, it = 678,
             stream = ins_rng_stream_id(INS_SENSOR_ACCEL, 2, INS_SOURCE_BIS);
    ins_rng_init(&rng, seed, it, stream);
    ins_rng_gauss_fill(&rng, got, 12);
    philox4x64_ctr_t c = {{stream, 2, 0, 0}};
    philox4x64_key_t k = {{seed, it}};
    philox4x64_ctr_t w = philox4x64_R(10, c, k);
    reference_normals(w.v, want);
    for (int i = 0; i < 4; i++) {
        assert_near(got[8 + i], want[i], 4.0 * DBL_EPSILON * fmax(1.0, fabs(want[i])));
    }
    assert_int_equal(rng.block, 3);
    assert_int_equal(rng.n_spare, 0);
}

/* Stream ids: distinct for every (sensor, axis, source) triple in use. */
static void test_stream_ids_distinct(void **state)
{
    (void)state;
    uint64_t ids[2 * 3 * 16];
    size_t n = 0;
    for (int s = 0; s < 2; s++) {
        for (unsigned a = 0; a < 3; a++) {
            for (int src = 0; src < 16; src++) {
                ids[n++] = ins_rng_stream_id((ins_sensor)s, a, (ins_source)src);
            }
        }
    }
    for (size_t i = 0; i < n; i++) {
        for (size_t j = i + 1; j < n; j++) {
            assert_true(ids[i] != ids[j]);
        }
    }
}

#define N_SPLIT 1000

/*
 * Same key and stream give the same numbers, and splitting the draws into
 * calls of different sizes (including single ins_rng_gauss calls) gives the
 * bit-identical sequence.
 */
static void test_reproducible_and_split(void **state)
{
    (void)state;
    double a[N_SPLIT], b[N_SPLIT], c[N_SPLIT];
    uint64_t stream = ins_rng_stream_id(INS_SENSOR_GYRO, 1, INS_SOURCE_WHITE);
    ins_rng r1, r2, r3;
    ins_rng_init(&r1, 7, 42, stream);
    ins_rng_init(&r2, 7, 42, stream);
    ins_rng_init(&r3, 7, 42, stream);

    ins_rng_gauss_fill(&r1, a, N_SPLIT);
    ins_rng_gauss_fill(&r2, b, N_SPLIT);
    assert_memory_equal(a, b, sizeof a[0] * N_SPLIT);

    /* Chunk sizes 1, 2, 3, 5, 7, 0, 11, 4, ... interleaved with single draws. */
    static const size_t chunk[] = {1, 2, 3, 5, 7, 0, 11, 4, 6, 9, 13, 8};
    size_t i = 0, ci = 0;
    while (i < N_SPLIT) {
        size_t len = chunk[ci++ % (sizeof chunk / sizeof chunk[0])];
        if (len > N_SPLIT - i) {
            len = N_SPLIT - i;
        }
        ins_rng_gauss_fill(&r3, c + i, len);
        i += len;
        if (i < N_SPLIT && ci % 3 == 0) {
            c[i++] = ins_rng_gauss(&r3);
        }
    }
    assert_memory_equal(a, c, sizeof a[0] * N_SPLIT);
    /* And both generators end in the same state: the next draw agrees. */
    double x1 = ins_rng_gauss(&r1);
    double x3 = ins_rng_gauss(&r3);
    assert_memory_equal(&x1, &x3, sizeof x1);
}

/* Sample correlation of two sequences of length n. */
static double correlation(const double *x, const double *y, size_t n)
{
    double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
    for (size_t i = 0; i < n; i++) {
        sx += x[i];
        sy += y[i];
        sxx += x[i] * x[i];
        syy += y[i] * y[i];
        sxy += x[i] * y[i];
    }
    double nd = (double)n;
    double cxy = sxy / nd - sx / nd * sy / nd;
    double cxx = sxx / nd - sx / nd * sx / nd;
    double cyy = syy / nd - sy / nd * sy / nd;
    return cxy / sqrt(cxx * cyy);
}

#define N_INDEP 100000

/*
 * A different seed, iteration or stream gives different numbers: no value
 * of the first block coincides, and the sample correlation of 10^5 draws is
 * within 4 standard errors (1/√N = 0.0032) of 0.
 */
static void test_different_keys_differ(void **state)
{
    (void)state;
    double *base = malloc(N_INDEP * sizeof *base);
    double *other = malloc(N_INDEP * sizeof *other);
    assert_non_null(base);
    assert_non_null(other);
    uint64_t s0 = ins_rng_stream_id(INS_SENSOR_GYRO, 0, INS_SOURCE_WHITE);
    uint64_t s1 = ins_rng_stream_id(INS_SENSOR_GYRO, 1, INS_SOURCE_WHITE);
    struct {
        uint64_t seed, it, stream;
    } variant[] = {{2, 5, s0}, {1, 6, s0}, {1, 5, s1}};
    ins_rng r;
    ins_rng_init(&r, 1, 5, s0);
    ins_rng_gauss_fill(&r, base, N_INDEP);
    double tol = 4.0 / sqrt((double)N_INDEP);
    for (size_t v = 0; v < 3; v++) {
        ins_rng_init(&r, variant[v].seed, variant[v].it, variant[v].stream);
        ins_rng_gauss_fill(&r, other, N_INDEP);
        for (int i = 0; i < 4; i++) {
            assert_true(other[i] != base[i]);
        }
        assert_near(correlation(base, other, N_INDEP), 0.0, tol);
    }
    free(base);
    free(other);
}

#define N_MOM 1000000

/*
 * Moments of 10^6 draws against N(0,1), each within 4 standard errors:
 * mean SE 1/√N = 0.001, variance SE √(2/N) = 0.0014, fourth moment
 * SE √(96/N) = 0.0098 (Var z^4 = 105 − 9 = 96), lag-1 autocorrelation SE 1/√N.
 * Tail: the fraction beyond 3σ, p = 0.0026997961, binomial SE √(p(1−p)/N)
 * = 5.2e-5 (4 SE = 7.7 % of p).
 */
static void test_gauss_moments_and_tail(void **state)
{
    (void)state;
    double *z = malloc(N_MOM * sizeof *z);
    assert_non_null(z);
    ins_rng r;
    ins_rng_init(&r, 2024, 1, ins_rng_stream_id(INS_SENSOR_ACCEL, 0, INS_SOURCE_WHITE));
    ins_rng_gauss_fill(&r, z, N_MOM);

    double s1 = 0, s2 = 0, s4 = 0, lag = 0;
    size_t tail = 0;
    for (size_t i = 0; i < N_MOM; i++) {
        double x = z[i];
        assert_true(isfinite(x));
        s1 += x;
        s2 += x * x;
        s4 += x * x * x * x;
        if (fabs(x) > 3.0) {
            tail++;
        }
        if (i > 0) {
            lag += x * z[i - 1];
        }
    }
    double n = (double)N_MOM;
    double mean = s1 / n;
    double var = s2 / n - mean * mean;
    assert_near(mean, 0.0, 4.0 / sqrt(n));
    assert_near(var, 1.0, 4.0 * sqrt(2.0 / n));
    assert_near(s4 / n, 3.0, 4.0 * sqrt(96.0 / n));
    assert_near(lag / (n - 1.0), 0.0, 4.0 / sqrt(n));

    const double p3 = 0.0026997960632601866; /* erfc(3/√2) */
    double frac = (double)tail / n;
    assert_near(frac, p3, 4.0 * sqrt(p3 * (1.0 - p3) / n));
    free(z);
}

/* Wall time in seconds (monotonic clock). */
static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/*
 * Speed of ins_rng_gauss_fill (reported, not asserted: timing depends on the
 * machine and the build). The checksum keeps the loop from being optimised away.
 */
static void test_report_speed(void **state)
{
    (void)state;
    enum { N_BUF = 4096, N_REP = 1000 };
    double *buf = malloc(N_BUF * sizeof *buf);
    assert_non_null(buf);
    ins_rng r;
    ins_rng_init(&r, 1, 1, 0);
    double check = 0.0;
    double t0 = now_s();
    for (int rep = 0; rep < N_REP; rep++) {
        ins_rng_gauss_fill(&r, buf, N_BUF);
        check += buf[rep % N_BUF];
    }
    double t1 = now_s();
    double ns = (t1 - t0) * 1e9 / ((double)N_BUF * N_REP);
    printf("ins_rng_gauss_fill: %.2f ns per Gaussian variate (checksum %g)\n", ns, check);
    assert_true(isfinite(check));
    free(buf);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_philox_kat),
        cmocka_unit_test(test_stream_layout),
        cmocka_unit_test(test_stream_ids_distinct),
        cmocka_unit_test(test_reproducible_and_split),
        cmocka_unit_test(test_different_keys_differ),
        cmocka_unit_test(test_gauss_moments_and_tail),
        cmocka_unit_test(test_report_speed),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
