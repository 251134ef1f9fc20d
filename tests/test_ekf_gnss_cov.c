/*
 * test_ekf_gnss_cov.c - the covariance analysis of mode ekf_gnss (ins_ekf_cov.h with GNSS fixes,
 * mc_predict_ekf.h's receiver terms, doc/gnss.md "Covariance analysis").
 *
 * The drive: 20 s at 72 km/h with two lane changes, then a 6 s stop, at 100 Hz (generated here,
 * the maneuver generator of `strapsim generate`); the receiver at 10 Hz with a 0.1 s latency
 * and a lever arm, the outage at 20 s.
 *
 * Expected values and why:
 * - the tangent model against the filter itself, with fixes, receiver errors and the latency:
 *   a run on perturbed inputs minus the noise-free run is the forward response to first order
 *   (the residual shrinks as the perturbation squared). Measured: 4.8e-4 m at the perturbation,
 *   1.4e-5 m at a tenth of it; with the filter's own row for the latency instead (about k, −L·δv)
 *   the tenth leaves 5.0e-5 m and the check fails. That the fall is 34 rather than 100 is the
 *   gains held where the noise-free innovation is not 0 (the rear axle's speed and side slip in
 *   the lane changes): the same fall, 39, without latency and lever arm;
 * - the adjoint is the transpose of the forward pass (the same scalar from both), receiver
 *   weights included;
 * - without a fix (a gap over the whole drive) the analysis of ekf_gnss is mode ekf's (the
 *   tuning is the same when the IMU has no bias instability and no turn-on bias): the same
 *   variance per term to 1e-9;
 * - the Gauss–Markov row against the brute-force double sum Σ_f Σ_f' w_f w_f' σ² φ^|j_f − j_f'|
 *   of the same weights (an independent O(n_fix²) computation of its recursion);
 * - the Monte Carlo of each term (the per-source budget, fixed seed) against the exact 1σ
 *   within 3 standard errors of σ̂, 1/√(2N), and the control variate's 1σ against the plain
 *   one likewise.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "ins_ekf_cov.h"
#include "ins_gnss.h"
#include "ins_rng.h"
#include "mc_budget.h"
#include "mc_ekf.h"
#include "mc_load.h"
#include "mc_predict.h"
#include "mc_predict_ekf.h"
#include "mc_run.h"
#include "mc_scene.h"
#include "mc_stats.h"
#include "test_drive.h"
#include "test_main.h"
#include "test_mc_fixture.h"
#include "test_tier.h"
#include "traj.h"
#include "traj_nav.h"

#define DRIVE_YAML                                                                                 \
    "name: short drive, then a stop\nfs_hz: 100\nduration_s: 26\n"                                 \
    "origin: {lat_deg: 48.7, lon_deg: 9.1, h_m: 300}\nroad: {heading_deg: 0}\n"                    \
    "speed:\n  v0_kmh: 72\n  stop: {start_s: 20, onset_s: 0.5, release_s: 0.5, at_s: 26}\n"        \
    "lateral:\n  path:\n    - {start_m: 60, length_m: 80, offset_m: 3.5}\n"                        \
    "    - {start_m: 240, length_m: 80, offset_m: -3.5}\n"

/* The receiver of every scene here (latency 0.1 s: ten samples; a Gauss–Markov error of 5 cm
 * and 20 s so that its row is not negligible). */
#define RECEIVER                                                                                   \
    "gnss: {preset: rtk, lever_arm_m: [1.0, 0.3, -1.2], latency_s: 0.1, gm_sigma_h_m: 0.05, "      \
    "gm_tau_s: 20, vel_sigma_h_mps: 0.05%s}\n"

static int setup(void **state)
{
    return test_drive_setup(state, "gnsscov", NULL, DRIVE_YAML, 0, "drive.csv");
}

/* Load the scene of imu (YAML lines), mode ekf_gnss, the receiver with extra keys gnss_extra,
 * and iterations; fails the test on an error. */
static void load_scene(const test_drive *f, const char *imu, const char *gnss_extra,
                       long iterations, mc_scene *sc, traj **tr)
{
    char path[160], receiver[256];
    snprintf(path, sizeof path, "%s/scene.yaml", f->dir);
    snprintf(receiver, sizeof receiver, RECEIVER, gnss_extra);
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    fprintf(fp,
            "name: ekf_gnss covariance test\ntrajectory: %s\niterations: %ld\nseed: 5\n%s"
            "odometry: {radius_error_pct: 0.5, speed_noise_mps: 0.02}\n"
            "navigation: {mode: ekf_gnss}\noutage_s: 20\n%s",
            f->drive_csv, iterations, imu, receiver);
    assert_int_equal(fclose(fp), 0);
    ins_err e;
    if (mc_load_inputs(path, NULL, sc, tr, NULL, &e) != INS_OK) {
        fail_msg("%s", e.msg);
    }
}

#define SEED_IMU                                                                                   \
    "imu:\n  gyro: {arw_mdps_rthz: 5, bis_dph: 5}\n  accel: {vrw_ug_rthz: 200, bis_ug: 50}\n"
#define WHITE_IMU "imu:\n  gyro: {arw_mdps_rthz: 5}\n  accel: {vrw_ug_rthz: 200}\n"

/* The filter's inputs at the ins level: mode ekf's tuning of the scene, the true speed at each
 * update, the fixes of the truth without their errors up to the outage (2000). */
typedef struct filter_case {
    traj *tr;
    traj_nav_input nav;
    ins_ekf_tuning t;
    double p0[INS_EKF_NX * INS_EKF_NX];
    ins_strapdown_cfg cfg;
    double *speed; /* [n] */
    ins_gnss_fix *fix;
    ins_ekf_gnss g;
} filter_case;

static void filter_case_make(const test_drive *f, filter_case *c)
{
    mc_scene sc;
    load_scene(f, SEED_IMU, "", 10, &sc, &c->tr);
    const traj *tr = c->tr;
    ins_err e;
    assert_int_equal(traj_nav_input_make(tr, TRAJ_GRAVITY_ON, &c->nav, &e), INS_OK);
    assert_int_equal(mc_ekf_tuning(&sc, tr->dt_s, tr->att_rad[2], c->p0, &c->t, &e), INS_OK);
    traj_nav_strapdown_cfg(&c->nav, 1, &c->cfg);
    const size_t n = tr->n;
    c->speed = malloc(n * sizeof *c->speed);
    assert_non_null(c->speed);
    for (size_t k = 0; k < n; ++k) {
        const double *v = tr->v_n_mps + 3 * k;
        c->speed[k] = k % c->t.update_stride == 0 ? hypot(v[0], v[1]) : NAN;
    }
    ins_gnss_model m = sc.gnss.model;
    memset(m.pos_white_m, 0, sizeof m.pos_white_m);
    memset(m.pos_gm_m, 0, sizeof m.pos_gm_m);
    memset(m.vel_white_mps, 0, sizeof m.vel_white_mps);
    size_t stride = 0;
    memset(&c->g, 0, sizeof c->g);
    assert_int_equal(ins_gnss_timing(&m, tr->dt_s, &stride, &c->g.latency_samples, &e), INS_OK);
    assert_int_equal(c->g.latency_samples, 10);
    c->fix = malloc(ins_gnss_max_fixes(n, stride) * sizeof *c->fix);
    assert_non_null(c->fix);
    const ins_gnss_truth truth = {n,           tr->dt_s,    tr->t_s[0],    tr->p_n_m,
                                  tr->v_n_mps, tr->att_rad, tr->gyro_radps};
    assert_int_equal(ins_gnss_fixes(&m, &truth, 1, 0, 2000, c->fix, &c->g.n_fix, &e), INS_OK);
    assert_true(c->g.n_fix > 150);
    c->g.fix = c->fix;
    for (int a = 0; a < 3; ++a) {
        c->g.lever_b_m[a] = m.lever_b_m[a];
        c->g.pos_sigma_m[a] = 0.05;
        c->g.vel_sigma_mps[a] = 0.05;
    }
}

static void filter_case_free(filter_case *c)
{
    traj_nav_input_free(&c->nav);
    traj_free(c->tr);
    free(c->speed);
    free(c->fix);
}

/* Normal deviates of 1σ scale into x[len] (a fixed Philox stream). */
static void normals(uint64_t key, double scale, double *x, size_t len)
{
    ins_rng rng;
    ins_rng_init(&rng, 20261224u, 0, key);
    ins_rng_gauss_fill(&rng, x, len);
    for (size_t i = 0; i < len; ++i) {
        x[i] *= scale;
    }
}

/* One perturbation of size eps: δu (gyro 1e-4 rad/s, accel 1e-3 m/s²), δz (0.01 m/s), δx0
 * (0.1 m, 0.01 m/s, 1 mrad), δg (0.05 m, 0.05 m/s per fix and axis). */
typedef struct perturbation {
    double *du, *dz, *dg, dx0[9];
} perturbation;

static void perturbation_make(size_t n, size_t n_fix, double eps, perturbation *p)
{
    p->du = malloc(6 * n * sizeof *p->du);
    p->dz = malloc(n * sizeof *p->dz);
    p->dg = malloc(6 * n_fix * sizeof *p->dg);
    assert_true(p->du && p->dz && p->dg);
    normals(1, eps, p->du, 6 * n);
    for (size_t k = 0; k < n; ++k) {
        for (int j = 0; j < 6; ++j) {
            p->du[6 * k + j] *= j < 3 ? 1e-4 : 1e-3;
        }
    }
    normals(2, 0.01 * eps, p->dz, n);
    normals(3, 0.05 * eps, p->dg, 6 * n_fix);
    normals(4, eps, p->dx0, 9);
    for (int i = 0; i < 9; ++i) {
        p->dx0[i] *= i < 3 ? 0.1 : i < 6 ? 0.01 : 1e-3;
    }
}

static void perturbation_free(perturbation *p)
{
    free(p->du), free(p->dz), free(p->dg);
}

/* max over k of |filter(perturbed) − filter(nominal) − D_pos| and of |D_pos| (m). */
static void linearisation_error(const filter_case *c, const ins_ekf_tangent *m, const double *pos0,
                                double eps, double *res_m, double *size_m)
{
    const size_t n = c->tr->n, nf = c->g.n_fix;
    perturbation p;
    perturbation_make(n, nf, eps, &p);
    double *gyro = malloc(3 * n * sizeof *gyro), *fsp = malloc(3 * n * sizeof *fsp);
    double *speed = malloc(n * sizeof *speed), *pos = malloc(3 * n * sizeof *pos);
    double *d = malloc(16 * n * sizeof *d);
    ins_gnss_fix *fix = malloc(nf * sizeof *fix);
    assert_true(gyro && fsp && speed && pos && d && fix);
    for (size_t k = 0; k < n; ++k) {
        for (int j = 0; j < 3; ++j) {
            gyro[3 * k + j] = c->tr->gyro_radps[3 * k + j] + p.du[6 * k + j];
            fsp[3 * k + j] = c->nav.f_b_mps2[3 * k + j] + p.du[6 * k + 3 + j];
        }
        speed[k] = c->speed[k] + p.dz[k];
    }
    for (size_t j = 0; j < nf; ++j) {
        fix[j] = c->fix[j];
        for (int a = 0; a < 3; ++a) {
            fix[j].p_n_m[a] += p.dg[6 * j + a];
            fix[j].v_n_mps[a] += p.dg[6 * j + 3 + a];
        }
    }
    ins_nav_state x0 = c->nav.x0;
    for (int i = 0; i < 3; ++i) {
        x0.p_n_m[i] += p.dx0[i];
        x0.v_n_mps[i] += p.dx0[3 + i];
        x0.att_rad[i] += p.dx0[6 + i];
    }
    ins_ekf_gnss g = c->g;
    g.fix = fix;
    const ins_ekf_out out = {.p_est_m = pos};
    ins_err e;
    assert_int_equal(ins_ekf_run_gnss(&c->t, &c->cfg, &x0, n, gyro, fsp, speed, NULL, &g, &out, &e),
                     INS_OK);
    assert_int_equal(ins_ekf_tangent_forward_gnss(m, p.dx0, p.du, p.dz, p.dg, d, &e), INS_OK);
    *res_m = *size_m = 0.0;
    for (size_t k = 0; k < n; ++k) {
        for (int i = 0; i < 3; ++i) {
            *res_m = fmax(*res_m, fabs(pos[3 * k + i] - pos0[3 * k + i] - d[16 * k + i]));
            *size_m = fmax(*size_m, fabs(d[16 * k + i]));
        }
    }
    perturbation_free(&p);
    free(gyro), free(fsp), free(speed), free(pos), free(d), free(fix);
}

/* The model against the filter with fixes: first order, the residual falls as eps². */
static void test_tangent_against_filter(void **state)
{
    filter_case c;
    filter_case_make(*state, &c);
    const size_t n = c.tr->n;
    double *pos0 = malloc(3 * n * sizeof *pos0);
    assert_non_null(pos0);
    ins_err e;
    ins_ekf_tangent *m = ins_ekf_tangent_new_gnss(&c.t, &c.cfg, &c.nav.x0, n, c.tr->gyro_radps,
                                                  c.nav.f_b_mps2, c.speed, &c.g, pos0, &e);
    assert_non_null(m);
    assert_int_equal(ins_ekf_tangent_n_fix(m), c.g.n_fix);
    double r1, s1, r2, s2;
    linearisation_error(&c, m, pos0, 1.0, &r1, &s1);
    linearisation_error(&c, m, pos0, 0.1, &r2, &s2);
    fprintf(stderr,
            "# tangent with fixes: |D| %.3g m, residual %.3g m; at eps/10: %.3g m, %.3g m\n", s1,
            r1, s2, r2);
    /* the response is centimetres; second order: a tenth of eps leaves a hundredth of the
       residual (a factor 30 allows the rounding of the difference of two runs) */
    assert_true(s1 > 1e-2);
    assert_true(r1 < 3e-2 * s1);
    assert_true(r2 < r1 / 30.0);
    ins_ekf_tangent_free(m);
    free(pos0);
    filter_case_free(&c);
}

/* The same with the receiver's Gauss–Markov states and the tick rounding a state (2 cm ticks):
 * the filter's 20 states at once, which no mode runs (ekf_gnss keeps the white tick model), as
 * the library allows them. */
static void test_tangent_gm_and_ticks(void **state)
{
    filter_case c;
    filter_case_make(*state, &c);
    c.t.tick_m = 0.02;
    for (int a = 0; a < 3; ++a) {
        c.g.gm_sigma_m[a] = 0.05;
    }
    c.g.gm_tau_s = 60.0;
    const size_t n = c.tr->n;
    double *pos0 = malloc(3 * n * sizeof *pos0);
    assert_non_null(pos0);
    ins_err e;
    ins_ekf_tangent *m = ins_ekf_tangent_new_gnss(&c.t, &c.cfg, &c.nav.x0, n, c.tr->gyro_radps,
                                                  c.nav.f_b_mps2, c.speed, &c.g, pos0, &e);
    assert_non_null(m);
    double r1, s1, r2, s2;
    linearisation_error(&c, m, pos0, 1.0, &r1, &s1);
    linearisation_error(&c, m, pos0, 0.1, &r2, &s2);
    fprintf(stderr,
            "# tangent with fixes, GM and ticks: |D| %.3g m, residual %.3g m; at eps/10: %.3g m, "
            "%.3g m\n",
            s1, r1, s2, r2);
    /* as test_tangent_against_filter: second order */
    assert_true(s1 > 1e-2);
    assert_true(r1 < 3e-2 * s1);
    assert_true(r2 < r1 / 30.0);
    ins_ekf_tangent_free(m);
    free(pos0);
    filter_case_free(&c);
}

/* The adjoint's weights (receiver errors included) give the forward pass's output. */
static void test_adjoint_is_transpose(void **state)
{
    filter_case c;
    filter_case_make(*state, &c);
    const size_t n = c.tr->n, nf = c.g.n_fix;
    ins_err e;
    ins_ekf_tangent *m = ins_ekf_tangent_new_gnss(&c.t, &c.cfg, &c.nav.x0, n, c.tr->gyro_radps,
                                                  c.nav.f_b_mps2, c.speed, &c.g, NULL, &e);
    assert_non_null(m);
    perturbation p;
    perturbation_make(n, nf, 1.0, &p);
    double *d = malloc(16 * n * sizeof *d), *wu = malloc(6 * n * sizeof *wu);
    double *wz = malloc(n * sizeof *wz), *wg = malloc(6 * nf * sizeof *wg), wx[9];
    assert_true(d && wu && wz && wg);
    assert_int_equal(ins_ekf_tangent_forward_gnss(m, p.dx0, p.du, p.dz, p.dg, d, &e), INS_OK);
    const size_t outs[2] = {1500, n - 1}; /* with fixes still to arrive, and after the outage */
    for (int o = 0; o < 2; ++o) {
        const size_t k_out = outs[o];
        for (int comp = 0; comp < 16; ++comp) {
            double sel[16] = {0};
            sel[comp] = 1.0;
            assert_int_equal(ins_ekf_tangent_adjoint_gnss(m, k_out, sel, wu, wz, wg, wx, &e),
                             INS_OK);
            double y = 0.0, mag = 0.0;
            for (size_t j = 0; j <= k_out; ++j) {
                for (int u = 0; u < 6; ++u) {
                    y += wu[6 * j + u] * p.du[6 * j + u];
                    mag += fabs(wu[6 * j + u] * p.du[6 * j + u]);
                }
                y += wz[j] * p.dz[j];
                mag += fabs(wz[j] * p.dz[j]);
            }
            for (size_t j = 0; j < 6 * nf; ++j) {
                y += wg[j] * p.dg[j];
                mag += fabs(wg[j] * p.dg[j]);
            }
            for (int i = 0; i < 9; ++i) {
                y += wx[i] * p.dx0[i];
                mag += fabs(wx[i] * p.dx0[i]);
            }
            /* two orders of summation of the same products: rounding of the largest terms */
            assert_true(fabs(y - d[16 * k_out + comp]) <= 1e-12 * mag + 1e-300);
        }
    }
    perturbation_free(&p);
    free(d), free(wu), free(wz), free(wg);
    ins_ekf_tangent_free(m);
    filter_case_free(&c);
}

/* Without a fix (a gap over the whole drive) ekf_gnss's analysis is mode ekf's, term by term. */
static void test_no_fix_is_mode_ekf(void **state)
{
    mc_scene sc;
    traj *tr = NULL;
    load_scene(*state, WHITE_IMU, ", gaps_s: [0, 30]", 10, &sc, &tr);
    sc.ekf.nhc_sigma_mps = 0.02; /* the two modes' default NHC σ differ (mc_ekf_tuning) */
    mc_predict pg, pe;
    ins_err e;
    assert_int_equal(mc_predict_run(&sc, tr, &pg, &e), INS_OK);
    mc_scene se = sc;
    se.nav_mode = MC_NAV_EKF;
    assert_int_equal(mc_predict_run(&se, tr, &pe, &e), INS_OK);
    const size_t k = tr->n - 1;
    size_t matched = 0;
    for (size_t i = 0; i < pg.n_terms; ++i) {
        for (size_t j = 0; j < pe.n_terms; ++j) {
            if (strcmp(pg.terms[i].label, pe.terms[j].label) != 0) {
                continue;
            }
            for (int ch = 0; ch < MC_N_CHAN; ++ch) {
                const double a = mc_predict_var(&pg, i, k, ch), b = mc_predict_var(&pe, j, k, ch);
                assert_true(isfinite(a) && b > 0.0);
                assert_true(fabs(a - b) <= 1e-9 * b);
            }
            ++matched;
        }
        if (pg.terms[i].gnss_row != 0) { /* no fix: the receiver costs nothing */
            assert_true(mc_predict_var(&pg, i, k, MC_CHAN_CROSS) == 0.0);
        }
    }
    assert_int_equal(matched, pe.n_terms); /* 6 white terms, radius and speed noise */
    assert_true(matched >= 8);
    mc_predict_free(&pg);
    mc_predict_free(&pe);
    traj_free(tr);
}

/* The Gauss–Markov row's variance against the double sum over the fixes of the same weights. */
static void test_gm_row_double_sum(void **state)
{
    mc_scene sc;
    traj *tr = NULL;
    load_scene(*state, SEED_IMU, "", 10, &sc, &tr);
    traj_nav_input nav;
    ins_err e;
    assert_int_equal(traj_nav_input_make(tr, (traj_gravity)sc.gravity_on, &nav, &e), INS_OK);
    mc_ekf_model m;
    assert_int_equal(mc_ekf_model_make(&sc, &nav, NULL, 0, &m, &e), INS_OK);
    assert_true(m.n_fix > 150);
    mc_predict_term terms[MC_PREDICT_MAX_TERMS];
    const size_t nt = mc_predict_terms(&sc, terms, MC_PREDICT_MAX_TERMS);
    const mc_predict_term *gm = NULL;
    for (size_t i = 0; i < nt; ++i) {
        gm = terms[i].gnss_row == MC_GNSS_TERM_POS_GM ? &terms[i] : gm;
    }
    assert_non_null(gm);
    double *p = malloc(81 * m.n * sizeof *p);
    assert_non_null(p);
    assert_int_equal(mc_ekf_gnss_state_cov(&sc, &m, gm, p, &e), INS_OK);
    const mc_ekf_weights *w = &m.out[m.n_out - 1];
    const ins_gnss_model *g = &sc.gnss.model;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            double v = 0.0, mag = 0.0;
            for (int a = 0; a < 3; ++a) {
                for (size_t f = 0; f < m.n_fix; ++f) {
                    for (size_t h = 0; h < m.n_fix; ++h) {
                        const double lag_s = fabs((double)m.k_fix[f] - (double)m.k_fix[h]) * m.dt_s;
                        const double t = w->w_g[i][6 * f + (size_t)a] *
                                         w->w_g[j][6 * h + (size_t)a] * g->pos_gm_m[a] *
                                         g->pos_gm_m[a] * exp(-lag_s / g->gm_tau_s);
                        v += t;
                        mag += fabs(t);
                    }
                }
            }
            const double got = p[81 * w->k_out + 9 * (size_t)i + (size_t)j];
            assert_true(mag > 0.0);
            assert_true(fabs(got - v) <= 1e-11 * mag);
        }
    }
    free(p);
    mc_ekf_model_free(&m);
    traj_nav_input_free(&nav);
    traj_free(tr);
}

/* Every row of the per-source budget (its Monte Carlo, the filter tuned for all, the receiver's
 * rows among them) against the exact 1σ at the end of the stop, within 3 SE where it matters. */
static void test_budget_rows_against_exact(void **state)
{
    const long iters = test_tier_iterations(200, 60);
    mc_scene sc;
    traj *tr = NULL;
    load_scene(*state, SEED_IMU, "", iters, &sc, &tr);
    const mc_run_cfg cfg = {
        .scene = &sc, .tr = tr, .iterations = iters, .seed = sc.seed, .threads = 2};
    mc_budget b;
    ins_err e;
    assert_int_equal(mc_budget_predict(&cfg, &b, &e), INS_OK);
    assert_int_equal(mc_budget_monte_carlo(&cfg, &b, &e), INS_OK);
    const size_t k = tr->n - 1;
    const int chans[3] = {MC_CHAN_ALONG, MC_CHAN_CROSS, MC_CHAN_DOWN};
    const double se = 1.0 / sqrt(2.0 * (double)iters);
    size_t checked = 0, receiver = 0;
    for (size_t i = 0; i < b.n_rows; ++i) {
        const mc_budget_row *r = &b.rows[i];
        for (int j = 0; j < 3; ++j) {
            const double lin = sqrt(mc_budget_row_lin_var(&b.pred, r, k, chans[j]));
            const double mc = mc_acc_sigma(r->res.acc, k, (size_t)chans[j]);
            const double total =
                sqrt(mc_budget_row_lin_var(&b.pred, &b.rows[b.n_rows - 1], k, chans[j]));
            assert_true(isfinite(lin));
            if (lin < 0.05 * total) {
                continue; /* a negligible term: its σ̂ is the second-order rest */
            }
            fprintf(stderr, "# %-16s chan %d: MC %.5g exact %.5g (%+.2f SE)\n",
                    r->all ? "all" : b.pred.terms[r->term].label, chans[j], mc, lin,
                    (mc / lin - 1.0) / se);
            assert_true(fabs(mc / lin - 1.0) <= 3.0 * se);
            ++checked;
            receiver += !r->all && b.pred.terms[r->term].gnss_row != 0;
        }
    }
    assert_true(checked >= 6);
    assert_true(receiver >= 2); /* the Gauss–Markov and the velocity rows matter here */
    mc_budget_free(&b);
    traj_free(tr);
}

/* The control variate of ekf_gnss (receiver errors included) at the outage and the end: the
 * residual under 2 % of σ, its 1σ within 3 SE of the plain one, its interval under a fifth. */
static void test_control_variate(void **state)
{
    const long iters = test_tier_iterations(100, 40);
    mc_scene sc;
    traj *tr = NULL;
    load_scene(*state, SEED_IMU, "", iters, &sc, &tr);
    const size_t steps[2] = {2000, tr->n - 1};
    check_control_variate(&sc, tr, steps, 2, 2e-2, 0.2);
    traj_free(tr);
}

TEST_MAIN_WITH(setup, test_drive_teardown, cmocka_unit_test(test_tangent_against_filter),
               cmocka_unit_test(test_tangent_gm_and_ticks),
               cmocka_unit_test(test_adjoint_is_transpose),
               cmocka_unit_test(test_no_fix_is_mode_ekf), cmocka_unit_test(test_gm_row_double_sum),
               cmocka_unit_test(test_budget_rows_against_exact),
               cmocka_unit_test(test_control_variate))
