/*
 * test_stop_worst.c - in navigation mode ekf_gnss the run's outputs about the stop cover the
 * stop, from the outage sample on, not the drive before it (doc/gnss.md "What the stop
 * outputs cover"): the worst point of 3σ, each percentile's worst over the grid of the stop,
 * and the per-iteration extremes of a lane's departure probability.
 *
 * The case: a 10 s drive at 100 km/h with a lane change, then a 4 s stop, at 100 Hz (1401
 * samples); RTK fixes with a gap from 2 to 8 s, so that the error peaks at the gap's end,
 * in the drive (3σ along 0.14 m at 8.01 s against 0.08 m over the stop); outage_s 10; 40
 * iterations, seed 3, no control variate (the test's subject is the window, not σ).
 *
 * Expected values, each computed here from the iterations' own errors (mc_iterations_errors:
 * the numbers of iteration k of the run, the same bits) restricted to t >= outage_s:
 *   - the stop's first sample is the first sample at which the mode's "aided" channel is 0
 *     (mc_gnss_outage_sample), and 1000 = outage_s·100 Hz;
 *   - worst 3σ: the largest 3·σ over the stop's samples, σ the two-pass sample standard
 *     deviation (n − 1) of the 40 errors; the run's streaming one agrees to rounding (1e-9
 *     relative: a few hundred operations of ~1e-16 each on values of 0.01–0.1 m), its time
 *     the same sample;
 *   - the worst p50 and p99.73 of |along|, |cross|: the quantile (mc_quantile_ci of the sorted
 *     40 values) at each sample of the stop's grid, the grid made here from its definition
 *     (mc_run.h: of the stop's m samples every ⌈(m−1)/100⌉-th back from the last), maximised;
 *     the report's JSON prints 10 digits (%.10g), so 1e-9 relative;
 *   - the extremes: max and min of the cross- and along-track error over the stop, equal to
 *     the bit, and the departure fraction at a 4 cm margin counted from them.
 * Each check would fail on the whole run's window: the test asserts that the whole run's
 * worst (3σ along and cross: in the drive; each percentile's: over the whole run's grid) and
 * the whole run's departure count differ from the stop's.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "mc_departure.h"
#include "mc_ekf.h"
#include "mc_load.h"
#include "mc_mode.h"
#include "mc_report.h"
#include "mc_run.h"
#include "mc_stats.h"
#include "traj.h"
#include "traj_maneuver.h"

#include "test_main.h"
#include "test_scratch.h"
#include "test_util.h"

#define N_IT 40
#define OUTAGE_S 10.0
#define MARGIN_M 0.04

/* The drive of the case (above), shared with the ekf_gnss tests of the command line. */
#define DRIVE_YAML SOURCE_ROOT "/tests/data/short_drive.yaml"

static const char scene_yaml[] =
    "trajectory: drive.csv\n"
    "iterations: 40\n"
    "seed: 3\n"
    "imu:\n"
    "  gyro: {arw_mdps_rthz: 5, bis_dph: 5}\n"
    "  accel: {vrw_ug_rthz: 200, bis_ug: 50}\n"
    "navigation: {mode: ekf_gnss}\n"
    "gnss: {preset: rtk, lever_arm_m: [1.0, 0.0, -1.2], gaps_s: [2, 8]}\n"
    "outage_s: 10\n"
    "lane: {margin_m: 0.04}\n";

/* The run and every iteration's errors. */
typedef struct fixture {
    char dir[64];
    mc_scene sc;
    traj *tr;
    mc_result res;
    double *err_m; /* [N_IT · n · MC_N_CHAN] */
} fixture;

static void keep_errors(void *ctx, long k, const double *err_m)
{
    fixture *f = ctx;
    const size_t per = f->tr->n * MC_N_CHAN;
    memcpy(f->err_m + (size_t)k * per, err_m, per * sizeof *err_m);
}

static int setup(void **state)
{
    fixture *f = calloc(1, sizeof *f);
    assert_non_null(f);
    assert_int_equal(test_scratch_make(f->dir, sizeof f->dir, "stop-worst"), 0);
    char csv[256], scene[256];
    snprintf(csv, sizeof csv, "%s/drive.csv", f->dir);
    traj_maneuver m;
    traj *gen = NULL;
    ins_err e;
    assert_int_equal(traj_maneuver_read(DRIVE_YAML, &m, &e), INS_OK);
    assert_int_equal(traj_generate_maneuver(&m, &gen, &e), INS_OK);
    assert_int_equal(traj_write_csv(gen, csv, &e), INS_OK);
    traj_free(gen);
    test_scratch_write(f->dir, "g.yaml", scene_yaml, scene, sizeof scene);
    assert_int_equal(mc_load_inputs(scene, NULL, &f->sc, &f->tr, NULL, &e), INS_OK);
    const mc_run_cfg cfg = {
        .scene = &f->sc, .tr = f->tr, .iterations = N_IT, .seed = 3, .threads = 2};
    const mc_run_stats st = {.percentiles = 1, .extremes = 1};
    const mc_run_resume rs = {.stats = &st};
    assert_int_equal(mc_run_resumable(&cfg, &rs, &f->res, &e), INS_OK);
    f->err_m = malloc((size_t)N_IT * f->tr->n * MC_N_CHAN * sizeof *f->err_m);
    assert_non_null(f->err_m);
    assert_int_equal(mc_iterations_errors(&cfg, 0, N_IT, keep_errors, f, &e), INS_OK);
    *state = f;
    return 0;
}

static int teardown(void **state)
{
    fixture *f = *state;
    mc_result_free(&f->res);
    traj_free(f->tr);
    free(f->err_m);
    test_scratch_remove(f->dir);
    free(f);
    return 0;
}

static double err_at(const fixture *f, long it, size_t k, int chan)
{
    return f->err_m[((size_t)it * f->tr->n + k) * MC_N_CHAN + (size_t)chan];
}

/* The two-pass sample standard deviation of channel chan at sample k over the iterations. */
static double sigma_at(const fixture *f, size_t k, int chan)
{
    double mean = 0.0, ss = 0.0;
    for (long it = 0; it < N_IT; ++it) {
        mean += err_at(f, it, k, chan) / N_IT;
    }
    for (long it = 0; it < N_IT; ++it) {
        const double d = err_at(f, it, k, chan) - mean;
        ss += d * d;
    }
    return sqrt(ss / (N_IT - 1));
}

/* The sample of the largest σ of channel chan among samples k0 .. n−1 (ties: the earliest). */
static size_t argmax_sigma(const fixture *f, size_t k0, int chan)
{
    size_t best = k0;
    for (size_t k = k0; k < f->tr->n; ++k) {
        best = sigma_at(f, k, chan) > sigma_at(f, best, chan) ? k : best;
    }
    return best;
}

/* The report's JSON (`run --json`) into a malloc'd string. */
static char *report_json(const fixture *f, const mc_departure_in *dep)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&buf, &len);
    assert_non_null(m);
    const mc_report_in in = {.scene = &f->sc,
                             .tr = f->tr,
                             .res = &f->res,
                             .seed = 3,
                             .version = "test",
                             .departure = dep};
    mc_report_print_json(m, &in, f->dir);
    assert_int_equal(fclose(m), 0);
    return buf;
}

/* The number after "key": in the object of channel chan of the JSON text. */
static double json_value(const char *json, const char *chan, const char *key)
{
    char pat[64];
    snprintf(pat, sizeof pat, "\"%s\": {", chan);
    const char *p = strstr(json, pat);
    assert_non_null(p);
    snprintf(pat, sizeof pat, "\"%s\": ", key);
    p = strstr(p, pat);
    assert_non_null(p);
    return strtod(p + strlen(pat), NULL);
}

/* The outage sample as the mode records it: the first at which its aided channel is 0. */
static size_t outage_sample(const fixture *f)
{
    size_t n = 0, nc = 0;
    mc_acc_shape(f->res.acc, &n, &nc);
    return mc_gnss_outage_sample(f->res.acc, nc - MC_GNSS_N_EXTRA);
}

static void test_stop_first(void **state)
{
    const fixture *f = *state;
    assert_int_equal(outage_sample(f), (size_t)llround(OUTAGE_S / f->tr->dt_s));
    assert_int_equal(f->res.stop_first, outage_sample(f));
}

static void test_worst_3sigma(void **state)
{
    const fixture *f = *state;
    const size_t k0 = outage_sample(f);
    char *json = report_json(f, NULL);
    static const int chans[3] = {MC_CHAN_ALONG, MC_CHAN_CROSS, MC_CHAN_DOWN};
    for (int j = 0; j < 3; ++j) {
        const int c = chans[j];
        const size_t k = argmax_sigma(f, k0, c);
        if (c != MC_CHAN_DOWN) { /* the case's point: the whole run's worst is in the drive */
            assert_true(argmax_sigma(f, 0, c) < k0);
        }
        assert_rel_close(json_value(json, mc_chan_names[c], "worst_3sigma_m"),
                         3.0 * sigma_at(f, k, c), 1e-9);
        assert_close(json_value(json, mc_chan_names[c], "worst_3sigma_t_s"),
                     f->tr->t_s[k] - f->tr->t_s[0], 1e-9);
    }
    free(json);
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The largest p-quantile of |channel chan| over the samples of the grid of k0 .. n−1. */
static double worst_quantile(const fixture *f, size_t k0, int chan, double p)
{
    const size_t n = f->tr->n, m = n - k0;
    const size_t stride = (m - 1 + 99) / 100, n_grid = (m - 1) / stride;
    double x[N_IT], worst = -1.0;
    for (size_t g = 0; g < n_grid; ++g) {
        const size_t k = n - 1 - g * stride;
        for (long it = 0; it < N_IT; ++it) {
            x[it] = fabs(err_at(f, it, k, chan));
        }
        qsort(x, N_IT, sizeof x[0], cmp_double);
        double q, lo, hi;
        mc_quantile_ci(x, N_IT, p, 0.95, &q, &lo, &hi);
        worst = fmax(worst, q);
    }
    return worst;
}

static void test_worst_percentiles(void **state)
{
    const fixture *f = *state;
    const size_t k0 = outage_sample(f);
    char *json = report_json(f, NULL);
    static const int chans[2] = {MC_CHAN_ALONG, MC_CHAN_CROSS};
    static const double levels[2] = {0.50, 0.9973};
    static const char *const keys[2] = {"worst_stop_p50_m", "worst_stop_p99.73_m"};
    for (int j = 0; j < 2; ++j) {
        for (int l = 0; l < 2; ++l) {
            const double stop = worst_quantile(f, k0, chans[j], levels[l]);
            /* the whole run's grid (every 14th sample from the start) gives another answer */
            assert_true(fabs(worst_quantile(f, 0, chans[j], levels[l]) - stop) > 1e-6 * stop);
            assert_rel_close(json_value(json, mc_chan_names[chans[j]], keys[l]), stop, 1e-9);
        }
    }
    free(json);
}

static void test_extremes(void **state)
{
    const fixture *f = *state;
    const size_t k0 = outage_sample(f);
    assert_non_null(f->res.ext);
    long right_stop = 0, right_all = 0, left_stop = 0;
    for (long it = 0; it < N_IT; ++it) {
        double c_max = -INFINITY, c_min = INFINITY, a_max = -INFINITY, a_min = INFINITY;
        double c_min_all = INFINITY;
        for (size_t k = 0; k < f->tr->n; ++k) {
            const double c = err_at(f, it, k, MC_CHAN_CROSS), a = err_at(f, it, k, MC_CHAN_ALONG);
            c_min_all = fmin(c_min_all, c);
            if (k >= k0) {
                c_max = fmax(c_max, c);
                c_min = fmin(c_min, c);
                a_max = fmax(a_max, a);
                a_min = fmin(a_min, a);
            }
        }
        const double *x = f->res.ext + (size_t)it * MC_EXT_N;
        assert_true(x[MC_EXT_CROSS_MAX] == c_max && x[MC_EXT_CROSS_MIN] == c_min);
        assert_true(x[MC_EXT_ALONG_MAX] == a_max && x[MC_EXT_ALONG_MIN] == a_min);
        right_stop += c_min < -MARGIN_M;
        left_stop += c_max > MARGIN_M;
        right_all += c_min_all < -MARGIN_M;
    }
    assert_true(right_all > right_stop); /* the drive's crossings are not the stop's */
    mc_departure_mc mc;
    mc_departure_mc_of(&f->sc.lane, f->res.ext, N_IT, 0.95, &mc);
    assert_int_equal(mc.count[MC_DEP_RIGHT], right_stop);
    assert_int_equal(mc.count[MC_DEP_LEFT], left_stop);
}

TEST_MAIN_WITH(setup, teardown, cmocka_unit_test(test_stop_first),
               cmocka_unit_test(test_worst_3sigma), cmocka_unit_test(test_worst_percentiles),
               cmocka_unit_test(test_extremes))
