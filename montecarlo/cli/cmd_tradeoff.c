/*
 * cmd_tradeoff.c - `strapsim tradeoff`: the frontier of gyro ARW and bias
 * instability pairs that meet a position requirement (the seed's lines of
 * equal error), from the exact linear prediction.
 *
 *   strapsim tradeoff [SCENE] --axis cross --sigma 3 --limit-m 0.3 --at-s 10
 *                     [--points N] [-o DIR]
 *
 * Method: the exact variance is linear in the variance of each term, so with
 * every gyro axis at ARW Q (mdps/√Hz) and BIS S (°/h) and the scene's other
 * terms unchanged, Var(Q, S) = Q²·V_Q + S²·V_S + V_rest, where V_Q and V_S
 * are the predictions for 1 mdps/√Hz and 1 °/h on all three axes. The
 * frontier k·√Var = L is S(Q) = √((L²/k² − V_rest − Q²·V_Q)/V_S) for
 * Q in [0, Q_max], Q_max = √((L²/k² − V_rest)/V_Q).
 */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "ins_units.h"
#include "mc_tradeoff.h"
#include "mc_cli.h"
#include "ins_outfile.h"
#include "mc_report.h"
#include "mc_scene.h"
#include "traj.h"

static const char tradeoff_help[] =
    "usage: strapsim tradeoff [SCENE] --axis AXIS --sigma K --limit-m L --at-s T [options]\n"
    "      The frontier of gyro ARW / bias-instability pairs (the same on all three gyro\n"
    "      axes, the scene's other noise terms unchanged) for which K sigma of the AXIS\n"
    "      position error at time T equals L, from the exact linear prediction. Prints\n"
    "      CSV: gyro_arw_mdps_rthz, gyro_bis_dph, AXIS_Ksigma_m; pairs below the line meet\n"
    "      the requirement.\n"
    "\n"
    "options:\n"
    "  --axis AXIS     north, east, down, along or cross\n"
    "  --sigma K       multiple of sigma, > 0 (e.g. 3)\n"
    "  --limit-m L     the limit (m), > 0\n"
    "  --at-s T        time since the start (s), within the trajectory\n"
    "  --points N      points on the frontier, 2 .. 10000 (default 21)\n"
    "  -o, --output DIR  also write DIR/tradeoff.csv\n"
    "  --plot          then draw the trade-off map into DIR (needs -o)\n"
    "      --set KEY=VALUE override a scene key, as if the file held it (repeatable;\n"
    "                  e.g. --set imu.gyro.bis_dph=5; see scenarios/README.md)\n"
    "  -h, --help      this text\n"
    "\n"
    "exit status: 0 ok, 2 bad input or usage, 1 other failure (also: the requirement\n"
    "cannot be met even by a noise-free gyro)\n";

/* The options of `tradeoff` beyond the shared ones (-o DIR, --plot). */
typedef struct tradeoff_args {
    int axis;
    double k_sigma, limit_m, at_s;
    long points;
} tradeoff_args;

static int parse_axis(const char *s)
{
    for (int c = 0; c < MC_N_CHAN; ++c) {
        if (strcmp(s, mc_chan_names[c]) == 0) {
            return c;
        }
    }
    return -1;
}

/* A number option of `tradeoff` in [lo, hi] into *out: 0, or the usage error what. */
static int tradeoff_number(const char *arg, double lo, double hi, double *out, const char *what)
{
    return mc_cli_parse_double(arg, lo, hi, out) ? 0 : mc_cli_usage_error("tradeoff", what);
}

static int tradeoff_opt(void *ctx, int c, const char *arg)
{
    tradeoff_args *a = ctx;
    switch (c) {
    case 'a':
        if ((a->axis = parse_axis(arg)) < 0) {
            return mc_cli_usage_error("tradeoff",
                                      "--axis expects north, east, down, along or cross");
        }
        return 0;
    case 'k':
        return tradeoff_number(arg, 1e-9, 1e9, &a->k_sigma, "--sigma expects a positive number");
    case 'l':
        return tradeoff_number(arg, 1e-12, 1e12, &a->limit_m,
                               "--limit-m expects a positive number (m)");
    case 'T':
        return tradeoff_number(arg, 0.0, 1e9, &a->at_s, "--at-s expects a non-negative time (s)");
    case 'p':
        if (!mc_cli_parse_long(arg, 2, 10000, &a->points)) {
            return mc_cli_usage_error("tradeoff", "--points expects an integer 2 .. 10000");
        }
        return 0;
    default:
        return MC_CLI_NOT_MINE;
    }
}

static const struct option tradeoff_opts[] = {{"axis", required_argument, NULL, 'a'},
                                              {"sigma", required_argument, NULL, 'k'},
                                              {"limit-m", required_argument, NULL, 'l'},
                                              {"at-s", required_argument, NULL, 'T'},
                                              {"points", required_argument, NULL, 'p'},
                                              MC_CLI_OPT_OUTPUT,
                                              MC_CLI_OPT_PLOT,
                                              MC_CLI_OPT_SET,
                                              MC_CLI_OPT_HELP,
                                              MC_CLI_OPT_END};

static const mc_cli_spec tradeoff_spec = {
    .cmd = "tradeoff",
    .help = tradeoff_help,
    .shorts = ":o:h",
    .opts = tradeoff_opts,
    .own = tradeoff_opt,
    .positional = "scene",
};

static int parse_tradeoff_args(int argc, char **argv, mc_cli_common *co, tradeoff_args *a)
{
    int rc = mc_cli_parse(&tradeoff_spec, argc, argv, co, a);
    if (rc != 0) {
        return rc;
    }
    if (a->axis < 0 || !(a->k_sigma > 0) || !(a->limit_m > 0) || a->at_s < 0) {
        return mc_cli_usage_error("tradeoff", "--axis, --sigma, --limit-m and --at-s are required");
    }
    if (co->plot && co->out == NULL) {
        return mc_cli_usage_error("tradeoff", "--plot needs -o DIR");
    }
    return 0;
}

static void print_frontier(FILE *f, const tradeoff_args *a, const mc_tradeoff_vars *tv,
                           double q_max)
{
    fprintf(f, "gyro_arw_mdps_rthz,gyro_bis_dph,%s_%gsigma_m\n", mc_chan_names[a->axis],
            a->k_sigma);
    for (long i = 0; i < a->points; ++i) {
        const double q = q_max * (double)i / (double)(a->points - 1);
        const double s_raw = mc_tradeoff_bis_dph(tv, a->k_sigma, a->limit_m, q);
        const double s = isfinite(s_raw) ? s_raw : 0.0; /* the end point, to rounding */
        const double sig = sqrt(q * q * tv->v_arw + s * s * tv->v_bis + tv->v_rest);
        fprintf(f, "%.8g,%.8g,%.8g\n", q, s, a->k_sigma * sig);
    }
}

static ins_status write_csv(const char *dir, const mc_scene *scene, const tradeoff_args *a,
                            const mc_tradeoff_vars *tv, double q_max, ins_err *err)
{
    ins_outfile o;
    ins_status st = ins_outfile_mkdir_p(dir, err);
    if (st == INS_OK) {
        st = ins_outfile_open(&o, dir, "tradeoff.csv", err);
    }
    if (st != INS_OK) {
        return st;
    }
    print_frontier(o.f, a, tv, q_max);
    st = mc_cli_outfile_finish(&o, err);
    static const char *const files[] = {"tradeoff.csv", NULL};
    const mc_report_meta m = {.command = "tradeoff", .scene = scene, .files = files};
    return st == INS_OK ? mc_report_write_meta(dir, &m, err) : st;
}

int mc_cmd_tradeoff(int argc, char **argv)
{
    mc_cli_common co = {0};
    tradeoff_args a = {.axis = -1, .points = 21};
    int rc = parse_tradeoff_args(argc, argv, &co, &a);
    if (rc != 0) {
        return rc < 0 ? MC_EXIT_OK : rc;
    }
    mc_scene scene;
    traj *tr = NULL;
    if ((rc = mc_cli_load_inputs(mc_cli_scene_path(&co), &co.sets, &scene, &tr, NULL)) != 0) {
        return rc;
    }
    ins_err e;
    ins_status st = INS_OK;
    const double k_d = round(a.at_s / tr->dt_s);
    if (!(k_d <= (double)(tr->n - 1))) {
        ins_err_set(&e, "--at-s %g s is beyond the trajectory's %g s", a.at_s,
                    tr->t_s[tr->n - 1] - tr->t_s[0]);
        st = INS_ERR_INPUT;
    }
    mc_tradeoff_vars tv;
    if (st == INS_OK) {
        st = mc_tradeoff_split(&scene, tr, (size_t)k_d, a.axis, &tv, &e);
    }
    const double l2 = (a.limit_m / a.k_sigma) * (a.limit_m / a.k_sigma);
    if (st == INS_OK && !(l2 > tv.v_rest && tv.v_arw > 0.0 && tv.v_bis > 0.0)) {
        ins_err_set(&e,
                    "the requirement %g sigma %s <= %g m at %g s cannot be met by any gyro: the "
                    "other terms alone give %g sigma = %.4g m",
                    a.k_sigma, mc_chan_names[a.axis], a.limit_m, a.at_s, a.k_sigma,
                    a.k_sigma * sqrt(tv.v_rest));
        st = INS_ERR_NUMERIC;
    }
    if (st == INS_OK) {
        const double q_max = sqrt((l2 - tv.v_rest) / tv.v_arw);
        if (co.out != NULL) {
            st = write_csv(co.out, &scene, &a, &tv, q_max, &e);
        }
        if (st == INS_OK) {
            print_frontier(stdout, &a, &tv, q_max);
        }
    }
    traj_free(tr);
    if (st != INS_OK) {
        return mc_cli_fail(st, &e);
    }
    return co.plot ? mc_cli_plot(co.out) : MC_EXIT_OK;
}
