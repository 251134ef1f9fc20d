/*
 * cmd_allan.c - `strapsim allan`: Allan deviation and PSD of a scene's
 * sensor noise, or of a recorded IMU log, with the fit of Q, σ_BIS and K.
 *
 *   strapsim allan [SCENE] [-o DIR] [--duration-s T] [--rate-hz F] [--save-log FILE.csv]
 *   strapsim allan --log FILE.csv [-o DIR] [--write-scene FILE.yaml [--trajectory TRAJ]]
 *
 * Scene mode: for every sensor axis with noise, one record of T seconds at
 * F Hz (default 10 h at 100 Hz, as the seed's figures 2.2-2.5) of the
 * axis's stochastic terms (white, FFT 1/f over the whole record, rate random
 * walk, quantization; a turn-on bias is a constant and does not show; the
 * temperature ramp is deterministic and left out), no pre-period, drawn
 * by the engine's generators (ins_noise_kinds.h). N redundant sensors are
 * the mean of N independent ones, as in the engine; the theory lines and
 * the specified values are those of the mean, the levels /√N (seed §A.6).
 * Outputs allan.csv and psd.csv (SI units) with the theory lines of each term
 * and the combined curve (seed eq 2.15), and prints specified against
 * fitted values in the units of the scene keys.
 */
#define _XOPEN_SOURCE 700 /* realpath */
#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ins_allan.h"
#include "ins_noise.h"
#include "ins_noise_kinds.h"
#include "ins_units.h"
#include "mc_cli.h"
#include "mc_outdir.h"
#include "mc_log.h"
#include "ins_outfile.h"
#include "mc_scene.h"

#define ALLAN_DEFAULT_DURATION_S 36000.0
#define ALLAN_DEFAULT_RATE_HZ 100.0
/* Confidence level of the Allan intervals (1σ-equivalent). */
#define ALLAN_CI_LEVEL 0.683
/* Least number of non-overlapping clusters at the longest τ. */
#define ALLAN_MIN_CLUSTERS 8
#define ALLAN_MAX_POINTS 64
/* Welch segment: the largest power of two at most this and at most n/8. */
#define ALLAN_PSD_SEG_MAX 65536u
/* PSD output: bins grouped geometrically, this factor wide. */
#define ALLAN_PSD_GROUP 1.05

/*
 * The values of one sensor axis, SI, indexed by ins_kind: the kinds with an
 * Allan line (ins_noise_kinds.h: white, 1/f, rate random walk, quantization)
 * are drawn and drawn as theory; the others are 0 here.
 */
typedef struct axis_levels {
    double v[INS_N_KINDS];
} axis_levels;

/* The unit of a sensor's rate in the output files. */
static const char *const si_unit_of[INS_N_SENSORS] = {"rad/s", "m/s^2"};

/* The kinds the fit gives (Q, σ_BIS, K), in the order of the printed columns and fitted keys. */
static const ins_kind fitted_kinds[3] = {INS_KIND_WHITE, INS_KIND_BIS, INS_KIND_RRW};

/* Long-only options (no letter: -n and -r mean --iterations and --resume elsewhere). */
enum { ALLAN_OPT_RATE = 0x200, ALLAN_OPT_NON_OVERLAPPING, ALLAN_OPT_TRAJECTORY };

static const char allan_help[] =
    "usage: strapsim allan [SCENE] [options]\n"
    "       strapsim allan --log FILE.csv [options]\n"
    "      Allan deviation (overlapping, octave cluster times, 68.3 % confidence\n"
    "      intervals from the equivalent degrees of freedom) and Welch PSD (Blackman\n"
    "      window) of every noisy sensor axis of SCENE, simulated at rest, or of a\n"
    "      recorded log; fits Q (white), sigma_BIS (1/f floor) and K (rate random walk)\n"
    "      and prints them beside the scene's values.\n"
    "\n"
    "options:\n"
    "  -o, --output DIR        output directory (default: out/<scene or log stem>)\n"
    "  -d, --duration-s T      simulated record length (s), default 36000 (10 h)\n"
    "      --rate-hz F         simulated sample rate (Hz), default 100\n"
    "  -l, --log FILE.csv      analyse a recorded log (columns by header name, units in the\n"
    "                          names, gaps split it; scenarios/README.md \"IMU logs\");\n"
    "                          with --rate-hz F: a log without time stamps sampled at F\n"
    "      --tau-min S         fit only cluster times >= S s (default: automatic, where\n"
    "                          the curve is white: above the anti-alias filter)\n"
    "  -S, --save-log FILE.csv with SCENE: also save the simulated at-rest records of all six\n"
    "                          axes as a log (10 significant digits; axes without noise are 0),\n"
    "                          for a round trip through --log FILE.csv --write-scene\n"
    "  -w, --write-scene FILE  with --log: write the fitted values as an IMU file that a\n"
    "                          scene includes (imu: FILE); absent terms 0, their upper\n"
    "                          bound in a comment\n"
    "      --trajectory TRAJ   with --write-scene: write a whole scene instead (trajectory:\n"
    "                          TRAJ, its absolute path; the fitted imu: inline), which\n"
    "                          strapsim run and predict accept as it is\n"
    "      --non-overlapping   the non-overlapping estimator (for week-long logs)\n"
    "      --plot              then draw the Allan deviation and PSD figure into DIR\n"
    "      --set KEY=VALUE     override a scene key, as if the file held it (repeatable;\n"
    "                          e.g. --set imu.gyro.bis_dph=5; see scenarios/README.md)\n"
    "  -h, --help              this text\n"
    "\n"
    "outputs:\n"
    "  allan.csv  sensor, axis, tau_s, adev, its interval, edf, noise type, the theory\n"
    "             lines (white, bis, rrw, quantization, total eq 2.15), the fitted total\n"
    "             and the fitted terms (white, bis, rrw, ramp; 0 where absent), fit_used\n"
    "  psd.csv    sensor, axis, f_hz, two-sided PSD (unit^2/Hz; one-sided = 2x) and theory\n"
    "\n"
    "exit status: 0 ok, 2 bad input or usage, 1 other failure\n";

/* The options of `allan` beyond the shared ones (SCENE, -o DIR, --plot). */
typedef struct allan_args {
    const char *log_path;
    const char *write_scene;
    const char *trajectory;  /* --trajectory: --write-scene writes a whole scene, or NULL */
    char traj_abs[PATH_MAX]; /* its absolute path (checked before anything is written) */
    const char *save_log;    /* scene mode: the records as a log, or NULL */
    double duration_s;
    double rate_hz;
    int rate_given;   /* --rate-hz on the command line (with --log: a log without time) */
    double tau_min_s; /* --tau-min, 0: automatic */
    int overlapping;
} allan_args;

/* getopt code of --tau-min (long only). */
#define OPT_TAU_MIN 1000

static int allan_opt(void *ctx, int c, const char *arg)
{
    allan_args *a = ctx;
    switch (c) {
    case 'd':
        if (!mc_cli_parse_double(arg, 1.0, 1e7, &a->duration_s)) {
            return mc_cli_usage_error("allan", "--duration-s expects seconds from 1 to 1e7");
        }
        return 0;
    case ALLAN_OPT_RATE:
        if (!mc_cli_parse_double(arg, 1.0, 1e5, &a->rate_hz)) {
            return mc_cli_usage_error("allan", "--rate-hz expects a rate from 1 to 1e5 Hz");
        }
        a->rate_given = 1;
        return 0;
    case OPT_TAU_MIN:
        if (!mc_cli_parse_double(arg, 1e-6, 1e7, &a->tau_min_s)) {
            return mc_cli_usage_error("allan", "--tau-min expects seconds from 1e-6 to 1e7");
        }
        return 0;
    case 'l':
        a->log_path = arg;
        return 0;
    case 'w':
        a->write_scene = arg;
        return 0;
    case 'S':
        a->save_log = arg;
        return 0;
    case ALLAN_OPT_TRAJECTORY:
        a->trajectory = arg;
        return 0;
    case ALLAN_OPT_NON_OVERLAPPING:
        a->overlapping = 0;
        return 0;
    default:
        return MC_CLI_NOT_MINE;
    }
}

static const struct option allan_opts[] = {
    MC_CLI_OPT_OUTPUT,
    {"duration-s", required_argument, NULL, 'd'},
    {"rate-hz", required_argument, NULL, ALLAN_OPT_RATE},
    {"log", required_argument, NULL, 'l'},
    {"write-scene", required_argument, NULL, 'w'},
    {"trajectory", required_argument, NULL, ALLAN_OPT_TRAJECTORY},
    {"save-log", required_argument, NULL, 'S'},
    {"non-overlapping", no_argument, NULL, ALLAN_OPT_NON_OVERLAPPING},
    {"tau-min", required_argument, NULL, OPT_TAU_MIN},
    MC_CLI_OPT_PLOT,
    MC_CLI_OPT_SET,
    MC_CLI_OPT_HELP,
    MC_CLI_OPT_END};

static const mc_cli_spec allan_spec = {
    .cmd = "allan",
    .help = allan_help,
    .shorts = ":o:d:l:w:S:h",
    .opts = allan_opts,
    .own = allan_opt,
    .positional = "scene",
};

static int parse_allan_args(int argc, char **argv, mc_cli_common *co, allan_args *a)
{
    int rc = mc_cli_parse(&allan_spec, argc, argv, co, a);
    if (rc != 0) {
        return rc;
    }
    if (a->log_path != NULL && co->scene_path != NULL) {
        return mc_cli_usage_error("allan", "give a SCENE or --log FILE, not both");
    }
    if (a->save_log != NULL && (a->log_path != NULL || a->save_log[0] == '\0')) {
        return mc_cli_usage_error("allan", "--save-log FILE needs a SCENE (not --log)");
    }
    if (a->write_scene != NULL && a->log_path == NULL) {
        return mc_cli_usage_error("allan", "--write-scene needs --log FILE");
    }
    if (a->trajectory != NULL && a->write_scene == NULL) {
        return mc_cli_usage_error("allan", "--trajectory needs --write-scene FILE");
    }
    return 0;
}

/* ---- one axis: curve, fit, rows ---- */

/* What an axis's analysis produced. */
typedef struct axis_result {
    ins_allan_point pts[ALLAN_MAX_POINTS];
    size_t n_pts;
    ins_allan_fit_result fit;
    int fit_ok;
    int constant; /* the record is constant: Allan deviation 0 at every τ, no terms */
} axis_result;

/* A record to analyse: samples, rate, segments between gaps, the estimator, the fit's τ limit. */
typedef struct axis_input {
    const double *x;
    size_t n;
    double fs;
    size_t n_seg; /* 1: one record */
    const size_t *seg_start;
    int overlapping;
    double tau_min_s;
} axis_input;

/* The pooled curve of a log split by gaps: each segment's points at the octaves of the longest. */
static ins_status pooled_curve(const axis_input *in, axis_result *r, ins_err *err)
{
    size_t longest = 0, m[ALLAN_MAX_POINTS];
    for (size_t s = 0; s < in->n_seg; s++) {
        size_t len = in->seg_start[s + 1] - in->seg_start[s];
        longest = len > longest ? len : longest;
    }
    r->n_pts = ins_allan_octaves(longest, ALLAN_MIN_CLUSTERS, m, ALLAN_MAX_POINTS);
    if (r->n_pts < 3) {
        ins_err_set(err,
                    "the longest segment of %zu samples is too short for an Allan curve "
                    "(expected at least %d samples)",
                    longest, 4 * ALLAN_MIN_CLUSTERS);
        return INS_ERR_INPUT;
    }
    ins_allan_point(*seg)[ALLAN_MAX_POINTS] = calloc(in->n_seg, sizeof *seg);
    const ins_allan_point **ptr = calloc(in->n_seg, sizeof *ptr);
    ins_status st = seg != NULL && ptr != NULL ? INS_OK : INS_ERR_NOMEM;
    for (size_t s = 0; st == INS_OK && s < in->n_seg; s++) {
        size_t a = in->seg_start[s], len = in->seg_start[s + 1] - a, k = 0;
        while (k < r->n_pts && m[k] <= len / ALLAN_MIN_CLUSTERS) {
            k++;
        }
        st = ins_allan_curve(in->x + a, len, in->fs, m, k, in->overlapping, ALLAN_CI_LEVEL, seg[s],
                             err);
        ptr[s] = seg[s];
    }
    if (st == INS_OK) {
        ins_allan_pool(ptr, in->n_seg, r->n_pts, ALLAN_CI_LEVEL, r->pts);
    } else if (st == INS_ERR_NOMEM) {
        ins_err_set(err, "out of memory for the segments' Allan curves");
    }
    free(seg);
    free(ptr);
    return st;
}

static ins_status analyse_axis(const axis_input *in, axis_result *r, ins_err *err)
{
    size_t m[ALLAN_MAX_POINTS];
    ins_status st = INS_OK;
    if (in->n_seg > 1) {
        st = pooled_curve(in, r, err);
    } else {
        r->n_pts = ins_allan_octaves(in->n, ALLAN_MIN_CLUSTERS, m, ALLAN_MAX_POINTS);
        if (r->n_pts < 3) {
            ins_err_set(err, "%zu samples are too few for an Allan curve (expected at least %d)",
                        in->n, 4 * ALLAN_MIN_CLUSTERS);
            return INS_ERR_INPUT;
        }
        st = ins_allan_curve(in->x, in->n, in->fs, m, r->n_pts, in->overlapping, ALLAN_CI_LEVEL,
                             r->pts, err);
    }
    if (st != INS_OK) {
        return st;
    }
    r->constant = 1;
    for (size_t i = 0; i < r->n_pts; i++) {
        r->constant &= r->pts[i].adev == 0.0;
    }
    memset(&r->fit, 0, sizeof r->fit);
    if (r->constant) {
        r->fit_ok = 1; /* no noise: every term 0 */
        return INS_OK;
    }
    const ins_allan_fit_opts o = {
        .n = in->n_seg > 1 ? 0 : in->n, .overlapping = in->overlapping, .tau_min_s = in->tau_min_s};
    ins_err fe;
    r->fit_ok = ins_allan_fit(r->pts, r->n_pts, &o, &r->fit, &fe) == INS_OK;
    return INS_OK;
}

static const char *noise_name(ins_allan_noise k)
{
    switch (k) {
    case INS_ALLAN_WHITE_ANGLE:
        return "quantization";
    case INS_ALLAN_WHITE_RATE:
        return "white";
    case INS_ALLAN_FLICKER:
        return "flicker";
    case INS_ALLAN_RANDOM_WALK:
        return "random_walk";
    }
    return "?";
}

/* The fitted Q, σ_BIS, K as levels (quantization is not fitted). */
static void fit_levels(const ins_allan_fit_result *f, axis_levels *lv)
{
    *lv = (axis_levels){{0}};
    lv->v[INS_KIND_WHITE] = f->q;
    lv->v[INS_KIND_BIS] = f->bis;
    lv->v[INS_KIND_RRW] = f->k;
}

static void write_allan_rows(ins_outfile *o, int sensor, int axis, const axis_result *r,
                             const axis_levels *spec)
{
    const int nt = ins_noise_kinds_n_theory();
    for (size_t i = 0; i < r->n_pts; i++) {
        const ins_allan_point *p = &r->pts[i];
        double th[INS_N_KINDS + 1];
        ins_noise_kinds_adev(spec->v, p->tau_s, th);
        ins_outfile_printf(o, "%s,%c,%s,%.9g,%.9g,%.9g,%.9g,%.4g,%s",
                           ins_sensor_name((ins_sensor)sensor), "xyz"[axis], si_unit_of[sensor],
                           p -> tau_s, p -> adev, p -> ci_lo, p -> ci_hi, p -> edf,
                           noise_name(p->noise));
        for (int j = 0; j <= nt; j++) {
            ins_outfile_printf(o, ",%.9g", th[j]);
        }
        double term[INS_ALLAN_N_TERMS];
        double total = r->fit_ok ? ins_allan_fit_model(&r->fit, p->tau_s, term) : NAN;
        ins_outfile_printf(o, ",%.9g", total);
        for (int t = INS_ALLAN_TERM_Q; t <= INS_ALLAN_TERM_R; t++) {
            ins_outfile_printf(o, ",%.9g", r->fit_ok ? term[t] : NAN);
        }
        int used = r->fit_ok && !r->constant && i >= r->fit.first;
        ins_outfile_printf(o, ",%d\n", used);
    }
}

/*
 * Welch PSD of the record's segments (each segment's mean and trend removed
 * per Welch segment), averaged with weights of their Welch segment counts.
 */
static ins_status segments_psd(const axis_input *in, size_t seg, double *psd, ins_err *err)
{
    size_t n_bins = seg / 2 + 1, total = 0;
    double *one = malloc(n_bins * sizeof *one);
    if (one == NULL) {
        ins_err_set(err, "out of memory for the PSD");
        return INS_ERR_NOMEM;
    }
    memset(psd, 0, n_bins * sizeof *psd);
    ins_status st = INS_OK;
    for (size_t s = 0; st == INS_OK && s < in->n_seg; s++) {
        size_t a = in->seg_start[s], len = in->seg_start[s + 1] - a;
        if (len < seg) {
            continue;
        }
        size_t count = (len - seg) / (seg / 2) + 1;
        st = ins_psd_welch(in->x + a, len, in->fs, seg, 1, NULL, in->n_seg > 1 ? one : psd, err);
        if (in->n_seg > 1) {
            for (size_t k = 0; k < n_bins; k++) {
                psd[k] += one[k] * (double)count;
            }
        }
        total += count;
    }
    for (size_t k = 0; in->n_seg > 1 && k < n_bins; k++) {
        psd[k] /= (double)total;
    }
    free(one);
    return st;
}

static ins_status write_psd_rows(ins_outfile *o, int sensor, int axis, const axis_input *in,
                                 const axis_levels *spec, ins_err *err)
{
    size_t longest = 0;
    for (size_t s = 0; s < in->n_seg; s++) {
        size_t len = in->seg_start[s + 1] - in->seg_start[s];
        longest = len > longest ? len : longest;
    }
    const double fs = in->fs;
    size_t seg = 8;
    while (seg * 2 <= ALLAN_PSD_SEG_MAX && seg * 2 <= longest / 8) {
        seg *= 2;
    }
    size_t n_bins = seg / 2 + 1;
    double *psd = malloc(n_bins * sizeof *psd);
    if (psd == NULL) {
        ins_err_set(err, "out of memory for the PSD");
        return INS_ERR_NOMEM;
    }
    const int nt = ins_noise_kinds_n_theory();
    ins_status st = segments_psd(in, seg, psd, err);
    /* groups of bins [k0, k1), k1 ≈ 1.05·k0: averages of the estimate and of the theory */
    for (size_t k0 = 1; st == INS_OK && k0 < n_bins - 1;) {
        size_t k1 = (size_t)ceil((double)k0 * ALLAN_PSD_GROUP);
        k1 = k1 <= k0 ? k0 + 1 : k1;
        k1 = k1 > n_bins - 1 ? n_bins - 1 : k1;
        double est = 0.0, f_mean = 0.0, th_sum[INS_N_KINDS + 1] = {0};
        for (size_t k = k0; k < k1; k++) {
            double f = (double)k * fs / (double)seg, th[INS_N_KINDS + 1];
            ins_noise_kinds_psd(spec->v, f, fs, th);
            est += 0.5 * psd[k];
            f_mean += f;
            for (int j = 0; j <= nt; j++) {
                th_sum[j] += th[j];
            }
        }
        double c = (double)(k1 - k0);
        ins_outfile_printf(o, "%s,%c,%s,%.9g,%.9g,%zu", ins_sensor_name((ins_sensor)sensor),
                           "xyz"[axis], si_unit_of[sensor], f_mean / c, est / c, k1 - k0);
        for (int j = 0; j <= nt; j++) {
            ins_outfile_printf(o, ",%.9g", th_sum[j] / c);
        }
        ins_outfile_printf(o, "\n");
        k0 = k1;
    }
    free(psd);
    return st;
}

/* ---- the record of a scene axis ---- */

/*
 * The specified values of one axis: those of the kinds with an Allan line;
 * N redundant sensors average to the levels /√N (seed §A.6).
 */
static int scene_levels(const mc_scene *sc, int sensor, int axis, axis_levels *lv)
{
    const double red = sqrt((double)(sc->imu.redundancy >= 1 ? sc->imu.redundancy : 1));
    int any = 0;
    for (int k = 0; k < INS_N_KINDS; ++k) {
        const double v = sc->imu.value[sensor][k][axis];
        lv->v[k] = ins_noise_kinds[k].adev != NULL ? v / red : 0.0;
        any |= lv->v[k] != 0.0;
    }
    return any;
}

/*
 * The axis's record into x (gen made for the whole record, no pre-period;
 * 1/f from the FFT reference): the kinds with an Allan line drawn as the
 * engine draws them (ins_noise_kind_draw, iteration 0 of the scene's seed),
 * N redundant sensors as the mean of N independent ones.
 */
static ins_status scene_record(ins_noise_gen *gen, const mc_scene *sc, int sensor, int axis,
                               double *x, size_t n)
{
    const ins_noise_ctx ctx = {.gen = gen}; /* 1/f from the FFT record, no signal */
    const unsigned copies = sc->imu.redundancy >= 1 ? (unsigned)sc->imu.redundancy : 1u;
    memset(x, 0, n * sizeof *x);
    for (int k = 0; k < INS_N_KINDS; ++k) {
        const ins_noise_kind *kind = &ins_noise_kinds[k];
        if (kind->adev == NULL) {
            continue;
        }
        const double level = ins_noise_kind_level(kind, sc->imu.value[sensor][k][axis], 0.0, 0.0);
        ins_status st = ins_noise_kind_draw(kind, &ctx, sc->seed, 0, (ins_sensor)sensor,
                                            (unsigned)axis, level, copies, x);
        if (st != INS_OK) {
            return st;
        }
    }
    return INS_OK;
}

/* ---- printing ---- */

/* The key of fitted kind i of sensor, its unit's factor to SI. */
static double fitted_key(int sensor, int i, char *key, size_t cap)
{
    const ins_kind_sensor *u = &ins_noise_kinds[fitted_kinds[i]].sensor[sensor];
    ins_kind_sensor_key(u, 0, key, cap);
    return ins_kind_sensor_unit(u, 0)->si_per_unit;
}

/* The fit's details under an axis's line: τ used, goodness of fit, bounds, IEEE readings. */
static void print_fit_details(int sensor, int axis, const axis_result *r)
{
    const ins_allan_fit_result *f = &r->fit;
    if (r->constant) {
        printf("        constant record: Allan deviation 0 at every tau, no noise terms\n");
        return;
    }
    if (!r->fit_ok) {
        printf("        no fit (too few usable points)\n");
        return;
    }
    printf("        fit over tau >= %.4g s (%zu of %zu points): ", f->tau_min_s, f->used, r->n_pts);
    if (f->gof_outside == 0) {
        printf("model within the 99.73 %% interval at every tau used\n");
    } else {
        printf("model OUTSIDE the 99.73 %% interval at %zu tau (worst %.4g s)\n", f->gof_outside,
               f->gof_worst_tau_s);
    }
    const double ieee[3] = {f->ieee_n, f->ieee_bis, f->ieee_k};
    printf("        IEEE 952 readings:");
    for (int i = 0; i < 3; i++) {
        char key[64];
        double u = fitted_key(sensor, i, key, sizeof key);
        printf(isfinite(ieee[i]) ? "  %s %.4g" : "  %s -", key, ieee[i] / u);
    }
    printf("   (N at 1 s on the -1/2 line, floor = 0.664 B, K at 3 s on the +1/2 line)\n");
    for (int i = 0; i < 3; i++) {
        char key[64];
        double u = fitted_key(sensor, i, key, sizeof key);
        if ((f->terms & (1u << i)) == 0) {
            printf("        %s absent: < %.4g (upper bound, 2 SE)\n", key, f->bound[i] / u);
        } else {
            printf("        %s %.4g, 68.3 %% interval %.4g .. %.4g\n", key, f->val[i] / u,
                   f->lo[i] / u, f->hi[i] / u);
        }
    }
    if (f->terms & (1u << INS_ALLAN_TERM_R)) {
        printf("        rate ramp R = %.4g %s/s^2 (a drift: not a scene key)\n",
               f->val[INS_ALLAN_TERM_R], sensor == 0 ? "rad" : "m");
    }
    for (int i = 0; i < 3; i++) {
        char key[64];
        fitted_key(sensor, i, key, sizeof key);
        char why[160];
        if (i == INS_ALLAN_TERM_K) {
            snprintf(why, sizeof why,
                     "the longest cluster time %.4g s is below %g x the %.4g s where %s would "
                     "cross the measured floor",
                     f->tau_max_s, INS_ALLAN_K_CROSS_MULTIPLE, f->k_cross_tau_s,
                     (f->terms & (1u << i)) ? "it" : "its bound");
        } else {
            snprintf(why, sizeof why, "%s",
                     (f->terms & (1u << i)) ? "it dominates fewer than 2 cluster times"
                                            : "it could matter at the longest cluster times");
        }
        if (f->unpinned & (1u << i)) {
            fprintf(stderr,
                    "strapsim: warning: %s %c: the record is too short to pin %s (%s; its "
                    "value is an upper bound at most)\n",
                    ins_sensor_name((ins_sensor)sensor), "xyz"[axis], key, why);
        }
    }
}

static void print_axis(int sensor, int axis, const axis_levels *spec, const axis_result *r)
{
    axis_levels fit;
    fit_levels(&r->fit, &fit);
    const double se[3] = {r->fit.q_se, r->fit.bis_se, r->fit.k_se};
    printf("  %-5s %c", ins_sensor_name((ins_sensor)sensor), "xyz"[axis]);
    for (int i = 0; i < 3; i++) {
        const ins_kind k = fitted_kinds[i];
        char key[64];
        const double f = fitted_key(sensor, i, key, sizeof key);
        printf(i < 2 ? "  %s %9.4g -> %9.4g +- %-9.2g" : "  %s %9.4g -> %9.4g +- %.2g\n", key,
               spec->v[k] / f, fit.v[k] / f, se[i] / f);
    }
    print_fit_details(sensor, axis, r);
}

/* ---- the two modes ---- */

/* "theory_white,theory_bis,...,theory_total": the rows with an Allan line. */
static void theory_header(ins_outfile *o)
{
    for (int k = 0; k < INS_N_KINDS; ++k) {
        if (ins_noise_kinds[k].adev != NULL) {
            ins_outfile_printf(o, "theory_%s,", ins_noise_kinds[k].name);
        }
    }
    ins_outfile_printf(o, "theory_total");
}

/* Open allan.csv and psd.csv in dir (created). */
static ins_status open_outputs(const char *dir, ins_outfile *oa, ins_outfile *op, ins_err *e)
{
    ins_status st = ins_outfile_mkdir_p(dir, e);
    if (st == INS_OK) {
        st = ins_outfile_open(oa, dir, "allan.csv", e);
    }
    if (st == INS_OK) {
        st = ins_outfile_open(op, dir, "psd.csv", e);
        if (st != INS_OK) {
            ins_outfile_discard(oa);
        }
    }
    if (st == INS_OK) {
        ins_outfile_printf(oa, "sensor,axis,unit,tau_s,adev,adev_ci_lo,adev_ci_hi,edf,noise,");
        theory_header(oa);
        ins_outfile_printf(oa, ",fit_total,fit_white,fit_bis,fit_rrw,fit_ramp,fit_used\n");
        ins_outfile_printf(op, "sensor,axis,unit,f_hz,psd2_per_hz,bins,");
        theory_header(op);
        ins_outfile_printf(op, "\n");
    }
    return st;
}

/* Close and rename both, or discard both. */
static ins_status finish_outputs(ins_outfile *oa, ins_outfile *op, ins_status st, ins_err *e)
{
    if (st == INS_OK) {
        st = ins_outfile_close(oa, e);
    }
    if (st == INS_OK) {
        st = ins_outfile_close(op, e);
    }
    if (st == INS_OK) {
        st = ins_outfile_commit(oa, e);
    }
    if (st == INS_OK) {
        st = ins_outfile_commit(op, e);
    }
    ins_outfile_discard(oa);
    ins_outfile_discard(op);
    return st;
}

/* One analysed axis: rows into both files, a line on stdout. */
static ins_status emit_axis(ins_outfile *oa, ins_outfile *op, int sensor, int axis,
                            const axis_input *in, const axis_levels *spec, axis_result *r,
                            ins_err *e)
{
    ins_status st = analyse_axis(in, r, e);
    if (st == INS_OK) {
        write_allan_rows(oa, sensor, axis, r, spec);
        st = write_psd_rows(op, sensor, axis, in, spec, e);
    }
    if (st == INS_OK) {
        print_axis(sensor, axis, spec, r);
    }
    return st;
}

/*
 * save_log - the six records keep[axis·n + i] (gyro x,y,z then accel x,y,z,
 * SI) as a log of mc_log.h's format, t = i/fs, 10 significant digits (a
 * relative rounding of 5e-11, far below every noise term the round trip
 * recovers). Written under a temporary name; renamed only when complete.
 */
static ins_status save_log(const char *path, const mc_scene *sc, const double *keep, size_t n,
                           double fs, ins_err *e)
{
    char dir[4096];
    const char *base;
    if (!mc_cli_split_path(path, dir, sizeof dir, &base)) {
        ins_err_set(e, "%s: not a file name (expected --save-log FILE.csv)", path);
        return INS_ERR_INPUT;
    }
    ins_outfile o;
    ins_status st = ins_outfile_open(&o, dir, base, e);
    if (st != INS_OK) {
        return st;
    }
    ins_outfile_printf(&o, "# at-rest records of scene %s (strapsim allan --save-log), seed %llu\n",
                       sc->path, (unsigned long long)sc->seed);
    ins_outfile_printf(&o, "%s\n", MC_LOG_HEADER_SI);
    for (size_t i = 0; i < n; i++) {
        const double *k = keep + i;
        ins_outfile_printf(&o, "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n", (double)i / fs, k[0],
                           k[n], k[2 * n], k[3 * n], k[4 * n], k[5 * n]);
    }
    return mc_cli_outfile_finish(&o, e);
}

static ins_status run_scene(const allan_args *a, const mc_scene *sc, const char *dir, ins_err *e)
{
    ins_noise_cfg cfg;
    size_t n = (size_t)llround(a->duration_s * a->rate_hz);
    ins_status st = ins_noise_cfg_init(&cfg, a->rate_hz, a->duration_s, 0.0, n, e);
    if (st != INS_OK) {
        return st;
    }
    ins_noise_gen *gen = ins_noise_gen_new(&cfg, mc_scene_has_pink(sc), e);
    double *x = malloc(n * sizeof *x);
    axis_result *r = malloc(sizeof *r);
    double *keep = a->save_log != NULL ? calloc(6 * n, sizeof *keep) : NULL; /* [axis][n] */
    ins_outfile oa, op;
    if (gen == NULL || x == NULL || r == NULL || (a->save_log != NULL && keep == NULL)) {
        st = INS_ERR_NOMEM;
        ins_err_set(e, "out of memory for a record of %zu samples", n);
    } else {
        st = open_outputs(dir, &oa, &op, e);
    }
    if (st == INS_OK) {
        printf("%s: %.0f s at %.6g Hz per axis, seed %llu; specified -> fitted +- 1 SE\n", sc->name,
               a->duration_s, a->rate_hz, (unsigned long long)sc->seed);
        for (int s = 0; s < 2 && st == INS_OK; s++) {
            for (int ax = 0; ax < 3 && st == INS_OK; ax++) {
                axis_levels lv;
                if (!scene_levels(sc, s, ax, &lv)) {
                    continue;
                }
                st = scene_record(gen, sc, s, ax, x, n);
                if (st == INS_OK && keep != NULL) {
                    memcpy(keep + (size_t)(3 * s + ax) * n, x, n * sizeof *x);
                }
                if (st == INS_OK) {
                    const size_t one_seg[2] = {0, n};
                    const axis_input in = {x,           n, a->rate_hz, 1, one_seg, a->overlapping,
                                           a->tau_min_s};
                    st = emit_axis(&oa, &op, s, ax, &in, &lv, r, e);
                }
            }
        }
        if (st == INS_OK && keep != NULL) {
            st = save_log(a->save_log, sc, keep, n, a->rate_hz, e);
        }
        st = finish_outputs(&oa, &op, st, e);
    }
    free(keep);
    free(r);
    free(x);
    ins_noise_gen_free(gen);
    return st;
}

/*
 * The fitted values of sensor s in key units into v[3][3] (kind, axis);
 * 0 when a value is not finite, negative, above the kind's max_si or
 * non-zero below 1e-9 of the key's unit (a log of absurd values must not
 * write an absurd scene).
 */
static int scene_values(const ins_allan_fit_result fits[2][3], int s, double v[3][3], char *bad_key,
                        size_t key_cap, double *bad_v)
{
    for (int t = 0; t < 3; t++) {
        const ins_kind_sensor *ks = &ins_noise_kinds[fitted_kinds[t]].sensor[s];
        const double unit_si = ins_kind_sensor_unit(ks, 0)->si_per_unit;
        for (int ax = 0; ax < 3; ax++) {
            const ins_allan_fit_result *f = &fits[s][ax];
            double si = t == 0 ? f->q : t == 1 ? f->bis : f->k;
            if (!(si >= 0.0 && si <= ks->max_si) || (si > 0.0 && si < 1e-9 * unit_si)) {
                ins_kind_sensor_key(ks, 0, bad_key, key_cap);
                *bad_v = si;
                return 0;
            }
            v[t][ax] = si / unit_si;
        }
    }
    return 1;
}

/* A YAML single-quoted scalar of text ('' for '). */
static void yaml_quoted(ins_outfile *o, const char *text)
{
    ins_outfile_printf(o, "'");
    for (const char *p = text; *p != '\0'; ++p) {
        ins_outfile_printf(o, *p == '\'' ? "''" : "%c", *p);
    }
    ins_outfile_printf(o, "'");
}

/* The fitted keys of sensor s (values v in key units) at indent, absent terms 0 with their
 * upper bound in a comment. */
static void write_sensor_keys(ins_outfile *o, const char *indent, int s, const double v[3][3],
                              const ins_allan_fit_result fits[3])
{
    ins_outfile_printf(o, "%s%s:\n", indent, ins_sensor_name((ins_sensor)s));
    for (int t = 0; t < 3; t++) {
        const ins_kind_sensor *u = &ins_noise_kinds[fitted_kinds[t]].sensor[s];
        const double unit_si = ins_kind_sensor_unit(u, 0)->si_per_unit;
        char key[64];
        ins_outfile_printf(o, "%s  %s: [%.6g, %.6g, %.6g]", indent,
                           ins_kind_sensor_key(u, 0, key, sizeof key), v[t][0], v[t][1], v[t][2]);
        const char *sep = "  # absent (written as 0), upper bound (2 SE):";
        for (int ax = 0; ax < 3; ax++) {
            if ((fits[ax].terms & (1u << t)) == 0 && fits[ax].bound[t] > 0.0) {
                ins_outfile_printf(o, "%s %c < %.4g", sep, "xyz"[ax], fits[ax].bound[t] / unit_si);
                sep = ",";
            }
        }
        ins_outfile_printf(o, "\n");
    }
}

/*
 * The fits (key units, one value per axis; complete sensors only) as an IMU
 * file a scene includes (imu: FILE; top-level gyro:, accel:), or with
 * traj_abs a whole scene: name, trajectory and the imu: mapping inline.
 */
static ins_status write_scene_file(const char *path, const char *log_path, const char *traj_abs,
                                   const ins_allan_fit_result fits[2][3], const int have[2],
                                   ins_err *e)
{
    double v[2][3][3];
    for (int s = 0; s < 2; s++) {
        char bad_key[64] = "";
        double bad_v = 0.0;
        if (have[s] && !scene_values(fits, s, v[s], bad_key, sizeof bad_key, &bad_v)) {
            ins_err_set(e,
                        "%s: fitted %s %s = %g (SI) is not a valid scene value (expected 0 or "
                        "1e-9 to the key's bound in its unit); no scene written",
                        log_path, ins_sensor_name((ins_sensor)s), bad_key, bad_v);
            return INS_ERR_INPUT;
        }
    }
    char dir[4096];
    const char *base;
    mc_cli_split_path(path, dir, sizeof dir, &base); /* no name: ins_outfile_open says so */
    ins_outfile o;
    ins_status st = ins_outfile_open(&o, dir, base, e);
    if (st != INS_OK) {
        return st;
    }
    ins_outfile_printf(&o, "# %s fitted by strapsim allan --log %s\n",
                       traj_abs != NULL ? "scene" : "IMU", log_path);
    ins_outfile_printf(&o, "# (Allan fit of Q, sigma_BIS, K; one value per body axis x, y, z)\n");
    const char *indent = "";
    if (traj_abs != NULL) {
        const char *slash = strrchr(log_path, '/');
        char name[300];
        snprintf(name, sizeof name, "allan fit of %.256s", slash != NULL ? slash + 1 : log_path);
        ins_outfile_printf(&o, "name: ");
        yaml_quoted(&o, name);
        ins_outfile_printf(&o, "\ntrajectory: ");
        yaml_quoted(&o, traj_abs);
        ins_outfile_printf(&o, "\nimu:\n");
        indent = "  ";
    } else {
        ins_outfile_printf(&o,
                           "# include it in a scene: imu: %s (relative to the scene's "
                           "directory, or absolute)\n",
                           base);
    }
    for (int s = 0; s < 2; s++) {
        if (have[s]) {
            write_sensor_keys(&o, indent, s, v[s], fits[s]);
        }
    }
    return mc_cli_outfile_finish(&o, e);
}

/* --trajectory TRAJ as an absolute path into out (it must exist); INS_OK or bad input. */
static ins_status trajectory_abs(const char *traj, char out[PATH_MAX], ins_err *e)
{
    if (traj != NULL && realpath(traj, out) == NULL) {
        ins_err_set(e, "--trajectory %s: %s (expected an existing trajectory CSV)", traj,
                    strerror(errno));
        return INS_ERR_INPUT;
    }
    return INS_OK;
}

/* The log's gaps and segments on stdout. */
static void print_gaps(const char *path, const mc_log *log)
{
    for (size_t g = 0; g + 1 < log->n_seg; g++) {
        printf("%s:%lu: time gap of %.6g s (%.1f samples): the log is split there\n", path,
               log->gap_line[g], log->gap_s[g], log->gap_s[g] * log->fs_hz - 1.0);
    }
    if (log->n_seg > 1) {
        printf("%s: %zu segments; their Allan estimates pooled by cluster counts\n", path,
               log->n_seg);
    }
}

/*
 * The record of a log axis into x: a copy, with its least-squares fit on the
 * temperature removed when the log has one (the coefficient printed).
 */
static void log_record(const mc_log *log, int s, int ax, double *x)
{
    const double *src = s == 0 ? log->gyro[ax] : log->accel[ax];
    memcpy(x, src, log->n * sizeof *x);
    if (log->temp_k == NULL) {
        return;
    }
    double slope = 0.0;
    ins_detrend(x, log->n, log->temp_k, &slope);
    char key[64];
    const ins_kind_sensor *u = &ins_noise_kinds[INS_KIND_BIS].sensor[s];
    const double f = ins_kind_sensor_unit(u, 0)->si_per_unit;
    ins_kind_sensor_key(u, 0, key, sizeof key);
    printf("  temperature fit of %s %c: %.4g %s/K removed (the unit of %s)\n",
           ins_sensor_name((ins_sensor)s), "xyz"[ax], slope / f, ins_kind_sensor_unit(u, 0)->text,
           key);
}

static ins_status run_log(const allan_args *a, const mc_log *log, const char *dir, ins_err *e)
{
    size_t longest = 0;
    for (size_t s = 0; s < log->n_seg; s++) {
        size_t len = log->seg_start[s + 1] - log->seg_start[s];
        longest = len > longest ? len : longest;
    }
    if (longest < 4 * ALLAN_MIN_CLUSTERS) { /* before anything is created */
        ins_err_set(e, "%s: %zu samples%s are too few for an Allan curve (expected at least %d)",
                    a->log_path, longest, log->n_seg > 1 ? " in the longest segment" : "",
                    4 * ALLAN_MIN_CLUSTERS);
        return INS_ERR_INPUT;
    }
    axis_result *r = malloc(sizeof *r);
    double *x = malloc(log->n * sizeof *x);
    ins_outfile oa, op;
    ins_status st = r == NULL || x == NULL ? INS_ERR_NOMEM : open_outputs(dir, &oa, &op, e);
    if (r == NULL || x == NULL) {
        ins_err_set(e, "out of memory");
        free(r);
        free(x);
        return st;
    }
    ins_allan_fit_result fits[2][3];
    memset(fits, 0, sizeof fits);
    int have[2] = {1, 1};
    if (st == INS_OK) {
        printf("%s: %zu samples at %.6g Hz (%.1f s); fitted +- 1 SE (no specification)\n",
               a->log_path, log->n, log->fs_hz, (double)(log->n - 1) / log->fs_hz);
        print_gaps(a->log_path, log);
        const axis_levels none = {0};
        for (int s = 0; s < 2 && st == INS_OK; s++) {
            for (int ax = 0; ax < 3 && st == INS_OK; ax++) {
                if ((s == 0 ? log->gyro[ax] : log->accel[ax]) == NULL) {
                    have[s] = 0;
                    continue;
                }
                log_record(log, s, ax, x);
                const axis_input in = {x,           log->n,         log->fs_hz,
                                       log->n_seg,  log->seg_start, a->overlapping,
                                       a->tau_min_s};
                st = emit_axis(&oa, &op, s, ax, &in, &none, r, e);
                fits[s][ax] = r->fit;
            }
        }
        st = finish_outputs(&oa, &op, st, e);
    }
    if (st == INS_OK && a->write_scene != NULL) {
        st = write_scene_file(a->write_scene, a->log_path,
                              a->trajectory != NULL ? a->traj_abs : NULL, fits, have, e);
        if (st == INS_OK) {
            printf("%s in %s\n", a->trajectory ? "scene" : "IMU file (imu: FILE)", a->write_scene);
        }
    }
    free(x);
    free(r);
    return st;
}

int mc_cmd_allan(int argc, char **argv)
{
    allan_args a = {
        .duration_s = ALLAN_DEFAULT_DURATION_S, .rate_hz = ALLAN_DEFAULT_RATE_HZ, .overlapping = 1};
    mc_cli_common co = {0};
    int rc = parse_allan_args(argc, argv, &co, &a);
    if (rc != 0) {
        return rc < 0 ? MC_EXIT_OK : rc;
    }
    ins_err e;
    ins_status st;
    const char *input = a.log_path != NULL ? a.log_path : mc_cli_scene_path(&co);
    const char *dir = mc_cli_out_dir(&co, input);
    mc_outdir od; /* checked and locked; what it created is removed on failure (mc_outdir.h) */
    mc_outdir_none(&od, dir);
    if (a.log_path != NULL) {
        mc_log log;
        const mc_log_opts lo = {.rate_hz = a.rate_given ? a.rate_hz : 0.0};
        st = mc_log_read_opts(a.log_path, &lo, &log, &e);
        if (st != INS_OK) {
            return mc_cli_fail(st == INS_ERR_NOMEM ? st : INS_ERR_INPUT, &e);
        }
        const char *inputs[] = {a.log_path};
        st = mc_outdir_no_input_inside(&od, inputs, 1, &e); /* inputs are never outputs */
        if (st == INS_OK && a.write_scene != NULL) {
            st = mc_outdir_not_input(a.write_scene, inputs, 1, &e);
        }
        if (st == INS_OK) {
            st = trajectory_abs(a.trajectory, a.traj_abs, &e);
        }
        if (st == INS_OK) {
            st = mc_outdir_open(&od, dir, 0u, &e);
        }
        if (st == INS_OK) {
            st = run_log(&a, &log, dir, &e);
        }
        mc_log_free(&log);
    } else {
        mc_scene scene;
        st = mc_scene_read_set(input, &co.sets, &scene, &e);
        if (st != INS_OK) {
            return mc_cli_fail(st == INS_ERR_NOMEM ? st : INS_ERR_INPUT, &e);
        }
        const char *inputs[] = {scene.path};
        st = mc_outdir_no_input_inside(&od, inputs, 1, &e); /* inputs are never outputs */
        if (st == INS_OK) {
            st = mc_outdir_open(&od, dir, 0u, &e);
        }
        if (st == INS_OK) {
            st = run_scene(&a, &scene, dir, &e);
        }
    }
    if (st != INS_OK) {
        mc_outdir_close(&od, 0);
        return mc_cli_fail(st, &e);
    }
    printf("outputs in %s/\n", dir);
    rc = co.plot ? mc_cli_plot(dir) : MC_EXIT_OK;
    mc_outdir_close(&od, 1);
    return rc;
}
