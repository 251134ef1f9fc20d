/*
 * cmd_import.c - `strapsim import`: a geodetic reference log → a trajectory.
 *
 *   strapsim import LOG.csv [-o FILE.csv] [--origin LAT,LON,H] [--smooth-s S] [--rate-hz R]
 *
 * Reads and checks the log, converts it to the local NED frame of the origin
 * with GeographicLib (traj_import.h), derives the missing body rates and
 * accelerations by smooth differentiation and writes the trajectory
 * (temporary file + rename). Nothing is written when the input is bad.
 */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mc_check.h"
#include "mc_cli.h"
#include "mc_limits.h"
#include "mc_load.h"
#include "mc_outdir.h"
#include "mc_predict.h"
#include "mc_scene.h"
#include "traj.h"
#include "traj_geo.h"
#include "traj_import.h"
#include "traj_nav.h"

static const char import_help[] =
    "usage: strapsim import LOG.csv [options]\n"
    "      Converts a geodetic reference log (t_s, lat_deg, lon_deg, h_m, roll_deg,\n"
    "      pitch_deg, yaw_deg by name in any order, angles also _rad; optionally\n"
    "      v_n/v_e/v_d_mps (or _kmh), checked against the model, and the six gyro/acc\n"
    "      columns) into a trajectory\n"
    "      in the local NED frame of an origin (GeographicLib LocalCartesian). Missing\n"
    "      body rates and accelerations are derived by local polynomial fits (degree 4)\n"
    "      over +-S seconds of samples. Format: trajectories/README.md, \"Import\".\n"
    "\n"
    "options:\n"
    "  -o, --output FILE       trajectory file to write (default: <log stem>_ned.csv)\n"
    "      --origin LAT,LON,H  origin (deg, deg, m above the ellipsoid); default: the\n"
    "                          log's # origin_* metadata, else its first sample\n"
    "      --smooth-s S        half-width of the fit window in s (default 0.05)\n"
    "      --gravity-mps2 G    gravity magnitude written into the file (default 9.81)\n"
    "      --rate-hz R         sample the smooth model at R Hz, 1 .. 1e5 (default: the\n"
    "                          log's rate); not with the log's own gyro/acc columns\n"
    "      --odometry-vehicle A,B,IS\n"
    "                          add the odometry columns (wheel_rear_mps, wheel_front_mps,\n"
    "                          road_wheel_rad, steer_wheel_rad) of the kinematic single\n"
    "                          track with CG to front axle A m, CG to rear axle B m and\n"
    "                          steering ratio IS, as the aided modes need (default: none;\n"
    "                          trajectories/README.md \"Odometry columns\")\n"
    "  -q, --quiet             do not print the summary line\n"
    "  -h, --help              this text\n"
    "\n"
    "exit status: 0 ok, 2 bad input or usage, 1 other failure\n";

/* An import takes the rates a run takes: what it writes must read back. */
_Static_assert((long)TRAJ_IMPORT_MIN_RATE_HZ == (long)MC_MIN_SAMPLE_RATE_HZ &&
                   (long)TRAJ_IMPORT_MAX_RATE_HZ == (long)MC_MAX_SAMPLE_RATE_HZ,
               "the import's rates are a run's");

/* "A,B,IS" into o's odometry vehicle; returns 1 when all three parse and are in range (the
 * scene's odometry: bounds, scenarios/README.md, so that a scene can take the columns). */
static int parse_odo_vehicle(const char *s, traj_import_opts *o)
{
    char buf[256], *f[3];
    traj_odo_geometry *g = &o->odo_vehicle;
    return mc_cli_split_fields(s, buf, sizeof buf, f, 3) &&
           mc_cli_parse_double(f[0], 0.1, 10.0, &g->cg_to_front_m) &&
           mc_cli_parse_double(f[1], 0.1, 10.0, &g->cg_to_rear_m) &&
           mc_cli_parse_double(f[2], 1.0, 100.0, &g->steering_ratio) && (o->has_odo_vehicle = 1);
}

/* "LAT,LON,H" into o; returns 1 when all three parse and are in range. */
static int parse_origin(const char *s, traj_import_opts *o)
{
    char buf[256], *f[3];
    return mc_cli_split_fields(s, buf, sizeof buf, f, 3) &&
           mc_cli_parse_double(f[0], -90.0, 90.0, &o->origin_lat_deg) &&
           mc_cli_parse_double(f[1], -180.0, 180.0, &o->origin_lon_deg) &&
           mc_cli_parse_double(f[2], -1000.0, 1e5, &o->origin_h_m) && (o->has_origin = 1);
}

static int import_opt(void *ctx, int c, const char *arg)
{
    traj_import_opts *o = ctx;
    switch (c) {
    case 'O':
        if (!parse_origin(arg, o)) {
            return mc_cli_usage_error("import", "--origin expects LAT,LON,H (deg, deg, m)");
        }
        return 0;
    case 'S':
        if (!mc_cli_parse_double(arg, 1e-6, 100.0, &o->smooth_s)) {
            return mc_cli_usage_error("import", "--smooth-s expects seconds in (0, 100]");
        }
        return 0;
    case 'r':
        if (!mc_cli_parse_double(arg, 1.0, 1e5, &o->rate_hz)) {
            return mc_cli_usage_error("import", "--rate-hz expects a rate from 1 to 1e5 Hz");
        }
        return 0;
    case 'g':
        if (!mc_cli_parse_double(arg, 1.0, 30.0, &o->g_mps2)) {
            return mc_cli_usage_error("import", "--gravity-mps2 expects 1 .. 30 m/s2");
        }
        return 0;
    case 'V':
        if (!parse_odo_vehicle(arg, o)) {
            return mc_cli_usage_error("import", "--odometry-vehicle expects A,B,IS (CG to front "
                                                "axle 0.1 .. 10 m, CG to rear axle 0.1 .. 10 "
                                                "m, steering ratio 1 .. 100)");
        }
        return 0;
    default:
        return MC_CLI_NOT_MINE;
    }
}

static const struct option import_opts[] = {MC_CLI_OPT_OUTPUT,
                                            {"origin", required_argument, NULL, 'O'},
                                            {"smooth-s", required_argument, NULL, 'S'},
                                            {"gravity-mps2", required_argument, NULL, 'g'},
                                            {"rate-hz", required_argument, NULL, 'r'},
                                            {"odometry-vehicle", required_argument, NULL, 'V'},
                                            MC_CLI_OPT_QUIET,
                                            MC_CLI_OPT_HELP,
                                            MC_CLI_OPT_END};

static const mc_cli_spec import_spec = MC_CLI_SPEC(import, ":o:qh", .positional = NULL);

/*
 * The import's algorithmic error is judged against the seed IMU (seed Table
 * 2.2, the default scene's): a warning when the noise-free mechanism's
 * |δp| exceeds this fraction of the seed noise's exact linear 3-D 1σ at any
 * sample (doc/DESIGN.md "Imported logs").
 */
#define IMPORT_SEED_FRACTION 0.1
/*
 * The log's velocity columns against the smooth model's velocity: a warning
 * above this largest difference (m/s), several times a GNSS/INS reference's
 * stated velocity accuracy (about 0.02 m/s): the log's velocity and
 * positions then disagree (another antenna, a lever arm, a time lag).
 */
#define IMPORT_VEL_WARN_MPS 0.1
/* The comparison is skipped (with a note) above these samples: the
 * tangent-linear model keeps about 400 doubles per sample (ins_linear.h),
 * 0.64 GB here, and takes about 10 s. */
#define IMPORT_SEED_MAX_SAMPLES 200000

/* What the import reports of its algorithmic error. */
typedef struct import_drift_report {
    double drift_m, t_s;               /* largest |δp| and its time from the start */
    int seed_done;                     /* 1: the seed comparison below was made */
    char seed_note[320];               /* why it was not ("" when it was) */
    double ratio_max;                  /* max over samples of |δp| / σ_seed (σ_seed > 0) */
    double ratio_t_s;                  /* its time from the start */
    double ratio_err_m, ratio_sigma_m; /* |δp| and σ_seed there */
} import_drift_report;

/* The seed IMU's exact linear 3-D 1σ at every sample of tr into sigma_m[n]. */
static ins_status seed_sigma(const traj *tr, double *sigma_m, char *note, size_t note_size)
{
    char path[4096];
    mc_scene seed;
    ins_err e;
    ins_status st = mc_scene_read(mc_default_scene(path, sizeof path), &seed, &e);
    mc_predict p;
    memset(&p, 0, sizeof p);
    if (st == INS_OK) {
        st = mc_predict_run(&seed, tr, &p, &e);
    }
    if (st != INS_OK) {
        snprintf(note, note_size, "the seed IMU's prediction failed: %.200s", e.msg);
        return st;
    }
    for (size_t k = 0; k < tr->n; ++k) {
        double v = 0.0;
        for (int c = MC_CHAN_NORTH; c <= MC_CHAN_DOWN; ++c) {
            const double s1 = mc_predict_sigma_total(&p, k, c);
            v += s1 * s1;
        }
        sigma_m[k] = sqrt(v);
    }
    mc_predict_free(&p);
    return INS_OK;
}

/* |δp| against the seed 1σ (import_drift_report); r->seed_note says why not. */
static void seed_compare(const traj *tr, const double *err_m, import_drift_report *r)
{
    if (tr->n > IMPORT_SEED_MAX_SAMPLES) {
        snprintf(r->seed_note, sizeof r->seed_note,
                 "not compared with the seed IMU's 1 sigma: %zu samples, more than the %d the "
                 "exact linear prediction is run for here (see strapsim check)",
                 tr->n, IMPORT_SEED_MAX_SAMPLES);
        return;
    }
    double *sigma_m = malloc(tr->n * sizeof *sigma_m);
    if (sigma_m == NULL) {
        snprintf(r->seed_note, sizeof r->seed_note, "not compared: out of memory");
        return;
    }
    if (seed_sigma(tr, sigma_m, r->seed_note, sizeof r->seed_note) == INS_OK) {
        r->seed_done = 1;
        for (size_t k = 1; k < tr->n; ++k) {
            if (sigma_m[k] > 0.0 && !(err_m[k] / sigma_m[k] <= r->ratio_max)) {
                r->ratio_max = err_m[k] / sigma_m[k];
                r->ratio_t_s = tr->t_s[k] - tr->t_s[0];
                r->ratio_err_m = err_m[k];
                r->ratio_sigma_m = sigma_m[k];
            }
        }
    }
    free(sigma_m);
}

/*
 * The algorithmic error of the imported trajectory: its IMU columns
 * integrated without noise by the quaternion mechanism (no Euler
 * singularity to refuse) against its positions, the full-rate run of
 * `strapsim check` (mc_check_noise_free): the largest |δp| and its time,
 * and at every sample against the seed IMU's 1σ (seed_compare).
 */
static ins_status import_drift(const traj *tr, import_drift_report *r, ins_err *e)
{
    memset(r, 0, sizeof *r);
    mc_scene scene;
    memset(&scene, 0, sizeof scene);
    scene.mechanism = MC_MECH_QUATERNION;
    traj_nav_input nav;
    double *err_m = malloc(tr->n * sizeof *err_m);
    if (err_m == NULL) {
        ins_err_set(e, "import: out of memory for %zu samples", tr->n);
        return INS_ERR_NOMEM;
    }
    ins_status st = traj_nav_input_make(tr, TRAJ_GRAVITY_ON, &nav, e);
    if (st != INS_OK) {
        free(err_m);
        return st;
    }
    mc_check_errors ce;
    st = mc_check_noise_free_series(&scene, &nav, &ce, err_m, e);
    traj_nav_input_free(&nav);
    if (st == INS_OK && !ce.ok) {
        ins_err_set(e, "%s", ce.fail.msg);
        st = INS_ERR_NUMERIC;
    }
    if (st == INS_OK) {
        r->drift_m = ce.pos_max_m;
        r->t_s = ce.t_pos_max_s;
        seed_compare(tr, err_m, r);
    }
    free(err_m);
    return st;
}

/* The summary lines and the warnings of the algorithmic error. */
static void print_drift(const char *log_path, const char *out_path, const import_drift_report *r,
                        int quiet)
{
    if (!quiet) {
        printf("algorithmic error: the noise-free mechanism drifts %.4g m from the imported "
               "positions (largest at t = %.6g s)\n",
               r->drift_m, r->t_s);
        if (r->seed_done) {
            printf("algorithmic error against the seed IMU's 1 sigma (Table 2.2): at most %.3g "
                   "of it (%.4g m of %.4g m at t = %.6g s; warning above %g)\n",
                   r->ratio_max, r->ratio_err_m, r->ratio_sigma_m, r->ratio_t_s,
                   IMPORT_SEED_FRACTION);
        } else {
            printf("algorithmic error: %s\n", r->seed_note);
        }
    }
    if (!(r->drift_m <= MC_LOAD_TRAJ_CONSISTENT_M)) {
        fprintf(stderr,
                "strapsim: warning: %s: imported into %s, the noise-free mechanism drifts %.4g m "
                "from its positions (largest at t = %.6g s of the log), above the %g m at which "
                "a run refuses the trajectory (expected a log sampled fast enough for its "
                "motion, and IMU columns, if any, of the same motion; see strapsim check)\n",
                log_path, out_path, r->drift_m, r->t_s, MC_LOAD_TRAJ_CONSISTENT_M);
    } else if (r->seed_done && !(r->ratio_max <= IMPORT_SEED_FRACTION)) {
        fprintf(stderr,
                "strapsim: warning: %s: imported into %s, the noise-free mechanism's error "
                "reaches %.3g of the seed IMU's 1 sigma (%.4g m of %.4g m at t = %.6g s of the "
                "log), above the %g at which it is no longer negligible against sensor noise "
                "(expected a log sampled fast enough for its motion, or import --rate-hz; see "
                "strapsim check)\n",
                log_path, out_path, r->ratio_max, r->ratio_err_m, r->ratio_sigma_m, r->ratio_t_s,
                IMPORT_SEED_FRACTION);
    }
}

/* The velocity columns against the smooth model (traj_import_report), and the warning. */
static void print_velocity(const char *log_path, const traj_import_report *ir, int quiet)
{
    if (!ir->has_velocity) {
        return;
    }
    if (!quiet) {
        printf("velocity columns against the smooth model: RMS %.4g m/s, largest %.4g m/s at t = "
               "%.6g s (warning above %g m/s)\n",
               ir->vel_rms_mps, ir->vel_max_mps, ir->vel_max_t_s, IMPORT_VEL_WARN_MPS);
    }
    if (!(ir->vel_max_mps <= IMPORT_VEL_WARN_MPS)) {
        fprintf(stderr,
                "strapsim: warning: %s: its velocity columns differ from the derivative of its "
                "positions by up to %.4g m/s (RMS %.4g m/s, largest at t = %.6g s), above %g m/s "
                "(expected velocity and positions of the same point and time, sampled fast "
                "enough for the motion: a lever arm, a lag, or a rate too low for the fits?); "
                "the trajectory keeps the positions' derivative\n",
                log_path, ir->vel_max_mps, ir->vel_rms_mps, ir->vel_max_t_s, IMPORT_VEL_WARN_MPS);
    }
}

/* Parse the options; returns 0 to go on, −1 after --help, or an exit code. */
static int parse_import_args(int argc, char **argv, mc_cli_common *co, traj_import_opts *o)
{
    int rc = mc_cli_parse(&import_spec, argc, argv, co, o);
    if (rc != 0) {
        return rc;
    }
    if (optind >= argc) {
        return mc_cli_usage_error("import", "no log file given");
    }
    if (optind + 1 < argc) {
        return mc_cli_usage_error("import", "more than one log file given");
    }
    return 0;
}

/* INS_OK when out is neither the geodetic log nor a file of the seed scene the drift report
 * reads (seed_sigma); a seed scene that cannot be read is reported there, not here. */
static ins_status out_not_input(const char *out, const char *log_path, ins_err *e)
{
    char path[4096];
    mc_scene seed;
    ins_err seed_err;
    const char *inputs[1 + MC_SCENE_MAX_INPUTS] = {log_path};
    size_t n = 1;
    if (mc_scene_read(mc_default_scene(path, sizeof path), &seed, &seed_err) == INS_OK) {
        n += mc_scene_inputs(&seed, inputs + 1);
    }
    return mc_outdir_not_input(out, inputs, n, e);
}

int mc_cmd_import(int argc, char **argv)
{
    traj_import_opts o;
    traj_import_opts_init(&o);
    mc_cli_common co = {0};
    int rc = parse_import_args(argc, argv, &co, &o);
    if (rc != 0) {
        return rc < 0 ? MC_EXIT_OK : rc;
    }
    const char *log_path = argv[optind];
    char buf[4096];
    const char *out_path = co.out;
    if (out_path == NULL) {
        const char *base = strrchr(log_path, '/');
        base = base ? base + 1 : log_path;
        const char *dot = strrchr(base, '.');
        const int len = dot && dot != base ? (int)(dot - base) : (int)strlen(base);
        snprintf(buf, sizeof buf, "%.*s_ned.csv", len, base);
        out_path = buf;
    }
    traj *tr = NULL;
    ins_err e;
    ins_status st = out_not_input(out_path, log_path, &e); /* never an input */
    if (st != INS_OK) {
        return mc_cli_fail(st, &e);
    }
    traj_import_report ir;
    st = traj_import_geodetic_ex(log_path, &o, &tr, &ir, &e);
    if (st != INS_OK) {
        return mc_cli_fail(st == INS_ERR_NOMEM ? st : INS_ERR_INPUT, &e);
    }
    import_drift_report dr;
    st = import_drift(tr, &dr, &e);
    if (st == INS_OK) {
        st = traj_write_csv(tr, out_path, &e);
    }
    if (st == INS_OK && !co.quiet) {
        printf("%s: %zu samples, origin %.9f, %.9f, %.3f m -> %s\n", log_path, tr->n,
               tr->origin_lat_deg, tr->origin_lon_deg, tr->origin_h_m, out_path);
    }
    if (st == INS_OK) {
        print_drift(log_path, out_path, &dr, co.quiet);
        print_velocity(log_path, &ir, co.quiet);
    }
    traj_free(tr);
    return st == INS_OK ? MC_EXIT_OK : mc_cli_fail(st, &e);
}
