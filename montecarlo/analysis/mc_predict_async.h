/*
 * mc_predict_async.h - the exact linear prediction (mc_predict_run_until) on a thread of its own,
 * so that a caller runs the Monte Carlo meanwhile: `strapsim run`'s exact column beside its
 * iterations. The prediction reads the scene and the trajectory only, draws no random number
 * and makes its FFTW plans under FFTW's planner lock (ins_fft_planner_safe), so its result
 * has the bits of mc_predict_run_at called alone, and the Monte Carlo's too: only the wall
 * time changes (on the shipped GNSS drive, ekf_gnss, the covariance analysis of its closed
 * loop is about as long as the control variate's tangent that the Monte Carlo builds first;
 * tests/bench_gnss.c "run").
 */
#ifndef MC_PREDICT_ASYNC_H
#define MC_PREDICT_ASYNC_H

#include <stddef.h>

#include "ins_status.h"
#include "mc_predict.h"
#include "mc_scene.h"
#include "traj.h"

/* A prediction under way (opaque). */
typedef struct mc_predict_async mc_predict_async;

/*
 * mc_predict_async_start - start mc_predict_run_until(scene, tr, steps, n_steps) on a new
 * thread into *job, stopped by mc_predict_async_cancel or by the caller's poll stop (NULL:
 * none; copied, its should_stop called from the prediction's thread, so it must be safe
 * there: `strapsim run` gives the stop signals' mc_stop_requested). scene and tr must stay
 * valid and unchanged until mc_predict_async_join; steps is copied. When no thread can be
 * started the prediction runs here, before the return (the same result, no overlap, and only
 * stop can stop it). Returns INS_OK (join *job exactly once), or INS_ERR_NOMEM (*job NULL).
 */
ins_status mc_predict_async_start(const mc_scene *scene, const traj *tr, const size_t *steps,
                                  size_t n_steps, const mc_predict_stop *stop,
                                  mc_predict_async **job, ins_err *err);

/*
 * mc_predict_async_cancel - ask job (NULL: nothing) to stop at the prediction's next poll
 * (mc_predict_stop: once per term, and per weighted sum of a closed loop's analysis), so that
 * mc_predict_async_join returns soon with INS_CANCELLED, unless the prediction had ended.
 * Called from the thread that started it, any time before the join.
 */
void mc_predict_async_cancel(mc_predict_async *job);

/*
 * mc_predict_async_join - wait for job, release it and return what mc_predict_run_until
 * returned: its status (INS_CANCELLED when it was stopped before its end: no result), *p
 * (free with mc_predict_free; untouched on failure and when cancelled) and its message in
 * err. job NULL: INS_ERR_INPUT.
 */
ins_status mc_predict_async_join(mc_predict_async *job, mc_predict *p, ins_err *err);

#endif
