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
#include "mc_outnames.h"
#include "mc_predict.h"
#include "mc_report.h"
#include "mc_scene.h"
#include "traj.h"

#define MAX_CANDIDATES 32
#define MAX_TIMES 8
#define LABEL_BYTES 64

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
    "      --at-s T          a report time (s from the trajectory's start; repeatable,\n"
    "                        at most 8; default its end)\n"
    "      --mc N            also run N Monte-Carlo iterations per candidate\n"
    "      --limit-m M       a requirement: 3 sigma of --axis at most M metres; the\n"
    "                        table and CSV say which candidates meet it\n"
    "      --axis AXIS       the axis of --limit-m: along, cross (default) or down\n"
    "  -o, --output DIR      write DIR/compare.csv (and DIR/run.json)\n"
    "      --plot            then draw DIR/compare.png: the candidates' 3 sigma along,\n"
    "                        cross and down (the Monte Carlo's with --mc, else the\n"
    "                        prediction's) against the --limit-m line\n"
    "  -s, --seed N          the Monte Carlo's seed (default: each scene's)\n"
    "  -t, --threads N       Monte-Carlo threads (default: all online cores)\n"
    "  -q, --quiet           no progress line\n"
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
    double at_s[MAX_TIMES];
    size_t n_times;
    long mc_iterations; /* 0: no Monte Carlo */
    double limit_m;     /* 0: none */
    int axis;           /* MC_CHAN_ALONG, _CROSS or _DOWN */
} compare_args;

/* The channels compared, in column order. */
static const int compare_chan[3] = {MC_CHAN_ALONG, MC_CHAN_CROSS, MC_CHAN_DOWN};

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
        if (strcmp(arg, mc_chan_names[compare_chan[i]]) == 0) {
            a->axis = compare_chan[i]; /* a second --axis is refused by mc_cli_parse */
            return 0;
        }
    }
    return mc_cli_usage_error("compare", "--axis expects along, cross or down");
}

static int parse_time(compare_args *a, const char *arg)
{
    if (a->n_times == MAX_TIMES) {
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
        return mc_cli_opt_iterations("compare", arg, 2, &a->mc_iterations);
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
                                             MC_CLI_OPT_HELP,
                                             MC_CLI_OPT_END};

static const mc_cli_spec compare_spec = {
    .cmd = "compare",
    .help = compare_help,
    .shorts = ":o:s:t:qh",
    .opts = compare_opts,
    .own = compare_opt,
    .positional = "scene",
    .repeatable = "ISVT",
};

/* The results of one candidate at each time. */
typedef struct cand_result {
    char label[LABEL_BYTES];
    double t_s[MAX_TIMES];
    double lin[MAX_TIMES][3];                                    /* 1σ (m) */
    double mc[MAX_TIMES][3], lo[MAX_TIMES][3], hi[MAX_TIMES][3]; /* NaN without --mc */
    long iterations;
    char scene_name[256]; /* its scene's name: the first one's titles the figure */
} cand_result;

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
        stem_of(c->arg, label, LABEL_BYTES);
        return scene;
    case CAND_SCENE:
        stem_of(c->arg, label, LABEL_BYTES);
        return c->arg;
    case CAND_VARIANT:
        snprintf(buf, size, "%s", c->arg);
        snprintf(label, LABEL_BYTES, "%s", c->arg);
        for (char *p = buf, *semi; p != NULL && sets->n < MC_SCENE_SETS_MAX; p = semi) {
            semi = strchr(p, ';');
            if (semi != NULL) {
                *semi++ = '\0';
            }
            sets->kv[sets->n++] = p;
        }
        return scene;
    default:
        stem_of(scene, label, LABEL_BYTES);
        return scene;
    }
}

/* The sample of time t_s (from the start) of tr, or an error. */
static ins_status time_index(const traj *tr, double t_s, size_t *k, ins_err *e)
{
    const double span = tr->t_s[tr->n - 1] - tr->t_s[0];
    const double kd = round(t_s / tr->dt_s);
    if (!(kd <= (double)(tr->n - 1))) {
        ins_err_set(e, "--at-s %g s is beyond the trajectory's %g s", t_s, span);
        return INS_ERR_INPUT;
    }
    *k = (size_t)kd;
    return INS_OK;
}

/* The prediction's 1σ at the candidate's times. */
static ins_status cand_predict(const mc_cli_inputs *in, const size_t *k, size_t n_times,
                               cand_result *r, ins_err *e)
{
    mc_predict p;
    ins_status st = mc_predict_run(&in->scene, in->tr, &p, e);
    if (st != INS_OK) {
        return st;
    }
    for (size_t j = 0; j < n_times; ++j) {
        for (int c = 0; c < 3; ++c) {
            r->lin[j][c] = mc_predict_sigma_total(&p, k[j], compare_chan[c]);
        }
    }
    mc_predict_free(&p);
    return INS_OK;
}

/* The Monte Carlo's 1σ and its 95 % interval at the candidate's times. */
static ins_status cand_mc(const mc_cli_common *co, const mc_cli_inputs *in, long iterations,
                          const size_t *k, size_t n_times, cand_result *r, ins_err *e)
{
    mc_run_cfg cfg = mc_cli_run_cfg(co, in, iterations, in->scene.seed);
    mc_result res;
    ins_status st = mc_run(&cfg, &res, e);
    if (st != INS_OK) {
        return st;
    }
    for (size_t j = 0; j < n_times; ++j) {
        for (int c = 0; c < 3; ++c) {
            const double s = mc_acc_sigma(res.acc, k[j], (size_t)compare_chan[c]);
            r->mc[j][c] = s;
            mc_sigma_ci(s, res.iterations, 0.95, &r->lo[j][c], &r->hi[j][c]);
        }
    }
    r->iterations = res.iterations;
    mc_result_free(&res);
    return INS_OK;
}

/* One candidate: load, predict, and the Monte Carlo when asked; 0 or an exit code. */
static int run_candidate(mc_cli_common *co, const compare_args *a, const candidate *c,
                         cand_result *r)
{
    char buf[MC_SCENE_SETS_BYTES];
    mc_scene_sets sets;
    const char *scene =
        cand_setup(c, mc_cli_scene_path(co), &co->sets, &sets, buf, sizeof buf, r->label);
    mc_cli_inputs in = {0};
    int rc = mc_cli_load_inputs(scene, &sets, &in.scene, &in.tr, &in.nav);
    if (rc != 0) {
        fprintf(stderr, "  (candidate %s)\n", r->label);
        return rc;
    }
    snprintf(r->scene_name, sizeof r->scene_name, "%s", in.scene.name);
    ins_err e;
    size_t k[MAX_TIMES];
    const char *inputs[] = {in.scene.path, in.scene.trajectory_path};
    /* before the candidate's work: no output of -o DIR is its scene or trajectory */
    ins_status st = co->out != NULL ? mc_outnames_dir_not_input(co->out, inputs, 2, &e) : INS_OK;
    const size_t n_times = a->n_times > 0 ? a->n_times : 1;
    for (size_t j = 0; j < n_times && st == INS_OK; ++j) {
        k[j] = in.tr->n - 1;
        st = a->n_times > 0 ? time_index(in.tr, a->at_s[j], &k[j], &e) : INS_OK;
        r->t_s[j] = in.tr->t_s[k[j]] - in.tr->t_s[0];
    }
    for (size_t j = 0; j < MAX_TIMES; ++j) {
        for (int ch = 0; ch < 3; ++ch) {
            r->mc[j][ch] = r->lo[j][ch] = r->hi[j][ch] = NAN;
        }
    }
    st = st == INS_OK ? cand_predict(&in, k, n_times, r, &e) : st;
    if (st == INS_OK && a->mc_iterations > 0) {
        st = cand_mc(co, &in, a->mc_iterations, k, n_times, r, &e);
    }
    mc_cli_inputs_free(&in);
    if (st != INS_OK) {
        fprintf(stderr, "strapsim: error: %s\n  (candidate %s)\n", e.msg, r->label);
        return st == INS_ERR_INPUT ? MC_EXIT_BAD_INPUT : MC_EXIT_FAILURE;
    }
    return 0;
}

/* "yes"/"no" against the limit, "" without one. */
static const char *meets(const compare_args *a, const cand_result *r, size_t j)
{
    if (!(a->limit_m > 0.0)) {
        return "";
    }
    const int c = a->axis == MC_CHAN_ALONG ? 0 : a->axis == MC_CHAN_CROSS ? 1 : 2;
    const double s = isfinite(r->mc[j][c]) ? r->mc[j][c] : r->lin[j][c];
    return 3.0 * s <= a->limit_m ? "yes" : "no";
}

static void print_cell(double v)
{
    if (isfinite(v)) {
        printf(" %9.4f", v);
    } else {
        printf(" %9s", "-");
    }
}

static void print_table(const compare_args *a, const cand_result *r, size_t n)
{
    const size_t n_times = a->n_times > 0 ? a->n_times : 1;
    for (size_t j = 0; j < n_times; ++j) {
        printf("%scomparison of %zu candidates (m), exact linear prediction%s:\n",
               j == 0 ? "" : "\n", n, a->mc_iterations > 0 ? " and Monte Carlo" : "");
        printf("  %-24s %8s %9s %9s %9s %9s %9s %9s", "candidate", "t (s)", "along 1s", "cross 1s",
               "down 1s", "along 3s", "cross 3s", "down 3s");
        if (a->mc_iterations > 0) {
            printf(" %9s %21s", "MC cross", "95% CI of 1 sigma");
        }
        printf("%s\n", a->limit_m > 0.0 ? "  meets" : "");
        for (size_t i = 0; i < n; ++i) {
            printf("  %-24.24s %8.3f", r[i].label, r[i].t_s[j]);
            for (int c = 0; c < 3; ++c) {
                print_cell(r[i].lin[j][c]);
            }
            for (int c = 0; c < 3; ++c) {
                print_cell(3.0 * r[i].lin[j][c]);
            }
            if (a->mc_iterations > 0) {
                print_cell(r[i].mc[j][1]);
                printf("  [%8.4f, %8.4f]", r[i].lo[j][1], r[i].hi[j][1]);
            }
            printf("%s%s\n", a->limit_m > 0.0 ? "  " : "", meets(a, &r[i], j));
        }
    }
    if (a->limit_m > 0.0) {
        printf("meets: 3 sigma %s <= %g m (%s)\n", mc_chan_names[a->axis], a->limit_m,
               a->mc_iterations > 0 ? "the Monte Carlo's" : "the prediction's");
    }
}

/* ",v" with %.10g, or "," alone for a value that is not finite. */
static void csv_num(ins_outfile *o, double v)
{
    if (isfinite(v)) {
        ins_outfile_printf(o, ",%.10g", v);
    } else {
        ins_outfile_printf(o, ",");
    }
}

static void csv_row(ins_outfile *o, const compare_args *a, const cand_result *r, size_t j)
{
    ins_outfile_printf(o, "\""); /* the label quoted, its quotes doubled (RFC 4180) */
    for (const char *p = r->label; *p != '\0'; ++p) {
        ins_outfile_printf(o, *p == '"' ? "\"\"" : "%c", *p);
    }
    ins_outfile_printf(o, "\",%.10g", r->t_s[j]);
    for (int c = 0; c < 3; ++c) {
        csv_num(o, r->lin[j][c]);
        csv_num(o, 3.0 * r->lin[j][c]);
        csv_num(o, r->mc[j][c]);
        csv_num(o, r->lo[j][c]);
        csv_num(o, r->hi[j][c]);
        csv_num(o, 3.0 * r->mc[j][c]);
    }
    const char *m = meets(a, r, j);
    ins_outfile_printf(o, ",%s\n", m[0] == 'y' ? "1" : m[0] == 'n' ? "0" : "");
}

static ins_status write_csv(const char *dir, const compare_args *a, const cand_result *r, size_t n,
                            ins_err *e)
{
    ins_outfile o;
    ins_status st = ins_outfile_mkdir_p(dir, e);
    if (st == INS_OK) {
        st = ins_outfile_open(&o, dir, "compare.csv", e);
    }
    if (st != INS_OK) {
        return st;
    }
    ins_outfile_printf(&o, "candidate,t_s");
    for (int c = 0; c < 3; ++c) {
        const char *ch = mc_chan_names[compare_chan[c]];
        ins_outfile_printf(&o,
                           ",%s_lin_sigma_m,%s_lin_3sigma_m,%s_mc_sigma_m,%s_mc_sigma_ci95_lo_m,"
                           "%s_mc_sigma_ci95_hi_m,%s_mc_3sigma_m",
                           ch, ch, ch, ch, ch, ch);
    }
    ins_outfile_printf(&o, ",meets_limit\n");
    const size_t n_times = a->n_times > 0 ? a->n_times : 1;
    for (size_t i = 0; i < n; ++i) {
        for (size_t j = 0; j < n_times; ++j) {
            csv_row(&o, a, &r[i], j);
        }
    }
    st = mc_cli_outfile_finish(&o, e);
    /* run.json: the first candidate's scene names the figure (mc_plot.h) */
    static const char *const files[] = {"compare.csv", NULL};
    const mc_report_meta m = {.command = "compare", .name = r[0].scene_name, .files = files};
    return st == INS_OK ? mc_report_write_meta(dir, &m, e) : st;
}

int mc_cmd_compare(int argc, char **argv)
{
    mc_cli_common co = {0};
    compare_args a = {.axis = MC_CHAN_CROSS};
    int rc = mc_cli_parse(&compare_spec, argc, argv, &co, &a);
    if (rc != 0) {
        return rc < 0 ? MC_EXIT_OK : rc;
    }
    if (co.plot && co.out == NULL) {
        return mc_cli_usage_error("compare", "--plot needs -o DIR");
    }
    if (a.n_cand == 0) {
        add_candidate(&a, CAND_SCENE_ALONE, NULL);
    }
    co.quiet = 1; /* no progress lines: one per candidate would break up the table */
    cand_result *r = calloc(a.n_cand, sizeof *r);
    if (r == NULL) {
        fprintf(stderr, "strapsim: error: out of memory\n");
        return MC_EXIT_FAILURE;
    }
    for (size_t i = 0; i < a.n_cand && rc == 0; ++i) {
        rc = run_candidate(&co, &a, &a.cand[i], &r[i]);
    }
    if (rc == 0) {
        ins_err e;
        ins_status st = co.out != NULL ? write_csv(co.out, &a, r, a.n_cand, &e) : INS_OK;
        if (st != INS_OK) {
            rc = mc_cli_fail(st, &e);
        } else {
            print_table(&a, r, a.n_cand);
            if (co.out != NULL) {
                printf("wrote %s/compare.csv\n", co.out);
            }
        }
    }
    if (rc == 0 && co.plot && co.out != NULL) {
        fflush(stdout);
        rc = mc_cli_plot_with(co.out, a.limit_m, 0.0);
    }
    free(r);
    return rc;
}
