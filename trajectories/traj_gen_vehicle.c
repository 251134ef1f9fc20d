/*
 * traj_gen_vehicle.c - the vehicle model of the generator (traj_maneuver.h):
 * a maneuver → continuous-time kinematics (gen_model_type) → the core's
 * sampled, consistent trajectory (traj_gen_core.c).
 *
 * Model (road-plane frame r: x along the road's heading, y to its right,
 * z into the road; the road plane is C_r^n = Rz(heading)·Ry(grade)·Rx(bank)):
 *
 *   speed V(t), V̇(t): the acceleration profile (long_profile, closed form);
 *   single track, linear tyres, course angle χ and yaw ψ relative to the
 *   road, yaw rate r, body sideslip β = χ − ψ, road-wheel angle δ:
 *       α_f = δ − β − a·r/V,   α_r = −β + b·r/V          (slip angles)
 *       F_f = C_f·α_f,         F_r = C_r·α_r             (axle forces)
 *       χ̇ = ((F_f + F_r)/m − V̇·β)/V                      (lateral: m·a_y = ΣF, a_y = V·χ̇ + …)
 *       ṙ = (a·F_f − b·F_r)/I_z,   ψ̇ = r
 *       ẋ = V cos χ,  ẏ = V sin χ
 *   (Gillespie 1992 §6; the linear model's steady state is r = V·δ/(L + K·V²),
 *   K = m/L·(b/C_f − a/C_r), tests/test_maneuver.c checks it). Below
 *   VEH_SPEED_FLOOR_MPS the tyre terms use that speed: slip angles are
 *   undefined at standstill, and the lateral states have decayed by then.
 *   Body-plane accelerations a_x = V̇ cos β − V χ̇ sin β,
 *   a_y = V̇ sin β + V χ̇ cos β drive one suspension mode each:
 *       φ̈ = ω_φ²·(−k_φ·a_y − φ) − 2ζ_φ ω_φ φ̇     (roll outward of the turn)
 *       θ̈ = ω_θ²·( k_θ·a_x − θ) − 2ζ_θ ω_θ θ̇     (dive when braking)
 *   Steering: the steering-wheel profile over the steering ratio, or the
 *   driver: δ = (L + K·V²)·κ_path(x) − k_y·(y − y_path(x)) − k_χ·(χ − χ_path(x)),
 *   with k_y = ω_d²/(V·G), k_χ = 2ζ_d ω_d/G, G = V/(L + K·V²) the yaw-rate
 *   gain: the lateral error then obeys ë + 2ζ_d ω_d ė + ω_d² e ≈ 0.
 *
 * The nine states are integrated by classical RK4 on a grid of
 * VEH_GRID_PER_SAMPLE steps per sample interval. Between grid nodes χ, ψ, φ
 * and θ are quintic Hermite interpolants of their value, first and second
 * derivative at the nodes (the second derivative of χ by central differences
 * of χ̇), so each is twice continuously differentiable and its rate is the
 * exact derivative of the angle: the trajectory's columns are consistent by
 * construction, whatever the ODE's own (small) error. Velocity in n is
 * C_r^n·V·[cos χ, sin χ, 0], its derivative C_r^n·(V̇·[cos χ, sin χ, 0] +
 * V·χ̇·[−sin χ, cos χ, 0]), the body attitude C_b^n = C_r^n·Rz(ψ)Ry(θ)Rx(φ).
 * Heave and the lever-arm motion of roll and pitch are neglected (mm scale).
 */
#include "traj_maneuver.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ins_strapdown.h"
#include "ins_units.h"
#include "traj_gen_core.h"
#include "traj_odo.h"

/* RK4 steps per sample interval (1 ms at 200 Hz). */
#define VEH_GRID_PER_SAMPLE 5
/* Speed below which the tyre model uses this speed (m/s), see above. */
#define VEH_SPEED_FLOOR_MPS 1.0
/* Largest sample count and |grade|, |bank|, |roll|, |pitch| accepted. */
#define VEH_MAX_SAMPLES 10000000.0
#define VEH_MAX_ROAD_RAD (30.0 * INS_RAD_PER_DEG)
#define VEH_MAX_BODY_RAD (INS_PI / 4.0)
/* Largest horizontal acceleration accepted (g). */
#define VEH_MAX_ACCEL_G 1.2

/* State vector. */
enum { S_CHI, S_PSI, S_R, S_X, S_Y, S_PHI, S_PHID, S_TH, S_THD, N_STATE };

/* Interpolated angles: χ, ψ, φ, θ; each node holds value, 1st, 2nd derivative. */
enum { Q_CHI, Q_PSI, Q_PHI, Q_TH, N_Q };

typedef struct veh_model {
    const traj_maneuver *man;
    long_profile speed; /* acceleration segments: V, V̇ */
    long_profile steer; /* steering-wheel angle as the profile's "acceleration" */
    double wheelbase_m, understeer_rad_per_mps2;
    double c_plane[3][3];
    int tilted; /* grade or bank not zero */
    size_t n_grid;
    double h_s;
    double *q; /* [n_grid][N_Q][3] */
} veh_model;

/* Extras of the right-hand side, for checks and metadata. */
typedef struct veh_aux {
    double delta_rad;        /* road-wheel angle */
    double ax_mps2, ay_mps2; /* body-plane accelerations */
} veh_aux;

void traj_vehicle_mid_size(traj_vehicle *v)
{
    v->mass_kg = 1500.0;
    v->yaw_inertia_kgm2 = 2500.0;
    v->cg_to_front_m = 1.2;
    v->cg_to_rear_m = 1.5;
    v->cf_n_per_rad = 100000.0;
    v->cr_n_per_rad = 120000.0;
    v->steering_ratio = 16.0;
    v->roll_gradient_rad_per_mps2 = 4.0 * INS_RAD_PER_DEG / INS_G0_MPS2;
    v->roll_freq_hz = 1.5;
    v->roll_damping = 0.4;
    v->pitch_gradient_rad_per_mps2 = 1.5 * INS_RAD_PER_DEG / INS_G0_MPS2;
    v->pitch_freq_hz = 1.3;
    v->pitch_damping = 0.5;
    v->width_m = 1.8;
}

double traj_vehicle_understeer(const traj_vehicle *v)
{
    const double L = v->cg_to_front_m + v->cg_to_rear_m;
    return v->mass_kg / L *
           (v->cg_to_rear_m / v->cf_n_per_rad - v->cg_to_front_m / v->cr_n_per_rad);
}

void traj_maneuver_init(traj_maneuver *m)
{
    memset(m, 0, sizeof *m);
    m->fs_hz = 200.0;
    m->g_mps2 = 9.81;
    traj_vehicle_mid_size(&m->vehicle);
    m->driver_bandwidth_radps = 2.0;
    m->driver_damping = 0.9;
}

ins_status traj_maneuver_stop_segments(traj_maneuver *m, double hold_s, double onset_s,
                                       double release_s, double stop_at_s, ins_err *err)
{
    const double brake_s = stop_at_s - hold_s - 0.5 * (onset_s + release_s);
    if (!(hold_s >= 0.0 && onset_s > 0.0 && release_s > 0.0 &&
          hold_s + onset_s + release_s <= stop_at_s && brake_s > 0.0 && isfinite(stop_at_s))) {
        ins_err_set(err,
                    "stop: start %g s + onset %g s + release %g s do not fit before the stop at "
                    "%g s (expected start >= 0, onset > 0, release > 0, their sum <= stop_at_s)",
                    hold_s, onset_s, release_s, stop_at_s);
        return INS_ERR_INPUT;
    }
    size_t need = (hold_s > 0.0) + 2 + (hold_s + onset_s + release_s < stop_at_s);
    if (m->n_accel + need > TRAJ_MAN_MAX_SEGMENTS) {
        ins_err_set(err, "stop: more than %d speed segments", TRAJ_MAN_MAX_SEGMENTS);
        return INS_ERR_INPUT;
    }
    const double decel = m->v0_mps / brake_s;
    const double plateau_s = stop_at_s - hold_s - onset_s - release_s;
    traj_segment *s = m->accel;
    size_t n = m->n_accel;
    if (hold_s > 0.0) {
        s[n++] = (traj_segment){hold_s, 0.0, TRAJ_SHAPE_LINEAR};
    }
    s[n++] = (traj_segment){onset_s, -decel, TRAJ_SHAPE_RAISED_COSINE};
    if (plateau_s > 0.0) {
        s[n++] = (traj_segment){plateau_s, -decel, TRAJ_SHAPE_LINEAR};
    }
    s[n++] = (traj_segment){release_s, 0.0, TRAJ_SHAPE_RAISED_COSINE};
    m->n_accel = n;
    return INS_OK;
}

/* ---- profiles and path ------------------------------------------------- */

static const ramp_shape *shape_of(traj_shape s)
{
    return s == TRAJ_SHAPE_LINEAR ? &traj_gen_shape_linear : &traj_gen_shape_raised_cosine;
}

/* A chain of segments from value 0 (and v0 for speed) into lp. */
static void build_profile(long_profile *lp, double v0, const traj_segment *seg, size_t n)
{
    traj_long_profile_init(lp, 0.0, v0);
    double prev = 0.0;
    for (size_t i = 0; i < n; i++) {
        traj_long_profile_add(lp, seg[i].duration_s, prev, seg[i].to, shape_of(seg[i].shape));
        prev = seg[i].to;
    }
    if (n == 0) { /* a constant: one hold segment keeps traj_long_profile_eval simple */
        traj_long_profile_add(lp, 1.0, 0.0, 0.0, &traj_gen_shape_linear);
    }
    traj_long_profile_finish(lp);
    /* a stop to standstill misses zero by the rounding of the forward sum
     * (~1e-15 m/s): set it, so that the car stands still exactly */
    long_segment *last = &lp->seg[lp->n_seg - 1];
    if (last->a1_mps2 == 0.0 && fabs(last->v_end_mps) <= 1e-12 * (fabs(v0) + 1.0)) {
        last->v_end_mps = 0.0;
    }
}

/* Lateral path y(x) (m, right of the road axis), slope y′ and curvature y″. */
static void path_eval(const traj_maneuver *m, double x_m, double y[3])
{
    y[0] = y[1] = y[2] = 0.0;
    for (size_t i = 0; i < m->n_lane; i++) {
        const traj_lane_change *lc = &m->lane[i];
        const double u = (x_m - lc->start_m) / lc->length_m;
        if (u >= 1.0) {
            y[0] += lc->offset_m;
        } else if (u > 0.0) {
            const double w = 2.0 * INS_PI * u;
            y[0] += lc->offset_m * (u - sin(w) / (2.0 * INS_PI));
            y[1] += lc->offset_m / lc->length_m * (1.0 - cos(w));
            y[2] += lc->offset_m / (lc->length_m * lc->length_m) * 2.0 * INS_PI * sin(w);
        }
    }
}

/* Road-wheel angle (rad) at t from the steering profile or the driver. */
static double steering(const veh_model *vm, double t_s, const double *s, double v_mps)
{
    const traj_maneuver *m = vm->man;
    if (m->lateral == TRAJ_LATERAL_STEERING) {
        long_state st;
        traj_long_profile_eval(&vm->steer, t_s, &st);
        return st.a_mps2 / m->vehicle.steering_ratio;
    }
    if (m->lateral != TRAJ_LATERAL_PATH) {
        return 0.0;
    }
    double y[3];
    path_eval(m, s[S_X], y);
    const double kappa = y[2] / pow(1.0 + y[1] * y[1], 1.5);
    const double steer_per_curv = vm->wheelbase_m + vm->understeer_rad_per_mps2 * v_mps * v_mps;
    const double gain = v_mps / steer_per_curv; /* yaw rate per road-wheel angle */
    const double wd = m->driver_bandwidth_radps;
    const double k_y = wd * wd / (v_mps * gain), k_chi = 2.0 * m->driver_damping * wd / gain;
    return steer_per_curv * kappa - k_y * (s[S_Y] - y[0]) - k_chi * (s[S_CHI] - atan(y[1]));
}

/* ---- the ODE ----------------------------------------------------------- */

static void rhs(const veh_model *vm, double t_s, const double *s, double *ds, veh_aux *aux)
{
    const traj_vehicle *v = &vm->man->vehicle;
    long_state sp;
    traj_long_profile_eval(&vm->speed, t_s, &sp);
    const double V = sp.v_mps, Vt = fmax(V, VEH_SPEED_FLOOR_MPS);
    const double delta = steering(vm, t_s, s, Vt);
    const double beta = s[S_CHI] - s[S_PSI], r = s[S_R];
    const double ff = v->cf_n_per_rad * (delta - beta - v->cg_to_front_m * r / Vt);
    const double fr = v->cr_n_per_rad * (-beta + v->cg_to_rear_m * r / Vt);
    const double chi_dot = ((ff + fr) / v->mass_kg - sp.a_mps2 * beta) / Vt;
    ds[S_CHI] = chi_dot;
    ds[S_PSI] = r;
    ds[S_R] = (v->cg_to_front_m * ff - v->cg_to_rear_m * fr) / v->yaw_inertia_kgm2;
    ds[S_X] = V * cos(s[S_CHI]);
    ds[S_Y] = V * sin(s[S_CHI]);
    const double ax = sp.a_mps2 * cos(beta) - V * chi_dot * sin(beta);
    const double ay = sp.a_mps2 * sin(beta) + V * chi_dot * cos(beta);
    const double wr = 2.0 * INS_PI * v->roll_freq_hz, wp = 2.0 * INS_PI * v->pitch_freq_hz;
    ds[S_PHI] = s[S_PHID];
    ds[S_PHID] = wr * wr * (-v->roll_gradient_rad_per_mps2 * ay - s[S_PHI]) -
                 2.0 * v->roll_damping * wr * s[S_PHID];
    ds[S_TH] = s[S_THD];
    ds[S_THD] = wp * wp * (v->pitch_gradient_rad_per_mps2 * ax - s[S_TH]) -
                2.0 * v->pitch_damping * wp * s[S_THD];
    if (aux != NULL) {
        aux->delta_rad = delta;
        aux->ax_mps2 = ax;
        aux->ay_mps2 = ay;
    }
}

/* One classical RK4 step of h from (t, s) into s. */
static void rk4_step(const veh_model *vm, double t_s, double h_s, double *s)
{
    double k1[N_STATE], k2[N_STATE], k3[N_STATE], k4[N_STATE], tmp[N_STATE];
    rhs(vm, t_s, s, k1, NULL);
    for (int i = 0; i < N_STATE; i++) {
        tmp[i] = s[i] + 0.5 * h_s * k1[i];
    }
    rhs(vm, t_s + 0.5 * h_s, tmp, k2, NULL);
    for (int i = 0; i < N_STATE; i++) {
        tmp[i] = s[i] + 0.5 * h_s * k2[i];
    }
    rhs(vm, t_s + 0.5 * h_s, tmp, k3, NULL);
    for (int i = 0; i < N_STATE; i++) {
        tmp[i] = s[i] + h_s * k3[i];
    }
    rhs(vm, t_s + h_s, tmp, k4, NULL);
    for (int i = 0; i < N_STATE; i++) {
        s[i] += h_s / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
}

static double *qnode(const veh_model *vm, size_t k, int q)
{
    return &vm->q[(k * N_Q + (size_t)q) * 3];
}

/* Store node k: angles, their rates and (where exact) second derivatives. */
static void store_node(veh_model *vm, size_t k, const double *s, const double *ds)
{
    const double vals[N_Q][3] = {{s[S_CHI], ds[S_CHI], 0.0},
                                 {s[S_PSI], s[S_R], ds[S_R]},
                                 {s[S_PHI], s[S_PHID], ds[S_PHID]},
                                 {s[S_TH], s[S_THD], ds[S_THD]}};
    for (int q = 0; q < N_Q; q++) {
        memcpy(qnode(vm, k, q), vals[q], sizeof vals[q]);
    }
}

/* χ̈ at the nodes by central differences of χ̇ (one-sided at the ends). */
static void chi_second_derivative(veh_model *vm)
{
    const size_t n = vm->n_grid;
    const double h = vm->h_s;
    for (size_t k = 0; k < n; k++) {
        double d2;
        if (k == 0) {
            d2 = (-3.0 * qnode(vm, 0, Q_CHI)[1] + 4.0 * qnode(vm, 1, Q_CHI)[1] -
                  qnode(vm, 2, Q_CHI)[1]) /
                 (2.0 * h);
        } else if (k == n - 1) {
            d2 = (3.0 * qnode(vm, k, Q_CHI)[1] - 4.0 * qnode(vm, k - 1, Q_CHI)[1] +
                  qnode(vm, k - 2, Q_CHI)[1]) /
                 (2.0 * h);
        } else {
            d2 = (qnode(vm, k + 1, Q_CHI)[1] - qnode(vm, k - 1, Q_CHI)[1]) / (2.0 * h);
        }
        qnode(vm, k, Q_CHI)[2] = d2;
    }
}

/* Integrate the ODE over the grid; checks speed and body angles on the way. */
static ins_status integrate(veh_model *vm, ins_err *err)
{
    const traj_maneuver *m = vm->man;
    double s[N_STATE] = {0};
    long_state sp0;
    traj_long_profile_eval(&vm->speed, 0.0, &sp0);
    s[S_TH] = m->vehicle.pitch_gradient_rad_per_mps2 * sp0.a_mps2; /* steady initial dive */
    for (size_t k = 0; k < vm->n_grid; k++) {
        const double t = (double)k * vm->h_s;
        double ds[N_STATE];
        veh_aux aux;
        rhs(vm, t, s, ds, &aux);
        long_state sp;
        traj_long_profile_eval(&vm->speed, t, &sp);
        const char *what = NULL;
        if (sp.v_mps < -1e-9) {
            what = "the speed becomes negative (expected a profile that stays >= 0)";
        } else if (!(hypot(aux.ax_mps2, aux.ay_mps2) <= VEH_MAX_ACCEL_G * INS_G0_MPS2)) {
            what = "the horizontal acceleration exceeds 1.2 g (expected a drivable maneuver: "
                   "tyres saturate near 1 g, the linear tyre model holds to about 0.5 g)";
        } else if (!(fabs(s[S_PHI]) <= VEH_MAX_BODY_RAD && fabs(s[S_TH]) <= VEH_MAX_BODY_RAD)) {
            what = "body roll or pitch exceeds 45 deg (expected a drivable maneuver)";
        } else if (!(fabs(s[S_CHI] - s[S_PSI]) <= VEH_MAX_BODY_RAD)) {
            what = "the sideslip exceeds 45 deg (expected a drivable maneuver)";
        }
        if (what != NULL) {
            const unsigned long line =
                sp.v_mps < -1e-9 || m->line_lateral == 0 ? m->line_speed : m->line_lateral;
            if (m->source[0] != '\0' && line != 0) {
                ins_err_set(err, "%s:%lu: at t = %.3f s: %s", m->source, line, t, what);
            } else {
                ins_err_set(err, "%s: at t = %.3f s: %s", m->source[0] ? m->source : m->name, t,
                            what);
            }
            return INS_ERR_INPUT;
        }
        store_node(vm, k, s, ds);
        if (k + 1 < vm->n_grid) {
            rk4_step(vm, t, vm->h_s, s);
        }
    }
    chi_second_derivative(vm);
    return INS_OK;
}

/* ---- the model's kinematics (gen_model_type) --------------------------- */

/* Quintic Hermite of node values (value, d/dt, d²/dt²) at k and k+1: value
 * and d/dt at u ∈ [0, 1] of a step h into out[2]. */
static void hermite5(const double *q0, const double *q1, double h, double u, double out[2])
{
    const double u2 = u * u, u3 = u2 * u, u4 = u3 * u, u5 = u4 * u;
    const double H[6] = {1 - 10 * u3 + 15 * u4 - 6 * u5,    u - 6 * u3 + 8 * u4 - 3 * u5,
                         0.5 * (u2 - 3 * u3 + 3 * u4 - u5), 10 * u3 - 15 * u4 + 6 * u5,
                         -4 * u3 + 7 * u4 - 3 * u5,         0.5 * (u3 - 2 * u4 + u5)};
    const double D[6] = {-30 * u2 + 60 * u3 - 30 * u4,
                         1 - 18 * u2 + 32 * u3 - 15 * u4,
                         0.5 * (2 * u - 9 * u2 + 12 * u3 - 5 * u4),
                         30 * u2 - 60 * u3 + 30 * u4,
                         -12 * u2 + 28 * u3 - 15 * u4,
                         0.5 * (3 * u2 - 8 * u3 + 5 * u4)};
    const double c[6] = {q0[0], h * q0[1], h * h * q0[2], q1[0], h * q1[1], h * h * q1[2]};
    out[0] = out[1] = 0.0;
    for (int i = 0; i < 6; i++) {
        out[0] += H[i] * c[i];
        out[1] += D[i] * c[i] / h;
    }
}

/* ZYX body rate of the triple (φ, θ, ψ) with rates (φ̇, θ̇, ψ̇). */
static void body_rate(const double att[3], const double rate[3], double w[3])
{
    const double sphi = sin(att[0]), cphi = cos(att[0]), sth = sin(att[1]), cth = cos(att[1]);
    w[0] = rate[0] - rate[2] * sth;
    w[1] = rate[1] * cphi + rate[2] * cth * sphi;
    w[2] = -rate[1] * sphi + rate[2] * cth * cphi;
}

/* Body attitude on a tilted road: C_b^n = C_r^n·C(rel), its Euler angles
 * (yaw unwrapped next to heading + ψ_rel) and their rates. */
static void tilted_attitude(const veh_model *vm, const double rel[3], const double rel_rate[3],
                            gen_kin *kin)
{
    double cr[3][3], c[3][3];
    ins_dcm_from_euler(rel, cr);
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            c[i][j] = 0.0;
            for (int l = 0; l < 3; l++) {
                c[i][j] += vm->c_plane[i][l] * cr[l][j];
            }
        }
    }
    const double ref = vm->man->heading_rad + rel[2];
    kin->att_rad[0] = atan2(c[2][1], c[2][2]);
    kin->att_rad[1] = -asin(fmax(-1.0, fmin(1.0, c[2][0])));
    kin->att_rad[2] = ref + remainder(atan2(c[1][0], c[0][0]) - ref, 2.0 * INS_PI);
    double w[3];
    body_rate(rel, rel_rate, w); /* the road plane does not rotate */
    (void)ins_euler_rates(kin->att_rad, w, 1e-9, kin->att_rate_radps);
}

static void vehicle_eval(const void *model, double t_s, gen_kin *kin)
{
    const veh_model *vm = model;
    double u = t_s / vm->h_s;
    size_t k = u <= 0.0 ? 0 : (size_t)u;
    if (k > vm->n_grid - 2) {
        k = vm->n_grid - 2;
    }
    u -= (double)k;
    double q[N_Q][2];
    for (int i = 0; i < N_Q; i++) {
        hermite5(qnode(vm, k, i), qnode(vm, k + 1, i), vm->h_s, u, q[i]);
    }
    long_state sp;
    traj_long_profile_eval(&vm->speed, t_s, &sp);
    const double cchi = cos(q[Q_CHI][0]), schi = sin(q[Q_CHI][0]);
    const double vp[3] = {sp.v_mps * cchi, sp.v_mps * schi, 0.0};
    const double chi_dot = q[Q_CHI][1];
    const double ap[3] = {sp.a_mps2 * cchi - sp.v_mps * chi_dot * schi,
                          sp.a_mps2 * schi + sp.v_mps * chi_dot * cchi, 0.0};
    for (int i = 0; i < 3; i++) {
        kin->v_n_mps[i] = kin->a_n_mps2[i] = 0.0;
        for (int j = 0; j < 2; j++) {
            kin->v_n_mps[i] += vm->c_plane[i][j] * vp[j];
            kin->a_n_mps2[i] += vm->c_plane[i][j] * ap[j];
        }
    }
    const double rel[3] = {q[Q_PHI][0], q[Q_TH][0], q[Q_PSI][0]};
    const double rel_rate[3] = {q[Q_PHI][1], q[Q_TH][1], q[Q_PSI][1]};
    if (vm->tilted) {
        tilted_attitude(vm, rel, rel_rate, kin);
    } else {
        kin->att_rad[0] = rel[0];
        kin->att_rad[1] = rel[1];
        kin->att_rad[2] = vm->man->heading_rad + rel[2];
        memcpy(kin->att_rate_radps, rel_rate, sizeof rel_rate);
    }
}

/* Speed and steering segment ends: where the inputs are not smooth. */
static size_t vehicle_breaks(const void *model, double *t_s, size_t max)
{
    const veh_model *vm = model;
    const long_profile *lps[2] = {&vm->speed, &vm->steer};
    size_t n = 0;
    for (int p = 0; p < 2; p++) {
        for (size_t i = 0; i < lps[p]->n_seg && n < max; i++) {
            t_s[n++] = lps[p]->seg[i].t_start_s + lps[p]->seg[i].duration_s;
        }
    }
    return n;
}

static const gen_model_type model_vehicle = {"single-track vehicle with roll and pitch modes",
                                             vehicle_eval, vehicle_breaks};

/* ---- checks, metadata, the public function ----------------------------- */

static int positive(double x)
{
    return isfinite(x) && x > 0.0;
}

/* Parameters in range; *n_samples on success. */
static ins_status check_maneuver(const traj_maneuver *m, size_t *n_samples, ins_err *err)
{
    const traj_vehicle *v = &m->vehicle;
    const char *what = NULL;
    if (!positive(m->fs_hz)) {
        what = "fs_hz (expected a finite rate > 0 Hz)";
    } else if (!positive(m->duration_s)) {
        what = "duration_s (expected a finite duration > 0 s)";
    } else if (!positive(m->g_mps2)) {
        what = "gravity (expected a finite value > 0 m/s2)";
    } else if (!(isfinite(m->v0_mps) && m->v0_mps >= 0.0)) {
        what = "v0 (expected a finite speed >= 0)";
    } else if (!isfinite(m->heading_rad) || !(fabs(m->grade_rad) <= VEH_MAX_ROAD_RAD) ||
               !(fabs(m->bank_rad) <= VEH_MAX_ROAD_RAD)) {
        what = "road (expected a finite heading and |grade|, |bank| <= 30 deg)";
    } else if (!(positive(v->mass_kg) && positive(v->yaw_inertia_kgm2) &&
                 positive(v->cg_to_front_m) && positive(v->cg_to_rear_m) &&
                 positive(v->cf_n_per_rad) && positive(v->cr_n_per_rad) &&
                 positive(v->steering_ratio) && positive(v->roll_freq_hz) &&
                 positive(v->roll_damping) && positive(v->pitch_freq_hz) &&
                 positive(v->pitch_damping) && isfinite(v->roll_gradient_rad_per_mps2) &&
                 isfinite(v->pitch_gradient_rad_per_mps2))) {
        what = "vehicle (expected finite parameters, > 0 but for the gradients)";
    } else if (m->lateral == TRAJ_LATERAL_PATH &&
               !(positive(m->driver_bandwidth_radps) && positive(m->driver_damping))) {
        what = "driver (expected a bandwidth and damping > 0)";
    }
    if (what != NULL) {
        ins_err_set(err, "%s: bad %s", m->source[0] ? m->source : m->name, what);
        return INS_ERR_INPUT;
    }
    double steps;
    if (!traj_gen_steps(m->source[0] ? m->source : m->name, "duration_s", m->duration_s, m->fs_hz,
                        2.0, VEH_MAX_SAMPLES, &steps, err)) {
        return INS_ERR_INPUT;
    }
    *n_samples = (size_t)steps + 1;
    return INS_OK;
}

/* The maneuver file's name without its directory (the metadata must not
 * depend on where the file was read from), or "(in memory)". */
static const char *source_name(const traj_maneuver *m)
{
    const char *slash = strrchr(m->source, '/');
    return m->source[0] == '\0' ? "(in memory)" : slash != NULL ? slash + 1 : m->source;
}

/* The vehicle and maneuver parameters as metadata lines. */
static void write_notes(const traj_maneuver *m, const veh_model *vm, char *out, size_t size)
{
    const traj_vehicle *v = &m->vehicle;
    const double per_g = INS_G0_MPS2 / INS_RAD_PER_DEG;
    static const char *const lateral_names[] = {"none", "steering", "path"};
    snprintf(out, size,
             "maneuver: %s\n"
             "maneuver_file: %s\n"
             "fs_hz: %.10g\n"
             "duration_s: %.10g\n"
             "v0_mps: %.10g\n"
             "heading_deg: %.10g\n"
             "grade_deg: %.10g\n"
             "bank_deg: %.10g\n"
             "lateral_input: %s\n"
             "vehicle: mid-size car, linear single-track model, roll and pitch modes\n"
             "vehicle_mass_kg: %.10g\n"
             "vehicle_yaw_inertia_kgm2: %.10g\n"
             "vehicle_cg_to_front_m: %.10g\n"
             "vehicle_cg_to_rear_m: %.10g\n"
             "vehicle_cf_n_per_rad: %.10g\n"
             "vehicle_cr_n_per_rad: %.10g\n"
             "vehicle_understeer_deg_per_g: %.10g\n"
             "vehicle_steering_ratio: %.10g\n"
             "vehicle_roll_gradient_deg_per_g: %.10g\n"
             "vehicle_roll_freq_hz: %.10g\n"
             "vehicle_roll_damping: %.10g\n"
             "vehicle_pitch_gradient_deg_per_g: %.10g\n"
             "vehicle_pitch_freq_hz: %.10g\n"
             "vehicle_pitch_damping: %.10g\n"
             "model_note: see trajectories/README.md, Vehicle model\n",
             m->name, source_name(m), m->fs_hz, m->duration_s, m->v0_mps,
             m->heading_rad / INS_RAD_PER_DEG, m->grade_rad / INS_RAD_PER_DEG,
             m->bank_rad / INS_RAD_PER_DEG, lateral_names[m->lateral], v->mass_kg,
             v->yaw_inertia_kgm2, v->cg_to_front_m, v->cg_to_rear_m, v->cf_n_per_rad,
             v->cr_n_per_rad, vm->understeer_rad_per_mps2 * per_g, v->steering_ratio,
             v->roll_gradient_rad_per_mps2 * per_g, v->roll_freq_hz, v->roll_damping,
             v->pitch_gradient_rad_per_mps2 * per_g, v->pitch_freq_hz, v->pitch_damping);
}

ins_status traj_generate_maneuver(const traj_maneuver *m, traj **out, ins_err *err)
{
    size_t n = 0;
    ins_status st = check_maneuver(m, &n, err);
    if (st != INS_OK) {
        return st;
    }
    veh_model vm;
    memset(&vm, 0, sizeof vm);
    vm.man = m;
    build_profile(&vm.speed, m->v0_mps, m->accel, m->n_accel);
    build_profile(&vm.steer, 0.0, m->steer, m->lateral == TRAJ_LATERAL_STEERING ? m->n_steer : 0);
    vm.wheelbase_m = m->vehicle.cg_to_front_m + m->vehicle.cg_to_rear_m;
    vm.understeer_rad_per_mps2 = traj_vehicle_understeer(&m->vehicle);
    const double plane[3] = {m->bank_rad, m->grade_rad, m->heading_rad};
    ins_dcm_from_euler(plane, vm.c_plane);
    vm.tilted = m->grade_rad != 0.0 || m->bank_rad != 0.0;
    vm.n_grid = (n - 1) * VEH_GRID_PER_SAMPLE + 1;
    vm.h_s = 1.0 / (m->fs_hz * VEH_GRID_PER_SAMPLE);
    vm.q = malloc(vm.n_grid * N_Q * 3 * sizeof(double));
    traj *tr = traj_alloc(n);
    if (vm.q == NULL || tr == NULL) {
        free(vm.q);
        traj_free(tr);
        ins_err_set(err, "traj_generate_maneuver: out of memory for %zu samples", n);
        return INS_ERR_NOMEM;
    }
    st = integrate(&vm, err);
    if (st == INS_OK) {
        const double p0[3] = {0.0, 0.0, 0.0};
        traj_gen_sample(&model_vehicle, &vm, 0.0, m->fs_hz, p0, m->g_mps2, tr);
        snprintf(tr->generator, sizeof tr->generator, "strapsim traj_generate_maneuver (%s)",
                 model_vehicle.name);
        write_notes(m, &vm, tr->notes, sizeof tr->notes);
        tr->has_origin = m->has_origin;
        tr->origin_lat_deg = m->origin_lat_deg;
        tr->origin_lon_deg = m->origin_lon_deg;
        tr->origin_h_m = m->origin_h_m;
        /* the maneuver has a vehicle: its true odometry as columns (traj_odo.h) */
        const traj_odo_geometry g = {m->vehicle.cg_to_front_m, m->vehicle.cg_to_rear_m,
                                     m->vehicle.steering_ratio};
        st = traj_odo_attach(tr, &g, err);
    }
    if (st == INS_OK) {
        *out = tr;
    } else {
        traj_free(tr);
    }
    free(vm.q);
    return st;
}
