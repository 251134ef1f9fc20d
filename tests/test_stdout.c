/*
 * test_stdout.c - the non-finite guard on standard output (mc_stdout.h).
 *
 * Known answers: lines as the tables print them (the run table's row, the
 * budget's, a JSON field) with one value replaced by what glibc's printf
 * writes for NaN and ±Inf through %g, %.4g, %12.4g and %E (checked here
 * against snprintf itself, so the words are printf's, not this test's);
 * words that only look alike ("info", "nan.csv", "/tmp/inf/", "Infinite")
 * are not flagged. Then the whole hold: a command's held table with a
 * non-finite number is not printed and fails; a finite one is printed byte
 * for byte.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "mc_cli.h"
#include "mc_stdout.h"

#include "test_main.h"

static const char *scan(const char *text, size_t *line, size_t *field)
{
    return mc_stdout_nonfinite(text, strlen(text), line, field);
}

/* printf's own words for NaN and ±Inf, in a table row, at line 2 field 3. */
static void test_printf_words(void **state)
{
    (void)state;
    static const char *const fmts[] = {"%g", "%.4g", "%12.4g", "%E", "%f", "%+.3e"};
    const double values[] = {NAN, -NAN, INFINITY, -INFINITY};
    for (size_t i = 0; i < sizeof fmts / sizeof fmts[0]; ++i) {
        for (size_t j = 0; j < 4; ++j) {
            char num[64], text[256];
            snprintf(num, sizeof num, fmts[i], values[j]);
            snprintf(text, sizeof text, "term  1 sigma  3 sigma\nARW   0.0123 %s 0.05\n", num);
            size_t line = 0, field = 0;
            const char *bad = scan(text, &line, &field);
            if (bad == NULL) {
                fail_msg("%s of %g (\"%s\") not found", fmts[i], values[j], num);
            }
            assert_int_equal(line, 2);
            assert_int_equal(field, 3);
        }
    }
}

static void test_separators(void **state)
{
    (void)state;
    size_t line = 0, field = 0;
    const char *t = "a,b,c\n1,2,-nan\n";
    assert_ptr_equal(scan(t, &line, &field), strstr(t, "-nan"));
    assert_int_equal(line, 2);
    assert_int_equal(field, 3);
    t = "{\"sigma_m\": [0.1, inf]}\n";
    assert_ptr_equal(scan(t, &line, &field), strstr(t, "inf"));
    t = "  north 0.1 nan% 0.2\n";
    assert_ptr_equal(scan(t, &line, &field), strstr(t, "nan"));
    t = "x = (nan)";
    assert_ptr_equal(scan(t, &line, &field), strstr(t, "nan"));
    /* look-alikes */
    static const char *const fine[] = {"info: 3 samples\n",
                                       "outputs in /tmp/inf/\n",
                                       "-> nan.csv\n",
                                       "Infinite loop\n",
                                       "NaN is printed by gnuplot scripts, not printf\n",
                                       "name: nano\n",
                                       "t_inf = 5\n",
                                       "1e308 0.0 -0\n"};
    for (size_t i = 0; i < sizeof fine / sizeof fine[0]; ++i) {
        if (scan(fine[i], &line, &field) != NULL) {
            fail_msg("\"%s\" flagged", fine[i]);
        }
    }
}

/* The whole hold: a table with -nan fails and prints nothing; a finite one passes unchanged. */
static void test_hold(void **state)
{
    (void)state;
    char path[] = "/tmp/strapsim-stdout.XXXXXX";
    const int fd = mkstemp(path);
    assert_true(fd >= 0);
    fflush(stdout);
    const int real = dup(STDOUT_FILENO);
    assert_true(real >= 0 && dup2(fd, STDOUT_FILENO) >= 0);

    mc_stdout_hold h;
    mc_stdout_begin(&h);
    assert_int_equal(h.active, 1);
    printf("sigma %g\n", -NAN);
    assert_int_equal(mc_stdout_end(&h, "test", MC_EXIT_OK), MC_EXIT_FAILURE);
    fflush(stdout);
    assert_int_equal(lseek(fd, 0, SEEK_END), 0); /* nothing printed */

    mc_stdout_begin(&h);
    printf("sigma %.4g m, info nan.csv\n", 0.25);
    assert_int_equal(mc_stdout_end(&h, "test", MC_EXIT_OK), MC_EXIT_OK);
    fflush(stdout);
    char buf[128] = {0};
    assert_true(pread(fd, buf, sizeof buf - 1, 0) > 0);
    assert_string_equal(buf, "sigma 0.25 m, info nan.csv\n");

    /* a command that failed keeps its exit code */
    mc_stdout_begin(&h);
    printf("%g\n", INFINITY);
    assert_int_equal(mc_stdout_end(&h, "test", MC_EXIT_BAD_INPUT), MC_EXIT_BAD_INPUT);

    fflush(stdout);
    dup2(real, STDOUT_FILENO);
    close(real);
    close(fd);
    unlink(path);
}

TEST_MAIN(cmocka_unit_test(test_printf_words), cmocka_unit_test(test_separators),
          cmocka_unit_test(test_hold))
