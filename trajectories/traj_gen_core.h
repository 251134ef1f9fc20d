/*
 * traj_gen_core.h - private to trajectories/: the generator's core and the
 * maneuver-model interface, so that maneuver models can live in files of
 * their own (traj_gen.c has the longitudinal profile and the straight stop).
 *
 * A model gives continuous-time kinematics; traj_gen_sample turns them into a
 * sampled trajectory whose columns are mutually consistent (see traj_gen.c's
 * header comment for the method).
 */
#ifndef TRAJ_GEN_CORE_H
#define TRAJ_GEN_CORE_H

#include <stddef.h>

#include "traj.h"

/* Most breakpoints a model may report. */
#define GEN_MAX_BREAKS 1024

/* What a maneuver model says about the vehicle at one time. */
typedef struct gen_kin {
    double v_n_mps[3];        /* velocity in n (m/s) */
    double a_n_mps2[3];       /* dv_n/dt: non-gravitational acceleration in n (m/s²) */
    double att_rad[3];        /* body roll φ, pitch θ, yaw ψ (rad) */
    double att_rate_radps[3]; /* φ̇, θ̇, ψ̇ (rad/s) */
} gen_kin;

/*
 * A maneuver model: eval gives the kinematics at t (s); breaks lists up to
 * max times where they are not smooth (returns how many), so that the core's
 * quadrature never straddles a kink.
 */
typedef struct gen_model_type {
    const char *name;
    void (*eval)(const void *model, double t_s, gen_kin *kin);
    size_t (*breaks)(const void *model, double *t_s, size_t max);
} gen_model_type;

/* ---- ramps and the chain-of-ramps profile (traj_gen_profile.c) ---------- */

/*
 * A ramp shape: w(u) rises from w(0) = 0 to w(1) = 1; w1 = ∫₀ᵘ w, w2 = ∫₀ᵘ w1
 * (so that speed and distance over the ramp are closed forms), dw = dw/du.
 */
typedef struct ramp_shape {
    const char *name;
    double (*w)(double u);
    double (*w1)(double u);
    double (*w2)(double u);
    double (*dw)(double u);
} ramp_shape;

#define LONG_MAX_SEGMENTS 16

/* One segment of the longitudinal acceleration. */
typedef struct long_segment {
    double duration_s;       /* > 0 */
    double a0_mps2, a1_mps2; /* acceleration at start and end (m/s²) */
    const ramp_shape *shape;
    /* filled by traj_long_profile_finish */
    double t_start_s;
    double v_start_mps;
    double v_end_mps; /* may be set exactly by a maneuver that ends at a known speed */
    double s_start_m;
} long_segment;

/* Along-path motion: speed v(t), acceleration a(t), jerk j(t) from v0. */
typedef struct long_profile {
    double t0_s;   /* start time (s) */
    double v0_mps; /* speed at t0 (m/s) */
    size_t n_seg;
    long_segment seg[LONG_MAX_SEGMENTS];
} long_profile;

/* Along-path state at one time. */
typedef struct long_state {
    double s_m;    /* distance since t0 (m) */
    double v_mps;  /* speed (m/s) */
    double a_mps2; /* acceleration (m/s²) */
    double j_mps3; /* jerk (m/s³) */
} long_state;

/* The two ramp shapes: linear (constant jerk) and raised cosine
 * w = (1 − cos πu)/2 (jerk continuous and zero at both ends). */
extern const ramp_shape traj_gen_shape_linear;
extern const ramp_shape traj_gen_shape_raised_cosine;

/* traj_long_profile_init - an empty profile starting at t0_s with speed v0_mps. */
void traj_long_profile_init(long_profile *lp, double t0_s, double v0_mps);

/* traj_long_profile_add - append a ramp a0 → a1 of duration_s; returns 0, or −1
 * when the table (LONG_MAX_SEGMENTS) is full. */
int traj_long_profile_add(long_profile *lp, double duration_s, double a0_mps2, double a1_mps2,
                          const ramp_shape *shape);

/* traj_long_profile_finish - fill each segment's start time, speed and distance
 * (closed forms); call after the last traj_long_profile_add. */
void traj_long_profile_finish(long_profile *lp);

/* traj_long_profile_end - end time of the last segment (s). */
double traj_long_profile_end(const long_profile *lp);

/* traj_long_profile_eval - distance, speed, acceleration and jerk at t_s; before
 * t0 and after the last segment the boundary acceleration is held. */
void traj_long_profile_eval(const long_profile *lp, double t_s, long_state *st);

/*
 * traj_gen_sample - sample model at t_k = t0 + k/fs, k = 0..tr->n−1, into tr,
 * starting from position p0_m (m) with gravity g_mps2 (m/s²) along n's down
 * axis. Fills t, p, v, att, gyro, acc, grav, dt_s and gravity_mps2.
 */
void traj_gen_sample(const gen_model_type *type, const void *model, double t0_s, double fs_hz,
                     const double p0_m[3], double g_mps2, traj *tr);

/*
 * traj_gen_steps - the steps of a record of duration_s at fs_hz when
 * duration_s·fs_hz is a whole number (within 1e-9 of itself) from lo_steps
 * to below hi_steps: 1 and *steps = that number; else 0 with the message
 * "WHO: KEY·fs_hz = ... (expected a whole number of samples from lo to hi)"
 * in err (KEY: the name of the duration).
 */
int traj_gen_steps(const char *who, const char *key, double duration_s, double fs_hz,
                   double lo_steps, double hi_steps, double *steps, ins_err *err);

#endif
