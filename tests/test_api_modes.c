/*
 * test_api_modes.c - strapsim_modes_json (strapsim.h, API version 6): the object of `strapsim
 * modes --json` from the library, on the golden EKF scene and on that scene made an ekf_gnss
 * scene by overrides (mode, a gnss: preset, outage_s 2 s, no pre-period, as
 * test_api_mode_gnss.c). Run under ASan too (the sanitizer build), which sees a leak or an
 * overrun of the text. That the text is the command's, key by key, is test_python_tables.py's
 * check (through the Python module); here the C contract:
 *
 *   - an ekf_gnss scene has four rows, the last ekf_gnss, ekf_gnss_omitted null, and the table
 *     at the stop's end: t_s is the trajectory's duration minus outage_s, to half a sample
 *     (the stop starts at the sample nearest outage_s, mc_load_stop);
 *   - its free-inertial row runs the stop alone: its 1 sigma cross is that of strapsim_run of
 *     the scene without gnss: in mode free_inertial with outage_s 2 (the loader cuts that
 *     trajectory at outage_s; the same noise streams), to 1e-9 relative (the text prints %.10g,
 *     strapsim_run has the double);
 *   - a scene without gnss: has three rows and says why there is no fourth; the EKF's
 *     per-source budget by default ("monte_carlo"), none with ekf_budget_iterations 0;
 *   - with an output directory the command's three files there, and its path in the text;
 *   - refusals (iterations 1, ekf_budget_iterations -2, NULLs) are STRAPSIM_ERR_INPUT naming
 *     what is wrong, *json untouched.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "strapsim.h"

#include "test_main.h"
#include "test_scratch.h"

#define SCENE SOURCE_ROOT "/tests/golden/scenes/ekf.yaml"
#define OUTAGE_S 2.0

static const char *const fused[] = {"navigation.mode=ekf_gnss", "gnss.preset=spp", "outage_s=2",
                                    "noise.pre_period_s=0"};
enum { N_FUSED = sizeof fused / sizeof fused[0] };

/* The number after the first occurrence of key in text, NaN when there is none. */
static double number_after(const char *text, const char *key)
{
    const char *p = strstr(text, key);
    return p != NULL ? strtod(p + strlen(key), NULL) : NAN;
}

/* Occurrences of s in text. */
static int count_of(const char *text, const char *s)
{
    int n = 0;
    for (const char *p = strstr(text, s); p != NULL; p = strstr(p + 1, s)) {
        ++n;
    }
    return n;
}

static strapsim_scene *open_set(const char *const *sets, size_t n, const char *mode)
{
    strapsim_error err = {0};
    strapsim_scene *s = NULL;
    assert_int_equal(strapsim_scene_open_mode(SCENE, sets, n, mode, &s, &err), STRAPSIM_OK);
    return s;
}

static void test_gnss_rows(void **state)
{
    (void)state;
    strapsim_scene *s = open_set(fused, N_FUSED, NULL);
    const strapsim_run_options opt = {.iterations = 4, .use_seed = 1, .seed = 3, .threads = 1};
    strapsim_error err = {0};
    char *json = NULL;
    assert_int_equal(strapsim_modes_json(s, &opt, 0, &json, &err), STRAPSIM_OK);
    assert_non_null(json);
    assert_int_equal(count_of(json, "{\"mode\": "), 4);
    assert_non_null(strstr(json, "{\"mode\": \"ekf_gnss\", \"iterations\": 4"));
    assert_non_null(strstr(json, "\"ekf_gnss_omitted\": null"));
    assert_non_null(strstr(json, "\"output_dir\": null}"));
    const double dt_s = strapsim_scene_duration_s(s) / (double)(strapsim_scene_samples(s) - 1);
    const double t_s = number_after(json, "\"t_s\": ");
    assert_true(fabs(t_s - (strapsim_scene_duration_s(s) - OUTAGE_S)) <= 0.5 * dt_s);
    /* the first row's cross: after its along's three keys */
    const char *fi = strstr(json, "{\"mode\": \"free_inertial\"");
    assert_non_null(fi);
    const double fi_cross = number_after(strstr(fi, "\"cross\": "), "\"sigma_m\": ");
    strapsim_json_free(json);
    strapsim_scene_free(s);

    static const char *const stop[] = {"outage_s=2", "noise.pre_period_s=0"};
    s = open_set(stop, 2, "free_inertial");
    strapsim_run_result r;
    assert_int_equal(strapsim_run(s, &opt, &r, &err), STRAPSIM_OK);
    const double want = r.sigma_m[STRAPSIM_CROSS];
    assert_true(want > 0 && fabs(fi_cross - want) <= 1e-9 * want);
    strapsim_scene_free(s);
}

static void test_plain_rows(void **state)
{
    (void)state;
    strapsim_scene *s = open_set(NULL, 0, NULL);
    const strapsim_run_options opt = {.iterations = 3, .use_seed = 1, .seed = 1, .threads = 1};
    strapsim_error err = {0};
    char *json = NULL;
    assert_int_equal(strapsim_modes_json(s, &opt, STRAPSIM_EKF_BUDGET_DEFAULT, &json, &err),
                     STRAPSIM_OK);
    assert_int_equal(count_of(json, "{\"mode\": "), 3);
    assert_null(strstr(json, "\"ekf_gnss\""));
    assert_non_null(strstr(json, "\"ekf_gnss_omitted\": \"the scene has no gnss: section"));
    assert_non_null(strstr(json, "\"budget\": \"monte_carlo\""));
    strapsim_json_free(json);
    json = NULL;
    assert_int_equal(strapsim_modes_json(s, &opt, 0, &json, &err), STRAPSIM_OK);
    assert_null(strstr(json, "\"budget\": \"monte_carlo\""));
    assert_int_equal(count_of(json, "\"budget\": \"exact\""), 2);
    strapsim_json_free(json);
    strapsim_scene_free(s);
}

static void test_output_dir(void **state)
{
    (void)state;
    char dir[64], out[128], path[160], key[200];
    assert_int_equal(test_scratch_make(dir, sizeof dir, "api-modes"), 0);
    snprintf(out, sizeof out, "%s/modes", dir);
    strapsim_scene *s = open_set(fused, N_FUSED, NULL);
    const strapsim_run_options opt = {
        .iterations = 2, .use_seed = 1, .seed = 1, .threads = 1, .output_dir = out};
    strapsim_error err = {0};
    char *json = NULL;
    assert_int_equal(strapsim_modes_json(s, &opt, 0, &json, &err), STRAPSIM_OK);
    snprintf(key, sizeof key, "\"output_dir\": \"%s\"}", out);
    assert_non_null(strstr(json, key));
    static const char *const files[] = {"modes.csv", "modes_budget.csv", "run.json"};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; ++i) {
        snprintf(path, sizeof path, "%s/%s", out, files[i]);
        assert_int_equal(access(path, R_OK), 0);
    }
    strapsim_json_free(json);
    strapsim_scene_free(s);
    test_scratch_remove(dir);
}

/* call refused with STRAPSIM_ERR_INPUT, *json left as it was, words in the message. */
static void refused(const strapsim_scene *s, const strapsim_run_options *opt, long nb,
                    const char *words)
{
    strapsim_error err = {0};
    char sentinel = 0;
    char *json = &sentinel;
    assert_int_equal(strapsim_modes_json(s, opt, nb, &json, &err), STRAPSIM_ERR_INPUT);
    assert_ptr_equal(json, &sentinel);
    assert_int_equal(err.status, STRAPSIM_ERR_INPUT);
    assert_non_null(strstr(err.message, words));
}

static void test_refusals(void **state)
{
    (void)state;
    strapsim_scene *s = open_set(NULL, 0, NULL);
    const strapsim_run_options one = {.iterations = 1};
    refused(s, &one, 0, "iterations: 1 (expected 0 for the scene's, or 2 to");
    const strapsim_run_options two = {.iterations = 2};
    refused(s, &two, -2, "ekf_budget_iterations: -2");
    refused(NULL, &two, 0, "strapsim_modes_json: the scene and json must not be NULL");
    strapsim_error err = {0};
    assert_int_equal(strapsim_modes_json(s, &two, 0, NULL, &err), STRAPSIM_ERR_INPUT);
    strapsim_scene_free(s);
}

TEST_MAIN(cmocka_unit_test(test_gnss_rows), cmocka_unit_test(test_plain_rows),
          cmocka_unit_test(test_output_dir), cmocka_unit_test(test_refusals))
