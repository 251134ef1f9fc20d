/* ekf.c - navigation mode ekf (see mc_ekf.h and doc/ekf.md): its row mc_mode_ekf. */
#include "mc_ekf.h"

#include <stdio.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ins_initial.h"
#include "ins_noise_kinds.h"
#include "ins_odo_kinds.h"
#include "ins_outfile.h"
#include "ins_units.h"
#include "mc_stats.h"
#include "traj_maneuver.h"

/* The ekf's own σ beside the spread and its NEES (doc/ekf.md). */
#define EKF_FILE "ekf_consistency.csv"

static void ekf_fini(void *state);

/*
 * The random-constant bias 1σ per Allan floor σ_BIS that stands for the 1/f residual the
 * generator leaves after the pre-period mean (doc/ekf.md "Why these defaults", 1): above the
 * seed's constant equivalent 1/0.664 = 1.51 (seed eqs 2.21, A.42), the value whose exact NEES
 * (the covariance analysis, tests/test_ekf_nees_exact.c) lies inside the band over the
 * straight braking of both stops with the NHC noise of nhc_tuning, the tick state and the gyro
 * bias's walk below: 1.6 left the in-lane stop's 4 .. 9 s at 2.13 .. 2.18 (overconfident), 1.8
 * its end at 1.83 (conservative); without the walk 1.8 was the value (1.6: the straights at
 * 2.16 .. 2.27). The window mean's exact factor, 1.71 for 10 s and 1.59 for 20 s after 180 s,
 * goes the other way.
 */
#define EKF_BIAS_PER_BIS 1.7

/*
 * The gyro bias's random walk per Allan floor σ_BIS (1/√s): the 1/f bias wanders within the
 * stop (two consecutive τ-means of a flat Allan deviation differ by √2·σ_BIS/0.664 = 2.1·σ_BIS
 * at any τ; 0.5·σ_BIS/√s makes 1.3·σ_BIS at τ = 10 s), and a filter whose bias is a constant
 * over the stop learns it at the standstill for the whole of it: without the walk the
 * shoulder's 20 s was at 2.29 (exact, overconfident along, 1.12 × the filter's 1σ), with 0.3 at
 * 2.25, 0.5 1.97, 0.7 1.79 (with EKF_BIAS_PER_BIS 1.7). The accelerometer's walk moved it less
 * (0.5: 2.21) and is not carried.
 */
#define EKF_GYRO_BIAS_RW_PER_BIS 0.5

/*
 * The defaults of the filter's error models, by how it treats the braking slip of the rear
 * wheel: it predicts it from its own longitudinal acceleration (mode ekf without an ABS cycle,
 * ins_ekf_tuning.slip_model; doc/ekf.md "The braking slip"), or the scale factor absorbs it
 * (mode ekf_gnss, and a scene whose ABS cycle the filter has no model of). The values of the
 * second are those measured above and in doc/ekf.md "Why these defaults"; those of the first
 * from the exact NEES of both shipped stops ("The braking slip").
 */
typedef struct ekf_defaults {
    double bias_per_bis;    /* the bias 1σ per Allan floor σ_BIS (1) */
    double gyro_rw_per_bis; /* the gyro bias's walk per σ_BIS (1/√s) */
    double speed_floor_mps; /* the wheel speed's white floor (m/s) */
    double slip_allow;      /* the scale factor's prior beside the radius error (1) */
    double sf_rw_rts;       /* the scale factor's walk (1/√s) */
    double vel_floor_mps;   /* the initial velocity's floor (m/s) */
} ekf_defaults;

static const ekf_defaults ekf_slip_absorbed = {
    EKF_BIAS_PER_BIS, EKF_GYRO_BIAS_RW_PER_BIS, 0.01, 0.02, 0.01, 1e-3};

/* with the slip predicted: neither the 1 %/√s walk nor its 2 % prior (0.1 % keeps P0 positive
 * definite without a radius error), a floor of 5 mm/s for what the prediction leaves (the
 * speed window's mean against one sample's acceleration, the heading frame's ψ̇·v_y), and the
 * bias model that the walk's conservatism had balanced */
static const ekf_defaults ekf_slip_modelled = {1.8, 0.2, 0.005, 1e-3, 0.0, 2e-4};

/* The defaults of the scene's filter (ekf_defaults). */
static const ekf_defaults *defaults_of(const mc_scene *scene)
{
    const int models = scene->nav_mode == MC_NAV_EKF && !(scene->odo.abs_threshold > 0.0);
    return models ? &ekf_slip_modelled : &ekf_slip_absorbed;
}

/* The least NHC 1σ (m/s): R stays positive for an IMU without white gyro noise (the HG9900 of
 * the library has 12 µm/s through the lever arm at 200 Hz). */
#define EKF_NHC_MIN_MPS 1e-4

/* The NHC 1σ of mode ekf_gnss (m/s), the floor before the derivation of nhc_tuning: with that
 * one the drive's 9-state NEES at 120 s fell from 7.43 to 7.21 with the DGNSS preset, below its
 * band (tests/test_gnss_mode.c, 60 iterations), so the drive keeps it. */
#define EKF_GNSS_NHC_MPS 0.02

/* The window of the slip term's yaw rate (s): the shipped car's rear side slip follows the
 * steady-state formula about 0.1 s late (its zero crossings 0.10 .. 0.13 s after the yaw
 * rate's in the shoulder stop's lane change); over 0.2 s the largest interval mean bounds the
 * truth's slip at every sample (doc/ekf.md "Why these defaults" 2). */
#define EKF_SLIP_LAG_S 0.2

/* given (> 0) or the default */
static double or_default(double given, double dflt)
{
    return given > 0.0 ? given : dflt;
}

/* the largest of an IMU kind's three axes (SI) */
static double max_axis(const mc_scene *sc, int sensor, int kind)
{
    const double *v = sc->imu.value[sensor][kind];
    return fmax(v[0], fmax(v[1], v[2]));
}

/*
 * The residual biases of the hand-over (initial:, ins_init_cov_lin_full) in P0: the filter
 * starts from a zero bias estimate, so its bias error is the residual b itself and its
 * navigation error (truth − estimate) is −δx0: the bias block gains Cov(b), the cross block
 * −Cov(δx0, b) (none for a group whose p0_* key replaces its rows).
 */
_Static_assert((int)INS_EKF_BG == (int)INS_INIT_NX && (int)INS_EKF_BA == (int)INS_INIT_NX + 3,
               "the EKF bias states follow the hand-over order");
static void add_residual_bias(const mc_scene *scene, double yaw0_rad, const double key[3],
                              double *p0)
{
    double full[INS_INIT_NF * INS_INIT_NF];
    ins_init_cov_lin_full(&scene->initial, yaw0_rad, full);
    for (int i = 0; i < INS_INIT_NB; ++i) {
        const int r = INS_INIT_NX + i; /* INS_EKF_BG + i: gyro x, y, z, then accel */
        for (int j = 0; j < INS_INIT_NB; ++j) {
            p0[INS_EKF_NX * r + INS_INIT_NX + j] += full[INS_INIT_NF * r + INS_INIT_NX + j];
        }
        for (int j = 0; j < INS_INIT_NX; ++j) {
            const double c = key[j / 3] > 0.0 ? 0.0 : -full[INS_INIT_NF * j + r];
            p0[INS_EKF_NX * r + j] = p0[INS_EKF_NX * j + r] = c;
        }
    }
}

/* P0: the scene's initial covariance plus a floor, or the keys where given, and the sensors */
static void initial_cov(const mc_scene *scene, double yaw0_rad, const double key[3],
                        const double sensors[7], double *p0)
{
    const double floor_sigma[3] = {2e-4, defaults_of(scene)->vel_floor_mps, 1e-5};
    double pin[81] = {0};
    if (scene->initial.on) {
        ins_init_cov_lin(&scene->initial, yaw0_rad, pin);
    }
    /* the floor (0.2 mm, the velocity's of ekf_defaults, 1e-5 rad) keeps P0 positive definite
     * for a scene without an initial error: 1 mm of position made the first second conservative
     * (NEES 0.89 at 1 s); with the slip predicted, 1 mm/s of velocity left the stops' along
     * error 6 % conservative throughout, so 0.2 mm/s (doc/ekf.md "The braking slip"; the
     * matched scene of tests/test_ekf_mode.c, whose drive has a systematic along error, keeps
     * 1 mm/s as a key) */
    memset(p0, 0, INS_EKF_NX * INS_EKF_NX * sizeof *p0);
    for (int i = 0; i < 9; ++i) {
        const int g = i / 3;
        for (int j = 0; j < 9; ++j) {
            /* a group's key replaces its rows and columns, so P0 stays symmetric */
            const int replaced = key[g] > 0.0 || key[j / 3] > 0.0;
            p0[INS_EKF_NX * i + j] = replaced ? 0.0 : pin[9 * i + j];
        }
        const double s = key[g] > 0.0 ? key[g] : floor_sigma[g];
        p0[INS_EKF_NX * i + i] += s * s;
    }
    for (int i = 0; i < 7; ++i) {
        p0[INS_EKF_NX * (9 + i) + 9 + i] = sensors[i] * sensors[i];
    }
    if (scene->initial.on && scene->initial.bias_on) {
        add_residual_bias(scene, yaw0_rad, key, p0);
    }
}

/*
 * The rear side-slip gain m·a/(L·C_r) of the linear single-track car (ins_ekf.h): the
 * odometry's mass and geometry, the rear cornering stiffness of the shipped car
 * (traj_vehicle_mid_size, the car the odometry's geometry defaults to).
 */
static double rear_slip_gain_s2pm(const ins_odo_model *o)
{
    traj_vehicle v;
    traj_vehicle_mid_size(&v);
    const double wheelbase_m = o->cg_to_front_m + o->cg_to_rear_m;
    return o->mass_kg * o->cg_to_front_m / (wheelbase_m * v.cr_n_per_rad);
}

/*
 * The bias model: the 1/f bias instability over the window as a random constant of
 * bias_per_bis·σ_BIS (ekf_defaults; the ekf: keys where given; 1e-7 rad/s, 1e-6 m/s² when the
 * scene has none: P0 must be positive definite) into *bg_radps, *ba_mps2, and the gyro's random
 * walk (gyro_rw_per_bis·σ_BIS per √s when derived).
 */
static void bias_model(const mc_scene *scene, ins_ekf_tuning *t, double *bg_radps, double *ba_mps2)
{
    const double bis_g = max_axis(scene, INS_SENSOR_GYRO, INS_KIND_BIS);
    const double bis_a = max_axis(scene, INS_SENSOR_ACCEL, INS_KIND_BIS);
    const ekf_defaults *d = defaults_of(scene);
    *bg_radps = or_default(scene->ekf.gyro_bias_sigma_radps, fmax(bis_g * d->bias_per_bis, 1e-7));
    *ba_mps2 = or_default(scene->ekf.accel_bias_sigma_mps2, fmax(bis_a * d->bias_per_bis, 1e-6));
    /* the walk scales with the bias 1σ, so that the ekf: key carries it (a budget row's scene
     * with the whole scene's tuning as keys is the same filter, tests/test_ekf_budget.c); none
     * on the floor of a scene without bias instability */
    const int walks = scene->ekf.gyro_bias_sigma_radps > 0.0 || bis_g > 0.0;
    for (int a = 0; a < 3; ++a) {
        t->gyro_bias_rw_radps_rts[a] =
            walks ? d->gyro_rw_per_bis / d->bias_per_bis * *bg_radps : 0.0;
    }
}

/*
 * The NHC's noise from the scene (doc/ekf.md "Why these defaults" 3). On the generated road the
 * heading-frame constraints are exact in the truth but for the rear side slip; what the filter's
 * lateral prediction v_y + ω̂_z·l_x carries is the white gyro noise of the update's sample through
 * the lever arm, |l_x|·ARW_z·√fs (1.85 mm/s for the seed IMU at 200 Hz), at least
 * EKF_NHC_MIN_MPS. The slip is its own term, c·v̂_x²·|ω̂_z| in quadrature, with ω̂_z the largest
 * interval mean of the last EKF_SLIP_LAG_S (the truth's slip follows the yaw rate late).
 */
static void nhc_tuning(const mc_scene *scene, double dt_s, double redundancy_sqrt,
                       ins_ekf_tuning *t)
{
    const ins_odo_model *o = &scene->odo;
    const double arw_z_rad_rts =
        scene->imu.value[INS_SENSOR_GYRO][INS_KIND_WHITE][2] / redundancy_sqrt;
    const double white_mps = o->cg_to_rear_m * arw_z_rad_rts / sqrt(dt_s);
    const double derived_mps =
        scene->nav_mode == MC_NAV_EKF_GNSS ? EKF_GNSS_NHC_MPS : fmax(white_mps, EKF_NHC_MIN_MPS);
    t->nhc_sigma_mps = or_default(scene->ekf.nhc_sigma_mps, derived_mps);
    t->nhc_slip_gain_s2pm = rear_slip_gain_s2pm(o);
    t->nhc_slip_lag_samples = (size_t)floor(EKF_SLIP_LAG_S / dt_s + 0.5);
    /* three 1σ of the white gyro noise's mean over one update interval */
    t->nhc_slip_floor_radps = 3.0 * arw_z_rad_rts / sqrt((double)t->update_stride * dt_s);
}

/*
 * The IMU's signal-proportional terms (scale factor, misalignment, g-sensitivity and their
 * fixed forms, the 1/f scale-factor instability), which the filter does not estimate: their 1σ
 * per unit of the signal each scales (ins_noise_kind_signal's axis), into input_rel_sigma, in
 * quadrature where several act on one pair. A fixed value is one unit's unknown constant to
 * the filter: its magnitude. Independent terms are averaged over the redundant copies. The
 * nonlinearity (quadratic in the signal) is not carried.
 */
static void input_errors(const mc_scene *scene, ins_ekf_tuning *t)
{
    const double copies = (double)(scene->imu.redundancy > 1 ? scene->imu.redundancy : 1);
    double var[6][6] = {{0}};
    for (int k = 0; k < INS_N_KINDS; ++k) {
        const ins_noise_kind *kind = &ins_noise_kinds[k];
        if (!kind->uses_signal || kind->output_stage || kind->gen == NULL || k == INS_KIND_NONLIN ||
            k == INS_KIND_NONLIN_FIXED) {
            continue;
        }
        for (int s = 0; s < INS_N_SENSORS; ++s) {
            for (int a = 0; a < 3; ++a) {
                const double v = scene->imu.value[s][k][a];
                const int from = kind->signal_accel ? INS_SENSOR_ACCEL : s;
                const int j = 3 * from + (int)((unsigned)a + kind->signal_shift) % 3;
                var[3 * s + a][j] += v * v / (kind->shared ? 1.0 : copies);
            }
        }
    }
    for (int i = 0; i < 6; ++i) {
        for (int j = 0; j < 6; ++j) {
            t->input_rel_sigma[i][j] = sqrt(var[i][j]);
        }
    }
}

/* INS_OK, or INS_ERR_INPUT naming the first ekf: 1-sigma key whose variance underflows (the
 * scene reader refuses it at its line; a scene made in memory comes here). */
static ins_status sigmas_representable(const mc_scene *scene, ins_err *err)
{
    const char *key = NULL;
    double value = 0.0, least = 0.0;
    if (!mc_ekf_sigma_underflow(&scene->ekf, &key, &value, &least)) {
        return INS_OK;
    }
    ins_err_set(err,
                "%s: ekf.%s = %g: its variance underflows to 0, so the filter's initial "
                "covariance is singular (expected at least %.3g)",
                scene->path, key, value, least);
    return INS_ERR_INPUT;
}

/* INS_ERR_INPUT when a rate hz (Hz) of the scene, named by key in the message, is above the
 * trajectory's 1/dt_s (1e-9 relative allows the rounding of a rate given as the IMU's). */
static ins_status rate_at_most_imu(const mc_scene *scene, const char *key, double hz, double dt_s,
                                   ins_err *err)
{
    if (hz * dt_s > 1.0 + 1e-9) {
        ins_err_set(err,
                    "%s: %s %g is above the trajectory's rate %g Hz (expected at most the IMU "
                    "rate)",
                    scene->path, key, hz, 1.0 / dt_s);
        return INS_ERR_INPUT;
    }
    return INS_OK;
}

/*
 * The samples per covariance propagation (ins_ekf.h, propagate_stride) of ekf.propagate_hz;
 * not given: every sample, but MC_EKF_GNSS_PROPAGATE_HZ in mode ekf_gnss (doc/gnss.md "Cost").
 * At most the update stride: P reaches every update anyway, so a lower rate has the update
 * rate's effect. INS_ERR_INPUT when the key is above the IMU rate.
 */
static ins_status propagate_stride(const mc_scene *scene, double dt_s, ins_ekf_tuning *t,
                                   ins_err *err)
{
    const double given = scene->ekf.propagate_hz;
    if (rate_at_most_imu(scene, "ekf.propagate_hz =", given, dt_s, err) != INS_OK) {
        return INS_ERR_INPUT;
    }
    const double hz = given > 0.0                          ? given
                      : scene->nav_mode == MC_NAV_EKF_GNSS ? MC_EKF_GNSS_PROPAGATE_HZ
                                                           : 0.0;
    t->propagate_stride = 1;
    if (hz > 0.0) {
        const double m = floor(1.0 / (hz * dt_s) + 0.5);
        t->propagate_stride =
            m < (double)t->update_stride ? (size_t)fmax(m, 1.0) : t->update_stride;
    }
    return INS_OK;
}

/*
 * The wheel speed's default variance per update (m²/s²) from the odometry kinds' 1σ
 * (ins_odo_kinds.h), and the tick (t->tick_m) whose rounding the filter carries: the white
 * per-interval noise averaged over the update span and the white floor of ekf_defaults; the ticks'
 * rounding (uniform, tick/√12 at each count) is the filter's state in mode ekf (ins_ekf.h,
 * INS_EKF_TICK: it telescopes over the windows), in ekf_gnss the difference of two counts over the
 * span, as white noise. t->update_stride set.
 */
static double speed_variance(const mc_scene *scene, double dt_s, ins_ekf_tuning *t)
{
    const ins_odo_model *o = &scene->odo;
    const double span_s = (double)t->update_stride * dt_s;
    const double floor_mps = defaults_of(scene)->speed_floor_mps;
    const double noise_mps = ins_odo_kinds[INS_ODO_KIND_SPEED_NOISE].term(o);
    const double tick_q_m = ins_odo_kinds[INS_ODO_KIND_TICKS].term(o);
    const double tick_m =
        o->ticks_per_rev > 0 ? 2.0 * INS_PI * o->wheel_radius_m / o->ticks_per_rev : 0.0;
    t->tick_m = scene->nav_mode == MC_NAV_EKF ? tick_m : 0.0;
    return noise_mps * noise_mps / (double)t->update_stride +
           (t->tick_m > 0.0 ? 0.0 : 2.0 * tick_q_m * tick_q_m / (span_s * span_s)) +
           floor_mps * floor_mps;
}

ins_status mc_ekf_tuning(const mc_scene *scene, double dt_s, double yaw0_rad,
                         double p0[INS_EKF_NX * INS_EKF_NX], ins_ekf_tuning *t, ins_err *err)
{
    const mc_ekf_keys *k = &scene->ekf;
    const ins_odo_model *o = &scene->odo;
    ins_ekf_tuning_init(t);
    const double red = sqrt((double)(scene->imu.redundancy > 0 ? scene->imu.redundancy : 1));
    for (int a = 0; a < 3; ++a) {
        t->gyro_arw_rad_rts[a] = scene->imu.value[INS_SENSOR_GYRO][INS_KIND_WHITE][a] / red;
        t->accel_vrw_mps_rts[a] = scene->imu.value[INS_SENSOR_ACCEL][INS_KIND_WHITE][a] / red;
    }
    const double rate_hz = or_default(k->update_rate_hz, 10.0);
    if (rate_at_most_imu(scene, "ekf: update_rate_hz", rate_hz, dt_s, err) != INS_OK) {
        return INS_ERR_INPUT;
    }
    /* no trajectory holds 1e9 samples (mc_limits): a longer interval never updates, and its
     * count would not fit a size_t */
    if (1.0 / (rate_hz * dt_s) > 1e9) {
        ins_err_set(err,
                    "%s: ekf.update_rate_hz = %g: one update every %g s, the filter would never "
                    "update (expected at least one update in the trajectory)",
                    scene->path, rate_hz, 1.0 / rate_hz);
        return INS_ERR_INPUT;
    }
    ins_status st = sigmas_representable(scene, err);
    if (st != INS_OK) {
        return st;
    }
    /* an even number of samples per update: the interval speed is centred on the update */
    size_t m = (size_t)floor(1.0 / (rate_hz * dt_s) + 0.5);
    if (m > 1 && m % 2 != 0) {
        --m;
    }
    t->update_stride = m < 1 ? 1 : m;
    st = propagate_stride(scene, dt_s, t, err);
    if (st != INS_OK) {
        return st;
    }
    const double sp2 = speed_variance(scene, dt_s, t);
    t->speed_sigma_mps = or_default(k->speed_sigma_mps, sqrt(sp2));
    double bg = 0.0, ba = 0.0;
    bias_model(scene, t, &bg, &ba);
    /* the radius error and, where the state absorbs the braking slip, an allowance of 2 % for
       it and a walk of 1 %/√s (the slip follows the braking) */
    const ekf_defaults *d = defaults_of(scene);
    const double radius = ins_odo_kinds[INS_ODO_KIND_RADIUS].term(o);
    const double sf = or_default(k->scale_sigma, hypot(radius, d->slip_allow));
    t->sf_rw_rts = or_default(k->scale_rw_rts, d->sf_rw_rts);
    const double keys[3] = {k->p0_pos_m, k->p0_vel_mps, k->p0_att_rad};
    const double sensors[7] = {bg, bg, bg, ba, ba, ba, sf};
    initial_cov(scene, yaw0_rad, keys, sensors, p0);
    t->p0_full = p0;
    for (int i = 0; i < INS_EKF_NX; ++i) {
        t->p0_sigma[i] = sqrt(p0[INS_EKF_NX * i + i]);
    }
    input_errors(scene, t);
    nhc_tuning(scene, dt_s, red, t);
    t->frame = INS_EKF_FRAME_HEADING;
    t->lever_rear_axle_b_m[0] = -o->cg_to_rear_m;
    t->lever_rear_axle_b_m[2] = o->cg_height_m - o->wheel_radius_m;
    return ins_ekf_tuning_check(t, err);
}

typedef struct ekf_state {
    mc_ekf_core c;
} ekf_state;

ins_status mc_ekf_nav_tuning(const mc_scene *scene, const traj_nav_input *nav,
                             double p0[INS_EKF_NX * INS_EKF_NX], ins_ekf_tuning *t, ins_err *err)
{
    ins_status st = mc_ekf_tuning(scene, nav->dt_s, nav->x0.att_rad[2], p0, t, err);
    if (st == INS_OK) {
        const double grav_n_mps2[3] = {0.0, 0.0, nav->g_mps2};
        ins_imu_rest(nav->x0.att_rad, grav_n_mps2, t->input_ref, t->input_ref + 3);
        if (defaults_of(scene) == &ekf_slip_modelled && scene->odo.slip_stiffness > 0.0) {
            t->slip_model = &scene->odo;
            t->slip_g_mps2 = nav->g_mps2;
        }
    }
    return st;
}

ins_status mc_ekf_core_init(const mc_mode_setup *s, mc_ekf_core *c, const char *mode, ins_err *err)
{
    if (c != NULL) {
        c->speed = malloc(s->nav->n * sizeof *c->speed);
    }
    if (c == NULL || c->speed == NULL) {
        ins_err_set(err, "out of memory for the %s of %zu samples", mode, s->nav->n);
        return INS_ERR_NOMEM;
    }
    return mc_ekf_nav_tuning(s->scene, s->nav, c->p0, &c->tuning, err);
}

static ins_status ekf_init(const mc_mode_setup *s, void **state, ins_err *err)
{
    ekf_state *e = calloc(1, sizeof *e);
    ins_status st = mc_ekf_core_init(s, e != NULL ? &e->c : NULL, "ekf", err);
    /* the first update, at sample M, averages the speeds up to M + M/2 (update_speeds) */
    const size_t m = st == INS_OK ? e->c.tuning.update_stride : 0;
    if (st == INS_OK && s->nav->n > 0 && m + m / 2 > s->nav->n - 1) {
        const double window_s = (double)(s->nav->n - 1) * s->nav->dt_s;
        const double rate_hz = or_default(s->scene->ekf.update_rate_hz, 10.0);
        ins_err_set(err,
                    "%s: ekf.update_rate_hz = %g: one update every %g s, the filter would not "
                    "update once in the trajectory's %g s (expected update_rate_hz >= %.3g)",
                    s->scene->path, rate_hz, (double)m * s->nav->dt_s, window_s, 1.5 / window_s);
        st = INS_ERR_INPUT;
    }
    if (st != INS_OK) {
        ekf_fini(e);
        return st;
    }
    *state = e;
    return INS_OK;
}

static void ekf_fini(void *state)
{
    ekf_state *e = state;
    if (e != NULL) {
        free(e->c.speed);
        free(e);
    }
}

void mc_ekf_update_speeds(const ins_odo_meas *odo, size_t n, size_t m, double *speed)
{
    const double *iv = odo->interval_mps[INS_ODO_REAR];
    const size_t h = m / 2;
    for (size_t j = 0; j < n; ++j) {
        speed[j] = NAN;
        if (m == 1) {
            speed[j] = j > 0 ? iv[j] : NAN;
            continue;
        }
        if (j % m != 0 || j < h || j + h >= n) {
            continue;
        }
        double sum = 0.0;
        for (size_t i = j - h + 1; i <= j + h; ++i) {
            sum += iv[i];
        }
        speed[j] = sum / (double)m;
    }
}

void mc_ekf_update_speed_weights(const double *w_speed, size_t len, size_t n, size_t m,
                                 double *w_interval)
{
    const size_t h = m / 2;
    memset(w_interval, 0, n * sizeof *w_interval);
    for (size_t j = 0; j < len && j < n; ++j) {
        if (m == 1) {
            w_interval[j] += j > 0 ? w_speed[j] : 0.0;
            continue;
        }
        if (j % m != 0 || j < h || j + h >= n) {
            continue;
        }
        for (size_t i = j - h + 1; i <= j + h; ++i) {
            w_interval[i] += w_speed[j] / (double)m;
        }
    }
}

typedef struct sample_ctx {
    const mc_mode_setup *s;
    double *pos_n_m;
    double *extra;
} sample_ctx;

void mc_ekf_sample_extra(const traj *tr, size_t k, const ins_ekf_sample *smp, double *x)
{
    const double *tp = tr->p_n_m + 3 * k;
    const double e[2] = {smp->x.p_n_m[0] - tp[0], smp->x.p_n_m[1] - tp[1]};
    const unsigned idx[2] = {INS_EKF_POS, INS_EKF_POS + 1};
    const double *p = smp->p;
    const double psi = tr->att_rad[3 * k + 2], cy = cos(psi), sy = sin(psi);
    const double pnn = p[0], pne = p[1], pee = p[INS_EKF_NX + 1];
    x[MC_EKF_X_NEES] = ins_ekf_nees(p, INS_EKF_NX, idx, 2, e);
    x[MC_EKF_X_VAR_ALONG] = cy * cy * pnn + 2.0 * cy * sy * pne + sy * sy * pee;
    x[MC_EKF_X_VAR_CROSS] = sy * sy * pnn - 2.0 * cy * sy * pne + cy * cy * pee;
}

static void on_sample(void *ctx, size_t k, const ins_ekf_sample *smp)
{
    const sample_ctx *c = ctx;
    memcpy(c->pos_n_m + 3 * k, smp->x.p_n_m, 3 * sizeof(double));
    mc_ekf_sample_extra(c->s->tr, k, smp, c->extra + MC_EKF_N_EXTRA * k);
}

static ins_status ekf_run(void *state, const mc_mode_setup *s, const mc_mode_iter *it,
                          double *pos_n_m, double *extra, ins_err *err)
{
    ekf_state *e = state;
    const size_t n = s->nav->n;
    mc_ekf_update_speeds(it->odo, n, e->c.tuning.update_stride, e->c.speed);
    ins_strapdown_cfg cfg;
    traj_nav_strapdown_cfg(s->nav, 1, &cfg);
    sample_ctx c = {s, pos_n_m, extra};
    const ins_ekf_out out = {.on_sample = on_sample, .ctx = &c};
    return ins_ekf_run(&e->c.tuning, &cfg, it->x0, n, it->gyro_radps, it->fsp_mps2, e->c.speed,
                       &out, err);
}

static ins_status ekf_write(const mc_acc *acc, double t0_s, double dt_s, const char *dir,
                            ins_err *err)
{
    size_t n = 0, nc = 0;
    mc_acc_shape(acc, &n, &nc);
    const size_t x0 = nc - MC_EKF_N_EXTRA; /* the extra channels follow the errors' (and cv's) */
    if (nc < MC_N_CHAN + MC_EKF_N_EXTRA) {
        ins_err_set(err, "ekf_consistency.csv: the accumulator has no ekf channels");
        return INS_ERR_INPUT;
    }
    const double iters = (double)mc_acc_count(acc);
    const double lo = mc_chisq_quantile(0.025, 2.0 * iters) / iters;
    const double hi = mc_chisq_quantile(0.975, 2.0 * iters) / iters;
    ins_outfile o;
    ins_status st = ins_outfile_open(&o, dir, EKF_FILE, err);
    if (st != INS_OK) {
        return st;
    }
    ins_outfile_printf(&o, "t_s,sigma_along_mc_m,sigma_cross_mc_m,sigma_along_ekf_m,"
                           "sigma_cross_ekf_m,nees_h_mean,nees_h_lo95,nees_h_hi95\n");
    for (size_t k = 0; k < n; ++k) {
        ins_outfile_printf(&o, "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", t0_s + (double)k * dt_s,
                           mc_acc_sigma(acc, k, MC_CHAN_ALONG), mc_acc_sigma(acc, k, MC_CHAN_CROSS),
                           sqrt(mc_acc_mean(acc, k, x0 + MC_EKF_X_VAR_ALONG)),
                           sqrt(mc_acc_mean(acc, k, x0 + MC_EKF_X_VAR_CROSS)),
                           mc_acc_mean(acc, k, x0 + MC_EKF_X_NEES), lo, hi);
    }
    st = ins_outfile_close(&o, err);
    if (st == INS_OK) {
        st = ins_outfile_commit(&o, err);
    }
    ins_outfile_discard(&o);
    return st;
}

const char *mc_nees_verdict(double nees, long iterations, char *buf, size_t size)
{
    const double n = (double)iterations;
    if (!isfinite(nees) || iterations < 1) {
        snprintf(buf, size, "- (not computed)");
        return buf;
    }
    const double lo = mc_chisq_quantile(0.025, 2.0 * n) / n;
    const double hi = mc_chisq_quantile(0.975, 2.0 * n) / n;
    const char *where = nees > hi   ? "INCONSISTENT: above"
                        : nees < lo ? "INCONSISTENT: below"
                                    : "consistent: inside";
    const char *why = nees > hi   ? ": the filter's covariance is too small (overconfident)"
                      : nees < lo ? ": the filter's covariance is too large (pessimistic)"
                                  : "";
    snprintf(buf, size, "%.3f, %s the 95 %% band %.3f .. %.3f for %ld iterations (d = 2)%s", nees,
             where, lo, hi, iterations, why);
    return buf;
}

void mc_nees_extremes(const mc_acc *acc, size_t *lowest, size_t *highest)
{
    size_t n = 0, nc = 0;
    mc_acc_shape(acc, &n, &nc);
    const size_t x0 = nc - MC_EKF_N_EXTRA; /* the extra channels follow the errors' (and cv's) */
    *lowest = *highest = n;
    for (size_t k = 1; k < n; ++k) {
        const double nees = mc_acc_mean(acc, k, x0 + MC_EKF_X_NEES);
        if (!isfinite(nees)) {
            continue;
        }
        if (*lowest == n || nees < mc_acc_mean(acc, *lowest, x0 + MC_EKF_X_NEES)) {
            *lowest = k;
        }
        if (*highest == n || nees > mc_acc_mean(acc, *highest, x0 + MC_EKF_X_NEES)) {
            *highest = k;
        }
    }
}

const char *mc_nees_lines(const mc_acc *acc, double t0_s, double dt_s, char *buf, size_t size)
{
    size_t n = 0, nc = 0, lowest = 0, highest = 0;
    mc_acc_shape(acc, &n, &nc);
    const size_t x0 = nc - MC_EKF_N_EXTRA; /* the extra channels follow the errors' (and cv's) */
    mc_nees_extremes(acc, &lowest, &highest);
    const long iters = mc_acc_count(acc);
    char v[256];
    mc_nees_verdict(n > 0 ? mc_acc_mean(acc, n - 1, x0 + MC_EKF_X_NEES) : NAN, iters, v, sizeof v);
    int used = snprintf(buf, size, "ekf: horizontal-position NEES at the end %s\n", v);
    const size_t at[2] = {highest, lowest};
    static const char *const what[2] = {"highest", "lowest"};
    for (int i = 0; i < 2 && at[i] < n && used >= 0 && (size_t)used < size; ++i) {
        mc_nees_verdict(mc_acc_mean(acc, at[i], x0 + MC_EKF_X_NEES), iters, v, sizeof v);
        used += snprintf(buf + used, size - (size_t)used,
                         "ekf: horizontal-position NEES at its %s, t = %.3f s: %s\n", what[i],
                         t0_s + (double)at[i] * dt_s, v);
    }
    return buf;
}

/* After the run's table: the NEES at the end and at its worst against the band, the
 * filter's own 1σ. */
static void ekf_notes(const mc_result *res, double t0_s, double dt_s, char *buf, size_t len)
{
    size_t n = 0, nc = 0;
    mc_acc_shape(res->acc, &n, &nc);
    const size_t x0 = nc - MC_EKF_N_EXTRA; /* the extra channels follow the errors' (and cv's) */
    char lines[768];
    (void)snprintf(buf, len,
                   "%sekf: filter 1-sigma at the end along %.3g m cross %.3g m (" EKF_FILE
                   ": NEES over time)\n%s",
                   mc_nees_lines(res->acc, t0_s, dt_s, lines, sizeof lines),
                   sqrt(mc_acc_mean(res->acc, n - 1, x0 + MC_EKF_X_VAR_ALONG)),
                   sqrt(mc_acc_mean(res->acc, n - 1, x0 + MC_EKF_X_VAR_CROSS)),
                   res->stats.cv ? "" : "note: navigation mode ekf (no control variate)\n");
}

const mc_mode mc_mode_ekf = {
    .name = "ekf",
    .id = MC_NAV_EKF,
    .closed_form_note = "none for the ekf (its own 1 sigma: ekf_consistency.csv)",
    .needs = MC_NEEDS_IMU | MC_NEEDS_ODO,
    .flags = MC_MODE_CV | MC_MODE_COVARIANCE,
    .n_extra = MC_EKF_N_EXTRA,
    .lanes = &mc_step_lanes,
    .init = ekf_init,
    .run = ekf_run,
    .fini = ekf_fini,
    .no_linear_note = "the filter is not linear in its inputs' errors; strapsim budget gives its "
                      "per-source Monte Carlo",
    .no_linear_refusal = "the filter is not linear in its inputs' errors (expected a free_inertial "
                         "or dead_reckoning scene; the ekf's per-term budget, a Monte Carlo per "
                         "source, is strapsim budget; the filter's own covariance is "
                         "ekf_consistency.csv of strapsim run)",
    .extra_file = EKF_FILE,
    .write_extra = ekf_write,
    .notes = ekf_notes,
    .cv_new = mc_ekf_cv_new,
    .cv_free = mc_ekf_cv_free,
    .cv_run = mc_ekf_cv_run,
};
