/*
 * mc_budget_ckpt.c - a budget's checkpoints: the index DIR/budget.ckpt and
 * one run checkpoint per configuration, DIR/budget_RR.ckpt (mc_budget.h).
 */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ins_infile.h"
#include "ins_outfile.h"
#include "mc_budget.h"
#include "mc_budget_ckpt.h"

#define INDEX_MAGIC "strapsim budget checkpoint 1"
#define INDEX_MAX_BYTES (16L * 1024L * 1024L)

void mc_budget_ckpt_row_name(size_t row, char *name, size_t size)
{
    snprintf(name, size, "budget_%02zu.ckpt", row);
}

/* The configuration a row's checkpoint names (mc_ckpt_info.config): which term its sums are of. */
static void row_config(size_t row, size_t n_rows, char *config, size_t size)
{
    snprintf(config, size, "budget row %zu of %zu", row, n_rows);
}

/* The index text without its checksum line: rows 0 .. cur, cur with tenths_cur tenths. */
static char *format_index(const mc_budget_ckpt *ck, const mc_budget *b, size_t cur, int tenths_cur,
                          long iterations, size_t *len)
{
    char *buf = NULL;
    FILE *m = open_memstream(&buf, len);
    if (m == NULL) {
        return NULL;
    }
    int bad = fprintf(m, INDEX_MAGIC "\nconfigurations: %zu\niterations: %ld\n",
                      b->pred.n_terms + 1, iterations) < 0;
    for (size_t i = 0; i <= cur && !bad; ++i) {
        const int tenths = i < cur ? MC_BUDGET_TENTHS : tenths_cur;
        const mc_convergence *cv = &b->rows[i].conv;
        bad = fprintf(m, "row: %zu %ld %d\n", i, ck->row_blocks[i], tenths) < 0;
        for (int t = 0; t < tenths && !bad; ++t) {
            bad = fprintf(m, "tenth: %ld %a", cv->iterations[t], cv->wall_s[t]) < 0;
            for (int c = 0; c < MC_N_CHAN && !bad; ++c) {
                bad = fprintf(m, " %a %a", cv->sigma_m[t][c], cv->ci_half_m[t][c]) < 0;
            }
            bad = bad || fputc('\n', m) == EOF;
        }
    }
    if (fclose(m) != 0 || bad) {
        free(buf);
        return NULL;
    }
    return buf;
}

static ins_status write_index(const mc_budget_ckpt *ck, const mc_budget *b, size_t cur,
                              int tenths_cur, long iterations, ins_err *err)
{
    size_t len = 0;
    char *text = format_index(ck, b, cur, tenths_cur, iterations, &len);
    if (text == NULL) {
        ins_err_set(err, "%s/%s: out of memory formatting the checkpoint", ck->dir,
                    MC_BUDGET_CKPT_FILE);
        return INS_ERR_NOMEM;
    }
    ins_status st = mc_ckpt_write_text(ck->dir, MC_BUDGET_CKPT_FILE, text, len, err);
    free(text);
    return st;
}

void mc_budget_ckpt_save(mc_budget_ckpt *ck, const mc_budget *b, size_t cur, int tenths_cur,
                         long iterations, const mc_acc *total, long blocks)
{
    char name[32];
    mc_budget_ckpt_row_name(cur, name, sizeof name);
    mc_ckpt_info info = ck->info;
    info.blocks = blocks;
    row_config(cur, b->pred.n_terms + 1, info.config, sizeof info.config);
    ck->status = ins_outfile_mkdir_p(ck->dir, &ck->err);
    if (ck->status == INS_OK) {
        ck->status = mc_ckpt_write_named(ck->dir, name, &info, total, &ck->err);
    }
    if (ck->status == INS_OK) {
        ck->row_blocks[cur] = blocks; /* the index last: it never names blocks not on disk */
        ck->status = write_index(ck, b, cur, tenths_cur, iterations, &ck->err);
    }
}

ins_status mc_budget_ckpt_load_row(const mc_budget_ckpt *ck, size_t row, mc_acc **acc, ins_err *err)
{
    char name[32], path[INS_OUTFILE_PATH_BYTES];
    mc_budget_ckpt_row_name(row, name, sizeof name);
    snprintf(path, sizeof path, "%s/%s", ck->dir, name);
    mc_ckpt_info info;
    ins_status st = mc_ckpt_read_named(ck->dir, name, &info, acc, err);
    if (st != INS_OK) {
        return st;
    }
    char config[sizeof info.config];
    row_config(row, ck->saved->configurations, config, sizeof config);
    st = mc_ckpt_info_match(path, &info, &ck->info, err);
    if (st == INS_OK) {
        st = mc_ckpt_config_match(path, &info, config, err);
    }
    if (st == INS_OK &&
        (info.blocks != ck->saved->rows[row].blocks || info.iterations != ck->saved->iterations)) {
        ins_err_set(err,
                    "%s: blocks: %ld, iterations: %ld do not match %s/%s (expected %ld and %ld)",
                    path, info.blocks, info.iterations, ck->dir, MC_BUDGET_CKPT_FILE,
                    ck->saved->rows[row].blocks, ck->saved->iterations);
        st = INS_ERR_INPUT;
    }
    if (st != INS_OK) {
        mc_acc_free(*acc);
        *acc = NULL;
    }
    return st;
}

/* ---- reader ---- */

/* "KEY: N" with lo <= N <= hi. */
static ins_status read_long(mc_ckpt_text *r, const char *key, long lo, long hi, long *out)
{
    char *line = mc_ckpt_text_line(r);
    ++r->line;
    const size_t k = strlen(key);
    char *end = NULL;
    errno = 0;
    const long v = line != NULL && strncmp(line, key, k) == 0 && strncmp(line + k, ": ", 2) == 0
                       ? strtol(line + k + 2, &end, 10)
                       : 0;
    if (end == NULL || end == line + k + 2 || *end != '\0' || errno != 0 || v < lo || v > hi) {
        return mc_ckpt_text_bad(r, "expected '%s: N' with N from %ld to %ld", key, lo, hi);
    }
    *out = v;
    return INS_OK;
}

/* Parse n values of "%a" from p; 1 when all are there, finite and end the line. */
static int parse_doubles(char *p, double *v, int n)
{
    for (int i = 0; i < n; ++i) {
        char *end;
        errno = 0;
        v[i] = strtod(p, &end);
        if (end == p || errno != 0 || !isfinite(v[i])) {
            return 0;
        }
        p = end;
    }
    return *p == '\0';
}

/* "tenth: ITERATIONS WALL S0 H0 .. S4 H4" into entry t of cv. */
static ins_status read_tenth(mc_ckpt_text *r, long iterations, mc_convergence *cv, int t)
{
    char *line = mc_ckpt_text_line(r);
    ++r->line;
    char *end = NULL;
    long it = -1;
    if (line != NULL && strncmp(line, "tenth: ", 7) == 0) {
        errno = 0;
        it = strtol(line + 7, &end, 10);
    }
    double v[1 + 2 * MC_N_CHAN];
    if (end == NULL || errno != 0 || it < 1 || it > iterations ||
        !parse_doubles(end, v, 1 + 2 * MC_N_CHAN) || v[0] < 0.0) {
        return mc_ckpt_text_bad(
            r, "expected 'tenth: ITERATIONS WALL_S' and 1 sigma, half-width per "
               "channel (iterations 1 .. the budget's, finite values, wall_s >= 0)");
    }
    cv->iterations[t] = it;
    cv->wall_s[t] = v[0];
    for (int c = 0; c < MC_N_CHAN; ++c) {
        cv->sigma_m[t][c] = v[1 + 2 * c];
        cv->ci_half_m[t][c] = v[2 + 2 * c];
        if (!(v[1 + 2 * c] >= 0.0 && v[2 + 2 * c] >= 0.0)) {
            return mc_ckpt_text_bad(r, "negative 1 sigma or half-width (expected >= 0)");
        }
    }
    return INS_OK;
}

/* "row: I BLOCKS TENTHS" for row i and its tenths. */
static ins_status read_row(mc_ckpt_text *r, size_t i, long iterations, mc_budget_saved_row *row)
{
    char *line = mc_ckpt_text_line(r);
    ++r->line;
    size_t idx = 0;
    long blocks = -1;
    int tenths = -1, used = 0;
    if (line == NULL || sscanf(line, "row: %zu %ld %d%n", &idx, &blocks, &tenths, &used) != 3 ||
        line[used] != '\0' || idx != i || blocks < 0 || blocks > iterations / MC_BLOCK_ITERATIONS ||
        tenths < 0 || tenths > MC_BUDGET_TENTHS) {
        return mc_ckpt_text_bad(
            r, "expected 'row: %zu BLOCKS TENTHS' (blocks 0 .. %ld, tenths 0 .. %d)", i,
            iterations / MC_BLOCK_ITERATIONS, MC_BUDGET_TENTHS);
    }
    row->blocks = blocks;
    row->tenths = tenths;
    memset(&row->conv, 0, sizeof row->conv);
    ins_status st = INS_OK;
    for (int t = 0; t < tenths && st == INS_OK; ++t) {
        st = read_tenth(r, iterations, &row->conv, t);
    }
    return st;
}

/* Check and strip the last line "checksum: HEX" (FNV-1a 64 of the bytes before it). */
static ins_status check_checksum(const char *path, char *buf, size_t len, ins_err *err)
{
    size_t end = len > 0 && buf[len - 1] == '\n' ? len - 1 : len;
    size_t start = end;
    while (start > 0 && buf[start - 1] != '\n') {
        --start;
    }
    char *endp = NULL;
    const char *last = buf + start;
    uint64_t sum = 0;
    if (strncmp(last, "checksum: ", 10) == 0) {
        errno = 0;
        sum = strtoull(last + 10, &endp, 16);
    }
    if (endp == NULL || endp != buf + end || errno != 0 ||
        sum != mc_ckpt_fnv1a64(MC_FNV1A64_OFFSET, buf, start)) {
        ins_err_set(err,
                    "%s: checksum missing or wrong (expected the last line 'checksum: HEX' of "
                    "the bytes before it; the file is damaged or was edited)",
                    path);
        return INS_ERR_INPUT;
    }
    buf[start] = '\0';
    return INS_OK;
}

static ins_status parse_index(mc_ckpt_text *r, mc_budget_saved *s)
{
    char *magic = mc_ckpt_text_line(r);
    r->line = 1;
    if (magic == NULL || strcmp(magic, INDEX_MAGIC) != 0) {
        return mc_ckpt_text_bad(r, "expected '" INDEX_MAGIC "'");
    }
    long conf = 0, it = 0;
    ins_status st = read_long(r, "configurations", 1, MC_PREDICT_MAX_TERMS + 1, &conf);
    if (st == INS_OK) {
        st = read_long(r, "iterations", 1, MC_CKPT_MAX_ITERATIONS, &it);
    }
    s->configurations = (size_t)conf;
    s->iterations = it;
    s->n_rows = 0;
    while (st == INS_OK && *r->p != '\0' && s->n_rows < s->configurations) {
        st = read_row(r, s->n_rows, it, &s->rows[s->n_rows]);
        s->n_rows += st == INS_OK;
    }
    if (st == INS_OK && (s->n_rows == 0 || *r->p != '\0')) {
        ++r->line;
        st = mc_ckpt_text_bad(r, s->n_rows == 0
                                     ? "no 'row:' line (expected at least row 0)"
                                     : "more rows than configurations (expected the end)");
    }
    return st;
}

static ins_status slurp_index(const char *path, char **buf, size_t *len, ins_err *err)
{
    FILE *f = NULL;
    unsigned long long size = 0;
    ins_status st = ins_infile_open(path, "budget checkpoint", INDEX_MAX_BYTES, &f, &size, err);
    if (st == INS_ERR_IO) {
        char why[INS_ERR_MSG_BYTES];
        snprintf(why, sizeof why, "%s", err != NULL ? err->msg : "");
        ins_err_set(err, "%s (expected the output directory of a budget, holding %s)", why,
                    MC_BUDGET_CKPT_FILE);
        return INS_ERR_INPUT;
    }
    if (st != INS_OK) {
        return st;
    }
    char *b = malloc((size_t)size + 1);
    size_t got = b != NULL ? fread(b, 1, (size_t)size, f) : 0;
    const int failed = b == NULL || ferror(f) || got != (size_t)size;
    fclose(f);
    if (failed) {
        free(b);
        ins_err_set(err, "%s: read error or out of memory (%llu bytes)", path, size);
        return b == NULL ? INS_ERR_NOMEM : INS_ERR_IO;
    }
    b[got] = '\0';
    if (strlen(b) != got) {
        free(b);
        ins_err_set(err, "%s: NUL byte in the file (expected text)", path);
        return INS_ERR_INPUT;
    }
    *buf = b;
    *len = got;
    return INS_OK;
}

ins_status mc_budget_ckpt_read(const char *dir, mc_budget_saved *saved, ins_err *err)
{
    char path[INS_OUTFILE_PATH_BYTES];
    if ((size_t)snprintf(path, sizeof path, "%s/%s", dir, MC_BUDGET_CKPT_FILE) >= sizeof path) {
        ins_err_set(err, "%.64s...: path too long", dir);
        return INS_ERR_INPUT;
    }
    char *buf = NULL;
    size_t len = 0;
    ins_status st = slurp_index(path, &buf, &len, err);
    if (st != INS_OK) {
        return st;
    }
    st = check_checksum(path, buf, len, err);
    mc_budget_saved *w = calloc(1, sizeof *w);
    if (st == INS_OK && w == NULL) {
        ins_err_set(err, "%s: out of memory", path);
        st = INS_ERR_NOMEM;
    }
    if (st == INS_OK) {
        mc_ckpt_text r = {path, buf, 0, err};
        st = parse_index(&r, w);
    }
    mc_acc *acc = NULL;
    if (st == INS_OK) { /* the identity (scene, --set, seed) is row 0's */
        char name[32];
        mc_budget_ckpt_row_name(0, name, sizeof name);
        st = mc_ckpt_read_named(dir, name, &w->info, &acc, err);
        mc_acc_free(acc);
        char config[sizeof w->info.config], row0[INS_OUTFILE_PATH_BYTES];
        row_config(0, w->configurations, config, sizeof config);
        snprintf(row0, sizeof row0, "%s/%s", dir, name);
        if (st == INS_OK) {
            st = mc_ckpt_config_match(row0, &w->info, config, err);
        }
    }
    if (st == INS_OK) {
        *saved = *w;
    }
    free(w);
    free(buf);
    return st;
}
