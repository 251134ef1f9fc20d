/* mc_budget.c - the error budget: a Monte Carlo per term beside the prediction (see mc_budget.h).
 */
#include "mc_budget.h"
#include "mc_mode.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ins_units.h"
#include "ins_outfile.h"
#include "mc_budget_ckpt.h"
#include "mc_json.h"
#include "mc_report.h"

#define CI_LEVEL 0.95

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---- Monte Carlo per term ---- */

/* Checkpoint context: records the σ after each tenth of the iterations. */
typedef struct conv_ctx {
    mc_convergence *conv;
    long iterations;
    double t0_s;
    int next;           /* next tenth to record */
    size_t k_final;     /* the final sample */
    mc_budget_ckpt *ck; /* NULL: no checkpoints (else ck->dir is set) */
    const mc_budget *b; /* the budget, for the checkpoint's index */
    size_t row;         /* the configuration running */
} conv_ctx;

static long tenth_threshold(long iterations, int i)
{
    return (iterations * (i + 1) + MC_BUDGET_TENTHS - 1) / MC_BUDGET_TENTHS;
}

static void conv_record(conv_ctx *c, const mc_acc *acc, long count)
{
    const size_t k = c->k_final;
    while (c->next < MC_BUDGET_TENTHS && count >= tenth_threshold(c->iterations, c->next)) {
        const int i = c->next++;
        c->conv->iterations[i] = count;
        c->conv->wall_s[i] = now_s() - c->t0_s;
        for (int ch = 0; ch < MC_N_CHAN; ++ch) {
            const double s = mc_acc_sigma(acc, k, (size_t)ch);
            double lo, hi;
            mc_sigma_ci(s, count, CI_LEVEL, &lo, &hi);
            c->conv->sigma_m[i][ch] = s;
            c->conv->ci_half_m[i][ch] = 0.5 * (hi - lo);
        }
    }
}

static ins_status conv_checkpoint(void *vctx, const mc_acc *total, long blocks, ins_err *err)
{
    (void)blocks;
    (void)err;
    conv_ctx *c = vctx;
    conv_record(c, total, mc_acc_count(total));
    mc_budget_ckpt *ck = c->ck;
    if (ck != NULL) { /* at the last whole block, on a stop and after checkpoint_s */
        const int stop = ck->should_stop != NULL && ck->should_stop(ck->stop_ctx);
        if (stop || blocks == c->iterations / MC_BLOCK_ITERATIONS ||
            now_s() - ck->t_last_s >= ck->checkpoint_s) {
            mc_budget_ckpt_save(ck, c->b, c->row, c->next, c->iterations, total, blocks);
            ck->t_last_s = now_s();
        }
    }
    return INS_OK;
}

/* A resumed configuration: its checkpointed statistics and convergence into rs and cc. */
static ins_status resume_row(conv_ctx *cc, mc_run_resume *rs, mc_acc **start, ins_err *err)
{
    const mc_budget_ckpt *ck = cc->ck;
    if (ck == NULL || ck->saved == NULL || cc->row >= ck->saved->n_rows) {
        return INS_OK;
    }
    ins_status st = mc_budget_ckpt_load_row(ck, cc->row, start, err);
    if (st == INS_OK) {
        const mc_budget_saved_row *sr = &ck->saved->rows[cc->row];
        *cc->conv = sr->conv;
        cc->next = sr->tenths;
        rs->start_acc = *start;
        rs->start_block = sr->blocks;
    }
    return st;
}

static ins_status run_row(const mc_run_cfg *base, const mc_scene *sc, mc_budget_row *row,
                          conv_ctx *cc, ins_err *err)
{
    mc_run_cfg cfg = *base;
    cfg.scene = sc;
    if (!(mc_mode_of(sc->nav_mode)->flags & MC_MODE_BUDGET_TENTHS)) {
        /* no checkpoints (cmd_budget runs such a budget without them): the convergence
         * holds the final tenth only */
        cc->next = MC_BUDGET_TENTHS - 1;
        ins_status st = mc_run_resumable(&cfg, NULL, &row->res, err);
        if (st == INS_OK) {
            conv_record(cc, row->res.acc, row->res.iterations);
        }
        return st;
    }
    mc_run_resume rs;
    memset(&rs, 0, sizeof rs);
    rs.checkpoint = conv_checkpoint;
    rs.checkpoint_ctx = cc;
    mc_acc *start = NULL;
    ins_status st = resume_row(cc, &rs, &start, err);
    if (st == INS_OK && cc->ck != NULL) {
        rs.should_stop = cc->ck->should_stop;
        rs.stop_ctx = cc->ck->stop_ctx;
    }
    if (st == INS_OK) {
        st = mc_run_resumable(&cfg, &rs, &row->res, err);
    }
    mc_acc_free(start);
    if (st == INS_OK) {
        conv_record(cc, row->res.acc, row->res.iterations);
    }
    return st;
}

void mc_budget_free(mc_budget *b)
{
    if (b == NULL) {
        return;
    }
    for (size_t i = 0; i < b->n_rows; ++i) {
        mc_result_free(&b->rows[i].res);
    }
    b->n_rows = 0;
    mc_predict_free(&b->pred);
}

ins_status mc_budget_predict(const mc_run_cfg *cfg, mc_budget *b, ins_err *err)
{
    memset(b, 0, sizeof *b);
    ins_status st = mc_run_check(cfg, err);
    if (st == INS_OK && !(mc_mode_of_cfg(cfg)->flags & MC_MODE_LINEAR)) {
        b->ekf = 1; /* a filter is not linear in its inputs' errors: the terms, no prediction */
        st = mc_predict_none(cfg->scene, cfg->tr, &b->pred, err);
    } else if (st == INS_OK) {
        st = mc_predict_run(cfg->scene, cfg->tr, &b->pred, err);
    }
    if (st == INS_ERR_NUMERIC) {
        /* the Euler tangent fails (singularity) where another mechanism may not:
         * run the Monte Carlos without exact predictions */
        snprintf(b->note, sizeof b->note, "strapsim: note: no exact linear prediction: %.*s\n",
                 (int)sizeof b->note - 64, err ? err->msg : "");
        st = mc_predict_none(cfg->scene, cfg->tr, &b->pred, err);
    }
    if (st != INS_OK) {
        mc_budget_free(b);
    }
    return st;
}

ins_status mc_budget_run(const mc_run_cfg *cfg, mc_budget *b, ins_err *err)
{
    ins_status st = mc_budget_predict(cfg, b, err);
    return st == INS_OK ? mc_budget_monte_carlo(cfg, b, err) : st;
}

ins_status mc_budget_monte_carlo(const mc_run_cfg *cfg, mc_budget *b, ins_err *err)
{
    return mc_budget_monte_carlo_ckpt(cfg, b, NULL, err);
}

/* A resume's checkpoint against the budget now: configurations and iterations. */
static ins_status resume_fits(const mc_run_cfg *cfg, const mc_budget *b, const mc_budget_ckpt *ck,
                              ins_err *err)
{
    const mc_budget_saved *s = ck != NULL ? ck->saved : NULL;
    if (s == NULL) {
        return INS_OK;
    }
    if (s->configurations != b->pred.n_terms + 1 || s->iterations != cfg->iterations) {
        ins_err_set(err,
                    "%s/%s: a budget of %zu configurations x %ld iterations (expected %zu x %ld: "
                    "the same scene, --set and --iterations)",
                    ck->dir, MC_BUDGET_CKPT_FILE, s->configurations, s->iterations,
                    b->pred.n_terms + 1, cfg->iterations);
        return INS_ERR_INPUT;
    }
    return INS_OK;
}

ins_status mc_budget_monte_carlo_ckpt(const mc_run_cfg *cfg, mc_budget *b, mc_budget_ckpt *ck,
                                      ins_err *err)
{
    ins_status st = resume_fits(cfg, b, ck, err);
    const double t0 = now_s();
    if (ck != NULL) {
        ck->status = INS_OK;
        for (size_t i = 0; ck->saved != NULL && i < ck->saved->n_rows; ++i) {
            ck->row_blocks[i] = ck->saved->rows[i].blocks;
        }
    }
    for (size_t i = 0; i <= b->pred.n_terms && st == INS_OK && !b->interrupted; ++i) {
        mc_budget_row *row = &b->rows[b->n_rows];
        memset(row, 0, sizeof *row);
        row->all = (i == b->pred.n_terms);
        row->term = i;
        mc_scene single;
        if (!row->all) {
            mc_predict_single_scene(cfg->scene, &b->pred.terms[i], &single);
        }
        char label[80]; /* the progress line says which configuration runs */
        snprintf(label, sizeof label, "budget %zu/%zu %s", i + 1, b->pred.n_terms + 1,
                 row->all ? "all terms" : b->pred.terms[i].name);
        mc_run_cfg row_cfg = *cfg;
        row_cfg.progress_label = label;
        if (b->ekf && row_cfg.navigator_scene == NULL) {
            row_cfg.navigator_scene = cfg->scene; /* tuned for every source, whichever is on */
        }
        conv_ctx cc = {&row->conv, row_cfg.iterations, now_s(), 0, cfg->tr->n - 1, ck, b, i};
        if (ck != NULL) {
            ck->t_last_s = -INFINITY; /* a configuration's first block checkpoints at once */
        }
        st = run_row(&row_cfg, row->all ? cfg->scene : &single, row, &cc, err);
        if (st == INS_OK && row->res.interrupted) {
            mc_result_free(&row->res);
            b->interrupted = 1;
        } else if (st == INS_OK) {
            b->n_rows++;
        }
    }
    b->wall_s = now_s() - t0;
    if (st != INS_OK) {
        mc_budget_free(b);
    }
    return st;
}

/* ---- reports ---- */

/* Final-time figures of one row and channel. */
typedef struct row_final {
    double sigma, lo, hi, lin, cf, share;
} row_final;

static const char *row_name(const mc_budget *b, const mc_budget_row *r)
{
    return r->all ? "all" : b->pred.terms[r->term].name;
}

static const char *row_label(const mc_budget *b, const mc_budget_row *r)
{
    return r->all ? "all" : b->pred.terms[r->term].label;
}

double mc_budget_row_sum_var(const mc_budget *b, size_t k, int c)
{
    double sum = 0.0;
    for (size_t i = 0; i + 1 < b->n_rows; ++i) {
        const double s = mc_acc_sigma(b->rows[i].res.acc, k, (size_t)c);
        sum += s * s;
    }
    return b->n_rows > 1 ? sum : NAN;
}

/* Exact linear variance of a row at sample k (all: the sum over terms). */
static double row_lin_var(const mc_predict *p, const mc_budget_row *r, size_t k, int c)
{
    if (!r->all) {
        return mc_predict_var(p, r->term, k, c);
    }
    const double s = mc_predict_sigma_total(p, k, c);
    return s * s;
}

/*
 * Share of the total variance: the exact linear variance over the sum of
 * all terms' when every term has a prediction, else the Monte-Carlo
 * variance of the term over that of the all-terms run.
 */
static double row_share(const mc_budget *b, const mc_budget_row *r, size_t k, int c)
{
    if (b->ekf) { /* of the sum of the rows' variances (all: the non-additivity, squared) */
        const double sum = mc_budget_row_sum_var(b, k, c);
        const double s = mc_acc_sigma(r->res.acc, k, (size_t)c);
        return sum > 0.0 ? s * s / sum : NAN;
    }
    const double tot = row_lin_var(&b->pred, &b->rows[b->n_rows - 1], k, c);
    if (isfinite(tot)) {
        return tot > 0.0 ? row_lin_var(&b->pred, r, k, c) / tot : NAN;
    }
    const double s = mc_acc_sigma(r->res.acc, k, (size_t)c);
    const double sa = mc_acc_sigma(b->rows[b->n_rows - 1].res.acc, k, (size_t)c);
    return sa > 0.0 ? s * s / (sa * sa) : NAN;
}

static row_final final_of(const mc_budget *b, const mc_budget_row *r, const mc_scene *sc,
                          const traj *tr, int c)
{
    row_final f;
    const size_t k = tr->n - 1;
    f.sigma = mc_acc_sigma(r->res.acc, k, (size_t)c);
    mc_sigma_ci(f.sigma, r->res.iterations, CI_LEVEL, &f.lo, &f.hi);
    f.lin = sqrt(row_lin_var(&b->pred, r, k, c));
    double cf[MC_N_CHAN];
    mc_scene single;
    if (!r->all) {
        mc_predict_single_scene(sc, &b->pred.terms[r->term], &single);
    }
    mc_report_mode_closed_form(r->all ? sc : &single, tr, k, cf);
    const mc_predict_term *t = r->all ? NULL : &b->pred.terms[r->term];
    f.cf = (t == NULL || t->kind == NULL || mc_report_has_closed_form(t->kind, t->sensor, t->axis))
               ? cf[c]
               : NAN;
    if (b->ekf) {
        f.cf = NAN; /* the closed forms are free inertial's */
    }
    f.share = row_share(b, r, k, c);
    return f;
}

/* Row order of the table, budget.csv and the JSON: by share of the cross-track variance,
 * largest first (ties by term order), "all" last. */
typedef struct sort_item {
    size_t row;
    double key;
} sort_item;

static int by_key_desc(const void *a, const void *b)
{
    const sort_item *x = a, *y = b;
    if (x->key != y->key) {
        return (x->key < y->key) - (x->key > y->key);
    }
    return (x->row > y->row) - (x->row < y->row);
}

/* order[0 .. n_rows): the rows in that order. */
static void share_order(const mc_budget *b, const traj *tr, size_t *order)
{
    sort_item items[MC_PREDICT_MAX_TERMS + 1];
    const size_t n_terms = b->n_rows - 1;
    for (size_t i = 0; i < n_terms; ++i) {
        items[i] = (sort_item){i, row_share(b, &b->rows[i], tr->n - 1, MC_CHAN_CROSS)};
        if (!isfinite(items[i].key)) {
            items[i].key = -1.0;
        }
    }
    qsort(items, n_terms, sizeof items[0], by_key_desc);
    for (size_t i = 0; i < n_terms; ++i) {
        order[i] = items[i].row;
    }
    order[n_terms] = n_terms;
}

/* The ekf budget's root sum of the rows in budget.csv: 1σ and 3σ, no CI, exact, closed form
 * or share (empty). */
static void write_root_sum_csv(ins_outfile *o, const mc_budget *b, const traj *tr)
{
    const size_t k = tr->n - 1;
    ins_outfile_printf(o, "%s,%.10g,%ld", MC_BUDGET_ROOT_SUM, tr->t_s[k] - tr->t_s[0],
                       b->rows[b->n_rows - 1].res.iterations);
    for (int c = 0; c < MC_N_CHAN; ++c) {
        const double s = sqrt(mc_budget_row_sum_var(b, k, c));
        ins_outfile_printf(o, ",%.10g,,,%.10g,,,,,", s, 3 * s);
    }
    ins_outfile_printf(o, "\n");
}

static void write_budget_csv(ins_outfile *o, const mc_budget *b, const mc_scene *sc, const traj *tr)
{
    ins_outfile_printf(o, "term,t_s,iterations");
    for (int c = 0; c < MC_N_CHAN; ++c) {
        const char *nm = mc_chan_names[c];
        ins_outfile_printf(o,
                           ",%s_sigma_m,%s_sigma_ci95_lo_m,%s_sigma_ci95_hi_m,%s_3sigma_m,"
                           "%s_3sigma_ci95_lo_m,%s_3sigma_ci95_hi_m,%s_lin_sigma_m,%s_cf_sigma_m,"
                           "%s_share",
                           nm, nm, nm, nm, nm, nm, nm, nm, nm);
    }
    ins_outfile_printf(o, "\n");
    size_t order[MC_PREDICT_MAX_TERMS + 1];
    share_order(b, tr, order);
    for (size_t i = 0; i < b->n_rows; ++i) {
        const mc_budget_row *r = &b->rows[order[i]];
        if (b->ekf && r->all) {
            write_root_sum_csv(o, b, tr);
        }
        ins_outfile_printf(o, "%s,%.10g,%ld", row_label(b, r), tr->t_s[tr->n - 1] - tr->t_s[0],
                           r->res.iterations);
        for (int c = 0; c < MC_N_CHAN; ++c) {
            const row_final f = final_of(b, r, sc, tr, c);
            ins_outfile_printf(o, ",%.10g,%.10g,%.10g,%.10g,%.10g,%.10g", f.sigma, f.lo, f.hi,
                               3 * f.sigma, 3 * f.lo, 3 * f.hi);
            /* NaN: no exact prediction, closed form or share for this term (empty) */
            ins_outfile_optional(o, ",", "%.10g", f.lin);
            ins_outfile_optional(o, ",", "%.10g", f.cf);
            ins_outfile_optional(o, ",", "%.6g", f.share);
        }
        ins_outfile_printf(o, "\n");
    }
}

static void write_budget_vs_time(ins_outfile *o, const mc_budget *b, const mc_scene *sc,
                                 const traj *tr)
{
    (void)sc;
    ins_outfile_printf(o, "term,t_s");
    for (int c = 0; c < MC_N_CHAN; ++c) {
        ins_outfile_printf(o, ",%s_sigma_m,%s_lin_sigma_m", mc_chan_names[c], mc_chan_names[c]);
    }
    ins_outfile_printf(o, "\n");
    for (size_t i = 0; i < b->n_rows; ++i) {
        const mc_budget_row *r = &b->rows[i];
        for (size_t k = 0; b->ekf && r->all && k < tr->n; ++k) { /* the root sum of the rows */
            ins_outfile_printf(o, "%s,%.10g", MC_BUDGET_ROOT_SUM, tr->t_s[k] - tr->t_s[0]);
            for (int c = 0; c < MC_N_CHAN; ++c) {
                ins_outfile_printf(o, ",%.10g,", sqrt(mc_budget_row_sum_var(b, k, c)));
            }
            ins_outfile_printf(o, "\n");
        }
        for (size_t k = 0; k < tr->n; ++k) {
            ins_outfile_printf(o, "%s,%.10g", row_label(b, r), tr->t_s[k] - tr->t_s[0]);
            for (int c = 0; c < MC_N_CHAN; ++c) {
                ins_outfile_printf(o, ",%.10g", mc_acc_sigma(r->res.acc, k, (size_t)c));
                ins_outfile_optional(o, ",", "%.10g", sqrt(row_lin_var(&b->pred, r, k, c)));
            }
            ins_outfile_printf(o, "\n");
        }
    }
}

static void write_convergence(ins_outfile *o, const mc_budget *b, const mc_scene *sc,
                              const traj *tr)
{
    (void)sc;
    ins_outfile_printf(o, "term,t_s,fraction,iterations,wall_s");
    for (int c = 0; c < MC_N_CHAN; ++c) {
        ins_outfile_printf(o, ",%s_sigma_m,%s_ci95_half_m,%s_lin_sigma_m", mc_chan_names[c],
                           mc_chan_names[c], mc_chan_names[c]);
    }
    ins_outfile_printf(o, "\n");
    for (size_t i = 0; i < b->n_rows; ++i) {
        const mc_budget_row *r = &b->rows[i];
        for (int t = 0; t < MC_BUDGET_TENTHS; ++t) {
            ins_outfile_printf(o, "%s,%.10g,%.1f,%ld,%.4f", row_label(b, r),
                               tr->t_s[tr->n - 1] - tr->t_s[0], (t + 1) / 10.0,
                               r->conv.iterations[t], r->conv.wall_s[t]);
            for (int c = 0; c < MC_N_CHAN; ++c) {
                ins_outfile_printf(o, ",%.10g,%.10g", r->conv.sigma_m[t][c],
                                   r->conv.ci_half_m[t][c]);
                ins_outfile_optional(o, ",", "%.10g", sqrt(row_lin_var(&b->pred, r, tr->n - 1, c)));
            }
            ins_outfile_printf(o, "\n");
        }
    }
}

typedef struct budget_file {
    const char *name;
    unsigned bit;
    void (*write)(ins_outfile *o, const mc_budget *b, const mc_scene *sc, const traj *tr);
} budget_file;

static const budget_file budget_files[] = {
    {"budget.csv", MC_OUT_BUDGET, write_budget_csv},
    {"budget_vs_time.csv", MC_OUT_BUDGET_VS_TIME, write_budget_vs_time},
    {"convergence.csv", MC_OUT_CONVERGENCE, write_convergence},
};
#define N_BUDGET_FILES (sizeof budget_files / sizeof budget_files[0])

ins_status mc_budget_write(const char *dir, const mc_budget *b, const mc_scene *scene,
                           const traj *tr, ins_err *err)
{
    unsigned want = scene->outputs & (MC_OUT_BUDGET | MC_OUT_BUDGET_VS_TIME | MC_OUT_CONVERGENCE);
    if (want == 0) {
        want = MC_OUT_BUDGET | MC_OUT_BUDGET_VS_TIME | MC_OUT_CONVERGENCE;
    }
    ins_status st = ins_outfile_mkdir_p(dir, err);
    ins_outfile outs[N_BUDGET_FILES];
    size_t n_open = 0;
    for (size_t i = 0; i < N_BUDGET_FILES && st == INS_OK; ++i) {
        if ((want & budget_files[i].bit) == 0) {
            continue;
        }
        st = ins_outfile_open(&outs[n_open], dir, budget_files[i].name, err);
        if (st == INS_OK) {
            budget_files[i].write(&outs[n_open], b, scene, tr);
            st = ins_outfile_close(&outs[n_open], err);
            ++n_open;
        }
    }
    for (size_t i = 0; i < n_open && st == INS_OK; ++i) {
        st = ins_outfile_commit(&outs[i], err);
    }
    for (size_t i = 0; i < n_open; ++i) {
        ins_outfile_discard(&outs[i]);
    }
    if (st == INS_OK) { /* run.json: the scene behind the files (and the figures' titles) */
        const char *names[N_BUDGET_FILES + 1] = {NULL};
        for (size_t i = 0, k = 0; i < N_BUDGET_FILES; ++i) {
            if (want & budget_files[i].bit) {
                names[k++] = budget_files[i].name;
            }
        }
        const mc_report_meta m = {.command = "budget",
                                  .scene = scene,
                                  .iterations = b->rows[b->n_rows - 1].res.iterations,
                                  .seed = scene->seed,
                                  .files = names};
        st = mc_report_write_meta(dir, &m, err);
    }
    return st;
}

static void print_num(FILE *out, double v, int width)
{
    if (isfinite(v)) {
        fprintf(out, " %*.4f", width, v);
    } else {
        fprintf(out, " %*s", width, "-");
    }
}

/* The all-terms run's cross-track σ after each tenth of the iterations. */
static void print_convergence(FILE *out, const mc_budget_row *all, const traj *tr, int aided)
{
    fprintf(out, "convergence of all terms, cross-track 1 sigma at t = %.3f s (m):\n ",
            tr->t_s[tr->n - 1] - tr->t_s[0]);
    for (int t = 0; t < MC_BUDGET_TENTHS; ++t) {
        if (aided && all->conv.iterations[t] == 0) {
            continue; /* a mode without MC_MODE_BUDGET_TENTHS records the last tenth only */
        }
        fprintf(out, " %ld: %.4f+-%.4f (%.1f s)%s", all->conv.iterations[t],
                all->conv.sigma_m[t][MC_CHAN_CROSS], all->conv.ci_half_m[t][MC_CHAN_CROSS],
                all->conv.wall_s[t], (t % 5 == 4 && t + 1 < MC_BUDGET_TENTHS) ? "\n " : "");
    }
    fprintf(out, "\n");
}

/* One row's mean: Monte Carlo ± its standard error, and the exact one. */
static void print_mean_row(FILE *out, const char *name, const mc_result *res, double exact_cross,
                           double exact_along, size_t k)
{
    const double rn = sqrt((double)(res->iterations > 0 ? res->iterations : 1));
    fprintf(out, "  %-16s", name);
    const int chans[2] = {MC_CHAN_CROSS, MC_CHAN_ALONG};
    const double exact[2] = {exact_cross, exact_along};
    for (int j = 0; j < 2; ++j) {
        const size_t c = (size_t)chans[j];
        print_num(out, mc_acc_mean(res->acc, k, c), 9);
        fprintf(out, " +-%8.2g", mc_acc_sigma(res->acc, k, c) / rn);
        print_num(out, exact[j], 9);
        fprintf(out, j == 0 ? " |" : "\n");
    }
}

/* With fixed terms (they move the mean, not σ): their mean error, MC against exact. */
static void print_means(FILE *out, const mc_budget *b, const traj *tr)
{
    if (!mc_predict_any_fixed(&b->pred)) {
        return;
    }
    const size_t k = tr->n - 1;
    fprintf(out, "mean error at t = %.3f s (m), fixed terms and all (MC +- standard error):\n",
            tr->t_s[k] - tr->t_s[0]);
    fprintf(out, "  %-16s %9s %10s %9s | %9s %10s %9s\n", "term", "cross MC", "SE", "exact",
            "along MC", "SE", "exact");
    for (size_t i = 0; i + 1 < b->n_rows; ++i) {
        const mc_budget_row *r = &b->rows[i];
        if (mc_predict_term_fixed(&b->pred.terms[r->term])) {
            print_mean_row(out, row_name(b, r), &r->res,
                           mc_predict_mean(&b->pred, r->term, k, MC_CHAN_CROSS),
                           mc_predict_mean(&b->pred, r->term, k, MC_CHAN_ALONG), k);
        }
    }
    const mc_budget_row *all = &b->rows[b->n_rows - 1];
    print_mean_row(out, "all", &all->res, mc_predict_mean_total(&b->pred, k, MC_CHAN_CROSS),
                   mc_predict_mean_total(&b->pred, k, MC_CHAN_ALONG), k);
}

/* The ekf budget's root sum of the rows as a table row (no CI, exact, closed form, share). */
static void print_root_sum_row(FILE *out, const mc_budget *b, const traj *tr)
{
    const size_t k = tr->n - 1;
    fprintf(out, "  %-16s", "root sum");
    print_num(out, sqrt(mc_budget_row_sum_var(b, k, MC_CHAN_CROSS)), 8);
    fprintf(out, " %21s %8s %8s %6s |", "", "-", "-", "-");
    print_num(out, sqrt(mc_budget_row_sum_var(b, k, MC_CHAN_ALONG)), 8);
    fprintf(out, " %8s %8s %6s\n", "-", "-", "-");
}

/* The ekf budget: the all-sources Monte Carlo over the root sum of the rows, and the legend. */
static void print_ekf_ratio(FILE *out, const mc_budget *b, const traj *tr)
{
    const size_t k = tr->n - 1;
    const mc_acc *all = b->rows[b->n_rows - 1].res.acc;
    fprintf(out, "ekf: all sources / root sum of the rows at t = %.3f s:", tr->t_s[k] - tr->t_s[0]);
    static const int chans[3] = {MC_CHAN_ALONG, MC_CHAN_CROSS, MC_CHAN_DOWN};
    for (int j = 0; j < 3; ++j) {
        const double rs = sqrt(mc_budget_row_sum_var(b, k, chans[j]));
        const double sa = mc_acc_sigma(all, k, (size_t)chans[j]);
        fprintf(out, " %s %.4f / %.4f = ", mc_chan_names[chans[j]], sa, rs);
        if (rs > 0.0) {
            fprintf(out, "%.3f%s", sa / rs, j < 2 ? "," : "\n");
        } else {
            fprintf(out, "-%s", j < 2 ? "," : "\n");
        }
    }
    fprintf(out, "MC: sample 1 sigma with its 95%% chi-square interval, one Monte Carlo per source "
                 "with the filter tuned\nfor all (doc/ekf.md \"Budget\"); no exact or closed form: "
                 "the filter is not linear in its inputs' errors,\nso the rows need not add up; "
                 "share: of the sum of the rows' variances (all: its variance over that sum)\n");
}

void mc_budget_print(FILE *out, const mc_budget *b, const mc_scene *sc, const traj *tr)
{
    const mc_budget_row *all = &b->rows[b->n_rows - 1];
    if (b->ekf) {
        fprintf(out,
                "%s: ekf error budget, %zu sources, %ld iterations each, seed %llu; Monte Carlo "
                "%.2f s\n",
                sc->name, b->pred.n_terms, all->res.iterations, (unsigned long long)sc->seed,
                b->wall_s);
    } else {
        fprintf(out,
                "%s: error budget, %zu terms, %ld iterations each, seed %llu; Monte Carlo %.2f s, "
                "exact linear prediction %.3f s\n",
                sc->name, b->pred.n_terms, all->res.iterations, (unsigned long long)sc->seed,
                b->wall_s, b->pred.wall_s);
    }
    fprintf(out, "1 sigma at t = %.3f s (m), sorted by share of the cross-track variance:\n",
            tr->t_s[tr->n - 1] - tr->t_s[0]);
    fprintf(out, "  %-16s %8s %21s %8s %8s %6s | %8s %8s %8s %6s\n", "term", "cross MC", "95% CI",
            "exact", "closed", "share", "along MC", "exact", "closed", "share");
    size_t order[MC_PREDICT_MAX_TERMS + 1];
    share_order(b, tr, order);
    for (size_t j = 0; j < b->n_rows; ++j) {
        const mc_budget_row *r = &b->rows[order[j]];
        if (b->ekf && r->all) {
            print_root_sum_row(out, b, tr);
        }
        const row_final c = final_of(b, r, sc, tr, MC_CHAN_CROSS);
        const row_final a = final_of(b, r, sc, tr, MC_CHAN_ALONG);
        fprintf(out, "  %-16s", row_name(b, r));
        print_num(out, c.sigma, 8);
        fprintf(out, " [%8.4f, %8.4f]", c.lo, c.hi);
        print_num(out, c.lin, 8);
        print_num(out, c.cf, 8);
        print_num(out, c.share, 6);
        fprintf(out, " |");
        print_num(out, a.sigma, 8);
        print_num(out, a.lin, 8);
        print_num(out, a.cf, 8);
        print_num(out, a.share, 6);
        fprintf(out, "\n");
    }
    print_convergence(out, all, tr, !(mc_mode_of(sc->nav_mode)->flags & MC_MODE_BUDGET_TENTHS));
    print_means(out, b, tr);
    if (b->ekf) {
        print_ekf_ratio(out, b, tr);
        return;
    }
    const int dr = sc->nav_mode == MC_NAV_DEAD_RECKONING;
    fprintf(out,
            "MC: sample 1 sigma with its 95%% chi-square interval; exact: linearised "
            "%s along the trajectory (ins_linear.h);\nclosed: %s; share: of the exact total "
            "variance (of the\nMonte-Carlo all-terms variance when a term has no exact "
            "prediction)\n",
            dr ? "dead reckoning" : "mechanism",
            dr ? "dead reckoning's (doc/odometry.md \"The closed-form column\": straight path, "
                 "slip neglected)"
               : "seed eqs 2.22/2.23 (level vehicle, gravity coupling only)");
}

void mc_budget_print_json(FILE *out, const mc_budget *b, const mc_scene *sc, const traj *tr)
{
    fprintf(out, "{\"scene\": ");
    mc_json_string(out, sc->name);
    fprintf(out, ", ");
    mc_json_key_number(out, "t_s", tr->t_s[tr->n - 1] - tr->t_s[0], ", \"rows\": [");
    size_t order[MC_PREDICT_MAX_TERMS + 1];
    share_order(b, tr, order);
    for (size_t i = 0; i < b->n_rows; ++i) {
        const mc_budget_row *r = &b->rows[order[i]];
        fprintf(out, "%s{\"term\": ", i == 0 ? "\n  " : ",\n  ");
        mc_json_string(out, row_label(b, r));
        fprintf(out, ", \"name\": ");
        mc_json_string(out, row_name(b, r));
        fprintf(out, ", \"iterations\": %ld", r->res.iterations);
        for (int c = 0; c < MC_N_CHAN; ++c) {
            const row_final f = final_of(b, r, sc, tr, c);
            fprintf(out, ", \"%s\": {", mc_chan_names[c]);
            mc_json_key_number(out, "sigma_m", f.sigma, ", ");
            mc_json_key_number(out, "sigma_ci95_lo_m", f.lo, ", ");
            mc_json_key_number(out, "sigma_ci95_hi_m", f.hi, ", ");
            mc_json_key_number(out, "3sigma_m", 3.0 * f.sigma, ", ");
            mc_json_key_number(out, "lin_sigma_m", f.lin, ", ");
            mc_json_key_number(out, "cf_sigma_m", f.cf, ", ");
            mc_json_key_number(out, "share", f.share, "}");
        }
        fprintf(out, "}");
    }
    fprintf(out, "]}\n");
}

/* One Monte-Carlo row as a table row of the prediction's shape (exact, closed form: NaN). */
static mc_predict_row mc_row_of(const mc_budget *b, const mc_budget_row *r, size_t k)
{
    mc_predict_row row;
    row.name = row_name(b, r);
    row.label = row_label(b, r);
    row.fixed = 0;
    for (int c = 0; c < MC_N_CHAN; ++c) {
        row.sigma_m[c] = mc_acc_sigma(r->res.acc, k, (size_t)c);
        row.mean_m[c] = mc_acc_mean(r->res.acc, k, (size_t)c);
        row.share[c] = row_share(b, r, k, c);
        row.cf_sigma_m[c] = NAN;
    }
    return row;
}

size_t mc_budget_mc_rows(const mc_budget *b, const traj *tr, size_t k, mc_predict_row *rows)
{
    if (b->n_rows == 0) {
        return 0;
    }
    size_t order[MC_PREDICT_MAX_TERMS + 1];
    share_order(b, tr, order);
    size_t n = 0;
    for (size_t i = 0; i + 1 < b->n_rows; ++i) {
        rows[n++] = mc_row_of(b, &b->rows[order[i]], k);
    }
    mc_predict_row *rs = &rows[n++];
    memset(rs, 0, sizeof *rs);
    rs->name = "root sum";
    rs->label = MC_BUDGET_ROOT_SUM;
    for (int c = 0; c < MC_N_CHAN; ++c) {
        rs->sigma_m[c] = sqrt(mc_budget_row_sum_var(b, k, c));
        rs->share[c] = NAN;
        rs->cf_sigma_m[c] = NAN;
    }
    rows[n++] = mc_row_of(b, &b->rows[b->n_rows - 1], k);
    return n;
}
