/*
 * ins_ekf.h - error-state (indirect) extended Kalman filter of the Euler
 * strap-down mechanism, aided by the wheel speed at the rear axle and the
 * non-holonomic constraints (doc/ekf.md; doc/DESIGN.md "EKF-aided
 * navigation"). Pure numerics: no I/O.
 *
 * Nominal state: ins_nav_state propagated by the project's own mechanism
 * (ins_strapdown_euler_run, one sample interval at a time) from the IMU
 * samples corrected by the estimated biases, plus the estimated gyro bias
 * b_g (rad/s), accelerometer bias b_a (m/s²) and wheel-speed scale factor s.
 *
 * Error state e = truth − estimate (INS_EKF_NX = 16):
 *   [δp_n (m) 0..2, δv_n (m/s) 3..5, δ(φ,θ,ψ) (rad) 6..8,
 *    δb_g (rad/s) 9..11, δb_a (m/s²) 12..14, δs (1) 15].
 * Its transition per sample interval is the tangent-linear model of the
 * discrete mechanism (ins_linear_step_at, ins_linear.h) about the estimate:
 *   e_nav,k+1 = A_k e_nav,k − (B0_k + B1_k)·[δb_g; δb_a] − (B0_k + B1_k)·w,
 * with w the white IMU noise (per-sample variance q²·fs, q = ARW, VRW);
 * biases are first-order Gauss–Markov (τ = INFINITY: random walk), the
 * scale factor a random constant (plus an optional random walk).
 *
 * Measurements (vehicle frame = body frame b; rear-axle point P at lever
 * arm l_b from the IMU): v_P,b = C_n^b v_n + ω_b × l_b, and
 *   wheel speed:  z = (1 + s)·v_P,b,x + noise   (speed_meas_mps[k], NaN = none; times
 *                 (1 + κ) of the braking slip with a slip_model, below),
 *   NHC:          0 = v_P,b,y + noise,  0 = v_P,b,z + noise.
 * A tick-counted speed (tuning tick_m > 0) adds the rounding of the count at its window's
 * start as a state, so that the rounding telescopes as it does in the count (INS_EKF_TICK).
 * Joseph-form update (sequential scalar updates, R diagonal), P kept
 * symmetric; the error estimate is injected additively and reset to 0.
 */
#ifndef INS_EKF_H
#define INS_EKF_H

#include <stddef.h>

#include "ins_gnss.h"
#include "ins_status.h"
#include "ins_strapdown.h"

enum { INS_EKF_NX = 16 };

/*
 * The receiver's Gauss–Markov position error (ins_ekf_run_gnss with gm_sigma_m set): three more
 * error states after the 16, INS_EKF_GM .. INS_EKF_GM + 2 (m, N, E, D), so that the filter of a
 * GNSS run has INS_EKF_NX_GNSS = 19 states while it has fixes and 16 after its last one. The
 * covariance the callbacks and outputs see (ins_ekf_sample.p, ins_ekf_step_fn's phi, p_diag) is
 * that of the 16 always: the three only reach the others through the fixes' position rows.
 */
enum { INS_EKF_NGM = 3, INS_EKF_GM = 16, INS_EKF_NX_GNSS = 19 };

/*
 * The tick rounding of a tick-counted wheel speed (ins_ekf_tuning.tick_m > 0): one more error
 * state, INS_EKF_TICK, after the receiver's three (whose entries are 0 when they are not
 * carried), ρ (m), the counted distance's rounding at the start of the current speed window.
 * The speed of a window of T = update_stride·dt is the count difference over T, so its error is
 * (ρ − r_b)/T with r_b the rounding at the window's end, fresh, uniform over a tick (mean
 * tick/2, variance tick²/12): z = (1 + s)·v_P,x + (ρ − tick/2)/T + noise predicted, the
 * innovation variance holding tick²/(12·T²). After the update ρ becomes r_b (its estimate and
 * its covariance with the others from the same update), so consecutive windows share their
 * common end and the counted distance stays within a tick of the truth, as it does in the
 * measurement (ins_odo.h). ρ is constant between updates. A speed update whose window does not
 * start where the last one ended (the first, or after a sample without speed) starts ρ from its
 * prior, mean tick/2 and variance tick²/12, uncorrelated. The covariance the callbacks and
 * outputs see stays that of the 16.
 */
enum { INS_EKF_TICK = 19, INS_EKF_NX_MAX = 20 };

/* Indices of the error state. */
enum {
    INS_EKF_POS = 0, /* δp_n N, E, D (m) */
    INS_EKF_VEL = 3, /* δv_n N, E, D (m/s) */
    INS_EKF_ATT = 6, /* δφ, δθ, δψ (rad) */
    INS_EKF_BG = 9,  /* gyro bias x, y, z (rad/s) */
    INS_EKF_BA = 12, /* accelerometer bias x, y, z (m/s²) */
    INS_EKF_SF = 15  /* wheel-speed scale factor (1) */
};

/* Tuning, SI units. ins_ekf_tuning_init fills defaults; every field is checked. */
typedef struct ins_ekf_tuning {
    /* process noise */
    double gyro_arw_rad_rts[3];       /* gyro white noise density (rad/√s), >= 0 */
    double accel_vrw_mps_rts[3];      /* accel white noise density (m/s/√s), >= 0 */
    double gyro_bias_rw_radps_rts[3]; /* gyro bias driving density (rad/s/√s), >= 0 */
    double accel_bias_rw_mps2_rts[3]; /* accel bias driving density (m/s²/√s), >= 0 */
    double gyro_bias_tau_s;           /* Gauss–Markov time (s), > 0; INFINITY = random walk */
    double accel_bias_tau_s;          /* likewise */
    double sf_rw_rts;                 /* scale-factor random walk density (1/√s), >= 0 */
    /* measurements */
    double speed_sigma_mps;        /* wheel-speed noise 1σ (m/s), > 0 (white: with tick_m, the
                                      rounding is not in it) */
    double tick_m;                 /* distance per tick of a tick-counted speed (m), >= 0: the
                                      speed at update k is the mean over the update_stride
                                      intervals of its window, consecutive updates' windows
                                      contiguous, and its rounding the state INS_EKF_TICK
                                      (above); 0: none (the filter of 16 states) */
    double nhc_sigma_mps;          /* NHC noise 1σ (m/s) of lateral and vertical, > 0 */
    double nhc_slip_gain_s2pm;     /* rear side-slip gain c = m·a/(L·C_r) (s²/m), >= 0: the
                                      lateral NHC σ² is nhc_sigma² + (c·v̂_x²·ω̂_z)² (0: off) */
    size_t nhc_slip_lag_samples;   /* 0: ω̂_z of the slip term is the update sample's; else the
                                      largest |mean of ω̂_z| over the update intervals ending in
                                      the last nhc_slip_lag_samples samples, less
                                      nhc_slip_floor_radps (the side slip lags the steady-state
                                      formula; doc/ekf.md "Why these defaults" 2) */
    double nhc_slip_floor_radps;   /* >= 0: the white gyro noise of an interval mean, which the
                                      slip's σ should not follow */
    int use_speed;                 /* 1: update with speed_meas_mps, 0: ignore it */
    int use_nhc;                   /* 1: apply the NHC, 0: not */
    size_t update_stride;          /* update at samples k with k % stride == 0 (>= 1) */
    size_t propagate_stride;       /* propagate P at samples k with k % stride == 0, before each
                                      update and at the last sample (>= 1; 1: every sample; an
                                      ins_ekf_out.on_step forces 1; doc/ekf.md "Sub-rate
                                      propagation") */
    double lever_rear_axle_b_m[3]; /* IMU → rear-axle point in b (m) */
    /* the braking slip of the rear wheel (NULL: none): the wheel speed is predicted as
       (1 + s)·(1 + κ(â_x))·v_P,x, κ the brush model's practical slip of slip_model's rear axle
       (ins_odo_rear_slip) at the filter's own longitudinal acceleration â_x, the heading frame's
       forward component of the corrected specific force at the update sample; the
       accelerometer's white noise through it in the speed's variance (doc/ekf.md "The braking
       slip") */
    const struct ins_odo_model *slip_model; /* read during the run: it must outlive it */
    double slip_g_mps2; /* gravity of the slip model's axle loads (m/s²), finite, >= 0 */
    /* input errors proportional to the sensed signal (scale factor, misalignment, g-sensitivity),
       random constants the filter does not estimate: carried as a white input noise whose
       density² over input i is span·Σ_j (input_rel_sigma[i][j]·(u_j − input_ref[j]))², so that its
       integral over any time up to span has at least the variance of the constants' (doc/ekf.md
       "Input errors"). Input order ω_b x, y, z (rad/s), f_b x, y, z (m/s²). */
    double input_rel_sigma[6][6]; /* 1σ of input i's error per unit of input j (1), >= 0 */
    double input_ref[6];          /* the signal the calibration at rest removed (SI) */
    double input_err_span_s;      /* span (s), >= 0; 0: the run's length (n − 1)·dt */
    /* initial covariance: diagonal from p0_sigma, or the full p0 when set */
    double p0_sigma[INS_EKF_NX]; /* 1σ per error state (units above), > 0 */
    const double *p0_full;       /* NULL, or [16·16] row-major, symmetric positive definite */
    double sf0;                  /* initial scale-factor estimate (1), e.g. 0 */
    int frame; /* INS_EKF_FRAME_BODY (default) or INS_EKF_FRAME_HEADING: the frame of the
                  wheel speed and the NHC (see below) */
} ins_ekf_tuning;

/*
 * The measurement frame. BODY: v_P = C_n^b v_n + ω̂ × l_b (the wheels are fixed to the
 * IMU's body). HEADING: the frame of the true heading only (a level road; the body's roll
 * and pitch on its suspension do not tilt the wheels, ins/ins_odo.h):
 * v_P = Rz(ψ)ᵀ v_n + ω̂_z·[−l_y, l_x, 0] (the lever turned by the yaw rate only).
 */
enum { INS_EKF_FRAME_BODY = 0, INS_EKF_FRAME_HEADING = 1 };

/*
 * ins_ekf_tuning_init - defaults: all noise densities 0, τ = INFINITY,
 * speed σ 0.05 m/s, NHC σ 0.1 m/s, both measurements on, strides 1, lever 0,
 * p0_sigma: 0.1 m, 0.1 m/s, 1 mrad, 1e-4 rad/s, 1e-2 m/s², 1e-2; p0_full NULL.
 */
void ins_ekf_tuning_init(ins_ekf_tuning *t);

/*
 * ins_ekf_tuning_check - INS_OK, or INS_ERR_INPUT with a message naming the
 * first bad parameter (negative or non-finite density, σ <= 0, a stride 0,
 * p0 not positive definite, τ <= 0).
 */
ins_status ins_ekf_tuning_check(const ins_ekf_tuning *t, ins_err *err);

/* What the filter holds after sample k (passed to the per-sample callback). */
typedef struct ins_ekf_sample {
    ins_nav_state x;    /* estimated navigation state */
    double bg_radps[3]; /* estimated gyro bias */
    double ba_mps2[3];  /* estimated accel bias */
    double sf;          /* estimated scale factor */
    const double *p;    /* [16·16] row-major error covariance (read only, valid in the call) */
    int updated;        /* 1 when a measurement update was made at k */
} ins_ekf_sample;

typedef void (*ins_ekf_sample_fn)(void *ctx, size_t k, const ins_ekf_sample *s);

/* The measurements of an update, in the order the filter makes them (ins_ekf_gain_fn). */
enum { INS_EKF_MEAS_SPEED = 0, INS_EKF_MEAS_NHC_LAT = 1, INS_EKF_MEAS_NHC_VERT = 2 };

/* A GNSS fix's six scalar updates (ins_ekf_run_gnss): INS_EKF_MEAS_GNSS + i, i = 0..2 the
 * position N, E, D, 3..5 the velocity N, E, D. */
enum { INS_EKF_MEAS_GNSS = 3 };

/*
 * The filter's linearisation as it runs, for its covariance analysis (ins_ekf_cov.h): step k → k+1
 * with phi[16·16] (the transition of the error state, ins_ekf.h) and the mechanism's input
 * Jacobians b0[9·6], b1[9·6] (ins_linear_step_at, about the estimate, for the corrected inputs of
 * samples k and k+1); the scalar update of measurement meas (INS_EKF_MEAS_*) at sample k with the
 * gain gain[16] and the row row[16] of that update (the Joseph form's K and h). Read-only pointers,
 * valid in the call. While a GNSS run carries the receiver's Gauss–Markov states (INS_EKF_GM),
 * gain and row have 19 entries (the first 16 as above) and the three states' own transition is
 * the diagonal e^(−T/τ) over the step's T, outside phi (on_step makes every step one sample).
 * With the tick state (tick_m > 0) they have 20 (the receiver's entries 0 when not carried), ρ
 * constant between updates; on the wheel-speed update row[INS_EKF_TICK] = 1/T and
 * gain[INS_EKF_TICK] is the gain onto the window's end rounding that replaces ρ (the estimate
 * becomes tick/2 + gain·innovation), and a window that does not continue the last one (the
 * previous speed update not update_stride samples before) starts ρ from its prior first.
 */
typedef void (*ins_ekf_step_fn)(void *ctx, size_t k, const double *phi, const double *b0,
                                const double *b1);
typedef void (*ins_ekf_gain_fn)(void *ctx, size_t k, int meas, const double *gain,
                                const double *row);

/*
 * A GNSS fix measured at k_meas arriving at k (ins_ekf_run_gnss), called before its six scalar
 * updates (on_gain, INS_EKF_MEAS_GNSS + i): rows_meas[6·16] are the exact prediction's
 * dependence on the estimate as recorded at k_meas (after its wheel-speed and NHC update,
 * before its GNSS updates): the columns of the attitude (Ĉ·l, Ĉ·(ω̂ × l)) and of the gyro bias
 * (ω̂ = ω − b̂_g), the others 0. The prediction is p̂(k) − Δp̂ + Ĉ(k_meas)·l, Δ the mechanism's own
 * increments from k_meas to k: its dependence on the estimate at k is through p̂(k) − Δp̂.
 */
typedef void (*ins_ekf_gnss_fn)(void *ctx, size_t k, size_t k_meas, const double *rows_meas);

/* Optional outputs of a run; any pointer may be NULL. */
typedef struct ins_ekf_out {
    ins_nav_state *x_est;        /* [n] estimated navigation state per sample */
    double *p_est_m;             /* [3n] estimated position N, E, D (m) */
    double *p_diag;              /* [16n] diagonal of P per sample (units²) */
    double *p_pos;               /* [9n] 3×3 position covariance per sample (m²), row-major */
    double *aux_est;             /* [7n] b_g (3), b_a (3), s per sample */
    ins_ekf_sample_fn on_sample; /* called after every sample k (after its update) */
    void *ctx;
    ins_ekf_step_fn on_step; /* NULL, or called after every propagation k → k+1 (with ctx) */
    ins_ekf_gain_fn on_gain; /* NULL, or called after every scalar update (with ctx) */
    ins_ekf_gnss_fn on_gnss; /* NULL, or called before the updates of every GNSS fix */
} ins_ekf_out;

/*
 * ins_ekf_run - run the filter over n >= 2 samples in one go.
 * Given: tuning t (checked first), cfg (the mechanism's: dt, gravity),
 * x0_est (the initial estimate, e.g. truth + initial error), gyro_radps[3n]
 * and fsp_mps2[3n] (measured ω_b, f_b, as ins_strapdown_euler_run takes
 * them), speed_meas_mps[n] (wheel speed at the rear axle per sample, NaN =
 * no measurement at k; NULL = none at all).
 * Returned: the outputs requested in out, the estimate after the update at
 * each sample (sample 0: updated with its measurement, no propagation).
 * Returns INS_OK; INS_ERR_INPUT (bad tuning, n < 2); INS_ERR_NUMERIC (the
 * mechanism's failure, or a non-finite/non-positive innovation variance,
 * naming the time); outputs before the failing sample are valid.
 * Cost per sample: one RK4 step and its Jacobian, two 16×16 products.
 */
ins_status ins_ekf_run(const ins_ekf_tuning *t, const ins_strapdown_cfg *cfg,
                       const ins_nav_state *x0_est, size_t n, const double *gyro_radps,
                       const double *fsp_mps2, const double *speed_meas_mps, const ins_ekf_out *out,
                       ins_err *err);

/*
 * ins_ekf_run_nhc - ins_ekf_run with the values of the NHC pseudo-measurements
 * given: nhc_meas_mps[2n] = lateral, vertical rear-axle velocity "measured"
 * at sample k (NULL: 0, the constraint, as ins_ekf_run). For a known side
 * slip, or a consistency test whose pseudo-measurements carry the white
 * noise the filter assumes (tests/test_ekf.c).
 */
ins_status ins_ekf_run_nhc(const ins_ekf_tuning *t, const ins_strapdown_cfg *cfg,
                           const ins_nav_state *x0_est, size_t n, const double *gyro_radps,
                           const double *fsp_mps2, const double *speed_meas_mps,
                           const double *nhc_meas_mps, const ins_ekf_out *out, ins_err *err);

/*
 * GNSS fixes for ins_ekf_run_gnss (doc/gnss.md "The fused filter"): fix[0 .. n_fix), in
 * order of arrival (ins_gnss_fixes), each measured latency_samples before it arrives; the
 * antenna at lever_b_m (IMU → antenna, body frame, m); the filter's white measurement 1σ per
 * axis N, E, D of position (m) and velocity (m/s), each > 0 (a position σ may be 0 on an axis
 * with a Gauss–Markov σ above 0).
 *
 * The receiver's time-correlated position error (ins_gnss.h): a first-order Gauss–Markov process
 * per axis of stationary 1σ gm_sigma_m (m, >= 0) and correlation time gm_tau_s (s, > 0). With
 * any gm_sigma_m above 0 the filter carries it as three error states (INS_EKF_GM), stationary
 * from the start (P0 = σ², uncorrelated with the others) and discretised exactly per covariance
 * interval of T = len·dt (φ = e^(−T/τ), driving variance σ²·(1 − φ²); Gelb 1974 §3.8, exact for
 * any T, so the sub-rate propagation leaves it unchanged); the fix's position is then the
 * antenna's plus that error plus the white one of pos_sigma_m. All 0: no such states (16), and
 * pos_sigma_m is all the position error the filter assumes.
 */
typedef struct ins_ekf_gnss {
    const ins_gnss_fix *fix;
    size_t n_fix;
    size_t latency_samples;
    double lever_b_m[3];
    double pos_sigma_m[3];
    double vel_sigma_mps[3];
    double gm_sigma_m[3]; /* Gauss–Markov position error 1σ N, E, D (m), >= 0 */
    double gm_tau_s;      /* its correlation time (s), > 0 when a gm_sigma_m is */
    size_t odo_end; /* wheel-speed and NHC updates at samples below it only (0: at every sample):
                       after it the filter propagates alone, free inertial on the IMU corrected
                       by its bias estimates */
} ins_ekf_gnss;

/*
 * ins_ekf_run_gnss - ins_ekf_run_nhc with GNSS position and velocity updates: at the sample
 * k_avail a fix arrives, after the wheel-speed and NHC update of k, six sequential scalar
 * updates compare it with the filter's antenna position and velocity at k_meas:
 *   ẑ_p = p̂(k) − Δp̂ + Ĉ(k_meas)·l,   ẑ_v = v̂(k) − Δv̂ + Ĉ(k_meas)·(ω̂(k_meas) × l),
 * Δ the mechanism's own increments from k_meas to k (the corrections in between left out),
 * so a latency costs nothing without noise. Rows about the estimate at k: position
 * [I, −L·I, ∂(C l)/∂att, 0, 0, 0], velocity [0, I, ∂(C (ω × l))/∂att, C·[l]×, 0, 0] with L
 * the latency (s); the error at k_meas is taken as the error at k less L·δv (first order).
 * With the receiver's Gauss–Markov states (ins_ekf_gnss.gm_sigma_m) ẑ_p adds their estimate and
 * the position rows have 1 in their column (their change over the latency, L/τ of them, left
 * out); the estimate decays by φ per interval (a fix is at an interval's end, so it reads the
 * estimate decayed to its sample) and is never injected into the navigation state.
 * After the last fix they are observed no more and reach no other state: the filter drops them
 * (exact: the 16 states' estimate and covariance are what they would be with them) and goes on
 * with the 16, at the cost of mode ekf.
 * gnss NULL or n_fix 0: ins_ekf_run_nhc, bit for bit. Returns as ins_ekf_run_nhc, and
 * INS_ERR_INPUT for a σ <= 0 (< 0 for gm_sigma_m), a gm_tau_s <= 0 with a gm_sigma_m above 0,
 * or a fix out of order or beyond n; INS_ERR_NOMEM.
 */
ins_status ins_ekf_run_gnss(const ins_ekf_tuning *t, const ins_strapdown_cfg *cfg,
                            const ins_nav_state *x0_est, size_t n, const double *gyro_radps,
                            const double *fsp_mps2, const double *speed_meas_mps,
                            const double *nhc_meas_mps, const ins_ekf_gnss *gnss,
                            const ins_ekf_out *out, ins_err *err);

/*
 * ins_ekf_nees - NEES eᵀ·P_s⁻¹·e of the d×d block P_s of the indices
 * idx[0..d) of p (row-major, leading dimension ld: 16 for the full P, 3 for
 * an out.p_pos block), e[i] the error of state idx[i] (truth − estimate or
 * the reverse: it is quadratic). Returns NaN when the block is not positive
 * definite or d is 0 or above 16.
 */
double ins_ekf_nees(const double *p, unsigned ld, const unsigned *idx, unsigned d, const double *e);

/*
 * ins_ekf_nees_memo - ins_ekf_nees (the same bits) that keeps the block's Cholesky factor in m
 * and factors again only when the block differs from the last call's: a filter whose P is
 * propagated at a sub-rate (propagate_stride) holds P between its points, while the error
 * changes every sample. m starts zeroed ({0}); one m per sequence of calls.
 */
typedef struct ins_ekf_nees_memo {
    unsigned d; /* 0: nothing kept */
    int pd;     /* the kept block is positive definite */
    double blk[INS_EKF_NX * INS_EKF_NX], l[INS_EKF_NX * INS_EKF_NX];
} ins_ekf_nees_memo;

double ins_ekf_nees_memo_eval(ins_ekf_nees_memo *m, const double *p, unsigned ld,
                              const unsigned *idx, unsigned d, const double *e);

#endif
