/*
 * cmd_tradeoff.c - `strapsim tradeoff`: the frontier of white-noise and
 * bias-instability pairs of one sensor that meet a position requirement
 * (the seed's lines of equal error, Figure 2.12), from the exact linear
 * prediction, at one or several times.
 *
 *   strapsim tradeoff [SCENE] --axis cross --sigma 3 --limit-m 0.3 --at-s 10
 *                     [--at-s 5 ...] [--sensor gyro|accel] [--points N] [-o DIR]
 *
 * Method: the exact variance is linear in the variance of each term, so with
 * every axis of the sensor at white density Q and bias instability S and
 * the scene's other terms unchanged, Var(Q, S) = Q²·V_Q + S²·V_S + V_rest,
 * where V_Q and V_S are the predictions for one unit on all three axes
 * (mc_tradeoff.h). The frontier k·√Var = L is the quarter ellipse
 * Q²·V_Q + S²·V_S = L²/k² − V_rest, drawn at equal steps of its angle.
 */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "ins_outfile.h"
#include "ins_units.h"
#include "mc_cli.h"
#include "mc_outdir.h"
#include "mc_report.h"
#include "mc_scene.h"
#include "mc_tradeoff.h"
#include "traj.h"

#define MAX_TIMES 8

static const char tradeoff_help[] =
    "usage: strapsim tradeoff [SCENE] --axis AXIS --sigma K --limit-m L --at-s T [options]\n"
    "      The frontier of white-noise / bias-instability pairs of one sensor (the same\n"
    "      on its three axes, the scene's other noise terms unchanged) for which K sigma\n"
    "      of the AXIS position error at time T equals L, from the exact linear\n"
    "      prediction; one frontier per --at-s. Prints CSV: the white density, the bias\n"
    "      instability, AXIS_Ksigma_m, t_s; pairs below a line meet the requirement at\n"
    "      that time. Then the scene's own IMU against each: its K sigma and whether it\n"
    "      meets the requirement.\n"
    "\n"
    "options:\n"
    "  --axis AXIS     north, east, down, along or cross\n"
    "  --sigma K       multiple of sigma, > 0 (e.g. 3)\n"
    "  --limit-m L     the limit (m), > 0\n"
    "  --at-s T        time since the start (s), within the trajectory (repeatable, up to 8)\n"
    "  --sensor S      gyro (default: ARW mdps/rtHz against BIS deg/h) or accel (VRW\n"
    "                  ug/rtHz against BIS ug)\n"
    "  --points N      points on each frontier, 2 .. 10000 (default 41), at equal steps of\n"
    "                  the ellipse's angle (both ends resolved)\n"
    "  -o, --output DIR  also write DIR/tradeoff.csv and DIR/tradeoff_scene.csv (the scene's\n"
    "                  IMU: its values and its K sigma at each time)\n"
    "  --plot          then draw the trade-off map into DIR (needs -o)\n"
    "      --set KEY=VALUE override a scene key, as if the file held it (repeatable;\n"
    "                  e.g. --set imu.gyro.bis_dph=5; see scenarios/README.md)\n"
    "  -h, --help      this text\n"
    "\n"
    "exit status: 0 ok, 2 bad input or usage, 1 other failure (also: the requirement\n"
    "cannot be met at a time even by a noise-free sensor)\n";

/* The options of `tradeoff` beyond the shared ones (-o DIR, --plot). */
typedef struct tradeoff_args {
    int axis;
    double k_sigma, limit_m;
    double at_s[MAX_TIMES];
    size_t n_times;
    int sensor; /* ins_sensor */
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
        if (a->n_times == MAX_TIMES) {
            return mc_cli_usage_error("tradeoff", "--at-s given more than 8 times");
        }
        return tradeoff_number(arg, 0.0, 1e9, &a->at_s[a->n_times++],
                               "--at-s expects a non-negative time (s)");
    case 'S':
        if (strcmp(arg, "gyro") != 0 && strcmp(arg, "accel") != 0) {
            return mc_cli_usage_error("tradeoff", "--sensor expects gyro or accel");
        }
        a->sensor = strcmp(arg, "gyro") == 0 ? INS_SENSOR_GYRO : INS_SENSOR_ACCEL;
        return 0;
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
                                              {"sensor", required_argument, NULL, 'S'},
                                              MC_CLI_OPT_OUTPUT,
                                              MC_CLI_OPT_PLOT,
                                              MC_CLI_OPT_SET,
                                              MC_CLI_OPT_HELP,
                                              MC_CLI_OPT_END};

static const mc_cli_spec tradeoff_spec =
    MC_CLI_SPEC(tradeoff, ":o:h", .positional = "scene", .repeatable = "T");

static int parse_tradeoff_args(int argc, char **argv, mc_cli_common *co, tradeoff_args *a)
{
    int rc = mc_cli_parse(&tradeoff_spec, argc, argv, co, a);
    if (rc != 0) {
        return rc;
    }
    if (a->axis < 0 || !(a->k_sigma > 0) || !(a->limit_m > 0) || a->n_times == 0) {
        return mc_cli_usage_error("tradeoff", "--axis, --sigma, --limit-m and --at-s are required");
    }
    if (co->plot && co->out == NULL) {
        return mc_cli_usage_error("tradeoff", "--plot needs -o DIR");
    }
    return 0;
}

/* One time's frontier: the coefficients there. */
typedef struct tradeoff_time {
    double t_s;
    mc_tradeoff_vars tv;
} tradeoff_time;

/* Point i of time j's frontier: white density q, bias instability s and the k-sigma error. */
static void frontier_point(const tradeoff_args *a, const tradeoff_time *tt, size_t j, long i,
                           double *q, double *s, double *e_m)
{
    const mc_tradeoff_vars *tv = &tt[j].tv;
    *q = *s = 0.0;
    (void)mc_tradeoff_point(tv, a->k_sigma, a->limit_m, i, a->points, q, s);
    *e_m = a->k_sigma * sqrt(*q * *q * tv->v_arw + *s * *s * tv->v_bis + tv->v_rest);
}

/* The CSV header of the frontier (extra: ",meets" for the scene's rows). */
static void frontier_header(char *buf, size_t size, const tradeoff_args *a, const char *extra)
{
    const mc_tradeoff_units u = mc_tradeoff_units_of((ins_sensor)a->sensor);
    snprintf(buf, size, "%s,%s,%s_%gsigma_m,t_s%s\n", u.white_col, u.bis_col,
             mc_chan_names[a->axis], a->k_sigma, extra);
}

static void print_frontier(FILE *f, const tradeoff_args *a, const tradeoff_time *tt)
{
    char head[160];
    frontier_header(head, sizeof head, a, "");
    fputs(head, f);
    for (size_t j = 0; j < a->n_times; ++j) {
        for (long i = 0; i < a->points; ++i) {
            double q, s, e_m;
            frontier_point(a, tt, j, i, &q, &s, &e_m);
            fprintf(f, "%.8g,%.8g,%.8g,%.10g\n", q, s, e_m, tt[j].t_s);
        }
    }
}

/* The frontier into tradeoff.csv, through the writer's non-finite guard (ins_outfile.h). */
static void write_frontier(ins_outfile *o, const tradeoff_args *a, const tradeoff_time *tt)
{
    char head[160];
    frontier_header(head, sizeof head, a, "");
    ins_outfile_printf(o, "%s", head);
    for (size_t j = 0; j < a->n_times; ++j) {
        for (long i = 0; i < a->points; ++i) {
            double q, s, e_m;
            frontier_point(a, tt, j, i, &q, &s, &e_m);
            ins_outfile_printf(o, "%.8g,%.8g,%.8g,%.10g\n", q, s, e_m, tt[j].t_s);
        }
    }
}

/* The scene's own values on the map's axes: the RMS over the three axes (what the same
 * variance on every axis gives), and its k-sigma error at time j. */
static double scene_point(const mc_scene *sc, const tradeoff_args *a, const tradeoff_time *tt,
                          size_t j, double *q, double *s)
{
    const mc_tradeoff_units u = mc_tradeoff_units_of((ins_sensor)a->sensor);
    double qq = 0.0, ss = 0.0;
    for (int i = 0; i < 3; ++i) {
        const double w = sc->imu.value[a->sensor][INS_KIND_WHITE][i] / u.white_si;
        const double b = sc->imu.value[a->sensor][INS_KIND_BIS][i] / u.bis_si;
        qq += w * w / 3.0;
        ss += b * b / 3.0;
    }
    const mc_tradeoff_vars *tv = &tt[j].tv;
    *q = sqrt(qq);
    *s = sqrt(ss);
    return a->k_sigma * sqrt(qq * tv->v_arw + ss * tv->v_bis + tv->v_rest);
}

/* The scene's IMU against each time's requirement, in words (stderr: stdout stays one CSV). */
static void print_scene(FILE *f, const mc_scene *sc, const tradeoff_args *a,
                        const tradeoff_time *tt)
{
    const mc_tradeoff_units u = mc_tradeoff_units_of((ins_sensor)a->sensor);
    for (size_t j = 0; j < a->n_times; ++j) {
        double q, s;
        const double ks = scene_point(sc, a, tt, j, &q, &s);
        fprintf(f, "scene's IMU (%s %.4g, %s %.4g): %g sigma %s = %.4g m at %g s: %s\n",
                u.white_col, q, u.bis_col, s, a->k_sigma, mc_chan_names[a->axis], ks, tt[j].t_s,
                ks <= a->limit_m ? "meets the requirement" : "does not meet it");
    }
}

/* The same as tradeoff_scene.csv, one row per time, through the writer's guard. */
static void write_scene(ins_outfile *o, const mc_scene *sc, const tradeoff_args *a,
                        const tradeoff_time *tt)
{
    char head[160];
    frontier_header(head, sizeof head, a, ",meets");
    ins_outfile_printf(o, "%s", head);
    for (size_t j = 0; j < a->n_times; ++j) {
        double q, s;
        const double ks = scene_point(sc, a, tt, j, &q, &s);
        ins_outfile_printf(o, "%.8g,%.8g,%.8g,%.10g,%d\n", q, s, ks, tt[j].t_s, ks <= a->limit_m);
    }
}

/* One CSV of the output directory, written by print (tradeoff.csv, tradeoff_scene.csv). */
static ins_status write_one(const char *dir, const char *name, const mc_scene *sc,
                            const tradeoff_args *a, const tradeoff_time *tt, int scene_rows,
                            ins_err *err)
{
    ins_outfile o;
    ins_status st = ins_outfile_open(&o, dir, name, err);
    if (st != INS_OK) {
        return st;
    }
    if (scene_rows) {
        write_scene(&o, sc, a, tt);
    } else {
        write_frontier(&o, a, tt);
    }
    return mc_cli_outfile_finish(&o, err);
}

static ins_status write_csv(const char *dir, const mc_scene *scene, const tradeoff_args *a,
                            const tradeoff_time *tt, ins_err *err)
{
    ins_status st = ins_outfile_mkdir_p(dir, err);
    if (st == INS_OK) {
        st = write_one(dir, "tradeoff.csv", scene, a, tt, 0, err);
    }
    if (st == INS_OK) {
        st = write_one(dir, "tradeoff_scene.csv", scene, a, tt, 1, err);
    }
    static const char *const files[] = {"tradeoff.csv", "tradeoff_scene.csv", NULL};
    const mc_report_meta m = {.command = "tradeoff", .scene = scene, .files = files};
    return st == INS_OK ? mc_report_write_meta(dir, &m, err) : st;
}

/* The coefficients at each --at-s, each checked: INS_OK or the error. */
static ins_status split_times(const mc_scene *scene, const traj *tr, const tradeoff_args *a,
                              tradeoff_time *tt, ins_err *e)
{
    ins_status st = INS_OK;
    for (size_t j = 0; j < a->n_times && st == INS_OK; ++j) {
        const double k_d = round(a->at_s[j] / tr->dt_s);
        if (!(k_d <= (double)(tr->n - 1))) {
            ins_err_set(e, "--at-s %g s is beyond the trajectory's %g s", a->at_s[j],
                        tr->t_s[tr->n - 1] - tr->t_s[0]);
            return INS_ERR_INPUT;
        }
        tt[j].t_s = tr->t_s[(size_t)k_d] - tr->t_s[0];
        st =
            mc_tradeoff_split(scene, tr, (ins_sensor)a->sensor, (size_t)k_d, a->axis, &tt[j].tv, e);
        double q, s;
        if (st == INS_OK && !mc_tradeoff_point(&tt[j].tv, a->k_sigma, a->limit_m, 0, 2, &q, &s)) {
            ins_err_set(e,
                        "the requirement %g sigma %s <= %g m at %g s cannot be met by any %s: "
                        "the other terms alone give %g sigma = %.4g m",
                        a->k_sigma, mc_chan_names[a->axis], a->limit_m, a->at_s[j],
                        a->sensor == INS_SENSOR_GYRO ? "gyro" : "accelerometer", a->k_sigma,
                        a->k_sigma * sqrt(tt[j].tv.v_rest));
            st = INS_ERR_NUMERIC;
        }
    }
    return st;
}

int mc_cmd_tradeoff(int argc, char **argv)
{
    mc_cli_common co = {0};
    tradeoff_args a = {.axis = -1, .points = 41, .sensor = INS_SENSOR_GYRO};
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
    tradeoff_time tt[MAX_TIMES];
    ins_status st = split_times(&scene, tr, &a, tt, &e);
    mc_outdir od; /* -o DIR: checked, locked, created only now (mc_outdir.h) */
    mc_outdir_none(&od, "");
    if (st == INS_OK && co.out != NULL) {
        mc_outdir_none(&od, co.out);
        const char *inputs[] = {scene.path, scene.trajectory_path};
        st = mc_outdir_no_input_inside(&od, inputs, 2, &e); /* inputs are never outputs */
    }
    if (st == INS_OK && co.out != NULL) {
        st = mc_outdir_open(&od, co.out, 0u, &e);
    }
    if (st == INS_OK && co.out != NULL) {
        st = write_csv(co.out, &scene, &a, tt, &e);
    }
    if (st == INS_OK) {
        print_frontier(stdout, &a, tt);
        print_scene(stderr, &scene, &a, tt); /* stdout stays one CSV */
    }
    traj_free(tr);
    if (st != INS_OK) {
        mc_outdir_close(&od, 0);
        return mc_cli_fail(st, &e);
    }
    rc = co.plot ? mc_cli_plot(co.out) : MC_EXIT_OK;
    mc_outdir_close(&od, 1);
    return rc;
}
