/* mc_report.c - output files and the stdout table (see mc_report.h). */
#include "mc_report.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ins_closed_form.h"
#include "ins_initial.h"
#include "ins_noise_kinds.h"
#include "ins_outfile.h"
#include "ins_versions.h"
#include "mc_closed_form.h"
#include "mc_mode.h"
#include "mc_export.h"
#include "mc_fmt.h"
#include "mc_json.h"

#include <yaml.h>

/* Confidence level of the reported σ intervals. */
#define MC_CI_LEVEL 0.95

/* The run's closed-form σ per channel at sample k (mc_closed_form_mode). */
static void run_closed_form(const mc_report_in *in, size_t k, double sigma_m[MC_N_CHAN])
{
    mc_closed_form_mode(in->scene, in->tr, k, sigma_m);
}

/* ---- file contents ---- */

static void write_error_vs_time(ins_outfile *o, const void *ctx)
{
    const mc_report_in *in = ctx;
    const mc_acc *acc = in->res->acc;
    ins_outfile_printf(o, "t_s");
    for (int c = 0; c < MC_N_CHAN; ++c) {
        const char *nm = mc_chan_names[c];
        ins_outfile_printf(o, ",%s_mean_m,%s_sigma_m,%s_3sigma_m,%s_cf_sigma_m", nm, nm, nm, nm);
    }
    for (int c = 0; in->lin_sigma_m != NULL && c < MC_N_CHAN; ++c) {
        ins_outfile_printf(o, ",%s_lin_sigma_m", mc_chan_names[c]);
    }
    ins_outfile_printf(o, "\n");
    for (size_t k = 0; k < in->tr->n; ++k) {
        double cf[MC_N_CHAN];
        run_closed_form(in, k, cf);
        ins_outfile_printf(o, "%.10g", in->tr->t_s[k] - in->tr->t_s[0]);
        for (int c = 0; c < MC_N_CHAN; ++c) {
            const double s = mc_acc_sigma(acc, k, (size_t)c);
            ins_outfile_printf(o, ",%.10g,%.10g,%.10g", mc_acc_mean(acc, k, (size_t)c), s, 3.0 * s);
            if (isfinite(cf[c])) {
                ins_outfile_printf(o, ",%.10g", cf[c]);
            } else {
                ins_outfile_printf(o, ","); /* no closed form (an aided mode) */
            }
        }
        for (int c = 0; in->lin_sigma_m != NULL && c < MC_N_CHAN; ++c) {
            const double v = in->lin_sigma_m[k * MC_N_CHAN + (size_t)c];
            if (isfinite(v)) {
                ins_outfile_printf(o, ",%.10g", v);
            } else {
                ins_outfile_printf(o, ",");
            }
        }
        ins_outfile_printf(o, "\n");
    }
}

/* Final-time statistics of one channel. */
typedef struct final_stats {
    double t_s, mean, sigma, lo, hi, cf;
    double lin; /* exact linear 1σ (m), NaN when the run has none */
} final_stats;

static final_stats stats_at(const mc_report_in *in, size_t k, int chan);

static final_stats final_of(const mc_report_in *in, int chan)
{
    return stats_at(in, in->tr->n - 1, chan);
}

/* The statistics of one channel at sample k. */
static final_stats stats_at(const mc_report_in *in, size_t k, int chan)
{
    final_stats f;
    double cf[MC_N_CHAN];
    run_closed_form(in, k, cf);
    f.t_s = in->tr->t_s[k] - in->tr->t_s[0];
    f.mean = mc_acc_mean(in->res->acc, k, (size_t)chan);
    f.sigma = mc_acc_sigma(in->res->acc, k, (size_t)chan);
    mc_sigma_ci(f.sigma, in->res->iterations, MC_CI_LEVEL, &f.lo, &f.hi);
    f.cf = cf[chan];
    f.lin = in->lin_sigma_m != NULL ? in->lin_sigma_m[k * MC_N_CHAN + (size_t)chan] : NAN;
    return f;
}

/* ---- control variate and percentiles (doc/statistics.md) ---- */

/* The percentile levels of summary.csv and the table (CEP = radial 50 %, R95 = radial 95 %). */
static const double pct_levels[] = {0.50, 0.95, 0.99, 0.9973};
static const char *const pct_names[] = {"p50", "p95", "p99", "p99.73"};
#define N_PCT_LEVELS 4

/* The percentile channel of an error channel (|along|, |cross|, |down|), or -1. */
static int pct_chan_of(int chan)
{
    return chan == MC_CHAN_ALONG   ? MC_PCT_ALONG
           : chan == MC_CHAN_CROSS ? MC_PCT_CROSS
           : chan == MC_CHAN_DOWN  ? MC_PCT_DOWN
                                   : -1;
}

/* The control-variate estimate at sample k, channel chan; 0 when the run has none. */
static int cv_at(const mc_report_in *in, size_t k, int chan, mc_cv_est *e)
{
    const mc_run_stats *st = &in->res->stats;
    if (!st->cv || st->cv_lin_var_m2 == NULL) {
        return 0;
    }
    const size_t i = k * MC_N_CHAN + (size_t)chan, c = (size_t)chan;
    const double nominal = in->res->cv_nominal_m != NULL ? in->res->cv_nominal_m[i] : 0.0;
    mc_cv_estimate(in->res->acc, k, MC_CV_D + c, MC_CV_R + c, MC_CV_DR + c, st->cv_lin_var_m2[i],
                   nominal + (st->cv_lin_mean_m != NULL ? st->cv_lin_mean_m[i] : 0.0), MC_CI_LEVEL,
                   e);
    return 1;
}

/* Ascending compare of doubles for qsort. */
static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/*
 * The percentiles (q, lo, hi per level) of percentile channel pc at report
 * time r: the iterations' values sorted (mc_quantile_ci); 0 when the run
 * has no percentiles or memory is short.
 */
static int pct_at(const mc_report_in *in, size_t r, int pc, double q[N_PCT_LEVELS][3])
{
    const mc_result *res = in->res;
    const size_t n_rep = mc_run_n_report(&res->stats);
    if (res->pct == NULL || pc < 0 || res->iterations < 1 || r >= n_rep) {
        return 0;
    }
    const size_t n = (size_t)res->iterations;
    double *x = malloc(n * sizeof *x);
    if (x == NULL) {
        return 0;
    }
    for (size_t k = 0; k < n; ++k) {
        x[k] = res->pct[(k * n_rep + r) * MC_PCT_N_CHAN + (size_t)pc];
    }
    qsort(x, n, sizeof *x, cmp_double);
    for (int j = 0; j < N_PCT_LEVELS; ++j) {
        mc_quantile_ci(x, n, pct_levels[j], MC_CI_LEVEL, &q[j][0], &q[j][1], &q[j][2]);
    }
    free(x);
    return 1;
}

/* The worst point of a channel: max over the stop (its samples from mc_result.stop_first) of 3σ
 * and its time (s from the trajectory's start). */
static void worst_3sigma(const mc_report_in *in, int chan, double *v_m, double *t_s)
{
    *v_m = *t_s = NAN;
    for (size_t k = in->res->stop_first; chan >= 0 && k < in->tr->n; ++k) {
        const double v = 3.0 * mc_acc_sigma(in->res->acc, k, (size_t)chan);
        if (!(v <= *v_m)) { /* the first sample sets it; ties keep the earliest */
            *v_m = v;
            *t_s = in->tr->t_s[k] - in->tr->t_s[0];
        }
    }
}

/*
 * The worst point of each percentile level of percentile channel pc: max over the report
 * times (the samples the percentiles are kept at) and its time; 0 when the run has none.
 */
static int worst_pct(const mc_report_in *in, int pc, double v_m[N_PCT_LEVELS],
                     double t_s[N_PCT_LEVELS])
{
    const mc_run_stats *st = &in->res->stats;
    int any = 0;
    for (int j = 0; j < N_PCT_LEVELS; ++j) {
        v_m[j] = t_s[j] = NAN;
    }
    for (size_t r = 0; r < mc_run_n_report(st); ++r) {
        double q[N_PCT_LEVELS][3];
        if (!pct_at(in, r, pc, q)) {
            continue;
        }
        any = 1;
        const size_t k = mc_run_report_step(st, in->tr->n, r);
        for (int j = 0; j < N_PCT_LEVELS; ++j) {
            if (!(q[j][0] <= v_m[j])) {
                v_m[j] = q[j][0];
                t_s[j] = in->tr->t_s[k] - in->tr->t_s[0];
            }
        }
    }
    return any;
}

/*
 * The worst point over the stop of each percentile level of each percentile channel: the
 * largest percentile over the grid of the stop (mc_result.grid, MC_GRID_MAX_TIMES samples)
 * and the report times in the stop (from mc_result.stop_first), with its time (s from the
 * trajectory's start; ties keep the earliest). has = 0 (all NaN) when the run kept no grid:
 * no percentiles, or a resumed run.
 */
typedef struct stop_worst {
    int has;
    double v_m[MC_PCT_N_CHAN][N_PCT_LEVELS], t_s[MC_PCT_N_CHAN][N_PCT_LEVELS];
} stop_worst;

/* q[j][0] at time t_s into the running maxima v_m[j], t_s_best[j] (ties: the earlier). */
static void worst_merge(const double q[N_PCT_LEVELS][3], double t_s, double *v_m, double *t_best)
{
    for (int j = 0; j < N_PCT_LEVELS; ++j) {
        if (!(q[j][0] <= v_m[j]) || (q[j][0] == v_m[j] && t_s < t_best[j])) {
            v_m[j] = q[j][0];
            t_best[j] = t_s;
        }
    }
}

/* The percentiles (q, lo, hi per level) of channel pc at grid sample g, from n sorted in x. */
static void pct_grid_at(const mc_result *res, size_t m, size_t g, int pc, double *x,
                        double q[N_PCT_LEVELS][3])
{
    const size_t n = (size_t)res->iterations;
    for (size_t k = 0; k < n; ++k) {
        x[k] = res->grid[(k * m + g) * MC_PCT_N_CHAN + (size_t)pc];
    }
    qsort(x, n, sizeof *x, cmp_double);
    for (int j = 0; j < N_PCT_LEVELS; ++j) {
        mc_quantile_ci(x, n, pct_levels[j], MC_CI_LEVEL, &q[j][0], &q[j][1], &q[j][2]);
    }
}

static void stop_worst_of(const mc_report_in *in, stop_worst *w)
{
    const mc_result *res = in->res;
    for (int pc = 0; pc < MC_PCT_N_CHAN; ++pc) {
        for (int j = 0; j < N_PCT_LEVELS; ++j) {
            w->v_m[pc][j] = w->t_s[pc][j] = NAN;
        }
    }
    w->has = 0;
    double *x = res->grid != NULL && res->iterations >= 1
                    ? malloc((size_t)res->iterations * sizeof *x)
                    : NULL;
    if (x == NULL) {
        return;
    }
    const size_t n = in->tr->n, k0 = res->stop_first, m = mc_run_grid_n(n - k0);
    const double *t = in->tr->t_s;
    for (int pc = 0; pc < MC_PCT_N_CHAN; ++pc) {
        double q[N_PCT_LEVELS][3];
        for (size_t g = 0; g < m; ++g) {
            pct_grid_at(res, m, g, pc, x, q);
            worst_merge(q, t[k0 + mc_run_grid_step(n - k0, g)] - t[0], w->v_m[pc], w->t_s[pc]);
        }
        for (size_t r = 0; r < mc_run_n_report(&res->stats); ++r) {
            const size_t k = mc_run_report_step(&res->stats, n, r);
            if (k >= k0 && pct_at(in, r, pc, q)) {
                worst_merge(q, t[k] - t[0], w->v_m[pc], w->t_s[pc]);
            }
        }
    }
    free(x);
    w->has = 1;
}

/* The worst-point columns of a summary row: 3σ and its time, then each percentile's. */
static void summary_worst(ins_outfile *o, const mc_report_in *in, int chan, int pc)
{
    double v, t, pv[N_PCT_LEVELS], pt[N_PCT_LEVELS];
    worst_3sigma(in, chan, &v, &t);
    mc_fmt_csv_num(o, v);
    mc_fmt_csv_num(o, t);
    const int has = pc >= 0 && worst_pct(in, pc, pv, pt);
    for (int j = 0; j < N_PCT_LEVELS; ++j) {
        mc_fmt_csv_num(o, has ? pv[j] : NAN);
        mc_fmt_csv_num(o, has ? pt[j] : NAN);
    }
}

/* The columns of a summary row after summary.csv's departure ones: each percentile's worst
 * point over the stop and its time (empty where there is none). */
static void summary_stop_worst(ins_outfile *o, const stop_worst *w, int pc)
{
    for (int j = 0; j < N_PCT_LEVELS; ++j) {
        mc_fmt_csv_num(o, w->has && pc >= 0 ? w->v_m[pc][j] : NAN);
        mc_fmt_csv_num(o, w->has && pc >= 0 ? w->t_s[pc][j] : NAN);
    }
}

/* The new columns of a summary row: the control variate, then the percentiles. */
static void summary_tail(ins_outfile *o, const mc_report_in *in, const stop_worst *w, size_t r,
                         size_t k, int chan, int pc)
{
    mc_cv_est e;
    const int has_cv = chan >= 0 && cv_at(in, k, chan, &e);
    const double cv[5] = {has_cv ? e.mean : NAN, has_cv ? e.sigma : NAN, has_cv ? e.lo : NAN,
                          has_cv ? e.hi : NAN, has_cv ? e.resid_sigma : NAN};
    for (int j = 0; j < 5; ++j) {
        mc_fmt_csv_num(o, cv[j]);
    }
    double q[N_PCT_LEVELS][3];
    const int has_pct = pct_at(in, r, pc, q);
    for (int j = 0; j < N_PCT_LEVELS; ++j) {
        for (int m = 0; m < 3; ++m) {
            mc_fmt_csv_num(o, has_pct ? q[j][m] : NAN);
        }
    }
    summary_worst(o, in, chan, pc);
    mc_departure_csv_cells(o, in->departure, -1);
    summary_stop_worst(o, w, pc);
    ins_outfile_printf(o, "\n");
}

/* The exact linear σ and MC/exact columns of summary.csv (empty where there is none). */
static void csv_lin(ins_outfile *o, const final_stats *f)
{
    if (isfinite(f->lin)) {
        ins_outfile_printf(o, ",%.10g,", f->lin);
        if (f->lin > 0.0) {
            ins_outfile_printf(o, "%.6g", f->sigma / f->lin);
        }
    } else {
        ins_outfile_printf(o, ",,");
    }
}

/* The row of channel c at report time r (sample k). */
static void summary_chan_row(ins_outfile *o, const mc_report_in *in, const stop_worst *w, size_t r,
                             size_t k, int c)
{
    const final_stats f = stats_at(in, k, c);
    ins_outfile_printf(o, "%s,%.10g,%ld,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g",
                       mc_chan_names[c], f.t_s, in->res->iterations, f.mean, f.sigma, f.lo, f.hi,
                       3 * f.sigma, 3 * f.lo, 3 * f.hi);
    mc_fmt_csv_num(o, f.cf);
    ins_outfile_printf(o, ",");
    if (f.cf > 0.0) {
        ins_outfile_printf(o, "%.6g", f.sigma / f.cf);
    }
    csv_lin(o, &f);
    summary_tail(o, in, w, r, k, c, pct_chan_of(c));
}

/* The rows of report time r (sample k) after the final time's: every channel, then radial. */
static void summary_rows_at(ins_outfile *o, const mc_report_in *in, const stop_worst *w, size_t r,
                            size_t k)
{
    for (int c = 0; c < MC_N_CHAN && k != in->tr->n - 1; ++c) {
        summary_chan_row(o, in, w, r, k, c);
    }
    ins_outfile_printf(o, "radial,%.10g,%ld,,,,,,,,,,,", in->tr->t_s[k] - in->tr->t_s[0],
                       in->res->iterations);
    summary_tail(o, in, w, r, k, -1, MC_PCT_RADIAL);
}

/* The report time of the last sample, or mc_run_n_report (none). */
static size_t last_report(const mc_report_in *in)
{
    const mc_run_stats *st = &in->res->stats;
    const size_t n_rep = mc_run_n_report(st), last = in->tr->n - 1;
    size_t r_last = n_rep;
    for (size_t r = 0; r < n_rep; ++r) {
        r_last = mc_run_report_step(st, in->tr->n, r) == last ? r : r_last;
    }
    return r_last;
}

/* The rows of the departure probabilities (left, right, overrun: those asked), over the stop:
 * t_s its duration, every column empty but the departure ones. */
static void summary_departure(ins_outfile *o, const mc_report_in *in)
{
    for (int i = 0; i < MC_DEP_N; ++i) {
        if (!mc_departure_asked(in->departure, i)) {
            continue;
        }
        ins_outfile_printf(o, "%s,%.10g,%ld", mc_dep_names[i],
                           in->tr->t_s[in->tr->n - 1] - in->tr->t_s[0], in->res->iterations);
        for (int j = 0; j < 16 + 5 * N_PCT_LEVELS + 2; ++j) {
            ins_outfile_printf(o, ",");
        }
        mc_departure_csv_cells(o, in->departure, i);
        for (int j = 0; j < 2 * N_PCT_LEVELS; ++j) {
            ins_outfile_printf(o, ",");
        }
        ins_outfile_printf(o, "\n");
    }
}

static void write_summary(ins_outfile *o, const void *ctx)
{
    const mc_report_in *in = ctx;
    ins_outfile_printf(o, "axis,t_s,iterations,mean_m,sigma_m,sigma_ci95_lo_m,sigma_ci95_hi_m,"
                          "3sigma_m,3sigma_ci95_lo_m,3sigma_ci95_hi_m,cf_sigma_m,mc_over_cf,"
                          "lin_sigma_m,mc_over_lin,cv_mean_m,cv_sigma_m,cv_sigma_ci95_lo_m,"
                          "cv_sigma_ci95_hi_m,resid_sigma_m");
    for (int j = 0; j < N_PCT_LEVELS; ++j) {
        ins_outfile_printf(o, ",%s_m,%s_ci95_lo_m,%s_ci95_hi_m", pct_names[j], pct_names[j],
                           pct_names[j]);
    }
    ins_outfile_printf(o, ",worst_3sigma_m,worst_3sigma_t_s");
    for (int j = 0; j < N_PCT_LEVELS; ++j) {
        ins_outfile_printf(o, ",worst_%s_m,worst_%s_t_s", pct_names[j], pct_names[j]);
    }
    mc_departure_csv_header(o);
    for (int j = 0; j < N_PCT_LEVELS; ++j) {
        ins_outfile_printf(o, ",worst_stop_%s_m,worst_stop_%s_t_s", pct_names[j], pct_names[j]);
    }
    ins_outfile_printf(o, "\n");
    stop_worst w;
    stop_worst_of(in, &w);
    const mc_run_stats *st = &in->res->stats;
    const size_t n_rep = mc_run_n_report(st), last = in->tr->n - 1;
    const size_t r_last = last_report(in);
    for (int c = 0; c < MC_N_CHAN; ++c) {
        summary_chan_row(o, in, &w, r_last, last, c);
    }
    summary_rows_at(o, in, &w, r_last, last);
    for (size_t r = 0; r < n_rep; ++r) {
        if (r != r_last) {
            summary_rows_at(o, in, &w, r, mc_run_report_step(st, in->tr->n, r));
        }
    }
    summary_departure(o, in);
}

/* mc_json_escape's sink for an ins_outfile. */
static void put_outfile(void *ctx, const char *bytes, size_t n)
{
    ins_outfile_printf((ins_outfile *)ctx, "%.*s", (int)n, bytes);
}

/* s as a JSON string (mc_json_escape: valid JSON whatever the bytes of a file name). */
static void json_string(ins_outfile *o, const char *s)
{
    mc_json_escape(s, put_outfile, o);
}

static void json_key_string(ins_outfile *o, const char *key, const char *value, const char *tail)
{
    ins_outfile_printf(o, "  \"%s\": ", key);
    json_string(o, value);
    ins_outfile_printf(o, "%s\n", tail);
}

/* With a range set: "clipped_samples": {"gyro": [x, y, z], "accel": [x, y, z]} (mc_result). */
static void write_clipped_json(ins_outfile *o, const mc_report_in *in)
{
    int any = 0;
    for (int s = 0; s < INS_N_SENSORS; ++s) {
        for (int a = 0; a < 3; ++a) {
            any |= in->scene->imu.value[s][INS_KIND_RANGE][a] > 0.0;
        }
    }
    if (!any) {
        return;
    }
    const long(*n)[3] = in->res->clipped.n;
    ins_outfile_printf(o,
                       "  \"clipped_samples\": {\"gyro\": [%ld, %ld, %ld], \"accel\": [%ld, %ld, "
                       "%ld]},\n",
                       n[0][0], n[0][1], n[0][2], n[1][0], n[1][1], n[1][2]);
}

/* With --set: "set": ["KEY=VALUE", ...] in the order applied (mc_scene.sets). */
static void write_sets_json(ins_outfile *o, const mc_scene *sc)
{
    if (sc->sets[0] == '\0') {
        return;
    }
    ins_outfile_printf(o, "  \"set\": [");
    char line[MC_SCENE_SETS_BYTES];
    const char *p = sc->sets;
    for (const char *nl; (nl = strchr(p, '\n')) != NULL; p = nl + 1) {
        snprintf(line, sizeof line, "%.*s", (int)(nl - p), p);
        ins_outfile_printf(o, "%s", p == sc->sets ? "" : ", ");
        json_string(o, line);
    }
    ins_outfile_printf(o, "],\n");
}

/* "versions": strapsim and each library as it reports itself at run time. */
static void write_versions_json(ins_outfile *o, const char *version)
{
    ins_outfile_printf(o, "  \"versions\": {\"strapsim\": ");
    json_string(o, version);
    ins_outfile_printf(o, ", \"libyaml\": ");
    json_string(o, yaml_get_version_string());
    ins_outfile_printf(o, ", \"fftw\": ");
    json_string(o, ins_version_fftw());
    ins_outfile_printf(o, ", \"gsl\": ");
    json_string(o, ins_version_gsl());
    ins_outfile_printf(o, ", \"geographiclib\": ");
    json_string(o, ins_version_geographiclib());
    /* Random123 is header-only and its headers carry no version */
    ins_outfile_printf(o, ", \"random123\": null},\n");
}

/* The n values v (times scale) as a JSON list with %.10g. */
static void json_list(ins_outfile *o, const double *v, int n, double scale)
{
    for (int i = 0; i < n; ++i) {
        ins_outfile_printf(o, "%s%.10g", i == 0 ? "[" : ", ", v[i] * scale);
    }
    ins_outfile_printf(o, "]");
}

/*
 * The values of kind k of sensor s as its key lists them: [x, y, z], or, for
 * a PAIRS row, whose partner (the next row, without a key of its own) shares its key,
 * the six misalignments [xy, xz, yx, yz, zx, zy] (row k: b = a+1, partner: b = a+2).
 * Returns how many.
 */
static int key_values(const ins_imu_model *imu, ins_sensor s, int k, double *v)
{
    const double *a = imu->value[s][k];
    const ins_value_shape shape = ins_noise_kinds[k].shape;
    if (shape == INS_SHAPE_PAIRS || shape == INS_SHAPE_PAIRS_SIGNED) {
        const double *b = imu->value[s][k + 1];
        const double six[6] = {a[0], b[0], b[1], a[1], a[2], b[2]};
        memcpy(v, six, sizeof six);
        return 6;
    }
    memcpy(v, a, 3 * sizeof *v);
    return 3;
}

/* One sensor's terms: {"<key>": {"value": [..], "si": [..]}, ...} in the canonical units. */
static void write_sensor_json(ins_outfile *o, const ins_imu_model *imu, ins_sensor s)
{
    ins_outfile_printf(o, "{");
    int first = 1;
    for (int k = 0; k < INS_N_KINDS; ++k) {
        const ins_kind_sensor *ks = &ins_noise_kinds[k].sensor[s];
        double v[6];
        const int n = ks->quantity != NULL ? key_values(imu, s, k, v) : 0;
        int any = 0;
        for (int i = 0; i < n; ++i) {
            any |= v[i] != 0.0;
        }
        if (!any) {
            continue;
        }
        const ins_unit *u = &ins_unit_table[ks->units[0]];
        ins_outfile_printf(o, "%s\"%s_%s\": {\"value\": ", first ? "" : ", ", ks->quantity,
                           u->suffix);
        json_list(o, v, n, 1.0 / u->si_per_unit);
        ins_outfile_printf(o, ", \"si\": ");
        json_list(o, v, n, 1.0);
        ins_outfile_printf(o, "}");
        first = 0;
    }
    ins_outfile_printf(o, "}");
}

/*
 * "imu": the scene's sensor model as run (after --set): per sensor, each term
 * under its canonical scene key (ins_noise_kinds.h) with the values in that
 * key's unit and in SI; the redundancy and the temperature change.
 */
static void write_imu_json(ins_outfile *o, const ins_imu_model *imu)
{
    ins_outfile_printf(o, "  \"imu\": {\"redundancy\": %d, \"delta_temp_k\": %.10g,\n",
                       imu->redundancy, imu->delta_temp_k);
    ins_outfile_printf(o, "          \"gyro\": ");
    write_sensor_json(o, imu, INS_SENSOR_GYRO);
    ins_outfile_printf(o, ",\n          \"accel\": ");
    write_sensor_json(o, imu, INS_SENSOR_ACCEL);
    ins_outfile_printf(o, "},\n");
}

static void write_run_json(ins_outfile *o, const mc_report_in *in, const char *files)
{
    const mc_scene *sc = in->scene;
    ins_outfile_printf(o, "{\n");
    json_key_string(o, "strapsim_version", in->version, ",");
    write_versions_json(o, in->version);
    json_key_string(o, "scene_name", sc->name, ",");
    json_key_string(o, "scene_file", sc->path, ",");
    write_sets_json(o, sc);
    json_key_string(o, "trajectory_file", sc->trajectory_path, ",");
    json_key_string(o, "mechanism", mc_mechanism_of(sc)->description, ",");
    json_key_string(o, "navigation", mc_mode_of(sc->nav_mode)->name, ",");
    ins_outfile_printf(o, "  \"euler_handovers\": %ld,\n", in->res->handovers);
    write_clipped_json(o, in);
    ins_outfile_printf(o, "  \"seed\": %llu,\n", (unsigned long long)in->seed);
    ins_outfile_printf(o, "  \"iterations\": %ld,\n", in->res->iterations);
    if (in->res->threads > 0) { /* 0: nothing ran (every iteration from the checkpoint) */
        ins_outfile_printf(o, "  \"threads\": %d,\n", in->res->threads);
    }
    ins_outfile_printf(o, "  \"wall_time_s\": %.3f,\n", in->res->wall_s);
    ins_outfile_printf(o, "  \"samples\": %zu,\n", in->tr->n);
    ins_outfile_printf(o, "  \"sample_rate_hz\": %.10g,\n", 1.0 / in->tr->dt_s);
    ins_outfile_printf(o, "  \"duration_s\": %.10g,\n",
                       in->tr->t_s[in->tr->n - 1] - in->tr->t_s[0]);
    if (in->res->stop_first > 0 && in->res->stop_first < in->tr->n) { /* ekf_gnss: the outage */
        ins_outfile_printf(o, "  \"stop_from_s\": %.10g,\n",
                           in->tr->t_s[in->res->stop_first] - in->tr->t_s[0]);
    }
    ins_outfile_printf(o, "  \"gravity\": %s,\n", sc->gravity_on ? "true" : "false");
    ins_outfile_printf(o, "  \"gravity_mps2\": %.10g,\n",
                       sc->gravity_on ? in->tr->gravity_mps2 : 0.0);
    ins_outfile_printf(o, "  \"noise_record_s\": %.10g,\n", sc->record_s);
    ins_outfile_printf(o, "  \"pre_period_s\": %.10g,\n", sc->pre_period_s);
    write_imu_json(o, &sc->imu);
    if (in->extra_json != NULL) {
        ins_outfile_printf(o, "%s", in->extra_json);
    }
    ins_outfile_printf(o, "  \"files\": [%s]\n", files);
    ins_outfile_printf(o, "}\n");
}

static void write_samples(ins_outfile *o, const void *ctx)
{
    const mc_report_in *in = ctx;
    mc_samples_write_csv(o, in->samples, in->tr, in->res->acc);
}

/* The files of a report beside run.json (ctx: the mc_report_in). */
static const mc_fmt_file report_files[] = {
    {"error_vs_time.csv", MC_OUT_ERROR_VS_TIME, write_error_vs_time},
    {"summary.csv", MC_OUT_SUMMARY, write_summary},
    {"samples.csv", MC_OUT_SAMPLES, write_samples},
};
#define N_REPORT_FILES (sizeof report_files / sizeof report_files[0])

/* Appends to the list the files written beside the report: the export's, the caller's. */
static void list_other_files(const mc_report_in *in, char *files, size_t size)
{
    static const char *const export_files[] = {MC_EXPORT_TRACK1_CSV, MC_EXPORT_TRACK5_CSV,
                                               MC_EXPORT_GEOJSON, NULL};
    const char *const *lists[2] = {(in->scene->outputs & MC_OUT_EXPORT) ? export_files : NULL,
                                   in->other_files};
    for (int l = 0; l < 2; ++l) {
        for (const char *const *f = lists[l]; f != NULL && *f != NULL; ++f) {
            size_t len = strlen(files);
            snprintf(files + len, size - len, "%s\"%s\"", len ? ", " : "", *f);
        }
    }
}

ins_status mc_report_write(const char *dir, const mc_report_in *in, ins_err *err)
{
    if ((in->scene->outputs & MC_OUT_SAMPLES) && in->samples == NULL) {
        ins_err_set(err, "samples.csv asked for but no sample paths computed (mc_samples_compute)");
        return INS_ERR_INPUT;
    }
    ins_status st = ins_outfile_mkdir_p(dir, err);
    if (st != INS_OK) {
        return st;
    }
    ins_outfile outs[N_REPORT_FILES + 1];
    size_t n_open = 0;
    st = mc_fmt_write_set(dir, report_files, N_REPORT_FILES, in->scene->outputs, in, outs, &n_open,
                          err);
    if (st == INS_OK) {
        char files[512] = "";
        for (size_t i = 0; i < N_REPORT_FILES; ++i) {
            const size_t len = strlen(files);
            if (in->scene->outputs & report_files[i].bit) {
                snprintf(files + len, sizeof files - len, "%s\"%s\"", len ? ", " : "",
                         report_files[i].name);
            }
        }
        list_other_files(in, files, sizeof files);
        st = ins_outfile_open(&outs[n_open], dir, "run.json", err);
        if (st == INS_OK) {
            write_run_json(&outs[n_open], in, files);
            st = ins_outfile_close(&outs[n_open], err);
            ++n_open;
        }
    }
    return mc_fmt_commit_set(outs, n_open, st, err);
}

/* The plain and the control-variate 1σ with their 95 % half-widths at sample k. */
static void print_cv(FILE *out, const mc_report_in *in, size_t k)
{
    mc_cv_est e;
    if (!cv_at(in, k, 0, &e)) {
        return;
    }
    fprintf(out,
            "control variate at t = %.3f s (m): 1 sigma = exact linear + mean(e^2 - l^2) "
            "(doc/statistics.md):\n",
            in->tr->t_s[k] - in->tr->t_s[0]);
    fprintf(out, "  %-6s %10s %9s %10s %9s %10s %12s\n", "axis", "plain", "+-95%", "CV", "+-95%",
            "CV mean", "resid sigma");
    for (int c = 0; c < MC_N_CHAN; ++c) {
        const final_stats f = stats_at(in, k, c);
        (void)cv_at(in, k, c, &e);
        char pm_plain[32], pm_cv[32], sd[32], sd_cv[32], mean[32], resid[32];
        fprintf(out, "  %-6s %10s %9s %10s %9s %10s %12s\n", mc_chan_names[c],
                mc_fmt_cell(sd, sizeof sd, "%.4f", f.sigma),
                mc_fmt_cell(pm_plain, sizeof pm_plain, "%.3f%%",
                            f.sigma > 0 ? 50.0 * (f.hi - f.lo) / f.sigma : NAN),
                mc_fmt_cell(sd_cv, sizeof sd_cv, "%.4f", e.sigma),
                mc_fmt_cell(pm_cv, sizeof pm_cv, "%.3f%%",
                            e.sigma > 0 ? 100.0 * (e.hi - e.sigma) / e.sigma : NAN),
                mc_fmt_cell(mean, sizeof mean, "%.4f", e.mean),
                mc_fmt_cell(resid, sizeof resid, "%.4g", e.resid_sigma));
    }
}

/* The percentiles of |along|, |cross|, |down| and the radial error at report time r (sample k). */
static void print_pct(FILE *out, const mc_report_in *in, size_t r, size_t k)
{
    static const char *const names[MC_PCT_N_CHAN] = {"along", "cross", "down", "radial"};
    static const int chans[MC_PCT_N_CHAN] = {MC_CHAN_ALONG, MC_CHAN_CROSS, MC_CHAN_DOWN, -1};
    double q[N_PCT_LEVELS][3];
    if (!pct_at(in, r, 0, q)) {
        return;
    }
    fprintf(out,
            "percentiles of |error| at t = %.3f s (m) [95%% order-statistic CI]; "
            "CEP = radial 50 %%, R95 = radial 95 %%:\n",
            in->tr->t_s[k] - in->tr->t_s[0]);
    fprintf(out, "  %-6s %26s %26s %26s %26s %8s\n", "", "50 %", "95 %", "99 %", "99.73 %",
            "3 sigma");
    for (int pc = 0; pc < MC_PCT_N_CHAN; ++pc) {
        (void)pct_at(in, r, pc, q);
        fprintf(out, "  %-6s", names[pc]);
        for (int j = 0; j < N_PCT_LEVELS; ++j) {
            char cell[96], b[3][24];
            snprintf(cell, sizeof cell, "%s [%s, %s]", mc_fmt_cell(b[0], 24, "%.4f", q[j][0]),
                     mc_fmt_cell(b[1], 24, "%.4f", q[j][1]),
                     mc_fmt_cell(b[2], 24, "%.4f", q[j][2]));
            fprintf(out, " %26s", cell);
        }
        if (chans[pc] >= 0) {
            fprintf(out, " %8.4f\n", 3.0 * stats_at(in, k, chans[pc]).sigma);
        } else {
            fprintf(out, " %8s\n", "-");
        }
    }
}

/*
 * Where the stop begins when it is not the trajectory's start (mode ekf_gnss: at the outage,
 * mc_result.stop_first) into buf: " from the outage t = 120.000 s"; "" for a run whose
 * trajectory is the stop. Returns buf.
 */
static const char *stop_from(const mc_report_in *in, char *buf, size_t size)
{
    const size_t k0 = in->res->stop_first;
    buf[0] = '\0';
    if (k0 > 0 && k0 < in->tr->n) {
        snprintf(buf, size, " from the outage t = %.3f s", in->tr->t_s[k0] - in->tr->t_s[0]);
    }
    return buf;
}

/* The worst percentiles over the stop (stop_worst_of), or why a resumed run has none. */
static void print_stop_worst(FILE *out, const mc_report_in *in,
                             const char *const names[MC_PCT_N_CHAN])
{
    stop_worst w;
    stop_worst_of(in, &w);
    const size_t n = in->tr->n, k0 = in->res->stop_first, m = mc_run_grid_n(n - k0);
    char from[96];
    stop_from(in, from, sizeof from);
    if (!w.has) {
        fprintf(out,
                "worst percentiles over the stop%s: none (kept for at most %ld iteration-samples, "
                "this run has %ld x %zu; or resumed from an older strapsim's checkpoint)\n",
                from, MC_GRID_MAX_ROWS, in->res->iterations, m);
        return;
    }
    const double *t = in->tr->t_s;
    const double dt =
        m > 1 ? t[k0 + mc_run_grid_step(n - k0, 1)] - t[k0 + mc_run_grid_step(n - k0, 0)]
              : t[n - 1] - t[k0];
    fprintf(out,
            "worst percentiles of |error| over the stop%s (%zu samples every %.3f s and the "
            "report times%s; m, at t s%s):\n",
            from, m, dt, k0 > 0 ? " in it" : "", k0 > 0 ? " from the trajectory's start" : "");
    for (int pc = 0; pc < MC_PCT_N_CHAN; ++pc) {
        fprintf(out, "  %-6s", names[pc]);
        for (int j = 0; j < N_PCT_LEVELS; ++j) {
            fprintf(out, "  %s %.4f at %.3f", pct_names[j], w.v_m[pc][j], w.t_s[pc][j]);
        }
        fprintf(out, "\n");
    }
}

/* The worst point over the stop: max of 3σ per channel and of each percentile, with times. */
static void print_worst(FILE *out, const mc_report_in *in)
{
    static const int chans[3] = {MC_CHAN_ALONG, MC_CHAN_CROSS, MC_CHAN_DOWN};
    char from[96];
    fprintf(out, "worst point over the stop%s (max of 3 sigma, m, at t s%s):",
            stop_from(in, from, sizeof from),
            in->res->stop_first > 0 ? " from the trajectory's start" : "");
    for (int j = 0; j < 3; ++j) {
        double v, t;
        worst_3sigma(in, chans[j], &v, &t);
        fprintf(out, "%s %s %.4f at %.3f", j ? "," : "", mc_chan_names[chans[j]], v, t);
    }
    fprintf(out, "\n");
    static const char *const names[MC_PCT_N_CHAN] = {"along", "cross", "down", "radial"};
    double pv[N_PCT_LEVELS], pt[N_PCT_LEVELS];
    if (!worst_pct(in, 0, pv, pt)) {
        return;
    }
    fprintf(out, "worst percentiles of |error| over the report times (m, at t s):\n");
    for (int pc = 0; pc < MC_PCT_N_CHAN; ++pc) {
        (void)worst_pct(in, pc, pv, pt);
        fprintf(out, "  %-6s", names[pc]);
        for (int j = 0; j < N_PCT_LEVELS; ++j) {
            fprintf(out, "  %s %.4f at %.3f", pct_names[j], pv[j], pt[j]);
        }
        fprintf(out, "\n");
    }
    print_stop_worst(out, in, names);
}

void mc_report_print(FILE *out, const mc_report_in *in)
{
    const final_stats f0 = final_of(in, 0);
    if (in->res->threads == 0) { /* a resumed run whose checkpoint held every iteration */
        fprintf(out,
                "%s: %ld iterations, seed %llu, all from the checkpoint (nothing left to run)\n",
                in->scene->name, in->res->iterations, (unsigned long long)in->seed);
    } else {
        fprintf(out, "%s: %ld iterations, seed %llu, %d thread%s, %.2f s (%.0f iterations/s)\n",
                in->scene->name, in->res->iterations, (unsigned long long)in->seed,
                in->res->threads, in->res->threads == 1 ? "" : "s", in->res->wall_s,
                in->res->wall_s > 0 ? (double)in->res->iterations / in->res->wall_s : 0.0);
    }
    fprintf(out, "position error at t = %.3f s (m):\n", f0.t_s);
    fprintf(out, "  %-6s %10s %10s %23s %10s %12s %7s %12s %7s\n", "axis", "mean", "1 sigma",
            "95% CI of 1 sigma", "3 sigma", "closed form", "MC/CF", "exact lin.", "MC/lin");
    for (int c = 0; c < MC_N_CHAN; ++c) {
        const final_stats f = final_of(in, c);
        char ratio[32] = "-";
        if (f.cf > 0.0) {
            snprintf(ratio, sizeof ratio, "%.3f", f.sigma / f.cf);
        }
        char lin[32] = "-", lin_ratio[32] = "-";
        if (isfinite(f.lin)) {
            snprintf(lin, sizeof lin, "%.4f", f.lin);
            if (f.lin > 0.0) {
                snprintf(lin_ratio, sizeof lin_ratio, "%.3f", f.sigma / f.lin);
            }
        }
        char lo[24], hi[24], cf[24];
        fprintf(out, "  %-6s %10.4f %10.4f   [%9s, %9s] %10.4f %12s %7s %12s %7s\n",
                mc_chan_names[c], f.mean, f.sigma, mc_fmt_cell(lo, sizeof lo, "%.4f", f.lo),
                mc_fmt_cell(hi, sizeof hi, "%.4f", f.hi), 3.0 * f.sigma,
                mc_fmt_cell(cf, sizeof cf, "%.4f", f.cf), ratio, lin, lin_ratio);
    }
    fprintf(out, "closed form: %s; exact lin.: the exact linear prediction (strapsim predict)\n",
            mc_mode_of(in->scene->nav_mode)->closed_form_note);
    print_worst(out, in);
    mc_departure_print(out, in->departure);
    const mc_run_stats *st = &in->res->stats;
    for (size_t r = 0; r < mc_run_n_report(st); ++r) {
        const size_t k = mc_run_report_step(st, in->tr->n, r);
        print_cv(out, in, k);
        print_pct(out, in, r, k);
    }
    if (in->res->precision_met) {
        fprintf(out,
                "precision: every 95%% half-width of 1 sigma along, cross, down at the report "
                "times is within %.3g %% after %ld iterations\n",
                100.0 * st->precision, in->res->iterations);
    } else if (st->precision > 0.0 && in->res->iterations <= MC_PRECISION_MIN_ITERATIONS) {
        fprintf(out,
                "precision: the %.3g %% goal was never checked: it is tested after each block of "
                "%d iterations from %d on, before the last, and this run has %ld\n",
                100.0 * st->precision, MC_BLOCK_ITERATIONS, MC_PRECISION_MIN_ITERATIONS,
                in->res->iterations);
    } else if (st->precision > 0.0) {
        fprintf(out, "precision: the %.3g %% goal was not reached in %ld iterations\n",
                100.0 * st->precision, in->res->iterations);
    }
}

/* The control variate's and the percentiles' keys of a channel at the last sample k (report
 * time r), as summary.csv's columns: null where the run has none (doc/output.md). */
static void json_tail(FILE *out, const mc_report_in *in, const stop_worst *w, size_t r, size_t k,
                      int chan, int pc)
{
    mc_cv_est e;
    const int has_cv = chan >= 0 && cv_at(in, k, chan, &e);
    if (chan >= 0) {
        mc_json_key_number(out, "cv_mean_m", has_cv ? e.mean : NAN, ", ");
        mc_json_key_number(out, "cv_sigma_m", has_cv ? e.sigma : NAN, ", ");
        mc_json_key_number(out, "cv_sigma_ci95_lo_m", has_cv ? e.lo : NAN, ", ");
        mc_json_key_number(out, "cv_sigma_ci95_hi_m", has_cv ? e.hi : NAN, ", ");
        mc_json_key_number(out, "resid_sigma_m", has_cv ? e.resid_sigma : NAN, ", ");
    }
    double q[N_PCT_LEVELS][3];
    const int has_pct = pct_at(in, r, pc, q);
    for (int j = 0; j < N_PCT_LEVELS; ++j) {
        static const char *const ends[3] = {"_m", "_ci95_lo_m", "_ci95_hi_m"};
        for (int m = 0; m < 3; ++m) {
            fprintf(out, "\"%s%s\": ", pct_names[j], ends[m]);
            mc_json_number(out, has_pct ? q[j][m] : NAN);
            fputs(", ", out);
        }
    }
    for (int j = 0; j < N_PCT_LEVELS; ++j) { /* summary.csv's worst_stop_ columns */
        fprintf(out, "\"worst_stop_%s_m\": ", pct_names[j]);
        mc_json_number(out, w->has && pc >= 0 ? w->v_m[pc][j] : NAN);
        fprintf(out, ", \"worst_stop_%s_t_s\": ", pct_names[j]);
        mc_json_number(out, w->has && pc >= 0 ? w->t_s[pc][j] : NAN);
        fputs(j + 1 == N_PCT_LEVELS ? "}" : ", ", out);
    }
}

void mc_report_print_json(FILE *out, const mc_report_in *in, const char *dir)
{
    const size_t r = last_report(in), k = in->tr->n - 1;
    stop_worst w;
    stop_worst_of(in, &w);
    fprintf(out, "{\"scene\": ");
    mc_json_string(out, in->scene->name);
    fprintf(out, ", \"iterations\": %ld, \"seed\": %llu, ", in->res->iterations,
            (unsigned long long)in->seed);
    mc_json_key_number(out, "t_s", final_of(in, 0).t_s, ",\n \"channels\": {");
    for (int c = 0; c < MC_N_CHAN; ++c) {
        const final_stats f = final_of(in, c);
        fprintf(out, "%s\"%s\": {", c == 0 ? "" : ",\n  ", mc_chan_names[c]);
        mc_json_key_number(out, "mean_m", f.mean, ", ");
        mc_json_sigma(out, f.sigma, f.lo, f.hi, ", ");
        mc_json_key_number(out, "cf_sigma_m", f.cf, ", ");
        mc_json_key_number(out, "lin_sigma_m", f.lin, ", ");
        double wv, wt;
        worst_3sigma(in, c, &wv, &wt);
        mc_json_key_number(out, "worst_3sigma_m", wv, ", ");
        mc_json_key_number(out, "worst_3sigma_t_s", wt, ", ");
        json_tail(out, in, &w, r, k, c, pct_chan_of(c));
    }
    fprintf(out, "},\n \"radial\": {");
    json_tail(out, in, &w, r, k, -1, MC_PCT_RADIAL);
    mc_departure_json(out, in->departure);
    fprintf(out, ",\n \"output_dir\": ");
    mc_json_string(out, dir);
    fprintf(out, "}\n");
}

/* The names as a JSON list's items ("a", "b"). */
static void json_names(ins_outfile *o, const char *const *names)
{
    for (const char *const *f = names; f != NULL && *f != NULL; ++f) {
        ins_outfile_printf(o, "%s", f == names ? "" : ", ");
        json_string(o, *f);
    }
}

static void write_meta_json(ins_outfile *o, const mc_report_meta *m)
{
    const mc_scene *sc = m->scene;
    ins_outfile_printf(o, "{\n");
    json_key_string(o, "strapsim_version", STRAPSIM_VERSION, ",");
    write_versions_json(o, STRAPSIM_VERSION);
    json_key_string(o, "command", m->command, ",");
    json_key_string(o, "scene_name", sc != NULL ? sc->name : m->name != NULL ? m->name : "", ",");
    if (sc != NULL) {
        json_key_string(o, "scene_file", sc->path, ",");
        write_sets_json(o, sc);
    }
    if (m->iterations > 0) {
        ins_outfile_printf(o, "  \"iterations\": %ld,\n", m->iterations);
        ins_outfile_printf(o, "  \"seed\": %llu,\n", (unsigned long long)m->seed);
    }
    if (sc != NULL) {
        write_imu_json(o, &sc->imu);
    }
    if (m->extra_json != NULL) {
        ins_outfile_printf(o, "%s", m->extra_json);
    }
    ins_outfile_printf(o, "  \"files\": [");
    json_names(o, m->files);
    ins_outfile_printf(o, "]\n}\n");
}

ins_status mc_report_write_meta(const char *dir, const mc_report_meta *m, ins_err *err)
{
    ins_outfile o;
    ins_status st = mc_fmt_open(&o, dir, "run.json", err);
    if (st != INS_OK) {
        return st;
    }
    write_meta_json(&o, m);
    return mc_fmt_finish(&o, err);
}

int mc_report_worst_stop(const mc_report_in *in, double v_m[MC_PCT_N_CHAN][MC_REPORT_N_PCT],
                         double t_s[MC_PCT_N_CHAN][MC_REPORT_N_PCT])
{
    _Static_assert(MC_REPORT_N_PCT == N_PCT_LEVELS, "summary.csv's levels");
    stop_worst w;
    stop_worst_of(in, &w);
    memcpy(v_m, w.v_m, sizeof w.v_m);
    memcpy(t_s, w.t_s, sizeof w.t_s);
    return w.has;
}
