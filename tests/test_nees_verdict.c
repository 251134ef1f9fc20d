/*
 * test_nees_verdict.c - the EKF's consistency verdict (mc_nees_verdict): the
 * band is the two-sided 95 % interval of NEES̄ for N iterations, N·NEES̄ ~
 * χ²(2N). Known answer for N = 20: the χ² table's 2.5 % and 97.5 % points of
 * 40 degrees of freedom, 24.433 and 59.342 (Abramowitz & Stegun table 26.8),
 * over 20: 1.222 .. 2.967 at the 3 decimals printed. A mean inside is
 * "consistent", outside "INCONSISTENT" with the side and what it means.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>

#include <cmocka.h>

#include "mc_ekf.h"

#include "test_main.h"

static void has(const char *text, const char *part)
{
    if (strstr(text, part) == NULL) {
        fail_msg("\"%s\" lacks \"%s\"", text, part);
    }
}

static void test_inside(void **state)
{
    (void)state;
    char buf[256];
    mc_nees_verdict(1.927, 20, buf, sizeof buf);
    has(buf, "1.927, consistent: inside the 95 % band 1.222 .. 2.967 for 20 iterations (d = 2)");
    assert_null(strstr(buf, "INCONSISTENT"));
}

static void test_above_below(void **state)
{
    (void)state;
    char buf[256];
    mc_nees_verdict(1073.8, 20, buf, sizeof buf);
    has(buf, "1073.800, INCONSISTENT: above the 95 % band 1.222 .. 2.967");
    has(buf, "too small (overconfident)");
    mc_nees_verdict(0.5, 20, buf, sizeof buf);
    has(buf, "0.500, INCONSISTENT: below the 95 % band 1.222 .. 2.967");
    has(buf, "too large (pessimistic)");
    /* just outside the band's ends, at the printed rounding: 2.968 > 2.9671 */
    mc_nees_verdict(2.968, 20, buf, sizeof buf);
    has(buf, "INCONSISTENT: above");
    mc_nees_verdict(2.966, 20, buf, sizeof buf);
    has(buf, "consistent: inside");
}

static void test_not_computed(void **state)
{
    (void)state;
    char buf[256];
    assert_string_equal(mc_nees_verdict(NAN, 20, buf, sizeof buf), "- (not computed)");
    assert_string_equal(mc_nees_verdict(2.0, 0, buf, sizeof buf), "- (not computed)");
}

/* 25 000 iterations (2n = 50 000 degrees of freedom): GSL's χ² inversion
 * fails at the upper end (NaN), the band comes from the Wilson–Hilferty
 * approximation: 2.0249 (independently: 50000·(1 − a + 1.959964·√a)³/25000,
 * a = 2/(9·50000)), and a NEES above it is a verdict, not "nan". */
static void test_many_iterations(void **state)
{
    (void)state;
    char buf[256];
    mc_nees_verdict(2.0, 25000, buf, sizeof buf);
    has(buf, "2.000, consistent: inside the 95 % band 1.975 .. 2.025 for 25000 iterations");
    mc_nees_verdict(2.03, 25000, buf, sizeof buf);
    has(buf, "INCONSISTENT: above the 95 % band 1.975 .. 2.025");
}

TEST_MAIN(cmocka_unit_test(test_inside), cmocka_unit_test(test_above_below),
          cmocka_unit_test(test_not_computed), cmocka_unit_test(test_many_iterations))
