/*
 * mc_closed_form.c - the closed-form σ of a scene's position error per
 * channel (see mc_closed_form.h): free inertial from the noise kinds' forms,
 * the initial errors and the braking forms; dead reckoning its own.
 */
#include "mc_closed_form.h"

#include <math.h>

#include "ins_closed_form.h"
#include "ins_initial.h"
#include "ins_odo_kinds.h"
#include "mc_mode.h"

/*
 * The lever of a heading error at sample k (ins_cf_initial_heading): the
 * distance travelled s(t) (horizontal path length of the truth) minus v0·t,
 * v0 the initial horizontal speed.
 */
static double heading_lever_m(const traj *tr, size_t k)
{
    double s_m = 0.0;
    for (size_t j = 0; j < k; ++j) {
        const double *p = tr->p_n_m + 3 * j;
        s_m += hypot(p[3] - p[0], p[4] - p[1]);
    }
    const double v0_mps = hypot(tr->v_n_mps[0], tr->v_n_mps[1]);
    return s_m - v0_mps * (tr->t_s[k] - tr->t_s[0]);
}

/* acd (along, cross, down σ) with the closed forms of the initial errors added (RSS). */
static void add_initial_cf(const mc_scene *scene, const traj *tr, size_t k, double g, double acd[3])
{
    double p[81], ia[3];
    ins_init_cov_heading(&scene->initial, tr->att_rad[2], p);
    ins_cf_initial_position(p, g, tr->t_s[k] - tr->t_s[0], heading_lever_m(tr, k), ia);
    for (int i = 0; i < 3; ++i) {
        acd[i] = hypot(acd[i], ia[i]);
    }
}

/*
 * acd with the braking closed forms of the deterministic 1σ terms added
 * (RSS; ins_cf_braking_*): the trajectory's mean deceleration over [0, t]
 * a = (|v_h(0)| − |v_h(t)|)/t, the accelerometer x scale factor along, the
 * accelerometer y misalignment onto x (m_yx) and the roll gyro's
 * g-sensitivity cross, the accelerometer z misalignment onto x (m_zx) down.
 * Only terms that are on change acd (so scenes without them keep their bits).
 */
static void add_braking_cf(const mc_scene *scene, const traj *tr, size_t k, double g, double acd[3])
{
    const double t = tr->t_s[k] - tr->t_s[0];
    const double *v0 = tr->v_n_mps, *vk = tr->v_n_mps + 3 * k;
    const double a = t > 0.0 ? (hypot(v0[0], v0[1]) - hypot(vk[0], vk[1])) / t : 0.0;
    const double(*acc)[3] = scene->imu.value[INS_SENSOR_ACCEL];
    const double terms[4][2] = {
        {0, ins_cf_braking_linear(acc[INS_KIND_SF][0], a, t)},
        {1, ins_cf_braking_linear(acc[INS_KIND_MIS_B][1], a, t)},
        {1, ins_cf_braking_gsens(scene->imu.value[INS_SENSOR_GYRO][INS_KIND_GSENS][0], a, g, t)},
        {2, ins_cf_braking_linear(acc[INS_KIND_MIS_A][2], a, t)},
    };
    for (int i = 0; i < 4; ++i) {
        if (terms[i][1] != 0.0) {
            acd[(int)terms[i][0]] = hypot(acd[(int)terms[i][0]], terms[i][1]);
        }
    }
}

/*
 * The channels of along, cross, down σ acd at heading yaw: north and east by
 * projection (σ_N² = cos²ψ·σ_a² + sin²ψ·σ_c², σ_E² = sin²ψ·σ_a² + cos²ψ·σ_c²;
 * NaN when either part is).
 */
static void project_acd(const double acd[3], double yaw, double sigma_m[MC_N_CHAN])
{
    const double c2 = cos(yaw) * cos(yaw), s2 = sin(yaw) * sin(yaw);
    const double va = acd[0] * acd[0], vc = acd[1] * acd[1];
    sigma_m[MC_CHAN_NORTH] = sqrt(c2 * va + s2 * vc);
    sigma_m[MC_CHAN_EAST] = sqrt(s2 * va + c2 * vc);
    sigma_m[MC_CHAN_DOWN] = acd[2];
    sigma_m[MC_CHAN_ALONG] = acd[0];
    sigma_m[MC_CHAN_CROSS] = acd[1];
}

int mc_closed_form_has(const ins_noise_kind *kind, ins_sensor s, unsigned axis)
{
    if (kind->sensor[s].cf != NULL) {
        return 1;
    }
    if (!kind->cf_braking) {
        return 0;
    }
    if (s == INS_SENSOR_ACCEL) {
        return (kind->id == INS_KIND_SF && axis == 0) ||
               (kind->id == INS_KIND_MIS_B && axis == 1) ||
               (kind->id == INS_KIND_MIS_A && axis == 2);
    }
    return kind->id == INS_KIND_GSENS && axis == 0;
}

void mc_closed_form(const mc_scene *scene, const traj *tr, size_t k, double sigma_m[MC_N_CHAN])
{
    const double g = scene->gravity_on ? tr->gravity_mps2 : 0.0;
    double acd[3];
    ins_imu_model_cf_position(&scene->imu, g, tr->t_s[k] - tr->t_s[0], tr->dt_s, acd);
    if (scene->initial.on) {
        add_initial_cf(scene, tr, k, g, acd);
    }
    add_braking_cf(scene, tr, k, g, acd);
    project_acd(acd, tr->att_rad[3 * k + 2], sigma_m);
}

/* The true speed along the heading at sample i, v_x = v_N cos ψ + v_E sin ψ (doc/odometry.md). */
static double heading_speed(const traj *tr, size_t i)
{
    const double *v = tr->v_n_mps + 3 * i, yaw = tr->att_rad[3 * i + 2];
    return v[0] * cos(yaw) + v[1] * sin(yaw);
}

/* The true distance d(t_k): the trapezoid sum of v_x. */
static double distance_to(const traj *tr, size_t k)
{
    double d = 0.0;
    for (size_t i = 1; i <= k; ++i) {
        d += 0.5 * (heading_speed(tr, i - 1) + heading_speed(tr, i)) * tr->dt_s;
    }
    return d;
}

/*
 * Dead reckoning's closed forms at sample k (doc/odometry.md "The closed-form column"): a
 * straight path, the slip neglected, d(t) the true distance, t = t_k − t_0:
 *   along² = h·(σ_s·d(t))² + h·σ_n²·dt·t   (wheel radius σ_s, white speed noise σ_n per
 *            interval; h = 1/2 with speed_from: mean, two independent axles averaged, else 1);
 *   cross² = (q²/c)·(∫₀ᵗ L² ds + (∫₀ᵗ L ds)²/T_pre), L(s) = d(t) − d(s) + b   (yaw-gyro white
 *            noise q of c redundant copies, the pre-period mean subtracted; heading_from: gyro);
 *   down = 0 (not navigated). NaN in along or cross when none of its terms is on.
 */
static void dr_closed_form(const mc_scene *sc, const traj *tr, size_t k, double acd[3])
{
    const ins_odo_model *o = &sc->odo;
    const double t = tr->t_s[k] - tr->t_s[0];
    const double h = o->speed == INS_ODO_SPEED_MEAN ? 0.5 : 1.0;
    const double d_t = distance_to(tr, k);
    /* the kinds' 1σ (ins_odo_kinds.h): the radius error and the white speed noise */
    const double radius = ins_odo_kinds[INS_ODO_KIND_RADIUS].term(o);
    const double noise_mps = ins_odo_kinds[INS_ODO_KIND_SPEED_NOISE].term(o);
    const double sa = radius * d_t;
    const int along_on = radius > 0.0 || noise_mps > 0.0;
    acd[0] = along_on ? sqrt(h * sa * sa + h * noise_mps * noise_mps * tr->dt_s * t) : NAN;
    const double q = sc->imu.value[INS_SENSOR_GYRO][INS_KIND_WHITE][2];
    acd[1] = NAN;
    if (o->heading == INS_ODO_HEADING_GYRO && q > 0.0) {
        double i1 = 0.0, i2 = 0.0, d_s = 0.0; /* ∫L, ∫L² (trapezoid), d(s) */
        for (size_t i = 0; i <= k; ++i) {
            d_s += i > 0 ? 0.5 * (heading_speed(tr, i - 1) + heading_speed(tr, i)) * tr->dt_s : 0.0;
            const double w = (i == 0 || i == k) ? 0.5 * tr->dt_s : tr->dt_s;
            const double l = d_t - d_s + o->cg_to_rear_m;
            i1 += k > 0 ? w * l : 0.0;
            i2 += k > 0 ? w * l * l : 0.0;
        }
        const double copies = sc->imu.redundancy >= 1 ? (double)sc->imu.redundancy : 1.0;
        const double pre = sc->pre_period_s > 0.0 ? i1 * i1 / sc->pre_period_s : 0.0;
        acd[1] = q * sqrt((i2 + pre) / copies);
    }
    acd[2] = 0.0;
}

/* The closed forms of the modes that have one (the row's closed_form_short says which):
 * along, cross, down at sample k. A mode without a row here has none (NaN). */
typedef struct mode_form {
    const mc_mode *mode;
    void (*acd)(const mc_scene *sc, const traj *tr, size_t k, double acd[3]);
} mode_form;

static const mode_form mode_forms[] = {
    {&mc_mode_dead_reckoning, dr_closed_form},
};

void mc_closed_form_mode(const mc_scene *sc, const traj *tr, size_t k, double sigma_m[MC_N_CHAN])
{
    const mc_mode *mode = mc_mode_of(sc->nav_mode);
    if (mode == &mc_mode_free_inertial) { /* the seed's forms, per axis (mc_closed_form) */
        mc_closed_form(sc, tr, k, sigma_m);
        return;
    }
    double acd[3] = {NAN, NAN, NAN};
    for (size_t i = 0; i < sizeof mode_forms / sizeof mode_forms[0]; ++i) {
        if (mode_forms[i].mode == mode) {
            mode_forms[i].acd(sc, tr, k, acd);
        }
    }
    project_acd(acd, tr->att_rad[3 * k + 2], sigma_m); /* NaN when a part is missing */
}
