/*
 * test_analytic.h - analytic trajectories and their exact IMU samples, shared
 * by the mechanism tests (test_strapdown.c, test_quat.c). Include after
 * <cmocka.h>; needs ins_strapdown.h and a G (m/s², the gravity used).
 */
#ifndef STRAPSIM_TEST_ANALYTIC_H
#define STRAPSIM_TEST_ANALYTIC_H

#include <math.h>
#include <stdlib.h>

#include "ins_strapdown.h"

/* One analytic trajectory: attitude, Euler rates, position, velocity and
 * acceleration in n at time t. */
typedef void (*analytic_fn)(double t, double att[3], double er[3], double p[3], double v[3],
                            double a[3]);

/* Body rates from Euler rates, the inverse relation (Groves 2013 eq 2.56 in
 * ZYX form): p = φ̇ − ψ̇ sinθ, q = θ̇ cosφ + ψ̇ cosθ sinφ, r = −θ̇ sinφ + ψ̇ cosθ cosφ. */
static inline void body_rates(const double att[3], const double er[3], double w[3])
{
    const double sf = sin(att[0]), cf = cos(att[0]), st = sin(att[1]), ct = cos(att[1]);
    w[0] = er[0] - er[2] * st;
    w[1] = er[1] * cf + er[2] * ct * sf;
    w[2] = -er[1] * sf + er[2] * ct * cf;
}

/* The smooth manoeuvre: roll 0.3 sin(1.1t), pitch 0.2 sin(0.7t + 0.3), yaw
 * 0.5t + 0.1 sin(2t); p = [20t + 2 sin(0.5t), 3 sin(0.8t) + 0.5 t², −0.2 sin(1.3t)]. */
static inline void manoeuvre(double t, double att[3], double er[3], double p[3], double v[3],
                             double a[3])
{
    att[0] = 0.3 * sin(1.1 * t);
    att[1] = 0.2 * sin(0.7 * t + 0.3);
    att[2] = 0.5 * t + 0.1 * sin(2 * t);
    er[0] = 0.33 * cos(1.1 * t);
    er[1] = 0.14 * cos(0.7 * t + 0.3);
    er[2] = 0.5 + 0.2 * cos(2 * t);
    p[0] = 20 * t + 2 * sin(0.5 * t);
    p[1] = 3 * sin(0.8 * t) + 0.5 * t * t;
    p[2] = -0.2 * sin(1.3 * t);
    v[0] = 20 + cos(0.5 * t);
    v[1] = 2.4 * cos(0.8 * t) + t;
    v[2] = -0.26 * cos(1.3 * t);
    a[0] = -0.5 * sin(0.5 * t);
    a[1] = -1.92 * sin(0.8 * t) + 1;
    a[2] = 0.338 * sin(1.3 * t);
}

/* IMU samples of f at dt over [0, T] into new arrays; f_b = C_n^b·(a − g_n),
 * g_n = [0, 0, G]. Returns the sample count. */
static inline size_t make_analytic_imu(analytic_fn f, double dt, double t_end, double **gyro,
                                       double **fsp)
{
    const size_t n = (size_t)llround(t_end / dt) + 1;
    *gyro = malloc(3 * n * sizeof(double));
    *fsp = malloc(3 * n * sizeof(double));
    assert_non_null(*gyro);
    assert_non_null(*fsp);
    for (size_t k = 0; k < n; ++k) {
        double att[3], er[3], p[3], v[3], a[3], c[3][3];
        f((double)k * dt, att, er, p, v, a);
        body_rates(att, er, *gyro + 3 * k);
        ins_dcm_from_euler(att, c);
        a[2] -= G;
        for (int i = 0; i < 3; ++i) {
            (*fsp)[3 * k + i] = c[0][i] * a[0] + c[1][i] * a[1] + c[2][i] * a[2];
        }
    }
    return n;
}

#endif
