/*
 * mc_tradeoff.h - white noise against bias instability of one sensor
 * (strapsim tradeoff): the exact variance at one sample and channel is
 * linear in each term's variance, so with every axis of the sensor at white
 * density Q and bias instability S (gyro: mdps/√Hz and °/h; accelerometer:
 * µg/√Hz and µg) and the scene's other terms unchanged,
 *     Var(Q, S) = Q²·v_arw + S²·v_bis + v_rest.
 */
#ifndef MC_TRADEOFF_H
#define MC_TRADEOFF_H

#include <stddef.h>

#include "ins_status.h"
#include "mc_run.h"
#include "mc_scene.h"
#include "traj.h"

typedef struct mc_tradeoff_vars {
    double v_arw;  /* m² per unit² of the white density, all three axes of the sensor */
    double v_bis;  /* m² per unit² of the bias instability, all three axes */
    double v_rest; /* m², every other term of the scene */
} mc_tradeoff_vars;

/* The units of the two axes of sensor s's map: white density and bias instability (SI per
 * unit) and their column names ("gyro_arw_mdps_rthz", "gyro_bis_dph"). */
typedef struct mc_tradeoff_units {
    double white_si, bis_si;
    const char *white_col, *bis_col;
} mc_tradeoff_units;
mc_tradeoff_units mc_tradeoff_units_of(ins_sensor s);

/*
 * mc_tradeoff_split - the three coefficients of sensor s at sample k, channel chan.
 * Returns INS_OK, INS_ERR_INPUT when a term of the scene has no exact
 * prediction, or an error of mc_predict_run.
 */
ins_status mc_tradeoff_split(const mc_scene *scene, const traj *tr, ins_sensor s, size_t k,
                             int chan, mc_tradeoff_vars *tv, ins_err *err);

/*
 * mc_tradeoff_bis_dph - the BIS (map units) on the frontier k_sigma·σ = limit_m
 * for white density arw (map units): √((L²/k² − v_rest − Q²·v_arw)/v_bis); NaN
 * beyond the frontier's end.
 */
double mc_tradeoff_bis_dph(const mc_tradeoff_vars *tv, double k_sigma, double limit_m,
                           double arw_mdps_rthz);

/*
 * mc_tradeoff_point - point i of n (n >= 2) on the frontier, the quarter
 * ellipse Q²·v_arw + S²·v_bis = L²/k² − v_rest, at equal steps of its angle:
 * Q = Q_max·cos θ, S = S_max·sin θ, θ = (π/2)·i/(n−1). Equal steps in Q
 * crowd the BIS end and leave the white end jagged (S ∝ √(Q_max − Q)
 * there); equal angles resolve both. Returns 0 when the requirement cannot
 * be met (L²/k² <= v_rest or a coefficient is 0).
 */
int mc_tradeoff_point(const mc_tradeoff_vars *tv, double k_sigma, double limit_m, long i, long n,
                      double *q, double *s);

#define MC_TRADEOFF_MAX_TIMES 8

/* What a trade-off asks: the requirement k_sigma·σ(axis) <= limit_m for sensor, and the points
 * on each frontier. */
typedef struct mc_tradeoff_req {
    int axis; /* the channel, MC_CHAN_* */
    double k_sigma, limit_m;
    int sensor;  /* ins_sensor */
    long points; /* on each frontier, >= 2 */
} mc_tradeoff_req;

/* One time's frontier: the time since the start (s) and the coefficients there. */
typedef struct mc_tradeoff_time {
    double t_s;
    mc_tradeoff_vars tv;
} mc_tradeoff_time;

/*
 * mc_tradeoff_times - the coefficients at each of the n times at_s (s since
 * the start; n <= MC_TRADEOFF_MAX_TIMES) into tt, each checked. Returns
 * INS_OK, INS_ERR_INPUT for a time beyond the trajectory, INS_ERR_NUMERIC
 * when the requirement cannot be met at a time even by a noise-free
 * sensor, or the split's failure.
 */
ins_status mc_tradeoff_times(const mc_scene *scene, const traj *tr, const mc_tradeoff_req *q,
                             const double *at_s, size_t n, mc_tradeoff_time *tt, ins_err *e);

/* mc_tradeoff_frontier - point i of tt's frontier: white density *w, bias instability *b (the
 * map's units) and the k-sigma error *e_m (m). */
void mc_tradeoff_frontier(const mc_tradeoff_req *q, const mc_tradeoff_time *tt, long i, double *w,
                          double *b, double *e_m);

/* mc_tradeoff_scene - the scene's own values on the map's axes (the RMS over the three axes: what
 * the same variance on every axis gives) into *w, *b, and its k-sigma error at tt (m). */
double mc_tradeoff_scene(const mc_scene *sc, const mc_tradeoff_req *q, const mc_tradeoff_time *tt,
                         double *w, double *b);

#endif
