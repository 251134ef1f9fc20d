/*
 * test_odo.c - odometry sensors (ins/ins_odo.h), dead reckoning (ins/ins_dr.h), its exact
 * linear prediction (montecarlo/analysis/mc_predict_odo.h) and the aided mode rows of the
 * one driver (montecarlo/engine/mc_mode.h). Each expected value says where it comes from.
 *
 * Trajectories: the seed's in-lane stop made by the generator (traj_generate_stop: 130 km/h to
 * standstill at 10 s, straight north, 200 Hz), and a constant-speed circle built here in closed
 * form with the kinematic single-track's side slip (v_y = b·r at the centre of gravity).
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "ins_dr.h"
#include "ins_initial.h"
#include "ins_odo.h"
#include "ins_rng.h"
#include "ins_units.h"
#include "mc_mode.h"
#include "mc_predict.h"
#include "mc_run.h"
#include "mc_scene.h"
#include "traj.h"

#include "test_main.h"
#include "test_mc_fixture.h"

#define CIRCLE_V_MPS 20.0
#define CIRCLE_R_RADPS 0.2
#define CIRCLE_T_S 10.0

/*
 * A circle at constant v_x and yaw rate r from heading 0 at the origin: ψ = r·t, the centre of
 * gravity's velocity R(ψ)·(v_x, b·r), so (integrating in closed form)
 *   N = (v_x sin ψ − b r (1 − cos ψ))/r,  E = (v_x (1 − cos ψ) + b r sin ψ)/r.
 */
static traj *circle(double b_m)
{
    const size_t n = (size_t)llround(CIRCLE_T_S * FS_HZ) + 1;
    traj *tr = traj_alloc(n);
    assert_non_null(tr);
    tr->dt_s = 1.0 / FS_HZ;
    const double v = CIRCLE_V_MPS, r = CIRCLE_R_RADPS, vy = b_m * r;
    for (size_t k = 0; k < n; ++k) {
        const double t = (double)k / FS_HZ, psi = r * t, c = cos(psi), s = sin(psi);
        tr->t_s[k] = t;
        tr->p_n_m[3 * k] = (v * s - vy * (1.0 - c)) / r;
        tr->p_n_m[3 * k + 1] = (v * (1.0 - c) + vy * s) / r;
        tr->v_n_mps[3 * k] = v * c - vy * s;
        tr->v_n_mps[3 * k + 1] = v * s + vy * c;
        tr->att_rad[3 * k + 2] = psi;
        tr->gyro_radps[3 * k + 2] = r;
        tr->grav_mps2[3 * k + 2] = G;
    }
    return tr;
}

/* Measurements of one iteration (arrays owned by the struct's buffer). */
typedef struct meas_buf {
    double *buf;
    ins_odo_meas m;
} meas_buf;

static void meas_alloc(meas_buf *mb, size_t n)
{
    mb->buf = calloc(3 * n, sizeof(double));
    assert_non_null(mb->buf);
    mb->m.interval_mps[INS_ODO_REAR] = mb->buf;
    mb->m.interval_mps[INS_ODO_FRONT] = mb->buf + n;
    mb->m.steer_wheel_rad = mb->buf + 2 * n;
}

/* The odometry model with every error and the slip off. */
static ins_odo_model ideal_model(void)
{
    ins_odo_model m;
    ins_odo_model_default(&m);
    m.slip_stiffness = 0.0;
    return m;
}

/* Truth and measurements of tr under m, iteration k. */
static void measure(const ins_odo_model *m, const traj *tr, uint64_t k, ins_odo_truth *t,
                    meas_buf *mb)
{
    ins_err e;
    assert_int_equal(
        ins_odo_truth_make(m, tr->n, tr->dt_s, tr->v_n_mps, tr->att_rad, tr->gyro_radps, t, &e),
        INS_OK);
    meas_alloc(mb, tr->n);
    ins_odo_measure(m, t, G, 1, k, &mb->m);
}

/* Dead reckoning of tr with its true gyro from the true start into ne[2n]. */
static void dead_reckon(const ins_odo_model *m, const traj *tr, const ins_odo_meas *meas,
                        double *ne)
{
    ins_dr_run(m, tr->n, tr->dt_s, tr->gyro_radps, meas, tr->p_n_m, tr->att_rad[2], ne, NULL);
}

/*
 * Zero noise, no slip, on the stop: DR = truth within the trapezoid rule's error. The DR
 * distance is the trapezoid sum of the sampled v_x; its error over [0, T] is at most
 * T·dt²/12·max|v''| (the trapezoid rule's remainder), v'' the jerk, taken from the samples'
 * second differences (times 2 for the sampling of the maximum). Heading is exact (ω_z = 0).
 */
static void test_zero_noise_stop(void **state)
{
    (void)state;
    traj *tr = in_lane_stop();
    ins_odo_model m = ideal_model();
    ins_odo_truth t;
    meas_buf mb;
    measure(&m, tr, 0, &t, &mb);
    double jerk = 0.0;
    for (size_t k = 1; k + 1 < tr->n; ++k) {
        const double d2 = (t.vx_mps[k + 1] - 2 * t.vx_mps[k] + t.vx_mps[k - 1]) * FS_HZ * FS_HZ;
        jerk = fmax(jerk, fabs(d2));
    }
    const double bound = 2.0 * tr->t_s[tr->n - 1] * tr->dt_s * tr->dt_s / 12.0 * jerk + 1e-9;
    double *ne = malloc(2 * tr->n * sizeof(double));
    assert_non_null(ne);
    dead_reckon(&m, tr, &mb.m, ne);
    double worst = 0.0;
    for (size_t k = 0; k < tr->n; ++k) {
        worst =
            fmax(worst, hypot(ne[2 * k] - tr->p_n_m[3 * k], ne[2 * k + 1] - tr->p_n_m[3 * k + 1]));
    }
    fprintf(stderr, "# stop: worst %.3g m, bound %.3g m\n", worst, bound);
    assert_true(worst <= bound);
    free(ne);
    free(mb.buf);
    ins_odo_truth_free(&t);
    traj_free(tr);
}

/*
 * Zero noise on the circle, heading from the yaw gyro and from the steering angle: DR = truth
 * within the midpoint rule's chord error, per step |v|·dt·(r·dt)²/24 (the chord of a turn by
 * r·dt is 2 sin(r dt/2)/r·|v|), summed over the steps, plus rounding (1e-9 m).
 */
static void test_zero_noise_circle(void **state)
{
    (void)state;
    ins_odo_model m = ideal_model();
    traj *tr = circle(m.cg_to_rear_m);
    const double rdt = CIRCLE_R_RADPS * tr->dt_s;
    const double speed = hypot(CIRCLE_V_MPS, m.cg_to_rear_m * CIRCLE_R_RADPS);
    const double bound = (double)(tr->n - 1) * speed * tr->dt_s * rdt * rdt / 24.0 * 1.01 + 1e-9;
    for (int heading = 0; heading < 2; ++heading) {
        m.heading = heading ? INS_ODO_HEADING_STEERING : INS_ODO_HEADING_GYRO;
        ins_odo_truth t;
        meas_buf mb;
        measure(&m, tr, 0, &t, &mb);
        double *ne = malloc(2 * tr->n * sizeof(double));
        assert_non_null(ne);
        dead_reckon(&m, tr, &mb.m, ne);
        const size_t k = tr->n - 1;
        const double err =
            hypot(ne[2 * k] - tr->p_n_m[3 * k], ne[2 * k + 1] - tr->p_n_m[3 * k + 1]);
        fprintf(stderr, "# circle heading %d: error %.3g m, bound %.3g m\n", heading, err, bound);
        if (!(err <= bound)) {
            fail_msg("heading %d: error %.3g m above the bound %.3g m", heading, err, bound);
        }
        free(ne);
        free(mb.buf);
        ins_odo_truth_free(&t);
    }
    traj_free(tr);
}

/*
 * Radius error s alone: the measured speeds are (1 + s)·v exactly, so on the straight stop the
 * along error minus the error-free one is s·d(t), d(t) the DR's error-free distance. Tolerance
 * 1e-9 relative (rounding of sums of 2000 terms).
 */
static void test_radius_scale(void **state)
{
    (void)state;
    traj *tr = in_lane_stop();
    ins_odo_model m = ideal_model();
    m.radius_sigma = 0.01;
    ins_odo_draw d;
    ins_odo_draw_make(&m, 1, 4, &d);
    const double s = d.scale[INS_ODO_REAR];
    assert_true(fabs(s) > 1e-4); /* a draw that moves the result */
    ins_odo_truth t;
    meas_buf mb, mb0;
    measure(&m, tr, 4, &t, &mb);
    ins_odo_model m0 = ideal_model();
    meas_alloc(&mb0, tr->n);
    ins_odo_measure(&m0, &t, G, 1, 4, &mb0.m);
    double *ne = malloc(2 * tr->n * sizeof(double)), *ne0 = malloc(2 * tr->n * sizeof(double));
    assert_non_null(ne);
    assert_non_null(ne0);
    dead_reckon(&m, tr, &mb.m, ne);
    dead_reckon(&m0, tr, &mb0.m, ne0);
    for (size_t k = 0; k < tr->n; k += 97) {
        const double dist = ne0[2 * k] - tr->p_n_m[0]; /* heading north: distance = ΔN */
        const double along = ne[2 * k] - ne0[2 * k];
        assert_true(fabs(along - s * dist) <= 1e-9 * fabs(dist) + 1e-12);
    }
    free(ne);
    free(ne0);
    free(mb.buf);
    free(mb0.buf);
    ins_odo_truth_free(&t);
    traj_free(tr);
}

/* The brush model's forward curve F_x(σ) = μF_z(1 − (1 − θ|σ|)³)·sign σ, θ = C_κ/(3μF_z)
 * (Pacejka 2012 §3.2), written here independently of ins_odo_slip's inverse. */
static double brush_force(double sigma, double fz, double k, double mu)
{
    const double theta = k * fz / (3.0 * mu * fz);
    const double x = 1.0 - theta * fabs(sigma);
    const double f = mu * fz * (1.0 - x * x * x);
    return sigma < 0 ? -f : f;
}

/*
 * Slip: during the stop's braking the rear wheel's measured interval speed over the true
 * interval speed is 1 + κ, κ = σ/(1 − σ); the brush model's forward curve at that σ must give
 * back the axle's braking force m·a_x·(1 − brake_front) on the axle load m(g·a + a_x·h)/L
 * (relative 1e-6: a_x from central differences is the one the model used, and the interval is
 * where the deceleration is constant, so the trapezoid ratio is exactly 1 + κ). Also the
 * linear range: for a light braking force (|ρ| = |F_x|/(μF_z) = 0.032) the slip is F_x/C_κ
 * within |ρ|/2 relative (the inverse's series is σ = F_x/C_κ·(1 + |ρ|/3 + O(ρ²))).
 */
static void test_slip_curve(void **state)
{
    (void)state;
    traj *tr = in_lane_stop();
    ins_odo_model m;
    ins_odo_model_default(&m);
    ins_odo_truth t;
    meas_buf mb;
    measure(&m, tr, 0, &t, &mb);
    const double wb = m.cg_to_front_m + m.cg_to_rear_m;
    size_t checked = 0;
    for (size_t k = 2; k + 2 < tr->n; ++k) {
        const double ax = t.ax_mps2[k];
        const int steady = fabs(t.ax_mps2[k - 1] - ax) < 1e-9 && fabs(t.ax_mps2[k + 1] - ax) < 1e-9;
        if (!steady || ax > -1.0 || t.vx_mps[k] < 1.0) {
            continue;
        }
        const double v_int = 0.5 * (t.vx_mps[k - 1] + t.vx_mps[k]);
        const double kappa = mb.m.interval_mps[INS_ODO_REAR][k] / v_int - 1.0;
        const double sigma = kappa / (1.0 + kappa);
        const double fz = m.mass_kg * (G * m.cg_to_front_m + ax * m.cg_height_m) / wb;
        const double fx = m.mass_kg * ax * (1.0 - m.brake_front);
        const double back = brush_force(sigma, fz, m.slip_stiffness, m.mu);
        assert_true(kappa < 0.0);
        assert_true(fabs(back - fx) <= 1e-6 * fabs(fx));
        checked++;
    }
    assert_true(checked > 100); /* the stop's plateau */
    const double fz = 7000.0, fx = -0.5 * 1500.0 * 0.3;
    const double lin = fx / (m.slip_stiffness * fz);
    const double rho = fabs(fx) / (m.mu * fz);
    const double got = ins_odo_slip(fx, fz, m.slip_stiffness, m.mu);
    assert_true(fabs(got - lin) <= 0.5 * rho * fabs(lin));
    assert_true(fabs(got - lin) >= 0.2 * rho * fabs(lin)); /* and the curve does bend */
    free(mb.buf);
    ins_odo_truth_free(&t);
    traj_free(tr);
}

/*
 * The rear axle's slip the EKF predicts (ins_odo_rear_slip): the value is the measurement's own
 * (ins_odo_axle_slip's rear κ without ABS) to the bit, and the derivative dκ/da_x the central
 * difference of that κ (step 1e-5 m/s²: truncation ~h²·κ‴ ~ 1e-12, rounding ~1e-16·κ/h ~
 * 1e-13, against κ' ~ 1e-3 .. 1e-2 s²/m: 1e-6 relative) from a_x = −8 to 3 m/s² for the
 * shipped tyre and from −3 to 3 m/s² for a wet one, where the rear's utilisation |ρ| =
 * |F_x|/(μF_z) stays below 0.97 (0.88 and 0.74 at the lower ends; computed here from the axle
 * loads); where ρ is clipped (a_x = −9.5: |ρ| > 1) the derivative is 0, and a tyre without slip
 * (k = 0) has none.
 */
/* ins_odo_rear_slip of tyre m at gravity g against the measurement's κ and its central
 * difference at a_x = ax0, ax0 + 0.25, ... (count values), each with |ρ| < 0.97. */
static void check_rear_slip(const ins_odo_model *m, double g, double ax0, int count)
{
    const double wb = m->cg_to_front_m + m->cg_to_rear_m, h = 1e-5;
    for (int i = 0; i < count; ++i) {
        const double ax = ax0 + 0.25 * i;
        double kappa[INS_ODO_N_AXLES], lo[INS_ODO_N_AXLES], hi[INS_ODO_N_AXLES], d = NAN;
        ins_odo_axle_slip(m, ax, g, 0.0, kappa);
        assert_true(ins_odo_rear_slip(m, ax, g, &d) == kappa[INS_ODO_REAR]);
        const double fz = m->mass_kg * (g * m->cg_to_front_m + ax * m->cg_height_m) / wb;
        const double rho = m->mass_kg * ax * (1.0 - m->brake_front) / (m->mu * fz);
        assert_true(fabs(rho) < 0.97);
        ins_odo_axle_slip(m, ax - h, g, 0.0, lo);
        ins_odo_axle_slip(m, ax + h, g, 0.0, hi);
        const double fd = (hi[INS_ODO_REAR] - lo[INS_ODO_REAR]) / (2.0 * h);
        assert_true(fabs(d - fd) <= 1e-6 * fabs(fd));
        assert_true(fabs(fd) > 1e-4);
    }
}

static void test_rear_slip(void **state)
{
    (void)state;
    ins_odo_model m;
    ins_odo_model_default(&m);
    check_rear_slip(&m, G, -8.0, 45); /* to 3 m/s² */
    /* a tyre of less grip and stiffness, an even brake balance, another gravity: each of μ,
       k, the brake share and g enters the derivative apart (|ρ| 0.74 at −3 m/s²) */
    ins_odo_model wet = m;
    wet.mu = 0.6;
    wet.slip_stiffness = 15.0;
    wet.brake_front = 0.5;
    check_rear_slip(&wet, 9.0, -3.0, 25);
    double d = NAN;
    const double clipped = ins_odo_rear_slip(&m, -9.5, G, &d);
    assert_true(clipped < -0.1 && d == 0.0);
    m.slip_stiffness = 0.0;
    assert_true(ins_odo_rear_slip(&m, -5.0, G, &d) == 0.0 && d == 0.0);
}

/*
 * ABS: on a slippery road (μ = 0.3) the stop's deceleration (3.6 m/s²) asks more than the
 * tyres give (utilisation |F_x|/(μF_z) of the rear axle about 1.0, of the front 1.4), so with
 * abs_threshold 0.9 both axles cycle. The rear wheel's measured interval speed must be the
 * trapezoid of v_x·(1 + κ) with κ = σ/(1 − σ), σ = −(3μ/k)·(1 + A·(2·frac(f·t) − 1)) (the
 * documented sawtooth about the brush model's peak slip, written here from doc/odometry.md)
 * at both ends, read at mid-interval phase (t + dt/2), to 1e-12 relative; the wheel's practical
 * slip lies between κ(−2.34 %) and κ(−6.66 %) (A = 0.5, the peak slip 3μ/k = 4.5 %), to 1e-9.
 */
static void test_abs_cycle(void **state)
{
    (void)state;
    traj *tr = in_lane_stop();
    ins_odo_model m;
    ins_odo_model_default(&m);
    m.mu = 0.3;
    m.abs_threshold = 0.9;
    ins_odo_truth t;
    meas_buf mb;
    measure(&m, tr, 0, &t, &mb);
    const double wb = m.cg_to_front_m + m.cg_to_rear_m;
    size_t checked = 0, n_slip = 0;
    double lo = 0.0, hi = -1.0, slip_sum = 0.0;
    for (size_t k = 1; k < tr->n; ++k) {
        double v[2];
        int abs_on = 1;
        for (size_t j = 0; j < 2; ++j) {
            const size_t i = k - 1 + j;
            const double ax = t.ax_mps2[i];
            const double fz = m.mass_kg * (G * m.cg_to_front_m + ax * m.cg_height_m) / wb;
            const double fx = m.mass_kg * ax * (1.0 - m.brake_front);
            abs_on &= fx <= -m.abs_threshold * m.mu * fz;
            const double ft = m.abs_cycle_hz * ((double)i + 0.5) * tr->dt_s; /* mid-interval */
            const double sigma = -3.0 * m.mu / m.slip_stiffness *
                                 (1.0 + m.abs_amplitude * (2.0 * (ft - floor(ft)) - 1.0));
            v[j] = t.vx_mps[i] * (1.0 + sigma / (1.0 - sigma));
            if (abs_on && t.vx_mps[i] > 1.0) {
                const double ratio = v[j] / t.vx_mps[i] - 1.0;
                lo = fmin(lo, ratio);
                hi = fmax(hi, ratio);
            }
        }
        if (!abs_on) {
            continue;
        }
        const double want = 0.5 * (v[0] + v[1]), got = mb.m.interval_mps[INS_ODO_REAR][k];
        if (!(fabs(got - want) <= 1e-12 * fmax(fabs(want), 1.0))) {
            fail_msg("sample %zu: rear interval speed %.15g, the ABS cycle gives %.15g", k, got,
                     want);
        }
        if (t.vx_mps[k] > 1.0) {
            slip_sum += got / (0.5 * (t.vx_mps[k - 1] + t.vx_mps[k])) - 1.0;
            n_slip++;
        }
        checked++;
    }
    /* Independently of the sampled formula: over whole cycles the sawtooth is uniform over
       σ ∈ [−σ_p(1 + A), −σ_p(1 − A)], so the mean practical slip is the integral mean of
       σ/(1 − σ) = −1 + 1/(1 − σ): −1 + ln((1 + σ_p(1 + A))/(1 + σ_p(1 − A)))/(2Aσ_p). Tolerance
       3e-4: the part of a cycle at either end of the ~74 cycles (at most A·σ_p/74 = 3e-4) and
       the trapezoid of the two ends of an interval. A sawtooth read at k·dt instead of the
       mid-interval phase is off by A·σ_p/25 = 9e-4 (25 samples per cycle): it fails. */
    const double sp = 3.0 * m.mu / m.slip_stiffness, amp = m.abs_amplitude;
    const double mean_want =
        -1.0 + log((1.0 + sp * (1.0 + amp)) / (1.0 + sp * (1.0 - amp))) / (2.0 * amp * sp);
    const double mean_got = slip_sum / (double)n_slip;
    fprintf(stderr, "# ABS: mean slip %.6f, over whole cycles %.6f\n", mean_got, mean_want);
    assert_true(fabs(mean_got - mean_want) < 3e-4);
    fprintf(stderr, "# ABS: %zu intervals cycling, rear wheel slip %.4f .. %.4f\n", checked, lo,
            hi);
    assert_true(checked > 1000); /* the stop's braking plateau, most of its 10 s */
    /* the extremes: κ = σ/(1 − σ) at σ = −0.045·(1 + 0.5·saw), saw = 2(j + 1/2)/25 − 1 for
       j = 0 .. 24 (25 samples per cycle at 200 Hz and 8 Hz, read at mid-interval phase: ±0.96,
       and their mean over a cycle 0) */
    const double s_lo = -0.045 * (1.0 + 0.5 * 0.96), s_hi = -0.045 * (1.0 - 0.5 * 0.96);
    assert_true(fabs(lo - s_lo / (1.0 - s_lo)) < 1e-9 && fabs(hi - s_hi / (1.0 - s_hi)) < 1e-9);
    free(mb.buf);
    ins_odo_truth_free(&t);
    traj_free(tr);
}

/*
 * Ticks: the counted distance Σ u_k·dt never exceeds the true (scaled) wheel distance and
 * lags it by less than one tick 2πR/N at every sample; so the speed from ticks over any
 * interval errs by less than one tick per interval (the error of a sum is the difference of
 * two bounded lags).
 */
static void test_ticks(void **state)
{
    (void)state;
    traj *tr = in_lane_stop();
    ins_odo_model m = ideal_model();
    m.ticks_per_rev = 48;
    const double tick_m = 2.0 * INS_PI * m.wheel_radius_m / 48.0;
    ins_odo_truth t;
    meas_buf mb, mb0;
    measure(&m, tr, 0, &t, &mb);
    ins_odo_model m0 = ideal_model();
    meas_alloc(&mb0, tr->n);
    ins_odo_measure(&m0, &t, G, 1, 0, &mb0.m);
    ins_odo_draw d;
    ins_odo_draw_make(&m, 1, 0, &d);
    const double phase_m = d.tick_phase[INS_ODO_REAR] * tick_m;
    assert_true(d.tick_phase[INS_ODO_REAR] >= 0.0 && d.tick_phase[INS_ODO_REAR] < 1.0);
    double counted = 0.0, exact = 0.0;
    for (size_t k = 1; k < tr->n; ++k) {
        counted += mb.m.interval_mps[INS_ODO_REAR][k] * tr->dt_s;
        exact += mb0.m.interval_mps[INS_ODO_REAR][k] * tr->dt_s;
        const double lag = exact - counted; /* the phase φ's tick was not counted */
        assert_true(lag > -phase_m - 1e-9 && lag < tick_m - phase_m + 1e-9);
        const double speed_err =
            fabs(mb.m.interval_mps[INS_ODO_REAR][k] - mb0.m.interval_mps[INS_ODO_REAR][k]);
        assert_true(speed_err * tr->dt_s < tick_m + 1e-9);
    }
    free(mb.buf);
    free(mb0.buf);
    ins_odo_truth_free(&t);
    traj_free(tr);
}

/* A dead-reckoning scene on tr with gyro z ARW q (mdps/√Hz) and no pre-period. */
static mc_scene dr_scene(double q_mdps, long iterations)
{
    mc_scene s = odo_scene_named("dr test", iterations, 7, MC_NAV_DEAD_RECKONING);
    s.imu.value[INS_SENSOR_GYRO][INS_KIND_WHITE][2] = q_mdps * INS_RAD_RTS_PER_MDPS_RTHZ;
    return s;
}

/*
 * Heading from yaw-gyro white noise of density q on the straight stop: the cross error is
 * δE(T) = ∫_0^T (d(T) − d(s) + b)·w(s) ds (the heading error ∫w integrated along the path, and
 * the kinematic side slip b·ω), so Var δE(T) = q²·∫_0^T (d(T) − d(s) + b)² ds, d the distance
 * (quadrature over the samples). The Monte Carlo's σ (2000 iterations, fixed seed) must match
 * within 3 standard errors σ/√(2(N−1)) plus 0.2 % for the discrete sum (dt/T = 5e-4 relative,
 * with margin); the exact linear prediction (strapsim predict's, mc_predict_run) must match the
 * closed form within 0.2 % (the same discretisation only).
 */
static void test_heading_white(void **state)
{
    (void)state;
    traj *tr = in_lane_stop();
    const double q_mdps = 50.0, q = q_mdps * INS_RAD_RTS_PER_MDPS_RTHZ;
    const long iters = 2000;
    mc_scene sc = dr_scene(q_mdps, iters);
    const size_t n = tr->n, K = n - 1;
    double var = 0.0;
    const double b = sc.odo.cg_to_rear_m, dT = tr->p_n_m[3 * K] - tr->p_n_m[0];
    for (size_t k = 0; k < n; ++k) {
        const double w = (k == 0 || k == K) ? 0.5 : 1.0;
        const double l = dT - (tr->p_n_m[3 * k] - tr->p_n_m[0]) + b;
        var += w * l * l * tr->dt_s;
    }
    const double sigma_cf = q * sqrt(var);
    mc_run_cfg cfg = {.scene = &sc, .tr = tr, .iterations = iters, .seed = 7, .threads = 2};
    mc_result res;
    ins_err e;
    assert_int_equal(mc_run_resumable(&cfg, NULL, &res, &e), INS_OK);
    const double sigma_mc = mc_acc_sigma(res.acc, K, MC_CHAN_CROSS);
    const double tol = 3.0 * sigma_cf / sqrt(2.0 * (double)(iters - 1)) + 2e-3 * sigma_cf;
    fprintf(stderr, "# cross sigma: MC %.6g, closed form %.6g, tol %.3g\n", sigma_mc, sigma_cf,
            tol);
    if (fabs(sigma_mc - sigma_cf) > tol) {
        fail_msg("cross 1 sigma: MC %.6g m, closed form %.6g m (tolerance %.3g)", sigma_mc,
                 sigma_cf, tol);
    }
    mc_predict p;
    assert_int_equal(mc_predict_run(&sc, tr, &p, &e), INS_OK);
    const double sigma_lin = mc_predict_sigma_total(&p, K, MC_CHAN_CROSS);
    if (fabs(sigma_lin - sigma_cf) > 2e-3 * sigma_cf) {
        fail_msg("cross 1 sigma: exact linear %.6g m, closed form %.6g m", sigma_lin, sigma_cf);
    }
    mc_predict_free(&p);
    mc_result_free(&res);
    traj_free(tr);
}

/*
 * The radius term's exact prediction: the along σ is σ_s·d(T) (d: the error-free DR
 * distance = the trapezoid sum of v_x), relative 1e-9.
 */
static void test_radius_prediction(void **state)
{
    (void)state;
    traj *tr = in_lane_stop();
    mc_scene sc = dr_scene(0.0, 10);
    sc.odo.radius_sigma = 0.005;
    mc_predict p;
    ins_err e;
    assert_int_equal(mc_predict_run(&sc, tr, &p, &e), INS_OK);
    assert_int_equal(p.n_terms, 2); /* the radius, then the fixed "slip and model" row */
    double d = 0.0;
    for (size_t k = 1; k < tr->n; ++k) {
        d += 0.5 * (tr->v_n_mps[3 * (k - 1)] + tr->v_n_mps[3 * k]) * tr->dt_s;
    }
    const double want = 0.005 * d, got = sqrt(mc_predict_var(&p, 0, tr->n - 1, MC_CHAN_ALONG));
    assert_true(fabs(got - want) <= 1e-9 * want);
    mc_predict_free(&p);
    traj_free(tr);
}

/*
 * speed_from mean with the gyro heading, on the circle (δ ≠ 0), a steering offset ε alone
 * (1σ σ_ε per iteration): the mean speed u = (u_r + u_f cos(δ + ε/i_s))/2 is off by
 * δu = −u_f sin δ·ε/(2 i_s) (first order), with u_f = v_x/cos δ (the front axle's rolling
 * speed on the kinematic circle, tan δ = L r/v_x), so δu = −v_x tan δ·ε/(2 i_s). A constant speed
 * error on a circle of yaw rate r moves the end point by δu ∫_0^T R(ψ(s)) ds: along the final
 * heading δu·sin(rT)/r. The exact prediction must match that within 1e-3 (the second order
 * (ε/i_s)²/tan δ = 1e-3 at 2°, and the trapezoid sums), and the Monte Carlo (2000 iterations) the
 * prediction within 3 standard errors plus 1e-3. Before the ∂u/∂δ term the row was predicted 0.
 */
static void test_mean_speed_steer_offset(void **state)
{
    (void)state;
    const long iters = 2000;
    mc_scene sc = dr_scene(0.0, iters);
    sc.odo.speed = INS_ODO_SPEED_MEAN;
    sc.odo.steer_offset_rad = 2.0 * INS_RAD_PER_DEG;
    traj *tr = circle(sc.odo.cg_to_rear_m);
    const size_t K = tr->n - 1;
    const double L = sc.odo.cg_to_front_m + sc.odo.cg_to_rear_m, r = CIRCLE_R_RADPS;
    const double T = tr->t_s[K], tan_d = L * r / CIRCLE_V_MPS;
    const double want = CIRCLE_V_MPS * tan_d * sc.odo.steer_offset_rad /
                        (2.0 * sc.odo.steering_ratio) * sin(r * T) / r;
    mc_predict p;
    ins_err e;
    assert_int_equal(mc_predict_run(&sc, tr, &p, &e), INS_OK);
    const double lin = mc_predict_sigma_total(&p, K, MC_CHAN_ALONG);
    mc_run_cfg cfg = {.scene = &sc, .tr = tr, .iterations = iters, .seed = 7, .threads = 2};
    mc_result res;
    assert_int_equal(mc_run_resumable(&cfg, NULL, &res, &e), INS_OK);
    const double mc = mc_acc_sigma(res.acc, K, MC_CHAN_ALONG);
    const double tol_mc = 3.0 * lin / sqrt(2.0 * (double)(iters - 1)) + 1e-3 * lin;
    fprintf(stderr, "# mean speed, steer offset: along MC %.6g, exact %.6g, closed form %.6g\n", mc,
            lin, want);
    if (fabs(lin - want) > 1e-3 * want) {
        fail_msg("along 1 sigma: exact linear %.6g m, closed form %.6g m", lin, want);
    }
    if (fabs(mc - lin) > tol_mc) {
        fail_msg("along 1 sigma: MC %.6g m, exact linear %.6g m (tolerance %.3g)", mc, lin, tol_mc);
    }
    mc_result_free(&res);
    mc_predict_free(&p);
    traj_free(tr);
}

/*
 * Initial errors in dead reckoning: the height is held at the truth's (ins_dr.h), so an initial
 * down-position σ predicts a down error 0 at every sample, as the Monte Carlo has it (it was held
 * constant before); an initial north σ on the straight stop is carried unchanged (the recursion
 * adds nothing to δN without heading or speed errors): along σ = 0.2 m at the end, 1e-12.
 */
static void test_initial_down_not_navigated(void **state)
{
    (void)state;
    traj *tr = in_lane_stop();
    mc_scene sc = dr_scene(0.0, 10);
    sc.initial.on = 1;
    sc.initial.cov[INS_INIT_NX * INS_INIT_POS_DOWN + INS_INIT_POS_DOWN] = 0.5 * 0.5;
    sc.initial.cov[INS_INIT_NX * INS_INIT_POS_X + INS_INIT_POS_X] = 0.2 * 0.2;
    mc_predict p;
    ins_err e;
    assert_int_equal(mc_predict_run(&sc, tr, &p, &e), INS_OK);
    double down_max = 0.0;
    for (size_t k = 0; k < tr->n; ++k) {
        down_max = fmax(down_max, mc_predict_sigma_total(&p, k, MC_CHAN_DOWN));
    }
    fprintf(stderr, "# DR initial errors: largest down sigma %.3g m\n", down_max);
    assert_true(down_max == 0.0);
    const double along = mc_predict_sigma_total(&p, tr->n - 1, MC_CHAN_ALONG);
    assert_true(fabs(along - 0.2) <= 1e-12);
    mc_predict_free(&p);
    traj_free(tr);
}

/*
 * The tyre slip in the fixed "slip and model" term (the noise-free run's error, its mean): on the
 * straight stop (heading 0, where the kinematic model is exact: test_zero_noise_stop) the rear
 * wheel reads v_x·(1 + κ_r(a_x)) (ins_odo_axle_slip, the brush model), so the along error at T is
 * the trapezoid sum Σ (v_k−1·κ_k−1 + v_k·κ_k)/2·dt, computed here from the truth without the dead
 * reckoning. The prediction's slip row (mean, σ 0) and the Monte Carlo's mean (every other
 * error off: the slip is deterministic) must equal it within 1e-9 relative (sums of 2000 terms).
 */
static void test_slip_row(void **state)
{
    (void)state;
    traj *tr = in_lane_stop();
    mc_scene sc = dr_scene(0.0, 20);
    ins_odo_model def;
    ins_odo_model_default(&def);
    sc.odo.slip_stiffness = def.slip_stiffness;
    ins_odo_truth t;
    ins_err e;
    assert_int_equal(ins_odo_truth_make(&sc.odo, tr->n, tr->dt_s, tr->v_n_mps, tr->att_rad,
                                        tr->gyro_radps, &t, &e),
                     INS_OK);
    double want = 0.0, prev = 0.0;
    for (size_t k = 0; k < tr->n; ++k) {
        double kappa[INS_ODO_N_AXLES];
        ins_odo_axle_slip(&sc.odo, t.ax_mps2[k], G, (double)k * tr->dt_s, kappa);
        const double vk = t.wheel_mps[INS_ODO_REAR][k] * kappa[INS_ODO_REAR];
        want += k > 0 ? 0.5 * (prev + vk) * tr->dt_s : 0.0;
        prev = vk;
    }
    mc_predict p;
    assert_int_equal(mc_predict_run(&sc, tr, &p, &e), INS_OK);
    assert_int_equal(p.n_terms, 1);
    assert_true(mc_predict_term_fixed(&p.terms[0]));
    const size_t K = tr->n - 1;
    const double lin = mc_predict_mean(&p, 0, K, MC_CHAN_ALONG);
    mc_run_cfg cfg = {.scene = &sc, .tr = tr, .iterations = 20, .seed = 7, .threads = 1};
    mc_result res;
    assert_int_equal(mc_run_resumable(&cfg, NULL, &res, &e), INS_OK);
    const double mc = mc_acc_mean(res.acc, K, MC_CHAN_ALONG);
    fprintf(stderr, "# slip: along mean predicted %.9g m, MC %.9g m, from the truth %.9g m\n", lin,
            mc, want);
    assert_true(want < -1.0); /* a hard stop: metres of slip */
    assert_true(fabs(lin - want) <= 1e-9 * fabs(want));
    assert_true(fabs(mc - want) <= 1e-9 * fabs(want));
    assert_true(mc_predict_var(&p, 0, K, MC_CHAN_ALONG) == 0.0);
    mc_result_free(&res);
    mc_predict_free(&p);
    ins_odo_truth_free(&t);
    traj_free(tr);
}

/* The driver's result does not depend on the thread count (1 vs 3), bit for bit. */
static void test_threads(void **state)
{
    (void)state;
    traj *tr = in_lane_stop();
    mc_scene sc = dr_scene(5.0, 130);
    sc.odo.radius_sigma = 0.005;
    sc.odo.ticks_per_rev = 96;
    sc.odo.speed_noise_mps = 0.05;
    mc_result r1, r3;
    ins_err e;
    mc_run_cfg cfg = {.scene = &sc, .tr = tr, .iterations = 130, .seed = 3, .threads = 1};
    assert_int_equal(mc_run_resumable(&cfg, NULL, &r1, &e), INS_OK);
    cfg.threads = 3;
    assert_int_equal(mc_run_resumable(&cfg, NULL, &r3, &e), INS_OK);
    const double *m1, *s1, *m3, *s3;
    mc_acc_moments(r1.acc, &m1, &s1);
    mc_acc_moments(r3.acc, &m3, &s3);
    assert_int_equal(mc_acc_count(r1.acc), 130);
    assert_memory_equal(m1, m3, tr->n * MC_N_CHAN * sizeof(double));
    assert_memory_equal(s1, s3, tr->n * MC_N_CHAN * sizeof(double));
    assert_true(mc_acc_sigma(r1.acc, tr->n - 1, MC_CHAN_ALONG) > 0.0);
    mc_result_free(&r1);
    mc_result_free(&r3);
    traj_free(tr);
}

/*
 * The percentiles' samples at the report steps (mc_run_resumable with statistics): row k holds
 * |along|, |cross|, |down| and √(N² + E²) of iteration k at each report step, the numbers of
 * iteration k recomputed alone (mc_iteration_errors), bit for bit, for 1 and 3 threads (rows are
 * indexed by iteration, so the thread count cannot move them); 60 iterations: two blocks, the
 * second partial. With the control variate the errors' channels keep their numbers.
 */
static void test_percentile_rows(void **state)
{
    (void)state;
    traj *tr = in_lane_stop();
    mc_scene sc = dr_scene(5.0, 60);
    sc.odo.radius_sigma = 0.005;
    const long iters = 60;
    const size_t steps[2] = {400, tr->n - 1}, n_rep = 2;
    double *pct1 = calloc((size_t)iters * n_rep * MC_PCT_N_CHAN, sizeof(double));
    double *err_k = malloc(tr->n * MC_N_CHAN * sizeof(double));
    assert_non_null(pct1);
    assert_non_null(err_k);
    mc_run_stats st = {.report_steps = steps, .n_report = n_rep, .percentiles = 1, .pct_buf = pct1};
    mc_run_cfg cfg = {.scene = &sc, .tr = tr, .iterations = iters, .seed = 5, .threads = 1};
    mc_result r1, r3;
    ins_err e;
    assert_int_equal(mc_run_resumable(&cfg, &(const mc_run_resume){.stats = &st}, &r1, &e), INS_OK);
    assert_ptr_equal(r1.pct, pct1);
    assert_int_equal(r1.stats.n_report, 2);
    st.pct_buf = NULL; /* the driver's own array */
    cfg.threads = 3;
    assert_int_equal(mc_run_resumable(&cfg, &(const mc_run_resume){.stats = &st}, &r3, &e), INS_OK);
    assert_non_null(r3.pct);
    assert_memory_equal(pct1, r3.pct, (size_t)iters * n_rep * MC_PCT_N_CHAN * sizeof(double));
    for (long k = 0; k < iters; k += 29) { /* 0, 29, 58: both blocks */
        assert_int_equal(mc_iteration_errors(&cfg, k, err_k, &e), INS_OK);
        for (size_t r = 0; r < n_rep; ++r) {
            const double *x = err_k + MC_N_CHAN * steps[r];
            const double *p = pct1 + ((size_t)k * n_rep + r) * MC_PCT_N_CHAN;
            assert_true(p[MC_PCT_ALONG] == fabs(x[MC_CHAN_ALONG]));
            assert_true(p[MC_PCT_CROSS] == fabs(x[MC_CHAN_CROSS]));
            assert_true(p[MC_PCT_DOWN] == 0.0); /* the height is held at the truth's */
            assert_true(p[MC_PCT_RADIAL] == sqrt(x[MC_CHAN_NORTH] * x[MC_CHAN_NORTH] +
                                                 x[MC_CHAN_EAST] * x[MC_CHAN_EAST]));
            assert_true(p[MC_PCT_ALONG] > 0.0);
        }
    }
    mc_result_free(&r3);
    /* with the control variate (dead reckoning's own, its recursion linearised) the errors'
       channels are the same numbers, the tangent-linear l beside them */
    st.cv = 1;
    assert_int_equal(mc_run_resumable(&cfg, &(const mc_run_resume){.stats = &st}, &r3, &e), INS_OK);
    assert_non_null(r3.cv_nominal_m);
    for (size_t r = 0; r < n_rep; ++r) {
        assert_true(mc_acc_sigma(r3.acc, steps[r], MC_CHAN_ALONG) ==
                    mc_acc_sigma(r1.acc, steps[r], MC_CHAN_ALONG));
    }
    mc_result_free(&r1);
    mc_result_free(&r3);
    free(pct1);
    free(err_k);
    traj_free(tr);
}

/*
 * Dead reckoning's control variate (mc_mode.cv_run, the exact prediction's model about the
 * noise-free run): on the in-lane stop with yaw-gyro white noise, wheel radius error, speed
 * noise and ticks, 400 iterations (seed 7), the residual r = e − l of each iteration is second
 * order (its σ under 1 % of the error's σ along and cross: attitude errors of mrad, speed
 * errors of cm/s against 36 m/s), the control-variate 1σ (mc_cv_estimate with the exact
 * linear variance and mean summed over the prediction's terms) agrees with the plain sample
 * 1σ within 3 of its standard errors 1/√(2N), and its 95 % half-width is under a tenth of the
 * plain one's.
 */
static void test_control_variate(void **state)
{
    (void)state;
    traj *tr = in_lane_stop();
    const long iters = 400;
    mc_scene sc = dr_scene(50.0, iters);
    sc.odo.radius_sigma = 0.005;
    sc.odo.speed_noise_mps = 0.02;
    sc.odo.ticks_per_rev = 96;
    const size_t steps[1] = {tr->n - 1};
    check_control_variate(&sc, tr, steps, 1, 1e-2, 0.1);
    traj_free(tr);
}

/* A run's mode (mc_run_cfg.mode) overrides the scene's: the free_inertial row on a scene in
 * mode dead_reckoning gives iteration k's errors of the same scene in mode free_inertial, bit
 * for bit (the same noisy IMU of mc_imu_gen.h into the same mechanism; the odometry is not
 * read), and they are not dead reckoning's. */
static void test_free_inertial_row(void **state)
{
    (void)state;
    traj *tr = in_lane_stop();
    mc_scene sc = quiet_scene_named("fi", 5, 9);
    set_white_noise(&sc, 5.0, 200.0);
    mc_run_cfg cfg = {.scene = &sc, .tr = tr, .iterations = 5, .seed = 9, .threads = 1};
    const size_t len = tr->n * MC_N_CHAN;
    double *a = malloc(len * sizeof(double)), *b = malloc(len * sizeof(double));
    assert_non_null(a);
    assert_non_null(b);
    ins_err e;
    assert_int_equal(mc_iteration_errors(&cfg, 2, a, &e), INS_OK);
    mc_scene dr = sc;
    dr.nav_mode = mc_mode_dead_reckoning.id;
    mc_run_cfg dr_cfg = cfg;
    dr_cfg.scene = &dr;
    dr_cfg.mode = &mc_mode_free_inertial;
    assert_int_equal(mc_iteration_errors(&dr_cfg, 2, b, &e), INS_OK);
    assert_memory_equal(a, b, len * sizeof(double));
    dr_cfg.mode = NULL; /* the scene's: dead reckoning, its height the truth's */
    assert_int_equal(mc_iteration_errors(&dr_cfg, 2, b, &e), INS_OK);
    assert_true(b[MC_N_CHAN * (tr->n - 1) + MC_CHAN_DOWN] == 0.0);
    assert_true(a[MC_N_CHAN * (tr->n - 1) + MC_CHAN_DOWN] != 0.0);
    free(a);
    free(b);
    traj_free(tr);
}

/* mc_run (compare, check, the library's run) refuses an aided scene instead of running it
 * free-inertially. */
static void test_mc_run_refuses_aided(void **state)
{
    (void)state;
    traj *tr = in_lane_stop();
    mc_scene sc = dr_scene(5.0, 10);
    mc_run_cfg cfg = {.scene = &sc, .tr = tr, .iterations = 10, .seed = 1, .threads = 1};
    mc_result res;
    ins_err e;
    assert_int_equal(mc_run(&cfg, &res, &e), INS_ERR_INPUT);
    assert_non_null(strstr(e.msg, "not free_inertial"));
    traj_free(tr);
}

TEST_MAIN(cmocka_unit_test(test_zero_noise_stop), cmocka_unit_test(test_zero_noise_circle),
          cmocka_unit_test(test_radius_scale), cmocka_unit_test(test_slip_curve),
          cmocka_unit_test(test_rear_slip), cmocka_unit_test(test_abs_cycle),
          cmocka_unit_test(test_ticks), cmocka_unit_test(test_heading_white),
          cmocka_unit_test(test_radius_prediction), cmocka_unit_test(test_mean_speed_steer_offset),
          cmocka_unit_test(test_initial_down_not_navigated), cmocka_unit_test(test_slip_row),
          cmocka_unit_test(test_threads), cmocka_unit_test(test_percentile_rows),
          cmocka_unit_test(test_control_variate), cmocka_unit_test(test_free_inertial_row),
          cmocka_unit_test(test_mc_run_refuses_aided))
