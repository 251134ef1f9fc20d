/*
 * traj_import.c - geodetic reference logs → trajectories (traj_import.h):
 * the log reader with file:line errors, the conversion to the origin's NED
 * frame (ins_geo.h), the local polynomial fits and the continuous-time
 * model sampled by the generator's core.
 */
#include "traj_import.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ins_geo.h"
#include "ins_infile.h"
#include "ins_strapdown.h"
#include "ins_unit_table.h"
#include "ins_units.h"
#include "traj_gen_core.h"
#include "traj_steps.h"

#define IMP_N_BASE 7 /* t, lat, lon, h, roll, pitch, yaw */
#define IMP_N_IMU 6  /* gyro x y z, acc x y z */
#define IMP_N_VEL 3  /* v_n, v_e, v_d */
#define IMP_MAX_COLS (IMP_N_BASE + IMP_N_IMU)
#define IMP_ALL (IMP_MAX_COLS + IMP_N_VEL) /* the stored row: base, IMU, velocity */
#define IMP_VEL 13                         /* first velocity column of the stored row */
#define IMP_MAX_FIELDS 64                  /* header fields, other columns included */
#define IMP_UNIFORM_REL_TOL 1e-6
#define IMP_MAX_SAMPLES 50000000u
#define IMP_MAX_SPEED_MPS 1000.0 /* the trajectory file's |v| bound (trajectories/README.md) */

static const char *const imp_columns[IMP_ALL] = {
    "t_s",        "lat_deg",      "lon_deg",      "h_m",          "roll_deg",   "pitch_deg",
    "yaw_deg",    "gyro_x_radps", "gyro_y_radps", "gyro_z_radps", "acc_x_mps2", "acc_y_mps2",
    "acc_z_mps2", "v_n_mps",      "v_e_mps",      "v_d_mps"};

/*
 * The columns by name, in any order, the unit in the name after the stem
 * (the IMU-log reader's rule, scene/mc_log.c; the units of
 * ins_unit_table.h): the stored row holds them in imp_columns' units.
 */
static const ins_unit_id imp_angle_units[] = {INS_UNIT_DEG, INS_UNIT_RAD, INS_UNIT_NONE};
static const ins_unit_id imp_vel_units[] = {INS_UNIT_MPS, INS_UNIT_KMH, INS_UNIT_MMPS,
                                            INS_UNIT_NONE};
static const ins_unit_id imp_gyro_units[] = {INS_UNIT_RADPS, INS_UNIT_DPS, INS_UNIT_MDPS,
                                             INS_UNIT_DPH, INS_UNIT_NONE};
static const ins_unit_id imp_acc_units[] = {INS_UNIT_MPS2, INS_UNIT_G, INS_UNIT_MG, INS_UNIT_UG,
                                            INS_UNIT_NONE};
static const struct {
    const char *stem; /* the name before "_UNIT" */
    int col;          /* first stored column */
    int n;            /* columns: stem, or stem_x/_y/_z, or v_n/_e/_d */
    const ins_unit_id *units;
} imp_stems[] = {
    {"lat", 1, 1, imp_angle_units},  {"lon", 2, 1, imp_angle_units},
    {"roll", 4, 1, imp_angle_units}, {"pitch", 5, 1, imp_angle_units},
    {"yaw", 6, 1, imp_angle_units},  {"gyro", 7, 3, imp_gyro_units},
    {"acc", 10, 3, imp_acc_units},   {"v", IMP_VEL, 3, imp_vel_units},
};

/*
 * Physical bounds on the geodetic columns (doc/robustness.md "Inputs"); a
 * height of 1e300 m ran with exit 0, a longitude error said "|lat| <= 90".
 */
static const struct {
    double lo, hi;
    const char *reason;
} imp_bounds[IMP_N_BASE] = {
    {0.0, 0.0, ""},                                           /* t_s: its own checks */
    {-90.0, 90.0, "deg"},                                     /* lat_deg */
    {-180.0, 360.0, "deg, either convention"},                /* lon_deg */
    {-1000.0, 1e5, "m, as --origin: the Dead Sea to 100 km"}, /* h_m */
    {-1e6, 1e6, "deg, unwrapped turns"},                      /* roll_deg */
    {-90.0, 90.0, "deg"},                                     /* pitch_deg */
    {-1e6, 1e6, "deg, unwrapped turns"},                      /* yaw_deg */
};

/* The log as read: n rows of IMP_ALL numbers, origin metadata. */
typedef struct imp_log {
    size_t n, cap;
    int n_cols;                    /* IMP_MAX_COLS with the IMU columns, else IMP_N_BASE */
    int has_vel;                   /* the v_n, v_e, v_d columns */
    int n_fields;                  /* fields of a row */
    int col_of[IMP_MAX_FIELDS];    /* stored column of each field, −1: another column */
    double factor[IMP_MAX_FIELDS]; /* field × factor = the stored column's unit */
    double *v;                     /* [n][IMP_ALL] */
    int has_origin;
    double origin[3];
    unsigned long first_data_line;
} imp_log;

/* "path:line: what" into err; returns INS_ERR_INPUT. */
static ins_status bad(ins_err *err, const char *path, unsigned long line, const char *what,
                      const char *detail)
{
    ins_err_set(err, "%s:%lu: %s%s", path, line, what, detail);
    return INS_ERR_INPUT;
}

/* A whole field as a finite number. */
static int finite_field(const char *s, double *x)
{
    while (*s == ' ' || *s == '\t') {
        s++;
    }
    char *end = NULL;
    errno = 0;
    *x = strtod(s, &end);
    if (end == s) {
        return 0;
    }
    while (*end == ' ' || *end == '\t' || *end == '\r' || *end == '\n') {
        end++;
    }
    return *end == '\0' && isfinite(*x) && strpbrk(s, "nNiIxX") == NULL;
}

/* "# origin_xxx: value" metadata. */
static ins_status read_meta(imp_log *lg, const char *path, unsigned long line, char *text,
                            int *seen, ins_err *err)
{
    static const char *const keys[3] = {"origin_lat_deg", "origin_lon_deg", "origin_h_m"};
    char *p = text + 1;
    while (*p == ' ') {
        p++;
    }
    for (int i = 0; i < 3; i++) {
        size_t len = strlen(keys[i]);
        if (strncmp(p, keys[i], len) == 0 && p[len] == ':') {
            double x;
            if (!finite_field(p + len + 1, &x)) {
                return bad(err, path, line, keys[i], ": not a finite number");
            }
            if (seen[i]) {
                return bad(err, path, line, keys[i], ": given twice");
            }
            seen[i] = 1;
            lg->origin[i] = x;
        }
    }
    return INS_OK; /* other comments are ignored */
}

/*
 * Which stored column header field f is (*col, −1: another column, ignored)
 * and its factor to the stored unit; 0 with why for a known stem whose unit
 * is not accepted.
 */
static int classify(const char *f, int *col, double *factor, char *why, size_t why_cap)
{
    *col = -1;
    *factor = 1.0;
    if (strcmp(f, "t_s") == 0 || strcmp(f, "h_m") == 0) {
        *col = f[0] == 't' ? 0 : 3;
        return 1;
    }
    for (size_t i = 0; i < sizeof imp_stems / sizeof imp_stems[0]; i++) {
        const size_t l = strlen(imp_stems[i].stem);
        if (strncmp(f, imp_stems[i].stem, l) != 0 || f[l] != '_') {
            continue;
        }
        const char *rest = f + l + 1;
        int axis = 0;
        if (imp_stems[i].n == 3) {
            const char *axes = imp_stems[i].col == IMP_VEL ? "ned" : "xyz";
            const char *p = rest[0] != '\0' ? strchr(axes, rest[0]) : NULL;
            if (p == NULL || rest[1] != '_') {
                return 1; /* acc_norm, gyro_temp: not an axis, another column */
            }
            axis = (int)(p - axes);
            rest += 2;
        }
        const double si = ins_unit_factor(rest, imp_stems[i].units);
        if (si == 0.0) {
            char list[100];
            ins_unit_list(imp_stems[i].units, list, sizeof list);
            snprintf(why, why_cap, "unit '%.20s' (expected %.100s)", rest, list);
            return 0;
        }
        *col = imp_stems[i].col + axis;
        /* the stored unit: deg for the angles, else SI */
        *factor = imp_stems[i].units == imp_angle_units ? si / INS_RAD_PER_DEG : si;
        return 1;
    }
    return 1;
}

/* The header: columns by name in any order (imp_stems); others ignored. */
static ins_status read_header(imp_log *lg, const char *path, unsigned long line, char *text,
                              ins_err *err)
{
    int n = 0, seen[IMP_ALL] = {0};
    char *save = NULL;
    text[strcspn(text, "\r\n")] = '\0';
    for (char *f = strtok_r(text, ",", &save); f != NULL; f = strtok_r(NULL, ",", &save)) {
        while (*f == ' ') {
            f++;
        }
        f[strcspn(f, " \t")] = '\0';
        if (n == IMP_MAX_FIELDS) {
            return bad(err, path, line, "header", " (expected at most 64 columns)");
        }
        char why[160], detail[240];
        int col;
        if (!classify(f, &col, &lg->factor[n], why, sizeof why)) {
            snprintf(detail, sizeof detail, " %d '%.40s': %s", n + 1, f, why);
            return bad(err, path, line, "column", detail);
        }
        if (col >= 0 && seen[col]) {
            snprintf(detail, sizeof detail, " %d '%.40s' repeats %s (expected one column each)",
                     n + 1, f, imp_columns[col]);
            return bad(err, path, line, "column", detail);
        }
        if (col >= 0) {
            seen[col] = 1;
        }
        lg->col_of[n++] = col;
    }
    lg->n_fields = n;
    for (int c = 0; c < IMP_N_BASE; c++) {
        if (!seen[c]) {
            char detail[200];
            snprintf(detail, sizeof detail,
                     " %s (expected t_s, lat_*, lon_*, h_m, roll_*, pitch_*, yaw_* in any order, "
                     "angles in deg or rad)",
                     imp_columns[c]);
            return bad(err, path, line, "no column", detail);
        }
    }
    int imu = 0, vel = 0;
    for (int c = IMP_N_BASE; c < IMP_MAX_COLS; c++) {
        imu += seen[c];
    }
    for (int c = IMP_VEL; c < IMP_ALL; c++) {
        vel += seen[c];
    }
    if ((imu != 0 && imu != IMP_N_IMU) || (vel != 0 && vel != IMP_N_VEL)) {
        return bad(err, path, line, "header",
                   imu != 0 && imu != IMP_N_IMU
                       ? " (expected the six gyro_x_radps .. acc_z_mps2 columns, all or none)"
                       : " (expected the three v_n_mps, v_e_mps, v_d_mps columns, all or none)");
    }
    lg->n_cols = imu ? IMP_MAX_COLS : IMP_N_BASE;
    lg->has_vel = vel != 0;
    return INS_OK;
}

/* One data row, into the stored columns and units. */
static ins_status read_row(imp_log *lg, const char *path, unsigned long line, char *text,
                           ins_err *err)
{
    if (lg->n == lg->cap) {
        size_t cap = lg->cap ? 2 * lg->cap : 1024;
        double *v = cap <= IMP_MAX_SAMPLES ? realloc(lg->v, cap * IMP_ALL * sizeof(double)) : NULL;
        if (v == NULL) {
            ins_err_set(err, "%s:%lu: out of memory (or more than %u samples)", path, line,
                        IMP_MAX_SAMPLES);
            return INS_ERR_NOMEM;
        }
        lg->v = v;
        lg->cap = cap;
    }
    double *row = &lg->v[lg->n * (size_t)IMP_ALL];
    memset(row, 0, IMP_ALL * sizeof *row);
    text[strcspn(text, "\r\n")] = '\0';
    int n = 0;
    char *p = text;
    for (;;) {
        char *comma = strchr(p, ',');
        if (comma != NULL) {
            *comma = '\0';
        }
        if (n == lg->n_fields) {
            return bad(err, path, line, "too many fields", " (expected one per header column)");
        }
        const int col = lg->col_of[n];
        double x = 0.0;
        if (col >= 0 && !finite_field(p, &x)) {
            char detail[160];
            snprintf(detail, sizeof detail, " (field %d): '%.40s' is not a finite number", n + 1,
                     p);
            return bad(err, path, line, imp_columns[col], detail);
        }
        if (col >= 0) {
            row[col] = x * lg->factor[n];
        }
        n++;
        if (comma == NULL) {
            break;
        }
        p = comma + 1;
    }
    if (n != lg->n_fields) {
        return bad(err, path, line, "too few fields", " (expected one per header column)");
    }
    for (int c = 1; c < IMP_N_BASE; c++) {
        if (row[c] < imp_bounds[c].lo || row[c] > imp_bounds[c].hi) {
            char detail[200];
            snprintf(detail, sizeof detail, ": %.6g is out of range (expected %g to %g %s)", row[c],
                     imp_bounds[c].lo, imp_bounds[c].hi, imp_bounds[c].reason);
            return bad(err, path, line, imp_columns[c], detail);
        }
    }
    for (int c = IMP_VEL; c < IMP_ALL && lg->has_vel; c++) {
        if (!(fabs(row[c]) <= IMP_MAX_SPEED_MPS)) {
            char detail[200];
            snprintf(detail, sizeof detail,
                     ": %.6g m/s is out of range (expected |v| <= %g m/s, a trajectory's bound)",
                     row[c], IMP_MAX_SPEED_MPS);
            return bad(err, path, line, imp_columns[c], detail);
        }
    }
    if (lg->n == 0) {
        lg->first_data_line = line;
    }
    lg->n++;
    return INS_OK;
}

/* Time base strictly increasing and uniform. */
static ins_status check_times(const imp_log *lg, const char *path, ins_err *err)
{
    const size_t n = lg->n, w = (size_t)IMP_ALL;
    const double mean = (lg->v[(n - 1) * w] - lg->v[0]) / (double)(n - 1);
    /* judged against the median step: a gap is named at its own line */
    const double typical = traj_median_step(lg->v, n, w, mean);
    for (size_t k = 1; k < n; k++) {
        const double step = lg->v[k * w] - lg->v[(k - 1) * w];
        if (!(step > 0.0) || fabs(step - typical) > IMP_UNIFORM_REL_TOL * typical) {
            char detail[200];
            const long missing = traj_missing_samples(step, typical, IMP_UNIFORM_REL_TOL);
            if (missing > 0) {
                snprintf(detail, sizeof detail,
                         ": step %.10g s is %ld steps of %.10g s: %ld sample%s missing before "
                         "this line (expected uniform steps)",
                         step, missing + 1, typical, missing, missing == 1 ? "" : "s");
            } else {
                snprintf(detail, sizeof detail,
                         ": step %.10g s (expected strictly increasing, uniform steps of %.10g s)",
                         step, typical);
            }
            return bad(err, path, lg->first_data_line + k, "t_s", detail);
        }
    }
    const double rate_hz = 1.0 / typical;
    if (!(rate_hz >= TRAJ_IMPORT_MIN_RATE_HZ && rate_hz <= TRAJ_IMPORT_MAX_RATE_HZ)) {
        char detail[200];
        snprintf(detail, sizeof detail,
                 ": steps of %.10g s are a rate of %.6g Hz (expected %g Hz to %g kHz, the "
                 "rates a run takes%s)",
                 typical, rate_hz, TRAJ_IMPORT_MIN_RATE_HZ, TRAJ_IMPORT_MAX_RATE_HZ / 1e3,
                 rate_hz < TRAJ_IMPORT_MIN_RATE_HZ && rate_hz * 1e3 >= TRAJ_IMPORT_MIN_RATE_HZ
                     ? "; t_s is in seconds: time stamps in milliseconds?"
                     : "");
        return bad(err, path, lg->first_data_line + 1, "t_s", detail);
    }
    return INS_OK;
}

static ins_status read_log(const char *path, imp_log *lg, ins_err *err)
{
    FILE *f = NULL;
    ins_status opened = ins_infile_open(path, "geodetic log", 0, &f, NULL, err);
    if (opened != INS_OK) {
        return opened;
    }
    char *text = NULL;
    size_t size = 0;
    unsigned long line = 0;
    int header = 0, seen[3] = {0, 0, 0};
    ins_status st = INS_OK;
    ssize_t got;
    while (st == INS_OK && (got = getline(&text, &size, f)) != -1) {
        line++;
        char *start;
        const char *wrong = ins_infile_line(text, (size_t)got, line, &start);
        if (wrong != NULL) {
            st = bad(err, path, line, wrong, "");
            break;
        }
        if (start != text) {
            memmove(text, start, strlen(start) + 1); /* the byte order mark */
        }
        if (text[strspn(text, " \t\r\n")] == '\0') {
            continue; /* blank */
        }
        if (text[0] == '#') {
            st = header ? bad(err, path, line, "comment among the data",
                              " (expected '#' lines only before the header)")
                        : read_meta(lg, path, line, text, seen, err);
        } else if (!header) {
            st = read_header(lg, path, line, text, err);
            header = 1;
        } else {
            st = read_row(lg, path, line, text, err);
        }
    }
    const int io = ferror(f);
    free(text);
    fclose(f);
    if (st != INS_OK) {
        return st;
    }
    if (io) {
        ins_err_set(err, "%s: read error", path);
        return INS_ERR_IO;
    }
    if (!header) {
        return bad(err, path, line ? line : 1, "no header",
                   " (expected t_s,lat_deg,lon_deg,h_m,roll_deg,pitch_deg,yaw_deg)");
    }
    if (seen[0] + seen[1] + seen[2] != 0 && seen[0] + seen[1] + seen[2] != 3) {
        return bad(err, path, 1, "origin metadata incomplete",
                   " (expected all of origin_lat_deg, origin_lon_deg, origin_h_m, or none)");
    }
    lg->has_origin = seen[0];
    if (lg->n < 2 * (TRAJ_IMPORT_DEGREE + 1)) {
        char detail[96];
        snprintf(detail, sizeof detail, ": %zu samples (expected at least %d for the fits)", lg->n,
                 2 * (TRAJ_IMPORT_DEGREE + 1));
        return bad(err, path, line, "too short", detail);
    }
    return check_times(lg, path, err);
}

/* ---- fits ---------------------------------------------------------------- */

/*
 * Weights of the least-squares polynomial of degree TRAJ_IMPORT_DEGREE
 * through the samples lo..hi at offsets (k − c)·h: w[d][j] so that the d-th
 * derivative at sample c is Σ_j w[d][j]·y[lo + j] (d = 0, 1, 2). Normal
 * equations in the scaled variable u = (k − c)/m, solved by Gaussian
 * elimination with partial pivoting (5 × 5, well conditioned for |u| ≤ 2).
 */
static void fit_weights(size_t lo, size_t hi, size_t c, double h, double m, double *w[3])
{
    enum { P = TRAJ_IMPORT_DEGREE + 1 };
    const size_t len = hi - lo + 1;
    double a[P][P] = {{0}}, inv[P][P] = {{0}};
    for (size_t j = 0; j < len; j++) {
        const double u = ((double)(lo + j) - (double)c) / m;
        double pw[2 * P];
        pw[0] = 1.0;
        for (int i = 1; i < 2 * P; i++) {
            pw[i] = pw[i - 1] * u;
        }
        for (int r = 0; r < P; r++) {
            for (int q = 0; q < P; q++) {
                a[r][q] += pw[r + q];
            }
        }
    }
    for (int i = 0; i < P; i++) {
        inv[i][i] = 1.0;
    }
    for (int col = 0; col < P; col++) {
        int piv = col;
        for (int r = col + 1; r < P; r++) {
            if (fabs(a[r][col]) > fabs(a[piv][col])) {
                piv = r;
            }
        }
        for (int q = 0; q < P; q++) {
            double t = a[col][q];
            a[col][q] = a[piv][q];
            a[piv][q] = t;
            t = inv[col][q];
            inv[col][q] = inv[piv][q];
            inv[piv][q] = t;
        }
        for (int r = 0; r < P; r++) {
            if (r != col) {
                const double f = a[r][col] / a[col][col];
                for (int q = 0; q < P; q++) {
                    a[r][q] -= f * a[col][q];
                    inv[r][q] -= f * inv[col][q];
                }
            }
        }
    }
    const double scale[3] = {1.0, 1.0 / (m * h), 2.0 / (m * h * m * h)}; /* d/dt = d/du/(m·h) */
    for (int d = 0; d < 3; d++) {
        for (size_t j = 0; j < len; j++) {
            const double u = ((double)(lo + j) - (double)c) / m;
            double s = 0.0, pw = 1.0;
            for (int q = 0; q < P; q++) {
                s += inv[d][q] / a[d][d] * pw;
                pw *= u;
            }
            w[d][j] = s * scale[d];
        }
    }
}

/* ---- the continuous-time model ------------------------------------------ */

enum { IMP_N_CH = 6 }; /* p_n, p_e, p_d, roll, pitch, yaw (unwrapped) */

typedef struct imp_model {
    size_t n;
    double t0_s, h_s;
    double *q;            /* [n][IMP_N_CH][3]: value, d/dt, d²/dt² at the samples */
    double smooth_used_s; /* the half-width the fits used (fit_all): half · h */
} imp_model;

/* Quintic Hermite value and derivatives (d/dt, d²/dt²) of channel ch at t. */
static void imp_hermite(const imp_model *m, int ch, double t_s, double out[3])
{
    double u = (t_s - m->t0_s) / m->h_s;
    size_t k = u <= 0.0 ? 0 : (size_t)u;
    if (k > m->n - 2) {
        k = m->n - 2;
    }
    u -= (double)k;
    const double *q0 = &m->q[(k * IMP_N_CH + (size_t)ch) * 3];
    const double *q1 = &m->q[((k + 1) * IMP_N_CH + (size_t)ch) * 3];
    const double h = m->h_s, u2 = u * u, u3 = u2 * u, u4 = u3 * u, u5 = u4 * u;
    const double c[6] = {q0[0], h * q0[1], h * h * q0[2], q1[0], h * q1[1], h * h * q1[2]};
    const double H[3][6] = {{1 - 10 * u3 + 15 * u4 - 6 * u5, u - 6 * u3 + 8 * u4 - 3 * u5,
                             0.5 * (u2 - 3 * u3 + 3 * u4 - u5), 10 * u3 - 15 * u4 + 6 * u5,
                             -4 * u3 + 7 * u4 - 3 * u5, 0.5 * (u3 - 2 * u4 + u5)},
                            {-30 * u2 + 60 * u3 - 30 * u4, 1 - 18 * u2 + 32 * u3 - 15 * u4,
                             0.5 * (2 * u - 9 * u2 + 12 * u3 - 5 * u4), 30 * u2 - 60 * u3 + 30 * u4,
                             -12 * u2 + 28 * u3 - 15 * u4, 0.5 * (3 * u2 - 8 * u3 + 5 * u4)},
                            {-60 * u + 180 * u2 - 120 * u3, -36 * u + 96 * u2 - 60 * u3,
                             0.5 * (2 - 18 * u + 36 * u2 - 20 * u3), 60 * u - 180 * u2 + 120 * u3,
                             -24 * u + 84 * u2 - 60 * u3, 0.5 * (6 * u - 24 * u2 + 20 * u3)}};
    for (int d = 0; d < 3; d++) {
        out[d] = 0.0;
        for (int i = 0; i < 6; i++) {
            out[d] += H[d][i] * c[i];
        }
    }
    out[1] /= h;
    out[2] /= h * h;
}

static void imp_eval(const void *model, double t_s, gen_kin *kin)
{
    const imp_model *m = model;
    for (int i = 0; i < 3; i++) {
        double p[3], a[3];
        imp_hermite(m, i, t_s, p);
        imp_hermite(m, 3 + i, t_s, a);
        kin->v_n_mps[i] = p[1];
        kin->a_n_mps2[i] = p[2];
        kin->att_rad[i] = a[0];
        kin->att_rate_radps[i] = a[1];
    }
}

static size_t imp_breaks(const void *model, double *t_s, size_t max)
{
    (void)model; /* C² at the samples, smooth between: quadrature needs no splits */
    (void)t_s;
    (void)max;
    return 0;
}

static const gen_model_type model_imported = {"imported geodetic log, local polynomial fits",
                                              imp_eval, imp_breaks};

/* ---- conversion ------------------------------------------------------------ */

/* NED positions and attitude in the origin's frame (yaw unwrapped) into
 * y[k][IMP_N_CH]. */
static ins_status to_origin_frame(const imp_log *lg, const ins_geo_origin *org, double *y,
                                  double *v0, ins_err *err)
{
    const size_t n = lg->n, w = (size_t)IMP_ALL;
    double *lla = malloc(3 * n * sizeof(double)), *ned = malloc(3 * n * sizeof(double));
    double *c = malloc(9 * n * sizeof(double));
    ins_status st = lla && ned && c ? INS_OK : INS_ERR_NOMEM;
    for (size_t k = 0; k < n && st == INS_OK; k++) {
        memcpy(&lla[3 * k], &lg->v[k * w + 1], 3 * sizeof(double));
    }
    if (st == INS_OK) {
        st = ins_geo_to_ned(org, n, lla, ned, c, err);
    } else {
        ins_err_set(err, "out of memory for %zu log samples", n);
    }
    for (size_t k = 0; k < n && st == INS_OK; k++) {
        double att[3], cb[3][3], cn[3][3];
        for (int i = 0; i < 3; i++) {
            att[i] = lg->v[k * w + 4 + (size_t)i] * INS_RAD_PER_DEG;
        }
        ins_dcm_from_euler(att, cb);
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) {
                cn[i][j] = 0.0;
                for (int l = 0; l < 3; l++) {
                    cn[i][j] += c[9 * k + 3 * (size_t)i + (size_t)l] * cb[l][j];
                }
            }
        }
        if (v0 != NULL) { /* the log's local-NED velocity in the origin's frame: C_n^n0·v_n */
            for (int i = 0; i < 3; i++) {
                v0[3 * k + (size_t)i] = 0.0;
                for (int l = 0; l < 3; l++) {
                    v0[3 * k + (size_t)i] +=
                        c[9 * k + 3 * (size_t)i + (size_t)l] * lg->v[k * w + IMP_VEL + (size_t)l];
                }
            }
        }
        double *yk = &y[k * IMP_N_CH];
        memcpy(yk, &ned[3 * k], 3 * sizeof(double));
        yk[3] = atan2(cn[2][1], cn[2][2]);
        yk[4] = -asin(fmax(-1.0, fmin(1.0, cn[2][0])));
        const double yaw = atan2(cn[1][0], cn[0][0]);
        const double ref = k == 0 ? yaw : y[(k - 1) * IMP_N_CH + 5];
        yk[5] = ref + remainder(yaw - ref, 2.0 * INS_PI);
    }
    free(lla);
    free(ned);
    free(c);
    return st;
}

/* Local polynomial fits of every channel at every sample into m->q. */
static ins_status fit_all(const double *y, size_t n, double h, double smooth_s, imp_model *m,
                          ins_err *err)
{
    size_t half = (size_t)ceil(smooth_s / h - 1e-9);
    if (half < TRAJ_IMPORT_DEGREE) {
        half = TRAJ_IMPORT_DEGREE; /* at least degree + 1 samples on each side */
    }
    if (2 * half + 1 > n) {
        half = (n - 1) / 2;
    }
    const size_t len = 2 * half + 1;
    m->smooth_used_s = (double)half * h;
    double *wbuf = malloc(3 * len * sizeof(double));
    if (wbuf == NULL) {
        ins_err_set(err, "out of memory for the fits");
        return INS_ERR_NOMEM;
    }
    double *w[3] = {wbuf, wbuf + len, wbuf + 2 * len};
    for (size_t c = 0; c < n; c++) {
        size_t lo = c >= half ? c - half : 0;
        if (lo + len > n) {
            lo = n - len;
        }
        fit_weights(lo, lo + len - 1, c, h, (double)half, w);
        for (int ch = 0; ch < IMP_N_CH; ch++) {
            double *q = &m->q[(c * IMP_N_CH + (size_t)ch) * 3];
            for (int d = 0; d < 3; d++) {
                double s = 0.0;
                for (size_t j = 0; j < len; j++) {
                    s += w[d][j] * y[(lo + j) * IMP_N_CH + (size_t)ch];
                }
                q[d] = s;
            }
        }
    }
    free(wbuf);
    return INS_OK;
}

void traj_import_opts_init(traj_import_opts *o)
{
    memset(o, 0, sizeof *o);
    o->smooth_s = TRAJ_IMPORT_SMOOTH_S;
    o->g_mps2 = 9.81;
}

/* Sample the model into a trajectory; keep the log's IMU columns if any. */
static ins_status build(const imp_log *lg, const ins_geo_origin *org, const imp_model *m,
                        const traj_import_opts *o, const char *path, traj **out, ins_err *err)
{
    const double span_s = (double)(lg->n - 1) * m->h_s;
    const double fs_hz = o->rate_hz > 0.0 ? o->rate_hz : 1.0 / m->h_s;
    const double n_real = o->rate_hz > 0.0 ? floor(span_s * fs_hz + 1e-9) + 1.0 : (double)lg->n;
    if (o->rate_hz > 0.0 && lg->n_cols == IMP_MAX_COLS) {
        ins_err_set(err,
                    "%s: --rate-hz resamples the smooth model of positions and attitude; the "
                    "log's gyro and acc columns cannot be resampled (expected a log without "
                    "them, or its own rate)",
                    path);
        return INS_ERR_INPUT;
    }
    if (!(n_real >= 2.0 && n_real <= (double)IMP_MAX_SAMPLES)) {
        ins_err_set(err, "%s: %.6g s at %.6g Hz is %.6g samples (expected 2 to %u)", path, span_s,
                    fs_hz, n_real, IMP_MAX_SAMPLES);
        return INS_ERR_INPUT;
    }
    traj *tr = traj_alloc((size_t)n_real);
    if (tr == NULL) {
        ins_err_set(err, "out of memory for %.0f samples", n_real);
        return INS_ERR_NOMEM;
    }
    double p0[3];
    for (int i = 0; i < 3; i++) {
        p0[i] = m->q[(size_t)i * 3];
    }
    traj_gen_sample(&model_imported, m, m->t0_s, fs_hz, p0, o->g_mps2, tr);
    if (lg->n_cols == IMP_MAX_COLS) {
        for (size_t k = 0; k < lg->n; k++) {
            for (int i = 0; i < 3; i++) {
                tr->gyro_radps[3 * k + i] = lg->v[k * IMP_ALL + IMP_N_BASE + (size_t)i];
                tr->acc_mps2[3 * k + i] = lg->v[k * IMP_ALL + IMP_N_BASE + 3 + (size_t)i];
            }
        }
    }
    tr->has_origin = 1;
    tr->origin_lat_deg = org->lat_deg;
    tr->origin_lon_deg = org->lon_deg;
    tr->origin_h_m = org->h_m;
    const char *base = strrchr(path, '/');
    snprintf(tr->generator, sizeof tr->generator, "strapsim import (%s)", model_imported.name);
    snprintf(tr->notes, sizeof tr->notes,
             "import_log: %s\n"
             "import_method: GeographicLib LocalCartesian; local least-squares polynomial of "
             "degree %d over +-%.6g s per sample (asked +-%.6g s; at least %d samples each "
             "side), quintic Hermite between samples\n"
             "import_imu: %s\n"
             "import_rate_hz: %.10g (the log's %.10g Hz%s)\n",
             base ? base + 1 : path, TRAJ_IMPORT_DEGREE, m->smooth_used_s, o->smooth_s,
             TRAJ_IMPORT_DEGREE,
             lg->n_cols == IMP_MAX_COLS ? "gyro and acc columns of the log"
                                        : "derived from positions and attitude",
             fs_hz, 1.0 / m->h_s, o->rate_hz > 0.0 ? ", resampled through the model" : "");
    *out = tr;
    return INS_OK;
}

/* The smooth model's velocity at the log's samples against the log's (traj_import_report). */
static void velocity_check(const imp_model *m, const double *v0, size_t n, traj_import_report *rep)
{
    double sum2 = 0.0;
    for (size_t k = 0; k < n; k++) {
        gen_kin kin;
        memset(&kin, 0, sizeof kin);
        imp_eval(m, m->t0_s + (double)k * m->h_s, &kin);
        double d2 = 0.0;
        for (int i = 0; i < 3; i++) {
            const double d = kin.v_n_mps[i] - v0[3 * k + (size_t)i];
            d2 += d * d;
        }
        sum2 += d2;
        if (!(sqrt(d2) <= rep->vel_max_mps)) {
            rep->vel_max_mps = sqrt(d2);
            rep->vel_max_t_s = (double)k * m->h_s;
        }
    }
    rep->has_velocity = 1;
    rep->vel_rms_mps = sqrt(sum2 / (double)n);
}

ins_status traj_import_geodetic(const char *path, const traj_import_opts *o, traj **out,
                                ins_err *err)
{
    return traj_import_geodetic_ex(path, o, out, NULL, err);
}

ins_status traj_import_geodetic_ex(const char *path, const traj_import_opts *o, traj **out,
                                   traj_import_report *report, ins_err *err)
{
    traj_import_report rep_own;
    traj_import_report *rep = report != NULL ? report : &rep_own;
    memset(rep, 0, sizeof *rep);
    if (!(isfinite(o->smooth_s) && o->smooth_s > 0.0 && isfinite(o->g_mps2) && o->g_mps2 > 0.0)) {
        ins_err_set(err, "traj_import_geodetic: smooth_s %g s, g %g m/s2 (expected > 0)",
                    o->smooth_s, o->g_mps2);
        return INS_ERR_INPUT;
    }
    imp_log lg = {0};
    ins_status st = read_log(path, &lg, err);
    imp_model m = {0};
    double *y = NULL, *v0 = NULL;
    ins_geo_origin org = {0, 0, 0};
    if (st == INS_OK) {
        const size_t w = (size_t)IMP_ALL;
        org = o->has_origin ? (ins_geo_origin){o->origin_lat_deg, o->origin_lon_deg, o->origin_h_m}
              : lg.has_origin ? (ins_geo_origin){lg.origin[0], lg.origin[1], lg.origin[2]}
                              : (ins_geo_origin){lg.v[1], lg.v[2], lg.v[3]};
        m.n = lg.n;
        m.t0_s = lg.v[0];
        m.h_s = (lg.v[(lg.n - 1) * w] - lg.v[0]) / (double)(lg.n - 1);
        y = malloc(lg.n * IMP_N_CH * sizeof(double));
        m.q = malloc(lg.n * IMP_N_CH * 3 * sizeof(double));
        v0 = lg.has_vel ? malloc(3 * lg.n * sizeof(double)) : NULL;
        if (y == NULL || m.q == NULL || (lg.has_vel && v0 == NULL)) {
            ins_err_set(err, "%s: out of memory for %zu samples", path, lg.n);
            st = INS_ERR_NOMEM;
        }
    }
    if (st == INS_OK) {
        st = to_origin_frame(&lg, &org, y, v0, err);
    }
    if (st == INS_OK) {
        st = fit_all(y, lg.n, m.h_s, o->smooth_s, &m, err);
    }
    if (st == INS_OK && v0 != NULL) {
        velocity_check(&m, v0, lg.n, rep);
    }
    if (st == INS_OK) {
        st = build(&lg, &org, &m, o, path, out, err);
    }
    if (st == INS_OK && o->has_odo_vehicle) { /* the odometry columns of a known vehicle */
        ins_err oe;
        st = traj_odo_attach(*out, &o->odo_vehicle, &oe);
        if (st != INS_OK) { /* the columns of this log's motion: name the log */
            ins_err_set(err, "%s: %s", path, oe.msg);
            traj_free(*out);
            *out = NULL;
        }
    }
    free(y);
    free(v0);
    free(m.q);
    free(lg.v);
    return st;
}
