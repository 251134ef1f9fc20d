/* mc_log.c - recorded IMU logs (see mc_log.h). */
#include "mc_log.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ins_infile.h"
#include "ins_units.h"

/* Longest line accepted (bytes). */
#define LOG_LINE_BYTES 4096
/* Most columns in a row. */
#define LOG_MAX_COLS 64
/* Largest relative deviation of one interval from the mean interval. */
#define LOG_JITTER 0.01

/* A unit a column may carry: its suffix and the factor to SI. */
typedef struct log_unit {
    const char *suffix;
    double to_si;
} log_unit;

static const log_unit gyro_units[] = {{"radps", 1.0}, {"dps", INS_RAD_PER_DEG}};
static const log_unit accel_units[] = {{"mps2", 1.0}, {"g", INS_G0_MPS2}};

/* Growing column storage while reading. */
typedef struct log_cols {
    size_t n, cap;
    double *col[7];
} log_cols;

static void cols_free(log_cols *c)
{
    for (int i = 0; i < 7; i++) {
        free(c->col[i]);
        c->col[i] = NULL;
    }
}

static int cols_push(log_cols *c, const double v[7])
{
    if (c->n == c->cap) {
        size_t cap = c->cap ? 2 * c->cap : 4096;
        for (int i = 0; i < 7; i++) {
            double *p = realloc(c->col[i], cap * sizeof *p);
            if (p == NULL) {
                return 0;
            }
            c->col[i] = p;
        }
        c->cap = cap;
    }
    for (int i = 0; i < 7; i++) {
        c->col[i][c->n] = v[i];
    }
    c->n++;
    return 1;
}

/* Splits line at commas in place (strips a trailing CR/LF); returns the field count. */
static int split_fields(char *line, char **f, int max)
{
    line[strcspn(line, "\r\n")] = '\0';
    int n = 0;
    char *p = line;
    for (;;) {
        if (n == max) {
            return max + 1;
        }
        f[n++] = p;
        char *comma = strchr(p, ',');
        if (comma == NULL) {
            return n;
        }
        *comma = '\0';
        p = comma + 1;
    }
}

/* Unit factor of column name "prefix<unit>" from units[], or 0 when none fits. */
static double unit_of(const char *name, const char *prefix, const log_unit *units, size_t n_units)
{
    size_t lp = strlen(prefix);
    if (strncmp(name, prefix, lp) != 0) {
        return 0.0;
    }
    for (size_t i = 0; i < n_units; i++) {
        if (strcmp(name + lp, units[i].suffix) == 0) {
            return units[i].to_si;
        }
    }
    return 0.0;
}

/* Checks the header row; fills the SI factors of the seven columns. */
static ins_status check_header(const char *path, unsigned long line, char **f, int n_f,
                               double factor[7], ins_err *err)
{
    static const char *const prefix[7] = {"t_",     "gyro_x_", "gyro_y_", "gyro_z_",
                                          "acc_x_", "acc_y_",  "acc_z_"};
    if (n_f < 7) {
        ins_err_set(err, "%s:%lu: header has %d columns (expected at least 7: %s)", path, line, n_f,
                    MC_LOG_HEADER_SI);
        return INS_ERR_INPUT;
    }
    for (int i = 0; i < 7; i++) {
        double u = 0.0;
        if (i == 0) {
            u = strcmp(f[0], "t_s") == 0 ? 1.0 : 0.0;
        } else if (i <= 3) {
            u = unit_of(f[i], prefix[i], gyro_units, 2);
        } else {
            u = unit_of(f[i], prefix[i], accel_units, 2);
        }
        if (u == 0.0) {
            ins_err_set(err,
                        "%s:%lu: column %d is '%.40s' (expected %s%s; gyro units radps or dps, "
                        "accelerometer units mps2 or g)",
                        path, line, i + 1, f[i], prefix[i],
                        i == 0 ? "s" : (i <= 3 ? "radps" : "mps2"));
            return INS_ERR_INPUT;
        }
        factor[i] = u;
    }
    for (int i = 4; i < 6; i++) {
        if (factor[i] != factor[i + 1] || factor[i - 3] != factor[i - 2]) {
            ins_err_set(err,
                        "%s:%lu: axes of one sensor in different units (expected the same "
                        "unit on x, y, z)",
                        path, line);
            return INS_ERR_INPUT;
        }
    }
    for (int i = 7; i < n_f; i++) {
        if (strncmp(f[i], "true_", 5) != 0) {
            ins_err_set(err,
                        "%s:%lu: unknown column '%.40s' (expected only true_* columns after "
                        "the seven of the log)",
                        path, line, f[i]);
            return INS_ERR_INPUT;
        }
    }
    return INS_OK;
}

/* Parses field text as a finite number into *v; 0 on failure. */
static int parse_field(const char *s, double *v)
{
    while (*s == ' ') {
        s++;
    }
    if (*s == '\0') {
        return 0;
    }
    char *end = NULL;
    errno = 0;
    double x = strtod(s, &end);
    while (*end == ' ') {
        end++;
    }
    if (end == s || *end != '\0' || errno == ERANGE || !isfinite(x)) {
        return 0;
    }
    *v = x;
    return 1;
}

/* One data row into v[0..7) in SI, checking the time against the previous row. */
static ins_status parse_row(const char *path, unsigned long line, char **f, int n_f, int n_cols,
                            const double factor[7], const log_cols *c, double v[7], ins_err *err)
{
    if (n_f != n_cols) {
        ins_err_set(err, "%s:%lu: %d fields (expected %d, as the header)", path, line, n_f, n_cols);
        return INS_ERR_INPUT;
    }
    for (int i = 0; i < 7; i++) {
        if (!parse_field(f[i], &v[i])) {
            ins_err_set(err, "%s:%lu: field %d '%.40s' is not a finite number (expected a number)",
                        path, line, i + 1, f[i]);
            return INS_ERR_INPUT;
        }
        v[i] *= factor[i];
    }
    if (c->n > 0 && !(v[0] > c->col[0][c->n - 1])) {
        ins_err_set(err,
                    "%s:%lu: time %.9g s does not increase (previous row %.9g s; expected "
                    "strictly increasing t_s)",
                    path, line, v[0], c->col[0][c->n - 1]);
        return INS_ERR_INPUT;
    }
    return INS_OK;
}

/* Sample rate from the time base; every interval within LOG_JITTER of the mean. */
static ins_status check_rate(const char *path, const log_cols *c, const unsigned long *row_line,
                             double *fs_hz, ins_err *err)
{
    const double *t = c->col[0];
    double mean_dt = (t[c->n - 1] - t[0]) / (double)(c->n - 1);
    for (size_t i = 1; i < c->n; i++) {
        double dt = t[i] - t[i - 1];
        if (fabs(dt - mean_dt) > LOG_JITTER * mean_dt) {
            ins_err_set(err,
                        "%s:%lu: interval %.9g s differs from the mean %.9g s by more than "
                        "1 %% (expected uniform sampling)",
                        path, row_line[i], dt, mean_dt);
            return INS_ERR_INPUT;
        }
    }
    *fs_hz = 1.0 / mean_dt;
    return INS_OK;
}

/* Append row v of file line `line` to c and its line number to *row_line (capacity *cap). */
static ins_status append_row(const char *path, unsigned long line, const double v[7], log_cols *c,
                             unsigned long **row_line, size_t *cap, ins_err *err)
{
    if (c->n == *cap) {
        *cap = *cap ? 2 * *cap : 4096;
        unsigned long *p = realloc(*row_line, *cap * sizeof *p);
        if (p == NULL) {
            ins_err_set(err, "%s: out of memory at line %lu", path, line);
            return INS_ERR_NOMEM;
        }
        *row_line = p;
    }
    (*row_line)[c->n] = line;
    if (!cols_push(c, v)) {
        ins_err_set(err, "%s: out of memory at line %lu", path, line);
        return INS_ERR_NOMEM;
    }
    return INS_OK;
}

/* After the last of `line` lines: a read error, no header or fewer than 2 rows. */
static ins_status check_end(FILE *fp, const char *path, unsigned long line, int n_cols,
                            const log_cols *c, ins_err *err)
{
    if (ferror(fp)) {
        ins_err_set(err, "%s: read error (%s)", path, strerror(errno));
        return INS_ERR_IO;
    }
    if (n_cols == 0) {
        ins_err_set(err, "%s:%lu: no header (expected %s)", path, line + 1, MC_LOG_HEADER_SI);
        return INS_ERR_INPUT;
    }
    if (c->n < 2) {
        ins_err_set(err, "%s:%lu: %zu data rows (expected at least 2)", path, line, c->n);
        return INS_ERR_INPUT;
    }
    return INS_OK;
}

/* Reads the rows of f into c (header checked first). */
static ins_status read_rows(FILE *fp, const char *path, log_cols *c, unsigned long **row_line,
                            ins_err *err)
{
    char buf[LOG_LINE_BYTES];
    char *f[LOG_MAX_COLS + 1];
    double factor[7];
    unsigned long line = 0;
    int n_cols = 0;
    size_t lines_cap = 0;
    while (fgets(buf, sizeof buf, fp) != NULL) {
        line++;
        if (strchr(buf, '\n') == NULL && !feof(fp)) {
            ins_err_set(err, "%s:%lu: line longer than %d bytes (expected a short CSV row)", path,
                        line, LOG_LINE_BYTES - 2);
            return INS_ERR_INPUT;
        }
        if (buf[0] == '#' && n_cols == 0) {
            continue;
        }
        int n_f = split_fields(buf, f, LOG_MAX_COLS);
        if (n_f > LOG_MAX_COLS) {
            ins_err_set(err, "%s:%lu: more than %d fields (expected a log row)", path, line,
                        LOG_MAX_COLS);
            return INS_ERR_INPUT;
        }
        if (n_cols == 0) {
            ins_status st = check_header(path, line, f, n_f, factor, err);
            if (st != INS_OK) {
                return st;
            }
            n_cols = n_f;
            continue;
        }
        double v[7];
        ins_status st = parse_row(path, line, f, n_f, n_cols, factor, c, v, err);
        if (st == INS_OK) {
            st = append_row(path, line, v, c, row_line, &lines_cap, err);
        }
        if (st != INS_OK) {
            return st;
        }
    }
    return check_end(fp, path, line, n_cols, c, err);
}

ins_status mc_log_read(const char *path, mc_log *log, ins_err *err)
{
    FILE *fp = NULL;
    ins_status opened = ins_infile_open(path, "IMU log", 0, &fp, NULL, err);
    if (opened != INS_OK) {
        return opened;
    }
    log_cols c = {0};
    unsigned long *row_line = NULL;
    double fs = 0.0;
    ins_status st = read_rows(fp, path, &c, &row_line, err);
    fclose(fp);
    if (st == INS_OK) {
        st = check_rate(path, &c, row_line, &fs, err);
    }
    free(row_line);
    if (st != INS_OK) {
        cols_free(&c);
        return st;
    }
    log->n = c.n;
    log->fs_hz = fs;
    log->t_s = c.col[0];
    for (int a = 0; a < 3; a++) {
        log->gyro[a] = c.col[1 + a];
        log->accel[a] = c.col[4 + a];
    }
    return INS_OK;
}

void mc_log_free(mc_log *log)
{
    if (log == NULL) {
        return;
    }
    free(log->t_s);
    for (int a = 0; a < 3; a++) {
        free(log->gyro[a]);
        free(log->accel[a]);
    }
    memset(log, 0, sizeof *log);
}
