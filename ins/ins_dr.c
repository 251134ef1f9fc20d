/* ins_dr.c - 2-D dead reckoning (see ins_dr.h). */
#include "ins_dr.h"

#include <math.h>
#include <stdlib.h>

/* Yaw rate and speed over interval k−1 → k. */
static void interval_rates(const ins_odo_model *m, const double *gyro_radps,
                           const ins_odo_meas *meas, size_t k, double *w_radps, double *u_mps)
{
    const double delta =
        0.5 * (meas->steer_wheel_rad[k - 1] + meas->steer_wheel_rad[k]) / m->steering_ratio;
    const double u_rear = meas->interval_mps[INS_ODO_REAR][k];
    *u_mps = m->speed == INS_ODO_SPEED_MEAN
                 ? 0.5 * (u_rear + meas->interval_mps[INS_ODO_FRONT][k] * cos(delta))
                 : u_rear;
    if (m->heading == INS_ODO_HEADING_STEERING) {
        *w_radps = *u_mps * tan(delta) / (m->cg_to_front_m + m->cg_to_rear_m);
    } else {
        *w_radps = 0.5 * (gyro_radps[3 * (k - 1) + 2] + gyro_radps[3 * k + 2]);
    }
}

void ins_dr_run(const ins_odo_model *m, size_t n, double dt_s, const double *gyro_radps,
                const ins_odo_meas *meas, const double p0_n_m[2], double yaw0_rad, double *pos_ne_m,
                double *yaw_rad)
{
    double pn = p0_n_m[0], pe = p0_n_m[1], psi = yaw0_rad;
    pos_ne_m[0] = pn;
    pos_ne_m[1] = pe;
    if (yaw_rad != NULL) {
        yaw_rad[0] = psi;
    }
    for (size_t k = 1; k < n; ++k) {
        double w = 0.0, u = 0.0;
        interval_rates(m, gyro_radps, meas, k, &w, &u);
        const double psi_new = psi + w * dt_s;
        const double mid = 0.5 * (psi + psi_new);
        const double c = cos(mid), s = sin(mid), vy = m->cg_to_rear_m * w;
        pn += (u * c - vy * s) * dt_s;
        pe += (u * s + vy * c) * dt_s;
        psi = psi_new;
        pos_ne_m[2 * k] = pn;
        pos_ne_m[2 * k + 1] = pe;
        if (yaw_rad != NULL) {
            yaw_rad[k] = psi;
        }
    }
}

void ins_dr_nominal_model(const ins_odo_model *m, ins_odo_model *out)
{
    *out = *m;
    out->radius_sigma = 0.0;
    out->ticks_per_rev = 0;
    out->speed_noise_mps = 0.0;
    out->steer_offset_rad = 0.0;
    out->steer_resolution_rad = 0.0;
    out->steer_ratio_sigma = 0.0;
}

/* The Jacobians of step k−1 → k (a[81], b0[54], b1[54], zeroed by the caller except a). */
static void dr_step(const ins_odo_model *m, double dt, const double *gyro, const ins_odo_meas *meas,
                    size_t k, double psi_prev, ins_dr_inputs in, double *a, double *b0, double *b1)
{
    double w = 0.0, u = 0.0;
    interval_rates(m, gyro, meas, k, &w, &u);
    const double wb = m->cg_to_front_m + m->cg_to_rear_m, b = m->cg_to_rear_m;
    const double mid = psi_prev + 0.5 * w * dt;
    const double c = cos(mid), s = sin(mid), vy = b * w;
    for (int i = 0; i < 9; ++i) {
        a[10 * i] = 1.0;
    }
    a[8] = -dt * (u * s + vy * c);
    a[9 + 8] = dt * (u * c - vy * s);
    const double g[9] = {dt * (-s * b - (u * s + vy * c) * 0.5 * dt),
                         dt * (c * b + (u * c - vy * s) * 0.5 * dt),
                         0,
                         0,
                         0,
                         0,
                         0,
                         0,
                         dt};
    const int steering = m->heading == INS_ODO_HEADING_STEERING;
    const double delta =
        0.5 * (meas->steer_wheel_rad[k - 1] + meas->steer_wheel_rad[k]) / m->steering_ratio;
    for (int i = 0; i < 9; ++i) {
        if (in == INS_DR_IN_IMU && !steering) {
            b0[6 * i + INS_LIN_GYRO_Z] = 0.5 * g[i];
            b1[6 * i + INS_LIN_GYRO_Z] = 0.5 * g[i];
        } else if (in == INS_DR_IN_ODO) {
            const double kappa =
                steering ? u / (wb * cos(delta) * cos(delta)) * 0.5 / m->steering_ratio : 0.0;
            b1[6 * i + INS_DR_LIN_SPEED] = steering ? g[i] * tan(delta) / wb : 0.0;
            b0[6 * i + INS_DR_LIN_STEER] = kappa * g[i];
            b1[6 * i + INS_DR_LIN_STEER] = kappa * g[i];
        }
    }
    if (in == INS_DR_IN_ODO) {
        b1[INS_DR_LIN_SPEED] += dt * c;
        b1[6 + INS_DR_LIN_SPEED] += dt * s;
        if (m->speed == INS_ODO_SPEED_MEAN) { /* u = (u_r + u_f cos δ)/2 reads δ too */
            const double du_dsw =
                -0.25 * meas->interval_mps[INS_ODO_FRONT][k] * sin(delta) / m->steering_ratio;
            for (int i = 0; i < 9; ++i) { /* δu's response (the column of INS_DR_LIN_SPEED) */
                b0[6 * i + INS_DR_LIN_STEER] += du_dsw * b1[6 * i + INS_DR_LIN_SPEED];
                b1[6 * i + INS_DR_LIN_STEER] += du_dsw * b1[6 * i + INS_DR_LIN_SPEED];
            }
        }
    }
}

ins_linear *ins_dr_linear_new(const ins_odo_model *m, size_t n, double dt_s,
                              const double *gyro_radps, const ins_odo_meas *meas, double yaw0_rad,
                              ins_dr_inputs in, ins_err *err)
{
    if (n < 2) {
        ins_err_set(err, "dead reckoning needs at least 2 samples (got %zu)", n);
        return NULL;
    }
    double *a = calloc((n - 1) * 81, sizeof(double));
    double *b0 = calloc((n - 1) * 54, sizeof(double));
    double *b1 = calloc((n - 1) * 54, sizeof(double));
    ins_linear *lin = NULL;
    if (a == NULL || b0 == NULL || b1 == NULL) {
        ins_err_set(err, "dead-reckoning model of %zu samples: out of memory", n);
    } else {
        double psi = yaw0_rad;
        for (size_t k = 1; k < n; ++k) {
            dr_step(m, dt_s, gyro_radps, meas, k, psi, in, a + 81 * (k - 1), b0 + 54 * (k - 1),
                    b1 + 54 * (k - 1));
            double w = 0.0, u = 0.0;
            interval_rates(m, gyro_radps, meas, k, &w, &u);
            psi += w * dt_s;
        }
        lin = ins_linear_new_steps(n, a, b0, b1, err);
    }
    free(a);
    free(b0);
    free(b1);
    return lin;
}
