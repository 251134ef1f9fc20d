/*
 * test_ekf_library_exact.c - the default ekf tuning with every IMU of the shipped library
 * (the .yaml files of scenarios/imu) on the in-lane and the shoulder stop: nowhere more than 10 %
 * overconfident in the along- or cross-track 1σ, by the covariance analysis
 * (test_ekf_nees_exact.h) instead of a Monte Carlo.
 *
 * Expected values and why:
 * - the analysis's 1σ of the filter's position error about its mean, along and across the true
 *   heading, over the filter's own 1σ (its P on the noise-free run), at most 1.10 at every
 *   0.5 s from 0.5 s on (every 2 s in the quick tier). The analysis is the exact linear model
 *   of the filter the Monte Carlo runs (tests/test_ekf_nees_exact.c and test_ekf_library.sh
 *   check it against the Monte Carlo), so the ratio carries no sampling error: where
 *   tests/test_ekf_library.sh allows 10 % plus three standard errors of a 300-iteration Monte
 *   Carlo (1.10 + 0.19 at a ratio of 1.1) at about 2000 rows, this allows 10 %.
 * Without the signal-proportional input errors carried (doc/ekf.md "Input errors") the
 * worst ratio is 159 (the ASM330LHH, in-lane along at 8.5 s): it fails then.
 */
#include <dirent.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "test_ekf_nees_exact.h"
#include "test_main.h"
#include "test_mc_util.h"
#include "test_scratch.h"
#include "test_tier.h"

enum { MAX_IMUS = 32, MAX_STEPS = 96 };

/* The library's IMU files (the .yaml files of scenarios/imu), sorted, into names; their count. */
static size_t library_imus(char names[MAX_IMUS][128])
{
    DIR *d = opendir(SOURCE_ROOT "/scenarios/imu");
    assert_non_null(d);
    size_t n = 0;
    for (struct dirent *e; (e = readdir(d)) != NULL;) {
        const size_t len = strlen(e->d_name);
        if (len > 5 && len < 128 && strcmp(e->d_name + len - 5, ".yaml") == 0) {
            assert_true(n < MAX_IMUS);
            memcpy(names[n++], e->d_name, len + 1);
        }
    }
    closedir(d);
    qsort(names, n, sizeof names[0], (int (*)(const void *, const void *))strcmp);
    return n;
}

/*
 * The shipped stop scene SOURCE_ROOT/scenarios/stop with its imu: block replaced by the library
 * file imu and its trajectory made absolute, written to dir/scene.yaml, into path.
 */
static void scene_with_imu(const char *dir, const char *stop, const char *imu, char *path,
                           size_t size)
{
    char src[512], line[1024];
    snprintf(src, sizeof src, "%s/scenarios/%s", SOURCE_ROOT, stop);
    FILE *in = fopen(src, "r");
    assert_non_null(in);
    enum { TEXT_BYTES = 65536 };
    char *text = malloc(TEXT_BYTES);
    assert_non_null(text);
    size_t used = 0;
    int skip = 0;
    while (fgets(line, sizeof line, in) != NULL) {
        if (strncmp(line, "imu:", 4) == 0) {
            used += (size_t)snprintf(text + used, TEXT_BYTES - used, "imu: %s/scenarios/imu/%s\n",
                                     SOURCE_ROOT, imu);
            skip = 1;
        } else if (skip && strncmp(line, "  ", 2) == 0) {
            continue;
        } else if (strncmp(line, "trajectory: ../trajectories/", 28) == 0) {
            skip = 0;
            used += (size_t)snprintf(text + used, TEXT_BYTES - used, "trajectory: %s/%s",
                                     SOURCE_ROOT, line + 15);
        } else {
            skip = 0;
            used += (size_t)snprintf(text + used, TEXT_BYTES - used, "%s", line);
        }
        assert_true(used < TEXT_BYTES);
    }
    fclose(in);
    test_scratch_write(dir, "scene.yaml", text, path, size);
    free(text);
}

/* The largest ratio of the analysis's 1σ over the filter's on stop with imu, along and cross,
 * and the times they are at; printed. A ratio that is not finite fails the test. */
typedef struct worst_at {
    double along, along_t_s, cross, cross_t_s;
} worst_at;

static worst_at worst_ratio(const char *dir, const char *stop, const char *imu, double step_s)
{
    char path[512];
    scene_with_imu(dir, stop, imu, path, sizeof path);
    mc_scene sc;
    test_scene_read_ok(path, &sc);
    traj *tr = NULL;
    ins_err e;
    assert_int_equal(traj_read_csv(sc.trajectory_path, &tr, &e), INS_OK);
    size_t steps[MAX_STEPS], n = 0;
    for (double t = 0.5; n < MAX_STEPS; t += step_s) {
        const size_t k = (size_t)lround(t / tr->dt_s);
        if (k >= tr->n) {
            break;
        }
        steps[n++] = k;
    }
    nees_exact_at r[MAX_STEPS];
    nees_exact(&sc, tr, steps, n, r);
    worst_at w = {0.0, 0.0, 0.0, 0.0};
    for (size_t i = 0; i < n; ++i) {
        const double a = r[i].sigma_along_m / r[i].ekf_along_m;
        const double c = r[i].sigma_cross_m / r[i].ekf_cross_m;
        assert_true(isfinite(a) && isfinite(c));
        if (a > w.along) {
            w.along = a;
            w.along_t_s = (double)steps[i] * tr->dt_s;
        }
        if (c > w.cross) {
            w.cross = c;
            w.cross_t_s = (double)steps[i] * tr->dt_s;
        }
    }
    print_message("# %-36s %-32s along %.3f at %5.2f s, cross %.3f at %5.2f s\n", stop, imu,
                  w.along, w.along_t_s, w.cross, w.cross_t_s);
    traj_free(tr);
    return w;
}

static void test_library_within_ten_percent(void **state)
{
    (void)state;
    static const char *const stops[] = {"aggressive_in_lane_stop_ekf.yaml",
                                        "conservative_shoulder_stop_ekf.yaml"};
    const double step_s = test_tier_quick() ? 2.0 : 0.5;
    char names[MAX_IMUS][128], dir[64];
    const size_t n_imu = library_imus(names);
    assert_true(n_imu >= 8); /* the library as shipped: a lost directory fails */
    assert_int_equal(test_scratch_make(dir, sizeof dir, "ekf-library"), 0);
    double worst = 0.0;
    for (size_t s = 0; s < 2; ++s) {
        for (size_t i = 0; i < n_imu; ++i) {
            const worst_at w = worst_ratio(dir, stops[s], names[i], step_s);
            worst = fmax(worst, fmax(w.along, w.cross));
        }
    }
    test_scratch_remove(dir);
    print_message("# worst ratio %.3f (at most 1.10)\n", worst);
    /* above 0.5 as a floor of sanity: the seed IMU's ratio is about 1 (test_ekf_nees_exact.c) */
    assert_true(worst > 0.5 && worst <= 1.10);
}

TEST_MAIN(cmocka_unit_test(test_library_within_ten_percent))
