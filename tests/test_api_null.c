/*
 * test_api_null.c - the public C API (strapsim.h) given NULL where it needs a
 * pointer: each call returns STRAPSIM_ERR_INPUT with a message naming the
 * call, never dereferences it (the header's promise never to end the
 * process), the JSON calls of API version 3 and the worst-stop run of
 * version 5 included. The expected values
 * are the header's: the status, the message
 * "CALL: ... must not be NULL", the getters' NULL / 0 / NaN.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>

#include <cmocka.h>

#include "strapsim.h"

#include "test_main.h"

#define SCENE SOURCE_ROOT "/scenarios/stationary.yaml"

/* The call failed with STRAPSIM_ERR_INPUT and a message that names it. */
static void refused(strapsim_status st, const strapsim_error *err, const char *call)
{
    assert_int_equal(st, STRAPSIM_ERR_INPUT);
    assert_int_equal(err->status, STRAPSIM_ERR_INPUT);
    assert_non_null(strstr(err->message, call));
    assert_non_null(strstr(err->message, "must not be NULL"));
}

static void test_open_null(void **state)
{
    (void)state;
    strapsim_error err = {0};
    strapsim_scene *s = NULL;
    refused(strapsim_scene_open(SCENE, NULL, &err), &err, "strapsim_scene_open");
    refused(strapsim_scene_open(NULL, &s, &err), &err, "strapsim_scene_open");
    assert_null(s);
    assert_int_equal(strapsim_scene_open(NULL, &s, NULL), STRAPSIM_ERR_INPUT); /* err NULL too */
    refused(strapsim_scene_open_mode(NULL, NULL, 0, "ekf", &s, &err), &err,
            "strapsim_scene_open_mode");
    refused(strapsim_scene_open_mode(SCENE, NULL, 0, NULL, NULL, &err), &err,
            "strapsim_scene_open_mode");
    assert_null(s);
}

static void test_getters_null(void **state)
{
    (void)state;
    assert_null(strapsim_scene_name(NULL));
    assert_null(strapsim_scene_path(NULL));
    assert_int_equal(strapsim_scene_samples(NULL), 0);
    assert_true(isnan(strapsim_scene_duration_s(NULL)));
    assert_int_equal(strapsim_scene_iterations(NULL), 0);
    assert_int_equal(strapsim_scene_seed(NULL), 0);
    strapsim_scene_free(NULL);
    strapsim_budget_free(NULL);
    strapsim_json_free(NULL);
}

static void test_calls_null(void **state)
{
    (void)state;
    strapsim_error err = {0};
    strapsim_scene *s = NULL;
    assert_int_equal(strapsim_scene_open(SCENE, &s, &err), STRAPSIM_OK);
    strapsim_run_options opt = {.iterations = 2, .threads = 1};
    strapsim_run_result r;
    strapsim_budget b = {0};
    refused(strapsim_run(NULL, &opt, &r, &err), &err, "strapsim_run");
    refused(strapsim_run(s, &opt, NULL, &err), &err, "strapsim_run");
    refused(strapsim_predict(s, NULL, &err), &err, "strapsim_predict");
    refused(strapsim_predict(NULL, &b, &err), &err, "strapsim_predict");
    refused(strapsim_budget_run(NULL, &opt, &b, &err), &err, "strapsim_budget_run");
    refused(strapsim_budget_run(s, &opt, NULL, &err), &err, "strapsim_budget_run");
    assert_int_equal(strapsim_run(NULL, NULL, NULL, NULL), STRAPSIM_ERR_INPUT);
    strapsim_worst_stop w;
    refused(strapsim_run_worst_stop(s, &opt, &r, NULL, NULL, NULL, &err), &err,
            "strapsim_run_worst_stop");
    refused(strapsim_run_worst_stop(NULL, &opt, &r, NULL, NULL, &w, &err), &err,
            "strapsim_run_worst_stop");
    refused(strapsim_run_worst_stop(s, &opt, NULL, NULL, NULL, &w, &err), &err,
            "strapsim_run_worst_stop");
    char *json = NULL;
    const strapsim_scene *one[1] = {s}, *none[1] = {NULL};
    const double at_s[1] = {1.0};
    const strapsim_tradeoff_options to = {
        .axis = STRAPSIM_CROSS, .k_sigma = 3, .limit_m = 1, .at_s = at_s, .n_times = 1};
    refused(strapsim_compare_json(NULL, NULL, 1, NULL, &json, &err), &err, "strapsim_compare_json");
    refused(strapsim_compare_json(one, NULL, 1, NULL, NULL, &err), &err, "strapsim_compare_json");
    refused(strapsim_compare_json(none, NULL, 1, NULL, &json, &err), &err, "strapsim_compare_json");
    refused(strapsim_tradeoff_json(NULL, &to, &json, &err), &err, "strapsim_tradeoff_json");
    refused(strapsim_tradeoff_json(s, NULL, &json, &err), &err, "strapsim_tradeoff_json");
    refused(strapsim_tradeoff_json(s, &to, NULL, &err), &err, "strapsim_tradeoff_json");
    assert_null(json);
    /* the scene is still good after the refusals: a run of 2 iterations */
    assert_int_equal(strapsim_run(s, &opt, &r, &err), STRAPSIM_OK);
    assert_int_equal(r.iterations, 2);
    strapsim_scene_free(s);
}

TEST_MAIN(cmocka_unit_test(test_open_null), cmocka_unit_test(test_getters_null),
          cmocka_unit_test(test_calls_null))
