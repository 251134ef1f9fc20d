/*
 * mc_run.h - the one Monte-Carlo driver (mc_driver.c) of every navigation mode (mc_mode.h).
 *
 * Iteration k (0-based) draws its noise from the random streams keyed by
 * (seed, k) (ins_rng.h), adds it to the trajectory's true IMU samples,
 * navigates in the run's mode (free inertial: the strap-down mechanism) from
 * the true initial state (plus, with a scene's initial:, the draw of
 * ins_init_draw, its own stream) and accumulates error(t) = estimate − truth
 * per sample in five channels (and the mode's extra ones):
 * north, east, down, along-track, cross-track (MC_CHAN_*). Along- and
 * cross-track are the horizontal error in the frame of the true heading ψ at
 * that sample: along = δN·cosψ + δE·sinψ, cross = −δN·sinψ + δE·cosψ
 * (cross > 0 = to the right).
 *
 * Threads take blocks of MC_BLOCK_ITERATIONS iterations; block accumulators
 * are merged into the total strictly in block order, so the result is the
 * same bits for any thread count. Memory does not grow with iterations.
 */
#ifndef MC_RUN_H
#define MC_RUN_H

#include <stdint.h>

#include "ins_closed_form.h"
#include "ins_strapdown_quat.h"
#include "ins_status.h"
#include "mc_scene.h"
#include "mc_stats.h"
#include "traj.h"
#include "traj_nav.h"

enum { MC_CHAN_NORTH = 0, MC_CHAN_EAST, MC_CHAN_DOWN, MC_CHAN_ALONG, MC_CHAN_CROSS, MC_N_CHAN };

/* Iterations per block: fixes the merge tree, so it must not depend on threads. */
#define MC_BLOCK_ITERATIONS 50

/*
 * Least iterations before a precision goal (mc_run_stats.precision) is
 * tested: the intervals need a few hundred. The test follows each whole
 * block from there on except the last, so a run of at most this many
 * iterations never tests it.
 */
#define MC_PRECISION_MIN_ITERATIONS (4 * MC_BLOCK_ITERATIONS)

/*
 * Control variate (mc_run_stats.cv, doc/statistics.md): beside the errors e, the
 * accumulator holds per sample and channel c, at c + MC_CV_D, MC_CV_R,
 * MC_CV_DR: d = e² − l², r = e − l and d·r, l the tangent-linear error of
 * the same iteration (ins_linear.h) driven by the terms the exact prediction
 * covers. MC_CV_N_CHAN channels in all (MC_N_CHAN without it).
 */
enum { MC_CV_D = MC_N_CHAN, MC_CV_R = 2 * MC_N_CHAN, MC_CV_DR = 3 * MC_N_CHAN };
#define MC_CV_N_CHAN (4 * MC_N_CHAN)

/* Percentile channels per report time (mc_run_stats.percentiles): |along|, |cross|, |down|, radial.
 */
enum { MC_PCT_ALONG = 0, MC_PCT_CROSS, MC_PCT_DOWN, MC_PCT_RADIAL, MC_PCT_N_CHAN };

/*
 * Per-iteration extremes over the stop (mc_run_stats.extremes, mc_result.ext): the largest and
 * least cross-track and along-track error of the iteration's path from the stop's first sample
 * (mc_run_stop_first: the whole record but in mode ekf_gnss, whose stop begins at the outage),
 * for the departure probability (mc_departure.h).
 */
enum { MC_EXT_CROSS_MAX = 0, MC_EXT_CROSS_MIN, MC_EXT_ALONG_MAX, MC_EXT_ALONG_MIN, MC_EXT_N };

/*
 * The grid of the stop: of the stop's m = n − k0 samples k0 .. n−1 (k0 = mc_run_stop_first: 0
 * but in mode ekf_gnss, whose trajectory holds the drive before the outage too), at most
 * MC_GRID_MAX_TIMES samples, every ⌈(m−1)/MC_GRID_MAX_TIMES⌉-th counted back from the last (the
 * last included, k0 not): the samples of the exact departure probability (mc_departure.h) and
 * those at which a run with percentiles keeps each iteration's |along|, |cross|, |down| and
 * radial error (mc_result.grid), so that the worst point of each percentile covers the whole
 * stop (doc/departure.md). Grid sample g is sample k0 + mc_run_grid_step(m, g).
 */
#define MC_GRID_MAX_TIMES 100

/*
 * Most iteration-samples a run keeps on the grid of the stop (iterations × grid samples): 10⁶,
 * 32 MB of doubles and at most ~90 MB in a checkpoint's strapsim.pct (10 000 iterations at
 * 100 samples). A larger run keeps none: its percentiles' worst is over the report times only
 * (the table says so), so that the grid never dominates a long run's memory or checkpoints.
 */
#define MC_GRID_MAX_ROWS 1000000L

/* Channel names as used in file headers ("north", "east", ...). */
extern const char *const mc_chan_names[MC_N_CHAN];

struct mc_mode;

/* What to run: everything a run needs, already validated. */
typedef struct mc_run_cfg {
    const mc_scene *scene; /* noise, record, gravity */
    const traj *tr;        /* ground truth */
    long iterations;       /* >= 1 */
    uint64_t seed;
    int threads;                     /* >= 1 */
    int progress;                    /* 1: progress on stderr (iterations, elapsed, ETA) */
    double progress_line_s;          /* with progress: 0: one line rewritten in place (a terminal);
                                        > 0: a new line every progress_line_s seconds and one at the
                                        end if any was printed (a log file: Slurm, nohup) */
    const char *progress_label;      /* with progress: what is running ("term 3/13 gyro x BIS"),
                                        printed first; NULL: nothing */
    const traj_nav_input *nav;       /* the prepared input of tr (traj_nav_input_make with the
                                        scene's gravity: f_b, g, x0), or NULL: made from tr and
                                        scene->gravity_on by the run itself */
    const mc_scene *navigator_scene; /* the scene the mode's navigator takes its model and
                                        tuning from (mc_mode_setup.scene), the sensors' errors
                                        staying scene's; NULL: scene (an EKF budget's
                                        single-source row: the whole scene, so the filter stays
                                        tuned for every source, mc_budget.h) */
    const struct mc_mode *mode;      /* the navigation mode's row to run (mc_mode.h); NULL: the
                                        scene's (mc_mode_of(scene->nav_mode)) */
} mc_run_cfg;

/* What a run accumulates beyond the plain moments (doc/statistics.md); zero = off. */
typedef struct mc_run_stats {
    int cv;                      /* 1: control variate (MC_CV_*), one tangent-linear pass per
                                    iteration; needs the scene's Euler model (ins_linear_new) */
    const double *cv_lin_var_m2; /* cv with precision: exact linear variance of the covered terms
                                    [n·MC_N_CHAN] (mc_predict), and their mean (NULL: 0) */
    const double *cv_lin_mean_m;
    double precision;           /* > 0: stop after the first whole block at which every 95 %
                                   half-width of 1σ along, cross, down at the report steps is at
                                   most precision·σ (decided in merge order); iterations is the
                                   maximum */
    const size_t *report_steps; /* the report times' sample indices, the last sample included */
    size_t n_report;            /* their number; 0: the last sample only */
    int percentiles;            /* 1: keep |along|, |cross|, |down| and the radial error at the
                                   report steps of every iteration (mc_result.pct), and for a
                                   run from the start at the grid of the stop too
                                   (mc_result.grid) */
    int extremes;               /* 1: keep each iteration's extremes (mc_result.ext); a run
                                   from the start only (else ext stays NULL); under MPI
                                   they travel to rank 0 with their block */
    double *pct_buf;            /* percentiles: the caller's array of cfg->iterations rows
                                   (mc_result.pct layout) with the rows of the resumed blocks
                                   filled (a resumed run), or NULL: the driver allocates it, for
                                   a run from the start only */
    double *grid_buf;           /* percentiles: the caller's array of cfg->iterations rows of
                                   mc_run_grid_n(m)·MC_PCT_N_CHAN (mc_result.grid layout; m the stop's samples) with
                                   the rows of the resumed blocks filled, or NULL: the driver
                                   allocates it, for a run from the start only */
} mc_run_stats;

/* Samples clipped by the range (imu range_dps / range_g) per sensor and body axis. */
typedef struct mc_clip_count {
    long n[INS_N_SENSORS][3]; /* [ins_sensor][axis] */
} mc_clip_count;

/* Result of a run. */
typedef struct mc_result {
    mc_acc *acc;               /* per sample × MC_N_CHAN statistics, owned */
    long iterations;           /* iterations accumulated */
    int threads;               /* threads used */
    double wall_s;             /* wall time of the iterations (s) */
    int interrupted;           /* 1: stopped by mc_run_resume.should_stop before the last block */
    long handovers;            /* iterations of this call whose Euler mechanism handed over to the
                                  quaternion one (scene euler_singularity: handover); a resumed run
                                  counts only the iterations it ran itself */
    double handover_first_t_s; /* earliest hand-over time among them (s), 0 if none */
    mc_clip_count clipped;     /* navigation-window samples clipped to ±range, summed over the
                                  iterations of this call (as handovers; not across MPI ranks) */
    mc_run_stats stats;        /* the statistics options of the run (mc_run_resume.stats; its
                                  arrays are the caller's); zero: plain */
    int precision_met;         /* 1: stats.precision reached: stopped before cfg->iterations */
    int pct_owned;             /* 1: pct is the driver's (freed by mc_result_free), 0: pct_buf */
    int grid_owned;            /* 1: grid is the driver's (freed by mc_result_free), 0: grid_buf */
    double *cv_nominal_m;      /* stats.cv: [n·MC_N_CHAN] errors of the noise-free run (the
                                  linearisation point: E[l] = this + the prediction's mean), owned */
    double *pct;               /* stats.percentiles: [iteration · n_report + r] · MC_PCT_N_CHAN +
                                  channel, iterations rows: stats.pct_buf, or the driver's own
                                  for a run from the start (pct_owned); NULL otherwise */
    double *ext;               /* stats.extremes: [iteration·MC_EXT_N + MC_EXT_*], owned; NULL
                                  otherwise (a resumed run); under MPI rank 0's is complete */
    double *grid; /* stats.percentiles: |along|, |cross|, |down|, radial at the grid of the
                     stop, [(iteration · mc_run_grid_n(m) + g) · MC_PCT_N_CHAN + channel], m = n − stop_first:
                     stats.grid_buf, or the driver's own for a run from the start
                     (grid_owned); NULL otherwise (a resumed run without grid_buf); under MPI
                     rank 0's is complete */
    size_t stop_first; /* the stop's first sample (mc_run_stop_first): ext and grid cover
                          samples stop_first .. n−1, and so do the report's worst points */
} mc_result;

/*
 * Checkpoint callback: total holds the merged statistics of blocks
 * [0, blocks), all of them whole (blocks·MC_BLOCK_ITERATIONS iterations).
 * Called with the driver's lock held, from a worker thread or from the thread
 * of mc_run_resumable, never twice at once. A status other than INS_OK stops
 * the run with that status and message.
 */
typedef ins_status (*mc_checkpoint_fn)(void *ctx, const mc_acc *total, long blocks, ins_err *err);

/* Resume, interruption and checkpoints of a run (mc_run_resumable); zero = off. */
typedef struct mc_run_resume {
    const mc_acc *start_acc; /* statistics of blocks [0, start_block), or NULL (start_block 0) */
    long start_block;        /* first block to run */
    int (*should_stop)(void *ctx); /* non-NULL and returning non-zero: claim no more blocks, finish
                                      the ones under way, checkpoint, return interrupted; called
                                      with the driver's lock held, from any of its threads */
    void *stop_ctx;                /* should_stop's argument */
    mc_checkpoint_fn checkpoint;   /* NULL: no checkpoints */
    void *checkpoint_ctx;
    double checkpoint_interval_s; /* least time between two checkpoints (s), 0: every block */
    const mc_run_stats *stats;    /* NULL: the plain moments only, at the last sample */
} mc_run_resume;

/*
 * mc_mechanism_of - the strap-down mechanism a scene selects (mechanism:
 * euler | quaternion, euler_singularity: stop | handover), one row of a const
 * table of ins_mechanism_type (ins_strapdown_quat.h). Never NULL.
 */
const ins_mechanism_type *mc_mechanism_of(const mc_scene *scene);

/*
 * mc_run_check - validate that scene and trajectory fit together (noise
 * record long enough for pre-period + trajectory, sizes) without running.
 * Returns INS_OK or INS_ERR_INPUT with a message naming the scene file.
 */
ins_status mc_run_check(const mc_run_cfg *cfg, ins_err *err);

/*
 * mc_run - run the Monte Carlo. Returns INS_OK and *res (free with
 * mc_result_free), or an error: INS_ERR_INPUT (scene and trajectory do not
 * fit, or, cfg->mode NULL, a scene whose navigation mode is not free_inertial:
 * a caller that does not name the mode never runs an aided scene as free
 * inertial; mc_run_resumable runs the scene's mode), INS_ERR_NOMEM,
 * INS_ERR_NUMERIC (an iteration failed: the message names the iteration and time). *res untouched
 * on failure.
 */
ins_status mc_run(const mc_run_cfg *cfg, mc_result *res, ins_err *err);

/*
 * mc_run_resumable - mc_run that starts after start_block merged blocks and
 * checkpoints. The merge sequence (blocks merged one by one in block order
 * into the total) is the same whether a run goes straight through or is cut
 * after whole blocks and resumed, so the result has the same bits. A
 * checkpoint is taken: after a whole block when checkpoint_interval_s has
 * passed since the last one; just before merging a partial last block (so
 * that a checkpoint always holds whole blocks, and a run extended to more
 * iterations recomputes that block in full); after the last block; and on
 * interruption. Runs the mode of cfg (mc_mode_of_cfg: cfg->mode, or the
 * scene's); res->acc holds mc_mode_n_chan channels per sample. Under mpirun
 * (mc_mpi_size() > 1) one worker per rank, the blocks spread over the ranks
 * and merged on rank 0 (mc_mpi.h: the same bits for any rank count; no stop,
 * rank 0 alone checkpoints and holds the total). rs NULL is mc_run without
 * its refusal. Returns as mc_run, plus INS_ERR_INPUT when
 * start_acc does not fit (shape, count start_block·MC_BLOCK_ITERATIONS, more
 * than cfg->iterations); an interrupted run returns INS_OK with
 * res->interrupted = 1 and the statistics of the blocks merged so far.
 */
ins_status mc_run_resumable(const mc_run_cfg *cfg, const mc_run_resume *rs, mc_result *res,
                            ins_err *err);

/* mc_run_n_chan - the accumulator channels: MC_CV_N_CHAN with st->cv, else MC_N_CHAN (st NULL). */
size_t mc_run_n_chan(const mc_run_stats *st);

/* mc_run_n_report - the number of report times of st (n_report, or 1: the last sample). */
size_t mc_run_n_report(const mc_run_stats *st);

/* mc_run_report_step - the sample index of report time r < mc_run_n_report(st) of n samples. */
size_t mc_run_report_step(const mc_run_stats *st, size_t n, size_t r);

/*
 * mc_run_stop_first - the first sample of the stop of cfg's run (mc_mode_stop_first of its mode,
 * mc_mode_of_cfg, on the navigator's scene): the outage sample in mode ekf_gnss, 0 in every
 * other mode. The outputs about the stop (its grid, the extremes, the worst points) cover
 * samples mc_run_stop_first .. n−1; the per-sample ones (the accumulator) the whole record.
 */
size_t mc_run_stop_first(const mc_run_cfg *cfg);

/* mc_run_grid_n - the samples of the grid of the stop (MC_GRID_MAX_TIMES) of n >= 1 samples:
 * (n−1)/⌈(n−1)/MC_GRID_MAX_TIMES⌉, at least 1. */
size_t mc_run_grid_n(size_t n);

/* mc_run_grid_kept - 1 when a run of iterations on a stop of n samples keeps its grid
 * (iterations · mc_run_grid_n(n) <= MC_GRID_MAX_ROWS), else 0. */
int mc_run_grid_kept(long iterations, size_t n);

/* mc_run_grid_step - the sample index of grid sample g < mc_run_grid_n(n): n−1 − (m−1−g)·stride,
 * stride = ⌈(n−1)/MC_GRID_MAX_TIMES⌉ (ascending; the last is n−1). */
size_t mc_run_grid_step(size_t n, size_t g);

/*
 * Progress on stderr (mc_run_cfg.progress) of a driver that merges blocks in order, in
 * mc_run's format: mc_progress_print after each merge with the iterations merged so far
 * (it) and done = 1 at the last block; it prints on a terminal at most 5 times a second
 * and at the end, in line mode every progress_line_s and at the end only after an earlier
 * line. Start with p = {t_start_s = mc_progress_now_s(), t_last_print_s = 0, count_start =
 * the iterations already merged (a resumed run), printed = 0}.
 */
typedef struct mc_progress {
    double t_start_s, t_last_print_s; /* CLOCK_MONOTONIC seconds */
    long count_start;                 /* iterations before this call (left out of the rate) */
    int printed;                      /* a progress line has been printed */
} mc_progress;

void mc_progress_print(const mc_run_cfg *cfg, mc_progress *p, long it, int done);

/* mc_progress_now_s - the CLOCK_MONOTONIC time (s) of mc_progress. */
double mc_progress_now_s(void);

/* mc_result_free - release what mc_run allocated in res (not res itself). */
void mc_result_free(mc_result *res);

/*
 * mc_iteration_errors - run iteration k alone and write its errors,
 * err_out[step·MC_N_CHAN + chan] (n samples × MC_N_CHAN). For tests and
 * sample-trajectory output; same numbers as iteration k of mc_run.
 */
ins_status mc_iteration_errors(const mc_run_cfg *cfg, long k, double *err_out, ins_err *err);

/*
 * mc_iterations_errors - iterations k0 .. k0+count−1 alone, one after the
 * other on one worker that is set up once (the trajectory's derived arrays,
 * the noise generators): after each, on_errors(ctx, k, err_m) with err_m as
 * mc_iteration_errors writes it (valid during the call only). The same
 * numbers as mc_iteration_errors(cfg, k) for each k, at the cost of the
 * iterations alone, in the mode of cfg (mc_mode_of_cfg). Returns as
 * mc_iteration_errors, stopping at the first
 * failing iteration (on_errors was called for the ones before it).
 */
typedef void (*mc_errors_fn)(void *ctx, long k, const double *err_m);
ins_status mc_iterations_errors(const mc_run_cfg *cfg, long k0, long count, mc_errors_fn on_errors,
                                void *ctx, ins_err *err);

/*
 * mc_iteration_imu - the noisy IMU samples iteration k's strapdown consumes:
 * gyro_out[3·i + axis] = ω_b (rad/s) and fsp_out[3·i + axis] = f_b (m/s²,
 * the specific force, gravity included when the scene has it on) for the
 * trajectory's n samples. The same numbers as iteration k of mc_run (same
 * streams, same code). Returns as mc_iteration_errors.
 */
ins_status mc_iteration_imu(const mc_run_cfg *cfg, long k, double *gyro_out, double *fsp_out,
                            ins_err *err);

#endif
