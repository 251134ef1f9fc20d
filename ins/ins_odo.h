/*
 * ins_odo.h - odometry sensors from the single-track vehicle model: wheel
 * speed per axle and the steering-wheel angle, true and measured
 * (doc/odometry.md). Pure: no I/O.
 *
 * Frames: the road is level; the vehicle frame is the heading frame (yaw ψ
 * only: body roll and pitch from the suspension do not tilt the wheels).
 * With v_x, v_y the true horizontal velocity in that frame and r = ψ̇:
 *   rear rolling speed   v_r = v_x                       (the rear wheel points along x)
 *   road-wheel angle     tan δ = L·r/v_x                 (kinematic single track,
 *                                                         0 below INS_ODO_V_MIN_MPS)
 *   front rolling speed  v_f = v_x·cos δ + (v_y + a·r)·sin δ
 *   steering-wheel angle δ_sw = i_s·δ                    (i_s the steering ratio)
 * Measured, per iteration k (streams keyed by (seed, k), INS_ODO_STREAM):
 *   slip: v → v·(1 + κ), κ = σ/(1 − σ) from the brush model's theoretical slip σ of the
 *         axle's braking/driving force (ins_odo_slip);
 *   effective radius: × (1 + s_axle), s_axle ~ N(0, radius_sigma²) per iteration;
 *   white speed noise: + N(0, speed_noise²) per sample interval;
 *   ticks: the distance S_i = Σ interval speed·dt counted in ticks of 2πR/N from a random
 *          phase φ ~ U[0, 1) of a tick at t = 0 (the tone wheel's position: its own stream),
 *          the interval speed (c_i − c_{i−1})·2πR/(N·dt), so the counted distance is within
 *          (φ − 1, φ] ticks of the true one: over the iterations −f or 1 − f ticks (f the
 *          distance's fraction of a tick), mean 0, variance f(1 − f)·tick²;
 *   steering: δ_sw·(1 + ε) + offset, rounded to the resolution; ε, offset ~ N per iteration.
 */
#ifndef INS_ODO_H
#define INS_ODO_H

#include <stddef.h>
#include <stdint.h>

#include "ins_status.h"

/* Below this horizontal speed (m/s) the road-wheel angle of the kinematics is 0. */
#define INS_ODO_V_MIN_MPS 0.5

/* Stream ids of the odometry (sensor field 2 of ins_rng_stream_id's layout: not gyro 0 or accel
 * 1, so no IMU stream is touched): the per-iteration constants, and white speed noise per axle. */
#define INS_ODO_STREAM(what) (((uint64_t)2 << 48) | (uint64_t)(what))
enum {
    INS_ODO_STREAM_CONSTANTS = 0,
    INS_ODO_STREAM_NOISE_REAR = 1,
    INS_ODO_STREAM_NOISE_FRONT = 2,
    INS_ODO_STREAM_TICK_PHASE = 3 /* the tone wheels' phase at t = 0 (with ticks) */
};

/* Axles. */
enum { INS_ODO_REAR = 0, INS_ODO_FRONT = 1, INS_ODO_N_AXLES = 2 };

/* Where dead reckoning takes its speed and its heading from. */
typedef enum ins_odo_speed { INS_ODO_SPEED_REAR = 0, INS_ODO_SPEED_MEAN = 1 } ins_odo_speed;
typedef enum ins_odo_heading {
    INS_ODO_HEADING_GYRO = 0,    /* the integrated yaw gyro */
    INS_ODO_HEADING_STEERING = 1 /* ψ̇ = v·tan(δ_sw/i_s)/L from the steering-angle sensor */
} ins_odo_heading;

/* The odometry model (SI; 0 = off for every error). */
typedef struct ins_odo_model {
    /* vehicle (defaults: traj_vehicle_mid_size's geometry, ins_odo_model_default) */
    double cg_to_front_m, cg_to_rear_m; /* a, b; L = a + b */
    double steering_ratio;              /* i_s */
    double wheel_radius_m;              /* nominal effective rolling radius R */
    double mass_kg;                     /* m, for the axle forces of the slip */
    double cg_height_m;                 /* h, for the load transfer */
    /* wheel speed */
    double radius_sigma;    /* 1σ relative radius error per axle per iteration (fraction) */
    unsigned ticks_per_rev; /* N, 0: no quantization */
    double speed_noise_mps; /* white speed noise 1σ per sample interval (m/s) */
    double slip_stiffness;  /* C_κ/F_z per axle (per unit slip), 0: no slip */
    double mu;              /* friction coefficient μ of the brush model */
    double brake_front;     /* front axle's share of the longitudinal force */
    /* ABS (anti-lock braking) slip cycle: engages on an axle whose braking utilisation
       |F_x|/(μF_z) reaches abs_threshold; then the slip cycles about the brush model's peak
       slip σ_p = 3μ/k as σ_p·(1 + A·(2·frac(f·t) − 1)), a sawtooth of frequency f */
    double abs_threshold; /* utilisation at which ABS engages, 0 < x <= 1; 0: no ABS */
    double abs_cycle_hz;  /* f, the cycle frequency (Hz) */
    double abs_amplitude; /* A, the cycle's relative amplitude about σ_p, 0 <= A < 1 */
    /* steering-angle sensor */
    double steer_offset_rad;     /* 1σ offset per iteration */
    double steer_resolution_rad; /* LSB, 0: none */
    double steer_ratio_sigma;    /* 1σ relative steering-ratio error per iteration */
    /* dead reckoning */
    ins_odo_speed speed;
    ins_odo_heading heading;
} ins_odo_model;

/* ins_odo_model_default - the defaults (doc/odometry.md): mid-size car, R = 0.31 m, brush tyre
 * C_κ = 20·F_z, μ = 1, 70 % front braking, h = 0.55 m; every error 0 (off); no ABS (its cycle,
 * when engaged: 8 Hz, amplitude 0.5). */
void ins_odo_model_default(ins_odo_model *m);

/* The truth of the odometry per sample (owned arrays of n, ins_odo_truth_free). */
typedef struct ins_odo_truth {
    size_t n;
    double dt_s;
    double *vx_mps;                     /* horizontal velocity along the heading */
    double *vy_mps;                     /* ... to the right of it */
    double *yaw_rate_radps;             /* r = ψ̇ (Euler kinematics from ω_b) */
    double *ax_mps2;                    /* dv_x/dt (central differences), for the slip */
    double *wheel_mps[INS_ODO_N_AXLES]; /* kinematic rolling speeds v_r, v_f */
    double *delta_rad;                  /* road-wheel angle δ */
    double *steer_wheel_rad;            /* steering-wheel angle δ_sw = i_s·δ */
} ins_odo_truth;

/*
 * ins_odo_truth_make - the truth of n >= 2 samples at interval dt_s from the trajectory's
 * v_n[3n], att[3n] (roll, pitch, yaw) and ω_b[3n]. Returns INS_OK, INS_ERR_NOMEM.
 */
ins_status ins_odo_truth_make(const ins_odo_model *m, size_t n, double dt_s, const double *v_n_mps,
                              const double *att_rad, const double *gyro_radps, ins_odo_truth *out,
                              ins_err *err);

void ins_odo_truth_free(ins_odo_truth *t);

/*
 * ins_odo_slip - the brush model's theoretical slip σ (Pacejka 2012 §3.2, parabolic pressure,
 * pure longitudinal slip): F_x = μF_z·(1 − (1 − θ|σ|)³)·sign σ, θ = C_κ/(3μF_z), inverted:
 *   σ = sign(ρ)·3μ(1 − (1 − |ρ|)^{1/3})/k,  ρ = F_x/(μF_z) clipped to ±1, k = C_κ/F_z;
 * in the linear range σ ≈ F_x/C_κ. Returns σ (0 when k <= 0 or F_z <= 0).
 */
double ins_odo_slip(double fx_n, double fz_n, double k, double mu);

/*
 * ins_odo_axle_slip - κ of each axle at longitudinal acceleration ax (m/s²) and gravity g, at
 * time t_s (the ABS cycle's phase; the measurement reads it at mid-interval phase, t + dt/2,
 * so that sampling a whole cycle averages the sawtooth to 0): F_x = m·ax·share (front brake_front,
 * rear 1 − brake_front), F_z,f = m(g·b − ax·h)/L, F_z,r = m(g·a + ax·h)/L, σ the brush slip
 * (ins_odo_slip) or, with ABS engaged on a braking axle (F_x/(μF_z) <= −abs_threshold), the cycle
 * σ = −σ_p·(1 + A·(2·frac(f·t) − 1)), σ_p = 3μ/k; κ = σ/(1 − σ) (the practical slip: wheel
 * speed = v·(1 + κ)).
 */
void ins_odo_axle_slip(const ins_odo_model *m, double ax_mps2, double g_mps2, double t_s,
                       double kappa[INS_ODO_N_AXLES]);

/*
 * ins_odo_rear_slip - the rear axle's practical slip κ of the brush model (ins_odo_axle_slip
 * without the ABS cycle) at longitudinal acceleration ax (m/s²) and gravity g, and its derivative
 * dκ/dax (s²/m) into *dkappa_dax (NULL: not wanted): with ρ = F_x/(μF_z), F_x = m·ax·(1 −
 * brake_front), F_z = m(g·a + ax·h)/L, dρ/dax = (1 − brake_front)·L·g·a/(μ(g·a + ax·h)²),
 * dσ/dρ = μ(1 − |ρ|)^{−2/3}/k and dκ/dσ = 1/(1 − σ)²; 0 where ρ is clipped (|ρ| >= 1), F_z <= 0
 * or the model has no slip (k <= 0).
 */
double ins_odo_rear_slip(const ins_odo_model *m, double ax_mps2, double g_mps2, double *dkappa_dax);

/* The per-iteration constants of iteration k (one stream, four normals in this order). */
typedef struct ins_odo_draw {
    double scale[INS_ODO_N_AXLES]; /* radius errors s_r, s_f */
    double steer_ratio_err;        /* ε */
    double steer_offset_rad;
    double tick_phase[INS_ODO_N_AXLES]; /* the tone wheel's phase at t = 0, a fraction of a tick
                                           U[0, 1) (ticks only; 0 otherwise) */
} ins_odo_draw;

void ins_odo_draw_make(const ins_odo_model *m, uint64_t seed, uint64_t iteration, ins_odo_draw *d);

/* The measurements of one iteration (caller's arrays of n). */
typedef struct ins_odo_meas {
    double *interval_mps[INS_ODO_N_AXLES]; /* speed over interval (i−1, i], [0] = 0 */
    double *steer_wheel_rad;               /* measured steering-wheel angle per sample */
} ins_odo_meas;

/*
 * ins_odo_measure - the measurements of iteration `iteration` from the truth: per axle the
 * slipped, scaled rolling speed at each sample, its trapezoid distance per interval, white
 * noise, the tick count; the steering angle. g_mps2 for the slip's axle loads.
 */
void ins_odo_measure(const ins_odo_model *m, const ins_odo_truth *t, double g_mps2, uint64_t seed,
                     uint64_t iteration, ins_odo_meas *out);

#endif
