/*
 * cmd_run.c - `strapsim run`: the Monte Carlo of one scene.
 *
 *   strapsim run [SCENE] [-o DIR] [--iterations N] [--seed S] [--threads T]
 *
 * Every input is read and checked before the first iteration; nothing is
 * written when the input is bad.
 */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "mc_cli.h"
#include "mc_report.h"
#include "mc_run.h"
#include "mc_scene.h"
#include "traj.h"

#define DEFAULT_SCENE "aggressive_in_lane_stop.yaml"
#define MAX_THREADS 256 /* as mc_cli_threads_default */
#define MAX_ITERATIONS 1000000000L

static const char run_help[] =
    "usage: strapsim run [SCENE] [options]\n"
    "      Monte Carlo of the scene: noisy IMU samples of the scene's trajectory are\n"
    "      integrated by the Euler-angle strap-down mechanism; prints the final 1 sigma /\n"
    "      3 sigma position error per axis beside the closed-form predictions and writes\n"
    "      the scene's outputs into DIR. SCENE defaults to " DEFAULT_SCENE "\n"
    "      (looked up in ./scenarios, then in the source tree's scenarios/).\n"
    "\n"
    "options:\n"
    "  -o, --output DIR      output directory (default: out/<scene file stem>)\n"
    "  -n, --iterations N    iterations (overrides the scene), 1 .. 1e9\n"
    "  -s, --seed S          random seed (overrides the scene), 0 .. 2^64-1\n"
    "  -t, --threads T       worker threads (default: online cores), 1 .. 256\n"
    "  -q, --quiet           no progress line on stderr\n"
    "  -h, --help            this text\n"
    "\n"
    "outputs (as the scene's `outputs:` list asks):\n"
    "  error_vs_time.csv  per sample: mean, 1 sigma, 3 sigma and closed-form 1 sigma (m)\n"
    "                     of north, east, down, along-track and cross-track error\n"
    "  summary.csv        final time: 1 sigma, 3 sigma, their 95% confidence intervals,\n"
    "                     the closed form and the ratio MC / closed form\n"
    "  run.json           always: scene, seed, iterations, threads, wall time, version\n"
    "\n"
    "exit status: 0 ok, 2 bad input or usage, 1 other failure\n";

/* Parsed command line. */
typedef struct cli_args {
    const char *scene_path;
    const char *out_dir;
    long iterations; /* 0 = the scene's */
    int has_seed;
    unsigned long long seed;
    int threads;
    int quiet;
} cli_args;

/* Parse `run` arguments; returns 0 to go on, or an exit code. */
static int parse_run_args(int argc, char **argv, cli_args *a)
{
    static const struct option opts[] = {{"output", required_argument, NULL, 'o'},
                                         {"iterations", required_argument, NULL, 'n'},
                                         {"seed", required_argument, NULL, 's'},
                                         {"threads", required_argument, NULL, 't'},
                                         {"quiet", no_argument, NULL, 'q'},
                                         {"help", no_argument, NULL, 'h'},
                                         {NULL, 0, NULL, 0}};
    long v;
    int c;
    opterr = 0;
    optind = 1;
    while ((c = getopt_long(argc, argv, ":o:n:s:t:qh", opts, NULL)) != -1) {
        switch (c) {
        case 'o':
            a->out_dir = optarg;
            break;
        case 'n':
            if (!mc_cli_parse_long(optarg, 1, MAX_ITERATIONS, &v)) {
                return mc_cli_usage_error("run",
                                          "--iterations expects an integer from 1 to 1000000000");
            }
            a->iterations = v;
            break;
        case 's':
            if (!mc_cli_parse_u64(optarg, &a->seed)) {
                return mc_cli_usage_error("run",
                                          "--seed expects a non-negative integer below 2^64");
            }
            a->has_seed = 1;
            break;
        case 't':
            if (!mc_cli_parse_long(optarg, 1, MAX_THREADS, &v)) {
                return mc_cli_usage_error("run", "--threads expects an integer from 1 to 256");
            }
            a->threads = (int)v;
            break;
        case 'q':
            a->quiet = 1;
            break;
        case 'h':
            fputs(run_help, stdout);
            return -1;
        case ':':
            return mc_cli_usage_error("run", "an option is missing its value");
        default:
            return mc_cli_usage_error("run", "unknown option");
        }
    }
    if (optind < argc) {
        a->scene_path = argv[optind++];
    }
    if (optind < argc) {
        return mc_cli_usage_error("run", "more than one scene given");
    }
    return 0;
}

int mc_cmd_run(int argc, char **argv)
{
    cli_args a = {0};
    char scene_buf[4096], dir_buf[4096];
    int rc = parse_run_args(argc, argv, &a);
    if (rc != 0) {
        return rc < 0 ? MC_EXIT_OK : rc;
    }
    if (a.scene_path == NULL) {
        a.scene_path = mc_cli_default_scene(scene_buf, sizeof scene_buf);
    }
    if (a.threads == 0) {
        a.threads = mc_cli_threads_default();
    }
    ins_err e;
    mc_scene scene;
    ins_status st = mc_scene_read(a.scene_path, &scene, &e);
    if (st != INS_OK) {
        /* a scene that cannot be opened is bad input too */
        return mc_cli_fail(st == INS_ERR_NOMEM ? st : INS_ERR_INPUT, &e);
    }
    traj *tr = NULL;
    st = traj_read_csv(scene.trajectory_path, &tr, &e);
    if (st != INS_OK) {
        fprintf(stderr, "strapsim: error: %s\n  (trajectory of scene %s)\n", e.msg, a.scene_path);
        return st == INS_ERR_NOMEM ? MC_EXIT_FAILURE : MC_EXIT_BAD_INPUT;
    }
    mc_run_cfg cfg = {
        .scene = &scene,
        .tr = tr,
        .iterations = a.iterations ? a.iterations : scene.iterations,
        .seed = a.has_seed ? (uint64_t)a.seed : scene.seed,
        .threads = a.threads,
        .progress = !a.quiet && isatty(STDERR_FILENO),
    };
    mc_result res = {0};
    st = mc_run_check(&cfg, &e);
    if (st == INS_OK) {
        st = mc_run(&cfg, &res, &e);
    }
    if (st == INS_OK) {
        if (a.out_dir != NULL) {
            snprintf(dir_buf, sizeof dir_buf, "%s", a.out_dir);
        } else {
            mc_cli_default_outdir(a.scene_path, dir_buf, sizeof dir_buf);
        }
        mc_report_in in = {&scene, tr, &res, cfg.seed, STRAPSIM_VERSION};
        st = mc_report_write(dir_buf, &in, &e);
        mc_report_print(stdout, &in);
        if (st == INS_OK) {
            printf("outputs in %s/\n", dir_buf);
        }
    }
    mc_result_free(&res);
    traj_free(tr);
    return st == INS_OK ? MC_EXIT_OK : mc_cli_fail(st, &e);
}
