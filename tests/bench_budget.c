/*
 * bench_budget.c - benchmark of the exact linear prediction against the
 * Monte-Carlo budget for the same scene (the default in-lane stop, twelve
 * terms). Prints figures; it does not pass or fail.
 *
 *   bench_budget SOURCE_ROOT [ITERATIONS] [THREADS]
 *
 * Figures: wall time of mc_predict_run (all terms, σ(t) at every sample,
 * all five channels), of mc_budget_run (13 Monte Carlos of ITERATIONS,
 * default the scene's 3000, which includes one prediction), and their ratio.
 */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "mc_budget.h"
#include "mc_scene.h"
#include "traj.h"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: bench_budget SOURCE_ROOT [ITERATIONS] [THREADS]\n");
        return 2;
    }
    char path[4096];
    snprintf(path, sizeof path, "%s/scenarios/aggressive_in_lane_stop.yaml", argv[1]);
    mc_scene sc;
    traj *tr = NULL;
    ins_err e;
    if (mc_scene_read(path, &sc, &e) != INS_OK || traj_read_csv(sc.trajectory_path, &tr, &e)) {
        fprintf(stderr, "bench_budget: %s\n", e.msg);
        return 1;
    }
    const long iterations = argc > 2 ? atol(argv[2]) : sc.iterations;
    const int threads = argc > 3 ? atoi(argv[3]) : 2;
    const int reps = 5;
    double t_pred = 1e300;
    for (int r = 0; r < reps; ++r) {
        mc_predict p;
        const double t0 = now_s();
        if (mc_predict_run(&sc, tr, &p, &e) != INS_OK) {
            fprintf(stderr, "bench_budget: %s\n", e.msg);
            return 1;
        }
        const double dt = now_s() - t0;
        t_pred = dt < t_pred ? dt : t_pred;
        mc_predict_free(&p);
    }
    mc_run_cfg cfg = {&sc, tr, iterations, sc.seed, threads, 0};
    mc_budget b;
    const double t0 = now_s();
    if (mc_budget_run(&cfg, &b, &e) != INS_OK) {
        fprintf(stderr, "bench_budget: %s\n", e.msg);
        return 1;
    }
    const double t_budget = now_s() - t0;
    printf("scene: %s, %zu samples, %zu terms, record %.0f s\n", sc.name, tr->n, b.pred.n_terms,
           sc.record_s);
    printf("predict (exact linear, sigma(t) of every term at every sample): %.4f s (best of %d)\n",
           t_pred, reps);
    printf("budget  (%zu Monte Carlos x %ld iterations, %d threads):         %.2f s\n", b.n_rows,
           iterations, threads, t_budget);
    printf("budget / predict: %.0f\n", t_budget / t_pred);
    mc_budget_free(&b);
    traj_free(tr);
    return 0;
}
