/*
 * traj_gen_stress.c - analytic stress trajectories for the numerical-stability
 * scenes (scenarios/stress/): extreme attitude, spin, vibration and long rest,
 * each a maneuver model of the generator's interface (traj_gen_core.h) with
 * closed-form kinematics, sampled by traj_gen_sample like every other model.
 */
#include <math.h>
#include <stdio.h>

#include "traj.h"
#include "traj_gen_core.h"
#include "ins_units.h"

/* Largest number of samples a stress trajectory may have. */
#define STRESS_MAX_SAMPLES 100000000.0

/* ---- the models ---- */

/* Rest, pitch rising along a raised cosine 0 → θmax over rise_s, then held. */
static void pitch_up_eval(const void *model, double t_s, gen_kin *kin)
{
    const traj_stress_params *p = model;
    const double u = t_s <= 0.0 ? 0.0 : t_s >= p->rise_s ? 1.0 : t_s / p->rise_s;
    const int rising = t_s > 0.0 && t_s < p->rise_s;
    for (int i = 0; i < 3; ++i) {
        kin->v_n_mps[i] = kin->a_n_mps2[i] = kin->att_rad[i] = kin->att_rate_radps[i] = 0.0;
    }
    kin->att_rad[1] = p->angle_rad * 0.5 * (1.0 - cos(INS_PI * u));
    kin->att_rate_radps[1] =
        rising ? p->angle_rad * 0.5 * INS_PI / p->rise_s * sin(INS_PI * u) : 0.0;
}

static size_t pitch_up_breaks(const void *model, double *t_s, size_t max)
{
    const traj_stress_params *p = model;
    if (max == 0) {
        return 0;
    }
    t_s[0] = p->rise_s;
    return 1;
}

/* Vertical loop at constant speed V and pitch rate Ω: θ = Ωt,
 * v_n = V·[cos θ, 0, −sin θ], a_n = V·Ω·[−sin θ, 0, −cos θ]. */
static void loop_eval(const void *model, double t_s, gen_kin *kin)
{
    const traj_stress_params *p = model;
    const double th = p->rate_radps * t_s, v = p->speed_mps, w = p->rate_radps;
    for (int i = 0; i < 3; ++i) {
        kin->att_rad[i] = kin->att_rate_radps[i] = 0.0;
    }
    kin->v_n_mps[0] = v * cos(th);
    kin->v_n_mps[1] = 0.0;
    kin->v_n_mps[2] = -v * sin(th);
    kin->a_n_mps2[0] = -v * w * sin(th);
    kin->a_n_mps2[1] = 0.0;
    kin->a_n_mps2[2] = -v * w * cos(th);
    kin->att_rad[1] = th;
    kin->att_rate_radps[1] = w;
}

/* At rest, spinning about body x at rate Ω with the x axis pitched θ0 and
 * precessing about the vertical at ψ̇: φ = Ωt, θ = θ0, ψ = ψ̇·t (body rates
 * q, r oscillate at Ω: a coning motion). */
static void spin_eval(const void *model, double t_s, gen_kin *kin)
{
    const traj_stress_params *p = model;
    for (int i = 0; i < 3; ++i) {
        kin->v_n_mps[i] = kin->a_n_mps2[i] = 0.0;
    }
    kin->att_rad[0] = p->rate_radps * t_s;
    kin->att_rad[1] = p->angle_rad;
    kin->att_rad[2] = p->yaw_rate_radps * t_s;
    kin->att_rate_radps[0] = p->rate_radps;
    kin->att_rate_radps[1] = 0.0;
    kin->att_rate_radps[2] = p->yaw_rate_radps;
}

/* Level, heading north, shaken sideways: a_E = A·sin(2πft),
 * v_E = A/(2πf)·(1 − cos 2πft) (from rest). */
static void vibration_eval(const void *model, double t_s, gen_kin *kin)
{
    const traj_stress_params *p = model;
    const double w = 2.0 * INS_PI * p->freq_hz;
    for (int i = 0; i < 3; ++i) {
        kin->v_n_mps[i] = kin->a_n_mps2[i] = kin->att_rad[i] = kin->att_rate_radps[i] = 0.0;
    }
    kin->a_n_mps2[1] = p->amplitude_mps2 * sin(w * t_s);
    kin->v_n_mps[1] = p->amplitude_mps2 / w * (1.0 - cos(w * t_s));
}

/* Level and at rest. */
static void rest_eval(const void *model, double t_s, gen_kin *kin)
{
    (void)model;
    (void)t_s;
    for (int i = 0; i < 3; ++i) {
        kin->v_n_mps[i] = kin->a_n_mps2[i] = kin->att_rad[i] = kin->att_rate_radps[i] = 0.0;
    }
}

static size_t no_breaks(const void *model, double *t_s, size_t max)
{
    (void)model;
    (void)t_s;
    (void)max;
    return 0;
}

static const gen_model_type stress_models[] = {
    [TRAJ_STRESS_PITCH_UP] = {"pitch-up at rest (raised cosine, then held)", pitch_up_eval,
                              pitch_up_breaks},
    [TRAJ_STRESS_LOOP] = {"vertical loop (constant speed and pitch rate)", loop_eval, no_breaks},
    [TRAJ_STRESS_ROLL_SPIN] = {"roll spin at rest with precession (coning)", spin_eval, no_breaks},
    [TRAJ_STRESS_VIBRATION] = {"lateral sinusoidal vibration at rest", vibration_eval, no_breaks},
    [TRAJ_STRESS_REST] = {"level at rest", rest_eval, no_breaks},
};
#define N_STRESS_MODELS (sizeof stress_models / sizeof stress_models[0])

/* ---- checks and the public entry ---- */

/* Whole number of samples for duration·fs; returns INS_OK and n = steps + 1. */
static ins_status stress_samples(const traj_stress_params *p, size_t *n, ins_err *err)
{
    if ((unsigned)p->kind >= N_STRESS_MODELS) {
        ins_err_set(err, "traj_generate_stress: unknown kind %d", (int)p->kind);
        return INS_ERR_INPUT;
    }
    if (!(isfinite(p->fs_hz) && p->fs_hz > 0.0 && isfinite(p->duration_s) && p->duration_s > 0.0 &&
          isfinite(p->g_mps2) && p->g_mps2 >= 0.0)) {
        ins_err_set(err, "traj_generate_stress: fs_hz, duration_s must be finite and > 0, g_mps2 "
                         "finite and >= 0");
        return INS_ERR_INPUT;
    }
    double steps;
    if (!traj_gen_steps("traj_generate_stress", "duration_s", p->duration_s, p->fs_hz, 1.0,
                        STRESS_MAX_SAMPLES, &steps, err)) {
        return INS_ERR_INPUT;
    }
    *n = (size_t)steps + 1;
    return INS_OK;
}

/* The kind's own parameters. */
static ins_status stress_check_kind(const traj_stress_params *p, ins_err *err)
{
    int ok = 1;
    switch (p->kind) {
    case TRAJ_STRESS_PITCH_UP:
        ok = isfinite(p->angle_rad) && isfinite(p->rise_s) && p->rise_s > 0.0;
        break;
    case TRAJ_STRESS_LOOP:
        ok = isfinite(p->rate_radps) && isfinite(p->speed_mps);
        break;
    case TRAJ_STRESS_ROLL_SPIN:
        ok = isfinite(p->rate_radps) && isfinite(p->angle_rad) && isfinite(p->yaw_rate_radps) &&
             fabs(p->angle_rad) < 0.5 * INS_PI;
        break;
    case TRAJ_STRESS_VIBRATION:
        ok = isfinite(p->amplitude_mps2) && isfinite(p->freq_hz) && p->freq_hz > 0.0;
        break;
    case TRAJ_STRESS_REST:
        break;
    }
    if (!ok) {
        ins_err_set(err, "traj_generate_stress: bad parameters for %s",
                    stress_models[p->kind].name);
        return INS_ERR_INPUT;
    }
    return INS_OK;
}

/* Metadata notes: the model and its parameters. */
static void stress_notes(const traj_stress_params *p, traj *tr)
{
    snprintf(tr->generator, sizeof tr->generator, "strapsim traj_generate_stress (%s)",
             stress_models[p->kind].name);
    snprintf(tr->notes, sizeof tr->notes,
             "maneuver: %s\n"
             "fs_hz: %.10g\n"
             "duration_s: %.10g\n"
             "rate_dps: %.10g\n"
             "angle_deg: %.10g\n"
             "rise_s: %.10g\n"
             "speed_mps: %.10g\n"
             "yaw_rate_dps: %.10g\n"
             "amplitude_mps2: %.10g\n"
             "freq_hz: %.10g\n",
             stress_models[p->kind].name, p->fs_hz, p->duration_s, p->rate_radps / INS_RAD_PER_DEG,
             p->angle_rad / INS_RAD_PER_DEG, p->rise_s, p->speed_mps,
             p->yaw_rate_radps / INS_RAD_PER_DEG, p->amplitude_mps2, p->freq_hz);
}

ins_status traj_generate_stress(const traj_stress_params *p, traj **out, ins_err *err)
{
    size_t n = 0;
    ins_status st = stress_samples(p, &n, err);
    if (st == INS_OK) {
        st = stress_check_kind(p, err);
    }
    if (st != INS_OK) {
        return st;
    }
    traj *tr = traj_alloc(n);
    if (tr == NULL) {
        ins_err_set(err, "traj_generate_stress: out of memory for %zu samples", n);
        return INS_ERR_NOMEM;
    }
    const double p0[3] = {0.0, 0.0, 0.0};
    traj_gen_sample(&stress_models[p->kind], p, 0.0, p->fs_hz, p0, p->g_mps2, tr);
    stress_notes(p, tr);
    *out = tr;
    return INS_OK;
}
