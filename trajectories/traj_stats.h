/*
 * traj_stats.h - what a trajectory asks of the car: peak longitudinal and
 * lateral acceleration and jerk, the distance and where it stops (printed
 * by `strapsim generate`).
 */
#ifndef TRAJ_STATS_H
#define TRAJ_STATS_H

#include "traj.h"

/*
 * Speed below which the car counts as standing (m/s): 1 µm/s, far below
 * the tail of a raised-cosine release (v ∝ τ³: 0.01 m/s still 0.09 s before
 * a 3.8 m/s² stop's end) and far above the generator's rounding (1e-13).
 */
#define TRAJ_STANDSTILL_MPS 1e-6

typedef struct traj_drive_stats {
    double peak_long_mps2;      /* max |a_b,x|: braking or driving (body x forward) */
    double peak_lat_mps2;       /* max |a_b,y| */
    double peak_jerk_long_mps3; /* max |Δa_b,x / Δt| between samples */
    double peak_jerk_lat_mps3;  /* max |Δa_b,y / Δt| */
    double distance_m;          /* horizontal path length, trapezoidal in the speed */
    double stop_t_s;            /* first time (from the start) the horizontal speed is below
                                   TRAJ_STANDSTILL_MPS after it was above; -1: no stop */
    double stop_distance_m;     /* path length up to stop_t_s (distance_m without a stop) */
} traj_drive_stats;

/* traj_drive_stats_of - the figures of tr (n >= 2). */
void traj_drive_stats_of(const traj *tr, traj_drive_stats *s);

#endif
