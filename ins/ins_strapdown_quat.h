/*
 * ins_strapdown_quat.h - the quaternion (rotation-vector) strap-down
 * mechanism, the Euler-to-quaternion hand-over at the Euler singularity, and
 * the table of mechanisms a scene chooses from.
 *
 * Frames and conventions as ins_strapdown.h: n = flat non-rotating NED,
 * b = x forward, y right, z down. Attitude quaternion q = [w, x, y, z]
 * (Hamilton product, scalar first) of the rotation b → n: v_n = q⊗v_b⊗q*,
 * C_b^n(q) the matching direction-cosine matrix (Groves 2013 eq 2.34).
 *
 * Integration scheme, per sample interval [t_k, t_k + h], with ω_b and f_b
 * linearly interpolated between the samples (ω(τ) = ω_k + (ω_{k+1} − ω_k)·τ/h,
 * the same input model as the Euler mechanism):
 *
 *   attitude  rotation vector of b(t_k + τ) relative to b(t_k), Bortz's
 *             equation φ̇ = ω + ½ φ×ω + … integrated to second order for the
 *             linear rate:  φ(τ) = α(τ) + (τ³/12)·ω_k × ω̇,
 *             α(τ) = ω_k τ + ω̇ τ²/2,  ω̇ = (ω_{k+1} − ω_k)/h.
 *             At τ = h the second term is the classical coning correction
 *             (h²/12)·ω_k × ω_{k+1} (½∫α×ω dτ for the linear rate;
 *             Bortz 1971, IEEE Trans. AES-7). q_{k+1} = q_k ⊗ q(φ(h)),
 *             q(φ) the exact exponential, then renormalised.
 *   velocity  v_{k+1} = v_k + C_b^n(q_k)·∫₀ʰ R(φ(τ))·f(τ) dτ + g_n·h
 *   position  p_{k+1} = p_k + v_k·h + C_b^n(q_k)·∫₀ʰ (h − τ)·R(φ(τ))·f(τ) dτ + g_n·h²/2
 *             Both integrals by 3-point Gauss–Legendre quadrature with the
 *             exact rotation R(φ(τ)) at each node. Expanding R ≈ I + [α×]
 *             gives back the classical rotation compensation ½ α×Δv and the
 *             sculling term (h²/12)·(ω_k × f_{k+1} − ω_{k+1} × f_k)
 *             (∫α×f dτ for linear ω, f: h²·(ω_k×f_k/8 + 5ω_k×f_{k+1}/24 +
 *             ω_{k+1}×f_k/24 + ω_{k+1}×f_{k+1}/8), minus ½ α×Δv); the
 *             quadrature keeps every higher term, so a fast spin loses
 *             nothing to a truncated series (what limits it is the linear
 *             interpolation of the sampled f_b, see
 *             scenarios/stress/roll_spin_1000dps.yaml).
 *
 * The scheme is second order in h for general inputs (the linear input
 * interpolation limits it, as for the Euler mechanism); for a constant
 * rate about a fixed axis with constant specific force in b it is exact but
 * for the 3-point quadrature, ≈ (Ωh)⁶/2·10⁶ relative per step.
 * tests/test_quat.c measures the order by step halving on a coning
 * trajectory. There is no singularity: the Euler angles handed to callers
 * are taken from C_b^n (pitch = atan2(−c31, hypot(c11, c21))), roll and yaw
 * unwrapped to be continuous from sample to sample.
 */
#ifndef INS_STRAPDOWN_QUAT_H
#define INS_STRAPDOWN_QUAT_H

#include <stddef.h>

#include "ins_status.h"
#include "ins_strapdown.h"

/* ---- quaternion kernels (pure math, no failure) ---- */

/* ins_quat_mul - out = a ⊗ b (Hamilton, scalar first). out may alias a or b. */
void ins_quat_mul(const double a[4], const double b[4], double out[4]);

/* ins_quat_from_rotvec - q = [cos(|φ|/2), sin(|φ|/2)·φ/|φ|] for a rotation
 * vector φ (rad); below |φ| = 1e-2 rad sin(|φ|/2)/|φ| is its Taylor series
 * to |φ|⁴ (truncation < 2e-18, below rounding). */
void ins_quat_from_rotvec(const double phi_rad[3], double q[4]);

/* ins_quat_from_euler - q of C_b^n = Rz(ψ)·Ry(θ)·Rx(φ): q = qz(ψ)⊗qy(θ)⊗qx(φ). */
void ins_quat_from_euler(const double att_rad[3], double q[4]);

/* ins_dcm_from_quat - C_b^n of a unit quaternion, row-major as ins_dcm_from_euler. */
void ins_dcm_from_quat(const double q[4], double c[3][3]);

/*
 * ins_euler_from_dcm - ZYX Euler angles of C_b^n: roll = atan2(c32, c33),
 * pitch = atan2(−c31, hypot(c11, c21)) (accurate up to ±90°),
 * yaw = atan2(c21, c11); roll and yaw in (−π, π]. At exactly ±90° pitch
 * only roll ∓ yaw is defined; the values returned are still finite.
 */
void ins_euler_from_dcm(const double c[3][3], double att_rad[3]);

/*
 * ins_attitude_error_rad - angle (rad) of the rotation between two attitudes
 * given as DCMs, |angle of C_a^T·C_b| in [0, π], from atan2 of the sine and
 * cosine parts (accurate for small angles, where acos would lose half the
 * digits).
 */
double ins_attitude_error_rad(const double ca[3][3], const double cb[3][3]);

/* ---- the quaternion mechanism ---- */

/* Navigation state of the quaternion mechanism. */
typedef struct ins_quat_state {
    double p_n_m[3];   /* position N, E, D (m) */
    double v_n_mps[3]; /* velocity N, E, D (m/s) */
    double q_bn[4];    /* attitude quaternion b → n, unit norm */
} ins_quat_state;

/*
 * ins_strapdown_quat_step - advance x over one sample interval cfg->dt_s with
 * inputs (w0, f0) at its start and (w1, f1) at its end (rad/s, m/s²), the
 * scheme of this header. Returns INS_OK, or INS_ERR_NUMERIC (x untouched)
 * when the new state is not finite.
 */
ins_status ins_strapdown_quat_step(const ins_strapdown_cfg *cfg, ins_quat_state *x,
                                   const double w0[3], const double f0[3], const double w1[3],
                                   const double f1[3]);

/*
 * ins_strapdown_quat_run - integrate n IMU samples from x0 with the
 * quaternion mechanism; same contract as ins_strapdown_euler_run (out,
 * last, on_step may be NULL; out[0] = *x0). Attitudes handed out are Euler
 * angles from the quaternion (see the header comment), roll and yaw
 * continued from x0's. Returns INS_OK, INS_ERR_INPUT (n = 0) or
 * INS_ERR_NUMERIC naming the time when the state turns non-finite.
 */
ins_status ins_strapdown_quat_run(const ins_strapdown_cfg *cfg, const ins_nav_state *x0, size_t n,
                                  const double *gyro_radps, const double *fsp_mps2,
                                  ins_nav_state *out, ins_nav_state *last, ins_step_fn on_step,
                                  void *ctx, ins_err *err);

/* ---- the mechanisms a scene chooses from ---- */

/* What a run did beyond its states. */
typedef struct ins_mech_info {
    int handed_over;           /* 1: the Euler mechanism handed over to the quaternion one */
    size_t handover_k;         /* sample where it did (the last Euler state) */
    double handover_t_s;       /* its time t0 + k·dt (s) */
    double handover_pitch_rad; /* pitch there (rad) */
} ins_mech_info;

/*
 * A strap-down mechanism: run integrates n samples from x0 as
 * ins_strapdown_euler_run does (on_step after each sample, *last = final
 * state; either may be NULL) and fills *info (may be NULL).
 */
typedef ins_status (*ins_mech_run_fn)(const ins_strapdown_cfg *cfg, const ins_nav_state *x0,
                                      size_t n, const double *gyro_radps, const double *fsp_mps2,
                                      ins_step_fn on_step, void *ctx, ins_nav_state *last,
                                      ins_mech_info *info, ins_err *err);

typedef struct ins_mechanism_type {
    const char *name;        /* "euler", "quaternion", "euler+handover" */
    const char *description; /* one line for reports */
    ins_mech_run_fn run;
} ins_mechanism_type;

/* Euler angles, RK4 (ins_strapdown_euler_run): stops at the singularity. */
extern const ins_mechanism_type ins_mech_euler;
/*
 * Euler angles until the Euler mechanism fails on finite inputs (the
 * singularity |cos θ| < cfg->cos_pitch_min), then the quaternion mechanism
 * from the last Euler state to the end; info says where. A failure of the
 * quaternion part (non-finite state) is reported as such; non-finite inputs
 * are reported by the Euler part and not handed over.
 */
extern const ins_mechanism_type ins_mech_euler_handover;
/* The quaternion (rotation-vector) mechanism of this header. */
extern const ins_mechanism_type ins_mech_quaternion;

#endif
