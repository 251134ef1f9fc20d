/*
 * main.c - the strapsim command line.
 *
 *   strapsim run [SCENE] [-o DIR] [--iterations N] [--seed S] [--threads T]
 *   strapsim --help | --version
 *
 * Exit codes: 0 ok, 2 bad input or usage, 1 any other failure. Every input
 * is read and checked before the first iteration; nothing is written when
 * the input is bad.
 */
#include <errno.h>
#include <getopt.h>
#include <gsl/gsl_errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "mc_report.h"
#include "mc_run.h"
#include "mc_scene.h"
#include "traj.h"

#ifndef STRAPSIM_VERSION
#define STRAPSIM_VERSION "unknown"
#endif
#ifndef STRAPSIM_SCENARIOS_DIR
#define STRAPSIM_SCENARIOS_DIR "scenarios"
#endif

#define DEFAULT_SCENE "aggressive_in_lane_stop.yaml"
#define EXIT_BAD_INPUT 2
#define MAX_THREADS 256
#define MAX_ITERATIONS 1000000000L

static const char usage_text[] =
    "usage: strapsim run [SCENE] [-o DIR] [--iterations N] [--seed S] [--threads T]\n"
    "       strapsim --help | --version\n";

static const char help_text[] =
    "strapsim - strap-down inertial navigation error simulator\n"
    "\n"
    "  strapsim run [SCENE] [options]\n"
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
    "  -V, --version         the version\n"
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

static int usage_error(const char *what)
{
    fprintf(stderr, "strapsim: error: %s\n%s", what, usage_text);
    return EXIT_BAD_INPUT;
}

/* Strict integer parsing: the whole string, in [lo, hi]. */
static int parse_long(const char *s, long lo, long hi, long *out)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (errno != 0 || end == s || *end != '\0' || v < lo || v > hi) {
        return 0;
    }
    *out = v;
    return 1;
}

static int parse_u64(const char *s, unsigned long long *out)
{
    char *end;
    errno = 0;
    if (*s == '-' || *s == '\0') {
        return 0;
    }
    unsigned long long v = strtoull(s, &end, 10);
    if (errno != 0 || *end != '\0') {
        return 0;
    }
    *out = v;
    return 1;
}

static int file_exists(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0;
}

/* Default scene: ./scenarios/DEFAULT_SCENE, else the source tree's. */
static const char *default_scene(char *buf, size_t size)
{
    snprintf(buf, size, "scenarios/%s", DEFAULT_SCENE);
    if (!file_exists(buf)) {
        snprintf(buf, size, "%s/%s", STRAPSIM_SCENARIOS_DIR, DEFAULT_SCENE);
    }
    return buf;
}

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
            if (!parse_long(optarg, 1, MAX_ITERATIONS, &v)) {
                return usage_error("--iterations expects an integer from 1 to 1000000000");
            }
            a->iterations = v;
            break;
        case 's':
            if (!parse_u64(optarg, &a->seed)) {
                return usage_error("--seed expects a non-negative integer below 2^64");
            }
            a->has_seed = 1;
            break;
        case 't':
            if (!parse_long(optarg, 1, MAX_THREADS, &v)) {
                return usage_error("--threads expects an integer from 1 to 256");
            }
            a->threads = (int)v;
            break;
        case 'q':
            a->quiet = 1;
            break;
        case 'h':
            fputs(help_text, stdout);
            return -1;
        case ':':
            return usage_error("an option is missing its value");
        default:
            return usage_error("unknown option");
        }
    }
    if (optind < argc) {
        a->scene_path = argv[optind++];
    }
    if (optind < argc) {
        return usage_error("more than one scene given");
    }
    return 0;
}

/* The output directory: -o, else out/<scene file stem>. */
static void output_dir(const cli_args *a, char *buf, size_t size)
{
    if (a->out_dir != NULL) {
        snprintf(buf, size, "%s", a->out_dir);
        return;
    }
    const char *base = strrchr(a->scene_path, '/');
    base = base ? base + 1 : a->scene_path;
    const char *dot = strrchr(base, '.');
    int len = dot ? (int)(dot - base) : (int)strlen(base);
    snprintf(buf, size, "out/%.*s", len, base);
}

static int fail(ins_status st, const ins_err *e)
{
    fprintf(stderr, "strapsim: error: %s\n", e->msg);
    return st == INS_ERR_INPUT ? EXIT_BAD_INPUT : EXIT_FAILURE;
}

static int cmd_run(int argc, char **argv)
{
    cli_args a = {0};
    char scene_buf[4096], dir_buf[4096];
    int rc = parse_run_args(argc, argv, &a);
    if (rc != 0) {
        return rc < 0 ? EXIT_SUCCESS : rc;
    }
    if (a.scene_path == NULL) {
        a.scene_path = default_scene(scene_buf, sizeof scene_buf);
    }
    if (a.threads == 0) {
        long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
        a.threads = ncpu < 1 ? 1 : ncpu > MAX_THREADS ? MAX_THREADS : (int)ncpu;
    }
    ins_err e;
    mc_scene scene;
    ins_status st = mc_scene_read(a.scene_path, &scene, &e);
    if (st != INS_OK) {
        /* a scene that cannot be opened is bad input too */
        return fail(st == INS_ERR_NOMEM ? st : INS_ERR_INPUT, &e);
    }
    traj *tr = NULL;
    st = traj_read_csv(scene.trajectory_path, &tr, &e);
    if (st != INS_OK) {
        fprintf(stderr, "strapsim: error: %s\n  (trajectory of scene %s)\n", e.msg, a.scene_path);
        return st == INS_ERR_NOMEM ? EXIT_FAILURE : EXIT_BAD_INPUT;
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
        output_dir(&a, dir_buf, sizeof dir_buf);
        mc_report_in in = {&scene, tr, &res, cfg.seed, STRAPSIM_VERSION};
        st = mc_report_write(dir_buf, &in, &e);
        mc_report_print(stdout, &in);
        if (st == INS_OK) {
            printf("outputs in %s/\n", dir_buf);
        }
    }
    mc_result_free(&res);
    traj_free(tr);
    return st == INS_OK ? EXIT_SUCCESS : fail(st, &e);
}

int main(int argc, char **argv)
{
    gsl_set_error_handler_off(); /* a library must not abort the process */
    if (argc < 2) {
        return usage_error("no command given");
    }
    if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
        fputs(help_text, stdout);
        return EXIT_SUCCESS;
    }
    if (strcmp(argv[1], "--version") == 0 || strcmp(argv[1], "-V") == 0) {
        printf("strapsim %s\n", STRAPSIM_VERSION);
        return EXIT_SUCCESS;
    }
    if (strcmp(argv[1], "run") == 0) {
        return cmd_run(argc - 1, argv + 1);
    }
    char msg[300];
    snprintf(msg, sizeof msg, "unknown command '%.200s'", argv[1]);
    return usage_error(msg);
}
