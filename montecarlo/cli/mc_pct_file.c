/* mc_pct_file.c - percentile samples beside a checkpoint (see mc_pct_file.h). */
#include "mc_pct_file.h"

#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ins_outfile.h"

#define PCT_MAGIC "strapsim percentiles 1"

/* The file's text without its checksum line, in a memory stream; NULL when out of memory. */
static char *format_pct(const mc_ckpt_info *info, long blocks, const mc_run_stats *st,
                        size_t grid_m, size_t grid_first, size_t *len)
{
    char *buf = NULL;
    FILE *m = open_memstream(&buf, len);
    if (m == NULL) {
        return NULL;
    }
    const size_t n_rep = mc_run_n_report(st), per_row = n_rep * MC_PCT_N_CHAN;
    const size_t rows = (size_t)blocks * MC_BLOCK_ITERATIONS;
    int bad = fprintf(m,
                      PCT_MAGIC "\nscene_fnv1a64: %016" PRIx64 "\ntrajectory_fnv1a64: %016" PRIx64
                                "\nseed: %" PRIu64 "\nblocks: %ld\nsteps: %zu",
                      info->scene_hash, info->traj_hash, info->seed, blocks, n_rep) < 0;
    for (size_t r = 0; r < n_rep && !bad; ++r) {
        bad = fprintf(m, " %zu", st->report_steps[r]) < 0;
    }
    bad = bad || fprintf(m, "\ndata: %zu %zu\n", rows, per_row) < 0;
    for (size_t i = 0; i < rows * per_row && !bad; ++i) {
        bad = fprintf(m, "%a%c", st->pct_buf[i], (i + 1) % per_row ? ' ' : '\n') < 0;
    }
    /* the grid of the stop's rows (each percentile's worst over the stop), when kept: an
       older reader stops before them (the checksum covers them all the same); a stop that
       begins after the first sample (ekf_gnss) names its first sample, in a section that an
       older reader does not look for (its grid was the whole drive's) */
    const size_t per_grid = grid_m * MC_PCT_N_CHAN;
    if (st->grid_buf != NULL && !bad) {
        bad = (grid_first > 0
                   ? fprintf(m, "grid_from: %zu %zu %zu %zu\n", grid_first, grid_m, rows, per_grid)
                   : fprintf(m, "grid: %zu %zu %zu\n", grid_m, rows, per_grid)) < 0;
    }
    for (size_t i = 0; st->grid_buf != NULL && i < rows * per_grid && !bad; ++i) {
        bad = fprintf(m, "%a%c", st->grid_buf[i], (i + 1) % per_grid ? ' ' : '\n') < 0;
    }
    if (fclose(m) != 0 || bad) {
        free(buf);
        return NULL;
    }
    return buf;
}

static ins_status pct_write(const char *dir, const mc_ckpt_info *info, long blocks,
                            const mc_run_stats *st, size_t grid_m, size_t grid_first, ins_err *err)
{
    size_t len = 0;
    char *text = format_pct(info, blocks, st, grid_m, grid_first, &len);
    if (text == NULL) {
        ins_err_set(err, "%s/%s: out of memory formatting the percentile samples", dir,
                    MC_PCT_FILE);
        return INS_ERR_NOMEM;
    }
    const ins_status s = mc_ckpt_write_text(dir, MC_PCT_FILE, text, len, err);
    free(text);
    return s;
}

ins_status mc_pct_checkpoint(void *ctx, const mc_acc *total, long blocks, ins_err *err)
{
    mc_pct_sink *ps = ctx;
    const mc_run_stats *st = ps->stats;
    ins_err e;
    ins_status s = INS_OK;
    if (st != NULL && st->percentiles && st->pct_buf != NULL) {
        s = ins_outfile_mkdir_p(ps->ckpt->dir, &e);
        if (s == INS_OK) {
            s = pct_write(ps->ckpt->dir, &ps->ckpt->info, blocks, st, ps->grid_m, ps->grid_first,
                          &e);
        }
    }
    ins_status r = mc_ckpt_callback(ps->ckpt, total, blocks, err);
    if (s != INS_OK && ps->ckpt->status == INS_OK) {
        ps->ckpt->status = s; /* recorded as a failed checkpoint: the run goes on */
        ps->ckpt->err = e;
    }
    return r;
}

/* ---- reader ---- */

/* The whole file (at most MC_CKPT_MAX_BYTES) NUL-terminated, or NULL with a message. */
static char *slurp(const char *path, size_t *len, ins_err *err)
{
    FILE *f = fopen(path, "rb");
    long size = -1;
    if (f != NULL && fseek(f, 0, SEEK_END) == 0) {
        size = ftell(f);
        rewind(f);
    }
    char *buf = size >= 0 && size <= MC_CKPT_MAX_BYTES ? malloc((size_t)size + 1) : NULL;
    *len = buf != NULL ? fread(buf, 1, (size_t)size, f) : 0;
    const int bad = buf == NULL || ferror(f) || *len != (size_t)size;
    if (f != NULL) {
        fclose(f);
    }
    if (bad) {
        ins_err_set(err, "%s: cannot be read, or larger than %ld bytes (%s)", path,
                    MC_CKPT_MAX_BYTES, f == NULL ? strerror(errno) : "size");
        free(buf);
        return NULL;
    }
    buf[*len] = '\0';
    return buf;
}

/* Check the header of text against info and the steps; *data after the "data:" line. */
static ins_status check_header(const char *path, char *text, const mc_ckpt_info *info,
                               const size_t *steps, size_t n_rep, char **data, ins_err *err)
{
    uint64_t sh = 0, th = 0, seed = 0;
    long blocks = 0;
    size_t n = 0, rows = 0, per_row = 0;
    int used = 0;
    if (sscanf(text,
               PCT_MAGIC "\nscene_fnv1a64: %" SCNx64 "\ntrajectory_fnv1a64: %" SCNx64
                         "\nseed: %" SCNu64 "\nblocks: %ld\nsteps: %zu%n",
               &sh, &th, &seed, &blocks, &n, &used) != 5) {
        ins_err_set(err, "%s:1: not a percentile file of strapsim (expected '%s' and its header)",
                    path, PCT_MAGIC);
        return INS_ERR_INPUT;
    }
    if (sh != info->scene_hash || th != info->traj_hash || seed != info->seed ||
        blocks < info->blocks || blocks > MC_CKPT_MAX_ITERATIONS / MC_BLOCK_ITERATIONS) {
        ins_err_set(err,
                    "%s: belongs to another run or holds %ld blocks (expected the checkpoint's "
                    "scene, trajectory and seed and at least its %ld blocks, at most %ld)",
                    path, blocks, info->blocks, MC_CKPT_MAX_ITERATIONS / MC_BLOCK_ITERATIONS);
        return INS_ERR_INPUT;
    }
    char *p = text + used;
    int same = n == n_rep;
    for (size_t r = 0; r < n && same; ++r) {
        char *end;
        same = strtoull(p, &end, 10) == steps[r] && end != p;
        p = end;
    }
    if (!same) {
        ins_err_set(err, "%s:6: other report times (expected the --report-times of the run)", path);
        return INS_ERR_INPUT;
    }
    if (sscanf(p, "\ndata: %zu %zu\n%n", &rows, &per_row, &used) != 2 ||
        rows != (size_t)blocks * MC_BLOCK_ITERATIONS || per_row != n_rep * MC_PCT_N_CHAN) {
        ins_err_set(err, "%s:7: data shape (expected %ld rows of %zu values)", path,
                    blocks * MC_BLOCK_ITERATIONS, n_rep * MC_PCT_N_CHAN);
        return INS_ERR_INPUT;
    }
    *data = p + used;
    return INS_OK;
}

/* The checksum line at the end of text (len bytes): 1 when it matches the bytes before it. */
static int checksum_ok(char *text, size_t len)
{
    if (len < 2 || text[len - 1] != '\n') {
        return 0;
    }
    size_t i = len - 1;
    while (i > 0 && text[i - 1] != '\n') {
        --i;
    }
    uint64_t want = 0;
    if (sscanf(text + i, "checksum: %" SCNx64, &want) != 1) {
        return 0;
    }
    const int ok = mc_ckpt_fnv1a64(MC_FNV1A64_OFFSET, text, i) == want;
    text[i] = '\0'; /* the values end here */
    return ok;
}

/* The grid section after the values at p: its rows into grid (1), or 0 when the file has
 * none or another grid (an older strapsim's file, another trajectory length, another first
 * sample). */
static int read_grid(const char *p, const mc_ckpt_info *info, size_t grid_m, size_t grid_first,
                     double *grid)
{
    size_t m = 0, rows = 0, per = 0, first = 0;
    int used = 0;
    const int got =
        grid_first > 0
            ? sscanf(p, " grid_from: %zu %zu %zu %zu\n%n", &first, &m, &rows, &per, &used) - 1
            : sscanf(p, " grid: %zu %zu %zu\n%n", &m, &rows, &per, &used);
    if (grid == NULL || got != 3 || first != grid_first || m != grid_m ||
        per != grid_m * MC_PCT_N_CHAN || rows < (size_t)info->blocks * MC_BLOCK_ITERATIONS) {
        return 0;
    }
    p += used;
    const size_t n = (size_t)info->blocks * MC_BLOCK_ITERATIONS * per;
    for (size_t i = 0; i < n; ++i) {
        char *end;
        const double v = strtod(p, &end);
        if (end == p || !isfinite(v) || v < 0.0) {
            return 0;
        }
        grid[i] = v;
        p = end;
    }
    return 1;
}

ins_status mc_pct_read(const char *dir, const mc_ckpt_info *info, const size_t *steps, size_t n_rep,
                       double *pct, size_t grid_m, size_t grid_first, double *grid, int *grid_ok,
                       ins_err *err)
{
    *grid_ok = 0;
    char path[4200];
    snprintf(path, sizeof path, "%s/%s", dir, MC_PCT_FILE);
    size_t len = 0;
    char *text = slurp(path, &len, err);
    if (text == NULL) {
        return INS_ERR_INPUT;
    }
    char *p = NULL;
    ins_status s = INS_OK;
    if (!checksum_ok(text, len)) {
        ins_err_set(err, "%s: checksum does not match (expected an intact file)", path);
        s = INS_ERR_INPUT;
    }
    if (s == INS_OK) {
        s = check_header(path, text, info, steps, n_rep, &p, err);
    }
    const size_t n = (size_t)info->blocks * MC_BLOCK_ITERATIONS * n_rep * MC_PCT_N_CHAN;
    for (size_t i = 0; i < n && s == INS_OK; ++i) {
        char *end;
        const double v = strtod(p, &end);
        if (end == p || !isfinite(v) || v < 0.0) {
            ins_err_set(err, "%s: value %zu is not a finite |error| (expected %zu values >= 0)",
                        path, i + 1, n);
            s = INS_ERR_INPUT;
        }
        pct[i] = v;
        p = end;
    }
    /* after all the file's report-time rows (it may hold more blocks than the checkpoint) */
    const char *g = s == INS_OK ? strstr(p, grid_first > 0 ? "\ngrid_from: " : "\ngrid: ") : NULL;
    *grid_ok = g != NULL && read_grid(g, info, grid_m, grid_first, grid);
    free(text);
    return s;
}
