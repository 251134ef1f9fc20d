/*
 * test_traj.c - the trajectories/ module: CSV reader/writer, validation, the
 * quasi-static straight stop of the maneuver generator.
 *
 * Where the expected values come from:
 * - round trip: the doubles written are the reference, compared bit by bit;
 * - bad files: tests/bad/expected_traj.tsv (file, message substring), each
 *   file made by hand to break exactly one rule of doc/DESIGN.md (traj_multi_*:
 *   several rows, all reported in one message, one problem per line);
 * - generator: the closed forms of the raised-cosine stop derived in
 *   traj_gen.c and re-derived here independently (integration by parts),
 *   trapezoid relations between the columns with their error bounds, and
 *   the noise-free strap-down (ins_strapdown.h) as an independent integrator;
 * - the shipped files (vehicle model): tests/test_maneuver.c.
 */
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmocka.h>

#include "ins_strapdown.h"
#include "ins_units.h"
#include "traj.h"
#include "test_main.h"
#include "test_util.h"
#include "test_traj_util.h"
#include "test_msg_util.h"

#ifndef SOURCE_ROOT
#error "SOURCE_ROOT must give the repository path"
#endif

#define BAD_DIR SOURCE_ROOT "/tests/bad"
#define G_MPS2 9.81

/* A pointer value no function of the module returns: "*out untouched". */
static traj *const sentinel = (traj *)&sentinel;

/* ------------------------------------------------------------------------ */
/* helpers                                                                  */
/* ------------------------------------------------------------------------ */

/* A fresh private directory for files of one test (removed by rm_tree). */
static void make_tmpdir(char dir[64])
{
    snprintf(dir, 64, "/tmp/test_traj.XXXXXX");
    assert_non_null(mkdtemp(dir));
}

/* Remove the files in dir (one level) and dir itself. */
static void rm_tree(const char *dir)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) {
            continue;
        }
        char p[512];
        snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
        struct stat sb;
        if (stat(p, &sb) == 0 && S_ISDIR(sb.st_mode)) {
            rmdir(p);
        } else {
            unlink(p);
        }
    }
    closedir(d);
    rmdir(dir);
}

/* Number of entries in dir other than "." and "..". */
static int count_entries(const char *dir)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        n += strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0;
    }
    closedir(d);
    return n;
}

/* Write text to path (test fixture). */
static void write_text(const char *path, const char *text)
{
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    assert_int_equal(fwrite(text, 1, strlen(text), fp), strlen(text));
    assert_int_equal(fclose(fp), 0);
}

/* Bitwise equality of n doubles, reporting the first difference. */
static void assert_bits_equal(const double *a, const double *b, size_t n, const char *what)
{
    for (size_t i = 0; i < n; i++) {
        if (memcmp(&a[i], &b[i], sizeof(double)) != 0) {
            fail_msg("%s[%zu]: %.17g != %.17g", what, i, a[i], b[i]);
        }
    }
}

/* The vector columns of tr as (name, array) pairs. */
static void vector_columns(const traj *tr, double *cols[6], const char *names[6])
{
    double *const c[6] = {tr->p_n_m,      tr->v_n_mps,  tr->att_rad,
                          tr->gyro_radps, tr->acc_mps2, tr->grav_mps2};
    static const char *const nm[6] = {"p_n_m",      "v_n_mps",  "att_rad",
                                      "gyro_radps", "acc_mps2", "grav_mps2"};
    for (int i = 0; i < 6; i++) {
        cols[i] = c[i];
        names[i] = nm[i];
    }
}

/* The stop's plateau deceleration D = v0 / (T − (T₁ + T₂)/2) (m/s²), from
 * v0 = ∫a with raised-cosine ramps (each ramp's mean is half its height). */
static double plateau_decel(const traj_stop_params *p)
{
    return p->v0_mps / (p->t_stop_s - 0.5 * (p->onset_s + p->release_s));
}

/*
 * Stop distance for raised-cosine onset T₁, hold, raised-cosine release T₂,
 * derived independently of traj_gen.c's segment integrals: with v(T) = 0,
 * ∫₀ᵀ v dt = [t v]₀ᵀ − ∫₀ᵀ t a dt = D ∫₀ᵀ t w(t) dt, w the normalised
 * deceleration, and ∫₀^T₁ t(1 − cos(πt/T₁))/2 dt = T₁²/4 + T₁²/π²,
 * ∫ over the hold = ((T − T₂)² − T₁²)/2,
 * ∫ over the release = (T − T₂)T₂/2 + T₂²/4 − T₂²/π².
 */
static double stop_distance(const traj_stop_params *p)
{
    const double T = p->t_stop_s, T1 = p->onset_s, T2 = p->release_s, pi2 = INS_PI * INS_PI;
    const double tr = T - T2;
    return plateau_decel(p) * (T1 * T1 / 4 + T1 * T1 / pi2 + (tr * tr - T1 * T1) / 2 + tr * T2 / 2 +
                               T2 * T2 / 4 - T2 * T2 / pi2);
}

/* An asymmetric stop (the π² terms of stop_distance do not cancel), off
 * north, at a different rate: exercises the general paths of the generator. */
static void params_asymmetric(traj_stop_params *p)
{
    traj_stop_params_in_lane(p);
    p->fs_hz = 100.0;
    p->v0_mps = 25.0;
    p->t_stop_s = 8.0;
    p->onset_s = 0.3;
    p->release_s = 0.8;
    p->heading_rad = 30.0 * INS_RAD_PER_DEG;
    p->pitch_gradient_rad_per_mps2 = 2.0 * INS_RAD_PER_DEG / INS_G0_MPS2;
}

/* ------------------------------------------------------------------------ */
/* the type                                                                 */
/* ------------------------------------------------------------------------ */

static void test_alloc_free(void **state)
{
    (void)state;
    assert_null(traj_alloc(0));
    assert_null(traj_alloc(1));
    assert_null(traj_alloc(SIZE_MAX / 4)); /* size overflow is refused, not wrapped */
    traj_free(NULL);                       /* documented no-op */
    traj *tr = traj_alloc(3);
    assert_non_null(tr);
    assert_int_equal(tr->n, 3);
    assert_true(tr->gravity_mps2 == 9.81); /* traj.h: default 9.81 */
    assert_int_equal(tr->has_origin, 0);
    assert_string_equal(tr->generator, "");
    assert_string_equal(tr->notes, "");
    for (size_t i = 0; i < 9; i++) {
        assert_true(tr->acc_mps2[i] == 0.0 && tr->grav_mps2[i] == 0.0);
    }
    tr->acc_mps2[3] = 1.5;
    tr->grav_mps2[5] = 9.81;
    double f[3];
    traj_specific_force(tr, 1, f); /* f = acc − grav (doc/DESIGN.md) */
    assert_true(f[0] == 1.5 && f[1] == 0.0 && f[2] == -9.81);
    traj_free(tr);
}

static void test_column_names(void **state)
{
    (void)state;
    /* doc/DESIGN.md "Trajectory file (CSV)", in order */
    static const char *const expect[TRAJ_N_COLUMNS] = {
        "t_s",          "p_n_m",        "p_e_m",        "p_d_m",      "v_n_mps",
        "v_e_mps",      "v_d_mps",      "roll_rad",     "pitch_rad",  "yaw_rad",
        "gyro_x_radps", "gyro_y_radps", "gyro_z_radps", "acc_x_mps2", "acc_y_mps2",
        "acc_z_mps2",   "grav_x_mps2",  "grav_y_mps2",  "grav_z_mps2"};
    for (int c = 0; c < TRAJ_N_COLUMNS; c++) {
        assert_string_equal(traj_column_names[c], expect[c]);
    }
}

/* ------------------------------------------------------------------------ */
/* writer → reader                                                          */
/* ------------------------------------------------------------------------ */

/* A trajectory of awkward doubles (denormal, −0, extremes, 1/3, π). */
static traj *awkward_traj(void)
{
    const size_t n = 7;
    traj *tr = traj_alloc(n);
    assert_non_null(tr);
    static const double vals[] = {-0.0,
                                  4.9406564584124654e-324,
                                  1.0 / 3.0,
                                  INS_PI,
                                  19.999999999999996, /* in every column's bound */
                                  -1.2345678901234567e-200,
                                  0.1,
                                  -7.25,
                                  2.2250738585072014e-308,
                                  12.3456789123456789,
                                  1e-5,
                                  0.30000000000000004};
    const size_t nv = sizeof vals / sizeof vals[0];
    double *cols[6];
    const char *names[6];
    vector_columns(tr, cols, names);
    size_t j = 0;
    for (size_t k = 0; k < n; k++) {
        tr->t_s[k] = 0.1 + (double)k / 3.0; /* uniform to rounding, steps not representable */
        for (int c = 0; c < 6; c++) {
            for (int i = 0; i < 3; i++) {
                cols[c][3 * k + (size_t)i] = vals[j++ % nv] * (k % 2 ? -1.0 : 1.0);
            }
        }
    }
    tr->dt_s = (tr->t_s[n - 1] - tr->t_s[0]) / (double)(n - 1);
    tr->gravity_mps2 = 9.80665;
    tr->has_origin = 1;
    tr->origin_lat_deg = 48.7;
    tr->origin_lon_deg = -9.123456789012345;
    tr->origin_h_m = 300.25;
    snprintf(tr->generator, sizeof tr->generator, "test_traj awkward values, commas, too: a,b");
    snprintf(tr->notes, sizeof tr->notes,
             "pitch_gradient_deg_per_g: 1.5\nfree comment without a key\n");
    return tr;
}

static void test_round_trip_bit_exact(void **state)
{
    (void)state;
    char dir[64], path[128];
    make_tmpdir(dir);
    snprintf(path, sizeof path, "%s/rt.csv", dir);
    traj *a = awkward_traj();
    ins_err err = {{0}};
    assert_int_equal(traj_write_csv(a, path, &err), INS_OK);
    assert_int_equal(count_entries(dir), 1); /* no temporary left beside it */
    traj *b = sentinel;
    ins_status st = traj_read_csv(path, &b, &err);
    if (st != INS_OK) {
        fail_msg("%s", err.msg);
    }
    assert_int_equal(b->n, a->n);
    assert_bits_equal(b->t_s, a->t_s, a->n, "t_s");
    double *ca[6], *cb[6];
    const char *names[6];
    vector_columns(a, ca, names);
    vector_columns(b, cb, names);
    for (int c = 0; c < 6; c++) {
        assert_bits_equal(cb[c], ca[c], 3 * a->n, names[c]);
    }
    /* dt_s = mean step, computed the same way by both */
    assert_bits_equal(&b->dt_s, &a->dt_s, 1, "dt_s");
    /* metadata round trip */
    assert_bits_equal(&b->gravity_mps2, &a->gravity_mps2, 1, "gravity_mps2");
    assert_int_equal(b->has_origin, 1);
    assert_bits_equal(&b->origin_lat_deg, &a->origin_lat_deg, 1, "origin_lat_deg");
    assert_bits_equal(&b->origin_lon_deg, &a->origin_lon_deg, 1, "origin_lon_deg");
    assert_bits_equal(&b->origin_h_m, &a->origin_h_m, 1, "origin_h_m");
    assert_string_equal(b->generator, a->generator);
    assert_string_equal(b->notes, a->notes);
    assert_string_equal(b->source, path);

    /* without origin: none comes back; overwriting an existing file works */
    a->has_origin = 0;
    a->notes[0] = '\0';
    a->generator[0] = '\0';
    traj_free(b);
    assert_int_equal(traj_write_csv(a, path, &err), INS_OK);
    assert_int_equal(traj_read_csv(path, &b, &err), INS_OK);
    assert_int_equal(b->has_origin, 0);
    assert_string_equal(b->generator, "");
    assert_string_equal(b->notes, "");
    traj_free(b);
    traj_free(a);
    rm_tree(dir);
}

static void test_write_failures(void **state)
{
    (void)state;
    char dir[64], path[160];
    make_tmpdir(dir);
    traj *tr = awkward_traj();
    ins_err err = {{0}};

    /* a directory that does not exist: no temporary can be made */
    snprintf(path, sizeof path, "%s/no/such/dir/x.csv", dir);
    assert_int_equal(traj_write_csv(tr, path, &err), INS_ERR_IO);
    assert_non_null(strstr(err.msg, "cannot create a temporary file"));

    /* the target is a directory: refused before a temporary is made (ins_outfile.h: only a
     * regular file is replaced), so none is left */
    snprintf(path, sizeof path, "%s/sub", dir);
    assert_int_equal(mkdir(path, 0755), 0);
    assert_int_equal(traj_write_csv(tr, path, &err), INS_ERR_IO);
    assert_non_null(strstr(err.msg, "Is a directory"));
    assert_int_equal(count_entries(dir), 1);

    /* values the reader would reject are refused before any file is made */
    snprintf(path, sizeof path, "%s/nan.csv", dir);
    tr->acc_mps2[4] = NAN;
    assert_int_equal(traj_write_csv(tr, path, &err), INS_ERR_INPUT);
    assert_non_null(strstr(err.msg, "acc_y_mps2 is not finite"));
    tr->acc_mps2[4] = 0.0;
    snprintf(tr->generator, sizeof tr->generator, "two\nlines");
    assert_int_equal(traj_write_csv(tr, path, &err), INS_ERR_INPUT);
    tr->generator[0] = '\0';
    snprintf(tr->notes, sizeof tr->notes, "gravity_mps2: 3\n");
    assert_int_equal(traj_write_csv(tr, path, &err), INS_ERR_INPUT);
    assert_int_equal(count_entries(dir), 1);
    traj_free(tr);
    rm_tree(dir);
}

/* CRLF, a byte order mark, blanks, trailing empty lines, very long lines. */
static void test_read_tolerated_forms(void **state)
{
    (void)state;
    char dir[64], path[128];
    make_tmpdir(dir);
    snprintf(path, sizeof path, "%s/forms.csv", dir);
    const size_t long_bytes = 1u << 20; /* 1 MiB: far beyond any fixed buffer */
    const size_t cap = 2 * long_bytes + 4096;
    char *text = malloc(cap);
    assert_non_null(text);
    size_t len = 0;
    len += (size_t)snprintf(text + len, cap - len, "\xEF\xBB\xBF# generator:  spaced text \r\n");
    len += (size_t)snprintf(text + len, cap - len, "#vehicle: test car\r\n# ");
    memset(text + len, 'x', long_bytes); /* a 1 MiB comment: too long for notes, dropped */
    len += long_bytes;
    len += (size_t)snprintf(text + len, cap - len, "\r\n\r\n");
    for (int c = 0; c < TRAJ_N_COLUMNS; c++) {
        len += (size_t)snprintf(text + len, cap - len, " %s %s", traj_column_names[c],
                                c + 1 < TRAJ_N_COLUMNS ? "," : "\r\n");
    }
    for (int k = 0; k < 3; k++) {
        for (int c = 0; c < TRAJ_N_COLUMNS; c++) {
            if (k == 1 && c == 4) {
                /* a 1 MiB number: 1.000…0001 with the 1 beyond double precision */
                len += (size_t)snprintf(text + len, cap - len, "1.");
                memset(text + len, '0', long_bytes);
                len += long_bytes;
                len += (size_t)snprintf(text + len, cap - len, "1,");
                continue;
            }
            double v = c == 0 ? 0.01 * k : c + 0.5;
            len += (size_t)snprintf(text + len, cap - len, "\t%g ,", v);
            if (c + 1 == TRAJ_N_COLUMNS) {
                text[len - 1] = '\r';
                text[len++] = '\n';
            }
        }
    }
    len += (size_t)snprintf(text + len, cap - len, "\r\n  \r\n\n");
    assert_true(len < cap);
    text[len] = '\0';
    write_text(path, text);
    free(text);

    traj *tr = sentinel;
    ins_err err = {{0}};
    ins_status st = traj_read_csv(path, &tr, &err);
    if (st != INS_OK) {
        fail_msg("%s", err.msg);
    }
    assert_int_equal(tr->n, 3);
    assert_true(tr->t_s[2] == 0.02);
    assert_true(tr->v_n_mps[3] == 1.0); /* 1 + 1e-1048576 rounds to 1 */
    assert_true(tr->v_n_mps[0] == 4.5); /* column 4 (0-based) = 4 + 0.5 */
    assert_true(tr->grav_mps2[8] == 18.5);
    assert_string_equal(tr->generator, "spaced text");
    assert_string_equal(tr->notes, "vehicle: test car\n");
    assert_true(tr->gravity_mps2 == 9.81); /* absent: the default */
    assert_close(tr->dt_s, 0.01, 1e-18);   /* (0.02 − 0)/2, rounding only */
    traj_free(tr);
    rm_tree(dir);
}

static void test_read_directory_and_missing(void **state)
{
    (void)state;
    traj *tr = sentinel;
    ins_err err = {{0}};
    assert_int_equal(traj_read_csv(BAD_DIR, &tr, &err), INS_ERR_IO);
    assert_non_null(strstr(err.msg, BAD_DIR
                           ": the trajectory CSV file is a directory (expected a regular file)"));
    assert_ptr_equal(tr, sentinel);
    assert_int_equal(traj_read_csv(BAD_DIR "/no_such_file.csv", &tr, &err), INS_ERR_IO);
    char expect[256];
    snprintf(expect, sizeof expect, "%s: cannot open the trajectory CSV file (%s)",
             BAD_DIR "/no_such_file.csv", strerror(ENOENT));
    assert_string_equal(err.msg, expect);
    assert_ptr_equal(tr, sentinel);
    /* err may be NULL */
    assert_int_equal(traj_read_csv(BAD_DIR "/traj_nan.csv", &tr, NULL), INS_ERR_INPUT);
    assert_ptr_equal(tr, sentinel);
}

/*
 * traj_csv_estimate_rows (the memory pre-check's estimate) against the rows
 * each shipped trajectory reads to: exact (the files end with a line end,
 * have no empty lines; the count is of line ends, so 0.5 decides).
 */
static void test_estimate_rows(void **state)
{
    (void)state;
    static const char *const files[] = {"stationary_20s.csv", "aggressive_in_lane_stop_10s.csv",
                                        "iso3888_double_lane_change_80kmh.csv",
                                        "conservative_shoulder_stop_20s.csv"};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; ++i) {
        char path[512];
        snprintf(path, sizeof path, "%s/trajectories/%s", SOURCE_ROOT, files[i]);
        traj *tr = NULL;
        double rows = 0.0, size = 0.0;
        assert_int_equal(traj_read_csv(path, &tr, NULL), INS_OK);
        assert_int_equal(traj_csv_estimate_rows(path, &rows, &size, NULL), INS_OK);
        assert_true(size > 0.0);
        if (!(fabs(rows - (double)tr->n) <= 0.5)) {
            fail_msg("%s: estimate %.1f rows, read %zu", files[i], rows, tr->n);
        }
        traj_free(tr);
    }
    double rows = 0.0, size = 0.0;
    ins_err err = {{0}};
    assert_int_equal(traj_csv_estimate_rows(BAD_DIR, &rows, &size, &err), INS_ERR_IO);
    assert_non_null(strstr(err.msg, "is a directory"));
}

/* Every file of tests/bad/expected_traj.tsv fails with its message. */
static void test_bad_files(void **state)
{
    (void)state;
    FILE *fp = fopen(BAD_DIR "/expected_traj.tsv", "r");
    assert_non_null(fp);
    char *line = NULL;
    size_t cap = 0;
    int n_cases = 0, n_failed = 0;
    char listed[64][128];
    while (getline(&line, &cap, fp) > 0) {
        line[strcspn(line, "\r\n")] = '\0';
        char *tab = strchr(line, '\t');
        if (line[0] == '\0') {
            continue;
        }
        assert_non_null(tab);
        *tab = '\0';
        const char *name = line, *expect = tab + 1;
        assert_true(n_cases < 64 && strlen(name) < sizeof listed[0]);
        snprintf(listed[n_cases++], sizeof listed[0], "%s", name);
        char path[512];
        snprintf(path, sizeof path, "%s/%s", BAD_DIR, name);
        const int exists = access(path, F_OK) == 0;
        traj *tr = sentinel;
        ins_err err = {{0}};
        ins_status st = traj_read_csv(path, &tr, &err);
        /* a missing file is an I/O error, every existing one bad input */
        const ins_status want = exists ? INS_ERR_INPUT : INS_ERR_IO;
        if (st != want || strstr(err.msg, expect) == NULL || tr != sentinel) {
            print_error("%s: status %d (want %d), message \"%s\" (want substring \"%s\")%s\n", name,
                        (int)st, (int)want, err.msg, expect,
                        tr != sentinel ? ", *out changed" : "");
            n_failed++;
        }
        if (tr != sentinel) {
            traj_free(tr);
        }
    }
    free(line);
    fclose(fp);
    assert_true(n_cases >= 12);
    assert_int_equal(n_failed, 0);

    /* every traj_*.csv in tests/bad is listed (none is left untested) */
    DIR *d = opendir(BAD_DIR);
    assert_non_null(d);
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        size_t len = strlen(e->d_name);
        if (strncmp(e->d_name, "traj_", 5) != 0 || len < 4 ||
            strcmp(e->d_name + len - 4, ".csv") != 0) {
            continue;
        }
        int found = 0;
        for (int i = 0; i < n_cases; i++) {
            found |= strcmp(listed[i], e->d_name) == 0;
        }
        if (!found) {
            print_error("%s is not in expected_traj.tsv\n", e->d_name);
            n_failed++;
        }
    }
    closedir(d);
    assert_int_equal(n_failed, 0);
}

/*
 * Reads the bad trajectory file `path`, which must fail with INS_ERR_INPUT and
 * leave the output untouched; splits its message into up to `max` lines[] (in
 * buf, size bytes: split_msg) and returns their count.
 */
static size_t bad_read_lines(const char *path, char *buf, size_t size, char **lines, size_t max)
{
    traj *tr = sentinel;
    ins_err err = {{0}};
    assert_int_equal(traj_read_csv(path, &tr, &err), INS_ERR_INPUT);
    assert_ptr_equal(tr, sentinel);
    return split_msg(err.msg, buf, size, lines, max);
}

/* Three bad rows (lines 6, 9, 12): all three reported, in order, the first
 * exactly as a reader that stops at the first problem words it. */
static void test_multi_problems(void **state)
{
    (void)state;
    const char *path = BAD_DIR "/traj_multi_three.csv";
    char buf[INS_ERR_MSG_BYTES];
    char *lines[8];
    assert_int_equal(bad_read_lines(path, buf, sizeof buf, lines, 8), 3);
    char first[600];
    snprintf(first, sizeof first,
             "%s:6: column v_n_mps (field 5): 'nan' is not finite (expected a finite number)",
             path);
    assert_string_equal(lines[0], first);
    assert_at_line(lines[1], path, 9);
    assert_non_null(strstr(lines[1], "18 fields (expected 19)"));
    assert_at_line(lines[2], path, 12);
    assert_non_null(strstr(lines[2], "'north' is not a number"));
}

/* Fifty bad rows (lines 6..55): the first ten, then "... and 40 more". */
static void test_multi_bound(void **state)
{
    (void)state;
    const char *path = BAD_DIR "/traj_multi_fifty.csv";
    char buf[INS_ERR_MSG_BYTES];
    char *lines[16];
    assert_int_equal(bad_read_lines(path, buf, sizeof buf, lines, 16), 11);
    for (int i = 0; i < 10; i++) {
        assert_at_line(lines[i], path, 6 + i);
    }
    assert_string_equal(lines[10], "... and 40 more problems");
}

/* Long lines (a 500-byte path): fewer than ten fit; every line shown is
 * whole and the count closes the list (shown + more = 50). */
static void test_multi_truncated(void **state)
{
    (void)state;
    char dir[] = "/tmp/strapsim-multi.XXXXXX";
    assert_non_null(mkdtemp(dir));
    char sub[400], path[800];
    char name[241];
    memset(name, 'd', sizeof name - 1);
    name[sizeof name - 1] = '\0';
    snprintf(sub, sizeof sub, "%s/%s", dir, name);
    assert_int_equal(mkdir(sub, 0700), 0);
    name[200] = '\0';
    snprintf(path, sizeof path, "%s/%s.csv", sub, name);
    FILE *in = fopen(BAD_DIR "/traj_multi_fifty.csv", "r");
    FILE *out = fopen(path, "w");
    assert_non_null(in);
    assert_non_null(out);
    int ch;
    while ((ch = getc(in)) != EOF) {
        putc(ch, out);
    }
    fclose(in);
    assert_int_equal(fclose(out), 0);

    char buf[INS_ERR_MSG_BYTES];
    char *lines[16];
    size_t n = bad_read_lines(path, buf, sizeof buf, lines, 16);
    assert_true(n >= 3 && n < 11);
    for (size_t i = 0; i + 1 < n; i++) {
        assert_at_line(lines[i], path, 6 + (int)i);
        assert_non_null(strstr(lines[i], "(expected a finite number)"));
    }
    char more[64];
    snprintf(more, sizeof more, "... and %zu more problems", 50 - (n - 1));
    assert_string_equal(lines[n - 1], more);
    assert_int_equal(unlink(path), 0);
    assert_int_equal(rmdir(sub), 0);
    assert_int_equal(rmdir(dir), 0);
}

/* ------------------------------------------------------------------------ */
/* generator                                                                */
/* ------------------------------------------------------------------------ */

static traj *generate(const traj_stop_params *p)
{
    traj *tr = sentinel;
    ins_err err = {{0}};
    ins_status st = traj_generate_stop(p, &tr, &err);
    if (st != INS_OK) {
        fail_msg("traj_generate_stop: %s", err.msg);
    }
    return tr;
}

static void test_gen_in_lane_values(void **state)
{
    (void)state;
    traj_stop_params p;
    traj_stop_params_in_lane(&p);
    /* the seed's scenario (§2.2.3): 130 km/h, 10 s, 200 Hz, north; 1.5 °/g */
    assert_true(p.v0_mps == 130.0 / 3.6);
    assert_true(p.t_stop_s == 10.0 && p.fs_hz == 200.0 && p.heading_rad == 0.0);
    assert_close(p.pitch_gradient_rad_per_mps2 * INS_G0_MPS2 / INS_RAD_PER_DEG, 1.5, 1e-14);
    assert_true(p.g_mps2 == G_MPS2);

    traj *tr = generate(&p);
    assert_int_equal(tr->n, 2001); /* t = 0 … 10 s inclusive at 200 Hz */
    assert_true(tr->t_s[0] == 0.0 && tr->t_s[2000] == 10.0);
    assert_close(tr->dt_s, 0.005, 1e-18); /* 10/2000: exact but for rounding */
    assert_true(tr->gravity_mps2 == G_MPS2);
    assert_non_null(strstr(tr->notes, "pitch_gradient_deg_per_g: 1.5\n"));

    /* v(0) = 130/3.6 (the same double expression: exact up to one rounding) */
    assert_close(tr->v_n_mps[0], 130.0 / 3.6, 1e-12);
    /* v(10) = 0: the plateau is chosen so; 1e-9 m/s covers rounding */
    const size_t e = 3 * (tr->n - 1);
    assert_close(tr->v_n_mps[e], 0.0, 1e-9);
    /* mean deceleration v0/10 s = 3.6111 m/s² (seed: "about 3.6 m/s²") */
    assert_close((tr->v_n_mps[0] - tr->v_n_mps[e]) / 10.0, 130.0 / 36.0, 1e-12);
    assert_close((tr->v_n_mps[0] - tr->v_n_mps[e]) / 10.0, 3.611, 1e-3);
    /* stop distance = v0·T/2 for equal ramps (stop_distance reduces to it);
     * 1e-9 m: quadrature error ≪ that, rounding of 2000 sums ~1e-12 m */
    assert_close(tr->p_n_m[e], stop_distance(&p), 1e-9);
    assert_close(tr->p_n_m[e], 130.0 / 3.6 * 10.0 / 2.0, 1e-9);
    for (size_t k = 0; k < tr->n; k++) { /* straight north, level */
        assert_true(tr->p_n_m[3 * k + 1] == 0.0 && tr->p_n_m[3 * k + 2] == 0.0);
        assert_true(tr->att_rad[3 * k] == 0.0 && tr->att_rad[3 * k + 2] == 0.0);
    }

    /* plateau (t = 5 s, sample 1000): a = −D, pitch = k·a (dive, nose down) */
    const double D = plateau_decel(&p); /* 36.111/9.5 = 3.8012 m/s² */
    assert_close(D, 3.8011695906432748, 1e-15);
    const size_t m = 3 * 1000;
    assert_close(tr->att_rad[m + 1], p.pitch_gradient_rad_per_mps2 * -D, 1e-15);
    assert_true(tr->att_rad[m + 1] < 0.0);
    assert_close(tr->gyro_radps[m + 1], 0.0, 1e-18); /* constant pitch */
    /* acc = C_n^b [−D, 0, 0] with C_b^n = Ry(θ): [−D cosθ, 0, −D sinθ];
     * a few ulps of 3.8 m/s² */
    const double th = tr->att_rad[m + 1];
    assert_close(tr->acc_mps2[m], -D * cos(th), 1e-14);
    assert_close(tr->acc_mps2[m + 2], -D * sin(th), 1e-14);
    assert_close(tr->grav_mps2[m], -G_MPS2 * sin(th), 1e-14);
    assert_close(tr->grav_mps2[m + 2], G_MPS2 * cos(th), 1e-14);

    /* at rest-level (t = 0: cruising, t = 10: standing) f = [0, 0, −g] */
    double f[3];
    const size_t ends[2] = {0, tr->n - 1};
    for (int i = 0; i < 2; i++) {
        traj_specific_force(tr, ends[i], f);
        assert_close(f[0], 0.0, 1e-15);
        assert_close(f[1], 0.0, 1e-15);
        assert_close(f[2], -G_MPS2, 1e-15);
    }
    traj_free(tr);
}

/*
 * Columns consistent with each other, checked without the strap-down: over
 * each sample interval h the trapezoid rule relates a quantity to its
 * derivative x′ with error ≤ h³/12·max|x‴| (T₁ = the shorter ramp):
 *   v_n:  Δv = h/2 (a_k + a_k+1), a_n = C_b^n acc, |v‴| = |jerk′| ≤ D(π/T₁)²/2;
 *   p_n:  Δp = h/2 (v_k + v_k+1), |p‴| = |jerk| ≤ D·π/(2T₁);
 *   θ:    Δθ = h/2 (q_k + q_k+1) (roll = 0, yaw const ⇒ θ̇ = q),
 *         |θ‴| = k|jerk″| ≤ k·D(π/T₁)³/2.
 * The bounds are attained at the ramp ends, so the tolerance is the bound
 * + 1 % + rounding: a column off by 1e-4 relative would fail.
 */
static void check_trapezoid(const traj_stop_params *p)
{
    traj *tr = generate(p);
    const double h = 1.0 / p->fs_hz, D = plateau_decel(p);
    const double T1 = fmin(p->onset_s, p->release_s);
    const double jerk_max = D * INS_PI / (2 * T1);
    const double jerk1_max = D * pow(INS_PI / T1, 2) / 2;
    const double jerk2_max = D * pow(INS_PI / T1, 3) / 2;
    const double h3 = h * h * h / 12.0;
    const double tol_v = h3 * jerk1_max * 1.01 + 1e-13;
    const double tol_p = h3 * jerk_max * 1.01 + 1e-12;
    const double tol_th = h3 * fabs(p->pitch_gradient_rad_per_mps2) * jerk2_max * 1.01 + 1e-15;
    double worst_v = 0, worst_p = 0, worst_th = 0;
    double a_prev[3] = {0};
    for (size_t k = 0; k < tr->n; k++) {
        double c[3][3], a[3] = {0, 0, 0};
        ins_dcm_from_euler(&tr->att_rad[3 * k], c);
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) {
                a[i] += c[i][j] * tr->acc_mps2[3 * k + j];
            }
        }
        if (k > 0) {
            for (int i = 0; i < 3; i++) {
                const size_t cur = 3 * k + i, prv = 3 * (k - 1) + i;
                double dv = tr->v_n_mps[cur] - tr->v_n_mps[prv] - h / 2 * (a[i] + a_prev[i]);
                double dp =
                    tr->p_n_m[cur] - tr->p_n_m[prv] - h / 2 * (tr->v_n_mps[cur] + tr->v_n_mps[prv]);
                worst_v = fmax(worst_v, fabs(dv));
                worst_p = fmax(worst_p, fabs(dp));
            }
            double dth = tr->att_rad[3 * k + 1] - tr->att_rad[3 * k - 2] -
                         h / 2 * (tr->gyro_radps[3 * k + 1] + tr->gyro_radps[3 * k - 2]);
            worst_th = fmax(worst_th, fabs(dth));
        }
        memcpy(a_prev, a, sizeof a);
    }
    print_message("trapezoid residuals: v %.3g (bound %.3g) m/s, p %.3g (bound %.3g) m, "
                  "pitch %.3g (bound %.3g) rad\n",
                  worst_v, tol_v, worst_p, tol_p, worst_th, tol_th);
    assert_true(worst_v <= tol_v);
    assert_true(worst_p <= tol_p);
    assert_true(worst_th <= tol_th);
    traj_free(tr);
}

static void test_gen_trapezoid_consistency(void **state)
{
    (void)state;
    traj_stop_params p;
    traj_stop_params_in_lane(&p);
    check_trapezoid(&p);
    params_asymmetric(&p);
    check_trapezoid(&p);
}

static void test_gen_asymmetric(void **state)
{
    (void)state;
    traj_stop_params p;
    params_asymmetric(&p);
    traj *tr = generate(&p);
    assert_int_equal(tr->n, 801);
    const size_t e = 3 * (tr->n - 1);
    const double d = stop_distance(&p);
    /* the π² terms no longer cancel: d ≠ v0·T/2 by a visible amount */
    assert_true(fabs(d - p.v0_mps * p.t_stop_s / 2) > 0.1);
    /* along the heading 30°: 1e-9 m as in the in-lane test */
    assert_close(tr->p_n_m[e], d * cos(p.heading_rad), 1e-9);
    assert_close(tr->p_n_m[e + 1], d * sin(p.heading_rad), 1e-9);
    assert_true(tr->p_n_m[e + 2] == 0.0);
    assert_close(tr->v_n_mps[e], 0.0, 1e-9);
    assert_close(tr->v_n_mps[e + 1], 0.0, 1e-9);
    assert_close(tr->att_rad[e + 2], p.heading_rad, 0.0); /* yaw held exactly */
    /* body rate with yaw ψ ≠ 0 and roll 0: ω_b = [0, θ̇, 0] */
    for (size_t k = 0; k < tr->n; k++) {
        assert_true(tr->gyro_radps[3 * k] == 0.0);
        assert_close(tr->gyro_radps[3 * k + 2], 0.0, 0.0);
    }
    traj_free(tr);
}

static void test_gen_bad_params(void **state)
{
    (void)state;
    traj_stop_params ok;
    traj_stop_params_in_lane(&ok);
    traj_stop_params p;
    struct {
        const char *what;
        double *field;
        double value;
    } cases[] = {
        {"fs_hz", &p.fs_hz, 0.0},
        {"v0_mps", &p.v0_mps, NAN},
        {"v0_mps", &p.v0_mps, -1.0},
        {"t_stop_s", &p.t_stop_s, -10.0},
        {"onset_s", &p.onset_s, 0.0},
        {"release_s", &p.release_s, INFINITY},
        {"onset_s + release_s", &p.onset_s, 9.8},
        {"whole number of samples", &p.t_stop_s, 10.001},
        {"pitch", &p.pitch_gradient_rad_per_mps2, 1.0},
        {"g_mps2", &p.g_mps2, 0.0},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        p = ok;
        *cases[i].field = cases[i].value;
        traj *tr = sentinel;
        ins_err err = {{0}};
        assert_int_equal(traj_generate_stop(&p, &tr, &err), INS_ERR_INPUT);
        assert_ptr_equal(tr, sentinel);
        if (strstr(err.msg, cases[i].what) == NULL) {
            fail_msg("case %zu: '%s' lacks '%s'", i, err.msg, cases[i].what);
        }
    }
}

/* ------------------------------------------------------------------------ */
/* strap-down consistency of the generated stop                            */
/* ------------------------------------------------------------------------ */

/* Largest position and attitude errors along a strap-down run. */
typedef struct track_err {
    const traj *tr;
    double pos_max_m, att_max_rad;
} track_err;

static void track_step(void *ctx, size_t k, const ins_nav_state *x)
{
    track_err *te = ctx;
    for (int i = 0; i < 3; i++) {
        test_max_abs_diff(&te->pos_max_m, x->p_n_m[i], te->tr->p_n_m[3 * k + i]);
        test_max_abs_diff(&te->att_max_rad, x->att_rad[i], te->tr->att_rad[3 * k + i]);
    }
}

/*
 * Noise-free strap-down of tr's IMU columns from its first state; returns
 * the final position error (m, largest axis) and attitude error (rad,
 * largest angle) and the largest of each along the run.
 */
static void strapdown_errors(const traj *tr, double *pos_end_m, double *att_end_rad, track_err *te)
{
    te->tr = tr;
    te->pos_max_m = te->att_max_rad = 0.0;
    test_strapdown_traj(tr, track_step, te, pos_end_m, att_end_rad);
}

/*
 * The quasi-static stop's IMU columns (traj_generate_stop with the seed's
 * in-lane parameters, 200 Hz) integrate back to its own trajectory. (The
 * shipped aggressive_in_lane_stop_10s.csv now comes from the vehicle model
 * and its maneuver file; tests/test_maneuver.c checks it and the rest of the
 * library, golden and strap-down.)
 * Expected: errors from the strap-down's discretisation only. Its inputs are
 * linearly interpolated between samples, so the attitude behaves like the
 * trapezoid rule: pitch error ≈ h²/12·Δθ̈ = h²/12·k·Δjerk′ ≈ 8e-7 rad over the
 * onset (cancelling over the release), which tilts gravity into the north
 * channel for the 9 s plateau: ≈ 8e-7·g·9²/2 ≈ 0.3 mm. Tolerances 1 mm and
 * 1 µrad (the brief) are thus met with room; a file whose gyro or
 * acceleration were off by 1e-3 relative would miss them by far. The second
 * part shows the residual is the integrator's: doubling the rate divides the
 * largest errors by about 4 (second order); a file inconsistency would not
 * shrink.
 */
static void test_gen_strapdown_consistency(void **state)
{
    (void)state;
    traj_stop_params p;
    traj_stop_params_in_lane(&p);
    traj *tr = generate(&p);
    double pos_end, att_end;
    track_err te;
    strapdown_errors(tr, &pos_end, &att_end, &te);
    print_message("strap-down of the quasi-static stop: final position error %.3e m, attitude "
                  "%.3e rad; largest along the run %.3e m, %.3e rad\n",
                  pos_end, att_end, te.pos_max_m, te.att_max_rad);
    assert_true(pos_end < 1e-3);
    assert_true(att_end < 1e-6);
    assert_true(te.pos_max_m < 1e-3);
    assert_true(te.att_max_rad < 1e-6);
    traj_free(tr);

    p.fs_hz = 400.0;
    traj *fine = generate(&p);
    double pos_end2, att_end2;
    track_err te2;
    strapdown_errors(fine, &pos_end2, &att_end2, &te2);
    print_message("at 400 Hz: final %.3e m, %.3e rad; largest %.3e m, %.3e rad "
                  "(ratios %.2f, %.2f)\n",
                  pos_end2, att_end2, te2.pos_max_m, te2.att_max_rad, te.pos_max_m / te2.pos_max_m,
                  te.att_max_rad / te2.att_max_rad);
    /* second order: ratio 4; [3, 5] allows for the higher-order terms */
    assert_true(te.pos_max_m / te2.pos_max_m > 3.0 && te.pos_max_m / te2.pos_max_m < 5.0);
    assert_true(te.att_max_rad / te2.att_max_rad > 3.0 && te.att_max_rad / te2.att_max_rad < 5.0);
    traj_free(fine);
}

TEST_MAIN(cmocka_unit_test(test_alloc_free), cmocka_unit_test(test_column_names),
          cmocka_unit_test(test_round_trip_bit_exact), cmocka_unit_test(test_write_failures),
          cmocka_unit_test(test_read_tolerated_forms),
          cmocka_unit_test(test_read_directory_and_missing), cmocka_unit_test(test_bad_files),
          cmocka_unit_test(test_estimate_rows), cmocka_unit_test(test_multi_problems),
          cmocka_unit_test(test_multi_bound), cmocka_unit_test(test_multi_truncated),
          cmocka_unit_test(test_gen_in_lane_values),
          cmocka_unit_test(test_gen_trapezoid_consistency), cmocka_unit_test(test_gen_asymmetric),
          cmocka_unit_test(test_gen_bad_params), cmocka_unit_test(test_gen_strapdown_consistency))
