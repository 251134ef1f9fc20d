/*
 * traj_csv.c - the trajectory's CSV reader with validation and its writer
 * (doc/DESIGN.md "Trajectory file (CSV)"); the type itself is in traj.c.
 *
 * File layout:
 *   # key: value          metadata lines (only before the header)
 *   t_s,p_n_m,...         one header row, the 19 columns of traj.h in order,
 *                         optionally the 4 odometry columns after them
 *   0,0,...               one row per sample, 19 (23) finite numbers each
 *
 * Numbers are parsed with strtod (the C locale's decimal point: a program
 * that calls setlocale must keep LC_NUMERIC = "C").
 */
#include "traj.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>

#include "ins_infile.h"
#include "ins_outfile.h"
#include "traj_steps.h"

const char *const traj_column_names[TRAJ_N_COLUMNS] = {
    "t_s",          "p_n_m",        "p_e_m",        "p_d_m",       "v_n_mps",
    "v_e_mps",      "v_d_mps",      "roll_rad",     "pitch_rad",   "yaw_rad",
    "gyro_x_radps", "gyro_y_radps", "gyro_z_radps", "acc_x_mps2",  "acc_y_mps2",
    "acc_z_mps2",   "grav_x_mps2",  "grav_y_mps2",  "grav_z_mps2",
};

const char *const traj_odo_column_names[TRAJ_N_ODO_COLUMNS] = {"wheel_rear_mps", "wheel_front_mps",
                                                               "road_wheel_rad", "steer_wheel_rad"};

/* Relative tolerance of the uniform time base: |step − mean| ≤ this·mean. */
#define TRAJ_UNIFORM_REL_TOL 1e-6

/* Longest excerpt of a bad field quoted in a message (bytes). */
#define TRAJ_QUOTE_BYTES 40

/* Largest trajectory file read (bytes): 1 GiB, about 3 million rows of the
 * shipped file's width (hours at 200 Hz), at most 28 million rows of 19
 * one-digit fields, 4.3 GB of doubles. */
#define TRAJ_MAX_FILE_BYTES (1ULL << 30)

/* The sample-k value of column c (0 ≤ c < TRAJ_MAX_COLUMNS; the odometry's
 * only when tr has them), as in the file. */
static double *column_slot(const traj *tr, size_t k, int c)
{
    if (c == 0) {
        return &tr->t_s[k];
    }
    if (c >= TRAJ_N_COLUMNS) {
        double *const odo[TRAJ_N_ODO_COLUMNS] = {tr->wheel_rear_mps, tr->wheel_front_mps,
                                                 tr->road_wheel_rad, tr->steer_wheel_rad};
        return &odo[c - TRAJ_N_COLUMNS][k];
    }
    double *const arrays[6] = {tr->p_n_m,      tr->v_n_mps,  tr->att_rad,
                               tr->gyro_radps, tr->acc_mps2, tr->grav_mps2};
    return &arrays[(c - 1) / 3][3 * k + (size_t)((c - 1) % 3)];
}

/* ------------------------------------------------------------------------ */
/* Text helpers                                                             */
/* ------------------------------------------------------------------------ */

/* Strip leading and trailing blanks (space, tab) in place; returns the start. */
static char *trim_blanks(char *s)
{
    while (*s == ' ' || *s == '\t') {
        s++;
    }
    size_t len = strlen(s);
    while (len > 0 && (s[len - 1] == ' ' || s[len - 1] == '\t')) {
        s[--len] = '\0';
    }
    return s;
}

/*
 * Split line at commas in place. Up to max_fields field starts (blank
 * trimmed) go to fields[]; returns the total number of fields on the line,
 * which may exceed max_fields.
 */
static size_t split_fields(char *line, char **fields, size_t max_fields)
{
    size_t count = 0;
    char *start = line;
    for (;;) {
        char *comma = strchr(start, ',');
        if (comma != NULL) {
            *comma = '\0';
        }
        if (count < max_fields) {
            fields[count] = trim_blanks(start);
        }
        count++;
        if (comma == NULL) {
            return count;
        }
        start = comma + 1;
    }
}

/*
 * Parse s as one finite double (strtod, the whole text must be consumed).
 * Returns 0 and *x, 1 for empty, 2 for not a number, 3 for NaN/Inf/overflow.
 */
static int parse_finite(const char *s, double *x)
{
    if (*s == '\0') {
        return 1;
    }
    char *end = NULL;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end != '\0') {
        return 2;
    }
    if (!isfinite(v)) {
        return 3;
    }
    *x = v;
    return 0;
}

/* Index of name among the column names, or -1. */
static int column_index(const char *name)
{
    for (int c = 0; c < TRAJ_N_COLUMNS; c++) {
        if (strcmp(name, traj_column_names[c]) == 0) {
            return c;
        }
    }
    return -1;
}

/* The name of column c (0 ≤ c < TRAJ_MAX_COLUMNS). */
static const char *column_name(int c)
{
    return c < TRAJ_N_COLUMNS ? traj_column_names[c] : traj_odo_column_names[c - TRAJ_N_COLUMNS];
}

/* The columns of tr in its file: 19, or 23 with the odometry. */
static int traj_columns(const traj *tr)
{
    return traj_has_odometry(tr) ? TRAJ_MAX_COLUMNS : TRAJ_N_COLUMNS;
}

/* Metadata keys the reader interprets (everything else is a comment). */
static const char *const known_meta_keys[] = {
    "origin_lat_deg", "origin_lon_deg", "origin_h_m", "gravity_mps2", "generator",
};
#define N_KNOWN_META (sizeof known_meta_keys / sizeof known_meta_keys[0])

/*
 * Split a metadata text "key: value" in place. Returns the index into
 * known_meta_keys and *value (blank trimmed), or -1 when the line is not a
 * known key (a comment).
 */
static int meta_known_key(char *text, char **value)
{
    while (*text == ' ' || *text == '\t') {
        text++;
    }
    char *colon = strchr(text, ':');
    if (colon == NULL) {
        return -1;
    }
    size_t klen = (size_t)(colon - text);
    while (klen > 0 && (text[klen - 1] == ' ' || text[klen - 1] == '\t')) {
        klen--;
    }
    for (size_t i = 0; i < N_KNOWN_META; i++) {
        if (strlen(known_meta_keys[i]) == klen && strncmp(text, known_meta_keys[i], klen) == 0) {
            if (value != NULL) {
                *value = trim_blanks(colon + 1);
            }
            return (int)i;
        }
    }
    return -1;
}

/* ------------------------------------------------------------------------ */
/* Problem list                                                             */
/* ------------------------------------------------------------------------ */

/* ------------------------------------------------------------------------ */
/* Reader                                                                   */
/* ------------------------------------------------------------------------ */

/* Everything the reader holds while it goes through a file. */
typedef struct reader {
    const char *path;
    FILE *fp;
    char *line; /* getline buffer */
    size_t line_cap;
    size_t lineno; /* 1-based number of the current line */
    double *rows;  /* row-major, n_cols per row */
    int n_cols;    /* TRAJ_N_COLUMNS, or TRAJ_MAX_COLUMNS with the odometry columns */
    size_t n_rows, cap_rows;
    size_t first_data_line; /* line number of row 0 */
    size_t blank_line;      /* first blank line after the data began, 0 if none */
    size_t n_rejected;      /* data lines refused (not in rows) */
    int gap_in_data;        /* 1 when an empty line was found inside the data */
    ins_problems problems;  /* what is wrong so far */
    /* metadata */
    int have_meta[N_KNOWN_META];
    double meta_num[N_KNOWN_META];
    char generator[TRAJ_TEXT_BYTES];
    char notes[TRAJ_NOTES_BYTES];
    size_t notes_len;
} reader;

/* Units of the numeric metadata keys, for messages (index as known_meta_keys). */
static const char *const meta_units[N_KNOWN_META] = {"deg", "deg", "m", "m/s²", ""};

/* Keep a comment or unknown-key line (text, len bytes) in the notes while it fits. */
static void keep_note(reader *rd, const char *text, size_t len)
{
    if (rd->notes_len + len + 2 <= sizeof rd->notes) {
        memcpy(rd->notes + rd->notes_len, text, len);
        rd->notes_len += len;
        rd->notes[rd->notes_len++] = '\n';
        rd->notes[rd->notes_len] = '\0';
    }
}

/* The generator text of a "# generator:" line. */
static ins_status meta_generator(reader *rd, const char *value, ins_err *err)
{
    size_t len = strlen(value);
    if (len >= sizeof rd->generator) {
        ins_err_set(err, "%s:%zu: generator text of %zu bytes (expected at most %d)", rd->path,
                    rd->lineno, len, TRAJ_TEXT_BYTES - 1);
        return INS_ERR_INPUT;
    }
    memcpy(rd->generator, value, len + 1);
    return INS_OK;
}

/* The value of numeric metadata key `key`: a finite number within its range. */
static ins_status meta_number(reader *rd, int key, const char *value, ins_err *err)
{
    const char *name = known_meta_keys[key];
    double x = 0.0;
    int bad = parse_finite(value, &x);
    if (bad == 1) {
        ins_err_set(err, "%s:%zu: metadata %s is empty (expected a finite number in %s)", rd->path,
                    rd->lineno, name, meta_units[key]);
        return INS_ERR_INPUT;
    }
    if (bad != 0) {
        ins_err_set(err, "%s:%zu: metadata %s: '%.*s' %s (expected a finite number in %s)",
                    rd->path, rd->lineno, name, TRAJ_QUOTE_BYTES, value,
                    bad == 2 ? "is not a number" : "is not finite", meta_units[key]);
        return INS_ERR_INPUT;
    }
    const char *range = NULL;
    if (strcmp(name, "origin_lat_deg") == 0 && fabs(x) > 90.0) {
        range = "a latitude in [-90, 90] deg";
    } else if (strcmp(name, "origin_lon_deg") == 0 && fabs(x) > 360.0) {
        range = "a longitude in [-360, 360] deg";
    } else if (strcmp(name, "gravity_mps2") == 0 && !(x > 0.0)) {
        range = "a gravity magnitude > 0 m/s²";
    }
    if (range != NULL) {
        ins_err_set(err, "%s:%zu: metadata %s: %.15g is out of range (expected %s)", rd->path,
                    rd->lineno, name, x, range);
        return INS_ERR_INPUT;
    }
    rd->meta_num[key] = x;
    return INS_OK;
}

/* Handle one '#' line before the header (text = after '#'). */
static ins_status read_meta(reader *rd, char *text, ins_err *err)
{
    if (*text == ' ') {
        text++;
    }
    size_t text_len = strlen(text);
    /* meta_known_key edits the text only when it finds a known key */
    char *value = NULL;
    int key = meta_known_key(text, &value);
    if (key < 0) {
        keep_note(rd, text, text_len); /* a comment or an unknown key: kept verbatim */
        return INS_OK;
    }
    const char *name = known_meta_keys[key];
    if (rd->have_meta[key]) {
        ins_err_set(err, "%s:%zu: duplicate metadata key '%s' (expected each key at most once)",
                    rd->path, rd->lineno, name);
        return INS_ERR_INPUT;
    }
    rd->have_meta[key] = 1;
    if (strcmp(name, "generator") == 0) {
        return meta_generator(rd, value, err);
    }
    return meta_number(rd, key, value, err);
}

/* Header check: no empty name among the first `shown` fields f[]. */
static ins_status header_no_empty(const reader *rd, char **f, size_t shown, ins_err *err)
{
    for (size_t j = 0; j < shown; j++) {
        if (f[j][0] == '\0' && j < TRAJ_N_COLUMNS) {
            ins_err_set(err, "%s:%zu: empty column name at position %zu (expected '%s')", rd->path,
                        rd->lineno, j + 1, traj_column_names[j]);
            return INS_ERR_INPUT;
        }
        if (f[j][0] == '\0') {
            ins_err_set(err,
                        "%s:%zu: empty column name at position %zu (expected %d columns, the "
                        "last grav_z_mps2; a trailing comma?)",
                        rd->path, rd->lineno, j + 1, TRAJ_N_COLUMNS);
            return INS_ERR_INPUT;
        }
    }
    return INS_OK;
}

/* Header check: no name given twice among the first `shown` fields f[]. */
static ins_status header_no_duplicate(const reader *rd, char **f, size_t shown, ins_err *err)
{
    for (size_t j = 1; j < shown; j++) {
        for (size_t i = 0; i < j; i++) {
            if (strcmp(f[i], f[j]) == 0) {
                ins_err_set(err,
                            "%s:%zu: duplicate column '%.*s' at positions %zu and %zu (expected "
                            "'%s' at position %zu)",
                            rd->path, rd->lineno, TRAJ_QUOTE_BYTES, f[j], i + 1, j + 1,
                            j < TRAJ_N_COLUMNS ? traj_column_names[j] : "nothing", j + 1);
                return INS_ERR_INPUT;
            }
        }
    }
    return INS_OK;
}

/*
 * Header check, position by position: the first field that is not the
 * expected name is reported as missing, out of order or unknown (count:
 * fields on the line, shown: of them in f[]).
 */
static ins_status header_in_order(const reader *rd, char **f, size_t shown, size_t count,
                                  ins_err *err)
{
    for (size_t i = 0; i < shown && i < TRAJ_N_COLUMNS; i++) {
        if (strcmp(f[i], traj_column_names[i]) == 0) {
            continue;
        }
        int known = column_index(f[i]);
        int expected_present = 0;
        for (size_t j = 0; j < shown; j++) {
            expected_present |= strcmp(f[j], traj_column_names[i]) == 0;
        }
        if (!expected_present && (count < TRAJ_N_COLUMNS || known >= 0)) {
            ins_err_set(err, "%s:%zu: missing column '%s' (expected at position %zu)", rd->path,
                        rd->lineno, traj_column_names[i], i + 1);
        } else if (known >= 0) {
            ins_err_set(err,
                        "%s:%zu: column %zu is '%s' (expected '%s': the columns must come in the "
                        "order of doc/DESIGN.md)",
                        rd->path, rd->lineno, i + 1, f[i], traj_column_names[i]);
        } else {
            ins_err_set(err, "%s:%zu: unknown column '%.*s' at position %zu (expected '%s')",
                        rd->path, rd->lineno, TRAJ_QUOTE_BYTES, f[i], i + 1, traj_column_names[i]);
        }
        return INS_ERR_INPUT;
    }
    return INS_OK;
}

/* The index of name among the odometry columns, -1 if it is none of them. */
static int odo_column_index(const char *name)
{
    for (int c = 0; c < TRAJ_N_ODO_COLUMNS; c++) {
        if (strcmp(name, traj_odo_column_names[c]) == 0) {
            return c;
        }
    }
    return -1;
}

/*
 * Header check of the fields after the 19 (e[0..m-1], m >= 1, the first an
 * odometry column's name): all four odometry columns in their order, nothing
 * after them (trajectories/README.md "Odometry columns").
 */
static ins_status header_odometry(const reader *rd, char **e, size_t m, ins_err *err)
{
    for (size_t i = 0; i < m; i++) {
        const size_t pos = TRAJ_N_COLUMNS + i + 1;
        if (i >= TRAJ_N_ODO_COLUMNS) {
            ins_err_set(err,
                        "%s:%zu: unexpected column '%.*s' at position %zu (expected %d columns, "
                        "the last steer_wheel_rad)",
                        rd->path, rd->lineno, TRAJ_QUOTE_BYTES, e[i], pos, TRAJ_MAX_COLUMNS);
            return INS_ERR_INPUT;
        }
        if (strcmp(e[i], traj_odo_column_names[i]) == 0) {
            continue;
        }
        if (odo_column_index(e[i]) >= 0 || column_index(e[i]) >= 0) {
            ins_err_set(err,
                        "%s:%zu: column %zu is '%.*s' (expected '%s': the odometry columns come "
                        "in the order of trajectories/README.md)",
                        rd->path, rd->lineno, pos, TRAJ_QUOTE_BYTES, e[i],
                        traj_odo_column_names[i]);
        } else {
            ins_err_set(err, "%s:%zu: unknown column '%.*s' at position %zu (expected '%s')",
                        rd->path, rd->lineno, TRAJ_QUOTE_BYTES, e[i], pos,
                        traj_odo_column_names[i]);
        }
        return INS_ERR_INPUT;
    }
    if (m < TRAJ_N_ODO_COLUMNS) {
        char missing[128] = "";
        for (size_t i = m; i < TRAJ_N_ODO_COLUMNS; i++) {
            strncat(missing, i > m ? ", " : "", sizeof missing - strlen(missing) - 1);
            strncat(missing, traj_odo_column_names[i], sizeof missing - strlen(missing) - 1);
        }
        ins_err_set(err,
                    "%s:%zu: partial odometry columns: %s missing (expected all four "
                    "wheel_rear_mps, wheel_front_mps, road_wheel_rad, steer_wheel_rad after "
                    "grav_z_mps2, or none; see trajectories/README.md)",
                    rd->path, rd->lineno, missing);
        return INS_ERR_INPUT;
    }
    return INS_OK;
}

/* Check the header row (line is the raw text, edited in place). */
static ins_status read_header(reader *rd, char *line, ins_err *err)
{
    char *f[TRAJ_MAX_COLUMNS + 1];
    size_t count = split_fields(line, f, TRAJ_MAX_COLUMNS + 1);
    size_t shown = count < TRAJ_N_COLUMNS + 1 ? count : TRAJ_N_COLUMNS + 1;
    double x = 0.0;
    if (parse_finite(f[0], &x) == 0) {
        ins_err_set(err,
                    "%s:%zu: missing header row, found numbers (expected the %d column names "
                    "t_s,p_n_m,...,grav_z_mps2)",
                    rd->path, rd->lineno, TRAJ_N_COLUMNS);
        return INS_ERR_INPUT;
    }
    ins_status st = header_no_empty(rd, f, shown, err);
    if (st == INS_OK) {
        st = header_no_duplicate(rd, f, shown, err);
    }
    if (st == INS_OK) {
        st = header_in_order(rd, f, shown, count, err);
    }
    if (st != INS_OK) {
        return st;
    }
    if (count < TRAJ_N_COLUMNS) {
        ins_err_set(err, "%s:%zu: missing column '%s' (expected at position %zu)", rd->path,
                    rd->lineno, traj_column_names[count], count + 1);
        return INS_ERR_INPUT;
    }
    rd->n_cols = TRAJ_N_COLUMNS;
    if (count > TRAJ_N_COLUMNS && odo_column_index(f[TRAJ_N_COLUMNS]) < 0) {
        ins_err_set(err,
                    "%s:%zu: unexpected column '%.*s' at position %d (expected %d columns, or "
                    "%d with the odometry columns wheel_rear_mps,...,steer_wheel_rad)",
                    rd->path, rd->lineno, TRAJ_QUOTE_BYTES, f[TRAJ_N_COLUMNS], TRAJ_N_COLUMNS + 1,
                    TRAJ_N_COLUMNS, TRAJ_MAX_COLUMNS);
        return INS_ERR_INPUT;
    }
    if (count > TRAJ_N_COLUMNS) {
        ins_status st_odo = header_odometry(rd, f + TRAJ_N_COLUMNS, count - TRAJ_N_COLUMNS, err);
        if (st_odo != INS_OK) {
            return st_odo;
        }
        rd->n_cols = TRAJ_MAX_COLUMNS;
    }
    return INS_OK;
}

/*
 * Physical bounds on the columns (|value| at most; doc/robustness.md
 * "Inputs"): far above any vehicle, well below where a number stops
 * meaning anything (a 1e300 acceleration made the mean error 9.8e298 m).
 */
static const struct column_bound {
    double max;         /* |value| at most, in the column's unit */
    const char *reason; /* for the message */
} column_bounds[] = {
    {1e8, "s, 3 years"},                        /* t_s */
    {2e7, "m, half the Earth's circumference"}, /* p_n_m, p_e_m, p_d_m */
    {2e7, "m, half the Earth's circumference"}, /* */
    {2e7, "m, half the Earth's circumference"}, /* */
    {1e3, "m/s, Mach 3"},                       /* v_n_mps, v_e_mps, v_d_mps */
    {1e3, "m/s, Mach 3"},                       /* */
    {1e3, "m/s, Mach 3"},                       /* */
    {1e6, "rad, unwrapped turns"},              /* roll_rad, pitch_rad, yaw_rad */
    {1e6, "rad, unwrapped turns"},              /* */
    {1e6, "rad, unwrapped turns"},              /* */
    {7000.0, "rad/s, the 400000 deg/s bound of imu.gyro.range_dps"}, /* gyro_*_radps */
    {7000.0, "rad/s, the 400000 deg/s bound of imu.gyro.range_dps"}, /* */
    {7000.0, "rad/s, the 400000 deg/s bound of imu.gyro.range_dps"}, /* */
    {1e4, "m/s^2, the 1000 g bound of imu.accel.range_g"},           /* acc_*_mps2 */
    {1e4, "m/s^2, the 1000 g bound of imu.accel.range_g"},           /* */
    {1e4, "m/s^2, the 1000 g bound of imu.accel.range_g"},           /* */
    {20.0, "m/s^2, twice the Earth's gravity"},                      /* grav_*_mps2 */
    {20.0, "m/s^2, twice the Earth's gravity"},                      /* */
    {20.0, "m/s^2, twice the Earth's gravity"},                      /* */
    {1e3, "m/s, Mach 3"},                                            /* wheel_rear_mps */
    {1e3, "m/s, Mach 3"},                                            /* wheel_front_mps */
    {1.6, "rad, a road-wheel angle below 90 deg"},                   /* road_wheel_rad */
    {100.0, "rad, 16 turns of the steering wheel"},                  /* steer_wheel_rad */
};
_Static_assert(sizeof column_bounds / sizeof column_bounds[0] == TRAJ_MAX_COLUMNS,
               "one bound per column");

/* A wheel speed column (c: the rear's or the front's) must not be negative. */
static int wheel_speed_column(int c)
{
    return c == TRAJ_N_COLUMNS || c == TRAJ_N_COLUMNS + 1;
}

/* Parse one data row (line edited in place) and append it. */
static ins_status read_row(reader *rd, char *line, ins_err *err)
{
    if (line[0] == '#') {
        ins_err_set(err,
                    "%s:%zu: '#' line after the header (expected metadata before the header "
                    "only, then %d numbers per row)",
                    rd->path, rd->lineno, rd->n_cols);
        return INS_ERR_INPUT;
    }
    const int n_cols = rd->n_cols;
    char *f[TRAJ_MAX_COLUMNS];
    size_t count = split_fields(line, f, (size_t)n_cols);
    if (count != (size_t)n_cols) {
        ins_err_set(err, "%s:%zu: %zu fields (expected %d)", rd->path, rd->lineno, count, n_cols);
        return INS_ERR_INPUT;
    }
    if (rd->n_rows == rd->cap_rows) {
        size_t cap = rd->cap_rows == 0 ? 1024 : 2 * rd->cap_rows;
        if (cap > TRAJ_MAX_SAMPLES) {
            ins_err_set(err, "%s:%zu: too many rows (expected at most %zu)", rd->path, rd->lineno,
                        (size_t)TRAJ_MAX_SAMPLES);
            return INS_ERR_NOMEM;
        }
        double *rows = realloc(rd->rows, cap * (size_t)n_cols * sizeof(double));
        if (rows == NULL) {
            ins_err_set(err, "%s:%zu: out of memory after %zu rows", rd->path, rd->lineno,
                        rd->n_rows);
            return INS_ERR_NOMEM;
        }
        rd->rows = rows;
        rd->cap_rows = cap;
    }
    double *row = rd->rows + rd->n_rows * (size_t)n_cols;
    for (int c = 0; c < n_cols; c++) {
        int bad = parse_finite(f[c], &row[c]);
        if (bad == 1) {
            ins_err_set(err, "%s:%zu: column %s (field %d) is empty (expected a finite number)",
                        rd->path, rd->lineno, column_name(c), c + 1);
            return INS_ERR_INPUT;
        }
        if (bad != 0) {
            ins_err_set(err,
                        "%s:%zu: column %s (field %d): '%.*s' is %s (expected a finite number)",
                        rd->path, rd->lineno, column_name(c), c + 1, TRAJ_QUOTE_BYTES, f[c],
                        bad == 2 ? "not a number" : "not finite");
            return INS_ERR_INPUT;
        }
        if (fabs(row[c]) > column_bounds[c].max) {
            ins_err_set(err,
                        "%s:%zu: column %s (field %d): %.6g is out of range (expected |value| <= "
                        "%g %s)",
                        rd->path, rd->lineno, column_name(c), c + 1, row[c], column_bounds[c].max,
                        column_bounds[c].reason);
            return INS_ERR_INPUT;
        }
        if (wheel_speed_column(c) && row[c] < 0.0) {
            ins_err_set(err,
                        "%s:%zu: column %s (field %d): %.6g is negative (expected a rolling "
                        "speed >= 0 m/s: the vehicle drives forwards)",
                        rd->path, rd->lineno, column_name(c), c + 1, row[c]);
            return INS_ERR_INPUT;
        }
    }
    if (rd->n_rows > 0) {
        double t_prev = rd->rows[(rd->n_rows - 1) * (size_t)n_cols];
        if (!(row[0] > t_prev)) {
            ins_err_set(err,
                        "%s:%zu: time %.15g s is not after the previous row's %.15g s (expected "
                        "strictly increasing t_s)",
                        rd->path, rd->lineno, row[0], t_prev);
            return INS_ERR_INPUT;
        }
    } else {
        rd->first_data_line = rd->lineno;
    }
    rd->n_rows++;
    return INS_OK;
}

/* Record the problem whose message is in one (status st) in rd's list. */
static void report(reader *rd, ins_status st, const ins_err *one)
{
    ins_problems_add(&rd->problems, st, one->msg);
}

/*
 * Each step that differs from the typical (median) step by more than the
 * tolerance is a problem, named at its line: a step of m + 1 typical steps
 * as m missing samples. All of them are reported (the list bounds the
 * message). Called only when every data line was a row, so row k is on line
 * first_data_line + k.
 */
static void check_uniform(reader *rd, double mean, ins_err *one)
{
    const double typical = traj_median_step(rd->rows, rd->n_rows, (size_t)rd->n_cols, mean);
    for (size_t k = 1; k < rd->n_rows; k++) {
        double step = rd->rows[k * (size_t)rd->n_cols] - rd->rows[(k - 1) * (size_t)rd->n_cols];
        if (!(fabs(step - typical) > TRAJ_UNIFORM_REL_TOL * typical)) {
            continue;
        }
        long missing = traj_missing_samples(step, typical, TRAJ_UNIFORM_REL_TOL);
        if (missing > 0) {
            ins_err_set(one,
                        "%s:%zu: time step %.10g s is %ld steps of %.10g s: %ld sample%s missing "
                        "before this line (expected a uniform rate, one row per step)",
                        rd->path, rd->first_data_line + k, step, missing + 1, typical, missing,
                        missing == 1 ? "" : "s");
        } else {
            ins_err_set(one,
                        "%s:%zu: time step %.15g s differs from the typical step %.15g s by "
                        "%.3g relative (expected a uniform rate within %g)",
                        rd->path, rd->first_data_line + k, step, typical,
                        fabs(step - typical) / typical, TRAJ_UNIFORM_REL_TOL);
        }
        report(rd, INS_ERR_INPUT, one);
    }
}

/*
 * Checks on the whole set of rows: count, a uniform time base, the origin
 * keys. The time base is judged only when no data line was refused or
 * misplaced (the mean step and the line numbers need every row); a file
 * without a header or without a finite mean step ends the checks.
 */
static void check_rows(reader *rd, int have_header, ins_err *one)
{
    if (!have_header) {
        ins_err_set(one, "%s:%zu: no header row (expected the %d column names t_s,p_n_m,...)",
                    rd->path, rd->lineno, TRAJ_N_COLUMNS);
        report(rd, INS_ERR_INPUT, one);
        return;
    }
    const size_t n_lines = rd->n_rows + rd->n_rejected;
    if (n_lines < 2) {
        ins_err_set(one, "%s:%zu: %zu data row%s (expected at least 2)", rd->path, rd->lineno,
                    n_lines, n_lines == 1 ? "" : "s");
        report(rd, INS_ERR_INPUT, one);
    } else if (rd->n_rejected == 0 && !rd->gap_in_data) {
        const double t0 = rd->rows[0];
        const double t_end = rd->rows[(rd->n_rows - 1) * (size_t)rd->n_cols];
        const double mean = (t_end - t0) / (double)(rd->n_rows - 1);
        if (!(mean > 0.0) || !isfinite(mean)) {
            ins_err_set(one, "%s:%zu: time span %.15g s to %.15g s has no finite mean step",
                        rd->path, rd->first_data_line, t0, t_end);
            report(rd, INS_ERR_INPUT, one);
            return;
        }
        check_uniform(rd, mean, one);
    }
    /* origin: all three keys or none */
    int n_origin = rd->have_meta[0] + rd->have_meta[1] + rd->have_meta[2];
    if (n_origin != 0 && n_origin != 3) {
        ins_err_set(one,
                    "%s: incomplete origin (expected origin_lat_deg, origin_lon_deg and "
                    "origin_h_m together)",
                    rd->path);
        report(rd, INS_ERR_INPUT, one);
    }
}

/*
 * One line after the header (blank trimmed, NUL-free). An empty line inside
 * the data and a bad row are recorded and reading goes on; returns a status
 * other than INS_OK only when reading must stop (memory).
 */
static ins_status data_line(reader *rd, char *line, ins_err *one)
{
    if (line[0] == '\0') {
        if (rd->blank_line == 0) {
            rd->blank_line = rd->lineno;
        }
        return INS_OK;
    }
    if (rd->blank_line != 0) {
        ins_err_set(one,
                    "%s:%zu: empty line inside the data (expected one row per line, empty "
                    "lines only at the end)",
                    rd->path, rd->blank_line);
        report(rd, INS_ERR_INPUT, one);
        rd->blank_line = 0;
        rd->gap_in_data = 1;
    }
    ins_status st = read_row(rd, line, one);
    if (st == INS_ERR_INPUT) {
        report(rd, st, one);
        rd->n_rejected++;
        return INS_OK;
    }
    if (st != INS_OK) {
        report(rd, st, one);
    }
    return st;
}

/* What next_line found. */
enum { LINE_OK, LINE_EOF, LINE_NUL, LINE_STOP };

/*
 * The next line of the file into *line, without its end of line, a UTF-8
 * byte order mark (first line) and the surrounding blanks. LINE_NUL: the
 * line holds a NUL byte or a bare CR (ins_infile_line), LINE_STOP: a read error (both recorded);
 * LINE_EOF at the end.
 */
static int next_line(reader *rd, char **line, ins_err *one)
{
    errno = 0;
    ssize_t got = getline(&rd->line, &rd->line_cap, rd->fp);
    if (got < 0) {
        if (ferror(rd->fp)) {
            const int e = errno != 0 ? errno : EIO;
            ins_err_set(one, "%s:%zu: read error: %s", rd->path, rd->lineno + 1, strerror(e));
            report(rd, e == ENOMEM ? INS_ERR_NOMEM : INS_ERR_IO, one);
            return LINE_STOP;
        }
        return LINE_EOF;
    }
    rd->lineno++;
    char *l;
    const char *wrong = ins_infile_line(rd->line, (size_t)got, rd->lineno, &l);
    if (wrong != NULL) {
        ins_err_set(one, "%s:%zu: %s", rd->path, rd->lineno, wrong);
        report(rd, INS_ERR_INPUT, one);
        return LINE_NUL;
    }
    *line = trim_blanks(l);
    return LINE_OK;
}

/*
 * A line before the header row: metadata (recorded when bad), blank, or the
 * header row itself (*have_header set). Returns 1 when reading must stop (a
 * bad header row: the columns are unknown), else 0.
 */
static int before_header(reader *rd, char *line, int *have_header, ins_err *one)
{
    if (line[0] == '#') {
        ins_status st = read_meta(rd, line + 1, one);
        if (st != INS_OK) {
            report(rd, st, one);
        }
        return 0;
    }
    if (line[0] == '\0') {
        return 0;
    }
    *have_header = 1;
    ins_status st = read_header(rd, line, one);
    if (st != INS_OK) {
        report(rd, st, one);
        return 1;
    }
    return 0;
}

/*
 * Read the whole file into rd, recording every problem in rd->problems.
 * Metadata and row problems are recorded and reading goes on; a bad header
 * row (the columns are unknown), a NUL byte before the header, a read error
 * and a failed allocation stop at once. Returns the status of the first
 * problem, INS_OK when there was none.
 */
static ins_status read_all(reader *rd)
{
    ins_err one; /* the message of the problem at hand */
    int have_header = 0;
    char *line;
    int got;
    while ((got = next_line(rd, &line, &one)) != LINE_EOF) {
        if (got == LINE_STOP || (got == LINE_NUL && !have_header)) {
            return ins_problems_finish(&rd->problems);
        }
        if (got == LINE_NUL) {
            rd->n_rejected++;
        } else if (have_header ? data_line(rd, line, &one) != INS_OK
                               : before_header(rd, line, &have_header, &one)) {
            return ins_problems_finish(&rd->problems);
        }
    }
    if (rd->lineno == 0) {
        ins_err_set(&one, "%s: empty file (expected metadata, a header row and data rows)",
                    rd->path);
        report(rd, INS_ERR_INPUT, &one);
        return ins_problems_finish(&rd->problems);
    }
    check_rows(rd, have_header, &one);
    return ins_problems_finish(&rd->problems);
}

/* Move the rows of rd into a new trajectory. */
static ins_status build_traj(const reader *rd, traj **out, ins_err *err)
{
    traj *tr = traj_alloc(rd->n_rows);
    if (tr == NULL) {
        ins_err_set(err, "%s: out of memory for %zu samples", rd->path, rd->n_rows);
        return INS_ERR_NOMEM;
    }
    if (rd->n_cols > TRAJ_N_COLUMNS && traj_alloc_odometry(tr, err) != INS_OK) {
        traj_free(tr);
        ins_err_set(err, "%s: out of memory for %zu samples", rd->path, rd->n_rows);
        return INS_ERR_NOMEM;
    }
    for (size_t k = 0; k < rd->n_rows; k++) {
        for (int c = 0; c < rd->n_cols; c++) {
            *column_slot(tr, k, c) = rd->rows[k * (size_t)rd->n_cols + (size_t)c];
        }
    }
    tr->first_row_line = rd->first_data_line;
    tr->dt_s = (tr->t_s[tr->n - 1] - tr->t_s[0]) / (double)(tr->n - 1);
    if (rd->have_meta[3]) {
        tr->gravity_mps2 = rd->meta_num[3];
    }
    tr->has_origin = rd->have_meta[0];
    if (tr->has_origin) {
        tr->origin_lat_deg = rd->meta_num[0];
        tr->origin_lon_deg = rd->meta_num[1];
        tr->origin_h_m = rd->meta_num[2];
    }
    memcpy(tr->generator, rd->generator, sizeof tr->generator);
    memcpy(tr->notes, rd->notes, sizeof tr->notes);
    snprintf(tr->source, sizeof tr->source, "%s", rd->path);
    *out = tr;
    return INS_OK;
}

/*
 * traj_read_csv - read and validate a trajectory file (doc/DESIGN.md
 * "Trajectory file (CSV)").
 * Given: path of the file; out and err (err may be NULL).
 * Returned: INS_OK and *out (free with traj_free), dt_s = mean time step.
 * Otherwise INS_ERR_IO (cannot open/read, a directory, a device or pipe: not
 * a regular file), INS_ERR_INPUT (larger than 1 GiB; the
 * contents, "path:line: what is wrong (expected ...)") or INS_ERR_NOMEM, with
 * *out untouched and nothing allocated.
 * Several problems: metadata and data-row problems (and the uniform-rate
 * check, run when every data line was a good row) are all collected, one
 * "path:line: ..." per line of err in the order found, the first line as the
 * first problem alone would read; at most INS_PROBLEMS_SHOWN lines, then
 * "... and N more problems". A bad header row stops at once.
 * Notes: accepts LF or CRLF line ends, a UTF-8 byte order mark, blanks around
 * fields, empty lines before the header and at the end; lines of any length.
 * Metadata: origin_lat_deg, origin_lon_deg, origin_h_m (all three or none),
 * gravity_mps2 (> 0) must be finite numbers, generator is text; other '#'
 * lines are comments, kept in notes while they fit.
 */
ins_status traj_read_csv(const char *path, traj **out, ins_err *err)
{
    reader rd;
    memset(&rd, 0, sizeof rd);
    rd.path = path;
    rd.n_cols = TRAJ_N_COLUMNS;
    ins_status st =
        ins_infile_open(path, "trajectory CSV file", TRAJ_MAX_FILE_BYTES, &rd.fp, NULL, err);
    if (st != INS_OK) {
        return st;
    }
    ins_problems_init(&rd.problems, err);
    st = read_all(&rd);
    if (st == INS_OK) {
        st = build_traj(&rd, out, err);
    }
    free(rd.line);
    free(rd.rows);
    fclose(rd.fp);
    return st;
}

/* Bytes read at a time by traj_csv_estimate_rows. */
#define TRAJ_COUNT_BLOCK_BYTES (1u << 20)

/*
 * Line ends of fp (*ends), and those up to and with the end of the header,
 * the first line that is not '#' metadata, a comment or empty
 * (*before_data): the lines up to there are not rows; *open_end when the
 * last byte is not a line end.
 */
static ins_status count_lines(FILE *fp, double *ends, double *before_data, int *open_end)
{
    char *buf = malloc(TRAJ_COUNT_BLOCK_BYTES);
    if (buf == NULL) {
        return INS_ERR_NOMEM;
    }
    double n = 0.0;
    int at_start = 1, in_header = 0, header_done = 0;
    size_t got;
    *open_end = 0;
    while ((got = fread(buf, 1, TRAJ_COUNT_BLOCK_BYTES, fp)) > 0) {
        const char *p = buf, *end = buf + got;
        *open_end = end[-1] != '\n';
        for (; p < end && !header_done; ++p) { /* byte by byte to the header's end */
            in_header = in_header || (at_start && *p != '#' && *p != '\n' && *p != '\r');
            at_start = *p == '\n';
            n += at_start;
            if (in_header && at_start) {
                *before_data = n;
                header_done = 1;
            }
        }
        for (; p < end && (p = memchr(p, '\n', (size_t)(end - p))) != NULL; ++p) {
            n += 1.0;
        }
    }
    free(buf);
    *ends = n;
    if (!header_done) {
        *before_data = n;
    }
    return ferror(fp) ? INS_ERR_IO : INS_OK;
}

ins_status traj_csv_estimate_rows(const char *path, double *rows, double *size_bytes, ins_err *err)
{
    FILE *fp = NULL;
    unsigned long long size = 0;
    ins_status st =
        ins_infile_open(path, "trajectory CSV file", TRAJ_MAX_FILE_BYTES, &fp, &size, err);
    if (st != INS_OK) {
        return st;
    }
    double ends = 0.0, before_data = 0.0;
    int open_end = 0;
    st = count_lines(fp, &ends, &before_data, &open_end);
    if (st != INS_OK) {
        ins_err_set(err, "%s: %s", path,
                    st == INS_ERR_NOMEM ? "out of memory" : "cannot read the trajectory CSV file");
    }
    fclose(fp);
    *size_bytes = (double)size;
    /* the data lines (a last one without its line end counts one more) */
    *rows = fmax(ends - before_data + (open_end ? 1.0 : 0.0), 0.0);
    return st;
}

/* ------------------------------------------------------------------------ */
/* Writer                                                                   */
/* ------------------------------------------------------------------------ */

/* Refuse a trajectory that would not read back as a valid file. */
static ins_status check_writable(const traj *tr, const char *path, ins_err *err)
{
    if (tr == NULL || tr->n < 2) {
        ins_err_set(err, "%s: cannot write a trajectory of fewer than 2 samples", path);
        return INS_ERR_INPUT;
    }
    const int n_cols = traj_columns(tr);
    for (size_t k = 0; k < tr->n; k++) {
        for (int c = 0; c < n_cols; c++) {
            if (!isfinite(*column_slot(tr, k, c))) {
                ins_err_set(err,
                            "%s: sample %zu column %s is not finite (expected a finite number)",
                            path, k, column_name(c));
                return INS_ERR_INPUT;
            }
            if (fabs(*column_slot(tr, k, c)) > column_bounds[c].max) {
                ins_err_set(
                    err,
                    "%s: sample %zu column %s: %.6g is out of range (expected |value| <= %g %s)",
                    path, k, column_name(c), *column_slot(tr, k, c), column_bounds[c].max,
                    column_bounds[c].reason);
                return INS_ERR_INPUT;
            }
            if (wheel_speed_column(c) && *column_slot(tr, k, c) < 0.0) {
                ins_err_set(err, "%s: sample %zu column %s: %.6g is negative (expected >= 0 m/s)",
                            path, k, column_name(c), *column_slot(tr, k, c));
                return INS_ERR_INPUT;
            }
        }
    }
    if (memchr(tr->generator, '\0', sizeof tr->generator) == NULL ||
        strpbrk(tr->generator, "\r\n") != NULL) {
        ins_err_set(err, "%s: generator text has a line break or no end (expected one line)", path);
        return INS_ERR_INPUT;
    }
    if (memchr(tr->notes, '\0', sizeof tr->notes) == NULL || strchr(tr->notes, '\r') != NULL) {
        ins_err_set(err, "%s: notes have a carriage return or no end (expected text lines)", path);
        return INS_ERR_INPUT;
    }
    /* a note must not look like a known key: it would read back as one */
    const char *s = tr->notes;
    while (*s != '\0') {
        const char *eol = strchr(s, '\n');
        size_t len = eol != NULL ? (size_t)(eol - s) : strlen(s);
        char buf[TRAJ_NOTES_BYTES];
        memcpy(buf, s, len);
        buf[len] = '\0';
        if (meta_known_key(buf, NULL) >= 0) {
            ins_err_set(err, "%s: note '%.*s' uses a known metadata key (expected it in its field)",
                        path, TRAJ_QUOTE_BYTES, buf);
            return INS_ERR_INPUT;
        }
        s += len + (eol != NULL);
    }
    if (!(tr->gravity_mps2 > 0.0) || !isfinite(tr->gravity_mps2) ||
        (tr->has_origin && (!isfinite(tr->origin_lat_deg) || !isfinite(tr->origin_lon_deg) ||
                            !isfinite(tr->origin_h_m)))) {
        ins_err_set(err, "%s: gravity or origin not finite (expected finite metadata)", path);
        return INS_ERR_INPUT;
    }
    return INS_OK;
}

/*
 * Print x with the fewest significant digits (15, 16 or 17) that strtod
 * reads back as the same double: "%.17g" always would, the shorter forms keep
 * 0.005 from turning into 0.0050000000000000001. Returns fprintf's value.
 */
static int print_double(FILE *fp, double x, char sep)
{
    char buf[40];
    for (int digits = 15; digits < 17; digits++) {
        snprintf(buf, sizeof buf, "%.*g", digits, x);
        double back = strtod(buf, NULL);
        if (memcmp(&back, &x, sizeof x) == 0) {
            return fprintf(fp, "%s%c", buf, sep);
        }
    }
    return fprintf(fp, "%.17g%c", x, sep);
}

/* Write the file contents to fp; returns 0 on success, -1 on a failed write. */
static int write_contents(const traj *tr, FILE *fp)
{
    if (tr->generator[0] != '\0' && fprintf(fp, "# generator: %s\n", tr->generator) < 0) {
        return -1;
    }
    if (fputs("# gravity_mps2: ", fp) < 0 || print_double(fp, tr->gravity_mps2, '\n') < 0) {
        return -1;
    }
    if (tr->has_origin &&
        (fputs("# origin_lat_deg: ", fp) < 0 || print_double(fp, tr->origin_lat_deg, '\n') < 0 ||
         fputs("# origin_lon_deg: ", fp) < 0 || print_double(fp, tr->origin_lon_deg, '\n') < 0 ||
         fputs("# origin_h_m: ", fp) < 0 || print_double(fp, tr->origin_h_m, '\n') < 0)) {
        return -1;
    }
    const char *s = tr->notes;
    while (*s != '\0') {
        const char *eol = strchr(s, '\n');
        int len = (int)(eol != NULL ? (size_t)(eol - s) : strlen(s));
        if (fprintf(fp, "# %.*s\n", len, s) < 0) {
            return -1;
        }
        s += len + (eol != NULL);
    }
    const int n_cols = traj_columns(tr);
    for (int c = 0; c < n_cols; c++) {
        if (fprintf(fp, "%s%c", column_name(c), c + 1 < n_cols ? ',' : '\n') < 0) {
            return -1;
        }
    }
    for (size_t k = 0; k < tr->n; k++) {
        for (int c = 0; c < n_cols; c++) {
            if (print_double(fp, *column_slot(tr, k, c), c + 1 < n_cols ? ',' : '\n') < 0) {
                return -1;
            }
        }
    }
    return 0;
}

/*
 * traj_write_csv - write tr to path: metadata (generator, gravity_mps2,
 * origin if has_origin, notes), the header row, one row per sample; each
 * number with the fewest of 15..17 significant digits that reads back as the
 * same double (at most "%.17g", which always does): bit-exact round trip.
 * Given: tr (n >= 2, every value finite), path, err (may be NULL).
 * Returned: INS_OK; INS_ERR_INPUT when tr would not make a valid file;
 * INS_ERR_IO when a temporary file cannot be made, a write, the close or the
 * rename fails (the temporary is removed, an existing file at path stays).
 * Notes: the file is written as "DIR/.NAME.strapsim-PID.XXXXXX" (ins_outfile:
 * mkstemp in the same directory, fsync, rename), so a reader sees the old
 * file or the whole new one; mode 0644.
 */
ins_status traj_write_csv(const traj *tr, const char *path, ins_err *err)
{
    ins_status st = check_writable(tr, path, err);
    if (st != INS_OK) {
        return st;
    }
    ins_outfile o;
    ins_err why; /* ins_outfile's wording; this writer's messages name the step */
    if (ins_outfile_open_path(&o, path, &why) != INS_OK) {
        ins_err_set(err, "%s: cannot create a temporary file beside it: %s", path,
                    strerror(o.errnum));
        return INS_ERR_IO;
    }
    errno = 0;
    o.failed = write_contents(tr, o.f) != 0;
    /* fsync before the rename: a power cut leaves the old file or the new one */
    const char *step = "write";
    st = ins_outfile_close(&o, &why);
    if (st == INS_OK) {
        step = "rename the temporary file";
        st = ins_outfile_commit(&o, &why);
    }
    ins_outfile_discard(&o); /* the temporary is removed on failure */
    if (st != INS_OK) {
        ins_err_set(err, "%s: cannot %s: %s", path, step, strerror(o.errnum));
        return INS_ERR_IO;
    }
    return INS_OK;
}
