/*
 * test_traj_util.h - the noise-free strap-down of a trajectory and the
 * catalogue of bad files, shared by the trajectory tests (test_traj.c,
 * test_maneuver.c, test_import.c).
 * Include after <cmocka.h>.
 */
#ifndef STRAPSIM_TEST_TRAJ_UTIL_H
#define STRAPSIM_TEST_TRAJ_UTIL_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ins_strapdown.h"
#include "traj.h"

/* *max = |a − b| when that is larger (or NaN: a NaN error stays NaN and fails any bound). */
static inline void test_max_abs_diff(double *max, double a, double b)
{
    const double d = fabs(a - b);
    if (!(d <= *max)) {
        *max = d;
    }
}

/*
 * test_strapdown_traj - Euler strap-down of tr's IMU columns (body rates,
 * specific force) from its first state; on_step (NULL: none) sees every
 * state. Fails the test on an error. Returns the final position error (m,
 * largest axis) and attitude error (rad, largest angle) against tr's last
 * state.
 */
static inline void test_strapdown_traj(const traj *tr, ins_step_fn on_step, void *ctx,
                                       double *pos_m, double *att_rad)
{
    double *fsp = malloc(3 * tr->n * sizeof(double));
    assert_non_null(fsp);
    for (size_t k = 0; k < tr->n; k++) {
        traj_specific_force(tr, k, &fsp[3 * k]);
    }
    ins_strapdown_cfg cfg;
    ins_strapdown_cfg_init(&cfg, tr->dt_s, tr->gravity_mps2);
    cfg.t0_s = tr->t_s[0]; /* messages only */
    ins_nav_state x0, last;
    memcpy(x0.p_n_m, tr->p_n_m, sizeof x0.p_n_m);
    memcpy(x0.v_n_mps, tr->v_n_mps, sizeof x0.v_n_mps);
    memcpy(x0.att_rad, tr->att_rad, sizeof x0.att_rad);
    ins_err err = {{0}};
    ins_status st = ins_strapdown_euler_run(&cfg, &x0, tr->n, tr->gyro_radps, fsp, NULL, &last,
                                            on_step, ctx, &err);
    free(fsp);
    if (st != INS_OK) {
        fail_msg("ins_strapdown_euler_run: %s", err.msg);
    }
    const size_t e = 3 * (tr->n - 1);
    *pos_m = *att_rad = 0.0;
    for (int i = 0; i < 3; i++) {
        test_max_abs_diff(pos_m, last.p_n_m[i], tr->p_n_m[e + i]);
        test_max_abs_diff(att_rad, last.att_rad[i], tr->att_rad[e + i]);
    }
}

/*
 * test_bad_catalogue - each row "FILE<TAB>MESSAGE" of the catalogue of bad
 * files tsv (lines starting with '#' or without a tab skipped) given to
 * check(path, FILE, MESSAGE), path dir/FILE; check fails the test when the
 * reader does not refuse the file with that message. Returns the rows.
 */
static inline int test_bad_catalogue(const char *tsv, const char *dir,
                                     void (*check)(const char *path, const char *file,
                                                   const char *want))
{
    FILE *fp = fopen(tsv, "r");
    assert_non_null(fp);
    char line[1024];
    int rows = 0;
    while (fgets(line, sizeof line, fp) != NULL) {
        char *tab = strchr(line, '\t');
        if (line[0] == '#' || tab == NULL) {
            continue;
        }
        *tab = '\0';
        char *want = tab + 1;
        want[strcspn(want, "\r\n")] = '\0';
        char path[1200];
        snprintf(path, sizeof path, "%s/%s", dir, line);
        check(path, line, want);
        rows++;
    }
    fclose(fp);
    return rows;
}

#endif
