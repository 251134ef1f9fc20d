/*
 * cmd_modes.c - `strapsim modes`: one scene free-inertial, dead-reckoned and EKF-aided
 * (to show which sensor requirement the odometry relaxes and which it tightens;
 * doc/ekf.md, mc_mode.h), and for a scene with a gnss: receiver the fused filter
 * (ekf_gnss: the GNSS-aided drive, then the stop from its own hand-over; doc/gnss.md).
 *
 *   strapsim modes [SCENE] [-n N] [-s SEED] [-t T] [-q] [-o DIR] [--set KEY=VALUE ...]
 *                  [--ekf-budget-iterations N]
 *
 * The options, the output directory and the stop signals are the command's; the rows, their
 * files, the table and the JSON are mc_modes_run.h's (api/), which the library's
 * strapsim_modes_json runs as well.
 */
#include <getopt.h>
#include <stdio.h>
#include <string.h>

#include "mc_cli.h"
#include "mc_modes_run.h"
#include "mc_outdir.h"
#include "mc_scene.h"
#include "mc_stop.h"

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

/* The rows (mc_modes_prepare) under a stop guard: *sig the stop signal that came (then
 * INS_ERR_INPUT, nothing to write: the directory stays), *done the rows finished before it. */
static ins_status run_guarded(const mc_run_cfg *cfg, const modes_args *ma, mc_modes_out *m,
                              int *done, int *sig, ins_err *e)
{
    ins_status st = mc_modes_prepare(cfg->scene, cfg->tr, m, e);
    if (st != INS_OK) {
        return st;
    }
    const long nb = ma->ekf_budget_iterations >= 0
                        ? ma->ekf_budget_iterations
                        : mc_modes_ekf_budget_iterations(cfg->iterations);
    const mc_run_resume stop = {.should_stop = mc_stop_requested};
    mc_stop_guard guard;
    mc_stop_install(&guard);
    st = mc_modes_run(cfg, nb, &stop, m, done, e);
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
    mc_modes_out m;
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
        st = run_guarded(&cfg, &ma, &m, &done, &sig, &e);
    }
    if (st == INS_OK) {
        st = mc_modes_write(od.write_dir, &cfg, &m, &e);
        st = st == INS_OK ? mc_outdir_commit(&od, &e) : st;
    }
    if (st == INS_OK && co.json) {
        mc_modes_print_json(stdout, &cfg, &m, dir);
    } else if (st == INS_OK) {
        mc_modes_print_table(stdout, &in.scene, &m);
        printf("outputs in %s/ (modes.csv, modes_budget.csv, run.json)\n", dir);
    }
    mc_modes_free(&m);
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
