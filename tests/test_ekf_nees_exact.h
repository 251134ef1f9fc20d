/*
 * test_ekf_nees_exact.h - the expected horizontal NEES of an ekf scene from its covariance
 * analysis, in a second instead of a Monte Carlo (doc/ekf.md "NEES"). Include after <cmocka.h>.
 *
 * The analysis (mc_predict_ekf.h) gives the truth covariance Σ of the filter's position error
 * about its noise-free run, term by term (the 3×3 position block, north–east covariance
 * included), and the noise-free run gives the error's mean μ and the filter's own P. For a
 * Gaussian error e ~ N(μ, Σ) the expected NEES eᵀP⁻¹e is tr(P_h⁻¹Σ_h) + μ_hᵀP_h⁻¹μ_h
 * (h: north, east). The Monte Carlo averages eᵀP⁻¹e with each iteration's own P; the P of the
 * noise-free run differs from it at second order (the gains held fixed, as in the analysis).
 */
#ifndef STRAPSIM_TEST_EKF_NEES_EXACT_H
#define STRAPSIM_TEST_EKF_NEES_EXACT_H

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ins_dr.h"
#include "ins_ekf.h"
#include "ins_noise.h"
#include "ins_noise_kinds.h"
#include "ins_odo.h"
#include "mc_ekf.h"
#include "mc_predict.h"
#include "mc_predict_ekf.h"
#include "mc_scene.h"
#include "traj.h"
#include "traj_nav.h"

/* The exact moments of the horizontal error at one sample. */
typedef struct nees_exact_at {
    size_t k;             /* sample */
    double nees;          /* E[eᵀ P_h⁻¹ e] */
    double sigma_along_m; /* the analysis's 1σ along the true heading (about the mean) */
    double sigma_cross_m; /* and across */
    double ekf_along_m;   /* the filter's own 1σ along (its P on the noise-free run) */
    double ekf_cross_m;   /* and across */
    double mean_along_m;  /* the error's mean along (the noise-free run's error) */
    double mean_cross_m;  /* and across */
} nees_exact_at;

/* Σ += s·(the position block of p at sample k), 81 per sample. */
static inline void nees_exact_add(const double *p, size_t k, double s, double sig[3][3])
{
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            sig[i][j] += s * p[81 * k + 9 * (size_t)i + (size_t)j];
        }
    }
}

/* The filter's position covariance p_pos[9n] on the noise-free inputs of nav (as
 * mc_ekf_nominal runs it: the odometry measured without its errors, the true initial state). */
static inline void nees_exact_filter_p(const mc_scene *sc, const traj_nav_input *nav,
                                       const ins_odo_truth *truth, double *p_pos)
{
    const size_t n = nav->n;
    double p0[INS_EKF_NX * INS_EKF_NX];
    ins_ekf_tuning t;
    ins_err e;
    assert_int_equal(mc_ekf_nav_tuning(sc, nav, p0, &t, &e), INS_OK);
    double *buf = malloc(4 * n * sizeof *buf);
    assert_non_null(buf);
    ins_odo_model nom;
    ins_dr_nominal_model(&sc->odo, &nom);
    ins_odo_meas meas = {.interval_mps = {buf, buf + n}, .steer_wheel_rad = buf + 2 * n};
    ins_odo_measure(&nom, truth, nav->g_mps2, sc->seed, 0, &meas);
    double *speed = buf + 3 * n;
    mc_ekf_update_speeds(&meas, n, t.update_stride, speed);
    ins_strapdown_cfg cfg;
    traj_nav_strapdown_cfg(nav, 1, &cfg);
    const ins_ekf_out out = {.p_pos = p_pos};
    assert_int_equal(
        ins_ekf_run(&t, &cfg, &nav->x0, n, nav->tr->gyro_radps, nav->f_b_mps2, speed, &out, &e),
        INS_OK);
    free(buf);
}

/* Σ (sig[s]) and the fixed terms' mean (mu[s]) at the model's output samples, every term of
 * the scene (mc_predict_terms) as mc_predict_run_at sums them; p scratch of 81n. */
static inline void nees_exact_terms(const mc_scene *sc, const traj_nav_input *nav,
                                    const mc_ekf_model *m, double *p,
                                    double sig[MC_EKF_MAX_OUT][3][3], double mu[MC_EKF_MAX_OUT][3])
{
    ins_noise_cfg nc;
    ins_err e;
    assert_int_equal(
        ins_noise_cfg_init(&nc, 1.0 / nav->dt_s, sc->record_s, sc->pre_period_s, nav->n, &e),
        INS_OK);
    mc_predict_term terms[MC_PREDICT_MAX_TERMS];
    const size_t n_terms = mc_predict_terms(sc, terms, MC_PREDICT_MAX_TERMS);
    for (size_t i = 0; i < n_terms; ++i) {
        const mc_predict_term *t = &terms[i];
        double scale = 1.0;
        if (t->init_row != 0) {
            mc_scene single;
            mc_predict_single_scene(sc, t, &single);
            assert_false(single.initial.bias_on); /* not mapped by the filter's analysis */
            double p0[81];
            ins_init_cov_lin(&single.initial, nav->tr->att_rad[2], p0);
            assert_int_equal(mc_ekf_initial_cov(m, p0, p, &e), INS_OK);
        } else if (t->odo_row != 0) {
            assert_int_equal(mc_ekf_odo_state_cov(sc, m, t, p, &e), INS_OK);
            scale = t->value * t->value;
        } else {
            ins_lin_noise_cov cov = {0};
            unsigned u = 0;
            assert_int_equal(mc_predict_term_stats(sc, nav, &nc, t, &cov, &u, &scale, &e), INS_OK);
            if (mc_predict_term_fixed(t)) {
                assert_int_equal(mc_ekf_imu_state_mean(m, u, cov.shape, p, &e), INS_OK);
                for (size_t s = 0; s < m->n_out; ++s) {
                    for (int c = 0; c < 3; ++c) {
                        mu[s][c] += scale * p[9 * m->out[s].k_out + (size_t)c];
                    }
                }
                ins_lin_cov_free(&cov);
                continue;
            }
            assert_int_equal(mc_ekf_imu_state_cov(m, u, &cov, p, &e), INS_OK);
            ins_lin_cov_free(&cov);
        }
        for (size_t s = 0; s < m->n_out; ++s) {
            nees_exact_add(p, m->out[s].k_out, scale, sig[s]);
        }
    }
}

/* The variance of the 2×2 block a along direction h. */
static inline double nees_exact_quad(const double a[2][2], const double h[2])
{
    return h[0] * h[0] * a[0][0] + 2.0 * h[0] * h[1] * a[0][1] + h[1] * h[1] * a[1][1];
}

/* The moments at one output sample s of the model into *r. */
static inline void nees_exact_one(const traj *tr, const mc_ekf_model *m, const double *p_pos,
                                  size_t s, const double sig[3][3], const double mu_fixed[3],
                                  nees_exact_at *r)
{
    const size_t k = m->out[s].k_out;
    const double *pk = p_pos + 9 * k;
    const double ph[2][2] = {{pk[0], pk[1]}, {pk[3], pk[4]}};
    const double sh[2][2] = {{sig[0][0], sig[0][1]}, {sig[1][0], sig[1][1]}};
    double mu[2];
    for (int c = 0; c < 2; ++c) {
        mu[c] = m->pos_m[3 * k + (size_t)c] - tr->p_n_m[3 * k + (size_t)c] + mu_fixed[c];
    }
    const double det = ph[0][0] * ph[1][1] - ph[0][1] * ph[1][0];
    const double inv[2][2] = {{ph[1][1] / det, -ph[0][1] / det}, {-ph[1][0] / det, ph[0][0] / det}};
    double tr_ps = 0.0;
    for (int i = 0; i < 2; ++i) {
        for (int j = 0; j < 2; ++j) {
            tr_ps += inv[i][j] * sh[j][i];
        }
    }
    const double psi = tr->att_rad[3 * k + 2];
    const double along[2] = {cos(psi), sin(psi)}, cross[2] = {-sin(psi), cos(psi)};
    r->k = k;
    r->nees = tr_ps + nees_exact_quad(inv, mu);
    r->sigma_along_m = sqrt(nees_exact_quad(sh, along));
    r->sigma_cross_m = sqrt(nees_exact_quad(sh, cross));
    r->ekf_along_m = sqrt(nees_exact_quad(ph, along));
    r->ekf_cross_m = sqrt(nees_exact_quad(ph, cross));
    r->mean_along_m = along[0] * mu[0] + along[1] * mu[1];
    r->mean_cross_m = cross[0] * mu[0] + cross[1] * mu[1];
}

/*
 * nees_exact - the exact moments of scene sc on tr at the samples steps[0..n_steps) (any
 * number, each < tr->n, in order) into r[0..n_steps). Fails the test on an error.
 */
static inline void nees_exact(const mc_scene *sc, const traj *tr, const size_t *steps,
                              size_t n_steps, nees_exact_at *r)
{
    traj_nav_input nav;
    ins_err e;
    assert_int_equal(traj_nav_input_make(tr, (traj_gravity)sc->gravity_on, &nav, &e), INS_OK);
    const size_t n = nav.n;
    double *p_pos = malloc(9 * n * sizeof *p_pos), *p = malloc(81 * n * sizeof *p);
    assert_non_null(p_pos);
    assert_non_null(p);
    int filter_run = 0;
    for (size_t first = 0; first < n_steps; first += MC_EKF_MAX_OUT - 1) {
        const size_t chunk =
            n_steps - first < MC_EKF_MAX_OUT - 1 ? n_steps - first : MC_EKF_MAX_OUT - 1;
        mc_ekf_model m;
        assert_int_equal(mc_ekf_model_make(sc, &nav, steps + first, chunk, &m, &e), INS_OK);
        if (!filter_run) {
            nees_exact_filter_p(sc, &nav, &m.odo.truth, p_pos);
            filter_run = 1;
        }
        double sig[MC_EKF_MAX_OUT][3][3], mu[MC_EKF_MAX_OUT][3];
        memset(sig, 0, sizeof sig);
        memset(mu, 0, sizeof mu);
        nees_exact_terms(sc, &nav, &m, p, sig, mu);
        for (size_t i = 0; i < chunk; ++i) {
            for (size_t s = 0; s < m.n_out; ++s) {
                if (m.out[s].k_out == steps[first + i]) {
                    nees_exact_one(tr, &m, p_pos, s, sig[s], mu[s], &r[first + i]);
                }
            }
        }
        mc_ekf_model_free(&m);
    }
    free(p);
    free(p_pos);
    traj_nav_input_free(&nav);
}

#endif
