/*
 * traj_steps.h - the typical time step of a sampled series, for the readers'
 * uniform-rate checks (traj_csv.c, traj_import.c). Judged against the median
 * step, one missing or repeated sample is one problem at its own line (the
 * mean step moved by a gap made every step "differ from the mean": 1990
 * problems, the gap's line never named).
 */
#ifndef TRAJ_STEPS_H
#define TRAJ_STEPS_H

#include <stddef.h>

/*
 * traj_median_step - the median of the n − 1 steps t[k·stride] −
 * t[(k−1)·stride] (the upper median for an even count); fallback when n < 2
 * or memory runs out.
 */
double traj_median_step(const double *t, size_t n, size_t stride, double fallback);

/*
 * traj_missing_samples - when step is m + 1 whole typical steps (m >= 1)
 * within rel_tol, m (samples missing before it); else 0.
 */
long traj_missing_samples(double step, double typical, double rel_tol);

#endif
