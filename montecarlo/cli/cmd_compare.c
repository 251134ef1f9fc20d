/*
 * cmd_compare.c - `strapsim compare`: candidate IMUs or scenes side by side,
 * one table and one CSV.
 *
 *   strapsim compare [SCENE] [--imu FILE ...] [--scene FILE ...]
 *                    [--variant 'KEY=VALUE;KEY=VALUE' ...] [--at-s T ...]
 *                    [--mc N] [-l M] [-a AXIS] [-o DIR] [--set KEY=VALUE ...]
 *
 * Each candidate is a scene read through the one loader (mc_inputs.c): SCENE
 * with `--set imu=FILE` for each --imu, another scene for each --scene, and
 * SCENE with the listed overrides for each --variant; the --set options apply
 * to every candidate first. For each, the exact linear prediction
 * (mc_predict.h) gives 1σ and 3σ along, cross and down at each time; --mc N
 * adds an N-iteration Monte Carlo (mc_run.h) with its 95 % interval.
 */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ins_outfile.h"
#include "mc_cli.h"
#include "mc_outdir.h"
#include "mc_stop.h"
#include "mc_outnames.h"
#include "mc_compare.h"
#include "mc_compare_report.h"
#include "mc_mode.h"
#include "mc_scene.h"
#include "traj.h"

#define MAX_CANDIDATES 32

static const char compare_help[] =
    "usage: strapsim compare [SCENE] [--imu FILE ...] [--scene FILE ...]\n"
    "                        [--variant 'KEY=VALUE;KEY=VALUE' ...] [options]\n"
    "      Candidates side by side: for each, 1 sigma and 3 sigma along, cross and down\n"
    "      at the chosen times from the exact linear prediction and, with --mc, from a\n"
    "      Monte Carlo. Candidates, in the order given: SCENE with each --imu FILE as its\n"
    "      imu: section (relative to SCENE's directory, or absolute), each --scene FILE,\n"
    "      SCENE with each --variant's overrides. No candidate option: SCENE alone.\n"
    "\n"
    "options:\n"
    "      --imu FILE        a candidate: SCENE with imu: FILE (repeatable)\n"
    "      --scene FILE      a candidate scene (repeatable)\n"
    "      --variant SETS    a candidate: SCENE with the overrides KEY=VALUE separated\n"
    "                        by ';' (repeatable), e.g. 'imu.gyro.bis_dph=2;seed=3'\n"
    "      --at-s T          a report time (s from the trajectory's start, 0 to its\n"
    "                        end; the nearest sample; repeatable, at most 8; default\n"
    "                        its end)\n"
    "      --mc N            also run N Monte-Carlo iterations per candidate, 2 .. 1e9\n"
    "      --limit-m M       a requirement: 3 sigma of --axis at most M metres; the\n"
    "                        table and CSV say which candidates meet it\n"
    "      --axis AXIS       the axis of --limit-m: along, cross (default) or down\n"
    "  -o, --output DIR      write DIR/compare.csv (and DIR/run.json)\n"
    "      --plot            then draw DIR/compare.png: the candidates' 3 sigma along,\n"
    "                        cross and down (the Monte Carlo's with --mc, else the\n"
    "                        prediction's) against the --limit-m line\n"
    "      --report          then the figure and DIR/report.html, one page for a reviewer\n"
    "                        (see strapsim report --help)\n"
    "  -s, --seed N          the Monte Carlo's seed (default: each scene's)\n"
    "  -t, --threads N       Monte-Carlo threads (default: all online cores)\n"
    "  -q, --quiet           no progress line\n"
    "  -j, --json            print the comparison as one JSON object instead of the table\n"
    "                        (keys: doc/output.md)\n"
    "      --set KEY=VALUE   override a scene key in every candidate (repeatable;\n"
    "                        see scenarios/README.md)\n"
    "  -h, --help            this text\n"
    "\n"
    "outputs (with -o DIR):\n"
    "  compare.csv   one row per candidate and time: candidate, t_s, then for along,\n"
    "                cross, down: <c>_lin_sigma_m, <c>_lin_3sigma_m, <c>_mc_sigma_m,\n"
    "                <c>_mc_sigma_ci95_lo_m, <c>_mc_sigma_ci95_hi_m, <c>_mc_3sigma_m (empty\n"
    "                without --mc), then meets_limit (1/0, empty without --limit-m)\n"
    "\n"
    "exit status: 0 ok, 2 bad input or usage, 1 other failure\n";

/* Where a candidate comes from. */
typedef enum cand_kind { CAND_SCENE_ALONE, CAND_IMU, CAND_SCENE, CAND_VARIANT } cand_kind;

typedef struct candidate {
    cand_kind kind;
    const char *arg; /* the option's value */
} candidate;

typedef struct compare_args {
    candidate cand[MAX_CANDIDATES];
    size_t n_cand;
    double at_s[MC_COMPARE_MAX_TIMES];
    size_t n_times;
    long mc_iterations; /* 0: no Monte Carlo */
    double limit_m;     /* 0: none */
    int axis;           /* MC_CHAN_ALONG, _CROSS or _DOWN */
} compare_args;

static int add_candidate(compare_args *a, cand_kind kind, const char *arg)
{
    if (a->n_cand == MAX_CANDIDATES) {
        return mc_cli_usage_error("compare", "more than 32 candidates");
    }
    a->cand[a->n_cand++] = (candidate){kind, arg};
    return 0;
}

static int parse_axis(compare_args *a, const char *arg)
{
    for (int i = 0; i < 3; ++i) {
        if (strcmp(arg, mc_chan_names[mc_compare_chan[i]]) == 0) {
            a->axis = mc_compare_chan[i]; /* a second --axis is refused by mc_cli_parse */
            return 0;
        }
    }
    return mc_cli_usage_error("compare", "--axis expects along, cross or down");
}

static int parse_time(compare_args *a, const char *arg)
{
    if (a->n_times == MC_COMPARE_MAX_TIMES) {
        return mc_cli_usage_error("compare", "--at-s given more than 8 times");
    }
    if (!mc_cli_parse_double(arg, 0.0, 1e6, &a->at_s[a->n_times])) {
        return mc_cli_usage_error("compare", "--at-s expects a time in s from 0 to 1e6");
    }
    a->n_times++;
    return 0;
}

/* A --variant whose ';'-separated pieces are all non-empty, else a usage error naming the piece. */
static int check_variant(const char *arg)
{
    int piece = 1;
    for (const char *p = arg;; ++piece) {
        const char *semi = strchr(p, ';');
        const size_t len = semi != NULL ? (size_t)(semi - p) : strlen(p);
        if (len == 0) {
            char what[256];
            snprintf(what, sizeof what,
                     "--variant '%.80s': piece %d is empty (expected KEY=VALUE pieces separated by "
                     "';', none empty)",
                     arg, piece);
            return mc_cli_usage_error("compare", what);
        }
        if (semi == NULL) {
            return 0;
        }
        p = semi + 1;
    }
}

static int compare_opt(void *ctx, int c, const char *arg)
{
    compare_args *a = ctx;
    switch (c) {
    case 'I':
        return add_candidate(a, CAND_IMU, arg);
    case 'S':
        return add_candidate(a, CAND_SCENE, arg);
    case 'V':
        return check_variant(arg) != 0 ? MC_EXIT_BAD_INPUT : add_candidate(a, CAND_VARIANT, arg);
    case 'T':
        return parse_time(a, arg);
    case 'm':
        return mc_cli_opt_iterations("compare", "--mc", arg, 2, &a->mc_iterations);
    case 'l':
        return mc_cli_parse_double(arg, 1e-9, 1e9, &a->limit_m)
                   ? 0
                   : mc_cli_usage_error("compare", "--limit-m expects metres from 1e-9 to 1e9");
    case 'a':
        return parse_axis(a, arg);
    default:
        return MC_CLI_NOT_MINE;
    }
}

static const struct option compare_opts[] = {{"imu", required_argument, NULL, 'I'},
                                             {"scene", required_argument, NULL, 'S'},
                                             {"variant", required_argument, NULL, 'V'},
                                             {"at-s", required_argument, NULL, 'T'},
                                             {"mc", required_argument, NULL, 'm'},
                                             {"limit-m", required_argument, NULL, 'l'},
                                             {"axis", required_argument, NULL, 'a'},
                                             MC_CLI_OPT_OUTPUT,
                                             MC_CLI_OPT_SEED,
                                             MC_CLI_OPT_THREADS,
                                             MC_CLI_OPT_QUIET,
                                             MC_CLI_OPT_SET,
                                             MC_CLI_OPT_PLOT,
                                             MC_CLI_OPT_REPORT,
                                             MC_CLI_OPT_JSON,
                                             MC_CLI_OPT_HELP,
                                             MC_CLI_OPT_END};

static const mc_cli_spec compare_spec =
    MC_CLI_SPEC(compare, ":o:s:t:qjh", .positional = "scene", .repeatable = "ISVT");

/* The file stem of path (no directory, no extension) into out. */
static void stem_of(const char *path, char *out, size_t size)
{
    const char *base = strrchr(path, '/');
    base = base != NULL ? base + 1 : path;
    const char *dot = strrchr(base, '.');
    const int len = dot != NULL && dot != base ? (int)(dot - base) : (int)strlen(base);
    snprintf(out, size, "%.*s", len, base);
}

/*
 * The scene path, the overrides (the common ones, then the candidate's) and
 * the label of candidate c; buf holds the texts the overrides point into.
 */
static const char *cand_setup(const candidate *c, const char *scene, const mc_scene_sets *common,
                              mc_scene_sets *sets, char *buf, size_t size, char *label)
{
    *sets = *common;
    switch (c->kind) {
    case CAND_IMU:
        snprintf(buf, size, "imu=%s", c->arg);
        if (sets->n < MC_SCENE_SETS_MAX) {
            sets->kv[sets->n++] = buf;
        }
        stem_of(c->arg, label, MC_COMPARE_LABEL_BYTES);
        return scene;
    case CAND_SCENE:
        stem_of(c->arg, label, MC_COMPARE_LABEL_BYTES);
        return c->arg;
    case CAND_VARIANT:
        snprintf(buf, size, "%s", c->arg);
        snprintf(label, MC_COMPARE_LABEL_BYTES, "%s", c->arg);
        for (char *p = buf, *semi; p != NULL && sets->n < MC_SCENE_SETS_MAX; p = semi) {
            semi = strchr(p, ';');
            if (semi != NULL) {
                *semi++ = '\0';
            }
            sets->kv[sets->n++] = p;
        }
        return scene;
    default:
        stem_of(scene, label, MC_COMPARE_LABEL_BYTES);
        return scene;
    }
}

/* One candidate: load, predict, and the Monte Carlo when asked; 0 or an exit code. */
static int run_candidate(mc_cli_common *co, const compare_args *a, const candidate *c,
                         mc_compare_result *r)
{
    char buf[MC_SCENE_SETS_BYTES];
    mc_scene_sets sets;
    static const char *const kinds[] = {"base", "imu", "scene", "variant"};
    const char *scene =
        cand_setup(c, mc_cli_scene_path(co), &co->sets, &sets, buf, sizeof buf, r->label);
    r->kind = kinds[c->kind];
    r->source = c->arg != NULL ? c->arg : scene;
    mc_cli_inputs in = {0};
    int rc = mc_cli_load_inputs(scene, &sets, &in.scene, &in.tr, &in.nav);
    if (rc != 0) {
        fprintf(stderr, "  (candidate %s)\n", r->label);
        return rc;
    }
    snprintf(r->scene_name, sizeof r->scene_name, "%s", in.scene.name);
    ins_err e;
    size_t k[MC_COMPARE_MAX_TIMES];
    const char *inputs[MC_SCENE_MAX_INPUTS];
    const size_t n_inputs = mc_scene_inputs(&in.scene, inputs);
    /* before the candidate's work: no output of -o DIR is a file of its scene */
    ins_status st =
        co->out != NULL ? mc_outnames_dir_not_input(co->out, inputs, n_inputs, &e) : INS_OK;
    if (st == INS_OK && in.scene.nav_mode == MC_NAV_EKF_GNSS) {
        /* its times and worst points would mix the drive with the stop */
        ins_err_set(&e,
                    "%s: navigation mode ekf_gnss: compare takes a stop scene (free_inertial, "
                    "dead_reckoning or ekf); for the fused drive's hand-over per IMU use "
                    "strapsim handover (expected a stop scene)",
                    in.scene.path);
        st = INS_ERR_INPUT;
    }
    const size_t n_times = a->n_times > 0 ? a->n_times : 1;
    st = st == INS_OK ? mc_compare_times(in.tr, a->at_s, a->n_times, k, r, &e) : st;
    st = st == INS_OK ? mc_compare_predict(&in.scene, in.tr, k, n_times, r, &e) : st;
    if (st == INS_OK && a->mc_iterations > 0) {
        /* each candidate navigates as `strapsim run` of its scene does */
        mc_run_cfg cfg = mc_cli_run_cfg(co, &in, a->mc_iterations, in.scene.seed);
        cfg.mode = mc_mode_of(in.scene.nav_mode);
        st = mc_compare_monte_carlo(&cfg, k, n_times, r, &e);
    }
    mc_cli_inputs_free(&in);
    if (st == INS_OK && r->no_lin[0] != '\0') { /* its '-' columns say why */
        fprintf(stderr, "strapsim: note: candidate %s: %s (its prediction columns are '-')\n",
                r->label, r->no_lin);
    }
    if (st != INS_OK) {
        fprintf(stderr, "strapsim: error: %s\n  (candidate %s)\n", e.msg, r->label);
        return st == INS_ERR_INPUT ? MC_EXIT_BAD_INPUT : MC_EXIT_FAILURE;
    }
    return 0;
}

/* The finished comparison: compare.csv into -o DIR (committed), the table or JSON on stdout. */
static int write_results(const mc_cli_common *co, const compare_args *a, mc_outdir *od,
                         const mc_compare_result *r)
{
    ins_err e;
    const mc_compare_req q = {.n_times = a->n_times > 0 ? a->n_times : 1,
                              .mc_iterations = a->mc_iterations,
                              .limit_m = a->limit_m,
                              .axis = a->axis};
    ins_status st =
        co->out != NULL ? mc_compare_write(od->write_dir, &q, r, a->n_cand, &e) : INS_OK;
    st = st == INS_OK ? mc_outdir_commit(od, &e) : st;
    if (st != INS_OK) {
        return mc_cli_fail(st, &e);
    }
    if (co->json) {
        mc_compare_print_json(stdout, &q, r, a->n_cand);
    } else {
        mc_compare_print(stdout, &q, r, a->n_cand);
    }
    if (co->out != NULL && !co->json) {
        printf("wrote %s/compare.csv\n", co->out);
    }
    return 0;
}

int mc_cmd_compare(int argc, char **argv)
{
    mc_cli_common co = {0};
    compare_args a = {.axis = MC_CHAN_CROSS};
    int rc = mc_cli_parse(&compare_spec, argc, argv, &co, &a);
    if (rc != 0) {
        return rc < 0 ? MC_EXIT_OK : rc;
    }
    if (co.plot && co.json) {
        return mc_cli_usage_error("compare", "--json and --plot: stdout holds the one JSON object; "
                                             "draw the figures with strapsim plot DIR afterwards");
    }
    if (co.report && co.json) {
        return mc_cli_usage_error("compare", "--json and --report: stdout holds the one JSON "
                                             "object; write the page with strapsim report DIR "
                                             "afterwards");
    }
    if (co.plot && co.out == NULL) {
        return mc_cli_usage_error("compare", "--plot needs -o DIR");
    }
    if (co.report && co.out == NULL) {
        return mc_cli_usage_error("compare", "--report needs -o DIR");
    }
    if (a.n_cand == 0) {
        add_candidate(&a, CAND_SCENE_ALONE, NULL);
    }
    co.quiet = 1; /* no progress lines: one per candidate would break up the table */
    mc_compare_result *r = calloc(a.n_cand, sizeof *r);
    if (r == NULL) {
        fprintf(stderr, "strapsim: error: out of memory\n");
        return MC_EXIT_FAILURE;
    }
    mc_outdir od; /* -o DIR: checked, locked and staged as run's before the first candidate */
    mc_outdir_none(&od, co.out != NULL ? co.out : ".");
    if (co.out != NULL) {
        ins_err e;
        const ins_status st = mc_outdir_open(&od, co.out, MC_OUTDIR_STAGE, &e);
        if (st != INS_OK) {
            free(r);
            return mc_cli_fail(st, &e);
        }
    }
    mc_stop_guard guard; /* a stop signal ends compare after the candidate under way */
    mc_stop_install(&guard);
    size_t done = 0;
    for (; done < a.n_cand && rc == 0 && !mc_stop_requested(NULL); ++done) {
        rc = run_candidate(&co, &a, &a.cand[done], &r[done]);
    }
    const int sig = mc_stop_restore(&guard);
    if (rc == 0 && sig != 0) {
        char what[160];
        snprintf(what, sizeof what, "after %zu of %zu candidates; nothing written", done, a.n_cand);
        rc = mc_stop_report(sig, what);
    }
    if (rc == 0) {
        rc = write_results(&co, &a, &od, r);
    }
    if (rc == 0 && co.plot && co.out != NULL) {
        fflush(stdout);
        rc = mc_cli_plot_with(co.out, a.limit_m, 0.0); /* under the lock */
    }
    if (rc == 0 && co.report && co.out != NULL) {
        fflush(stdout);
        rc = mc_cli_report(co.out, !co.plot, a.limit_m); /* the figures once */
    }
    mc_outdir_close(&od, rc == 0);
    free(r);
    return rc;
}
