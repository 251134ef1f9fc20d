/*
 * mc_predict_ekf.h - the exact linear prediction of an ekf scene by the covariance analysis of
 * its closed loop (ins_ekf_cov.h, doc/ekf.md "Covariance analysis"), for mc_predict.c: the
 * filter tuned for the whole scene (mc_ekf_tuning) run once on the noise-free inputs, its
 * tangent-linear model, and the adjoint weights of the position north, east, down at the last
 * sample on every error, so that a term's variance is a quadratic form of its statistics.
 */
#ifndef MC_PREDICT_EKF_H
#define MC_PREDICT_EKF_H

#include <stddef.h>

#include "ins_ekf_cov.h"
#include "ins_linear.h"
#include "mc_predict.h"
#include "mc_predict_odo.h"
#include "mc_scene.h"
#include "traj_nav.h"

/* The samples the closed loop is predicted at (the last always among them). */
#define MC_EKF_MAX_OUT 17

/* The weights of the position error N, E, D at one sample k_out. */
typedef struct mc_ekf_weights {
    size_t k_out;
    double *w_u[3];    /* [(k_out+1)·6] on the IMU columns */
    double *w_iv[3];   /* [n] on the rear interval speeds */
    double w_x0[3][9]; /* on the initial error (ins_linear.h's order) */
    double *w_g[3];    /* [6·n_fix] on the receiver's errors per fix (ekf_gnss; NULL: none) */
} mc_ekf_weights;

/* The closed-loop model of an ekf scene and its weights at the samples out[0..n_out). */
typedef struct mc_ekf_model {
    ins_ekf_tangent *tan; /* the filter's tangent-linear model about its noise-free run */
    mc_odo_models odo;    /* the odometry's truth and noise-free measurements */
    size_t n, n_out;      /* samples; the samples predicted */
    mc_ekf_weights out[MC_EKF_MAX_OUT];
    double *pos_m; /* [3n] the filter's position on the noise-free run (m) */
    size_t n_fix;  /* the GNSS fixes of the model (mode ekf_gnss; 0 without) */
    size_t *k_fix; /* [n_fix] the sample each was measured at */
    double dt_s;   /* the sample interval (s) */
    /* polled once per weighted sum of a noise term (mc_ekf_imu_state_cov,
       mc_ekf_odo_state_cov: INS_CANCELLED when it asks); NULL, as mc_ekf_model_make leaves
       it: never */
    const mc_predict_stop *stop;
} mc_ekf_model;

/*
 * mc_ekf_model_make - the model of scene on nav (an ekf scene) with its weights at the samples
 * steps[0..n_steps) (each < n; at most MC_EKF_MAX_OUT − 1 of them, the rest ignored) and the
 * last. Returns INS_OK (free with mc_ekf_model_free), INS_ERR_INPUT (the tuning's message),
 * INS_ERR_NUMERIC (the filter's run fails), INS_ERR_NOMEM.
 */
ins_status mc_ekf_model_make(const mc_scene *scene, const traj_nav_input *nav, const size_t *steps,
                             size_t n_steps, mc_ekf_model *m, ins_err *err);

/* mc_ekf_model_free - release; a zeroed struct is fine. */
void mc_ekf_model_free(mc_ekf_model *m);

/*
 * mc_ekf_imu_state_cov - the covariance p[K·81 + 9i + j] (as ins_linear_state_cov) of the
 * closed loop's position error for one noise sequence of statistics cov on IMU column u: the
 * 3×3 position block at the model's samples, NaN everywhere else (no prediction there).
 * Returns INS_OK, INS_ERR_INPUT when cov->n differs from the model's n or u is out of range,
 * or INS_CANCELLED when m->stop asks (p partly written, no message).
 */
ins_status mc_ekf_imu_state_cov(const mc_ekf_model *m, unsigned u, const ins_lin_noise_cov *cov,
                                double *p, ins_err *err);

/* mc_ekf_imu_state_mean - the mean error x[K·9 + i] of a known input sequence shape on column u
 * (a fixed term), at the model's samples; NaN elsewhere. Returns INS_OK or INS_ERR_INPUT (u out of
 * range). */
ins_status mc_ekf_imu_state_mean(const mc_ekf_model *m, unsigned u, const double *shape, double *x,
                                 ins_err *err);

/* mc_ekf_initial_cov - the same layout for an initial error of covariance p0 (9×9). INS_OK. */
ins_status mc_ekf_initial_cov(const mc_ekf_model *m, const double p0[81], double *p, ins_err *err);

/*
 * mc_ekf_odo_state_cov - the same layout for odometry term t at unit value (the rear wheel's
 * interval-speed statistics, mc_odo_term_cov_rear). Returns INS_OK, INS_ERR_INPUT for a term
 * without a prediction, INS_ERR_NOMEM, or INS_CANCELLED as mc_ekf_imu_state_cov.
 */
ins_status mc_ekf_odo_state_cov(const mc_scene *scene, const mc_ekf_model *m,
                                const mc_predict_term *t, double *p, ins_err *err);

/*
 * mc_ekf_gnss_terms - the receiver's terms of an ekf_gnss scene after the n terms in
 * terms[0..max): "gnss pos white", "gnss pos GM" and "gnss vel white" where the scene's
 * receiver has them (value: the horizontal 1σ, SI; gnss_row MC_GNSS_TERM_*). Returns the
 * count; n for another mode.
 */
size_t mc_ekf_gnss_terms(const mc_scene *scene, mc_predict_term *terms, size_t n, size_t max);

/* mc_ekf_gnss_single - the receiver of out (a single-source scene of scene) with t's error
 * only (none for a term not the receiver's). */
void mc_ekf_gnss_single(const mc_scene *scene, const mc_predict_term *t, mc_scene *out);

/*
 * mc_ekf_gnss_state_cov - the same layout as mc_ekf_imu_state_cov for receiver term t of
 * scene (ekf_gnss): white errors Σ_f w_f² σ², the Gauss–Markov one Σ_f Σ_f' w_f w_f' σ²
 * e^(−|t_f − t_f'|/τ) (its stationary covariance at the fix times, ins_gnss.h), on every axis.
 * INS_OK, or INS_ERR_INPUT for a term not the receiver's.
 */
ins_status mc_ekf_gnss_state_cov(const mc_scene *scene, const mc_ekf_model *m,
                                 const mc_predict_term *t, double *p, ins_err *err);

#endif
