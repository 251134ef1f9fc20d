/*
 * test_api_worst_stop.c - strapsim_run_worst_stop (strapsim.h, API version 5):
 * each percentile's worst point over the stop, against the summary.csv that
 * the same call writes into its output directory (and `strapsim run -o DIR`
 * writes: tests/test_python.py compares the two files).
 *
 * Expected values: summary.csv prints every number with %.10g, so each of
 * worst_m[axis][level] and worst_t_s[axis][level] printed with %.10g is the
 * cell of its row and column character for character (the same doubles from
 * the same order statistics: no tolerance); north's and east's cells are
 * empty and their values NaN; kept is 1 for 40 iterations (40 x at most 100
 * grid samples is below the 10^6 the run keeps); level[] is 0.50, 0.95,
 * 0.99, 0.9973. The scene is the golden rotated lane change (heading 37
 * degrees, so along and cross are not north and east). Run under ASan too.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "strapsim.h"

#include "test_main.h"
#include "test_scratch.h"

#define SCENE SOURCE_ROOT "/tests/golden/scenes/rotated.yaml"

enum { MAX_COLS = 64, LINE_BYTES = 8192 };

/* Line's comma-separated cells into cell[] (pointers into line, cut in place); their count. */
static int split(char *line, char **cell)
{
    int n = 0;
    line[strcspn(line, "\r\n")] = '\0';
    for (char *p = line; n < MAX_COLS; ++n) {
        cell[n] = p;
        p = strchr(p, ',');
        if (p == NULL) {
            return n + 1;
        }
        *p++ = '\0';
    }
    return n;
}

/* The index of name among the n header cells, -1 when absent. */
static int column(char *const *head, int n, const char *name)
{
    for (int i = 0; i < n; ++i) {
        if (strcmp(head[i], name) == 0) {
            return i;
        }
    }
    return -1;
}

/* v as summary.csv prints it: %.10g, empty when not finite. */
static const char *cell_of(double v, char *buf, size_t size)
{
    if (!isfinite(v)) {
        return "";
    }
    snprintf(buf, size, "%.10g", v);
    return buf;
}

/* The worst_stop_ cells of summary.csv's row of axis (the row's first cell) against w's. */
static int check_row(char *const *head, int nh, char *const *row, const strapsim_worst_stop *w,
                     int axis)
{
    static const char *const names[STRAPSIM_N_PCT] = {"p50", "p95", "p99", "p99.73"};
    int checked = 0;
    for (int j = 0; j < STRAPSIM_N_PCT; ++j) {
        char key[64], buf[64];
        snprintf(key, sizeof key, "worst_stop_%s_m", names[j]);
        const int cm = column(head, nh, key);
        snprintf(key, sizeof key, "worst_stop_%s_t_s", names[j]);
        const int ct = column(head, nh, key);
        assert_true(cm > 0 && ct > 0);
        assert_string_equal(cell_of(w->worst_m[axis][j], buf, sizeof buf), row[cm]);
        assert_string_equal(cell_of(w->worst_t_s[axis][j], buf, sizeof buf), row[ct]);
        checked += row[cm][0] != '\0';
    }
    return checked;
}

static void test_worst_stop_is_summary(void **state)
{
    (void)state;
    char dir[64], out[80];
    assert_int_equal(test_scratch_make(dir, sizeof dir, "api-worst-stop"), 0);
    snprintf(out, sizeof out, "%s/out", dir);
    strapsim_error err = {0};
    strapsim_scene *s = NULL;
    assert_int_equal(strapsim_scene_open(SCENE, &s, &err), STRAPSIM_OK);
    const strapsim_run_options opt = {.iterations = 40, .threads = 2, .output_dir = out};
    strapsim_run_result r;
    strapsim_worst_stop w;
    assert_int_equal(strapsim_run_worst_stop(s, &opt, &r, NULL, NULL, &w, &err), STRAPSIM_OK);
    assert_int_equal(w.kept, 1);
    static const double levels[STRAPSIM_N_PCT] = {0.50, 0.95, 0.99, 0.9973};
    for (int j = 0; j < STRAPSIM_N_PCT; ++j) {
        assert_true(w.level[j] == levels[j]);
    }
    char path[128], head_line[LINE_BYTES], line[LINE_BYTES];
    snprintf(path, sizeof path, "%s/summary.csv", out);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char *head[MAX_COLS], *row[MAX_COLS];
    assert_non_null(fgets(head_line, sizeof head_line, f));
    const int nh = split(head_line, head);
    static const char *const rows[STRAPSIM_N_PCT_AXES] = {"north", "east",  "down",
                                                          "along", "cross", "radial"};
    int seen = 0, filled = 0;
    while (fgets(line, sizeof line, f) != NULL) {
        const int nr = split(line, row);
        for (int a = 0; a < STRAPSIM_N_PCT_AXES; ++a) {
            if (nr == nh && strcmp(row[0], rows[a]) == 0 && (seen & (1 << a)) == 0) {
                filled += check_row(head, nh, row, &w, a); /* the first row of each: the end */
                seen |= 1 << a;
            }
        }
    }
    fclose(f);
    assert_int_equal(seen, (1 << STRAPSIM_N_PCT_AXES) - 1);
    assert_int_equal(filled, 4 * STRAPSIM_N_PCT); /* along, cross, down, radial */
    assert_true(isnan(w.worst_m[STRAPSIM_NORTH][0]) && isnan(w.worst_t_s[STRAPSIM_EAST][3]));
    strapsim_scene_free(s);
    test_scratch_remove(dir);
}

TEST_MAIN(cmocka_unit_test(test_worst_stop_is_summary))
