/* ins_dr.c - 2-D dead reckoning (see ins_dr.h). */
#include "ins_dr.h"

#include <math.h>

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
