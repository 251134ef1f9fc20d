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

/*
 * traj_gen_sample - sample model at t_k = t0 + k/fs, k = 0..tr->n−1, into tr,
 * starting from position p0_m (m) with gravity g_mps2 (m/s²) along n's down
 * axis. Fills t, p, v, att, gyro, acc, grav, dt_s and gravity_mps2.
 */
void traj_gen_sample(const gen_model_type *type, const void *model, double t0_s, double fs_hz,
                     const double p0_m[3], double g_mps2, traj *tr);

#endif
