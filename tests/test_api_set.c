/*
 * test_api_set.c - the entry points of API version 2 (strapsim.h):
 * strapsim_scene_open_set and strapsim_run_series. Expected values and their
 * sources: an override of `iterations` is what strapsim_scene_iterations then
 * reports (the reader's value, exact); a series' last row is the final-time
 * result of the same run (strapsim_run_result: equal bits, one computation);
 * its t_s runs from 0 to strapsim_scene_duration_s (the trajectory's times);
 * a run with a series gives the bits of one without (the series only reads
 * the statistics). The refusals are the header's: more than
 * STRAPSIM_SETS_MAX overrides, a NULL text, a NULL series, a bad value
 * (the reader's "--set KEY:" message); outputs untouched then.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>

#include <cmocka.h>

#include "strapsim.h"

#define SCENE SOURCE_ROOT "/scenarios/stationary.yaml"

static void test_open_set_applies(void **state)
{
    (void)state;
    strapsim_error err = {0};
    strapsim_scene *s = NULL;
    const char *sets[] = {"iterations=7", "seed=11", "imu.gyro.arw_mdps_rthz=[2, 2, 4]"};
    assert_int_equal(strapsim_scene_open_set(SCENE, sets, 3, &s, &err), STRAPSIM_OK);
    assert_int_equal(strapsim_scene_iterations(s), 7);
    assert_int_equal(strapsim_scene_seed(s), 11);
    strapsim_scene_free(s);
    s = NULL;
    assert_int_equal(strapsim_scene_open_set(SCENE, NULL, 0, &s, &err), STRAPSIM_OK);
    strapsim_scene *plain = NULL;
    assert_int_equal(strapsim_scene_open(SCENE, &plain, &err), STRAPSIM_OK);
    assert_int_equal(strapsim_scene_iterations(s), strapsim_scene_iterations(plain));
    strapsim_scene_free(plain);
    strapsim_scene_free(s);
}

static void test_open_set_refuses(void **state)
{
    (void)state;
    strapsim_error err = {0};
    strapsim_scene *s = NULL;
    const char *many[STRAPSIM_SETS_MAX + 1];
    for (size_t i = 0; i <= STRAPSIM_SETS_MAX; ++i) {
        many[i] = "iterations=3";
    }
    assert_int_equal(strapsim_scene_open_set(SCENE, many, STRAPSIM_SETS_MAX + 1, &s, &err),
                     STRAPSIM_ERR_INPUT);
    assert_non_null(strstr(err.message, "33 overrides (expected at most 32)"));
    const char *with_null[] = {"iterations=3", NULL};
    assert_int_equal(strapsim_scene_open_set(SCENE, with_null, 2, &s, &err), STRAPSIM_ERR_INPUT);
    assert_non_null(strstr(err.message, "override 1 must not be NULL"));
    assert_int_equal(strapsim_scene_open_set(SCENE, NULL, 1, &s, &err), STRAPSIM_ERR_INPUT);
    const char *bad[] = {"iterations=many"};
    assert_int_equal(strapsim_scene_open_set(SCENE, bad, 1, &s, &err), STRAPSIM_ERR_INPUT);
    assert_non_null(strstr(err.message, "--set iterations"));
    assert_null(s);
    assert_int_equal(strapsim_scene_open_set(NULL, NULL, 0, &s, &err), STRAPSIM_ERR_INPUT);
    assert_non_null(strstr(err.message, "strapsim_scene_open_set"));
    assert_int_equal(STRAPSIM_API_VERSION, strapsim_api_version());
}

static void test_run_series(void **state)
{
    (void)state;
    strapsim_error err = {0};
    strapsim_scene *s = NULL;
    assert_int_equal(strapsim_scene_open(SCENE, &s, &err), STRAPSIM_OK);
    strapsim_run_options opt = {.iterations = 12, .use_seed = 1, .seed = 4, .threads = 2};
    strapsim_run_result r = {0}, plain = {0};
    strapsim_series sr = {0};
    assert_int_equal(strapsim_run_series(s, &opt, &r, &sr, &err), STRAPSIM_OK);
    assert_int_equal(strapsim_run(s, &opt, &plain, &err), STRAPSIM_OK);
    const size_t n = strapsim_scene_samples(s), k = n - 1;
    assert_int_equal(sr.n, n);
    assert_true(sr.t_s[0] == 0.0 && sr.t_s[k] == strapsim_scene_duration_s(s));
    for (int c = 0; c < STRAPSIM_N_AXES; ++c) {
        assert_true(sr.sigma_m[k * STRAPSIM_N_AXES + c] == r.sigma_m[c]);
        assert_true(sr.mean_m[k * STRAPSIM_N_AXES + c] == r.mean_m[c]);
        const double lin = sr.lin_sigma_m[k * STRAPSIM_N_AXES + c];
        assert_true(lin == r.lin_sigma_m[c] || (isnan(lin) && isnan(r.lin_sigma_m[c])));
        assert_true(r.sigma_m[c] == plain.sigma_m[c]);
    }
    strapsim_series_free(&sr);
    assert_null(sr.t_s);
    assert_int_equal(sr.n, 0);
    strapsim_series_free(&sr); /* a zeroed struct is fine */
    strapsim_series_free(NULL);
    strapsim_run_result untouched = {.iterations = -5};
    assert_int_equal(strapsim_run_series(s, &opt, &untouched, NULL, &err), STRAPSIM_ERR_INPUT);
    assert_non_null(strstr(err.message, "strapsim_run_series"));
    assert_int_equal(untouched.iterations, -5);
    strapsim_scene_free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_open_set_applies),
        cmocka_unit_test(test_open_set_refuses),
        cmocka_unit_test(test_run_series),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
