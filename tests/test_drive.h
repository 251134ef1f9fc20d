/*
 * test_drive.h - the fixture of the tests that navigate a generated drive (mode ekf_gnss and
 * the outage: test_gnss_mode.c, test_gnss_sweep.c, test_ekf_gnss_cov.c, test_outage.c): a
 * scratch directory (test_scratch.h) holding the trajectory CSV that the maneuver generator of
 * `strapsim generate` makes from a maneuver file or text, and the scene files written beside
 * it. Include after <cmocka.h>.
 */
#ifndef STRAPSIM_TEST_DRIVE_H
#define STRAPSIM_TEST_DRIVE_H

#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>

#include "test_scratch.h"
#include "traj.h"
#include "traj_maneuver.h"

/* The shipped drive: 120 s of cruise with lane changes, then the in-lane stop (200 Hz). */
#define TEST_DRIVE_SHIPPED SOURCE_ROOT "/trajectories/drives/highway_drive_then_in_lane_stop.yaml"

/* The seed's MEMS (Table 2.2) as the imu: section of a scene. */
#define TEST_DRIVE_SEED_IMU                                                                        \
    "imu:\n  gyro: {arw_mdps_rthz: 5, bis_dph: 5}\n  accel: {vrw_ug_rthz: 200, bis_ug: 50}\n"

typedef struct test_drive {
    char dir[64];        /* the scratch directory */
    char drive_csv[128]; /* the generated drive in it */
} test_drive;

/*
 * test_drive_generate - the maneuver file maneuver_yaml generated, its first n samples (0: all)
 * written to csv_path. Returns 0, or -1 with the error printed.
 */
static inline int test_drive_generate(const char *maneuver_yaml, size_t n, const char *csv_path)
{
    traj_maneuver m;
    traj *tr = NULL;
    ins_err e;
    int rc = 0;
    if (traj_maneuver_read(maneuver_yaml, &m, &e) != INS_OK ||
        traj_generate_maneuver(&m, &tr, &e) != INS_OK) {
        print_error("%s\n", e.msg);
        rc = -1;
    } else {
        traj head = *tr; /* a view of the first samples */
        head.n = n > 0 && n < tr->n ? n : tr->n;
        if (traj_write_csv(&head, csv_path, &e) != INS_OK) {
            print_error("%s\n", e.msg);
            rc = -1;
        }
    }
    traj_free(tr);
    return rc;
}

/*
 * test_drive_generate_text - the maneuver text written to dir/yaml_name, then generated as
 * test_drive_generate does. Returns 0, or -1 with the error printed.
 */
static inline int test_drive_generate_text(const char *dir, const char *yaml_name, const char *text,
                                           size_t n, const char *csv_path)
{
    char yaml[160];
    snprintf(yaml, sizeof yaml, "%s/%s", dir, yaml_name);
    FILE *fp = fopen(yaml, "w");
    int rc = fp != NULL && fputs(text, fp) >= 0 ? 0 : -1;
    rc = (fp != NULL && fclose(fp) == 0) ? rc : -1;
    if (rc != 0) {
        print_error("could not write %s\n", yaml);
        return -1;
    }
    return test_drive_generate(yaml, n, csv_path);
}

/*
 * test_drive_setup - a cmocka group set-up: a fresh scratch directory /tmp/strapsim-TAG.XXXXXX
 * with the drive dir/csv_name, the first n samples (0: all) of the maneuver file maneuver_yaml,
 * or, when text is not NULL, of the maneuver text written to dir/drive.yaml (maneuver_yaml then
 * NULL). *state is the fixture (test_drive_teardown frees it). Returns 0, or -1 with nothing
 * left behind.
 */
static inline int test_drive_setup(void **state, const char *tag, const char *maneuver_yaml,
                                   const char *text, size_t n, const char *csv_name)
{
    test_drive *f = calloc(1, sizeof *f);
    if (f == NULL || test_scratch_make(f->dir, sizeof f->dir, tag) != 0) {
        free(f);
        return -1;
    }
    snprintf(f->drive_csv, sizeof f->drive_csv, "%s/%s", f->dir, csv_name);
    const int rc = text != NULL
                       ? test_drive_generate_text(f->dir, "drive.yaml", text, n, f->drive_csv)
                       : test_drive_generate(maneuver_yaml, n, f->drive_csv);
    if (rc != 0) {
        test_scratch_remove(f->dir);
        free(f);
        return -1;
    }
    *state = f;
    return 0;
}

/* test_drive_teardown - the group tear-down of test_drive_setup: the directory removed. */
static inline int test_drive_teardown(void **state)
{
    test_drive *f = *state;
    test_scratch_remove(f->dir);
    free(f);
    return 0;
}

/*
 * test_drive_scene - the scene file dir/name of the fixture f: "trajectory: <its drive>" and
 * then the lines printf makes of fmt; its path into path (size bytes). Fails the test on an
 * error.
 */
static inline void test_drive_scene(const test_drive *f, const char *name, char *path, size_t size,
                                    const char *fmt, ...) __attribute__((format(printf, 5, 6)));
static inline void test_drive_scene(const test_drive *f, const char *name, char *path, size_t size,
                                    const char *fmt, ...)
{
    snprintf(path, size, "%s/%s", f->dir, name);
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    fprintf(fp, "trajectory: %s\n", f->drive_csv);
    va_list ap;
    va_start(ap, fmt);
    vfprintf(fp, fmt, ap);
    va_end(ap);
    assert_int_equal(fclose(fp), 0);
}

#endif
