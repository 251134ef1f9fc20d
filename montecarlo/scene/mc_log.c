/* mc_log.c - recorded IMU logs (see mc_log.h). */
#include "mc_log.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "ins_infile.h"
#include "ins_unit_table.h"
#include "ins_units.h"

/* Longest line accepted (bytes). */
#define LOG_LINE_BYTES 4096
/* Most columns in a row. */
#define LOG_MAX_COLS 64
/* A step within [LOG_STEP_MIN, LOG_STEP_GAP] × the median step is jitter; above, a gap. */
#define LOG_STEP_MIN 0.5
#define LOG_STEP_GAP 1.5
/* Range of the values read (SI): |ω| <= 1e4 °/s, |f| <= 1e4 m/s² (~1000 g), −100 … 200 °C. */
#define LOG_MAX_RATE (1e4 * INS_RAD_PER_DEG)
#define LOG_MAX_FORCE 1e4
#define LOG_TEMP_MIN_K 173.15
#define LOG_TEMP_MAX_K 473.15

/* The quantities of a log: time, gyro x y z, accel x y z, temperature. */
enum { Q_TIME = 0, Q_GYRO = 1, Q_ACCEL = 4, Q_TEMP = 7, N_Q = 8 };

static const char *const q_name[N_Q] = {"time",    "gyro_x",  "gyro_y",  "gyro_z",
                                        "accel_x", "accel_y", "accel_z", "temperature"};

/* Units of the time column: suffix, factor to s. */
typedef struct time_unit {
    const char *suffix;
    double to_s;
} time_unit;

static const time_unit time_units[] = {{"s", 1.0}, {"ms", 1e-3}, {"us", 1e-6}, {"ns", 1e-9}};

static const ins_unit_id gyro_units[] = {INS_UNIT_RADPS, INS_UNIT_DPS, INS_UNIT_MDPS, INS_UNIT_DPH,
                                         INS_UNIT_NONE};
static const ins_unit_id accel_units[] = {INS_UNIT_MPS2, INS_UNIT_G, INS_UNIT_MG, INS_UNIT_UG,
                                          INS_UNIT_NONE};

/* Growing column storage while reading. */
typedef struct log_cols {
    size_t n, cap;
    double *col[N_Q];
    unsigned long *line; /* file line of each row */
} log_cols;

/* The header's reading: which quantity each field is, its factor to SI. */
typedef struct log_header {
    int n_fields;
    int q_of[LOG_MAX_COLS]; /* quantity of field i, or −1 (ignored) */
    double factor[N_Q];
    double offset[N_Q]; /* added after the factor (°C to K) */
    int present[N_Q];
} log_header;

static void cols_free(log_cols *c)
{
    for (int i = 0; i < N_Q; i++) {
        free(c->col[i]);
        c->col[i] = NULL;
    }
    free(c->line);
    c->line = NULL;
}

static int cols_push(log_cols *c, const log_header *h, const double v[N_Q], unsigned long line)
{
    if (c->n == c->cap) {
        size_t cap = c->cap ? 2 * c->cap : 4096;
        for (int i = 0; i < N_Q; i++) {
            if (!h->present[i]) {
                continue;
            }
            double *p = realloc(c->col[i], cap * sizeof *p);
            if (p == NULL) {
                return 0;
            }
            c->col[i] = p;
        }
        unsigned long *l = realloc(c->line, cap * sizeof *l);
        if (l == NULL) {
            return 0;
        }
        c->line = l;
        c->cap = cap;
    }
    for (int i = 0; i < N_Q; i++) {
        if (h->present[i]) {
            c->col[i][c->n] = v[i];
        }
    }
    c->line[c->n] = line;
    c->n++;
    return 1;
}

/*
 * One line of fp into buf (without its end: LF, CRLF or CR). Returns the
 * length, −1 at the end of the file, −2 for a line too long, −3 for a NUL.
 */
static long read_line(FILE *fp, char *buf, size_t cap)
{
    size_t len = 0;
    int c = getc(fp);
    if (c == EOF) {
        return -1;
    }
    long status = 0;
    while (c != EOF && c != '\n' && c != '\r') {
        if (c == '\0') {
            status = -3;
        } else if (len + 1 >= cap) {
            status = status ? status : -2;
        } else {
            buf[len++] = (char)c;
        }
        c = getc(fp);
    }
    if (c == '\r') {
        int d = getc(fp);
        if (d != '\n' && d != EOF) {
            ungetc(d, fp);
        }
    }
    buf[len] = '\0';
    return status ? status : (long)len;
}

/* Splits line at commas in place; returns the field count (max + 1 when there are more). */
static int split_fields(char *line, char **f, int max)
{
    int n = 0;
    char *p = line;
    for (;;) {
        if (n == max) {
            return max + 1;
        }
        while (*p == ' ') {
            p++;
        }
        f[n++] = p;
        char *comma = strchr(p, ',');
        char *end = comma != NULL ? comma : p + strlen(p);
        while (end > p && end[-1] == ' ') {
            end--;
        }
        if (comma == NULL) {
            *end = '\0';
            return n;
        }
        *end = '\0';
        p = comma + 1;
    }
}

/* Prefix match (case-insensitive) of name against the alternatives; returns the rest or NULL. */
static const char *after_prefix(const char *name, const char *const *alts)
{
    for (; *alts != NULL; alts++) {
        size_t l = strlen(*alts);
        if (strncasecmp(name, *alts, l) == 0) {
            return name + l;
        }
    }
    return NULL;
}

/*
 * Which quantity header field `name` is: sets *q (−1: not a log column) and
 * the factor; returns 0 with a message for a log column of unknown unit.
 */
static int classify(const char *name, int *q, double *factor, double *offset, char *why,
                    size_t why_cap)
{
    static const char *const t_pre[] = {"t_", "time_", NULL};
    static const char *const g_pre[] = {"gyro_", "gyr_", NULL};
    static const char *const a_pre[] = {"accel_", "acc_", "f_", NULL}; /* f_: strapsim imu */
    *q = -1;
    *offset = 0.0;
    const char *rest;
    if ((rest = after_prefix(name, t_pre)) != NULL) {
        for (size_t i = 0; i < sizeof time_units / sizeof time_units[0]; i++) {
            if (strcasecmp(rest, time_units[i].suffix) == 0) {
                *q = Q_TIME;
                *factor = time_units[i].to_s;
                return 1;
            }
        }
        snprintf(why, why_cap, "time unit '%.20s' (expected s, ms, us or ns)", rest);
        return 0;
    }
    if (strcasecmp(name, "temp_c") == 0 || strcasecmp(name, "temperature_c") == 0 ||
        strcasecmp(name, "temp_k") == 0 || strcasecmp(name, "temperature_k") == 0) {
        *q = Q_TEMP;
        *factor = 1.0;
        *offset = (name[strlen(name) - 1] | 0x20) == 'c' ? 273.15 : 0.0;
        return 1;
    }
    int sensor = -1;
    if ((rest = after_prefix(name, g_pre)) != NULL) {
        sensor = 0;
    } else if ((rest = after_prefix(name, a_pre)) != NULL) {
        sensor = 1;
    } else {
        return 1; /* another column: ignored */
    }
    int axis = (rest[0] | 0x20) - 'x';
    if (axis < 0 || axis > 2 || rest[1] != '_') {
        return 1; /* gyro_temp, acc_norm, ...: not an axis, ignored */
    }
    const ins_unit_id *ids = sensor == 0 ? gyro_units : accel_units;
    double f = ins_unit_factor(rest + 2, ids);
    if (f == 0.0) {
        char list[128];
        ins_unit_list(ids, list, sizeof list);
        snprintf(why, why_cap, "unit '%.20s' (expected %.100s)", rest + 2, list);
        return 0;
    }
    *q = (sensor == 0 ? Q_GYRO : Q_ACCEL) + axis;
    *factor = f;
    return 1;
}

/* Checks the header row; fills h. */
static ins_status read_header(const char *path, unsigned long line, char **f, int n_f,
                              const mc_log_opts *o, log_header *h, ins_err *err)
{
    memset(h, 0, sizeof *h);
    h->n_fields = n_f;
    int sensors = 0;
    for (int i = 0; i < n_f; i++) {
        int q;
        double factor = 1.0, offset = 0.0;
        char why[160];
        if (!classify(f[i], &q, &factor, &offset, why, sizeof why)) {
            ins_err_set(err, "%s:%lu: column %d '%.40s': %s", path, line, i + 1, f[i], why);
            return INS_ERR_INPUT;
        }
        h->q_of[i] = q;
        if (q < 0) {
            continue;
        }
        if (h->present[q]) {
            ins_err_set(err, "%s:%lu: column %d '%.40s' repeats the %s (expected one column each)",
                        path, line, i + 1, f[i], q_name[q]);
            return INS_ERR_INPUT;
        }
        h->present[q] = 1;
        h->factor[q] = factor;
        h->offset[q] = offset;
        sensors += q >= Q_GYRO && q < Q_TEMP;
    }
    if (sensors == 0) {
        ins_err_set(err,
                    "%s:%lu: no sensor column (expected gyro_x_radps ... or acc_x_mps2 ..., "
                    "units in the name; e.g. %s)",
                    path, line, MC_LOG_HEADER_SI);
        return INS_ERR_INPUT;
    }
    if (!h->present[Q_TIME] && !(o->rate_hz > 0.0)) {
        ins_err_set(err,
                    "%s:%lu: no time column (expected t_s, or --rate-hz F for a log "
                    "without time stamps)",
                    path, line);
        return INS_ERR_INPUT;
    }
    if (h->present[Q_TIME] && o->rate_hz > 0.0) {
        ins_err_set(err,
                    "%s:%lu: the log has a time column and a rate was given (expected "
                    "--rate-hz only for a log without time stamps)",
                    path, line);
        return INS_ERR_INPUT;
    }
    return INS_OK;
}

/* Parses field text as a finite number into *v; 0 on failure. */
static int parse_field(const char *s, double *v)
{
    if (*s == '\0') {
        return 0;
    }
    char *end = NULL;
    errno = 0;
    double x = strtod(s, &end);
    if (end == s || *end != '\0' || errno == ERANGE || !isfinite(x)) {
        return 0;
    }
    *v = x;
    return 1;
}

/* The range check of quantity q's SI value; 0 with the bound's text when out. */
static int in_range(int q, double v, const char **bound)
{
    if (q >= Q_GYRO && q < Q_ACCEL) {
        *bound = "|rate| <= 1e4 deg/s";
        return fabs(v) <= LOG_MAX_RATE;
    }
    if (q >= Q_ACCEL && q < Q_TEMP) {
        *bound = "|specific force| <= 1e4 m/s^2";
        return fabs(v) <= LOG_MAX_FORCE;
    }
    if (q == Q_TEMP) {
        *bound = "-100 ... 200 degC";
        return v >= LOG_TEMP_MIN_K && v <= LOG_TEMP_MAX_K;
    }
    *bound = "|t| <= 1e9 s";
    return fabs(v) <= 1e9;
}

/* One data row into v[] in SI, checking the time against the previous row. */
static ins_status parse_row(const char *path, unsigned long line, char **f, int n_f,
                            const log_header *h, const log_cols *c, double v[N_Q], ins_err *err)
{
    if (n_f != h->n_fields) {
        ins_err_set(err, "%s:%lu: %d fields (expected %d, as the header)", path, line, n_f,
                    h->n_fields);
        return INS_ERR_INPUT;
    }
    for (int i = 0; i < n_f; i++) {
        int q = h->q_of[i];
        if (q < 0) {
            continue;
        }
        const char *bound;
        if (!parse_field(f[i], &v[q])) {
            ins_err_set(err, "%s:%lu: field %d '%.40s' is not a finite number (expected a number)",
                        path, line, i + 1, f[i]);
            return INS_ERR_INPUT;
        }
        const double raw = v[q];
        v[q] = raw * h->factor[q] + h->offset[q];
        if (!in_range(q, v[q], &bound)) {
            ins_err_set(err, "%s:%lu: field %d (%s) %.6g is out of range (expected %s)", path, line,
                        i + 1, q_name[q], raw, bound);
            return INS_ERR_INPUT;
        }
    }
    if (h->present[Q_TIME] && c->n > 0 && !(v[Q_TIME] > c->col[Q_TIME][c->n - 1])) {
        ins_err_set(err,
                    "%s:%lu: time %.9g s does not increase (previous row %.9g s; expected "
                    "strictly increasing time)",
                    path, line, v[Q_TIME], c->col[Q_TIME][c->n - 1]);
        return INS_ERR_INPUT;
    }
    return INS_OK;
}

/* After the last of `line` lines: a read error, no header or fewer than 2 rows. */
static ins_status check_end(FILE *fp, const char *path, unsigned long line, int have_header,
                            const log_cols *c, ins_err *err)
{
    if (ferror(fp)) {
        ins_err_set(err, "%s: read error (%s)", path, strerror(errno));
        return INS_ERR_IO;
    }
    if (!have_header) {
        ins_err_set(err, "%s:%lu: no header (expected %s)", path, line + 1, MC_LOG_HEADER_SI);
        return INS_ERR_INPUT;
    }
    if (c->n < 2) {
        ins_err_set(err, "%s:%lu: %zu data rows (expected at least 2)", path, line, c->n);
        return INS_ERR_INPUT;
    }
    return INS_OK;
}

/* The message of a line read_line refused; INS_OK for a good line. */
static ins_status line_error(const char *path, unsigned long line, long len, ins_err *err)
{
    if (len == -2) {
        ins_err_set(err, "%s:%lu: line longer than %d bytes (expected a short CSV row)", path, line,
                    LOG_LINE_BYTES - 2);
        return INS_ERR_INPUT;
    }
    if (len == -3) {
        ins_err_set(err, "%s:%lu: NUL byte in the line (expected a text CSV file)", path, line);
        return INS_ERR_INPUT;
    }
    return INS_OK;
}

/* Reads the rows of fp into c (header read first into h). */
static ins_status read_rows(FILE *fp, const char *path, const mc_log_opts *o, log_header *h,
                            log_cols *c, ins_err *err)
{
    char buf[LOG_LINE_BYTES];
    char *f[LOG_MAX_COLS + 1];
    unsigned long line = 0;
    int have_header = 0;
    long len;
    while ((len = read_line(fp, buf, sizeof buf)) != -1) {
        line++;
        ins_status st = line_error(path, line, len, err);
        if (st != INS_OK) {
            return st;
        }
        char *p = buf;
        if (line == 1 && (unsigned char)p[0] == 0xEF && (unsigned char)p[1] == 0xBB &&
            (unsigned char)p[2] == 0xBF) {
            p += 3; /* UTF-8 byte order mark */
        }
        if ((p[0] == '#' && !have_header) || p[0] == '\0') {
            continue;
        }
        int n_f = split_fields(p, f, LOG_MAX_COLS);
        if (n_f > LOG_MAX_COLS) {
            ins_err_set(err, "%s:%lu: more than %d fields (expected a log row)", path, line,
                        LOG_MAX_COLS);
            return INS_ERR_INPUT;
        }
        if (!have_header) {
            st = read_header(path, line, f, n_f, o, h, err);
            if (st != INS_OK) {
                return st;
            }
            have_header = 1;
            continue;
        }
        double v[N_Q] = {0};
        st = parse_row(path, line, f, n_f, h, c, v, err);
        if (st == INS_OK && !cols_push(c, h, v, line)) {
            ins_err_set(err, "%s: out of memory at line %lu", path, line);
            st = INS_ERR_NOMEM;
        }
        if (st != INS_OK) {
            return st;
        }
    }
    return check_end(fp, path, line, have_header, c, err);
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The lower median of the n − 1 steps of t. */
static double median_step(const double *t, size_t n, ins_err *err, int *ok)
{
    double *d = malloc((n - 1) * sizeof *d);
    *ok = d != NULL;
    if (d == NULL) {
        ins_err_set(err, "out of memory for %zu time steps", n - 1);
        return 0.0;
    }
    for (size_t i = 1; i < n; i++) {
        d[i - 1] = t[i] - t[i - 1];
    }
    qsort(d, n - 1, sizeof *d, cmp_double);
    double m = d[(n - 2) / 2];
    free(d);
    return m;
}

/* Segments, gaps and the rate from the time base (see mc_log.h). */
static ins_status check_time(const char *path, const log_cols *c, mc_log *log, ins_err *err)
{
    const double *t = c->col[Q_TIME];
    int ok;
    double med = median_step(t, c->n, err, &ok);
    if (!ok) {
        return INS_ERR_NOMEM;
    }
    double sum = 0.0;
    size_t cnt = 0;
    log->n_seg = 1;
    log->seg_start[0] = 0;
    for (size_t i = 1; i < c->n; i++) {
        double dt = t[i] - t[i - 1];
        if (dt < LOG_STEP_MIN * med) {
            ins_err_set(err,
                        "%s:%lu: time step %.9g s is below half the median step %.9g s "
                        "(expected uniform sampling with jitter)",
                        path, c->line[i], dt, med);
            return INS_ERR_INPUT;
        }
        if (dt <= LOG_STEP_GAP * med) {
            sum += dt;
            cnt++;
            continue;
        }
        if (log->n_seg == MC_LOG_MAX_SEGMENTS) {
            ins_err_set(err, "%s:%lu: gap number %d (expected at most %d gaps)", path, c->line[i],
                        MC_LOG_MAX_SEGMENTS, MC_LOG_MAX_SEGMENTS - 1);
            return INS_ERR_INPUT;
        }
        log->gap_line[log->n_seg - 1] = c->line[i];
        log->gap_s[log->n_seg - 1] = dt;
        log->seg_start[log->n_seg++] = i;
    }
    log->seg_start[log->n_seg] = c->n;
    for (size_t s = 0; s < log->n_seg && log->n_seg > 1; s++) {
        size_t len = log->seg_start[s + 1] - log->seg_start[s];
        if (len < MC_LOG_MIN_SEGMENT) {
            unsigned long at = s > 0 ? log->gap_line[s - 1] : log->gap_line[0];
            ins_err_set(err,
                        "%s:%lu: time gap of %.9g s (median step %.9g s) leaves a segment of "
                        "%zu samples (expected segments of at least %d samples between gaps)",
                        path, at, log->gap_s[s > 0 ? s - 1 : 0], med, len, MC_LOG_MIN_SEGMENT);
            return INS_ERR_INPUT;
        }
    }
    log->fs_hz = cnt > 0 ? (double)cnt / sum : 1.0 / med;
    return INS_OK;
}

ins_status mc_log_read_opts(const char *path, const mc_log_opts *opts, mc_log *log, ins_err *err)
{
    const mc_log_opts none = {0};
    const mc_log_opts *o = opts != NULL ? opts : &none;
    FILE *fp = NULL;
    ins_status opened = ins_infile_open(path, "IMU log", 0, &fp, NULL, err);
    if (opened != INS_OK) {
        return opened;
    }
    log_cols c = {0};
    log_header h;
    mc_log out = {0};
    ins_status st = read_rows(fp, path, o, &h, &c, err);
    fclose(fp);
    if (st == INS_OK && h.present[Q_TIME]) {
        st = check_time(path, &c, &out, err);
    } else if (st == INS_OK) {
        out.fs_hz = o->rate_hz;
        out.n_seg = 1;
        out.seg_start[1] = c.n;
        c.col[Q_TIME] = malloc(c.n * sizeof *c.col[Q_TIME]);
        if (c.col[Q_TIME] == NULL) {
            ins_err_set(err, "%s: out of memory for %zu time stamps", path, c.n);
            st = INS_ERR_NOMEM;
        }
        for (size_t i = 0; st == INS_OK && i < c.n; i++) {
            c.col[Q_TIME][i] = (double)i / o->rate_hz;
        }
    }
    if (st != INS_OK) {
        cols_free(&c);
        return st;
    }
    free(c.line);
    out.n = c.n;
    out.t_s = c.col[Q_TIME];
    for (int a = 0; a < 3; a++) {
        out.gyro[a] = c.col[Q_GYRO + a];
        out.accel[a] = c.col[Q_ACCEL + a];
    }
    out.temp_k = c.col[Q_TEMP];
    *log = out;
    return INS_OK;
}

ins_status mc_log_read(const char *path, mc_log *log, ins_err *err)
{
    return mc_log_read_opts(path, NULL, log, err);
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
    free(log->temp_k);
    memset(log, 0, sizeof *log);
}
