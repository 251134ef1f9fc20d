/*
 * cmd_modes.c - `strapsim modes`: one scene free-inertial, dead-reckoned and EKF-aided
 * (issue 18: which sensor requirement the odometry relaxes and which it tightens;
 * doc/ekf.md, mc_aided.h).
 *
 *   strapsim modes [SCENE] [-n N] [-s SEED] [-t T] [-q] [-o DIR] [--set KEY=VALUE ...]
 */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "ins_outfile.h"
#include "mc_aided.h"
#include "mc_aided_ekf.h"
#include "mc_cli.h"
#include "mc_outdir.h"
#include "mc_predict.h"
#include "mc_report.h"
#include "mc_scene.h"
#include "traj.h"

static const char modes_help[] =
    "usage: strapsim modes [SCENE] [-n N] [-s SEED] [-t T] [-q] [-o DIR] [--plot]\n"
    "                      [--limit-m M] [--set KEY=VALUE ...]\n"
    "      Runs the scene's Monte Carlo three times through the aided driver: free inertial,\n"
    "      dead reckoning and the EKF (wheel speed and non-holonomic constraints), with the\n"
    "      scene's IMU, odometry: and ekf: sections (the scene's own navigation mode does not\n"
    "      matter). Prints 1 sigma and 3 sigma along and cross at the end per mode, with the\n"
    "      dominant term of the exact linear budget (free inertial, dead reckoning) and the\n"
    "      EKF's NEES.\n"
    "\n"
    "options:\n"
    "  -o, --output DIR      write DIR/modes.csv (the sigma(t) curves of the three modes and\n"
    "                        the EKF's own sigma), DIR/modes_budget.csv (the per-term budgets\n"
    "                        at the end) and DIR/run.json; default out/<scene name>_modes\n"
    "  -P, --plot            then draw DIR/modes.png (and .svg, .gp): 3 sigma along and\n"
    "                        cross against time, one colour per mode\n"
    "      --limit-m M       with --plot: a requirement on the 3 sigma error (m), drawn as a\n"
    "                        line\n"
    "  -n, --iterations N    iterations per mode (default: the scene's)\n"
    "  -s, --seed SEED       seed (default: the scene's)\n"
    "  -t, --threads T       worker threads (default: the online cores)\n"
    "  -q, --quiet           no progress lines\n"
    "      --set KEY=VALUE   override a scene key (repeatable)\n"
    "  -h, --help            this text\n"
    "\n"
    "exit status: 0 ok, 2 bad input or usage, 1 other failure\n";

#define MODES_OPT_LIMIT 1000

/* The options of `modes` beyond the shared ones. */
typedef struct modes_args {
    double limit_m; /* --limit-m, 0: none */
} modes_args;

static int modes_opt(void *ctx, int c, const char *arg)
{
    modes_args *a = ctx;
    if (c != MODES_OPT_LIMIT) {
        return MC_CLI_NOT_MINE;
    }
    if (!mc_cli_parse_double(arg, 1e-9, 1e6, &a->limit_m)) {
        return mc_cli_usage_error("modes", "--limit-m expects a length in m, 0 < M <= 1e6");
    }
    return 0;
}

static const struct option modes_opts[] = {MC_CLI_OPT_OUTPUT,
                                           MC_CLI_OPT_ITERATIONS,
                                           MC_CLI_OPT_SEED,
                                           MC_CLI_OPT_THREADS,
                                           MC_CLI_OPT_QUIET,
                                           MC_CLI_OPT_PLOT,
                                           {"limit-m", required_argument, NULL, MODES_OPT_LIMIT},
                                           MC_CLI_OPT_SET,
                                           MC_CLI_OPT_HELP,
                                           MC_CLI_OPT_END};

static const mc_cli_spec modes_spec = {
    .cmd = "modes",
    .help = modes_help,
    .shorts = ":o:n:s:t:qPh",
    .opts = modes_opts,
    .own = modes_opt,
    .min_iterations = 2,
    .positional = "scene",
};

enum { N_MODES = 3 };
static const mc_nav_mode mode_ids[N_MODES] = {MC_NAV_FREE_INERTIAL, MC_NAV_DEAD_RECKONING,
                                              MC_NAV_EKF};

typedef struct modes_out {
    mc_result res[N_MODES];
    mc_predict pred[2]; /* free inertial, dead reckoning */
    int have_pred[2];
} modes_out;

static ins_status write_curves(const char *dir, const traj *tr, const modes_out *m, ins_err *e)
{
    ins_outfile o;
    ins_status st = ins_outfile_open(&o, dir, "modes.csv", e);
    if (st != INS_OK) {
        return st;
    }
    ins_outfile_printf(&o, "t_s");
    for (int i = 0; i < N_MODES; ++i) {
        const char *nm = mc_aided_mode_of(mode_ids[i])->name;
        ins_outfile_printf(&o, ",%s_along_sigma_m,%s_cross_sigma_m", nm, nm);
    }
    ins_outfile_printf(&o, ",ekf_filter_along_sigma_m,ekf_filter_cross_sigma_m\n");
    for (size_t k = 0; k < tr->n; ++k) {
        ins_outfile_printf(&o, "%.6f", tr->t_s[k]);
        for (int i = 0; i < N_MODES; ++i) {
            ins_outfile_printf(&o, ",%.9g,%.9g", mc_acc_sigma(m->res[i].acc, k, MC_CHAN_ALONG),
                               mc_acc_sigma(m->res[i].acc, k, MC_CHAN_CROSS));
        }
        const mc_acc *a = m->res[2].acc;
        ins_outfile_printf(&o, ",%.9g,%.9g\n",
                           sqrt(mc_acc_mean(a, k, MC_N_CHAN + MC_EKF_X_VAR_ALONG)),
                           sqrt(mc_acc_mean(a, k, MC_N_CHAN + MC_EKF_X_VAR_CROSS)));
    }
    return mc_cli_outfile_finish(&o, e);
}

/* one budget row: NaN shares and sigmas become empty fields */
static void budget_row(ins_outfile *o, const char *mode, const char *label, const double *sigma,
                       const double *share)
{
    ins_outfile_printf(o, "%s,%s", mode, label);
    ins_outfile_optional(o, ",", "%.9g", sigma[MC_CHAN_ALONG]);
    ins_outfile_optional(o, ",", "%.9g", sigma[MC_CHAN_CROSS]);
    ins_outfile_optional(o, ",", "%.6f", share != NULL ? share[MC_CHAN_ALONG] : NAN);
    ins_outfile_optional(o, ",", "%.6f", share != NULL ? share[MC_CHAN_CROSS] : NAN);
    ins_outfile_printf(o, "\n");
}

static ins_status write_budgets(const char *dir, const mc_scene *sc, const traj *tr,
                                const modes_out *m, ins_err *e)
{
    ins_outfile o;
    ins_status st = ins_outfile_open(&o, dir, "modes_budget.csv", e);
    if (st != INS_OK) {
        return st;
    }
    ins_outfile_printf(&o, "mode,term,along_sigma_m,cross_sigma_m,along_share,cross_share\n");
    mc_predict_row rows[MC_PREDICT_MAX_TERMS + 1]; /* names point into the predictions */
    for (int i = 0; i < 2; ++i) {
        if (!m->have_pred[i]) {
            continue;
        }
        const size_t nr = mc_predict_rows(&m->pred[i], sc, tr, tr->n - 1, rows);
        for (size_t r = 0; r < nr; ++r) {
            budget_row(&o, mc_aided_mode_of(mode_ids[i])->name, rows[r].label, rows[r].sigma_m,
                       rows[r].share);
        }
    }
    for (int i = 0; i < N_MODES; ++i) { /* the Monte Carlo's totals */
        double s[MC_N_CHAN] = {0};
        s[MC_CHAN_ALONG] = mc_acc_sigma(m->res[i].acc, tr->n - 1, MC_CHAN_ALONG);
        s[MC_CHAN_CROSS] = mc_acc_sigma(m->res[i].acc, tr->n - 1, MC_CHAN_CROSS);
        budget_row(&o, mc_aided_mode_of(mode_ids[i])->name, "all_monte_carlo", s, NULL);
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

/* the term of the largest share of channel chan at the end, or "-" */
static const char *dominant(const mc_predict *p, const mc_scene *sc, const traj *tr, int chan)
{
    mc_predict_row rows[MC_PREDICT_MAX_TERMS + 1]; /* names point into p */
    const size_t nr = mc_predict_rows(p, sc, tr, tr->n - 1, rows);
    const char *best = "-";
    double share = -1.0;
    for (size_t r = 0; r + 1 < nr; ++r) {
        if (isfinite(rows[r].share[chan]) && rows[r].share[chan] > share) {
            share = rows[r].share[chan];
            best = rows[r].name;
        }
    }
    return best;
}

static void print_table(const mc_scene *sc, const traj *tr, const modes_out *m)
{
    const size_t k = tr->n - 1;
    printf("%s: %ld iterations per mode, position error at t = %.3f s (m):\n", sc->name,
           mc_acc_count(m->res[0].acc), tr->t_s[k]);
    printf("  %-15s %9s %9s %9s %9s  %-22s %-22s\n", "mode", "along 1s", "along 3s", "cross 1s",
           "cross 3s", "dominant along", "dominant cross");
    for (int i = 0; i < N_MODES; ++i) {
        const double a = mc_acc_sigma(m->res[i].acc, k, MC_CHAN_ALONG);
        const double c = mc_acc_sigma(m->res[i].acc, k, MC_CHAN_CROSS);
        const int hp = i < 2 && m->have_pred[i];
        printf("  %-15s %9.4f %9.4f %9.4f %9.4f  %-22s %-22s\n",
               mc_aided_mode_of(mode_ids[i])->name, a, 3 * a, c, 3 * c,
               hp ? dominant(&m->pred[i], sc, tr, MC_CHAN_ALONG) : "(no budget)",
               hp ? dominant(&m->pred[i], sc, tr, MC_CHAN_CROSS) : "(no budget)");
    }
    const double nees = mc_acc_mean(m->res[2].acc, k, MC_N_CHAN + MC_EKF_X_NEES);
    char nees_text[32] = "- (not computed)"; /* NaN where the filter's P_NE was not invertible */
    if (isfinite(nees)) {
        snprintf(nees_text, sizeof nees_text, "%.3f", nees);
    }
    printf("ekf: horizontal NEES at the end %s (consistent: about 2); its per-term budget is "
           "not computed (a Monte Carlo per term)\n",
           nees_text);
}

static ins_status run_modes(const mc_run_cfg *cfg, mc_cli_inputs *in, modes_out *m, ins_err *e)
{
    ins_status st = INS_OK;
    for (int i = 0; i < N_MODES && st == INS_OK; ++i) {
        st = mc_aided_run(cfg, mc_aided_mode_of(mode_ids[i]), &m->res[i], e);
    }
    for (int i = 0; i < 2 && st == INS_OK; ++i) {
        mc_scene sc = in->scene;
        sc.nav_mode = mode_ids[i];
        st = mc_predict_run(&sc, in->tr, &m->pred[i], e);
        m->have_pred[i] = st == INS_OK;
    }
    return st;
}

int mc_cmd_modes(int argc, char **argv)
{
    mc_cli_common co = {0};
    modes_args ma = {0};
    int rc = mc_cli_parse(&modes_spec, argc, argv, &co, &ma);
    if (rc != 0) {
        return rc < 0 ? MC_EXIT_OK : rc;
    }
    if (ma.limit_m > 0.0 && !co.plot) {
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
    const char *inputs[] = {in.scene.path, in.scene.trajectory_path};
    ins_status st = mc_outdir_no_input_inside(&od, inputs, 2, &e);
    if (st == INS_OK) {
        st = mc_outdir_open(&od, dir, MC_OUTDIR_STAGE, &e);
    }
    if (st == INS_OK) {
        st = run_modes(&cfg, &in, &m, &e);
    }
    if (st == INS_OK) {
        st = write_curves(od.write_dir, in.tr, &m, &e);
    }
    if (st == INS_OK) {
        st = write_budgets(od.write_dir, &in.scene, in.tr, &m, &e);
    }
    if (st == INS_OK) {
        st = write_meta(od.write_dir, &cfg, &e);
    }
    if (st == INS_OK) {
        print_table(&in.scene, in.tr, &m);
        printf("outputs in %s/ (modes.csv, modes_budget.csv, run.json)\n", dir);
    }
    for (int i = 0; i < N_MODES; ++i) {
        mc_result_free(&m.res[i]);
    }
    for (int i = 0; i < 2; ++i) {
        if (m.have_pred[i]) {
            mc_predict_free(&m.pred[i]);
        }
    }
    mc_cli_inputs_free(&in);
    mc_outdir_close(&od, st == INS_OK);
    if (st != INS_OK) {
        return mc_cli_fail(st, &e);
    }
    if (co.plot) {
        fflush(stdout);
        return mc_cli_plot_with(dir, ma.limit_m, 0.0);
    }
    return MC_EXIT_OK;
}
