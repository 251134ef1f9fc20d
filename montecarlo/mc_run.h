/*
 * mc_run.h - the Monte-Carlo iteration driver.
 *
 * Iteration k (0-based) draws its noise from the random streams keyed by
 * (seed, k) (ins_rng.h), adds it to the trajectory's true IMU samples,
 * integrates the strap-down mechanism from the true initial state and
 * accumulates error(t) = estimate − truth per sample in five channels:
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
#include "ins_status.h"
#include "mc_scene.h"
#include "mc_stats.h"
#include "traj.h"

enum { MC_CHAN_NORTH = 0, MC_CHAN_EAST, MC_CHAN_DOWN, MC_CHAN_ALONG, MC_CHAN_CROSS, MC_N_CHAN };

/* Iterations per block: fixes the merge tree, so it must not depend on threads. */
#define MC_BLOCK_ITERATIONS 50

/* Channel names as used in file headers ("north", "east", ...). */
extern const char *const mc_chan_names[MC_N_CHAN];

/* What to run: everything a run needs, already validated. */
typedef struct mc_run_cfg {
    const mc_scene *scene; /* noise, record, gravity */
    const traj *tr;        /* ground truth */
    long iterations;       /* >= 1 */
    uint64_t seed;
    int threads;  /* >= 1 */
    int progress; /* 1: progress line on stderr */
} mc_run_cfg;

/* Result of a run. */
typedef struct mc_result {
    mc_acc *acc;     /* per sample × MC_N_CHAN statistics, owned */
    long iterations; /* iterations accumulated */
    int threads;     /* threads used */
    double wall_s;   /* wall time of the iterations (s) */
} mc_result;

/*
 * mc_imu_spec_from_scene - the scene's noise as an ins_imu_spec (SI).
 */
void mc_imu_spec_from_scene(const mc_scene *scene, ins_imu_spec *spec);

/*
 * mc_run_check - validate that scene and trajectory fit together (noise
 * record long enough for pre-period + trajectory, sizes) without running.
 * Returns INS_OK or INS_ERR_INPUT with a message naming the scene file.
 */
ins_status mc_run_check(const mc_run_cfg *cfg, ins_err *err);

/*
 * mc_run - run the Monte Carlo. Returns INS_OK and *res (free with
 * mc_result_free), or an error: INS_ERR_INPUT (scene and trajectory do not
 * fit), INS_ERR_NOMEM, INS_ERR_NUMERIC (an iteration failed: the message
 * names the iteration and time). *res untouched on failure.
 */
ins_status mc_run(const mc_run_cfg *cfg, mc_result *res, ins_err *err);

/* mc_result_free - release what mc_run allocated in res (not res itself). */
void mc_result_free(mc_result *res);

/*
 * mc_iteration_errors - run iteration k alone and write its errors,
 * err_out[step·MC_N_CHAN + chan] (n samples × MC_N_CHAN). For tests and
 * sample-trajectory output; same numbers as iteration k of mc_run.
 */
ins_status mc_iteration_errors(const mc_run_cfg *cfg, long k, double *err_out, ins_err *err);

#endif
