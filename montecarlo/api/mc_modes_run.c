/*
 * mc_modes_run.c - `strapsim modes` (mc_modes_run.h): the rows' Monte Carlos, the EKF's budget and
 * the exact predictions of one scene, their files, table and JSON, for the command and the library.
 */
#include "mc_modes_run.h"

#include <math.h>
#include <string.h>

#include "ins_outfile.h"
#include "mc_ekf.h"
#include "mc_fmt.h"
#include "mc_json.h"
#include "mc_load.h"
#include "mc_mode.h"
#include "mc_report.h"

/* The rows: free inertial, dead reckoning, ekf, and for an ekf_gnss scene ekf_gnss (ROW_GNSS). */
enum { N_MODES = 3, ROW_EKF = 2, ROW_GNSS = 3, N_ROWS = MC_MODES_MAX_ROWS };
/* the rows compared: two with an exact budget, then the filter with a Monte-Carlo one */
static const mc_mode *const mode_rows[N_MODES] = {&mc_mode_free_inertial, &mc_mode_dead_reckoning,
                                                  &mc_mode_ekf};

/* The mode of row i. */
static const mc_mode *row_mode(int i)
{
    return i < N_MODES ? mode_rows[i] : mc_mode_of(MC_NAV_EKF_GNSS);
}

/* Row i's last sample (the end of the stop) and the sample of row i at sample k of the stop. */
static size_t row_end(const mc_modes_out *m, int i)
{
    return m->tr[i]->n - 1;
}

static size_t row_k(const mc_modes_out *m, int i, size_t k)
{
    return k + (m->tr[i]->n - m->tr[0]->n);
}

/* 1 for a row whose budget is the exact prediction (all but the EKF's Monte-Carlo one). */
static int exact_row(int i)
{
    return i != ROW_EKF;
}

/* The EKF budget's rows at the end: terms by share, root sum, all (names point into m). */
static size_t ekf_rows(const mc_modes_out *m, const traj *tr, mc_predict_row *rows)
{
    return m->have_ekf_budget ? mc_budget_mc_rows(&m->ekf_budget, tr, tr->n - 1, rows) : 0;
}

/* Row i's budget at the end into rows (names point into m); 0 rows without one. */
static size_t budget_rows(const mc_modes_out *m, int i, const mc_scene *sc, mc_predict_row *rows)
{
    if (exact_row(i)) {
        return m->have_pred[i] ? mc_predict_rows(&m->pred[i], sc, m->tr[i], row_end(m, i), rows)
                               : 0;
    }
    return ekf_rows(m, m->tr[ROW_EKF], rows);
}

/* Sample k of the stop of modes.csv: the modes' 1σ, the EKF's own, then ekf_gnss's (absolute and
 * since the outage). */
static void curve_row(ins_outfile *o, const mc_modes_out *m, size_t k)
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

static ins_status write_curves(const char *dir, const mc_modes_out *m, ins_err *e)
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
    return mc_fmt_finish(&o, e);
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
static void exact_budget_rows(ins_outfile *o, const mc_scene *sc, const mc_modes_out *m, int i)
{
    mc_predict_row rows[MC_PREDICT_MAX_TERMS + 1]; /* names point into the predictions */
    const size_t nr = budget_rows(m, i, sc, rows);
    for (size_t r = 0; r < nr; ++r) {
        budget_row(o, row_mode(i)->name, rows[r].label, rows[r].sigma_m, rows[r].share,
                   rows[r].fixed ? rows[r].mean_m : NULL);
    }
}

static ins_status write_budgets(const char *dir, const mc_scene *sc, const mc_modes_out *m,
                                ins_err *e)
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
    return mc_fmt_finish(&o, e);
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
static const char *dominant(const mc_modes_out *m, int i, const mc_scene *sc, int chan)
{
    mc_predict_row rows[MC_PREDICT_MAX_TERMS + 2]; /* names point into m, not into rows */
    const size_t nr = budget_rows(m, i, i == ROW_GNSS ? sc : &m->stop_scene, rows);
    return nr > 0 ? dominant_of(rows, nr, chan) : "(no budget)";
}

/* the EKF budget's line: its iterations, all sources against the root sum of the rows */
static void print_ekf_budget(FILE *fp, const mc_modes_out *m, const traj *tr)
{
    if (!m->have_ekf_budget) {
        fprintf(fp, "ekf: no per-source budget (--ekf-budget-iterations 0)\n");
        return;
    }
    const mc_budget *b = &m->ekf_budget;
    const size_t k = tr->n - 1;
    const mc_acc *all = b->rows[b->n_rows - 1].res.acc;
    fprintf(fp,
            "ekf: budget of %zu sources, a Monte Carlo of %ld iterations each (the filter tuned "
            "for all);\n  all sources / root sum of the rows:",
            b->n_rows - 1, b->rows[b->n_rows - 1].res.iterations);
    static const int chans[2] = {MC_CHAN_ALONG, MC_CHAN_CROSS};
    for (int j = 0; j < 2; ++j) {
        const double sa = mc_acc_sigma(all, k, (size_t)chans[j]);
        const double rs = sqrt(mc_budget_row_sum_var(b, k, chans[j]));
        fprintf(fp, " %s %.4f / %.4f m = %.3f%s", mc_chan_names[chans[j]], sa, rs,
                rs > 0.0 ? sa / rs : NAN, j == 0 ? "," : " (the filter is not additive)\n");
    }
}

/* Row i's line when its exact budget's predicted total mean (its fixed terms: slip and model,
   fixed biases) exceeds its predicted 1σ on a channel at the end: the table's σ hides it. */
static void print_mean_warning(FILE *fp, const mc_modes_out *m, int i)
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
            fprintf(fp,
                    "%s: mean error %s %.3f m (fixed terms: %s), larger than its 1 sigma %.3f m",
                    row_mode(i)->name, mc_chan_names[chans[j]], mean, fixed, sigma);
        } else {
            fprintf(fp, "; %s %.3f m, larger than its 1 sigma %.3f m", mc_chan_names[chans[j]],
                    mean, sigma);
        }
        printed = 1;
    }
    if (printed) {
        fprintf(fp, "\n");
    }
}

/* What the ekf_gnss row is, or why there is none (doc/gnss.md). */
static void print_gnss_lines(FILE *fp, const mc_scene *sc, const mc_modes_out *m)
{
    if (m->n_rows <= ROW_GNSS) {
        fprintf(fp, "ekf_gnss: no row: %s\n", m->gnss_omitted);
        return;
    }
    static const char *const stops[] = {[MC_GNSS_STOP_EKF] = "ekf",
                                        [MC_GNSS_STOP_FREE_INERTIAL] = "free_inertial",
                                        [MC_GNSS_STOP_DEAD_RECKONING] = "dead_reckoning"};
    const mc_acc *g = m->res[ROW_GNSS].acc;
    const size_t k = row_end(m, ROW_GNSS);
    const traj *d = m->tr[ROW_GNSS];
    fprintf(fp,
            "ekf_gnss: the filter GNSS-aided over the drive (%.3f s up to outage_s), then the stop "
            "from its own hand-over (gnss.stop: %s); its error is absolute (truth - estimate, the "
            "hand-over's included), since the outage at the end 1 sigma along %.4f m, cross "
            "%.4f m; the other rows run the stop alone, from the truth at outage_s "
            "(noise.pre_period_s %g s)\n",
            d->t_s[d->n - m->tr[0]->n] - d->t_s[0], stops[sc->gnss.stop],
            mc_acc_sigma(g, k, MC_N_CHAN + MC_GNSS_X_REL),
            mc_acc_sigma(g, k, MC_N_CHAN + MC_GNSS_X_REL + 1), sc->pre_period_s);
    if (m->gnss_no_exact != NULL) {
        fprintf(fp, "ekf_gnss: no exact budget: %s\n", m->gnss_no_exact);
    }
}

void mc_modes_print_table(FILE *fp, const mc_scene *sc, const mc_modes_out *m)
{
    const traj *tr = m->tr[0];
    const size_t k = tr->n - 1;
    fprintf(fp, "%s: %ld iterations per mode, position error at t = %.3f s (m):\n", sc->name,
            mc_acc_count(m->res[0].acc), tr->t_s[k]);
    fprintf(fp, "  %-15s %9s %9s %9s %9s  %-22s %-22s\n", "mode", "along 1s", "along 3s",
            "cross 1s", "cross 3s", "dominant along", "dominant cross");
    for (int i = 0; i < m->n_rows; ++i) {
        const double a = mc_acc_sigma(m->res[i].acc, row_end(m, i), MC_CHAN_ALONG);
        const double c = mc_acc_sigma(m->res[i].acc, row_end(m, i), MC_CHAN_CROSS);
        fprintf(fp, "  %-15s %9.4f %9.4f %9.4f %9.4f  %-22s %-22s\n", row_mode(i)->name, a, 3 * a,
                c, 3 * c, dominant(m, i, sc, MC_CHAN_ALONG), dominant(m, i, sc, MC_CHAN_CROSS));
    }
    for (int i = 0; i < m->n_rows; ++i) {
        if (exact_row(i)) {
            print_mean_warning(fp, m, i);
        }
    }
    /* NaN where the filter's P_NE was not invertible: "- (not computed)" */
    char lines[768];
    fputs(mc_nees_lines(m->res[ROW_EKF].acc, tr->t_s[0], tr->dt_s, lines, sizeof lines), fp);
    print_ekf_budget(fp, m, tr);
    print_gnss_lines(fp, sc, m);
}

/* One row of a mode's budget as JSON (doc/output.md): an exact budget's lin_ keys (exact is
 * 1: modes free inertial and dead reckoning), the EKF's Monte-Carlo sigma_m. */
static void json_term(FILE *fp, const mc_predict_row *row, int exact)
{
    static const int chans[2] = {MC_CHAN_ALONG, MC_CHAN_CROSS};
    fprintf(fp, "{\"term\": ");
    mc_json_string(fp, row->label);
    fprintf(fp, ", \"name\": ");
    mc_json_string(fp, row->name);
    fprintf(fp, ", \"channels\": {");
    for (int j = 0; j < 2; ++j) {
        const int c = chans[j];
        fprintf(fp, "%s\"%s\": {", j == 0 ? "" : ", ", mc_chan_names[c]);
        mc_json_key_number(fp, "lin_sigma_m", exact ? row->sigma_m[c] : NAN, ", ");
        mc_json_key_number(fp, "sigma_m", exact ? NAN : row->sigma_m[c], ", ");
        mc_json_key_number(fp, "share", row->share[c], ", ");
        mc_json_key_number(fp, "lin_mean_m", exact && row->fixed ? row->mean_m[c] : NAN, "}");
    }
    fprintf(fp, "}}");
}

/* Row i's budget at the end as "terms": [...], "all": {...} (null without a budget); the
 * root sum of the EKF's rows left out (not a term). */
static void json_terms(FILE *fp, const mc_modes_out *m, int i, const mc_scene *sc)
{
    mc_predict_row rows[MC_PREDICT_MAX_TERMS + 2]; /* names point into m */
    const size_t nr = budget_rows(m, i, i == ROW_GNSS ? sc : &m->stop_scene, rows);
    const mc_predict_row *all = NULL;
    int first = 1;
    fprintf(fp, "\"terms\": [");
    for (size_t r = 0; r < nr; ++r) {
        if (strcmp(rows[r].label, "all") == 0) {
            all = &rows[r];
        } else if (strcmp(rows[r].label, MC_BUDGET_ROOT_SUM) != 0) {
            fprintf(fp, "%s", first ? "\n    " : ",\n    ");
            json_term(fp, &rows[r], exact_row(i));
            first = 0;
        }
    }
    fprintf(fp, "],\n   \"all\": ");
    if (all != NULL) {
        json_term(fp, all, exact_row(i));
    } else {
        fprintf(fp, "null");
    }
}

/* One row's object of modes --json: its Monte Carlo at the end (ekf_gnss: also since the
 * outage), dominant terms, budget. */
static void json_mode(FILE *fp, const mc_modes_out *m, int i, const mc_scene *sc)
{
    const size_t k = row_end(m, i);
    static const int chans[2] = {MC_CHAN_ALONG, MC_CHAN_CROSS};
    fprintf(fp, "{\"mode\": ");
    mc_json_string(fp, row_mode(i)->name);
    fprintf(fp, ", \"iterations\": %ld, \"channels\": {", mc_acc_count(m->res[i].acc));
    for (int j = 0; j < 2; ++j) {
        const double s = mc_acc_sigma(m->res[i].acc, k, (size_t)chans[j]);
        fprintf(fp, "%s\"%s\": {", j == 0 ? "" : ", ", mc_chan_names[chans[j]]);
        mc_json_key_number(fp, "sigma_m", s, ", ");
        mc_json_key_number(fp, "3sigma_m", 3.0 * s, ", ");
        mc_json_key_number(
            fp, "since_outage_sigma_m",
            i == ROW_GNSS ? mc_acc_sigma(m->res[i].acc, k, MC_N_CHAN + MC_GNSS_X_REL + (size_t)j)
                          : NAN,
            ", \"dominant\": ");
        const char *d = dominant(m, i, sc, chans[j]);
        if (strcmp(d, "-") == 0 || d[0] == '(') {
            fprintf(fp, "null}");
        } else {
            mc_json_string(fp, d);
            fprintf(fp, "}");
        }
    }
    const int has_budget = exact_row(i) ? m->have_pred[i] : m->have_ekf_budget;
    fprintf(fp, "},\n   \"budget\": %s, ",
            !has_budget    ? "null"
            : exact_row(i) ? "\"exact\""
                           : "\"monte_carlo\"");
    mc_json_key_number(
        fp, "nees_h_mean",
        i == ROW_EKF ? mc_acc_mean(m->res[i].acc, k, MC_N_CHAN + MC_EKF_X_NEES) : NAN, ", ");
    json_terms(fp, m, i, sc);
    fprintf(fp, "}");
}

/* modes --json (doc/output.md): the table's numbers, each row's budget and the directory. */
void mc_modes_print_json(FILE *fp, const mc_run_cfg *cfg, const mc_modes_out *m, const char *dir)
{
    const traj *tr = m->tr[0];
    fprintf(fp, "{\"scene\": ");
    mc_json_string(fp, cfg->scene->name);
    fprintf(fp, ", \"iterations\": %ld, \"seed\": %llu, ", mc_acc_count(m->res[0].acc),
            (unsigned long long)cfg->seed);
    mc_json_key_number(fp, "t_s", tr->t_s[tr->n - 1] - tr->t_s[0], ",\n \"modes\": [");
    for (int i = 0; i < m->n_rows; ++i) {
        fprintf(fp, "%s", i == 0 ? "\n  " : ",\n  ");
        json_mode(fp, m, i, cfg->scene);
    }
    fprintf(fp, "],\n \"ekf_gnss_omitted\": ");
    if (m->gnss_omitted != NULL) {
        mc_json_string(fp, m->gnss_omitted);
    } else {
        fprintf(fp, "null");
    }
    fprintf(fp, ",\n \"output_dir\": ");
    if (dir != NULL) {
        mc_json_string(fp, dir);
    } else {
        fprintf(fp, "null");
    }
    fprintf(fp, "}\n");
}

/* The EKF's budget (mc_budget.h) of the stop's scene in mode ekf, iterations per Monte Carlo. */
static ins_status run_ekf_budget(const mc_run_cfg *cfg, long iterations, mc_modes_out *m,
                                 ins_err *e)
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

long mc_modes_ekf_budget_iterations(long iterations)
{
    return iterations < MC_MODES_EKF_BUDGET_ITERATIONS ? iterations
                                                       : MC_MODES_EKF_BUDGET_ITERATIONS;
}

ins_status mc_modes_prepare(const mc_scene *scene, const traj *tr, mc_modes_out *m, ins_err *e)
{
    m->stop_scene = *scene;
    m->n_rows = N_MODES;
    for (int i = 0; i < N_ROWS; ++i) {
        m->tr[i] = tr;
    }
    if (scene->nav_mode != MC_NAV_EKF_GNSS) {
        m->gnss_omitted = "the scene has no gnss: section (a receiver and outage_s: the fused "
                          "filter's drive before the stop, doc/gnss.md)";
        return INS_OK;
    }
    ins_status st = mc_load_stop(scene, tr, &m->stop_tr, &m->stop_nav, e);
    if (st != INS_OK) {
        return st;
    }
    m->stop_scene.nav_mode = mc_mode_ekf.id; /* its odometry: and ekf: tuning, no 20 Hz P */
    m->stop_scene.gnss.on = 0;
    for (int i = 0; i < N_MODES; ++i) {
        m->tr[i] = m->stop_tr;
    }
    m->n_rows = N_ROWS;
    if (!(mc_mode_flags(row_mode(ROW_GNSS), scene) & MC_MODE_COVARIANCE)) {
        m->gnss_no_exact = "gnss.stop: dead_reckoning (the covariance analysis does not model "
                           "the dead-reckoned stop)";
    }
    return INS_OK;
}

/* Row i's run: the modes on the stop's scene and trajectory, ekf_gnss on cfg's (the drive). */
static mc_run_cfg row_cfg(const mc_run_cfg *cfg, const mc_modes_out *m, int i)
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

/* 1 once stop's should_stop says so (NULL: never). */
static int stopped(const mc_run_resume *stop)
{
    return stop->should_stop != NULL && stop->should_stop(stop->stop_ctx);
}

ins_status mc_modes_run(const mc_run_cfg *cfg, long ekf_budget_iterations,
                        const mc_run_resume *stop, mc_modes_out *m, int *done, ins_err *e)
{
    const mc_run_resume none = {0};
    if (stop == NULL) {
        stop = &none;
    }
    ins_status st = INS_OK;
    *done = 0;
    for (int i = 0; i < m->n_rows && st == INS_OK && !stopped(stop); ++i) {
        const mc_run_cfg mode_cfg = row_cfg(cfg, m, i);
        st = mc_run_resumable(&mode_cfg, stop, &m->res[i], e);
        *done += st == INS_OK && !m->res[i].interrupted;
    }
    if (st == INS_OK && ekf_budget_iterations > 0 && !stopped(stop)) {
        const mc_run_cfg ekf_cfg = row_cfg(cfg, m, ROW_EKF);
        st = run_ekf_budget(&ekf_cfg, ekf_budget_iterations, m, e);
    }
    for (int i = 0; i < m->n_rows && st == INS_OK && !stopped(stop); ++i) {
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

ins_status mc_modes_write(const char *dir, const mc_run_cfg *cfg, const mc_modes_out *m, ins_err *e)
{
    ins_status st = write_curves(dir, m, e);
    if (st == INS_OK) {
        st = write_budgets(dir, cfg->scene, m, e);
    }
    if (st == INS_OK) {
        st = write_meta(dir, cfg, e);
    }
    return st;
}

void mc_modes_free(mc_modes_out *m)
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
