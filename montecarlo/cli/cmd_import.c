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
#include <stdio.h>
#include <string.h>

#include "mc_check.h"
#include "mc_cli.h"
#include "mc_load.h"
#include "mc_outdir.h"
#include "mc_scene.h"
#include "traj.h"
#include "traj_geo.h"
#include "traj_import.h"
#include "traj_nav.h"

static const char import_help[] =
    "usage: strapsim import LOG.csv [options]\n"
    "      Converts a geodetic reference log (t_s, lat_deg, lon_deg, h_m, roll_deg,\n"
    "      pitch_deg, yaw_deg, optionally the six gyro/acc columns) into a trajectory\n"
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
    "  -q, --quiet             do not print the summary line\n"
    "  -h, --help              this text\n"
    "\n"
    "exit status: 0 ok, 2 bad input or usage, 1 other failure\n";

/* "LAT,LON,H" into o; returns 1 when all three parse and are in range. */
static int parse_origin(const char *s, traj_import_opts *o)
{
    char buf[256];
    if (snprintf(buf, sizeof buf, "%s", s) >= (int)sizeof buf) {
        return 0;
    }
    char *save = NULL;
    char *f[3] = {strtok_r(buf, ",", &save), strtok_r(NULL, ",", &save),
                  strtok_r(NULL, ",", &save)};
    return f[0] && f[1] && f[2] && strtok_r(NULL, ",", &save) == NULL &&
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
    default:
        return MC_CLI_NOT_MINE;
    }
}

static const struct option import_opts[] = {MC_CLI_OPT_OUTPUT,
                                            {"origin", required_argument, NULL, 'O'},
                                            {"smooth-s", required_argument, NULL, 'S'},
                                            {"gravity-mps2", required_argument, NULL, 'g'},
                                            {"rate-hz", required_argument, NULL, 'r'},
                                            MC_CLI_OPT_QUIET,
                                            MC_CLI_OPT_HELP,
                                            MC_CLI_OPT_END};

static const mc_cli_spec import_spec = {
    .cmd = "import",
    .help = import_help,
    .shorts = ":o:qh",
    .opts = import_opts,
    .own = import_opt,
};

/*
 * The algorithmic error of the imported trajectory: its IMU columns
 * integrated without noise by the quaternion mechanism (no Euler
 * singularity to refuse) against its positions, the full-rate run of
 * `strapsim check` (mc_check_noise_free): the largest |δp| and its time.
 */
static ins_status import_drift(const traj *tr, double *drift_m, double *t_s, ins_err *e)
{
    mc_scene scene;
    memset(&scene, 0, sizeof scene);
    scene.mechanism = MC_MECH_QUATERNION;
    traj_nav_input nav;
    ins_status st = traj_nav_input_make(tr, TRAJ_GRAVITY_ON, &nav, e);
    if (st != INS_OK) {
        return st;
    }
    mc_check_errors ce;
    st = mc_check_noise_free(&scene, &nav, 1, tr->n, &ce, e);
    traj_nav_input_free(&nav);
    if (st == INS_OK && !ce.ok) {
        ins_err_set(e, "%s", ce.fail.msg);
        st = INS_ERR_NUMERIC;
    }
    if (st == INS_OK) {
        *drift_m = ce.pos_max_m;
        *t_s = ce.t_pos_max_s;
    }
    return st;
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
    ins_status st = mc_outdir_not_input(out_path, &log_path, 1, &e); /* never the input */
    if (st != INS_OK) {
        return mc_cli_fail(st, &e);
    }
    st = traj_import_geodetic(log_path, &o, &tr, &e);
    if (st != INS_OK) {
        return mc_cli_fail(st == INS_ERR_NOMEM ? st : INS_ERR_INPUT, &e);
    }
    double drift_m = 0.0, drift_t_s = 0.0;
    st = import_drift(tr, &drift_m, &drift_t_s, &e);
    if (st == INS_OK) {
        st = traj_write_csv(tr, out_path, &e);
    }
    if (st == INS_OK && !co.quiet) {
        printf("%s: %zu samples, origin %.9f, %.9f, %.3f m -> %s\n", log_path, tr->n,
               tr->origin_lat_deg, tr->origin_lon_deg, tr->origin_h_m, out_path);
        printf("algorithmic error: the noise-free mechanism drifts %.4g m from the imported "
               "positions (largest at t = %.6g s)\n",
               drift_m, drift_t_s);
    }
    if (st == INS_OK && !(drift_m <= MC_LOAD_TRAJ_CONSISTENT_M)) {
        fprintf(stderr,
                "strapsim: warning: %s: the noise-free mechanism drifts %.4g m from the "
                "imported positions, above the %g m at which a run refuses the trajectory "
                "(expected a log sampled fast enough for its motion, and IMU columns, if any, of "
                "the same motion; see strapsim check)\n",
                out_path, drift_m, MC_LOAD_TRAJ_CONSISTENT_M);
    }
    traj_free(tr);
    return st == INS_OK ? MC_EXIT_OK : mc_cli_fail(st, &e);
}
