/*
 * test_ekf_tangent.h - the checks shared by the tests of the closed loop's covariance analysis
 * (test_ekf_cov.c: the filter on wheel speed; test_ekf_gnss_cov.c: with GNSS fixes): the
 * filter's inputs at the ins level, one perturbation of every input, the tangent model against
 * the filter run on perturbed inputs, the adjoint against the forward pass, and the per-source
 * budget's Monte Carlo against the exact 1σ. Without fixes (n_fix 0) every check calls the
 * forms without _gnss (ins_ekf_run, ins_ekf_tangent_new, _forward, _adjoint), so each test keeps
 * exercising the entry points it did. Include after <cmocka.h>.
 */
#ifndef STRAPSIM_TEST_EKF_TANGENT_H
#define STRAPSIM_TEST_EKF_TANGENT_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ins_ekf.h"
#include "ins_ekf_cov.h"
#include "ins_rng.h"
#include "mc_budget.h"
#include "mc_ekf.h"
#include "mc_run.h"
#include "mc_scene.h"
#include "mc_stats.h"
#include "traj.h"
#include "traj_nav.h"

/* The filter's inputs on a trajectory: mode ekf's tuning of a scene, the mechanism, the true
 * speed at each update; the fixes (fix[g.n_fix], g.fix = fix) when the test adds them (NULL
 * and 0 without). */
typedef struct test_ekf_case {
    traj *tr;
    traj_nav_input nav;
    ins_ekf_tuning t;
    double p0[INS_EKF_NX * INS_EKF_NX];
    ins_strapdown_cfg cfg;
    double *speed; /* [n] */
    ins_gnss_fix *fix;
    ins_ekf_gnss g;
} test_ekf_case;

/*
 * test_ekf_case_make - the case of trajectory tr (taken: test_ekf_case_free frees it) and the
 * tuning the engine gives scene sc (mc_ekf_nav_tuning: the input reference at rest and, in mode
 * ekf on a tyre with slip, its model), gravity on, no fix. Fails the test on an error.
 */
static inline void test_ekf_case_make(traj *tr, const mc_scene *sc, test_ekf_case *c)
{
    memset(c, 0, sizeof *c);
    c->tr = tr;
    ins_err e;
    assert_int_equal(traj_nav_input_make(tr, TRAJ_GRAVITY_ON, &c->nav, &e), INS_OK);
    assert_int_equal(mc_ekf_nav_tuning(sc, &c->nav, c->p0, &c->t, &e), INS_OK);
    traj_nav_strapdown_cfg(&c->nav, 1, &c->cfg);
    const size_t n = tr->n;
    c->speed = malloc(n * sizeof *c->speed);
    assert_non_null(c->speed);
    for (size_t k = 0; k < n; ++k) {
        const double *v = tr->v_n_mps + 3 * k;
        c->speed[k] = k % c->t.update_stride == 0 ? hypot(v[0], v[1]) : NAN;
    }
}

static inline void test_ekf_case_free(test_ekf_case *c)
{
    traj_nav_input_free(&c->nav);
    traj_free(c->tr);
    free(c->speed);
    free(c->fix);
}

/* Normal deviates of 1σ scale into x[len] (a fixed Philox stream of that key). */
static inline void test_ekf_normals(uint64_t key, double scale, double *x, size_t len)
{
    ins_rng rng;
    ins_rng_init(&rng, 20261224u, 0, key);
    ins_rng_gauss_fill(&rng, x, len);
    for (size_t i = 0; i < len; ++i) {
        x[i] *= scale;
    }
}

/* One perturbation of size eps: δu (gyro 1e-4 rad/s, accel 1e-3 m/s²), δz (0.01 m/s), δg
 * (0.05 m, 0.05 m/s per fix and axis; NULL without a fix), δx0 (0.1 m, 0.01 m/s, 1 mrad). */
typedef struct test_ekf_perturbation {
    double *du, *dz, *dg, dx0[9];
} test_ekf_perturbation;

/* Each block its own Philox key, numbered in the order drawn: δu 1, δz 2, δg 3 (with fixes),
 * δx0 the next. */
static inline void test_ekf_perturbation_make(size_t n, size_t n_fix, double eps,
                                              test_ekf_perturbation *p)
{
    p->du = malloc(6 * n * sizeof *p->du);
    p->dz = malloc(n * sizeof *p->dz);
    p->dg = n_fix > 0 ? malloc(6 * n_fix * sizeof *p->dg) : NULL;
    assert_true(p->du && p->dz && (n_fix == 0 || p->dg));
    test_ekf_normals(1, eps, p->du, 6 * n);
    for (size_t k = 0; k < n; ++k) {
        for (int j = 0; j < 6; ++j) {
            p->du[6 * k + j] *= j < 3 ? 1e-4 : 1e-3;
        }
    }
    test_ekf_normals(2, 0.01 * eps, p->dz, n);
    uint64_t key = 3;
    if (n_fix > 0) {
        test_ekf_normals(key++, 0.05 * eps, p->dg, 6 * n_fix);
    }
    test_ekf_normals(key, eps, p->dx0, 9);
    for (int i = 0; i < 9; ++i) {
        p->dx0[i] *= i < 3 ? 0.1 : i < 6 ? 0.01 : 1e-3;
    }
}

static inline void test_ekf_perturbation_free(test_ekf_perturbation *p)
{
    free(p->du), free(p->dz), free(p->dg);
}

/* The filter of case c run on inputs perturbed by p, its position into pos[3n]. */
static inline void test_ekf_run_perturbed(const test_ekf_case *c, const test_ekf_perturbation *p,
                                          double *pos)
{
    const size_t n = c->tr->n, nf = c->g.n_fix;
    double *gyro = malloc(3 * n * sizeof *gyro), *fsp = malloc(3 * n * sizeof *fsp);
    double *speed = malloc(n * sizeof *speed);
    ins_gnss_fix *fix = nf > 0 ? malloc(nf * sizeof *fix) : NULL;
    assert_true(gyro && fsp && speed && (nf == 0 || fix));
    for (size_t k = 0; k < n; ++k) {
        for (int j = 0; j < 3; ++j) {
            gyro[3 * k + j] = c->tr->gyro_radps[3 * k + j] + p->du[6 * k + j];
            fsp[3 * k + j] = c->nav.f_b_mps2[3 * k + j] + p->du[6 * k + 3 + j];
        }
        speed[k] = c->speed[k] + p->dz[k];
    }
    for (size_t j = 0; j < nf; ++j) {
        fix[j] = c->fix[j];
        for (int a = 0; a < 3; ++a) {
            fix[j].p_n_m[a] += p->dg[6 * j + a];
            fix[j].v_n_mps[a] += p->dg[6 * j + 3 + a];
        }
    }
    ins_nav_state x0 = c->nav.x0;
    for (int i = 0; i < 3; ++i) {
        x0.p_n_m[i] += p->dx0[i];
        x0.v_n_mps[i] += p->dx0[3 + i];
        x0.att_rad[i] += p->dx0[6 + i];
    }
    ins_ekf_gnss g = c->g;
    g.fix = fix;
    const ins_ekf_out out = {.p_est_m = pos};
    ins_err e;
    const ins_status st =
        nf == 0 ? ins_ekf_run(&c->t, &c->cfg, &x0, n, gyro, fsp, speed, &out, &e)
                : ins_ekf_run_gnss(&c->t, &c->cfg, &x0, n, gyro, fsp, speed, NULL, &g, &out, &e);
    assert_int_equal(st, INS_OK);
    free(gyro), free(fsp), free(speed), free(fix);
}

/* The tangent model of case c about its noise-free inputs (filter position into pos0[3n] when
 * not NULL). */
static inline ins_ekf_tangent *test_ekf_tangent(const test_ekf_case *c, double *pos0)
{
    ins_err e;
    ins_ekf_tangent *m =
        c->g.n_fix == 0
            ? ins_ekf_tangent_new(&c->t, &c->cfg, &c->nav.x0, c->tr->n, c->tr->gyro_radps,
                                  c->nav.f_b_mps2, c->speed, pos0, &e)
            : ins_ekf_tangent_new_gnss(&c->t, &c->cfg, &c->nav.x0, c->tr->n, c->tr->gyro_radps,
                                       c->nav.f_b_mps2, c->speed, &c->g, pos0, &e);
    if (m == NULL) {
        fail_msg("%s", e.msg);
    }
    assert_int_equal(ins_ekf_tangent_n_fix(m), c->g.n_fix);
    return m;
}

/* The forward response d[16n] of model m (of case c) to perturbation p. */
static inline void test_ekf_forward(const test_ekf_case *c, const ins_ekf_tangent *m,
                                    const test_ekf_perturbation *p, double *d)
{
    if (c->g.n_fix == 0) {
        ins_ekf_tangent_forward(m, p->dx0, p->du, p->dz, d);
        return;
    }
    ins_err e;
    assert_int_equal(ins_ekf_tangent_forward_gnss(m, p->dx0, p->du, p->dz, p->dg, d, &e), INS_OK);
}

/* max over k of |filter(perturbed) − filter(nominal) − D_pos| and of |D_pos| (m). */
static inline void test_ekf_linearisation_error(const test_ekf_case *c, const ins_ekf_tangent *m,
                                                const double *pos0, double eps, double *res_m,
                                                double *size_m)
{
    const size_t n = c->tr->n;
    test_ekf_perturbation p;
    test_ekf_perturbation_make(n, c->g.n_fix, eps, &p);
    double *pos = malloc(3 * n * sizeof *pos), *d = malloc(16 * n * sizeof *d);
    assert_true(pos && d);
    test_ekf_run_perturbed(c, &p, pos);
    test_ekf_forward(c, m, &p, d);
    *res_m = *size_m = 0.0;
    for (size_t k = 0; k < n; ++k) {
        for (int i = 0; i < 3; ++i) {
            *res_m = fmax(*res_m, fabs(pos[3 * k + i] - pos0[3 * k + i] - d[16 * k + i]));
            *size_m = fmax(*size_m, fabs(d[16 * k + i]));
        }
    }
    test_ekf_perturbation_free(&p);
    free(pos), free(d);
}

/* The largest response |D_pos| (m) and residual (m) at the perturbation eps (s1, r1) and at
 * eps/10 (s2, r2). */
typedef struct test_ekf_residuals {
    double r1, s1, r2, s2;
} test_ekf_residuals;

/*
 * test_ekf_tangent_first_order - the model of case c against the filter, labelled label in the
 * printed line: the response at the perturbation (attitude errors of mrad) is over 1 cm, the
 * residual second order: under 3 % of the response at eps, and a tenth of eps leaves a
 * hundredth of it (a factor 30 allows the rounding of the difference of two runs). Returns the
 * responses and residuals, for the caller's own checks.
 */
static inline test_ekf_residuals test_ekf_tangent_first_order(const test_ekf_case *c,
                                                              const char *label)
{
    double *pos0 = malloc(3 * c->tr->n * sizeof *pos0);
    assert_non_null(pos0);
    ins_ekf_tangent *m = test_ekf_tangent(c, pos0);
    test_ekf_residuals r;
    test_ekf_linearisation_error(c, m, pos0, 1.0, &r.r1, &r.s1);
    test_ekf_linearisation_error(c, m, pos0, 0.1, &r.r2, &r.s2);
    fprintf(stderr, "# %s: |D| %.3g m, residual %.3g m; at eps/10: %.3g m, %.3g m\n", label, r.s1,
            r.r1, r.s2, r.r2);
    assert_true(r.s1 > 1e-2);
    assert_true(r.r1 < 3e-2 * r.s1);
    assert_true(r.r2 < r.r1 / 30.0);
    ins_ekf_tangent_free(m);
    free(pos0);
    return r;
}

/* Σ w·δ over len products added to *y in order, and Σ |w·δ| to *mag. */
static inline void test_ekf_dot(const double *w, const double *x, size_t len, double *y,
                                double *mag)
{
    for (size_t i = 0; i < len; ++i) {
        *y += w[i] * x[i];
        *mag += fabs(w[i] * x[i]);
    }
}

/*
 * test_ekf_adjoint_is_transpose - for every one of the 16 states at each of outs[n_outs], the
 * adjoint's weights of model (of case c) dotted with one perturbation against the forward pass's
 * output: two orders of summation of the same products, equal to the rounding of the largest
 * terms (1e-12 of Σ|w·δ|).
 */
static inline void test_ekf_adjoint_is_transpose(const test_ekf_case *c, const size_t *outs,
                                                 size_t n_outs)
{
    const size_t n = c->tr->n, nf = c->g.n_fix;
    ins_ekf_tangent *m = test_ekf_tangent(c, NULL);
    test_ekf_perturbation p;
    test_ekf_perturbation_make(n, nf, 1.0, &p);
    double *d = malloc(16 * n * sizeof *d), *wu = malloc(6 * n * sizeof *wu);
    double *wz = malloc(n * sizeof *wz), *wg = nf > 0 ? malloc(6 * nf * sizeof *wg) : NULL;
    double wx[9];
    assert_true(d && wu && wz && (nf == 0 || wg));
    test_ekf_forward(c, m, &p, d);
    for (size_t o = 0; o < n_outs; ++o) {
        const size_t k_out = outs[o];
        for (int comp = 0; comp < 16; ++comp) {
            double sel[16] = {0};
            sel[comp] = 1.0;
            ins_err e;
            if (nf == 0) {
                ins_ekf_tangent_adjoint(m, k_out, sel, wu, wz, wx);
            } else {
                assert_int_equal(ins_ekf_tangent_adjoint_gnss(m, k_out, sel, wu, wz, wg, wx, &e),
                                 INS_OK);
            }
            double mag = 0.0, y = 0.0;
            for (size_t j = 0; j <= k_out; ++j) {
                test_ekf_dot(wu + 6 * j, p.du + 6 * j, 6, &y, &mag);
                test_ekf_dot(wz + j, p.dz + j, 1, &y, &mag);
            }
            test_ekf_dot(wg, p.dg, 6 * nf, &y, &mag);
            test_ekf_dot(wx, p.dx0, 9, &y, &mag);
            assert_true(fabs(y - d[16 * k_out + comp]) <= 1e-12 * mag + 1e-300);
        }
    }
    test_ekf_perturbation_free(&p);
    free(d), free(wu), free(wz), free(wg);
    ins_ekf_tangent_free(m);
}

/*
 * test_ekf_budget_rows_against_exact - every row of the per-source budget of scene sc on tr
 * (its Monte Carlo of iters iterations, the scene's seed, the filter tuned for all) against
 * the exact 1σ of the covariance analysis at the end, along, cross and down, within 3 standard
 * errors of σ̂ (1/√(2N)) where the term is at least 5 % of the total (a negligible term's σ̂ is
 * the second-order rest). At least 6 checked; the receiver's rows among them into *receiver.
 */
static inline void test_ekf_budget_rows_against_exact(const mc_scene *sc, const traj *tr,
                                                      long iters, size_t *receiver)
{
    const mc_run_cfg cfg = {
        .scene = sc, .tr = tr, .iterations = iters, .seed = sc->seed, .threads = 2};
    mc_budget b;
    ins_err e;
    assert_int_equal(mc_budget_predict(&cfg, &b, &e), INS_OK);
    assert_int_equal(mc_budget_monte_carlo(&cfg, &b, &e), INS_OK);
    const size_t k = tr->n - 1;
    const int chans[3] = {MC_CHAN_ALONG, MC_CHAN_CROSS, MC_CHAN_DOWN};
    const double se = 1.0 / sqrt(2.0 * (double)iters);
    size_t checked = 0;
    *receiver = 0;
    for (size_t i = 0; i < b.n_rows; ++i) {
        const mc_budget_row *r = &b.rows[i];
        for (int j = 0; j < 3; ++j) {
            const double lin = sqrt(mc_budget_row_lin_var(&b.pred, r, k, chans[j]));
            const double mc = mc_acc_sigma(r->res.acc, k, (size_t)chans[j]);
            const double total =
                sqrt(mc_budget_row_lin_var(&b.pred, &b.rows[b.n_rows - 1], k, chans[j]));
            assert_true(isfinite(lin));
            if (lin < 0.05 * total) {
                continue;
            }
            fprintf(stderr, "# %-16s chan %d: MC %.5g exact %.5g (%+.2f SE)\n",
                    r->all ? "all" : b.pred.terms[r->term].label, chans[j], mc, lin,
                    (mc / lin - 1.0) / se);
            assert_true(fabs(mc / lin - 1.0) <= 3.0 * se);
            ++checked;
            *receiver += !r->all && b.pred.terms[r->term].gnss_row != 0;
        }
    }
    assert_true(checked >= 6);
    mc_budget_free(&b);
}

#endif
