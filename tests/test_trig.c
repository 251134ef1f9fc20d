/*
 * test_trig.c - ins_sincos (ins/ins_trig.h) against libm.
 *
 * Where the expected values come from: glibc's sin and cos, which are
 * correctly rounded in practice (documented maximum error 1 ulp on x86-64,
 * glibc manual "Errors in Math Functions"; 0 ulp measured for these
 * arguments). ins_sincos promises 2 ulp of the exact value, so it must be
 * within 3 ulp of libm: the bound every check below uses. The ulp is that of
 * the libm value (the spacing of doubles at |sin x|), so values near a zero
 * of sin or cos are checked relative to their own size, not to 1. Arguments:
 * 2·10^6 uniform ones per range from a fixed seed, 7 neighbours of every
 * multiple of π/2 up to the fast-path limit (the reduction's worst cases),
 * and the special values.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cmocka.h>

#include "ins_trig.h"
#include "ins_units.h"

#include "test_main.h"

/* Promised error against libm (ulp of the libm value): see the file comment. */
#define TRIG_MAX_ULP 3.0

/* ulp_error - |got − want| in units of the spacing of doubles at |want|. */
static double ulp_error(double got, double want)
{
    if (got == want) {
        return 0.0;
    }
    const double spacing = want == 0.0 ? 0x1p-1074 : nextafter(fabs(want), INFINITY) - fabs(want);
    return fabs(got - want) / spacing;
}

/* check_at - fail (printing x) when ins_sincos(x) is off by more than TRIG_MAX_ULP. */
static void check_at(double x)
{
    double s, c;
    ins_sincos(x, &s, &c);
    const double es = ulp_error(s, sin(x)), ec = ulp_error(c, cos(x));
    if (!(es <= TRIG_MAX_ULP && ec <= TRIG_MAX_ULP)) {
        print_error("x = %.17g: sin %.17g (libm %.17g, %.1f ulp), cos %.17g (libm %.17g, %.1f "
                    "ulp)\n",
                    x, s, sin(x), es, c, cos(x), ec);
        fail();
    }
}

/* xorshift64* (Vigna 2016): a fixed, portable argument sequence. */
static double next_uniform(uint64_t *state)
{
    *state ^= *state >> 12;
    *state ^= *state << 25;
    *state ^= *state >> 27;
    return (double)((*state * 2685821657736338717ull) >> 11) * 0x1p-53;
}

/* Uniform arguments in [−range, range] for ranges from one octant to the fast-path limit. */
static void test_uniform_ranges(void **state)
{
    (void)state;
    const double ranges[] = {INS_PI / 4.0, 10.0, 1000.0, INS_TRIG_FAST_MAX};
    uint64_t seed = 0x9e3779b97f4a7c15ull;
    for (size_t r = 0; r < sizeof ranges / sizeof ranges[0]; ++r) {
        for (int i = 0; i < 2000000; ++i) {
            check_at((2.0 * next_uniform(&seed) - 1.0) * ranges[r]);
        }
    }
}

/* The 3 doubles either side of every n·π/2 with |n·π/2| <= the fast-path limit. */
static void test_near_multiples_of_pio2(void **state)
{
    (void)state;
    const int n_max = (int)(INS_TRIG_FAST_MAX / (INS_PI / 2.0));
    for (int n = -n_max; n <= n_max; ++n) {
        const double centre = (double)n * (INS_PI / 2.0);
        double up = centre, down = centre;
        check_at(centre);
        for (int k = 0; k < 3; ++k) {
            up = nextafter(up, INFINITY);
            down = nextafter(down, -INFINITY);
            check_at(up);
            check_at(down);
        }
    }
}

/* Zero, tiny, octant edges, the fast-path edge and beyond (libm path), NaN and infinities. */
static void test_special_values(void **state)
{
    (void)state;
    const double xs[] = {0.0,
                         0x1p-1074,
                         1e-300,
                         1e-8,
                         INS_PI / 4.0,
                         -INS_PI / 4.0,
                         3.0 * INS_PI / 4.0,
                         1e5,
                         -1e5,
                         nextafter(1e5, 2e5),
                         1e6,
                         1e300};
    for (size_t i = 0; i < sizeof xs / sizeof xs[0]; ++i) {
        check_at(xs[i]);
    }
    double s, c;
    ins_sincos(0.0, &s, &c);
    assert_true(s == 0.0 && c == 1.0);
    ins_sincos(NAN, &s, &c);
    assert_true(isnan(s) && isnan(c));
    ins_sincos(INFINITY, &s, &c);
    assert_true(isnan(s) && isnan(c));
    ins_sincos(-INFINITY, &s, &c);
    assert_true(isnan(s) && isnan(c));
}

/* sin² + cos² = 1 to a few ulp, and the odd/even symmetries, on the fast path. */
static void test_identities(void **state)
{
    (void)state;
    uint64_t seed = 12345;
    for (int i = 0; i < 200000; ++i) {
        const double x = (2.0 * next_uniform(&seed) - 1.0) * 100.0;
        double s, c, sm, cm;
        ins_sincos(x, &s, &c);
        ins_sincos(-x, &sm, &cm);
        assert_true(fabs(s * s + c * c - 1.0) <= 8.0 * 0x1p-53);
        assert_true(sm == -s && cm == c);
    }
}

TEST_MAIN(cmocka_unit_test(test_uniform_ranges), cmocka_unit_test(test_near_multiples_of_pio2),
          cmocka_unit_test(test_special_values), cmocka_unit_test(test_identities))
