/*
 * traj_gen_core.c - the generator's core: a maneuver model's continuous-time
 * kinematics → a sampled, kinematically consistent trajectory
 * (traj_gen_core.h; method in traj_gen.c's header comment).
 */
#include "traj_gen_core.h"

#include <math.h>

#include "ins_strapdown.h"

/* 5-point Gauss–Legendre nodes and weights on [−1, 1] (Abramowitz & Stegun
 * table 25.4). */
static const double gl5_x[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                                0.9061798459386640};
static const double gl5_w[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                                0.4786286704993665, 0.2369268850561891};

/* ∫ v_n dt over [a, b] (one smooth piece) into dp[3] (m). */
static void integrate_velocity(const gen_model_type *type, const void *model, double a, double b,
                               double dp_m[3])
{
    const double half = 0.5 * (b - a), mid = 0.5 * (a + b);
    dp_m[0] = dp_m[1] = dp_m[2] = 0.0;
    for (int q = 0; q < 5; q++) {
        gen_kin kin;
        type->eval(model, mid + half * gl5_x[q], &kin);
        for (int i = 0; i < 3; i++) {
            dp_m[i] += half * gl5_w[q] * kin.v_n_mps[i];
        }
    }
}

/*
 * Sample model at t_k = t0 + k/fs, k = 0..n−1, into tr (n samples), starting
 * from position p0 and with gravity magnitude g (m/s²) along n's down axis.
 */
void traj_gen_sample(const gen_model_type *type, const void *model, double t0_s, double fs_hz,
                     const double p0_m[3], double g_mps2, traj *tr)
{
    double brk[GEN_MAX_BREAKS];
    size_t n_brk = type->breaks(model, brk, GEN_MAX_BREAKS);
    double p[3] = {p0_m[0], p0_m[1], p0_m[2]};
    double comp[3] = {0.0, 0.0, 0.0}; /* Kahan compensation of the position sum */
    for (size_t k = 0; k < tr->n; k++) {
        const double t = t0_s + (double)k / fs_hz;
        if (k > 0) {
            /* p(t_k) = p(t_{k−1}) + ∫ v dt, the interval split at breakpoints */
            const double t_prev = tr->t_s[k - 1];
            double a = t_prev;
            for (size_t b = 0; b <= n_brk; b++) {
                double end = t;
                if (b < n_brk) {
                    if (!(brk[b] > a && brk[b] < t)) {
                        continue;
                    }
                    end = brk[b];
                }
                double dp[3];
                integrate_velocity(type, model, a, end, dp);
                for (int i = 0; i < 3; i++) {
                    double y = dp[i] - comp[i];
                    double sum = p[i] + y;
                    comp[i] = (sum - p[i]) - y;
                    p[i] = sum;
                }
                a = end;
            }
        }
        gen_kin kin;
        type->eval(model, t, &kin);
        double c[3][3];
        ins_dcm_from_euler(kin.att_rad, c);
        const double sphi = sin(kin.att_rad[0]), cphi = cos(kin.att_rad[0]);
        const double sth = sin(kin.att_rad[1]), cth = cos(kin.att_rad[1]);
        const double *rate = kin.att_rate_radps;
        const double g_n[3] = {0.0, 0.0, g_mps2};
        tr->t_s[k] = t;
        double *gyro = &tr->gyro_radps[3 * k];
        gyro[0] = rate[0] - rate[2] * sth;
        gyro[1] = rate[1] * cphi + rate[2] * cth * sphi;
        gyro[2] = -rate[1] * sphi + rate[2] * cth * cphi;
        for (int i = 0; i < 3; i++) {
            tr->p_n_m[3 * k + i] = p[i];
            tr->v_n_mps[3 * k + i] = kin.v_n_mps[i];
            tr->att_rad[3 * k + i] = kin.att_rad[i];
            double acc = 0.0, grav = 0.0;
            for (int j = 0; j < 3; j++) { /* C_n^b = (C_b^n)ᵀ */
                acc += c[j][i] * kin.a_n_mps2[j];
                grav += c[j][i] * g_n[j];
            }
            tr->acc_mps2[3 * k + i] = acc;
            tr->grav_mps2[3 * k + i] = grav;
        }
    }
    tr->dt_s = (tr->t_s[tr->n - 1] - tr->t_s[0]) / (double)(tr->n - 1);
    tr->gravity_mps2 = g_mps2;
}

int traj_gen_steps(const char *who, const char *key, double duration_s, double fs_hz,
                   double lo_steps, double hi_steps, double *steps, ins_err *err)
{
    const double product = duration_s * fs_hz, whole = round(product);
    if (!(whole >= lo_steps && whole < hi_steps) || fabs(product - whole) > 1e-9 * whole) {
        ins_err_set(err,
                    "%s: %s·fs_hz = %.17g (expected a whole number of samples from %.0f to %.0f)",
                    who, key, product, lo_steps, hi_steps);
        return 0;
    }
    *steps = whole;
    return 1;
}
