/*
 * free_inertial.c - navigation mode free_inertial: the scene's strap-down mechanism on the noisy
 * IMU from iteration k's initial state (mc_mode.h). Its blocks run in lanes: INS_SD_LANES
 * iterations at once through the batched Euler mechanism (bit for bit the scalar one's,
 * ins_strapdown_batch.h) when the scene's mechanism is the plain Euler one, else one by one; with
 * the control variate (mc_run_stats.cv) each iteration's tangent-linear error l beside it.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ins_linear.h"
#include "ins_strapdown_batch.h"
#include "ins_strapdown_quat.h"
#include "ins_units.h"
#include "mc_imu_gen.h"
#include "mc_mode.h"

/* What every worker reads. */
typedef struct fi_run {
    mc_imu_plan imu;
    ins_strapdown_cfg sd_cfg;
    const ins_mechanism_type *mech; /* the scene's mechanism (mc_mechanism_of) */
    int batch;       /* 1: plain Euler mechanism, run INS_SD_LANES iterations at once */
    ins_linear *lin; /* st.cv: the tangent-linear model (else NULL) */
    double *nominal; /* st.cv: [n·MC_N_CHAN] the errors of the noise-free run (mc_result) */
} fi_run;

/* Per-thread scratch; no allocation happens inside the iteration loop. */
typedef struct fi_worker {
    mc_imu_scratch imu;
    double *err;               /* [n·MC_N_CHAN] this iteration's errors */
    long handovers;            /* iterations whose Euler mechanism handed over */
    double handover_first_t_s; /* earliest hand-over time among them (s) */
    mc_clip_count clipped;     /* clipped samples of the iterations accumulated */

    /* r->batch only (else NULL): per lane of ins_strapdown_euler_batch_run */
    double *lane_gyro[INS_SD_LANES];          /* [3n] noisy ω_b */
    double *lane_fsp[INS_SD_LANES];           /* [3n] noisy f_b */
    double *lane_pos[INS_SD_LANES];           /* [3n] position N, E, D (m) per sample */
    mc_clip_count lane_clipped[INS_SD_LANES]; /* clipped samples per lane */
    /* r->lin only (else NULL): the covered noise per input column, the accumulated row */
    double *du;                    /* [6n] δu of ins_linear.h */
    double *lane_du[INS_SD_LANES]; /* [6n] per lane (r->batch) */
    double dx0[INS_SD_LANES][9];   /* the initial error δx0 per lane (lane 0: scalar) */
    double *row;                   /* [n·MC_CV_N_CHAN] e, d, r, d·r */
} fi_worker;

/* The mechanisms a scene selects: [mechanism][euler_handover]. */
static const ins_mechanism_type *const mc_mechanisms[2][2] = {
    [MC_MECH_EULER] = {&ins_mech_euler, &ins_mech_euler_handover},
    [MC_MECH_QUATERNION] = {&ins_mech_quaternion, &ins_mech_quaternion},
};

const ins_mechanism_type *mc_mechanism_of(const mc_scene *scene)
{
    return mc_mechanisms[scene->mechanism == MC_MECH_QUATERNION][scene->euler_handover != 0];
}

/* Context of the per-step error callback. */
typedef struct step_ctx {
    const mc_drive *d;
    double *err;
} step_ctx;

static void record_error(void *vctx, size_t k, const ins_nav_state *x)
{
    const step_ctx *c = vctx;
    mc_drive_errors(c->d, k, x->p_n_m, c->err + MC_N_CHAN * k);
}

/*
 * The errors of the scene's mechanism on the noise-free input from the true
 * x0 into r->nominal: the point the tangent-linear model is linearised
 * about, so the control variate is l = nominal + δx (its mean known
 * exactly: nominal + the prediction's mean).
 */
static ins_status nominal_errors(const mc_drive *d, fi_run *r, ins_err *err)
{
    r->nominal = malloc(MC_N_CHAN * d->n * sizeof(double));
    if (r->nominal == NULL) {
        ins_err_set(err, "out of memory for %zu trajectory samples", d->n);
        return INS_ERR_NOMEM;
    }
    step_ctx ctx = {d, r->nominal};
    ins_mech_info info;
    ins_err e;
    ins_status st = r->mech->run(&r->sd_cfg, &r->imu.nav->x0, d->n, d->cfg->tr->gyro_radps,
                                 r->imu.nav->f_b_mps2, record_error, &ctx, NULL, &info, &e);
    if (st != INS_OK) {
        ins_err_set(err, "control variate: the noise-free run: %s", e.msg);
    }
    return st;
}

static void fi_run_free(mc_drive *d, mc_result *res)
{
    fi_run *r = d->run;
    if (res != NULL) {
        res->cv_nominal_m = r->nominal; /* the result's */
        r->nominal = NULL;
    }
    ins_linear_free(r->lin);
    free(r->nominal);
    mc_imu_plan_free(&r->imu);
}

static ins_status fi_run_new(mc_drive *d, ins_err *err)
{
    fi_run *r = d->run;
    ins_status st = mc_imu_plan_init(&r->imu, d->cfg, 0, err);
    if (st != INS_OK) {
        return st;
    }
    traj_nav_strapdown_cfg(r->imu.nav, 1, &r->sd_cfg);
    r->mech = mc_mechanism_of(d->cfg->scene);
    r->batch = r->mech == &ins_mech_euler;
    if (d->st.cv) { /* the model of mc_predict_run: the Euler mechanism about the true input */
        const traj *tr = d->cfg->tr;
        r->lin = ins_linear_new(&r->sd_cfg, &r->imu.nav->x0, tr->n, tr->gyro_radps,
                                r->imu.nav->f_b_mps2, err);
        if (r->lin == NULL) {
            return INS_ERR_NUMERIC;
        }
        st = nominal_errors(d, r, err);
        d->cv_nominal_m = r->nominal;
    }
    return st;
}

static void fi_worker_free(const mc_drive *d, void *vw, mc_result *res)
{
    (void)d;
    fi_worker *w = vw;
    if (w == NULL) {
        return;
    }
    if (res != NULL) {
        mc_clip_add(&res->clipped, &w->clipped);
        if (w->handovers > 0 &&
            (res->handovers == 0 || w->handover_first_t_s < res->handover_first_t_s)) {
            res->handover_first_t_s = w->handover_first_t_s;
        }
        res->handovers += w->handovers;
    }
    mc_imu_scratch_free(&w->imu);
    free(w->err);
    for (int l = 0; l < INS_SD_LANES; ++l) {
        free(w->lane_gyro[l]);
        free(w->lane_fsp[l]);
        free(w->lane_pos[l]);
        free(w->lane_du[l]);
    }
    free(w->du);
    free(w->row);
    free(w);
}

/* Allocate a worker's scratch. Not thread-safe (FFTW planner): call from one thread. */
static ins_status fi_worker_new(const mc_drive *d, void **out, ins_err *err)
{
    const fi_run *r = d->run;
    const size_t n = d->n;
    fi_worker *w = calloc(1, sizeof *w);
    if (w == NULL) {
        ins_err_set(err, "out of memory for the workers of %zu samples", n);
        return INS_ERR_NOMEM;
    }
    ins_status st = mc_imu_scratch_init(&w->imu, &r->imu, err);
    if (st != INS_OK) {
        free(w);
        return st;
    }
    w->err = malloc(MC_N_CHAN * n * sizeof(double));
    int ok = w->err != NULL;
    if (r->lin != NULL) {
        w->du = malloc(6 * n * sizeof(double));
        w->row = malloc(MC_CV_N_CHAN * n * sizeof(double));
        ok &= w->du != NULL && w->row != NULL;
        for (int l = 0; l < INS_SD_LANES && r->batch; ++l) {
            w->lane_du[l] = malloc(6 * n * sizeof(double));
            ok &= w->lane_du[l] != NULL;
        }
    }
    for (int l = 0; l < INS_SD_LANES && r->batch; ++l) {
        w->lane_gyro[l] = malloc(3 * n * sizeof(double));
        w->lane_fsp[l] = malloc(3 * n * sizeof(double));
        w->lane_pos[l] = malloc(3 * n * sizeof(double));
        ok &= w->lane_gyro[l] != NULL && w->lane_fsp[l] != NULL && w->lane_pos[l] != NULL;
    }
    if (!ok) {
        ins_err_set(err, "out of memory for the workers of %zu samples", n);
        fi_worker_free(d, w, NULL);
        return INS_ERR_NOMEM;
    }
    *out = w;
    return INS_OK;
}

/* The initial error x0k − x0 in the state order of ins_linear.h (angles wrapped to ±π). */
static void initial_error(const fi_run *r, const ins_nav_state *x0k, double dx0[9])
{
    const ins_nav_state *x0 = &r->imu.nav->x0;
    for (int i = 0; i < 3; ++i) {
        dx0[i] = x0k->p_n_m[i] - x0->p_n_m[i];
        dx0[3 + i] = x0k->v_n_mps[i] - x0->v_n_mps[i];
        dx0[6 + i] = remainder(x0k->att_rad[i] - x0->att_rad[i], 2.0 * INS_PI);
    }
}

/*
 * The tangent-linear error l of one iteration (δx_{k+1} = A_k δx_k +
 * B0_k δu_k + B1_k δu_{k+1} from δx0, ins_linear.h) beside its errors
 * w->err, into the accumulated row w->row: e, then its control variate's
 * channels (mc_cv_channels).
 */
static void cv_row(const mc_drive *d, fi_worker *w, const double *du, const double dx0[9])
{
    const fi_run *r = d->run;
    double x[9], nx[9];
    memcpy(x, dx0, sizeof x);
    for (size_t k = 0; k < d->n; ++k) {
        if (k > 0) {
            const double *a, *b0, *b1;
            ins_linear_step_view(r->lin, k - 1, &a, &b0, &b1);
            const double *u0 = du + INS_LIN_NU * (k - 1), *u1 = du + INS_LIN_NU * k;
            for (int i = 0; i < 9; ++i) {
                double v = 0.0;
                for (int j = 0; j < 9; ++j) {
                    v += a[9 * i + j] * x[j];
                }
                for (int j = 0; j < INS_LIN_NU; ++j) {
                    v += b0[INS_LIN_NU * i + j] * u0[j] + b1[INS_LIN_NU * i + j] * u1[j];
                }
                nx[i] = v;
            }
            memcpy(x, nx, sizeof x);
        }
        const double cy = d->yaw_cs[2 * k], sy = d->yaw_cs[2 * k + 1];
        const double *nom = r->nominal + MC_N_CHAN * k;
        const double l[MC_N_CHAN] = {nom[0] + x[0], nom[1] + x[1], nom[2] + x[2],
                                     nom[3] + x[0] * cy + x[1] * sy,
                                     nom[4] - x[0] * sy + x[1] * cy};
        const double *e = w->err + MC_N_CHAN * k;
        double *row = w->row + MC_CV_N_CHAN * k;
        memcpy(row, e, MC_N_CHAN * sizeof *row);
        mc_cv_channels(row, l);
    }
}

/* Iteration k's errors (w->err; with the control variate its du, dx0) into acc. */
static void accumulate(const mc_drive *d, fi_worker *w, long k, const double *du,
                       const double dx0[9], mc_acc *acc)
{
    const fi_run *r = d->run;
    if (d->pct != NULL || d->ext != NULL) {
        mc_drive_store_pct(d, k, w->err, MC_N_CHAN);
    }
    if (r->lin == NULL) {
        mc_acc_add(acc, w->err);
        return;
    }
    cv_row(d, w, du, dx0);
    mc_acc_add(acc, w->row);
}

/* One iteration: noise, strapdown, errors into w->err. */
static ins_status run_iteration(const mc_drive *d, fi_worker *w, long k, ins_err *err)
{
    const fi_run *r = d->run;
    const size_t n = d->n;
    ins_status st0 = mc_imu_make(&r->imu, &w->imu, k, w->imu.gyro, w->imu.fsp, w->du, err);
    if (st0 != INS_OK) {
        return st0;
    }
    step_ctx ctx = {d, w->err};
    ins_err e;
    ins_mech_info info;
    ins_nav_state x0_own, x0_moving;
    const ins_nav_state *x0k = mc_imu_initial_state(&r->imu, k, &x0_own);
    if (r->lin != NULL) {
        initial_error(r, x0k, w->dx0[0]);
    }
    x0k = mc_imu_moving_state(&r->imu, &w->imu, x0k, &x0_moving);
    ins_status st = r->mech->run(&r->sd_cfg, x0k, n, w->imu.gyro, w->imu.fsp, record_error, &ctx,
                                 NULL, &info, &e);
    if (st == INS_OK && info.handed_over) {
        if (w->handovers == 0 || info.handover_t_s < w->handover_first_t_s) {
            w->handover_first_t_s = info.handover_t_s;
        }
        w->handovers++;
    }
    if (st != INS_OK) {
        ins_err_set(err, "iteration %ld: %s", k, e.msg);
    }
    return st;
}

/* Iterations k0..k1-1 one by one (run_iteration), each added to acc in order. */
static ins_status run_scalar(const mc_drive *d, fi_worker *w, long k0, long k1, mc_acc *acc,
                             ins_err *err)
{
    for (long k = k0; k < k1; ++k) {
        ins_status st = run_iteration(d, w, k, err);
        if (st != INS_OK) {
            return st;
        }
        accumulate(d, w, k, w->du, w->dx0[0], acc);
        mc_clip_add(&w->clipped, &w->imu.iter_clipped);
    }
    return INS_OK;
}

/*
 * Iterations k0..k0+lanes-1 (lanes <= INS_SD_LANES) through the batched
 * Euler mechanism, with the statistics, the failures and their messages of
 * run_scalar: the positions are bit for bit the scalar mechanism's
 * (ins_strapdown_batch.h) and the errors are computed from them by
 * error_at in iteration order; an iteration whose lane failed, and the
 * whole group when the noise of one fails, are re-run by run_scalar.
 */
static ins_status run_group(const mc_drive *d, fi_worker *w, long k0, size_t lanes, mc_acc *acc,
                            ins_err *err)
{
    const fi_run *r = d->run;
    ins_nav_state x0[INS_SD_LANES];
    for (size_t l = 0; l < lanes; ++l) {
        ins_err e;
        if (mc_imu_make(&r->imu, &w->imu, k0 + (long)l, w->lane_gyro[l], w->lane_fsp[l],
                        w->lane_du[l], &e) != INS_OK) {
            return run_scalar(d, w, k0, k0 + (long)lanes, acc, err);
        }
        w->lane_clipped[l] = w->imu.iter_clipped;
        ins_nav_state x0_own, x0_moving;
        const ins_nav_state *x0k = mc_imu_initial_state(&r->imu, k0 + (long)l, &x0_own);
        if (r->lin != NULL) {
            initial_error(r, x0k, w->dx0[l]);
        }
        x0[l] = *mc_imu_moving_state(&r->imu, &w->imu, x0k, &x0_moving);
    }
    unsigned failed = 0;
    ins_status st = ins_strapdown_euler_batch_run(
        &r->sd_cfg, lanes, x0, d->n, (const double *const *)w->lane_gyro,
        (const double *const *)w->lane_fsp, w->lane_pos, &failed, err);
    if (st != INS_OK) {
        return st;
    }
    for (size_t l = 0; l < lanes; ++l) {
        const long k = k0 + (long)l;
        if (failed & (1u << l)) {
            st = run_scalar(d, w, k, k + 1, acc, err);
            if (st != INS_OK) {
                return st;
            }
            continue;
        }
        for (size_t i = 0; i < d->n; ++i) {
            mc_drive_errors(d, i, w->lane_pos[l] + 3 * i, w->err + MC_N_CHAN * i);
        }
        accumulate(d, w, k, w->lane_du[l], w->dx0[l], acc);
        mc_clip_add(&w->clipped, &w->lane_clipped[l]);
    }
    return INS_OK;
}

/* Iterations k0..k1-1 into acc in order: batched when the scene allows (r->batch). */
static ins_status fi_run_block(const mc_drive *d, void *vw, long k0, long k1, mc_acc *acc,
                               ins_err *err)
{
    const fi_run *r = d->run;
    fi_worker *w = vw;
    if (!r->batch) {
        return run_scalar(d, w, k0, k1, acc, err);
    }
    for (long k = k0; k < k1; k += INS_SD_LANES) {
        const long left = k1 - k;
        const size_t lanes = left < INS_SD_LANES ? (size_t)left : INS_SD_LANES;
        ins_status st = run_group(d, w, k, lanes, acc, err);
        if (st != INS_OK) {
            return st;
        }
    }
    return INS_OK;
}

/* Iteration k alone: its errors in w->err. */
static ins_status fi_iteration(const mc_drive *d, void *vw, long k, const double **err_m,
                               ins_err *err)
{
    fi_worker *w = vw;
    const ins_status st = run_iteration(d, w, k, err);
    *err_m = w->err;
    return st;
}

/*
 * After a mechanism's failure (INS_ERR_NUMERIC: a non-finite state, the Euler
 * singularity), the inputs behind it appended to err: the scene, its
 * trajectory, the mechanism, and the scene keys of the active terms and
 * output stages ("imu.gyro.arw_*: x y z", "imu.accel.resolution_*"), so the
 * message names the file and the key to look at.
 */
static void fi_fail_context(const mc_drive *d, ins_err *err)
{
    const fi_run *r = d->run;
    if (err == NULL || r == NULL) {
        return;
    }
    char keys[1024];
    const size_t len = mc_imu_active_keys(&r->imu, keys, sizeof keys);
    const mc_scene *sc = d->cfg->scene;
    const size_t used = strnlen(err->msg, sizeof err->msg);
    (void)snprintf(err->msg + used, sizeof err->msg - used,
                   "\n  (scene %s, trajectory %s, mechanism %s; active: %s)", sc->path,
                   sc->trajectory_path, r->mech->name, len > 0 ? keys : "no noise term");
}

static const mc_mode_lanes free_inertial_lanes = {
    .run_size = sizeof(fi_run),
    .run_new = fi_run_new,
    .run_free = fi_run_free,
    .worker_new = fi_worker_new,
    .worker_free = fi_worker_free,
    .run_block = fi_run_block,
    .iteration = fi_iteration,
    .fail_context = fi_fail_context,
};

const mc_mode mc_mode_free_inertial = {
    .name = "free_inertial",
    .id = MC_NAV_FREE_INERTIAL,
    .lin_model = "mechanism",
    .closed_form_note = "1 sigma of seed eqs 2.22/2.23 and the accelerometer terms (level "
                        "vehicle, gravity coupling only)",
    .closed_form_short = "seed eqs 2.22/2.23 (level vehicle, gravity coupling only)",
    .needs = MC_NEEDS_IMU,
    .flags = MC_MODE_CV | MC_MODE_LINEAR | MC_MODE_BUDGET_TENTHS,
    .lanes = &free_inertial_lanes,
};
