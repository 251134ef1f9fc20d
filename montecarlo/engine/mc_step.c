/*
 * mc_step.c - the driver's per-iteration step over a mode row's init/run/fini (mc_mode.h,
 * mc_step_lanes): per iteration k the noisy IMU of k (mc_imu_gen.h, of the row's imu_axes), the
 * odometry measurements of k (ins_odo_measure, its own streams) when the row needs them, the
 * row's run into the navigated positions, and the errors and extra channels into the block's
 * accumulator.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mc_imu_gen.h"
#include "mc_mode.h"
#include "mc_odo_truth.h"

/* What every worker reads. */
typedef struct step_run {
    mc_imu_plan imu;
    ins_odo_truth odo_truth;
    void *cv;        /* st.cv: the mode's tangent-linear model (mc_mode.cv_new), else NULL */
    double *nominal; /* st.cv: [n·MC_N_CHAN] the errors l is taken about (the result's) */
} step_run;

typedef struct step_worker {
    mc_imu_scratch imu;
    void *state;
    int state_made;
    double *pos, *row;
    double *extra;    /* [n·n_extra] the mode's extra channels, NULL without */
    double *meas_buf; /* [3n]: the odometry measurements' arrays */
    double *err;      /* [n·MC_N_CHAN]: the errors alone (step_iteration) */
    double *du;       /* st.cv: [6n] the covered IMU noise (mc_imu_make), else NULL */
    double *lin;      /* st.cv: [n·MC_N_CHAN] the tangent-linear errors l, else NULL */
    ins_odo_meas meas;
} step_worker;

static void step_run_free(mc_drive *d, mc_result *res)
{
    step_run *r = d->run;
    if (res != NULL) {
        res->cv_nominal_m = r->nominal; /* the result's */
        r->nominal = NULL;
    }
    free(r->nominal);
    if (r->cv != NULL) {
        d->mode->cv_free(r->cv);
    }
    mc_imu_plan_free(&r->imu);
    ins_odo_truth_free(&r->odo_truth);
}

static ins_status step_run_new(mc_drive *d, ins_err *err)
{
    step_run *r = d->run;
    if (d->mode->needs & MC_NEEDS_ODO) { /* the columns (mc_odo_truth.h) */
        const ins_status st =
            mc_odo_truth_of(d->mode, &d->cfg->scene->odo, d->cfg->tr, d->n, &r->odo_truth, err);
        if (st != INS_OK) {
            return st;
        }
        d->setup.odo_truth = &r->odo_truth;
    }
    ins_status st = mc_imu_plan_init(&r->imu, d->cfg, d->mode->imu_axes, err);
    if (st == INS_OK && d->st.cv) { /* the driver refuses cv for a row without MC_MODE_CV */
        st = d->mode->cv_new(&d->setup, &r->cv, &r->nominal, err);
        d->cv_nominal_m = r->nominal;
    }
    return st;
}

static void step_worker_free(const mc_drive *d, void *vw, mc_result *res)
{
    (void)res;
    step_worker *w = vw;
    if (w == NULL) {
        return;
    }
    mc_imu_scratch_free(&w->imu);
    if (w->state_made && d->mode->fini != NULL) {
        d->mode->fini(w->state);
    }
    free(w->pos);
    free(w->row);
    free(w->extra);
    free(w->meas_buf);
    free(w->err);
    free(w->du);
    free(w->lin);
    free(w);
}

/* Not thread-safe (FFTW planner of the IMU's scratch): call from one thread. */
static ins_status step_worker_new(const mc_drive *d, void **out, ins_err *err)
{
    const step_run *r = d->run;
    const size_t n = d->n, ne = d->mode->n_extra;
    step_worker *w = calloc(1, sizeof *w);
    if (w == NULL) {
        ins_err_set(err, "out of memory for the workers of %zu samples", n);
        return INS_ERR_NOMEM;
    }
    ins_status st = mc_imu_scratch_init(&w->imu, &r->imu, err);
    if (st != INS_OK) {
        free(w);
        return st;
    }
    w->pos = malloc(3 * n * sizeof(double));
    w->row = malloc(d->n_chan * n * sizeof(double));
    w->meas_buf = malloc(3 * n * sizeof(double));
    w->err = malloc(MC_N_CHAN * n * sizeof(double));
    w->extra = ne > 0 ? malloc(ne * n * sizeof(double)) : NULL;
    if (r->cv != NULL) {
        w->du = malloc(INS_LIN_NU * n * sizeof(double));
        w->lin = malloc(MC_N_CHAN * n * sizeof(double));
    }
    if ((ne > 0 && w->extra == NULL) || w->pos == NULL || w->row == NULL || w->meas_buf == NULL ||
        w->err == NULL || (r->cv != NULL && (w->du == NULL || w->lin == NULL))) {
        step_worker_free(d, w, NULL);
        ins_err_set(err, "out of memory for the workers of %zu samples", n);
        return INS_ERR_NOMEM;
    }
    w->meas.interval_mps[INS_ODO_REAR] = w->meas_buf;
    w->meas.interval_mps[INS_ODO_FRONT] = w->meas_buf + n;
    w->meas.steer_wheel_rad = w->meas_buf + 2 * n;
    if (d->mode->init != NULL) {
        st = d->mode->init(&d->setup, &w->state, err);
        if (st != INS_OK) {
            step_worker_free(d, w, NULL);
            return st;
        }
    }
    w->state_made = 1;
    *out = w;
    return INS_OK;
}

void mc_cv_channels(double *row, const double *l)
{
    for (int c = 0; c < MC_N_CHAN; ++c) {
        const double e = row[c], r = e - l[c], dd = r * (e + l[c]);
        row[MC_CV_D + c] = dd;
        row[MC_CV_R + c] = r;
        row[MC_CV_DR + c] = dd * r;
    }
}

/* Iteration k's errors into w->row (n × n_chan; the extra channels filled by the mode). */
static ins_status step_run_iteration(const mc_drive *d, step_worker *w, long k, ins_err *err)
{
    const step_run *r = d->run;
    const mc_mode *mode = d->mode;
    const size_t n = d->n, nc = d->n_chan, ne = mode->n_extra;
    ins_status st = mc_imu_make(&r->imu, &w->imu, k, w->imu.gyro, w->imu.fsp, w->du, err);
    if (st != INS_OK) {
        return st;
    }
    ins_nav_state own, moving;
    const ins_nav_state *x0k = mc_imu_initial_state(&r->imu, k, &own);
    if (mode->needs & MC_NEEDS_ODO) {
        ins_odo_measure(&d->cfg->scene->odo, &r->odo_truth, d->setup.nav->g_mps2, d->cfg->seed,
                        (uint64_t)k, &w->meas);
    }
    /* the mode starts from the moving hand-over; its control variate from x0k, as the
     * vibration is not in the linear model (mc_imu_moving_state) */
    const mc_mode_iter it = {k, mc_imu_moving_state(&r->imu, &w->imu, x0k, &moving), w->imu.gyro,
                             w->imu.fsp, &w->meas};
    const mc_mode_iter it_cv = {k, x0k, w->imu.gyro, w->imu.fsp, &w->meas};
    ins_err e;
    st = mode->run(w->state, &d->setup, &it, w->pos, w->extra, &e);
    if (st != INS_OK) {
        ins_err_set(err, "iteration %ld: %s: %s", k, mode->name, e.msg);
        return st;
    }
    if (r->cv != NULL) {
        st = mode->cv_run(r->cv, w->state, &d->setup, &it_cv, w->du, w->lin, err);
        if (st != INS_OK) {
            return st;
        }
    }
    for (size_t i = 0; i < n; ++i) {
        double *row = w->row + nc * i;
        mc_drive_errors(d, i, w->pos + 3 * i, row);
        if (r->cv != NULL) {
            mc_cv_channels(row, w->lin + MC_N_CHAN * i);
        }
        for (size_t j = 0; j < ne; ++j) {
            row[nc - ne + j] = w->extra[ne * i + j];
        }
    }
    if (d->pct != NULL || d->ext != NULL) {
        mc_drive_store_pct(d, k, w->row, nc);
    }
    return INS_OK;
}

static ins_status step_run_block(const mc_drive *d, void *vw, long k0, long k1, mc_acc *acc,
                                 ins_err *err)
{
    step_worker *w = vw;
    for (long k = k0; k < k1; ++k) {
        const ins_status st = step_run_iteration(d, w, k, err);
        if (st != INS_OK) {
            return st;
        }
        mc_acc_add(acc, w->row);
    }
    return INS_OK;
}

static ins_status step_iteration(const mc_drive *d, void *vw, long k, const double **err_m,
                                 ins_err *err)
{
    step_worker *w = vw;
    const ins_status st = step_run_iteration(d, w, k, err);
    for (size_t i = 0; i < d->n && st == INS_OK; ++i) {
        memcpy(w->err + MC_N_CHAN * i, w->row + d->n_chan * i, MC_N_CHAN * sizeof(double));
    }
    *err_m = w->err;
    return st;
}

const mc_mode_lanes mc_step_lanes = {
    .run_size = sizeof(step_run),
    .run_new = step_run_new,
    .run_free = step_run_free,
    .worker_new = step_worker_new,
    .worker_free = step_worker_free,
    .run_block = step_run_block,
    .iteration = step_iteration,
};
