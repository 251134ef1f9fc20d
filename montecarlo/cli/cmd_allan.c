/*
 * cmd_allan.c - `strapsim allan`: Allan deviation and PSD of a scene's
 * sensor noise, or of a recorded IMU log, with the fit of Q, σ_BIS and K.
 *
 *   strapsim allan [SCENE] [-o DIR] [--duration-s T] [--rate-hz F] [--save-log FILE.csv]
 *   strapsim allan --log FILE.csv [-o DIR] [--write-scene FILE.yaml]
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
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ins_allan.h"
#include "ins_noise.h"
#include "ins_noise_kinds.h"
#include "ins_units.h"
#include "mc_cli.h"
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
enum { ALLAN_OPT_RATE = 0x200, ALLAN_OPT_NON_OVERLAPPING };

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
    "  -l, --log FILE.csv      analyse a recorded log (format: strapsim imu --help)\n"
    "  -S, --save-log FILE.csv with SCENE: also save the simulated at-rest records of all six\n"
    "                          axes as a log (10 significant digits; axes without noise are 0),\n"
    "                          for a round trip through --log FILE.csv --write-scene\n"
    "  -w, --write-scene FILE  with --log: write an imu: section with the fitted values\n"
    "      --non-overlapping   the non-overlapping estimator (for week-long logs)\n"
    "      --plot              then draw the Allan deviation and PSD figure into DIR\n"
    "      --set KEY=VALUE     override a scene key, as if the file held it (repeatable;\n"
    "                          e.g. --set imu.gyro.bis_dph=5; see scenarios/README.md)\n"
    "  -h, --help              this text\n"
    "\n"
    "outputs:\n"
    "  allan.csv  sensor, axis, tau_s, adev, its interval, edf, noise type, the theory\n"
    "             lines (white, bis, rrw, quantization, total eq 2.15) and the fitted total\n"
    "  psd.csv    sensor, axis, f_hz, two-sided PSD (unit^2/Hz; one-sided = 2x) and theory\n"
    "\n"
    "exit status: 0 ok, 2 bad input or usage, 1 other failure\n";

/* The options of `allan` beyond the shared ones (SCENE, -o DIR, --plot). */
typedef struct allan_args {
    const char *log_path;
    const char *write_scene;
    const char *save_log; /* scene mode: the records as a log, or NULL */
    double duration_s;
    double rate_hz;
    int overlapping;
} allan_args;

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
    {"save-log", required_argument, NULL, 'S'},
    {"non-overlapping", no_argument, NULL, ALLAN_OPT_NON_OVERLAPPING},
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
    return 0;
}

/* ---- one axis: curve, fit, rows ---- */

/* What an axis's analysis produced. */
typedef struct axis_result {
    ins_allan_point pts[ALLAN_MAX_POINTS];
    size_t n_pts;
    ins_allan_fit_result fit;
    int fit_ok;
} axis_result;

static ins_status analyse_axis(const double *x, size_t n, double fs, int overlapping,
                               axis_result *r, ins_err *err)
{
    size_t m[ALLAN_MAX_POINTS];
    r->n_pts = ins_allan_octaves(n, ALLAN_MIN_CLUSTERS, m, ALLAN_MAX_POINTS);
    if (r->n_pts < 3) {
        ins_err_set(err, "%zu samples are too few for an Allan curve (expected at least %d)", n,
                    4 * ALLAN_MIN_CLUSTERS);
        return INS_ERR_INPUT;
    }
    ins_status st =
        ins_allan_curve(x, n, fs, m, r->n_pts, overlapping, ALLAN_CI_LEVEL, r->pts, err);
    if (st != INS_OK) {
        return st;
    }
    ins_err fe;
    r->fit_ok = ins_allan_fit(r->pts, r->n_pts, &r->fit, &fe) == INS_OK;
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
    axis_levels fit;
    fit_levels(&r->fit, &fit);
    const int nt = ins_noise_kinds_n_theory();
    for (size_t i = 0; i < r->n_pts; i++) {
        const ins_allan_point *p = &r->pts[i];
        double th[INS_N_KINDS + 1], tf[INS_N_KINDS + 1];
        ins_noise_kinds_adev(spec->v, p->tau_s, th);
        ins_noise_kinds_adev(fit.v, p->tau_s, tf);
        ins_outfile_printf(o, "%s,%c,%s,%.9g,%.9g,%.9g,%.9g,%.4g,%s",
                           ins_sensor_name((ins_sensor)sensor), "xyz"[axis], si_unit_of[sensor],
                           p -> tau_s, p -> adev, p -> ci_lo, p -> ci_hi, p -> edf,
                           noise_name(p->noise));
        for (int j = 0; j <= nt; j++) {
            ins_outfile_printf(o, ",%.9g", th[j]);
        }
        ins_outfile_printf(o, ",%.9g\n", r->fit_ok ? tf[nt] : NAN);
    }
}

static ins_status write_psd_rows(ins_outfile *o, int sensor, int axis, const double *x, size_t n,
                                 double fs, const axis_levels *spec, ins_err *err)
{
    size_t seg = 8;
    while (seg * 2 <= ALLAN_PSD_SEG_MAX && seg * 2 <= n / 8) {
        seg *= 2;
    }
    size_t n_bins = seg / 2 + 1;
    double *psd = malloc(n_bins * sizeof *psd);
    if (psd == NULL) {
        ins_err_set(err, "out of memory for the PSD");
        return INS_ERR_NOMEM;
    }
    const int nt = ins_noise_kinds_n_theory();
    ins_status st = ins_psd_welch(x, n, fs, seg, NULL, psd, err);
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

static void print_axis(int sensor, int axis, const axis_levels *spec, const axis_result *r)
{
    axis_levels fit;
    fit_levels(&r->fit, &fit);
    const double se[3] = {r->fit.q_se, r->fit.bis_se, r->fit.k_se};
    printf("  %-5s %c", ins_sensor_name((ins_sensor)sensor), "xyz"[axis]);
    for (int i = 0; i < 3; i++) {
        const ins_kind_sensor *u = &ins_noise_kinds[fitted_kinds[i]].sensor[sensor];
        const ins_kind k = fitted_kinds[i];
        const double f = ins_kind_sensor_unit(u, 0)->si_per_unit;
        char key[64];
        printf(i < 2 ? "  %s %9.4g -> %9.4g +- %-9.2g" : "  %s %9.4g -> %9.4g +- %.2g\n",
               ins_kind_sensor_key(u, 0, key, sizeof key), spec->v[k] / f, fit.v[k] / f, se[i] / f);
    }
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
        ins_outfile_printf(oa, ",fit_total\n");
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
static ins_status emit_axis(ins_outfile *oa, ins_outfile *op, int sensor, int axis, const double *x,
                            size_t n, double fs, int overlapping, const axis_levels *spec,
                            axis_result *r, ins_err *e)
{
    ins_status st = analyse_axis(x, n, fs, overlapping, r, e);
    if (st == INS_OK) {
        write_allan_rows(oa, sensor, axis, r, spec);
        st = write_psd_rows(op, sensor, axis, x, n, fs, spec, e);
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
                    st = emit_axis(&oa, &op, s, ax, x, n, a->rate_hz, a->overlapping, &lv, r, e);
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

/* The imu: section of a scene from the six fits (key units, one value per axis). */
static ins_status write_scene_file(const char *path, const char *log_path,
                                   const ins_allan_fit_result fits[2][3], ins_err *e)
{
    char dir[4096];
    const char *base;
    mc_cli_split_path(path, dir, sizeof dir, &base); /* no name: ins_outfile_open says so */
    ins_outfile o;
    ins_status st = ins_outfile_open(&o, dir, base, e);
    if (st != INS_OK) {
        return st;
    }
    ins_outfile_printf(&o, "# imu: section fitted by strapsim allan --log %s\n", log_path);
    ins_outfile_printf(&o, "# (Allan fit of Q, sigma_BIS, K; one value per body axis x, y, z)\n");
    ins_outfile_printf(&o, "imu:\n");
    for (int s = 0; s < 2; s++) {
        ins_outfile_printf(&o, "  %s:\n", ins_sensor_name((ins_sensor)s));
        for (int t = 0; t < 3; t++) {
            const ins_kind_sensor *u = &ins_noise_kinds[fitted_kinds[t]].sensor[s];
            const double unit_si = ins_kind_sensor_unit(u, 0)->si_per_unit;
            double v[3];
            for (int ax = 0; ax < 3; ax++) {
                const ins_allan_fit_result *f = &fits[s][ax];
                v[ax] = (t == 0 ? f->q : t == 1 ? f->bis : f->k) / unit_si;
            }
            char key[64];
            ins_outfile_printf(&o, "    %s: [%.6g, %.6g, %.6g]\n",
                               ins_kind_sensor_key(u, 0, key, sizeof key), v[0], v[1], v[2]);
        }
    }
    return mc_cli_outfile_finish(&o, e);
}

static ins_status run_log(const allan_args *a, const mc_log *log, const char *dir, ins_err *e)
{
    axis_result *r = malloc(sizeof *r);
    ins_outfile oa, op;
    ins_status st = r == NULL ? INS_ERR_NOMEM : open_outputs(dir, &oa, &op, e);
    if (r == NULL) {
        ins_err_set(e, "out of memory");
        return st;
    }
    ins_allan_fit_result fits[2][3];
    memset(fits, 0, sizeof fits);
    if (st == INS_OK) {
        printf("%s: %zu samples at %.6g Hz (%.1f s); fitted +- 1 SE (no specification)\n",
               a->log_path, log->n, log->fs_hz, (double)(log->n - 1) / log->fs_hz);
        const axis_levels none = {0};
        for (int s = 0; s < 2 && st == INS_OK; s++) {
            for (int ax = 0; ax < 3 && st == INS_OK; ax++) {
                const double *x = s == 0 ? log->gyro[ax] : log->accel[ax];
                st = emit_axis(&oa, &op, s, ax, x, log->n, log->fs_hz, a->overlapping, &none, r, e);
                fits[s][ax] = r->fit;
            }
        }
        st = finish_outputs(&oa, &op, st, e);
    }
    if (st == INS_OK && a->write_scene != NULL) {
        st = write_scene_file(a->write_scene, a->log_path, fits, e);
        if (st == INS_OK) {
            printf("imu: section in %s\n", a->write_scene);
        }
    }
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
    if (a.log_path != NULL) {
        mc_log log;
        st = mc_log_read(a.log_path, &log, &e);
        if (st != INS_OK) {
            return mc_cli_fail(st == INS_ERR_NOMEM ? st : INS_ERR_INPUT, &e);
        }
        st = run_log(&a, &log, dir, &e);
        mc_log_free(&log);
    } else {
        mc_scene scene;
        st = mc_scene_read_set(input, &co.sets, &scene, &e);
        if (st != INS_OK) {
            return mc_cli_fail(st == INS_ERR_NOMEM ? st : INS_ERR_INPUT, &e);
        }
        st = run_scene(&a, &scene, dir, &e);
    }
    if (st != INS_OK) {
        return mc_cli_fail(st, &e);
    }
    printf("outputs in %s/\n", dir);
    return co.plot ? mc_cli_plot(dir) : MC_EXIT_OK;
}
