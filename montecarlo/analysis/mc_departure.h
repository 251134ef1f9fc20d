/*
 * mc_departure.h - the lane-departure and overrun probabilities of a stop
 * (doc/departure.md): P(the cross-track error passes the margin of a side at
 * some sample of the stop), and P(the along-track error passes the overrun
 * allowance), for the lane of the scene (mc_lane, `lane:`). The car steers
 * its estimate onto the path, so the truth is the path minus the error
 * (error = estimate − truth, mc_run.h): it is left of the path when the
 * cross-track error is right (> 0), past the stopping point when the
 * along-track error is behind (< 0).
 *
 * Two answers that must agree: the Monte Carlo's fraction of iterations whose
 * error path crossed (from the per-iteration extremes of the run,
 * mc_result.ext), with its Clopper–Pearson interval; and the exact linear
 * Gaussian process of the prediction (mc_predict.h): the joint normal of the
 * error at a grid of the trajectory's samples (the covariance across times,
 * ins_linear_xcov.h), whose probability of staying inside is a rectangle
 * probability (Genz's method, ins_mvn.h, with its own error).
 */
#ifndef MC_DEPARTURE_H
#define MC_DEPARTURE_H

#include <stddef.h>

#include "ins_status.h"
#include "mc_run.h"
#include "mc_scene.h"
#include "traj.h"

/* The three answers: leaving on the left, on the right, overrunning the stopping point. */
enum { MC_DEP_LEFT = 0, MC_DEP_RIGHT, MC_DEP_OVERRUN, MC_DEP_N };

/* Their names in tables, CSV and JSON: "left", "right", "overrun". */
extern const char *const mc_dep_names[MC_DEP_N];

/* Most grid samples of the exact answer (the dimension of the normal): the grid of the stop
 * (mc_run.h), where a run with percentiles keeps them too. */
#define MC_DEP_MAX_TIMES MC_GRID_MAX_TIMES

/* The wanted error of Genz's estimate (3 standard errors) and its most evaluations. */
#define MC_DEP_ABS_TOL 2e-4
#define MC_DEP_MAX_POINTS 200000L

/* mc_dep_margin_m - the margin (m) of answer i of lane, 0 when it is not asked. */
double mc_dep_margin_m(const mc_lane *lane, int i);

/* The exact linear Gaussian answer. */
typedef struct mc_departure_exact {
    double p[MC_DEP_N];    /* probability; NaN: not asked, or no prediction */
    double err3[MC_DEP_N]; /* Genz's stated error (3 standard errors) */
    size_t n_times;        /* grid samples (the normal's dimension) */
    double grid_dt_s;      /* their spacing (s) */
    double wall_s;         /* wall time (s) */
} mc_departure_exact;

/*
 * mc_departure_exact_run - the exact answers for scene->lane on tr: the grid is the stop's
 * (mc_run.h: of its m = n − k0 samples, k0 = stop_first, every ⌈(m−1)/MC_DEP_MAX_TIMES⌉-th
 * sample after k0, the last included; mc_run_grid_n, mc_run_grid_step), the mean and
 * covariance of the along- and cross-track error there from every term of the scene
 * (noise terms by ins_linear_output_cov with mc_predict_term_stats, initial errors by
 * Φ_K·P0·Φ_Lᵀ, fixed terms as the mean), then ins_mvn_rect per asked answer. The model is the
 * mode's linear one: free inertial the strap-down mechanism's; dead reckoning its yaw-gyro and
 * odometry models (mc_predict_odo.h: odometry terms by mc_odo_term_cov, the slip and model
 * row's noise-free error as the mean); the EKF the tangent of its closed loop (ins_ekf_cov.h,
 * mc_ekf_nominal: adjoint weights per output on the IMU columns, the rear interval speeds and
 * the initial error; the noise-free run's error as the mean). stop_first is the run's own
 * (mc_result.stop_first, which its extremes for mc_departure_mc_of and its grid start from), so
 * that both answers are of the same stop; without a run, the stop the run would have
 * (mc_run_stop_first of its configuration). Returns INS_OK, INS_ERR_INPUT (a mode with neither;
 * a term without statistics: the message says which; stop_first not below tr->n),
 * INS_ERR_NUMERIC (the nominal run), INS_ERR_NOMEM. Thread-safe: its FFTW plans are made under
 * FFTW's planner lock (ins_fft_planner_safe).
 */
ins_status mc_departure_exact_run(const mc_scene *scene, const traj *tr, size_t stop_first,
                                  mc_departure_exact *out, ins_err *err);

/*
 * mc_departure_cov - the joint normal mc_departure_exact_run integrates on the stop from
 * sample stop_first: the grid samples k[0..*m), then c[2m × 2m] (row-major; outputs 0..m−1 the
 * cross-track error at the grid, m..2m−1 the along-track error) and mean[2m]. k, c and mean are the
 * caller's arrays of MC_DEP_MAX_TIMES, (2·MC_DEP_MAX_TIMES)² and 2·MC_DEP_MAX_TIMES values. Returns
 * as mc_departure_exact_run. For tests and for a caller that wants the process itself.
 */
ins_status mc_departure_cov(const mc_scene *scene, const traj *tr, size_t stop_first, size_t *m,
                            size_t *k, double *c, double *mean, ins_err *err);

/* The Monte Carlo's answer. */
typedef struct mc_departure_mc {
    long n;               /* iterations */
    long count[MC_DEP_N]; /* iterations that crossed */
    double p[MC_DEP_N];   /* count/n; NaN: not asked or no extremes */
    double lo[MC_DEP_N];  /* Clopper–Pearson interval at the level given */
    double hi[MC_DEP_N];
} mc_departure_mc;

/*
 * mc_departure_mc_of - the Monte Carlo's answers from the per-iteration extremes ext
 * (mc_result.ext: iterations rows of MC_EXT_N) against lane: left when the largest cross-track
 * error is above margin_left_m, right when the least is below −margin_right_m, overrun when
 * the least along-track error is below −overrun_m (the truth is the path minus the error);
 * the interval
 * [B⁻¹(α/2; k, n−k+1), B⁻¹(1−α/2; k+1, n−k)] (Clopper & Pearson 1934, GSL's beta quantiles).
 * ext NULL: all NaN.
 */
void mc_departure_mc_of(const mc_lane *lane, const double *ext, long iterations, double level,
                        mc_departure_mc *out);

#endif
