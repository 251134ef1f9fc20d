/*
 * mc_aided.h - the Monte-Carlo driver of the aided navigation modes (scene `navigation: mode:`,
 * doc/odometry.md "The aided driver").
 *
 * One const row per mode (mc_aided_modes[]): its name, what it needs, and three functions. Per
 * iteration k the driver makes the noisy IMU of k (mc_imu_gen: the streams and code of
 * mc_run), the odometry measurements of k (ins_odo_measure: its own streams), calls the mode's
 * run, which writes the navigated position per sample, and accumulates the errors N, E, D,
 * along, cross (MC_CHAN_*, as mc_run) plus the mode's own extra channels in an mc_acc, in
 * blocks of MC_BLOCK_ITERATIONS merged in block order: the same bits for any thread count.
 *
 * Progress on stderr as mc_run's (mc_progress_print, cfg->progress); the report times, the
 * percentiles and the precision stop of mc_run_stats (mc_aided_run_stats); checkpoints, stop
 * and resume, MPI ranks (mc_aided_run_resumable); the sample paths of outputs samples and
 * export (mc_aided_iterations_errors). Not supported here: the control variate.
 */
#ifndef MC_AIDED_H
#define MC_AIDED_H

#include <stddef.h>

#include "ins_odo.h"
#include "ins_status.h"
#include "ins_strapdown.h"
#include "mc_run.h"
#include "mc_scene.h"
#include "traj.h"
#include "traj_nav.h"

/* What a mode needs (mc_aided_mode.needs). */
enum { MC_AIDED_NEEDS_IMU = 1u << 0, MC_AIDED_NEEDS_ODO = 1u << 1 };

/* The bit of one IMU axis in mc_aided_mode.imu_axes (sensor: ins_sensor, axis 0..2). */
#define MC_AIDED_AXIS(sensor, axis) (1u << (3u * (unsigned)(sensor) + (unsigned)(axis)))

/* Set-up of a run, the same for every iteration (valid for the driver's call). */
typedef struct mc_aided_setup {
    const mc_scene *scene;          /* the scene: scene->odo, scene->imu, the mode's own keys */
    const traj *tr;                 /* the truth (for what a mode does not navigate: the height) */
    const traj_nav_input *nav;      /* the prepared input: dt, g, true x0 */
    const ins_odo_truth *odo_truth; /* the odometry's truth (NULL: the mode does not need it) */
} mc_aided_setup;

/* The inputs of iteration k (valid during the mode's run call only). */
typedef struct mc_aided_iter {
    long k;                   /* iteration */
    const ins_nav_state *x0;  /* iteration k's initial state (with the scene's initial: draw) */
    const double *gyro_radps; /* [3n] noisy ω_b of iteration k (NEEDS_IMU) */
    const double *fsp_mps2;   /* [3n] noisy f_b of iteration k (NEEDS_IMU) */
    const ins_odo_meas *odo;  /* iteration k's odometry measurements (NEEDS_ODO) */
} mc_aided_iter;

/*
 * One navigation mode. init: the per-worker state (called once per worker thread, from one
 * thread at a time; *state may stay NULL); run: iteration it into pos_n_m[3n] (N, E, D per
 * sample, m) and, when n_extra > 0, extra[n·n_extra] (its own per-sample channels, accumulated
 * after the MC_N_CHAN error channels, e.g. a filter's NEES); fini: release the state.
 */
typedef struct mc_aided_mode {
    const char *name; /* the scene's navigation.mode name */
    mc_nav_mode id;
    unsigned needs;    /* MC_AIDED_NEEDS_* */
    size_t n_extra;    /* extra accumulator channels */
    unsigned imu_axes; /* the noisy IMU axes it reads (MC_AIDED_AXIS bits; 0: all six); the
                          others hold the true signal (mc_imu_gen_new) */
    ins_status (*init)(const mc_aided_setup *s, void **state, ins_err *err);
    ins_status (*run)(void *state, const mc_aided_setup *s, const mc_aided_iter *it,
                      double *pos_n_m, double *extra, ins_err *err);
    void (*fini)(void *state);
} mc_aided_mode;

/* The rows, in mc_nav_mode order where they exist. */
extern const mc_aided_mode mc_aided_modes[];
extern const size_t mc_aided_n_modes;

/* mc_aided_mode_of - the row of mode id, or NULL when there is none. */
const mc_aided_mode *mc_aided_mode_of(mc_nav_mode id);

/*
 * mc_aided_run - the Monte Carlo of cfg (scene, trajectory, iterations, seed, threads;
 * progress, nav as mc_run) in the mode `mode` (NULL: the scene's nav_mode). res->acc holds
 * MC_N_CHAN + mode->n_extra channels per sample. Returns INS_OK and *res (mc_result_free), or
 * INS_ERR_INPUT (no such mode, scene and trajectory do not fit), INS_ERR_NOMEM,
 * INS_ERR_NUMERIC (an iteration failed: the message names it).
 */
ins_status mc_aided_run(const mc_run_cfg *cfg, const mc_aided_mode *mode, mc_result *res,
                        ins_err *err);

/*
 * mc_aided_run_stats - mc_aided_run with the statistics of *stats beyond the moments (NULL or
 * zero: mc_aided_run): the report steps and, with stats->percentiles, |along|, |cross|, |down|
 * and the radial error at them per iteration in res->pct (mc_result.pct's layout; into
 * stats->pct_buf, or the driver's own array when it is NULL); with stats->precision the stop
 * rule of mc_run (its χ² interval: no control variate) after each whole merged block from 200
 * iterations on (res->precision_met); res->stats = *stats. The control variate (stats->cv) is
 * not supported: INS_ERR_INPUT.
 */
ins_status mc_aided_run_stats(const mc_run_cfg *cfg, const mc_aided_mode *mode,
                              const mc_run_stats *stats, mc_result *res, ins_err *err);

/*
 * mc_aided_run_resumable - mc_aided_run_stats (rs->stats) that starts after rs->start_block
 * merged blocks (rs->start_acc: their statistics, of MC_N_CHAN + mode->n_extra channels) and
 * checkpoints and stops as mc_run_resumable (mc_run.h): a checkpoint after a whole block when
 * rs->checkpoint_interval_s has passed (the first at once), before a partial last block, after
 * the last block and on a stop (rs->should_stop, polled between rounds of one block per worker:
 * the blocks under way are finished and merged). The merge sequence is the same whether a run
 * goes straight through or is cut after whole blocks and resumed: the same bits. Under mpirun
 * (mc_mpi_size() > 1) one worker per rank, the blocks spread over the ranks and merged on
 * rank 0 (mc_mpi.h: the same bits for any rank count; no stop, rank 0 alone checkpoints and
 * holds the total). rs NULL is
 * mc_aided_run. Returns as mc_aided_run, plus INS_ERR_INPUT when start_acc does not fit; a
 * stopped run returns INS_OK with res->interrupted = 1.
 */
ins_status mc_aided_run_resumable(const mc_run_cfg *cfg, const mc_aided_mode *mode,
                                  const mc_run_resume *rs, mc_result *res, ins_err *err);

/*
 * mc_aided_iterations_errors - iterations k0 .. k0+count−1 in mode (NULL: the scene's) alone,
 * one after the other on one worker set up once, on_errors(ctx, k, err_m) after each with
 * err_m[n·MC_N_CHAN] the numbers iteration k of mc_aided_run accumulates (valid during the
 * call only): mc_iterations_errors of an aided scene (mc_run.h; samples.csv, the export).
 */
ins_status mc_aided_iterations_errors(const mc_run_cfg *cfg, const mc_aided_mode *mode, long k0,
                                      long count, mc_errors_fn on_errors, void *ctx, ins_err *err);

/*
 * mc_aided_iteration_errors - iteration k alone in mode (NULL: the scene's), its errors into
 * err_out[n·MC_N_CHAN] (the numbers iteration k of mc_aided_run accumulates). For tests.
 */
ins_status mc_aided_iteration_errors(const mc_run_cfg *cfg, const mc_aided_mode *mode, long k,
                                     double *err_out, ins_err *err);

#endif
