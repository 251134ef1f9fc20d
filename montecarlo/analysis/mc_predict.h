/*
 * mc_predict.h - the exact linear prediction (ins_linear.h) of every noise
 * term of a scene, beside the closed forms (doc/DESIGN.md "Exact linear
 * prediction").
 *
 * Terms come from the table of noise kinds (ins_noise_kinds.h): one per
 * sensor, axis and kind the scene has, each row bringing its name, its
 * noise statistics (NULL: no exact prediction) and its closed form.
 */
#ifndef MC_PREDICT_H
#define MC_PREDICT_H

#include <stddef.h>
#include <stdio.h>

#include "ins_linear.h"
#include "ins_noise_kinds.h"
#include "ins_status.h"
#include "mc_run.h"
#include "mc_scene.h"
#include "traj.h"
#include "traj_nav.h"

/* One active term: a kind on one sensor and body axis. */
typedef struct mc_predict_term {
    const ins_noise_kind *kind;
    ins_sensor sensor;
    unsigned axis;  /* 0, 1, 2 = x, y, z */
    double value;   /* the scene's value (SI) */
    char name[32];  /* "gyro x ARW" */
    char label[32]; /* "gyro_x_arw" (CSV-friendly) */
    /* 0: a noise term (kind); 1..15: initial error component init_row − 1 alone (ins_initial.h;
       10..15 the residual biases; kind NULL, value its 1σ); MC_PREDICT_INIT_COV: the whole
       covariance of a file (kind NULL) */
    unsigned init_row;
    unsigned odo_row;  /* 0, or an odometry term of a dead-reckoning scene (MC_ODO_TERM_*,
                          mc_predict_odo.h; kind NULL, value its 1σ in SI) */
    unsigned gnss_row; /* 0, or a GNSS receiver's error of an ekf_gnss scene (MC_GNSS_TERM_*;
                          kind NULL, value its horizontal 1σ in SI) */
} mc_predict_term;

/* The receiver's terms (mc_predict_term.gnss_row, mc_predict_ekf.h). */
enum { MC_GNSS_TERM_POS_WHITE = 1, MC_GNSS_TERM_POS_GM = 2, MC_GNSS_TERM_VEL_WHITE = 3 };

/*
 * mc_predict_term_add - terms[*n] zeroed, with value and the name PREFIX NAME
 * (prefix "init " or ""), its label the name with blanks as '_'
 * ("init_pos_n"); *n counted. Returns the term, or NULL when *n is max.
 */
mc_predict_term *mc_predict_term_add(mc_predict_term *terms, size_t *n, size_t max,
                                     const char *prefix, const char *name, double value);

/* A row and its sort key: mc_predict_by_key_desc (qsort) puts the largest key first, ties in
 * row order (the order of the tables, budget.csv and the JSON). */
typedef struct mc_predict_sort_item {
    size_t row;
    double key;
} mc_predict_sort_item;
int mc_predict_by_key_desc(const void *a, const void *b);

#define MC_PREDICT_INIT_COV (INS_INIT_NF + 1)
#define MC_PREDICT_MAX_TERMS (INS_N_SENSORS * INS_N_KINDS * 3 + INS_INIT_NF + 11)

/*
 * mc_predict_terms - the terms the scene has (values > 0) into
 * terms[0..max), axis-major; on each axis the seed's kinds (white, 1/f) of
 * gyro then accel, then the wider library's, in table order; then the
 * initial errors (scene initial:): one term per non-zero 1σ component
 * ("init heading", "init gyro z bias"), or one for a covariance file
 * ("init covariance", its correlations and residual biases together).
 * Returns their number.
 */
size_t mc_predict_terms(const mc_scene *scene, mc_predict_term *terms, size_t max);

/*
 * mc_predict_single_scene - *out = scene with every term off except t (initial errors
 * included: a noise term's scene has none, an initial component's only that one); the
 * range (the nonlinearity's full scale) and the vibration stay the scene's.
 */
void mc_predict_single_scene(const mc_scene *scene, const mc_predict_term *t, mc_scene *out);

/* Exact linear prediction of every term of a scene, at every sample. */
typedef struct mc_predict {
    size_t n;       /* samples */
    size_t n_terms; /* terms */
    mc_predict_term terms[MC_PREDICT_MAX_TERMS];
    double *var_m2; /* [(term·n + k)·MC_N_CHAN + chan] variance (m²); NaN: no prediction */
    double *mean_m; /* same layout: the mean error (m) of a fixed term (its row's .fixed; its
                       variance is 0), 0 for the random ones; NULL: no fixed term */
    double wall_s;  /* wall time of the prediction (s) */
    char note[256]; /* a note for the reader of the table ("" = none): the scene runs another
                       mechanism than the Euler one linearised */
} mc_predict;

/*
 * mc_predict_run - the exact linear variance of each term of the scene on
 * the trajectory (ins_linear_new about the noise-free run, then
 * ins_linear_state_cov per term; the channels north, east, down from the
 * position block of the 9×9 covariance, along/cross through the true
 * heading ψ_k: h = (cosψ, sinψ, 0), (−sinψ, cosψ, 0)). Redundancy N
 * divides the variance of every independent kind by N (averaged copies).
 * The statistics of a term are its row's cov (ins_noise_kinds.h; NULL: NaN).
 * Returns INS_OK (free with mc_predict_free), INS_ERR_INPUT (scene and
 * trajectory do not fit), INS_ERR_NUMERIC (the nominal run fails: Euler
 * singularity), INS_ERR_NOMEM. Thread-safe: it reads scene and tr only and makes its FFTW
 * plans under FFTW's planner lock (ins_fft_planner_safe), so it may run beside a Monte Carlo
 * (mc_predict_async.h).
 */
ins_status mc_predict_run(const mc_scene *scene, const traj *tr, mc_predict *p, ins_err *err);

/*
 * mc_predict_run_at - mc_predict_run with, for a mode whose prediction is the covariance
 * analysis of its closed loop (MC_MODE_COVARIANCE: only at the samples asked for), the samples
 * steps[0..n_steps) beside the last (up to 16 of them); the other modes give every sample.
 */
ins_status mc_predict_run_at(const mc_scene *scene, const traj *tr, const size_t *steps,
                             size_t n_steps, mc_predict *p, ins_err *err);

/*
 * A poll that stops a prediction under way: should_stop(ctx) non-zero asks it to stop (NULL:
 * never). It is called from the thread that runs the prediction, between its steps: before
 * the model, once per term, and in the covariance analysis of a closed loop once per weighted
 * sum of a term at an output sample (each of them a fraction of a second on the shipped GNSS
 * drive). Polling reads no number of the prediction, so its result has the same bits.
 */
typedef struct mc_predict_stop {
    int (*should_stop)(void *ctx);
    void *ctx;
} mc_predict_stop;

/* mc_predict_stop_asked - 1 when stop (NULL: never) asks the prediction to stop. */
int mc_predict_stop_asked(const mc_predict_stop *stop);

/*
 * mc_predict_run_until - mc_predict_run_at that polls stop (NULL: never, then it is
 * mc_predict_run_at) and ends at the first poll that asks: INS_CANCELLED, with *p untouched
 * and nothing left allocated (err says so). Otherwise returns as mc_predict_run_at, the same
 * bits.
 */
ins_status mc_predict_run_until(const mc_scene *scene, const traj *tr, const size_t *steps,
                                size_t n_steps, const mc_predict_stop *stop, mc_predict *p,
                                ins_err *err);

/*
 * mc_predict_mean - the mean error (m) of term i at sample k, channel chan:
 * a fixed term's exact linear response (ins_linear_state_mean of its
 * unit-value shape times its signed value), 0 for the random terms, NaN
 * without a prediction.
 */
double mc_predict_mean(const mc_predict *p, size_t term, size_t k, int chan);

/* mc_predict_mean_total - the sum of mc_predict_mean over the terms. */
double mc_predict_mean_total(const mc_predict *p, size_t k, int chan);

/*
 * mc_predict_term_file - the file a message about term t names: for a
 * sensor term the IMU's (its Kalibr file for the white noise and rate random
 * walk it gives, else the file of the `imu:` section), for the others and a
 * scene without those paths the scene file.
 */
const char *mc_predict_term_file(const mc_scene *sc, const mc_predict_term *t);

/* mc_predict_term_fixed - 1 when t is a fixed term (a fixed kind, or the slip and model row of a
 * dead-reckoning scene): it moves the mean, its σ is 0. */
int mc_predict_term_fixed(const mc_predict_term *t);

/* mc_predict_any_fixed - 1 when a term of p is a fixed one (mean, not σ). */
int mc_predict_any_fixed(const mc_predict *p);

/* mc_predict_free - release; a zeroed struct is fine. */
void mc_predict_free(mc_predict *p);

/* mc_predict_var - variance (m²) of term i at sample k, channel chan. */
double mc_predict_var(const mc_predict *p, size_t term, size_t k, int chan);

/*
 * mc_predict_sigma_total - exact linear 1σ (m) of all terms together at
 * sample k (independent terms: variances add); NaN when a term has none.
 */
double mc_predict_sigma_total(const mc_predict *p, size_t k, int chan);

/*
 * mc_predict_none - the scene's terms with no prediction (every variance
 * NaN), for a budget whose prediction failed. Returns INS_OK or INS_ERR_NOMEM.
 */
ins_status mc_predict_none(const mc_scene *scene, const traj *tr, mc_predict *p, ins_err *err);

/*
 * mc_predict_sigma_series - exact linear 1σ (m) of all terms at every sample
 * into sigma[k·MC_N_CHAN + chan] (for error_vs_time.csv); NaN where a term
 * has no prediction.
 */
void mc_predict_sigma_series(const mc_predict *p, double *sigma);

/*
 * mc_predict_term_stats - the statistics of noise term t as mc_predict_run uses them, for a
 * caller that needs more than the variance (the covariance across times, mc_departure.h):
 * the unit-level sequence statistics *cov (free with ins_lin_cov_free), its input column *u
 * (INS_LIN_GYRO_X ..) and *scale: the factor of its variance (level²/copies), or for a fixed
 * term (mc_predict_term_fixed) its signed value, the factor of its shape's response (the
 * mean). nav is the prepared input of the scene's trajectory, nc its noise record. Returns
 * INS_OK, INS_ERR_INPUT (an initial or odometry term, or a kind with no statistics: the
 * Monte Carlo only), or the error of the statistics (INS_ERR_NOMEM).
 */
ins_status mc_predict_term_stats(const mc_scene *scene, const traj_nav_input *nav,
                                 const ins_noise_cfg *nc, const mc_predict_term *t,
                                 ins_lin_noise_cov *cov, unsigned *u, double *scale, ins_err *err);

/* One row of the prediction's table at one sample: a term, or "all". */
typedef struct mc_predict_row {
    const char *name;             /* "gyro x ARW", "all" */
    const char *label;            /* "gyro_x_arw", "all" (CSV and JSON) */
    int fixed;                    /* a fixed term: mean holds its signed error, sigma is 0 */
    double sigma_m[MC_N_CHAN];    /* 1σ (m) per channel; NaN: no exact prediction */
    double mean_m[MC_N_CHAN];     /* mean error (m): a fixed term's, "all": their sum */
    double share[MC_N_CHAN];      /* share of the channel's total variance; NaN for fixed */
    double cf_sigma_m[MC_N_CHAN]; /* the closed form's 1σ (m); NaN: none for this term */
} mc_predict_row;

/*
 * mc_predict_rows - the table's rows at sample k into rows[0..n_terms]: the
 * terms sorted by share of the cross-track variance (largest first, as
 * mc_predict_print prints them), then "all". Returns n_terms + 1.
 */
size_t mc_predict_rows(const mc_predict *p, const mc_scene *sc, const traj *tr, size_t k,
                       mc_predict_row *rows);

#endif
