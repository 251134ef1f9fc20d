/*
 * bench_gnss.c - the cost of navigation mode ekf_gnss (doc/gnss.md) on the case: the
 * shipped 120 s highway drive plus the 10 s in-lane stop at 200 Hz
 * (trajectories/drives/highway_drive_then_in_lane_stop.yaml), the seed's MEMS. Prints figures;
 * it does not pass or fail.
 *
 *   bench_gnss SOURCE_ROOT [ITERATIONS [RUN...]]
 *
 * CPU time per iteration (CLOCK_PROCESS_CPUTIME_ID, 1 worker thread, best of 2, ITERATIONS
 * default 50) of free inertial, of mode ekf (wheel speed and NHC, no GNSS) and of ekf_gnss with
 * the rtk and spp presets over the whole 130 s (P at the mode's default 20 Hz, and at the IMU
 * rate as before that default), and what 3000 iterations cost on 2 cores at that rate (the
 * issue's target: 60 s). RUN (fi, ekf, rtk, spp, rtk_full, spp_full) picks runs, e.g. for a
 * profiler.
 *
 * RUN run_spp, run_rtk (not in the default set: about 80 s of CPU each): the wall time of an
 * ekf_gnss `strapsim run`'s two long parts on 2 threads, ITERATIONS iterations: its exact
 * column (mc_predict_run_at at the last sample: the covariance analysis of the closed loop)
 * and its Monte Carlo with the control variate and percentiles (whose set-up builds the
 * control variate's tangent), one after the other as `run` did, then side by side as it does
 * now (mc_predict_async), each the best of two; and whether the two give the same bits (the
 * exact 1σ series and the accumulator's moments).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "bench_clock.h"
#include "mc_load.h"
#include "mc_mode.h"
#include "mc_predict.h"
#include "mc_predict_async.h"
#include "mc_run.h"
#include "mc_scene.h"
#include "traj.h"
#include "traj_maneuver.h"

/* The best of two runs' CPU time per iteration (ms) of the scene file path in its mode. */
static double ms_per_iteration(const char *path, long n_it)
{
    mc_scene sc;
    traj *tr = NULL;
    ins_err e;
    if (mc_load_inputs(path, NULL, &sc, &tr, NULL, &e) != INS_OK) {
        bench_die("bench_gnss", e.msg);
    }
    double best = 1e300;
    for (int rep = 0; rep < 2; ++rep) {
        mc_run_cfg cfg = {.scene = &sc, .tr = tr, .iterations = n_it, .seed = 1, .threads = 1};
        mc_result res;
        const double t0 = bench_cpu_s();
        const ins_status st = sc.nav_mode == MC_NAV_FREE_INERTIAL
                                  ? mc_run(&cfg, &res, &e)
                                  : mc_run_resumable(&cfg, NULL, &res, &e);
        const double dt = bench_cpu_s() - t0;
        if (st != INS_OK) {
            bench_die("bench_gnss", e.msg);
        }
        mc_result_free(&res);
        best = dt < best ? dt : best;
    }
    traj_free(tr);
    return 1e3 * best / (double)n_it;
}

/* The wall time (s) of scene path's exact column and Monte Carlo on 2 threads, one after the
 * other (side 0) or side by side (side 1), and their CPU time into *cpu_s; their exact 1σ
 * series into sigma, the accumulator (the caller frees it) into *res. */
static double run_parts_s(const char *path, long n_it, int side, double *sigma, mc_result *res,
                          double *cpu_s)
{
    mc_scene sc;
    traj *tr = NULL;
    ins_err e;
    if (mc_load_inputs(path, NULL, &sc, &tr, NULL, &e) != INS_OK) {
        bench_die("bench_gnss", e.msg);
    }
    const mc_run_cfg cfg = {.scene = &sc, .tr = tr, .iterations = n_it, .seed = 1, .threads = 2};
    const mc_run_stats st = {.cv = 1, .percentiles = 1};
    const mc_run_resume rs = {.stats = &st};
    mc_predict p;
    mc_predict_async *job = NULL;
    const double t0 = bench_now_s(), c0 = bench_cpu_s();
    ins_status s = side ? mc_predict_async_start(&sc, tr, NULL, 0, NULL, &job, &e)
                        : mc_predict_run_at(&sc, tr, NULL, 0, &p, &e);
    if (s == INS_OK) {
        s = mc_run_resumable(&cfg, &rs, res, &e);
    }
    if (side && job != NULL) {
        const ins_status sj = mc_predict_async_join(job, &p, &e);
        s = s == INS_OK ? sj : s;
    }
    const double wall_s = bench_now_s() - t0;
    *cpu_s = bench_cpu_s() - c0;
    if (s != INS_OK) {
        bench_die("bench_gnss", e.msg);
    }
    mc_predict_sigma_series(&p, sigma);
    mc_predict_free(&p);
    traj_free(tr);
    return wall_s;
}

/* 1 when the two runs' accumulators hold the same bits. */
static int same_acc(const mc_acc *a, const mc_acc *b)
{
    size_t na = 0, ca = 0, nb = 0, cb = 0;
    mc_acc_shape(a, &na, &ca);
    mc_acc_shape(b, &nb, &cb);
    const double *ma, *m2a, *mb, *m2b;
    mc_acc_moments(a, &ma, &m2a);
    mc_acc_moments(b, &mb, &m2b);
    return na == nb && ca == cb && mc_acc_count(a) == mc_acc_count(b) &&
           memcmp(ma, mb, na * ca * sizeof *ma) == 0 && memcmp(m2a, m2b, na * ca * sizeof *ma) == 0;
}

/* The RUN run_* case: sequential against side by side, best of two each, and the bits. */
static void run_wall(const char *path, const char *label, long n_it, size_t n)
{
    double best[2] = {1e300, 1e300}, cpu[2] = {0.0, 0.0};
    double *sigma[2] = {malloc(n * MC_N_CHAN * sizeof(double)),
                        malloc(n * MC_N_CHAN * sizeof(double))};
    int same = sigma[0] != NULL && sigma[1] != NULL;
    if (!same) {
        bench_die("bench_gnss", "out of memory");
    }
    mc_result res[2];
    for (int rep = 0; rep < 2; ++rep) {
        for (int side = 0; side < 2; ++side) {
            double c;
            const double w = run_parts_s(path, n_it, side, sigma[side], &res[side], &c);
            cpu[side] = w < best[side] ? c : cpu[side];
            best[side] = w < best[side] ? w : best[side];
        }
        same = same && memcmp(sigma[0], sigma[1], n * MC_N_CHAN * sizeof(double)) == 0 &&
               same_acc(res[0].acc, res[1].acc);
        mc_result_free(&res[0]);
        mc_result_free(&res[1]);
    }
    printf("%-17s exact column + %ld iterations, 2 threads, wall (CPU): one after the other "
           "%6.1f s (%.1f s), side by side %6.1f s (%.1f s): %.2fx; the same bits: %s\n",
           label, n_it, best[0], cpu[0], best[1], cpu[1], best[0] / best[1], same ? "yes" : "NO");
    free(sigma[0]);
    free(sigma[1]);
}

static void write_scene(const char *dir, const char *name, const char *body, char *path,
                        size_t size)
{
    snprintf(path, size, "%s/%s", dir, name);
    FILE *fp = fopen(path, "w");
    if (fp == NULL) {
        bench_die("bench_gnss", "cannot write a scene");
    }
    fprintf(fp,
            "trajectory: drive.csv\nimu:\n  gyro: {arw_mdps_rthz: 5, bis_dph: 5}\n"
            "  accel: {vrw_ug_rthz: 200, bis_ug: 50}\n%s",
            body);
    fclose(fp);
}

/* Whether run name is among the RUN arguments (argv[3] on; none given: every run but the
 * run_* ones). */
static int picked(int argc, char **argv, const char *name)
{
    for (int i = 3; i < argc; ++i) {
        if (strcmp(argv[i], name) == 0) {
            return 1;
        }
    }
    return argc <= 3 && strncmp(name, "run_", 4) != 0;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        bench_die("bench_gnss", "usage: bench_gnss SOURCE_ROOT [ITERATIONS [RUN...]]");
    }
    const long n_it = argc > 2 && atol(argv[2]) > 0 ? atol(argv[2]) : 50;
    char dir[] = "/tmp/strapsim-bench-gnss.XXXXXX", path[1024], csv[1024];
    if (mkdtemp(dir) == NULL) {
        bench_die("bench_gnss", "no scratch directory");
    }
    snprintf(path, sizeof path, "%s/trajectories/drives/highway_drive_then_in_lane_stop.yaml",
             argv[1]);
    snprintf(csv, sizeof csv, "%s/drive.csv", dir);
    traj_maneuver m;
    traj *tr = NULL;
    ins_err e;
    if (traj_maneuver_read(path, &m, &e) != INS_OK ||
        traj_generate_maneuver(&m, &tr, &e) != INS_OK || traj_write_csv(tr, csv, &e) != INS_OK) {
        bench_die("bench_gnss", e.msg);
    }
    printf("bench_gnss: %zu samples (%.0f s at %.0f Hz), %ld iterations per run, 1 thread, CPU ms "
           "per iteration (best of 2); 3000 iterations on 2 cores at that rate\n",
           tr->n, (double)(tr->n - 1) * tr->dt_s, 1.0 / tr->dt_s, n_it);
    const size_t n_samples = tr->n;
    traj_free(tr);
    static const struct {
        const char *label, *name, *body;
    } runs[] = {
        {"free inertial", "fi", ""},
        {"ekf (no GNSS)", "ekf", "navigation: {mode: ekf}\n"},
        {"ekf_gnss rtk", "rtk",
         "navigation: {mode: ekf_gnss}\noutage_s: 120\ngnss: {preset: rtk}\n"},
        {"ekf_gnss spp", "spp",
         "navigation: {mode: ekf_gnss}\noutage_s: 120\ngnss: {preset: spp}\n"},
        {"rtk, P at 200 Hz", "rtk_full",
         "navigation: {mode: ekf_gnss}\nekf: {propagate_hz: 200}\noutage_s: 120\ngnss: {preset: "
         "rtk}\n"},
        {"spp, P at 200 Hz", "spp_full",
         "navigation: {mode: ekf_gnss}\nekf: {propagate_hz: 200}\noutage_s: 120\ngnss: {preset: "
         "spp}\n"},
        {"run, spp", "run_spp",
         "navigation: {mode: ekf_gnss}\noutage_s: 120\ngnss: {preset: spp, lever_arm_m: [1.0, "
         "0.0, -1.2]}\n"},
        {"run, rtk", "run_rtk",
         "navigation: {mode: ekf_gnss}\noutage_s: 120\ngnss: {preset: rtk, lever_arm_m: [1.0, "
         "0.0, -1.2]}\n"},
    };
    for (size_t i = 0; i < sizeof runs / sizeof runs[0]; ++i) {
        if (!picked(argc, argv, runs[i].name)) {
            continue;
        }
        char file[32];
        snprintf(file, sizeof file, "%s.yaml", runs[i].name);
        write_scene(dir, file, runs[i].body, path, sizeof path);
        if (strncmp(runs[i].name, "run_", 4) == 0) {
            run_wall(path, runs[i].label, n_it, n_samples);
            unlink(path);
            continue;
        }
        const double ms = ms_per_iteration(path, n_it);
        printf("%-17s %9.2f ms/iteration  3000 on 2 cores: %6.1f s\n", runs[i].label, ms,
               3000.0 * ms / 2e3);
        unlink(path);
    }
    unlink(csv);
    rmdir(dir);
    return 0;
}
