/*
 * test_util.h - helpers shared by the cmocka test programs.
 * Include after <cmocka.h>.
 */
#ifndef STRAPSIM_TEST_UTIL_H
#define STRAPSIM_TEST_UTIL_H

#include <math.h>

/*
 * assert_close(a, b, tol) - fail unless |a − b| <= tol (absolute). Prints both
 * values with 17 digits, the difference and the tolerance. NaN always fails.
 */
#define assert_close(a, b, tol) test_assert_close((a), (b), (tol), #a, #b, __FILE__, __LINE__)

static inline void test_assert_close(double a, double b, double tol, const char *sa, const char *sb,
                                     const char *file, int line)
{
    if (!(fabs(a - b) <= tol)) {
        print_error("%s = %.17g\n%s = %.17g\n|difference| %.3g > tolerance %.3g\n", sa, a, sb, b,
                    fabs(a - b), tol);
        _fail(file, line);
    }
}

/* assert_rel_close(a, b, rel) - fail unless |a − b| <= rel·|b|. */
#define assert_rel_close(a, b, rel)                                                                \
    test_assert_close((a), (b), (rel)*fabs((double)(b)), #a, #b, __FILE__, __LINE__)

#endif
