/* ins_odo.c - odometry sensors from the single-track vehicle model (see ins_odo.h). */
#include "ins_odo.h"
#include "ins_mem.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ins_rng.h"

void ins_odo_model_default(ins_odo_model *m)
{
    memset(m, 0, sizeof *m);
    m->cg_to_front_m = 1.2; /* traj_vehicle_mid_size */
    m->cg_to_rear_m = 1.5;
    m->steering_ratio = 16.0;
    m->mass_kg = 1500.0;
    m->wheel_radius_m = 0.31; /* 205/55 R16: 0.316 m unloaded, ~0.31 m rolling */
    m->cg_height_m = 0.55;
    m->slip_stiffness = 20.0; /* C_κ ≈ 20·F_z, passenger-car tyres (doc/odometry.md) */
    m->mu = 1.0;
    m->brake_front = 0.7;
    m->abs_cycle_hz = 8.0; /* passenger-car ABS: 4-10 control cycles per second */
    m->abs_amplitude = 0.5;
    m->speed = INS_ODO_SPEED_REAR;
    m->heading = INS_ODO_HEADING_GYRO;
}

void ins_odo_truth_free(ins_odo_truth *t)
{
    INS_FREE_EACH(t->vx_mps, t->vy_mps, t->yaw_rate_radps, t->ax_mps2, t->wheel_mps[0],
                  t->wheel_mps[1], t->delta_rad, t->steer_wheel_rad);
    memset(t, 0, sizeof *t);
}

static int truth_alloc(ins_odo_truth *t, size_t n)
{
    memset(t, 0, sizeof *t);
    double **arrays[] = {&t->vx_mps,    &t->vy_mps,         &t->yaw_rate_radps,
                         &t->ax_mps2,   &t->wheel_mps[0],   &t->wheel_mps[1],
                         &t->delta_rad, &t->steer_wheel_rad};
    int ok = 1;
    for (size_t i = 0; i < sizeof arrays / sizeof arrays[0]; ++i) {
        *arrays[i] = calloc(n, sizeof(double));
        ok &= *arrays[i] != NULL;
    }
    return ok;
}

/* Horizontal velocity in the heading frame and ψ̇ = (ω_y sin φ + ω_z cos φ)/cos θ at sample k. */
static void kinematics_at(const double *v_n, const double *att, const double *w, size_t k,
                          double *vx, double *vy, double *r)
{
    const double c = cos(att[3 * k + 2]), s = sin(att[3 * k + 2]);
    *vx = v_n[3 * k] * c + v_n[3 * k + 1] * s;
    *vy = -v_n[3 * k] * s + v_n[3 * k + 1] * c;
    const double phi = att[3 * k], theta = att[3 * k + 1];
    *r = (w[3 * k + 1] * sin(phi) + w[3 * k + 2] * cos(phi)) / cos(theta);
}

ins_status ins_odo_truth_make(const ins_odo_model *m, size_t n, double dt_s, const double *v_n_mps,
                              const double *att_rad, const double *gyro_radps, ins_odo_truth *out,
                              ins_err *err)
{
    ins_odo_truth t;
    if (!truth_alloc(&t, n)) {
        ins_odo_truth_free(&t);
        ins_err_set(err, "odometry of %zu samples: out of memory", n);
        return INS_ERR_NOMEM;
    }
    t.n = n;
    t.dt_s = dt_s;
    const double a = m->cg_to_front_m, wb = m->cg_to_front_m + m->cg_to_rear_m;
    for (size_t k = 0; k < n; ++k) {
        kinematics_at(v_n_mps, att_rad, gyro_radps, k, &t.vx_mps[k], &t.vy_mps[k],
                      &t.yaw_rate_radps[k]);
    }
    for (size_t k = 0; k < n; ++k) {
        const double vx = t.vx_mps[k], r = t.yaw_rate_radps[k];
        const size_t k0 = k > 0 ? k - 1 : 0, k1 = k + 1 < n ? k + 1 : n - 1;
        t.ax_mps2[k] = (t.vx_mps[k1] - t.vx_mps[k0]) / ((double)(k1 - k0) * dt_s);
        const double delta = fabs(vx) >= INS_ODO_V_MIN_MPS ? atan(wb * r / vx) : 0.0;
        t.delta_rad[k] = delta;
        t.steer_wheel_rad[k] = m->steering_ratio * delta;
        t.wheel_mps[INS_ODO_REAR][k] = vx;
        t.wheel_mps[INS_ODO_FRONT][k] = vx * cos(delta) + (t.vy_mps[k] + a * r) * sin(delta);
    }
    *out = t;
    return INS_OK;
}

double ins_odo_slip(double fx_n, double fz_n, double k, double mu)
{
    if (!(k > 0.0) || !(fz_n > 0.0) || !(mu > 0.0)) {
        return 0.0;
    }
    double rho = fx_n / (mu * fz_n);
    rho = rho > 1.0 ? 1.0 : (rho < -1.0 ? -1.0 : rho);
    const double mag = 3.0 * mu * (1.0 - cbrt(1.0 - fabs(rho))) / k;
    return rho < 0.0 ? -mag : mag;
}

/* The ABS cycle's theoretical slip at t (braking: negative), ins_odo_axle_slip. */
static double abs_slip(const ins_odo_model *m, double t_s)
{
    const double ft = m->abs_cycle_hz * t_s;
    const double saw = 2.0 * (ft - floor(ft)) - 1.0;
    return -3.0 * m->mu / m->slip_stiffness * (1.0 + m->abs_amplitude * saw);
}

void ins_odo_axle_slip(const ins_odo_model *m, double ax_mps2, double g_mps2, double t_s,
                       double kappa[INS_ODO_N_AXLES])
{
    const double wb = m->cg_to_front_m + m->cg_to_rear_m;
    const double fx = m->mass_kg * ax_mps2;
    const double share[INS_ODO_N_AXLES] = {1.0 - m->brake_front, m->brake_front};
    const double fz[INS_ODO_N_AXLES] = {
        m->mass_kg * (g_mps2 * m->cg_to_front_m + ax_mps2 * m->cg_height_m) / wb,
        m->mass_kg * (g_mps2 * m->cg_to_rear_m - ax_mps2 * m->cg_height_m) / wb};
    for (int ax = 0; ax < INS_ODO_N_AXLES; ++ax) {
        const double f = fx * share[ax];
        const int abs = m->abs_threshold > 0.0 && m->slip_stiffness > 0.0 && fz[ax] > 0.0 &&
                        f <= -m->abs_threshold * m->mu * fz[ax];
        const double sigma =
            abs ? abs_slip(m, t_s) : ins_odo_slip(f, fz[ax], m->slip_stiffness, m->mu);
        kappa[ax] = sigma / (1.0 - sigma);
    }
}

double ins_odo_rear_slip(const ins_odo_model *m, double ax_mps2, double g_mps2, double *dkappa_dax)
{
    const double wb = m->cg_to_front_m + m->cg_to_rear_m, share = 1.0 - m->brake_front;
    /* the loads and forces as ins_odo_axle_slip computes them, so that κ is the measurement's */
    const double fz = m->mass_kg * (g_mps2 * m->cg_to_front_m + ax_mps2 * m->cg_height_m) / wb;
    const double fx = m->mass_kg * ax_mps2 * share, load_mps2 = fz / m->mass_kg;
    const double sigma = ins_odo_slip(fx, fz, m->slip_stiffness, m->mu);
    if (dkappa_dax != NULL) {
        *dkappa_dax = 0.0;
        const double rho = m->mu > 0.0 && fz > 0.0 ? fx / (m->mu * fz) : 1.0;
        if (m->slip_stiffness > 0.0 && fabs(rho) < 1.0) {
            const double drho =
                share * g_mps2 * m->cg_to_front_m / (m->mu * wb * load_mps2 * load_mps2);
            const double dsigma = m->mu * pow(1.0 - fabs(rho), -2.0 / 3.0) / m->slip_stiffness;
            *dkappa_dax = dsigma * drho / ((1.0 - sigma) * (1.0 - sigma));
        }
    }
    return sigma / (1.0 - sigma);
}

void ins_odo_draw_make(const ins_odo_model *m, uint64_t seed, uint64_t iteration, ins_odo_draw *d)
{
    ins_rng rng;
    ins_rng_init(&rng, seed, iteration, INS_ODO_STREAM(INS_ODO_STREAM_CONSTANTS));
    double z[4];
    ins_rng_gauss_fill(&rng, z, 4);
    d->scale[INS_ODO_REAR] = m->radius_sigma * z[0];
    d->scale[INS_ODO_FRONT] = m->radius_sigma * z[1];
    d->steer_ratio_err = m->steer_ratio_sigma * z[2];
    d->steer_offset_rad = m->steer_offset_rad * z[3];
    d->tick_phase[INS_ODO_REAR] = d->tick_phase[INS_ODO_FRONT] = 0.0;
    if (m->ticks_per_rev > 0) { /* U[0, 1) as Φ(z) of a normal of the phase's own stream */
        ins_rng_init(&rng, seed, iteration, INS_ODO_STREAM(INS_ODO_STREAM_TICK_PHASE));
        double zp[2];
        ins_rng_gauss_fill(&rng, zp, 2);
        for (int ax = 0; ax < INS_ODO_N_AXLES; ++ax) {
            const double u = 0.5 * erfc(-zp[ax] / sqrt(2.0));
            d->tick_phase[ax] = u < 1.0 ? u : 0.0;
        }
    }
}

/* One axle: the measured interval speeds into out[0..n) (out[0] = 0). */
static void measure_axle(const ins_odo_model *m, const ins_odo_truth *t, double g_mps2,
                         const ins_odo_draw *d, int axle, ins_rng *noise, double *out)
{
    const size_t n = t->n;
    const double tick_m = m->ticks_per_rev > 0
                              ? 2.0 * 3.14159265358979323846 * m->wheel_radius_m / m->ticks_per_rev
                              : 0.0;
    double dist_m = d->tick_phase[axle] * tick_m, prev_v = 0.0; /* from the tone wheel's phase */
    double counted_m = 0.0; /* distance of the ticks counted so far */
    out[0] = 0.0;
    for (size_t k = 0; k < n; ++k) {
        double kappa[INS_ODO_N_AXLES] = {0.0, 0.0};
        if (m->slip_stiffness > 0.0) {
            ins_odo_axle_slip(m, t->ax_mps2[k], g_mps2, ((double)k + 0.5) * t->dt_s, kappa);
        }
        const double v = t->wheel_mps[axle][k] * (1.0 + kappa[axle]) * (1.0 + d->scale[axle]);
        if (k > 0) {
            double step_m = 0.5 * (prev_v + v) * t->dt_s;
            if (m->speed_noise_mps > 0.0) {
                step_m += m->speed_noise_mps * ins_rng_gauss(noise) * t->dt_s;
            }
            dist_m += step_m;
            if (tick_m > 0.0) {
                const double now_m = floor(dist_m / tick_m) * tick_m;
                out[k] = (now_m - counted_m) / t->dt_s;
                counted_m = now_m;
            } else {
                out[k] = step_m / t->dt_s;
            }
        }
        prev_v = v;
    }
}

void ins_odo_measure(const ins_odo_model *m, const ins_odo_truth *t, double g_mps2, uint64_t seed,
                     uint64_t iteration, ins_odo_meas *out)
{
    ins_odo_draw d;
    ins_odo_draw_make(m, seed, iteration, &d);
    static const int stream[INS_ODO_N_AXLES] = {INS_ODO_STREAM_NOISE_REAR,
                                                INS_ODO_STREAM_NOISE_FRONT};
    for (int axle = 0; axle < INS_ODO_N_AXLES; ++axle) {
        ins_rng noise;
        ins_rng_init(&noise, seed, iteration, INS_ODO_STREAM(stream[axle]));
        measure_axle(m, t, g_mps2, &d, axle, &noise, out->interval_mps[axle]);
    }
    const double lsb = m->steer_resolution_rad;
    for (size_t k = 0; k < t->n; ++k) {
        double sw = t->steer_wheel_rad[k] * (1.0 + d.steer_ratio_err) + d.steer_offset_rad;
        if (lsb > 0.0) {
            sw = lsb * nearbyint(sw / lsb);
        }
        out->steer_wheel_rad[k] = sw;
    }
}
