/*
 * traj_gen.c - the maneuver generator: continuous-time kinematics of a
 * vehicle → a kinematically consistent, sampled trajectory (traj.h).
 *
 * Structure (one generator for every maneuver of the project):
 *
 *   1. A longitudinal profile (long_profile): acceleration along the path as
 *      a chain of segments, each a ramp a0 → a1 of a given shape (linear,
 *      raised cosine) or a hold (a0 = a1). Speed and jerk follow in closed
 *      form from the shape's integrals (shape table below).
 *   2. A maneuver model (gen_model_type): given t, returns velocity and
 *      acceleration in n, the body's Euler angles and their rates, and says
 *      where those are not smooth (breakpoints). The straight braking stop
 *      (straight_model) is the one model so far: a level straight road,
 *      constant heading, pitch from the quasi-static braking dive
 *      θ = k·a_long. A bicycle model, lateral paths, grade and bank are
 *      further models of the same table; the core does not change.
 *   3. The core (traj_gen_sample, traj_gen_core.c): for every sample it takes the model's state,
 *      computes C_b^n = Rz(ψ)Ry(θ)Rx(φ) (ins_dcm_from_euler), the body rate
 *      from the ZYX kinematics
 *          p = φ̇ − ψ̇ sinθ,  q = θ̇ cosφ + ψ̇ cosθ sinφ,  r = −θ̇ sinφ + ψ̇ cosθ cosφ,
 *      acc = C_n^b a_n, grav = C_n^b [0, 0, g], and integrates the position
 *      p_n = ∫ v_n dt with 5-point Gauss–Legendre quadrature on each sample
 *      interval, split at the model's breakpoints (exact for polynomials of
 *      degree 9 on each smooth piece; for 5 ms steps the quadrature error is
 *      far below the rounding of the sum, which is compensated).
 *
 * Because every column comes from the same continuous-time motion, a
 * noise-free strap-down of gyro and acc − grav reproduces p_n, v_n and the
 * attitude up to the strap-down's own discretisation error.
 */
#include "traj.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "ins_strapdown.h"
#include "ins_units.h"
#include "traj_gen_core.h"

/* ------------------------------------------------------------------------ */
/* Maneuver models                                                          */
/* ------------------------------------------------------------------------ */

/*
 * Straight level road at constant heading ψ0, speed from a longitudinal
 * profile, body pitch from the quasi-static braking dive θ = k·a_long, roll 0.
 * The tracked point (the body origin) moves on the road plane: heave and the
 * lever-arm motion of pitching are neglected (mm scale).
 */
typedef struct straight_model {
    long_profile lp;
    double heading_rad;
    double pitch_gradient_rad_per_mps2;
} straight_model;

static void straight_eval(const void *model, double t_s, gen_kin *kin)
{
    const straight_model *m = model;
    long_state st;
    traj_long_profile_eval(&m->lp, t_s, &st);
    const double c = cos(m->heading_rad), s = sin(m->heading_rad);
    kin->v_n_mps[0] = st.v_mps * c;
    kin->v_n_mps[1] = st.v_mps * s;
    kin->v_n_mps[2] = 0.0;
    kin->a_n_mps2[0] = st.a_mps2 * c;
    kin->a_n_mps2[1] = st.a_mps2 * s;
    kin->a_n_mps2[2] = 0.0;
    kin->att_rad[0] = 0.0;
    kin->att_rad[1] = m->pitch_gradient_rad_per_mps2 * st.a_mps2;
    kin->att_rad[2] = m->heading_rad;
    kin->att_rate_radps[0] = 0.0;
    kin->att_rate_radps[1] = m->pitch_gradient_rad_per_mps2 * st.j_mps3;
    kin->att_rate_radps[2] = 0.0;
}

static size_t straight_breaks(const void *model, double *t_s, size_t max)
{
    const straight_model *m = model;
    size_t n = 0;
    for (size_t i = 0; i <= m->lp.n_seg && n < max; i++) {
        t_s[n++] = i < m->lp.n_seg ? m->lp.seg[i].t_start_s : traj_long_profile_end(&m->lp);
    }
    return n;
}

static const gen_model_type model_straight = {"straight level road", straight_eval,
                                              straight_breaks};

/* ------------------------------------------------------------------------ */
/* Core: model → sampled, consistent trajectory                             */
/* ------------------------------------------------------------------------ */

/* ------------------------------------------------------------------------ */
/* Public: the straight braking stop                                        */
/* ------------------------------------------------------------------------ */

/* The in-lane stop's design values (README.md "Generator"). */
#define IN_LANE_V0_KMH 130.0
#define IN_LANE_T_STOP_S 10.0
#define IN_LANE_FS_HZ 200.0
#define IN_LANE_ONSET_S 0.5
#define IN_LANE_RELEASE_S 0.5
#define IN_LANE_PITCH_DEG_PER_G 1.5
#define IN_LANE_G_MPS2 9.81

/* Largest |pitch| the generator accepts (rad): far from the Euler singularity
 * and from any road vehicle's dive. */
#define GEN_PITCH_MAX_RAD (INS_PI / 4.0)

/* Largest number of samples the generator makes. */
#define GEN_MAX_SAMPLES 100000000.0

/*
 * traj_stop_params_in_lane - the seed's aggressive in-lane stop (seed §2.2.3):
 * 130 km/h (36.11 m/s) to standstill at t = 10 s, 200 Hz, heading north,
 * raised-cosine onset and release of 0.5 s each (plateau deceleration
 * v0/9.5 s = 3.80 m/s²), pitch gradient 1.5 °/g (g = 9.80665 m/s² as the
 * unit g, i.e. 2.6696e-3 rad per m/s²), gravity 9.81 m/s².
 * Given p; returned: *p filled.
 */
void traj_stop_params_in_lane(traj_stop_params *p)
{
    p->fs_hz = IN_LANE_FS_HZ;
    p->v0_mps = IN_LANE_V0_KMH / 3.6;
    p->t_stop_s = IN_LANE_T_STOP_S;
    p->onset_s = IN_LANE_ONSET_S;
    p->release_s = IN_LANE_RELEASE_S;
    p->heading_rad = 0.0;
    p->pitch_gradient_rad_per_mps2 = IN_LANE_PITCH_DEG_PER_G * INS_RAD_PER_DEG / INS_G0_MPS2;
    p->g_mps2 = IN_LANE_G_MPS2;
}

/* Check the parameters; returns INS_OK and the sample count. */
static ins_status check_stop_params(const traj_stop_params *p, size_t *n, ins_err *err)
{
    const char *what = NULL;
    if (!(isfinite(p->fs_hz) && p->fs_hz > 0.0)) {
        what = "fs_hz (expected a finite rate > 0 Hz)";
    } else if (!(isfinite(p->v0_mps) && p->v0_mps >= 0.0)) {
        what = "v0_mps (expected a finite speed >= 0 m/s)";
    } else if (!(isfinite(p->t_stop_s) && p->t_stop_s > 0.0)) {
        what = "t_stop_s (expected a finite time > 0 s)";
    } else if (!(isfinite(p->onset_s) && p->onset_s > 0.0)) {
        what = "onset_s (expected a finite duration > 0 s: the onset is jerk-limited)";
    } else if (!(isfinite(p->release_s) && p->release_s > 0.0)) {
        what = "release_s (expected a finite duration > 0 s: the release is jerk-limited)";
    } else if (!(p->onset_s + p->release_s <= p->t_stop_s)) {
        what = "onset_s + release_s (expected at most t_stop_s)";
    } else if (!isfinite(p->heading_rad)) {
        what = "heading_rad (expected a finite angle)";
    } else if (!isfinite(p->pitch_gradient_rad_per_mps2)) {
        what = "pitch_gradient_rad_per_mps2 (expected a finite gradient)";
    } else if (!(isfinite(p->g_mps2) && p->g_mps2 > 0.0)) {
        what = "g_mps2 (expected a finite gravity > 0 m/s²)";
    }
    if (what != NULL) {
        ins_err_set(err, "traj_generate_stop: bad %s", what);
        return INS_ERR_INPUT;
    }
    double steps;
    if (!traj_gen_steps("traj_generate_stop", "t_stop_s", p->t_stop_s, p->fs_hz, 1.0,
                        GEN_MAX_SAMPLES, &steps, err)) {
        return INS_ERR_INPUT;
    }
    const double plateau = p->v0_mps / (p->t_stop_s - 0.5 * (p->onset_s + p->release_s));
    if (!(fabs(p->pitch_gradient_rad_per_mps2 * plateau) <= GEN_PITCH_MAX_RAD)) {
        ins_err_set(err,
                    "traj_generate_stop: pitch %.6g rad at the plateau deceleration %.6g m/s² "
                    "(expected |pitch| <= %.4g rad)",
                    p->pitch_gradient_rad_per_mps2 * plateau, plateau, GEN_PITCH_MAX_RAD);
        return INS_ERR_INPUT;
    }
    *n = (size_t)steps + 1;
    return INS_OK;
}

/*
 * traj_generate_stop - a kinematically consistent straight braking stop.
 * Given p (traj_stop_params_in_lane gives the shipped one), err (may be NULL).
 * Model: speed v0 at t = 0 with zero acceleration; the deceleration rises
 * along a raised cosine over onset_s to the plateau D, holds, and falls along
 * a raised cosine over release_s to zero at t_stop_s, where the speed is zero:
 *     v0 = ∫ a = D·(t_stop − (onset + release)/2)  ⇒  D = v0 / (t_stop − (onset + release)/2),
 * stop distance = ∫₀ᵀ t·(−a) dt (integration by parts with v(T) = 0)
 *     = D·[T₁²/4 + T₁²/π² + ((T − T₂)² − T₁²)/2 + (T − T₂)·T₂/2 + T₂²/4 − T₂²/π²]
 * (T₁ = onset, T₂ = release, T = t_stop; = v0·T/2 when T₁ = T₂). Pitch
 * θ = k·a_long (dive when braking), roll 0, yaw = heading; start at p_n = 0.
 * Samples t_k = k/fs_hz, k = 0..t_stop·fs_hz (inclusive).
 * Returned: INS_OK and *out (metadata: generator text, gravity_mps2 = g, the
 * parameters in notes); INS_ERR_INPUT for impossible parameters (message in
 * err), INS_ERR_NOMEM; *out untouched on failure.
 */
ins_status traj_generate_stop(const traj_stop_params *p, traj **out, ins_err *err)
{
    size_t n = 0;
    ins_status st = check_stop_params(p, &n, err);
    if (st != INS_OK) {
        return st;
    }
    const double decel = p->v0_mps / (p->t_stop_s - 0.5 * (p->onset_s + p->release_s));
    const double hold_s = p->t_stop_s - p->onset_s - p->release_s;
    straight_model m;
    m.heading_rad = p->heading_rad;
    m.pitch_gradient_rad_per_mps2 = p->pitch_gradient_rad_per_mps2;
    traj_long_profile_init(&m.lp, 0.0, p->v0_mps);
    traj_long_profile_add(&m.lp, p->onset_s, 0.0, -decel, &traj_gen_shape_raised_cosine);
    if (hold_s > 0.0) {
        traj_long_profile_add(&m.lp, hold_s, -decel, -decel, &traj_gen_shape_linear);
    }
    traj_long_profile_add(&m.lp, p->release_s, -decel, 0.0, &traj_gen_shape_raised_cosine);
    traj_long_profile_finish(&m.lp);
    /* at rest at t_stop by the choice of D; the forward sum of the segments
     * misses zero by rounding only (~1e-15 m/s), so the end speed is set */
    m.lp.seg[m.lp.n_seg - 1].v_end_mps = 0.0;

    traj *tr = traj_alloc(n);
    if (tr == NULL) {
        ins_err_set(err, "traj_generate_stop: out of memory for %zu samples", n);
        return INS_ERR_NOMEM;
    }
    const double p0[3] = {0.0, 0.0, 0.0};
    traj_gen_sample(&model_straight, &m, 0.0, p->fs_hz, p0, p->g_mps2, tr);

    snprintf(tr->generator, sizeof tr->generator,
             "strapsim traj_generate_stop (%s, raised-cosine onset and release)",
             model_straight.name);
    snprintf(tr->notes, sizeof tr->notes,
             "maneuver: straight braking stop to standstill\n"
             "v0_mps: %.10g\n"
             "t_stop_s: %.10g\n"
             "fs_hz: %.10g\n"
             "onset_s: %.10g\n"
             "release_s: %.10g\n"
             "plateau_decel_mps2: %.10g\n"
             "mean_decel_mps2: %.10g\n"
             "heading_deg: %.10g\n"
             "pitch_gradient_deg_per_g: %.10g\n"
             "pitch_gradient_note: quasi-static dive theta = k*a_long, g = 9.80665 m/s2 as unit; "
             "see trajectories/README.md\n",
             p->v0_mps, p->t_stop_s, p->fs_hz, p->onset_s, p->release_s, decel,
             p->v0_mps / p->t_stop_s, p->heading_rad / INS_RAD_PER_DEG,
             p->pitch_gradient_rad_per_mps2 * INS_G0_MPS2 / INS_RAD_PER_DEG);
    *out = tr;
    return INS_OK;
}
