/*
 * cmd_modes.c - `strapsim modes`: one scene free-inertial, dead-reckoned and EKF-aided
 * (to show which sensor requirement the odometry relaxes and which it tightens;
 * doc/ekf.md, mc_mode.h), and for a scene with a gnss: receiver the fused filter
 * (ekf_gnss: the GNSS-aided drive, then the stop from its own hand-over; doc/gnss.md).
 *
 *   strapsim modes [SCENE] [-n N] [-s SEED] [-t T] [-q] [-o DIR] [--set KEY=VALUE ...]
 *                  [--ekf-budget-iterations N]
 */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "ins_outfile.h"
#include "mc_ekf.h"
#include "mc_mode.h"
#include "mc_budget.h"
#include "mc_cli.h"
#include "mc_fmt.h"
#include "mc_json.h"
#include "mc_load.h"
#include "mc_outdir.h"
#include "mc_predict.h"
#include "mc_report.h"
#include "mc_scene.h"
#include "mc_stats_opts.h"
#include "mc_stop.h"
#include "traj.h"

static const char modes_help[] =
    "usage: strapsim modes [SCENE] [-n N] [-s SEED] [-t T] [-q] [-o DIR] [--plot] [--report]\n"
    "                      [--limit-m M] [--ekf-budget-iterations N] [--set KEY=VALUE ...]\n"
    "      Runs the scene's Monte Carlo three times through the one driver: free inertial,\n"
    "      dead reckoning and the EKF (wheel speed and non-holonomic constraints), with the\n"
    "      scene's IMU, odometry: and ekf: sections (the scene's own navigation mode does not\n"
    "      matter). Prints 1 sigma and 3 sigma along and cross at the end per mode, with the\n"
    "      dominant term of the exact linear budget (free inertial, dead reckoning) or of the\n"
    "      EKF's per-source Monte-Carlo budget (as strapsim budget of an ekf scene), and the\n"
    "      EKF's NEES. A scene in navigation mode ekf_gnss (a gnss: receiver and outage_s)\n"
    "      adds a fourth row, ekf_gnss: the filter GNSS-aided over the drive, then the stop\n"
    "      from its own hand-over, its error absolute (the hand-over's included) and since\n"
    "      the outage; the three others run the stop alone, from the truth at outage_s. A\n"
    "      scene without gnss: has no such row, and a line says so.\n"
    "\n"
    "options:\n"
    "  -o, --output DIR      write DIR/modes.csv (the sigma(t) curves of the three modes and\n"
    "                        the EKF's own sigma; with ekf_gnss its absolute and since the\n"
    "                        outage), DIR/modes_budget.csv (the per-term budgets\n"
    "                        at the end) and DIR/run.json; default out/<scene name>_modes\n"
    "  -P, --plot            then draw DIR/modes.png (and .svg, .gp): 3 sigma along and\n"
    "                        cross against time, one colour per mode\n"
    "      --report          then the figure and DIR/report.html, one page for a reviewer\n"
    "                        (see strapsim report --help)\n"
    "      --limit-m M       with --plot or --report: a requirement on the 3 sigma error\n"
    "                        (m), drawn as a line\n"
    "      --ekf-budget-iterations N  iterations of each Monte Carlo of the EKF's budget (one\n"
    "                        per source, with the filter tuned for all, and one with all\n"
    "                        sources), 0 .. 1e9; default 200 or -n N if fewer; 0: no EKF\n"
    "                        budget\n"
    "  -n, --iterations N    iterations per mode (default: the scene's)\n"
    "  -s, --seed SEED       seed (default: the scene's)\n"
    "  -t, --threads T       worker threads (default: the online cores)\n"
    "  -q, --quiet           no progress lines\n"
    "  -j, --json            print the result as one JSON object instead of the table (keys:\n"
    "                        doc/output.md; the files are written as without it)\n"
    "      --set KEY=VALUE   override a scene key (repeatable)\n"
    "  -h, --help            this text\n"
    "\n"
    "exit status: 0 ok, 2 bad input or usage, 1 other failure\n";

#define MODES_OPT_LIMIT 1000
#define MODES_OPT_EKF_BUDGET 1001

/* Iterations of each Monte Carlo of the EKF's budget by default: 15 configurations on a
 * shipped ekf scene, about 0.05 s of one core per iteration of its 10 s at 200 Hz. */
#define MODES_EKF_BUDGET_ITERATIONS 200

/* The options of `modes` beyond the shared ones. */
typedef struct modes_args {
    double limit_m;             /* --limit-m, 0: none */
    long ekf_budget_iterations; /* --ekf-budget-iterations, 0: no EKF budget, -1: not given */
} modes_args;

static int modes_opt(void *ctx, int c, const char *arg)
{
    modes_args *a = ctx;
    if (c == MODES_OPT_EKF_BUDGET) {
        if (!mc_cli_parse_long(arg, 0, 1000000000L, &a->ekf_budget_iterations)) {
            return mc_cli_usage_error("modes", "--ekf-budget-iterations expects an integer, "
                                               "0 <= N <= 1e9 (0: no EKF budget)");
        }
        return 0;
    }
    if (c != MODES_OPT_LIMIT) {
        return MC_CLI_NOT_MINE;
    }
    if (!mc_cli_parse_double(arg, 1e-9, 1e6, &a->limit_m)) {
        return mc_cli_usage_error("modes", "--limit-m expects a length in m, 0 < M <= 1e6");
    }
    return 0;
}

static const struct option modes_opts[] = {
    MC_CLI_OPT_OUTPUT,
    MC_CLI_OPT_ITERATIONS,
    MC_CLI_OPT_SEED,
    MC_CLI_OPT_THREADS,
    MC_CLI_OPT_QUIET,
    MC_CLI_OPT_PLOT,
    MC_CLI_OPT_REPORT,
    MC_CLI_OPT_JSON,
    {"limit-m", required_argument, NULL, MODES_OPT_LIMIT},
    {"ekf-budget-iterations", required_argument, NULL, MODES_OPT_EKF_BUDGET},
    MC_CLI_OPT_SET,
    MC_CLI_OPT_HELP,
    MC_CLI_OPT_END};

static const mc_cli_spec modes_spec =
    MC_CLI_SPEC(modes, ":o:n:s:t:qPjh", .min_iterations = 2, .positional = "scene");

/* The rows: free inertial, dead reckoning, ekf, and for an ekf_gnss scene ekf_gnss (ROW_GNSS). */
enum { N_MODES = 3, ROW_EKF = 2, ROW_GNSS = 3, N_ROWS = 4 };
/* the rows compared: two with an exact budget, then the filter with a Monte-Carlo one */
static const mc_mode *const mode_rows[N_MODES] = {&mc_mode_free_inertial, &mc_mode_dead_reckoning,
                                                  &mc_mode_ekf};

typedef struct modes_out {
    int n_rows; /* N_MODES, or N_ROWS with the ekf_gnss row */
    mc_result res[N_ROWS];
    mc_predict pred[N_ROWS]; /* the exact budgets: free inertial, dead reckoning, ekf_gnss */
    int have_pred[N_ROWS];
    mc_scene ekf_scene;   /* the scene in mode ekf, the budget's */
    mc_budget ekf_budget; /* a Monte Carlo per source (mc_budget.h, b->ekf) */
    int have_ekf_budget;
    /* The three modes' scene and trajectory: the scene's own; for an ekf_gnss scene its stop
     * (mc_load_stop, owned: stop_tr, stop_nav), the scene in mode ekf without its receiver.
     * tr[i]: row i's trajectory, all ending at the stop's end (ekf_gnss: the whole drive). */
    mc_scene stop_scene;
    traj *stop_tr;
    traj_nav_input stop_nav;
    const traj *tr[N_ROWS];
    const char *gnss_omitted;  /* why there is no ekf_gnss row (NULL: there is one) */
    const char *gnss_no_exact; /* why the ekf_gnss row has no exact budget (NULL: it has) */
} modes_out;

/* The mode of row i. */
static const mc_mode *row_mode(int i)
{
    return i < N_MODES ? mode_rows[i] : mc_mode_of(MC_NAV_EKF_GNSS);
}

/* Row i's last sample (the end of the stop) and the sample of row i at sample k of the stop. */
static size_t row_end(const modes_out *m, int i)
{
    return m->tr[i]->n - 1;
}

static size_t row_k(const modes_out *m, int i, size_t k)
{
    return k + (m->tr[i]->n - m->tr[0]->n);
}

/* 1 for a row whose budget is the exact prediction (all but the EKF's Monte-Carlo one). */
static int exact_row(int i)
{
    return i != ROW_EKF;
}

/* The EKF budget's rows at the end: terms by share, root sum, all (names point into m). */
static size_t ekf_rows(const modes_out *m, const traj *tr, mc_predict_row *rows)
{
    return m->have_ekf_budget ? mc_budget_mc_rows(&m->ekf_budget, tr, tr->n - 1, rows) : 0;
}

/* Row i's budget at the end into rows (names point into m); 0 rows without one. */
static size_t budget_rows(const modes_out *m, int i, const mc_scene *sc, mc_predict_row *rows)
{
    if (exact_row(i)) {
        return m->have_pred[i] ? mc_predict_rows(&m->pred[i], sc, m->tr[i], row_end(m, i), rows)
                               : 0;
    }
    return ekf_rows(m, m->tr[ROW_EKF], rows);
}

/* Sample k of the stop of modes.csv: the modes' 1σ, the EKF's own, then ekf_gnss's (absolute and
 * since the outage). */
static void curve_row(ins_outfile *o, const modes_out *m, size_t k)
{
    ins_outfile_printf(o, "%.6f", m->tr[0]->t_s[k]);
    for (int i = 0; i < N_MODES; ++i) {
        ins_outfile_printf(o, ",%.9g,%.9g", mc_acc_sigma(m->res[i].acc, k, MC_CHAN_ALONG),
                           mc_acc_sigma(m->res[i].acc, k, MC_CHAN_CROSS));
    }
    const mc_acc *a = m->res[ROW_EKF].acc;
    ins_outfile_printf(o, ",%.9g,%.9g", sqrt(mc_acc_mean(a, k, MC_N_CHAN + MC_EKF_X_VAR_ALONG)),
                       sqrt(mc_acc_mean(a, k, MC_N_CHAN + MC_EKF_X_VAR_CROSS)));
    if (m->n_rows > ROW_GNSS) {
        const mc_acc *g = m->res[ROW_GNSS].acc;
        const size_t kg = row_k(m, ROW_GNSS, k);
        ins_outfile_printf(o, ",%.9g,%.9g,%.9g,%.9g", mc_acc_sigma(g, kg, MC_CHAN_ALONG),
                           mc_acc_sigma(g, kg, MC_CHAN_CROSS),
                           mc_acc_sigma(g, kg, MC_N_CHAN + MC_GNSS_X_REL),
                           mc_acc_sigma(g, kg, MC_N_CHAN + MC_GNSS_X_REL + 1));
    }
    ins_outfile_printf(o, "\n");
}

static ins_status write_curves(const char *dir, const modes_out *m, ins_err *e)
{
    ins_outfile o;
    ins_status st = ins_outfile_open(&o, dir, "modes.csv", e);
    if (st != INS_OK) {
        return st;
    }
    static const char *const cols[] = {"along_sigma_m", "cross_sigma_m", NULL};
    /* the modes' Monte Carlos, the EKF's covariance, then ekf_gnss's Monte Carlo */
    const char *curves[N_MODES + 3];
    for (int i = 0; i < N_MODES; ++i) {
        curves[i] = mode_rows[i]->name;
    }
    curves[N_MODES] = "ekf_filter";
    curves[N_MODES + 1] = "ekf_gnss";
    curves[N_MODES + 2] = "ekf_gnss_since_outage";
    ins_outfile_printf(&o, "t_s");
    mc_fmt_csv_columns(&o, curves, m->n_rows > ROW_GNSS ? N_MODES + 3 : N_MODES + 1, cols);
    ins_outfile_printf(&o, "\n");
    for (size_t k = 0; k < m->tr[0]->n; ++k) {
        curve_row(&o, m, k);
    }
    return mc_cli_outfile_finish(&o, e);
}

/* one budget row: NaN shares, sigmas and means become empty fields; mean NULL: none (only a
   fixed row of an exact budget has one) */
static void budget_row(ins_outfile *o, const char *mode, const char *label, const double *sigma,
                       const double *share, const double *mean)
{
    ins_outfile_printf(o, "%s,%s", mode, label);
    ins_outfile_optional(o, ",", "%.9g", sigma[MC_CHAN_ALONG]);
    ins_outfile_optional(o, ",", "%.9g", sigma[MC_CHAN_CROSS]);
    ins_outfile_optional(o, ",", "%.6f", share != NULL ? share[MC_CHAN_ALONG] : NAN);
    ins_outfile_optional(o, ",", "%.6f", share != NULL ? share[MC_CHAN_CROSS] : NAN);
    ins_outfile_optional(o, ",", "%.9g", mean != NULL ? mean[MC_CHAN_ALONG] : NAN);
    ins_outfile_optional(o, ",", "%.9g", mean != NULL ? mean[MC_CHAN_CROSS] : NAN);
    ins_outfile_printf(o, "\n");
}

/* The exact budget's rows of row i at the end into o (nothing without one). */
static void exact_budget_rows(ins_outfile *o, const mc_scene *sc, const modes_out *m, int i)
{
    mc_predict_row rows[MC_PREDICT_MAX_TERMS + 1]; /* names point into the predictions */
    const size_t nr = budget_rows(m, i, sc, rows);
    for (size_t r = 0; r < nr; ++r) {
        budget_row(o, row_mode(i)->name, rows[r].label, rows[r].sigma_m, rows[r].share,
                   rows[r].fixed ? rows[r].mean_m : NULL);
    }
}

static ins_status write_budgets(const char *dir, const mc_scene *sc, const modes_out *m, ins_err *e)
{
    ins_outfile o;
    ins_status st = ins_outfile_open(&o, dir, "modes_budget.csv", e);
    if (st != INS_OK) {
        return st;
    }
    ins_outfile_printf(&o, "mode,term,along_sigma_m,cross_sigma_m,along_share,cross_share,"
                           "along_mean_m,cross_mean_m\n");
    for (int i = 0; i < m->n_rows; ++i) {
        if (exact_row(i)) {
            exact_budget_rows(&o, i == ROW_GNSS ? sc : &m->stop_scene, m, i);
        }
    }
    mc_predict_row erows[MC_PREDICT_MAX_TERMS + 2]; /* the EKF's: by Monte Carlo */
    const size_t ne = budget_rows(m, ROW_EKF, sc, erows);
    for (size_t r = 0; r < ne; ++r) {
        budget_row(&o, mc_mode_ekf.name, erows[r].label, erows[r].sigma_m, erows[r].share, NULL);
    }
    for (int i = 0; i < m->n_rows; ++i) { /* the Monte Carlo's totals */
        double s[MC_N_CHAN] = {0};
        s[MC_CHAN_ALONG] = mc_acc_sigma(m->res[i].acc, row_end(m, i), MC_CHAN_ALONG);
        s[MC_CHAN_CROSS] = mc_acc_sigma(m->res[i].acc, row_end(m, i), MC_CHAN_CROSS);
        budget_row(&o, row_mode(i)->name, "all_monte_carlo", s, NULL, NULL);
    }
    return mc_cli_outfile_finish(&o, e);
}

/* run.json (mc_report.h): the scene names the figure's title. */
static ins_status write_meta(const char *dir, const mc_run_cfg *cfg, ins_err *e)
{
    static const char *const files[] = {"modes.csv", "modes_budget.csv", NULL};
    const mc_report_meta m = {.command = "modes",
                              .scene = cfg->scene,
                              .iterations = cfg->iterations,
                              .seed = cfg->seed,
                              .files = files};
    return mc_report_write_meta(dir, &m, e);
}

/* the term row (not "all", not the root sum) of the largest share of channel chan, or "-" */
static const char *dominant_of(const mc_predict_row *rows, size_t nr, int chan)
{
    const char *best = "-";
    double share = -1.0;
    for (size_t r = 0; r < nr; ++r) {
        if (strcmp(rows[r].label, "all") == 0 || strcmp(rows[r].label, MC_BUDGET_ROOT_SUM) == 0) {
            continue;
        }
        if (isfinite(rows[r].share[chan]) && rows[r].share[chan] > share) {
            share = rows[r].share[chan];
            best = rows[r].name;
        }
    }
    return best;
}

/* the term of the largest share of channel chan at the end of row i's budget, or why none */
static const char *dominant(const modes_out *m, int i, const mc_scene *sc, int chan)
{
    mc_predict_row rows[MC_PREDICT_MAX_TERMS + 2]; /* names point into m, not into rows */
    const size_t nr = budget_rows(m, i, i == ROW_GNSS ? sc : &m->stop_scene, rows);
    return nr > 0 ? dominant_of(rows, nr, chan) : "(no budget)";
}

/* the EKF budget's line: its iterations, all sources against the root sum of the rows */
static void print_ekf_budget(const modes_out *m, const traj *tr)
{
    if (!m->have_ekf_budget) {
        printf("ekf: no per-source budget (--ekf-budget-iterations 0)\n");
        return;
    }
    const mc_budget *b = &m->ekf_budget;
    const size_t k = tr->n - 1;
    const mc_acc *all = b->rows[b->n_rows - 1].res.acc;
    printf("ekf: budget of %zu sources, a Monte Carlo of %ld iterations each (the filter tuned "
           "for all);\n  all sources / root sum of the rows:",
           b->n_rows - 1, b->rows[b->n_rows - 1].res.iterations);
    static const int chans[2] = {MC_CHAN_ALONG, MC_CHAN_CROSS};
    for (int j = 0; j < 2; ++j) {
        const double sa = mc_acc_sigma(all, k, (size_t)chans[j]);
        const double rs = sqrt(mc_budget_row_sum_var(b, k, chans[j]));
        printf(" %s %.4f / %.4f m = %.3f%s", mc_chan_names[chans[j]], sa, rs,
               rs > 0.0 ? sa / rs : NAN, j == 0 ? "," : " (the filter is not additive)\n");
    }
}

/* Row i's line when its exact budget's predicted total mean (its fixed terms: slip and model,
   fixed biases) exceeds its predicted 1σ on a channel at the end: the table's σ hides it. */
static void print_mean_warning(const modes_out *m, int i)
{
    const size_t k = row_end(m, i);
    static const int chans[2] = {MC_CHAN_ALONG, MC_CHAN_CROSS};
    const mc_predict *p = &m->pred[i];
    if (!m->have_pred[i] || !mc_predict_any_fixed(p)) {
        return;
    }
    char fixed[256] = "";
    for (size_t t = 0; t < p->n_terms; ++t) {
        if (mc_predict_term_fixed(&p->terms[t])) {
            const size_t used = strlen(fixed);
            snprintf(fixed + used, sizeof fixed - used, "%s%s", used > 0 ? ", " : "",
                     p->terms[t].name);
        }
    }
    int printed = 0;
    for (int j = 0; j < 2; ++j) {
        const double mean = mc_predict_mean_total(p, k, chans[j]);
        const double sigma = mc_predict_sigma_total(p, k, chans[j]);
        if (!isfinite(mean) || !isfinite(sigma) || fabs(mean) <= sigma) {
            continue;
        }
        if (printed == 0) {
            printf("%s: mean error %s %.3f m (fixed terms: %s), larger than its 1 sigma %.3f m",
                   row_mode(i)->name, mc_chan_names[chans[j]], mean, fixed, sigma);
        } else {
            printf("; %s %.3f m, larger than its 1 sigma %.3f m", mc_chan_names[chans[j]], mean,
                   sigma);
        }
        printed = 1;
    }
    if (printed) {
        printf("\n");
    }
}

/* What the ekf_gnss row is, or why there is none (doc/gnss.md). */
static void print_gnss_lines(const mc_scene *sc, const modes_out *m)
{
    if (m->n_rows <= ROW_GNSS) {
        printf("ekf_gnss: no row: %s\n", m->gnss_omitted);
        return;
    }
    static const char *const stops[] = {[MC_GNSS_STOP_EKF] = "ekf",
                                        [MC_GNSS_STOP_FREE_INERTIAL] = "free_inertial",
                                        [MC_GNSS_STOP_DEAD_RECKONING] = "dead_reckoning"};
    const mc_acc *g = m->res[ROW_GNSS].acc;
    const size_t k = row_end(m, ROW_GNSS);
    const traj *d = m->tr[ROW_GNSS];
    printf("ekf_gnss: the filter GNSS-aided over the drive (%.3f s up to outage_s), then the stop "
           "from its own hand-over (gnss.stop: %s); its error is absolute (truth - estimate, the "
           "hand-over's included), since the outage at the end 1 sigma along %.4f m, cross "
           "%.4f m; the other rows run the stop alone, from the truth at outage_s "
           "(noise.pre_period_s %g s)\n",
           d->t_s[d->n - m->tr[0]->n] - d->t_s[0], stops[sc->gnss.stop],
           mc_acc_sigma(g, k, MC_N_CHAN + MC_GNSS_X_REL),
           mc_acc_sigma(g, k, MC_N_CHAN + MC_GNSS_X_REL + 1), sc->pre_period_s);
    if (m->gnss_no_exact != NULL) {
        printf("ekf_gnss: no exact budget: %s\n", m->gnss_no_exact);
    }
}

static void print_table(const mc_scene *sc, const modes_out *m)
{
    const traj *tr = m->tr[0];
    const size_t k = tr->n - 1;
    printf("%s: %ld iterations per mode, position error at t = %.3f s (m):\n", sc->name,
           mc_acc_count(m->res[0].acc), tr->t_s[k]);
    printf("  %-15s %9s %9s %9s %9s  %-22s %-22s\n", "mode", "along 1s", "along 3s", "cross 1s",
           "cross 3s", "dominant along", "dominant cross");
    for (int i = 0; i < m->n_rows; ++i) {
        const double a = mc_acc_sigma(m->res[i].acc, row_end(m, i), MC_CHAN_ALONG);
        const double c = mc_acc_sigma(m->res[i].acc, row_end(m, i), MC_CHAN_CROSS);
        printf("  %-15s %9.4f %9.4f %9.4f %9.4f  %-22s %-22s\n", row_mode(i)->name, a, 3 * a, c,
               3 * c, dominant(m, i, sc, MC_CHAN_ALONG), dominant(m, i, sc, MC_CHAN_CROSS));
    }
    for (int i = 0; i < m->n_rows; ++i) {
        if (exact_row(i)) {
            print_mean_warning(m, i);
        }
    }
    /* NaN where the filter's P_NE was not invertible: "- (not computed)" */
    char lines[768];
    fputs(mc_nees_lines(m->res[ROW_EKF].acc, tr->t_s[0], tr->dt_s, lines, sizeof lines), stdout);
    print_ekf_budget(m, tr);
    print_gnss_lines(sc, m);
}

/* One row of a mode's budget as JSON (doc/output.md): an exact budget's lin_ keys (exact is
 * 1: modes free inertial and dead reckoning), the EKF's Monte-Carlo sigma_m. */
static void json_term(const mc_predict_row *row, int exact)
{
    static const int chans[2] = {MC_CHAN_ALONG, MC_CHAN_CROSS};
    printf("{\"term\": ");
    mc_json_string(stdout, row->label);
    printf(", \"name\": ");
    mc_json_string(stdout, row->name);
    printf(", \"channels\": {");
    for (int j = 0; j < 2; ++j) {
        const int c = chans[j];
        printf("%s\"%s\": {", j == 0 ? "" : ", ", mc_chan_names[c]);
        mc_json_key_number(stdout, "lin_sigma_m", exact ? row->sigma_m[c] : NAN, ", ");
        mc_json_key_number(stdout, "sigma_m", exact ? NAN : row->sigma_m[c], ", ");
        mc_json_key_number(stdout, "share", row->share[c], ", ");
        mc_json_key_number(stdout, "lin_mean_m", exact && row->fixed ? row->mean_m[c] : NAN, "}");
    }
    printf("}}");
}

/* Row i's budget at the end as "terms": [...], "all": {...} (null without a budget); the
 * root sum of the EKF's rows left out (not a term). */
static void json_terms(const modes_out *m, int i, const mc_scene *sc)
{
    mc_predict_row rows[MC_PREDICT_MAX_TERMS + 2]; /* names point into m */
    const size_t nr = budget_rows(m, i, i == ROW_GNSS ? sc : &m->stop_scene, rows);
    const mc_predict_row *all = NULL;
    int first = 1;
    printf("\"terms\": [");
    for (size_t r = 0; r < nr; ++r) {
        if (strcmp(rows[r].label, "all") == 0) {
            all = &rows[r];
        } else if (strcmp(rows[r].label, MC_BUDGET_ROOT_SUM) != 0) {
            printf("%s", first ? "\n    " : ",\n    ");
            json_term(&rows[r], exact_row(i));
            first = 0;
        }
    }
    printf("],\n   \"all\": ");
    if (all != NULL) {
        json_term(all, exact_row(i));
    } else {
        printf("null");
    }
}

/* One row's object of modes --json: its Monte Carlo at the end (ekf_gnss: also since the
 * outage), dominant terms, budget. */
static void json_mode(const modes_out *m, int i, const mc_scene *sc)
{
    const size_t k = row_end(m, i);
    static const int chans[2] = {MC_CHAN_ALONG, MC_CHAN_CROSS};
    printf("{\"mode\": ");
    mc_json_string(stdout, row_mode(i)->name);
    printf(", \"iterations\": %ld, \"channels\": {", mc_acc_count(m->res[i].acc));
    for (int j = 0; j < 2; ++j) {
        const double s = mc_acc_sigma(m->res[i].acc, k, (size_t)chans[j]);
        printf("%s\"%s\": {", j == 0 ? "" : ", ", mc_chan_names[chans[j]]);
        mc_json_key_number(stdout, "sigma_m", s, ", ");
        mc_json_key_number(stdout, "3sigma_m", 3.0 * s, ", ");
        mc_json_key_number(
            stdout, "since_outage_sigma_m",
            i == ROW_GNSS ? mc_acc_sigma(m->res[i].acc, k, MC_N_CHAN + MC_GNSS_X_REL + (size_t)j)
                          : NAN,
            ", \"dominant\": ");
        const char *d = dominant(m, i, sc, chans[j]);
        if (strcmp(d, "-") == 0 || d[0] == '(') {
            printf("null}");
        } else {
            mc_json_string(stdout, d);
            printf("}");
        }
    }
    const int has_budget = exact_row(i) ? m->have_pred[i] : m->have_ekf_budget;
    printf("},\n   \"budget\": %s, ", !has_budget    ? "null"
                                      : exact_row(i) ? "\"exact\""
                                                     : "\"monte_carlo\"");
    mc_json_key_number(
        stdout, "nees_h_mean",
        i == ROW_EKF ? mc_acc_mean(m->res[i].acc, k, MC_N_CHAN + MC_EKF_X_NEES) : NAN, ", ");
    json_terms(m, i, sc);
    printf("}");
}

/* modes --json (doc/output.md): the table's numbers, each row's budget and the directory. */
static void print_json(const mc_run_cfg *cfg, const modes_out *m, const char *dir)
{
    const traj *tr = m->tr[0];
    printf("{\"scene\": ");
    mc_json_string(stdout, cfg->scene->name);
    printf(", \"iterations\": %ld, \"seed\": %llu, ", mc_acc_count(m->res[0].acc),
           (unsigned long long)cfg->seed);
    mc_json_key_number(stdout, "t_s", tr->t_s[tr->n - 1] - tr->t_s[0], ",\n \"modes\": [");
    for (int i = 0; i < m->n_rows; ++i) {
        printf("%s", i == 0 ? "\n  " : ",\n  ");
        json_mode(m, i, cfg->scene);
    }
    printf("],\n \"ekf_gnss_omitted\": ");
    if (m->gnss_omitted != NULL) {
        mc_json_string(stdout, m->gnss_omitted);
    } else {
        printf("null");
    }
    printf(",\n \"output_dir\": ");
    mc_json_string(stdout, dir);
    printf("}\n");
}

/* The EKF's budget (mc_budget.h) of the stop's scene in mode ekf, iterations per Monte Carlo. */
static ins_status run_ekf_budget(const mc_run_cfg *cfg, long iterations, modes_out *m, ins_err *e)
{
    m->ekf_scene = m->stop_scene;
    m->ekf_scene.nav_mode = mc_mode_ekf.id;
    mc_run_cfg bc = *cfg;
    bc.scene = &m->ekf_scene;
    bc.iterations = iterations;
    ins_status st = mc_budget_predict(&bc, &m->ekf_budget, e);
    if (st == INS_OK) {
        st = mc_budget_monte_carlo(&bc, &m->ekf_budget, e); /* *b freed on failure */
    }
    m->have_ekf_budget = st == INS_OK;
    return st;
}

/*
 * The rows of in's scene into m: the three modes on the scene and its trajectory; for a scene
 * in mode ekf_gnss (its trajectory the drive and the stop) they run its stop (mc_load_stop),
 * the scene in mode ekf without its receiver (what the loader gives every other mode), and the
 * fourth row the scene as it is. INS_OK, or INS_ERR_NOMEM.
 */
static ins_status modes_prepare(const mc_cli_inputs *in, modes_out *m, ins_err *e)
{
    m->stop_scene = in->scene;
    m->n_rows = N_MODES;
    for (int i = 0; i < N_ROWS; ++i) {
        m->tr[i] = in->tr;
    }
    if (in->scene.nav_mode != MC_NAV_EKF_GNSS) {
        m->gnss_omitted = "the scene has no gnss: section (a receiver and outage_s: the fused "
                          "filter's drive before the stop, doc/gnss.md)";
        return INS_OK;
    }
    ins_status st = mc_load_stop(&in->scene, in->tr, &m->stop_tr, &m->stop_nav, e);
    if (st != INS_OK) {
        return st;
    }
    m->stop_scene.nav_mode = mc_mode_ekf.id; /* its odometry: and ekf: tuning, no 20 Hz P */
    m->stop_scene.gnss.on = 0;
    for (int i = 0; i < N_MODES; ++i) {
        m->tr[i] = m->stop_tr;
    }
    m->n_rows = N_ROWS;
    if (!(mc_mode_flags(row_mode(ROW_GNSS), &in->scene) & MC_MODE_COVARIANCE)) {
        m->gnss_no_exact = "gnss.stop: dead_reckoning (the covariance analysis does not model "
                           "the dead-reckoned stop)";
    }
    return INS_OK;
}

/* Row i's run: the modes on the stop's scene and trajectory, ekf_gnss on cfg's (the drive). */
static mc_run_cfg row_cfg(const mc_run_cfg *cfg, const modes_out *m, int i)
{
    mc_run_cfg c = *cfg;
    c.mode = row_mode(i);
    if (i < N_MODES && m->stop_tr != NULL) {
        c.scene = &m->stop_scene;
        c.tr = m->stop_tr;
        c.nav = &m->stop_nav;
    }
    return c;
}

/*
 * The rows' Monte Carlos, the EKF's budget and the predictions into m; *done
 * the rows run to their end. A stop signal (mc_stop.h) ends a row's Monte
 * Carlo after its blocks under way and skips what follows; the EKF's budget
 * and the predictions, which cannot stop, finish first.
 */
static ins_status run_modes(const mc_run_cfg *cfg, long ekf_budget_iterations, modes_out *m,
                            int *done, ins_err *e)
{
    ins_status st = INS_OK;
    const mc_run_resume stop = {.should_stop = mc_stop_requested};
    *done = 0;
    for (int i = 0; i < m->n_rows && st == INS_OK && !mc_stop_requested(NULL); ++i) {
        const mc_run_cfg mode_cfg = row_cfg(cfg, m, i);
        st = mc_run_resumable(&mode_cfg, &stop, &m->res[i], e);
        *done += st == INS_OK && !m->res[i].interrupted;
    }
    if (st == INS_OK && ekf_budget_iterations > 0 && !mc_stop_requested(NULL)) {
        const mc_run_cfg ekf_cfg = row_cfg(cfg, m, ROW_EKF);
        st = run_ekf_budget(&ekf_cfg, ekf_budget_iterations, m, e);
    }
    for (int i = 0; i < m->n_rows && st == INS_OK && !mc_stop_requested(NULL); ++i) {
        if (!exact_row(i) || (i == ROW_GNSS && m->gnss_no_exact != NULL)) {
            continue;
        }
        const mc_run_cfg c = row_cfg(cfg, m, i);
        mc_scene sc = *c.scene;
        sc.nav_mode = row_mode(i)->id;
        st = mc_predict_run(&sc, c.tr, &m->pred[i], e);
        m->have_pred[i] = st == INS_OK;
    }
    return st;
}

/* The files of the modes into od, then the swap over an earlier run (mc_outdir.h). */
static ins_status modes_write(mc_outdir *od, const mc_run_cfg *cfg, const mc_cli_inputs *in,
                              const modes_out *m, ins_err *e)
{
    ins_status st = write_curves(od->write_dir, m, e);
    if (st == INS_OK) {
        st = write_budgets(od->write_dir, &in->scene, m, e);
    }
    if (st == INS_OK) {
        st = write_meta(od->write_dir, cfg, e);
    }
    return st == INS_OK ? mc_outdir_commit(od, e) : st;
}

/* What modes_prepare and run_modes allocated in m. */
static void modes_out_free(modes_out *m)
{
    for (int i = 0; i < N_ROWS; ++i) {
        mc_result_free(&m->res[i]);
        if (m->have_pred[i]) {
            mc_predict_free(&m->pred[i]);
        }
    }
    if (m->have_ekf_budget) {
        mc_budget_free(&m->ekf_budget);
    }
    if (m->stop_tr != NULL) {
        traj_nav_input_free(&m->stop_nav);
        traj_free(m->stop_tr);
    }
}

/* The rows (modes_prepare) under a stop guard: *sig the stop signal that came (then
 * INS_ERR_INPUT, nothing to write: the directory stays), *done the rows finished before it. */
static ins_status run_guarded(const mc_run_cfg *cfg, const modes_args *ma, mc_cli_inputs *in,
                              modes_out *m, int *done, int *sig, ins_err *e)
{
    ins_status st = modes_prepare(in, m, e);
    if (st != INS_OK) {
        return st;
    }
    const long nb = ma->ekf_budget_iterations >= 0                  ? ma->ekf_budget_iterations
                    : cfg->iterations < MODES_EKF_BUDGET_ITERATIONS ? cfg->iterations
                                                                    : MODES_EKF_BUDGET_ITERATIONS;
    mc_stop_guard guard;
    mc_stop_install(&guard);
    st = run_modes(cfg, nb, m, done, e);
    *sig = mc_stop_restore(&guard);
    return st == INS_OK && *sig != 0 ? INS_ERR_INPUT : st;
}

int mc_cmd_modes(int argc, char **argv)
{
    mc_cli_common co = {0};
    modes_args ma = {0.0, -1};
    int rc = mc_cli_parse(&modes_spec, argc, argv, &co, &ma);
    if (rc != 0) {
        return rc < 0 ? MC_EXIT_OK : rc;
    }
    if ((co.plot || co.report) && co.json) {
        return mc_cli_usage_error("modes", "--json and --plot or --report: stdout holds the one "
                                           "JSON object; draw the figures with strapsim plot DIR "
                                           "(strapsim report DIR) afterwards");
    }
    if (ma.limit_m > 0.0 && !co.plot && !co.report) {
        return mc_cli_usage_error("modes", "--limit-m is drawn by --plot: give both");
    }
    mc_cli_inputs in;
    rc = mc_cli_open_scene(&co, &in);
    if (rc != 0) {
        return rc;
    }
    char defdir[4096];
    const char *dir = co.out;
    if (dir == NULL) {
        mc_cli_default_outdir(in.scene.path, defdir, sizeof defdir);
        strncat(defdir, "_modes", sizeof defdir - strlen(defdir) - 1);
        dir = defdir;
    }
    const mc_run_cfg cfg = mc_cli_run_cfg(&co, &in, in.scene.iterations, in.scene.seed);
    modes_out m;
    memset(&m, 0, sizeof m);
    ins_err e;
    mc_outdir od;
    mc_outdir_none(&od, dir);
    int sig = 0, done = 0; /* the stop signal that came, and the modes finished before it */
    const char *inputs[MC_SCENE_MAX_INPUTS];
    const size_t n_inputs = mc_scene_inputs(&in.scene, inputs);
    ins_status st = mc_outdir_no_input_inside(&od, inputs, n_inputs, &e);
    if (st == INS_OK) {
        st = mc_outdir_open(&od, dir, MC_OUTDIR_STAGE, &e);
    }
    if (st == INS_OK) {
        st = run_guarded(&cfg, &ma, &in, &m, &done, &sig, &e);
    }
    if (st == INS_OK) {
        st = modes_write(&od, &cfg, &in, &m, &e);
    }
    if (st == INS_OK && co.json) {
        print_json(&cfg, &m, dir);
    } else if (st == INS_OK) {
        print_table(&in.scene, &m);
        printf("outputs in %s/ (modes.csv, modes_budget.csv, run.json)\n", dir);
    }
    modes_out_free(&m);
    mc_cli_inputs_free(&in);
    mc_outdir_close(&od, st == INS_OK);
    if (sig != 0) {
        char what[4200];
        snprintf(what, sizeof what, "after %d of %d modes; nothing written (%s as it was)", done,
                 m.n_rows, dir);
        return mc_stop_report(sig, what);
    }
    if (st != INS_OK) {
        return mc_cli_fail(st, &e);
    }
    rc = MC_EXIT_OK;
    if (co.plot) {
        fflush(stdout);
        rc = mc_cli_plot_with(dir, ma.limit_m, 0.0);
    }
    if (rc == MC_EXIT_OK && co.report) {
        fflush(stdout);
        rc = mc_cli_report(dir, !co.plot, ma.limit_m); /* the figures once */
    }
    return rc;
}
