/*
 * mc_mode.h - a navigation mode is one const row (struct mc_mode) of the table mc_modes[]
 * (mc_modes.c), one file per mode under modes/; the one driver (mc_driver.c, mc_run.h) runs any
 * row. A row says what the mode needs (the IMU, the odometry columns), how an iteration runs
 * (its per-iteration step init/run/fini, or whole blocks in lanes), its extra accumulator
 * channels and the file they are written to, whether it has an exact linear prediction and a
 * control variate, and the notes printed after its table. A new mode is one file and one row.
 *
 * Per iteration k the driver hands a step mode the noisy IMU of k (mc_imu_gen.h: the streams
 * and code of every mode), the odometry measurements of k (ins_odo_measure: its own streams)
 * and k's initial state; the mode writes the navigated position per sample and its extra
 * channels; the driver accumulates the errors N, E, D, along, cross (MC_CHAN_*) and the extra
 * channels in blocks of MC_BLOCK_ITERATIONS merged in block order.
 */
#ifndef MC_MODE_H
#define MC_MODE_H

#include <stddef.h>

#include "ins_odo.h"
#include "ins_status.h"
#include "ins_strapdown.h"
#include "mc_run.h"
#include "mc_scene.h"
#include "mc_stats.h"
#include "traj.h"
#include "traj_nav.h"

/* What a mode needs (mc_mode.needs). */
enum {
    MC_NEEDS_IMU = 1u << 0,
    MC_NEEDS_ODO = 1u << 1,
    MC_NEEDS_STEERING = 1u << 2, /* it may read the steering angle (the odometry model says) */
};

/* What a mode has (mc_mode.flags). */
enum {
    MC_MODE_CV = 1u << 0,     /* a control variate (mc_run_stats.cv): its tangent-linear model */
    MC_MODE_LINEAR = 1u << 1, /* an exact linear prediction (strapsim predict, budget) */
    /* the budget's Monte Carlos checkpoint at every tenth (convergence.csv has every tenth and
       a stopped budget resumes); without it a row records its last tenth only */
    MC_MODE_BUDGET_TENTHS = 1u << 2,
    /* the height is held at the truth's (down error 0): no initial height error propagates */
    MC_MODE_HEIGHT_TRUTH = 1u << 3,
    /* an exact linear prediction by the covariance analysis of its closed loop (a filter,
       mc_predict_ekf.h): strapsim predict and the budget's exact column, at the last sample */
    MC_MODE_COVARIANCE = 1u << 4,
    /* it navigates the drive before outage_s too (the loader keeps the trajectory from its
       start): the stop begins at the outage sample (mc_mode_stop_first), not at sample 0 */
    MC_MODE_DRIVE = 1u << 5,
};

/* The bit of one IMU axis in mc_mode.imu_axes (sensor: ins_sensor, axis 0..2). */
#define MC_MODE_AXIS(sensor, axis) (1u << (3u * (unsigned)(sensor) + (unsigned)(axis)))

/* Set-up of a run, the same for every iteration (valid for the driver's call). */
typedef struct mc_mode_setup {
    const mc_scene *scene;          /* the navigator's scene: odo, imu, the mode's own keys */
    const traj *tr;                 /* the truth (for what a mode does not navigate: the height) */
    const traj_nav_input *nav;      /* the prepared input: dt, g, true x0 */
    const ins_odo_truth *odo_truth; /* the odometry's truth (NULL: the mode does not need it) */
    const mc_scene *sources;        /* the scene the errors come from where the mode draws them
                                       itself (the GNSS receiver's); NULL: scene */
} mc_mode_setup;

/* The inputs of iteration k (valid during the mode's run call only). */
typedef struct mc_mode_iter {
    long k;                   /* iteration */
    const ins_nav_state *x0;  /* iteration k's initial state (with the scene's initial: draw) */
    const double *gyro_radps; /* [3n] noisy ω_b of iteration k (NEEDS_IMU) */
    const double *fsp_mps2;   /* [3n] noisy f_b of iteration k (NEEDS_IMU) */
    const ins_odo_meas *odo;  /* iteration k's odometry measurements (NEEDS_ODO) */
} mc_mode_iter;

/* The driver's run as a mode sees it (mc_driver.c; read-only once the workers run). */
typedef struct mc_drive {
    const mc_run_cfg *cfg;      /* cfg->nav set: the caller's or the driver's own */
    const struct mc_mode *mode; /* the row being run */
    mc_mode_setup setup;        /* what a step mode reads */
    size_t n;                   /* samples */
    size_t n_chan;              /* accumulator channels (mc_mode_n_chan) */
    size_t n_rep;               /* report times (mc_run_n_report) */
    const double *yaw_cs;       /* [2n] cos ψ, sin ψ of the true yaw per sample */
    mc_run_stats st;            /* the statistics options (zero: the moments only) */
    double *pct;                /* st.percentiles: mc_result.pct's rows, or NULL */
    double *ext;                /* st.extremes: mc_result.ext's rows, or NULL */
    double *grid;               /* st.percentiles from the start: mc_result.grid's rows, or NULL */
    size_t n_grid;              /* the grid of the stop's samples (mc_run_grid_n) */
    size_t stop_first;          /* the stop's first sample (mc_run_stop_first): the grid and
                                   the extremes cover stop_first .. n−1 */
    void *run;                  /* the lanes' per-run data (mc_mode_lanes.run_new) */
    const double *cv_nominal_m; /* st.cv: [n·MC_N_CHAN] the noise-free errors (else NULL) */
} mc_drive;

/*
 * How a mode runs whole blocks (mc_mode.lanes: its own, or mc_step_lanes, the driver's
 * per-iteration step over the row's init/run/fini). run_new: the per-run data in d->run
 * (run_size bytes, zeroed and freed by the driver) and d->cv_nominal_m; run_free: release what
 * it holds, handing what the result keeps to res (NULL on failure);
 * worker_new / worker_free: per worker thread (from one thread at a time; worker_free adds the
 * worker's hand-overs and clipped samples to res, NULL on failure); run_block: iterations k0..k1-1
 * in order into acc (empty on entry); iteration: iteration k alone, its errors [n·MC_N_CHAN] in
 * *err_m (valid until the next call); fail_context: appended to a failed iteration's message
 * (INS_ERR_NUMERIC), NULL: nothing.
 */
typedef struct mc_mode_lanes {
    size_t run_size;
    ins_status (*run_new)(mc_drive *d, ins_err *err);
    void (*run_free)(mc_drive *d, mc_result *res);
    ins_status (*worker_new)(const mc_drive *d, void **w, ins_err *err);
    void (*worker_free)(const mc_drive *d, void *w, mc_result *res);
    ins_status (*run_block)(const mc_drive *d, void *w, long k0, long k1, mc_acc *acc,
                            ins_err *err);
    ins_status (*iteration)(const mc_drive *d, void *w, long k, const double **err_m, ins_err *err);
    void (*fail_context)(const mc_drive *d, ins_err *err);
} mc_mode_lanes;

/*
 * One navigation mode. A step mode has init (the per-worker state, called once per worker
 * from one thread at a time; *state may stay NULL), run (iteration it into pos_n_m[3n], N, E,
 * D per sample, m, and extra[n·n_extra], its own per-sample channels accumulated after the
 * MC_N_CHAN error channels) and fini, and lanes = &mc_step_lanes; a mode with its own lanes
 * (free inertial's batch) has no step. write_extra: the file of the
 * extra channels in dir (extra_file; NULL: none) from the run's accumulator; notes: the lines
 * printed after the run's table into buf (NULL: none), sample k at t0_s + k·dt_s.
 */
typedef struct mc_mode {
    const char *name;  /* the scene's navigation.mode name */
    mc_nav_mode id;    /* the scene reader's enum (mc_scene.h) */
    unsigned needs;    /* MC_NEEDS_* */
    unsigned flags;    /* MC_MODE_* */
    size_t n_extra;    /* extra accumulator channels */
    unsigned imu_axes; /* the noisy IMU axes it reads (MC_MODE_AXIS bits; 0: all six); the
                          others hold the true signal (mc_imu_plan_init) */
    const mc_mode_lanes *lanes;
    ins_status (*init)(const mc_mode_setup *s, void **state, ins_err *err);
    ins_status (*run)(void *state, const mc_mode_setup *s, const mc_mode_iter *it, double *pos_n_m,
                      double *extra, ins_err *err);
    void (*fini)(void *state);
    const char *lin_model;         /* with MC_MODE_LINEAR: what is linearised (budget's footer) */
    const char *closed_form_note;  /* what run's closed-form column holds */
    const char *closed_form_short; /* the same, in the budget's footer (NULL: no closed form) */
    const char *no_linear_note;    /* without MC_MODE_LINEAR: why, in run's note */
    const char *no_linear_refusal; /* and in predict's refusal, with what to run instead */
    const char *extra_file;
    ins_status (*write_extra)(const mc_acc *acc, double t0_s, double dt_s, const char *dir,
                              ins_err *err);
    void (*notes)(const mc_result *res, double t0_s, double dt_s, char *buf, size_t len);
    /*
     * With MC_MODE_CV, a step mode's control variate (mc_step.c): cv_new makes the per-run
     * tangent-linear model (from one thread) and the errors its l is taken about, *nominal_m
     * [n·MC_N_CHAN] (malloc'd; the result keeps it: l's mean is nominal + the prediction's mean,
     * mc_run_stats.cv_lin_mean_m); cv_free releases the model; cv_run writes iteration it's
     * tangent-linear error l_m[n·MC_N_CHAN] (N, E, D, along, cross) from its covered IMU noise
     * du[6n] (mc_imu_make) and its measurements, with the mode's per-worker state as scratch;
     * INS_OK or INS_ERR_NOMEM.
     */
    ins_status (*cv_new)(const mc_mode_setup *s, void **cv, double **nominal_m, ins_err *err);
    void (*cv_free)(void *cv);
    ins_status (*cv_run)(const void *cv, void *state, const mc_mode_setup *s,
                         const mc_mode_iter *it, const double *du, double *l_m, ins_err *err);
    /* The flags a scene of the mode has (NULL: flags): a variant of the mode that its
       tangent-linear model does not cover drops MC_MODE_CV and MC_MODE_COVARIANCE. */
    unsigned (*scene_flags)(const mc_scene *scene, unsigned flags);
} mc_mode;

/* The rows, each at the end of its mode's file (modes/), and the table of them (mc_modes.c). */
extern const mc_mode mc_mode_free_inertial, mc_mode_dead_reckoning, mc_mode_ekf;
extern const mc_mode *const mc_modes[];
extern const size_t mc_n_modes;

/* mc_mode_flags - the MC_MODE_* flags of mode for scene (mc_mode.scene_flags). */
unsigned mc_mode_flags(const mc_mode *mode, const mc_scene *scene);

/* mc_mode_of - the row of the scene reader's mode id, or NULL when there is none. */
const mc_mode *mc_mode_of(mc_nav_mode id);

/* mc_mode_of_cfg - the row of cfg->mode, or of the scene's navigation mode (never NULL for a
 * scene the reader accepted). */
const mc_mode *mc_mode_of_cfg(const mc_run_cfg *cfg);

/*
 * mc_mode_stop_first - the first sample of the stop of a run of mode on scene's trajectory tr:
 * for a mode with MC_MODE_DRIVE the sample nearest outage_s (round((outage_s − t0)/dt), held
 * inside the trajectory: the outage sample of modes/ekf_gnss.c); 0 for every other mode, whose
 * trajectory the loader cut at outage_s, so that all of it is the stop.
 */
size_t mc_mode_stop_first(const mc_mode *mode, const mc_scene *scene, const traj *tr);

/* mc_mode_n_chan - the accumulator channels of mode with statistics st (NULL: the moments):
 * MC_N_CHAN (four times with the control variate) plus its extra channels. */
size_t mc_mode_n_chan(const mc_mode *mode, const mc_run_stats *st);

/* The driver's per-iteration step over a row's init/run/fini (mc_step.c). */
extern const mc_mode_lanes mc_step_lanes;

/*
 * mc_cv_channels - the control variate's channels of one sample (mc_run.h's MC_CV_*,
 * doc/statistics.md): beside the errors e in row[0..MC_N_CHAN), with l[MC_N_CHAN] the
 * tangent-linear error of the same sample, d = e² − l² (computed as r·(e + l)), r = e − l and
 * d·r into row[MC_CV_D + c], row[MC_CV_R + c], row[MC_CV_DR + c]. The one formula of the step
 * modes (mc_step.c) and of free_inertial's own lanes.
 */
void mc_cv_channels(double *row, const double *l);

/* mc_drive_store_pct - iteration k's |along|, |cross|, |down| and radial error at the report
 * steps into d->pct (when it is there), and its extremes into d->ext (when it is there), from
 * its errors err_m with stride channels per sample. */
void mc_drive_store_pct(const mc_drive *d, long k, const double *err_m, size_t stride);

/* mc_drive_errors - the errors N, E, D, along, cross at sample i of position p_n_m (m) into
 * e[MC_N_CHAN] (along/cross in the frame of the true heading, mc_run.h). */
void mc_drive_errors(const mc_drive *d, size_t i, const double p_n_m[3], double *e);

#endif
