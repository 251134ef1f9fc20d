/* mc_checkpoint.c - checkpoints of a Monte-Carlo run (see mc_checkpoint.h). */
#define _XOPEN_SOURCE 700 /* realpath */
#include "mc_checkpoint.h"

#include <errno.h>
#include <inttypes.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "ins_infile.h"
#include "ins_outfile.h"
#include "mc_ekf.h"
#include "mc_mode.h"
#include "mc_run.h"

#ifndef STRAPSIM_VERSION
#define STRAPSIM_VERSION "unknown"
#endif

/* The format's version: 2 added the configuration, the model's hash and the count on every
 * sample line; a checkpoint of an older format is refused by name (CKPT_MAGIC_OLD). */
#define CKPT_MAGIC "strapsim checkpoint 2"
#define CKPT_MAGIC_OLD "strapsim checkpoint "
#define FNV1A64_PRIME 0x100000001b3ULL
/* Largest scene file hashed (bytes), as the scene reader's limit. */
#define CKPT_SCENE_MAX_BYTES (1024L * 1024L)
/* Characters of a bad value quoted in a message. */
#define CKPT_QUOTE_CHARS 40

uint64_t mc_ckpt_fnv1a64(uint64_t h, const void *p, size_t n)
{
    const unsigned char *b = p;
    for (size_t i = 0; i < n; ++i) {
        h ^= b[i];
        h *= FNV1A64_PRIME;
    }
    return h;
}

uint64_t mc_ckpt_traj_hash(const traj *tr)
{
    const uint64_t n = tr->n;
    uint64_t h = mc_ckpt_fnv1a64(MC_FNV1A64_OFFSET, &n, sizeof n);
    h = mc_ckpt_fnv1a64(h, tr->t_s, tr->n * sizeof(double));
    const double *vec[] = {tr->p_n_m,      tr->v_n_mps,  tr->att_rad,
                           tr->gyro_radps, tr->acc_mps2, tr->grav_mps2};
    for (size_t i = 0; i < sizeof vec / sizeof vec[0]; ++i) {
        h = mc_ckpt_fnv1a64(h, vec[i], 3 * tr->n * sizeof(double));
    }
    return mc_ckpt_fnv1a64(h, &tr->gravity_mps2, sizeof tr->gravity_mps2);
}

/* Continue h over one value of any type. */
#define HASH_VAL(h, x) mc_ckpt_fnv1a64((h), &(x), sizeof(x))

/* An int-like field as a 64-bit value, so the width of an enum does not matter. */
static uint64_t hash_int(uint64_t h, long long v)
{
    const int64_t x = v;
    return HASH_VAL(h, x);
}

/* The odometry model, field by field (it has padding after ticks_per_rev). */
static uint64_t hash_odo(uint64_t h, const ins_odo_model *o)
{
    const double d[] = {o->cg_to_front_m,    o->cg_to_rear_m,
                        o->steering_ratio,   o->wheel_radius_m,
                        o->mass_kg,          o->cg_height_m,
                        o->radius_sigma,     o->speed_noise_mps,
                        o->slip_stiffness,   o->mu,
                        o->brake_front,      o->abs_threshold,
                        o->abs_cycle_hz,     o->abs_amplitude,
                        o->steer_offset_rad, o->steer_resolution_rad,
                        o->steer_ratio_sigma};
    h = mc_ckpt_fnv1a64(h, d, sizeof d);
    h = hash_int(h, o->ticks_per_rev);
    h = hash_int(h, o->speed);
    return hash_int(h, o->heading);
}

/*
 * The receiver of mode ekf_gnss, field by field, what navigates the stop and the outage time
 * (for this mode the loader keeps the drive before outage_s, so the trajectory's hash does
 * not hold it).
 */
static uint64_t hash_gnss(uint64_t h, const mc_gnss *g, double outage_s)
{
    _Static_assert(sizeof(ins_gnss_model) ==
                       (15 + 2 * INS_GNSS_MAX_GAPS) * sizeof(double) + sizeof(size_t),
                   "every field of ins_gnss_model is in the model hash");
    const ins_gnss_model *m = &g->model;
    h = HASH_VAL(h, m->rate_hz);
    h = mc_ckpt_fnv1a64(h, m->pos_white_m, sizeof m->pos_white_m);
    h = mc_ckpt_fnv1a64(h, m->pos_gm_m, sizeof m->pos_gm_m);
    h = HASH_VAL(h, m->gm_tau_s);
    h = mc_ckpt_fnv1a64(h, m->vel_white_mps, sizeof m->vel_white_mps);
    h = HASH_VAL(h, m->latency_s);
    h = mc_ckpt_fnv1a64(h, m->lever_b_m, sizeof m->lever_b_m);
    h = hash_int(h, (long long)m->n_gaps);
    h = mc_ckpt_fnv1a64(h, m->gap_s, m->n_gaps * sizeof m->gap_s[0]);
    h = hash_int(h, g->stop);
    return HASH_VAL(h, outage_s);
}

uint64_t mc_ckpt_model_hash(const mc_scene *scene)
{
    const ins_imu_model *imu = &scene->imu;
    uint64_t h = mc_ckpt_fnv1a64(MC_FNV1A64_OFFSET, imu->value, sizeof imu->value);
    h = hash_int(h, imu->redundancy);
    h = HASH_VAL(h, imu->delta_temp_k);
    const ins_init_model *in = &scene->initial;
    h = hash_int(hash_int(h, in->on), in->from_file);
    h = hash_int(hash_int(h, in->vel_heading_frame), in->pos_heading_frame);
    h = mc_ckpt_fnv1a64(h, in->cov, sizeof in->cov);
    if (in->bias_on) { /* hashed only when given: the hash of every other scene stays */
        h = mc_ckpt_fnv1a64(h, in->cross, sizeof in->cross);
        h = mc_ckpt_fnv1a64(h, in->bias_cov, sizeof in->bias_cov);
    }
    const mc_vibration *v = &scene->vibration;
    h = mc_ckpt_fnv1a64(h, v->band_hz, sizeof v->band_hz);
    h = mc_ckpt_fnv1a64(h, v->psd, sizeof v->psd);
    h = hash_int(h, v->n_sines);
    h = mc_ckpt_fnv1a64(h, v->sine_hz, sizeof v->sine_hz);
    h = mc_ckpt_fnv1a64(h, v->sine_amp, sizeof v->sine_amp);
    h = hash_int(hash_int(h, v->n_amp[0]), v->n_amp[1]);
    h = hash_odo(h, &scene->odo);
    _Static_assert(sizeof(mc_ekf_keys) == 11 * sizeof(double),
                   "every key of mc_ekf_keys is in the model hash");
    const mc_ekf_keys *k = &scene->ekf;
    const double ekf[] = {k->update_rate_hz,
                          k->speed_sigma_mps,
                          k->nhc_sigma_mps,
                          k->gyro_bias_sigma_radps,
                          k->accel_bias_sigma_mps2,
                          k->scale_sigma,
                          k->scale_rw_rts,
                          k->p0_pos_m,
                          k->p0_vel_mps,
                          k->p0_att_rad};
    h = mc_ckpt_fnv1a64(h, ekf, sizeof ekf);
    /* hashed only when given: the hash of every scene without it stays */
    if (k->propagate_hz > 0.0) {
        h = HASH_VAL(h, k->propagate_hz);
    }
    h = HASH_VAL(HASH_VAL(h, scene->record_s), scene->pre_period_s);
    h = hash_int(hash_int(h, scene->pink), scene->mechanism);
    h = hash_int(hash_int(h, scene->euler_handover), scene->gravity_on);
    h = hash_int(h, scene->nav_mode);
    /* hashed only when given, last: the hash of every scene without gnss: stays */
    return scene->gnss.on ? hash_gnss(h, &scene->gnss, scene->outage_s) : h;
}

/* Read a whole regular file of at most max bytes into *buf (NUL-terminated). */
static ins_status slurp(const char *path, long max, char **buf, size_t *len, ins_err *err)
{
    FILE *f = NULL;
    ins_status opened = ins_infile_open(path, "file", 0, &f, NULL, err);
    if (opened != INS_OK) {
        return opened;
    }
    struct stat sb;
    ins_status st = INS_OK;
    if (fstat(fileno(f), &sb) != 0 || !S_ISREG(sb.st_mode)) {
        ins_err_set(err, "%s: not a regular file (expected a file)", path);
        st = INS_ERR_IO;
    } else if (sb.st_size > max) {
        ins_err_set(err, "%s: %lld bytes, too large (expected at most %ld)", path,
                    (long long)sb.st_size, max);
        st = INS_ERR_INPUT;
    }
    char *b = st == INS_OK ? malloc((size_t)sb.st_size + 1) : NULL;
    if (st == INS_OK && b == NULL) {
        ins_err_set(err, "%s: out of memory for %lld bytes", path, (long long)sb.st_size);
        st = INS_ERR_NOMEM;
    }
    size_t got = 0;
    if (st == INS_OK) {
        got = fread(b, 1, (size_t)sb.st_size, f);
        if (ferror(f) || got != (size_t)sb.st_size) {
            ins_err_set(err, "%s: read error (expected %lld bytes, got %zu)", path,
                        (long long)sb.st_size, got);
            st = INS_ERR_IO;
        }
    }
    fclose(f);
    if (st != INS_OK) {
        free(b);
        return st;
    }
    b[got] = '\0';
    *buf = b;
    *len = got;
    return INS_OK;
}

/* Refuse at start what the reader could not read back (mc_ckpt_info_init). */
static ins_status check_writable(const char *scene_path, const traj *tr, ins_err *err)
{
    if (strpbrk(scene_path, "\n\r") != NULL) {
        ins_err_set(err,
                    "%s: the scene's path holds a line break (expected a path without one: the "
                    "checkpoint keeps it on one line)",
                    scene_path);
        return INS_ERR_INPUT;
    }
    const long per_sample = MC_CKPT_COUNT_BYTES + 2L * MC_N_CHAN * MC_CKPT_VALUE_BYTES;
    const double bytes = (double)MC_CKPT_HEADER_BYTES + (double)tr->n * (double)per_sample;
    if (bytes > (double)MC_CKPT_MAX_BYTES) {
        const long most = (MC_CKPT_MAX_BYTES - MC_CKPT_HEADER_BYTES) / per_sample;
        ins_err_set(err,
                    "%s: %zu samples: the run's checkpoint could take %.3g GB, more than the %.3g "
                    "GB it can read back (expected at most %ld samples)",
                    scene_path, tr->n, bytes / 1e9, (double)MC_CKPT_MAX_BYTES / 1e9, most);
        return INS_ERR_INPUT;
    }
    return INS_OK;
}

ins_status mc_ckpt_info_init(mc_ckpt_info *info, const mc_scene *scene, const traj *tr,
                             uint64_t seed, long iterations, ins_err *err)
{
    mc_ckpt_info w;
    memset(&w, 0, sizeof w);
    char *abs = realpath(scene->path, NULL);
    if (abs == NULL || strlen(abs) >= sizeof w.scene_path) {
        ins_err_set(err, "%s: cannot resolve the scene's path: %s", scene->path,
                    abs == NULL ? strerror(errno) : "too long");
        free(abs);
        return INS_ERR_IO;
    }
    strcpy(w.scene_path, abs);
    free(abs);
    char *bytes = NULL;
    size_t len = 0;
    ins_status st = check_writable(w.scene_path, tr, err);
    if (st != INS_OK) {
        return st;
    }
    st = slurp(w.scene_path, CKPT_SCENE_MAX_BYTES, &bytes, &len, err);
    if (st != INS_OK) {
        return st;
    }
    w.scene_hash = mc_ckpt_fnv1a64(MC_FNV1A64_OFFSET, bytes, len);
    free(bytes);
    snprintf(w.sets, sizeof w.sets, "%s", scene->sets);
    snprintf(w.version, sizeof w.version, "%s", STRAPSIM_VERSION);
    snprintf(w.config, sizeof w.config, "%s", MC_CKPT_RUN_CONFIG);
    w.model_hash = mc_ckpt_model_hash(scene);
    w.traj_hash = mc_ckpt_traj_hash(tr);
    w.seed = seed;
    w.iterations = iterations;
    *info = w;
    return INS_OK;
}

ins_status mc_ckpt_info_match(const char *path, const mc_ckpt_info *saved, const mc_ckpt_info *now,
                              ins_err *err)
{
    if (strcmp(saved->version, now->version) != 0) {
        ins_err_set(err, "%s: written by strapsim %s (expected this version, %s)", path,
                    saved->version, now->version);
    } else if (saved->scene_hash != now->scene_hash) {
        ins_err_set(err,
                    "%s: the scene %s has changed since the checkpoint (expected the same "
                    "file)",
                    path, saved->scene_path);
    } else if (strcmp(saved->sets, now->sets) != 0) {
        ins_err_set(err, "%s: the --set overrides differ from the checkpoint's (expected the same)",
                    path);
    } else if (saved->model_hash != now->model_hash) {
        ins_err_set(err,
                    "%s: the model of scene %s has changed since the checkpoint: a file it "
                    "includes (imu:, initial:, covariance_file:, kalibr:) or a --set value "
                    "(expected the same files)",
                    path, saved->scene_path);
    } else if (saved->traj_hash != now->traj_hash) {
        ins_err_set(err,
                    "%s: the trajectory of scene %s has changed since the checkpoint "
                    "(expected the same values)",
                    path, saved->scene_path);
    } else if (saved->seed != now->seed) {
        ins_err_set(err,
                    "%s: seed %" PRIu64 " differs from the checkpoint's %" PRIu64
                    " (expected the same seed)",
                    path, now->seed, saved->seed);
    } else {
        return INS_OK;
    }
    return INS_ERR_INPUT;
}

ins_status mc_ckpt_config_match(const char *path, const mc_ckpt_info *saved, const char *config,
                                ins_err *err)
{
    if (strcmp(saved->config, config) == 0) {
        return INS_OK;
    }
    ins_err_set(err,
                "%s: configuration: '%s' is not this file's '%s' (expected the checkpoint "
                "written for it: the file was copied or renamed)",
                path, saved->config, config);
    return INS_ERR_INPUT;
}

ins_status mc_ckpt_sets_match(const char *path, const mc_ckpt_info *saved, const char *const *kv,
                              size_t n, ins_err *err)
{
    char given[MC_SCENE_SETS_BYTES] = "";
    size_t at = 0;
    for (size_t i = 0; i < n && at < sizeof given; ++i) {
        at += (size_t)snprintf(given + at, sizeof given - at, "%s\n", kv[i]);
    }
    if (n == 0 || (at < sizeof given && strcmp(given, saved->sets) == 0)) {
        return INS_OK;
    }
    for (char *p = given; (p = strchr(p, '\n')) != NULL;) {
        *p = p[1] != '\0' ? ' ' : '\0'; /* one line in the message */
    }
    char had[MC_SCENE_SETS_BYTES];
    snprintf(had, sizeof had, "%s", saved->sets[0] != '\0' ? saved->sets : "(none)");
    for (char *p = had; (p = strchr(p, '\n')) != NULL;) {
        *p = p[1] != '\0' ? ' ' : '\0';
    }
    ins_err_set(err,
                "%s: --set %.200s differs from the checkpoint's overrides %.200s (expected the "
                "same, or none: a resume takes them from the checkpoint)",
                path, given, had);
    return INS_ERR_INPUT;
}

/* ---- writer ---- */

/* The checkpoint text without its checksum line, in a memory stream. */
static char *format_ckpt(const mc_ckpt_info *info, const mc_acc *acc, size_t *len)
{
    char *buf = NULL;
    FILE *m = open_memstream(&buf, len);
    if (m == NULL) {
        return NULL;
    }
    size_t n_steps, n_chan;
    mc_acc_shape(acc, &n_steps, &n_chan);
    const double *mean, *m2;
    mc_acc_moments(acc, &mean, &m2);
    int bad = fprintf(m,
                      CKPT_MAGIC "\nversion: %s\nconfiguration: %s\nscene_file: %s\nscene_fnv1a64: "
                                 "%016" PRIx64 "\n",
                      info->version, info->config[0] != '\0' ? info->config : MC_CKPT_RUN_CONFIG,
                      info->scene_path, info->scene_hash) < 0;
    const char *set = info->sets;
    for (const char *nl; !bad && (nl = strchr(set, '\n')) != NULL; set = nl + 1) {
        bad = fprintf(m, "scene_set: %.*s\n", (int)(nl - set), set) < 0;
    }
    bad = bad || fprintf(m,
                         "model_fnv1a64: %016" PRIx64 "\ntrajectory_fnv1a64: %016" PRIx64
                         "\nseed: %" PRIu64 "\niterations: %ld\nblock_iterations: %d\nblocks: %ld\n"
                         "count: %ld\ndata: %zu %zu\n",
                         info->model_hash, info->traj_hash, info->seed, info->iterations,
                         MC_BLOCK_ITERATIONS, info->blocks, mc_acc_count(acc), n_steps, n_chan) < 0;
    for (size_t k = 0; k < n_steps && !bad; ++k) {
        bad = fprintf(m, "%ld ", mc_acc_count(acc)) < 0; /* the sums carry their own count */
        for (size_t c = 0; c < n_chan && !bad; ++c) {
            const size_t i = k * n_chan + c;
            bad = fprintf(m, "%a %a%c", mean[i], m2[i], c + 1 < n_chan ? ' ' : '\n') < 0;
        }
    }
    if (fclose(m) != 0 || bad) {
        free(buf);
        return NULL;
    }
    return buf;
}

ins_status mc_ckpt_write_named(const char *dir, const char *name, const mc_ckpt_info *info,
                               const mc_acc *acc, ins_err *err)
{
    if (mc_acc_count(acc) != info->blocks * MC_BLOCK_ITERATIONS) {
        ins_err_set(err, "%s/%s: %ld iterations are not %ld whole blocks", dir, name,
                    mc_acc_count(acc), info->blocks);
        return INS_ERR_INPUT;
    }
    size_t len = 0;
    char *text = format_ckpt(info, acc, &len);
    if (text == NULL) {
        ins_err_set(err, "%s/%s: out of memory formatting the checkpoint", dir, name);
        return INS_ERR_NOMEM;
    }
    ins_status st = mc_ckpt_write_text(dir, name, text, len, err);
    free(text);
    return st;
}

ins_status mc_ckpt_write_text(const char *dir, const char *name, const char *text, size_t len,
                              ins_err *err)
{
    ins_outfile o;
    ins_status st = ins_outfile_open(&o, dir, name, err);
    if (st == INS_OK) {
        ins_outfile_printf(&o, "%s", text);
        ins_outfile_printf(&o, "checksum: %016" PRIx64 "\n",
                           mc_ckpt_fnv1a64(MC_FNV1A64_OFFSET, text, len));
        st = ins_outfile_close(&o, err);
        if (st == INS_OK) {
            st = ins_outfile_commit(&o, err);
        }
        ins_outfile_discard(&o);
    }
    return st;
}

ins_status mc_ckpt_write(const char *dir, const mc_ckpt_info *info, const mc_acc *acc, ins_err *err)
{
    return mc_ckpt_write_named(dir, MC_CKPT_FILE, info, acc, err);
}

ins_status mc_ckpt_callback(void *ctx, const mc_acc *total, long blocks, ins_err *err)
{
    (void)err; /* failures go to the sink: they must not stop the run */
    mc_ckpt_sink *sink = ctx;
    sink->status = ins_outfile_mkdir_p(sink->dir, &sink->err);
    if (sink->status == INS_OK) {
        sink->info.blocks = blocks;
        sink->status = mc_ckpt_write(sink->dir, &sink->info, total, &sink->err);
    }
    return INS_OK;
}

/* ---- reader ---- */

ins_status mc_ckpt_text_bad(const mc_ckpt_text *t, const char *fmt, ...)
{
    char what[INS_ERR_MSG_BYTES];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    ins_err_set(t->err, "%s:%lu: %s", t->path, t->line, what);
    return INS_ERR_INPUT;
}

char *mc_ckpt_text_line(mc_ckpt_text *t)
{
    if (*t->p == '\0') {
        return NULL;
    }
    char *s = t->p;
    char *nl = strchr(s, '\n');
    if (nl != NULL) {
        *nl = '\0';
        t->p = nl + 1;
    } else {
        t->p = s + strlen(s);
    }
    return s;
}

/* The value of the next line, which must be "key: value". */
static ins_status header_value(mc_ckpt_text *r, const char *key, char **value)
{
    r->line++;
    char *s = mc_ckpt_text_line(r);
    const size_t klen = strlen(key);
    if (s == NULL || strncmp(s, key, klen) != 0 || s[klen] != ':' || s[klen + 1] != ' ') {
        return mc_ckpt_text_bad(r, "'%.*s' (expected '%s: ...')", CKPT_QUOTE_CHARS, s ? s : "",
                                key);
    }
    *value = s + klen + 2;
    return INS_OK;
}

/* A whole decimal number of the line's value, within lo..hi. */
static ins_status header_long(mc_ckpt_text *r, const char *key, long lo, long hi, long *out)
{
    char *v = NULL, *end;
    ins_status st = header_value(r, key, &v);
    if (st != INS_OK) {
        return st;
    }
    errno = 0;
    long x = strtol(v, &end, 10);
    if (errno != 0 || end == v || *end != '\0' || x < lo || x > hi) {
        return mc_ckpt_text_bad(r, "%s: '%.*s' (expected a whole number from %ld to %ld)", key,
                                CKPT_QUOTE_CHARS, v, lo, hi);
    }
    *out = x;
    return INS_OK;
}

/* A number of the line's value in the given base (10 or 16 with exactly 16 digits). */
static ins_status header_u64(mc_ckpt_text *r, const char *key, int base, uint64_t *out)
{
    char *v = NULL, *end;
    ins_status st = header_value(r, key, &v);
    if (st != INS_OK) {
        return st;
    }
    errno = 0;
    unsigned long long x = strtoull(v, &end, base);
    if (errno != 0 || end == v || *end != '\0' || v[0] == '-' || v[0] == '+' ||
        (base == 16 && strlen(v) != 16)) {
        return mc_ckpt_text_bad(r, "%s: '%.*s' (expected %s)", key, CKPT_QUOTE_CHARS, v,
                                base == 16 ? "16 hexadecimal digits"
                                           : "a non-negative whole number");
    }
    *out = x;
    return INS_OK;
}

/* A text value of at most size-1 bytes. */
static ins_status header_text(mc_ckpt_text *r, const char *key, char *out, size_t size)
{
    char *v = NULL;
    ins_status st = header_value(r, key, &v);
    if (st == INS_OK && (v[0] == '\0' || strlen(v) >= size)) {
        st = mc_ckpt_text_bad(r, "%s: %zu bytes (expected 1 to %zu)", key, strlen(v), size - 1);
    }
    if (st == INS_OK) {
        strcpy(out, v);
    }
    return st;
}

/* Zero or more "scene_set: KEY=VALUE" lines into sets, one "KEY=VALUE\n" each. */
static ins_status header_sets(mc_ckpt_text *r, char *sets, size_t size)
{
    static const char key[] = "scene_set: ";
    size_t at = 0;
    sets[0] = '\0';
    while (strncmp(r->p, key, sizeof key - 1) == 0) {
        r->line++;
        const char *v = mc_ckpt_text_line(r) + sizeof key - 1;
        if (v[0] == '\0' || strchr(v, '=') == NULL || at + strlen(v) + 2 > size) {
            return mc_ckpt_text_bad(
                r, "scene_set: '%.*s' (expected KEY=VALUE, at most %zu bytes in all)",
                CKPT_QUOTE_CHARS, v, size - 1);
        }
        at += (size_t)snprintf(sets + at, size - at, "%s\n", v);
    }
    return INS_OK;
}

/* Check and cut off the last line "checksum: <16 hex>"; the rest is hashed. */
static ins_status check_checksum(const char *path, char *buf, size_t len, ins_err *err)
{
    static const char key[] = "checksum: ";
    const size_t line_len = sizeof key - 1 + 16 + 1;
    if (len < line_len || buf[len - 1] != '\n' ||
        (len > line_len && buf[len - line_len - 1] != '\n') ||
        strncmp(buf + len - line_len, key, sizeof key - 1) != 0) {
        ins_err_set(err,
                    "%s: no checksum line at the end (expected a complete checkpoint; "
                    "the file is truncated or not a checkpoint)",
                    path);
        return INS_ERR_INPUT;
    }
    char *hex = buf + len - line_len + sizeof key - 1;
    char *end;
    errno = 0;
    const unsigned long long want = strtoull(hex, &end, 16);
    const uint64_t got = mc_ckpt_fnv1a64(MC_FNV1A64_OFFSET, buf, len - line_len);
    if (errno != 0 || end != hex + 16 || want != got) {
        ins_err_set(err,
                    "%s: checksum %.16s does not match the contents (%016" PRIx64
                    ") (expected an unchanged checkpoint)",
                    path, hex, got);
        return INS_ERR_INPUT;
    }
    buf[len - line_len] = '\0';
    return INS_OK;
}

/* 1 when n_chan is the accumulator of a navigation mode's run (mc_mode_n_chan), with or
 * without its control variate. */
static int mode_channels(size_t n_chan)
{
    const mc_run_stats cv = {.cv = 1};
    for (size_t i = 0; i < mc_n_modes; ++i) {
        if (n_chan == mc_mode_n_chan(mc_modes[i], NULL) ||
            ((mc_modes[i]->flags & MC_MODE_CV) && n_chan == mc_mode_n_chan(mc_modes[i], &cv))) {
            return 1;
        }
    }
    return 0;
}

/* The header lines into *info; *count, data shape into the out arguments. */
static ins_status read_header(mc_ckpt_text *r, mc_ckpt_info *info, long *count, size_t *n_steps,
                              size_t *n_chan)
{
    char *s = mc_ckpt_text_line(r);
    if (s != NULL && strcmp(s, CKPT_MAGIC) != 0 &&
        strncmp(s, CKPT_MAGIC_OLD, sizeof CKPT_MAGIC_OLD - 1) == 0) {
        return mc_ckpt_text_bad(
            r,
            "'%.*s': a checkpoint of another format (expected '%s': this strapsim "
            "cannot resume it; run the scene again)",
            CKPT_QUOTE_CHARS, s, CKPT_MAGIC);
    }
    if (s == NULL || strcmp(s, CKPT_MAGIC) != 0) {
        return mc_ckpt_text_bad(r, "'%.*s' (expected '%s')", CKPT_QUOTE_CHARS, s ? s : "",
                                CKPT_MAGIC);
    }
    long block_iter = 0;
    ins_status st = header_text(r, "version", info->version, sizeof info->version);
    if (st == INS_OK) {
        st = header_text(r, "configuration", info->config, sizeof info->config);
    }
    if (st == INS_OK) {
        st = header_text(r, "scene_file", info->scene_path, sizeof info->scene_path);
    }
    if (st == INS_OK) {
        st = header_u64(r, "scene_fnv1a64", 16, &info->scene_hash);
    }
    if (st == INS_OK) {
        st = header_sets(r, info->sets, sizeof info->sets);
    }
    if (st == INS_OK) {
        st = header_u64(r, "model_fnv1a64", 16, &info->model_hash);
    }
    if (st == INS_OK) {
        st = header_u64(r, "trajectory_fnv1a64", 16, &info->traj_hash);
    }
    if (st == INS_OK) {
        st = header_u64(r, "seed", 10, &info->seed);
    }
    if (st == INS_OK) {
        st = header_long(r, "iterations", 1, LONG_MAX / 2, &info->iterations);
    }
    if (st == INS_OK) {
        st = header_long(r, "block_iterations", MC_BLOCK_ITERATIONS, MC_BLOCK_ITERATIONS,
                         &block_iter);
    }
    if (st == INS_OK) {
        st = header_long(r, "blocks", 0, LONG_MAX / MC_BLOCK_ITERATIONS, &info->blocks);
    }
    if (st == INS_OK) {
        st = header_long(r, "count", info->blocks * MC_BLOCK_ITERATIONS,
                         info->blocks * MC_BLOCK_ITERATIONS, count);
    }
    char *v = NULL;
    if (st == INS_OK) {
        st = header_value(r, "data", &v);
    }
    if (st == INS_OK) {
        char tail;
        if (sscanf(v, "%zu %zu%c", n_steps, n_chan, &tail) != 2 || *n_steps < 2 ||
            !mode_channels(*n_chan)) {
            st = mc_ckpt_text_bad(
                r,
                "data: '%.*s' (expected the number of samples, at least 2, and %d "
                "channels, or %d with the control variate, %d of navigation mode ekf)",
                CKPT_QUOTE_CHARS, v, MC_N_CHAN, MC_CV_N_CHAN, MC_N_CHAN + MC_EKF_N_EXTRA);
        }
    }
    return st;
}

/*
 * One sample's line: the count its sums hold, which must be the header's
 * count (blocks and count edited together leave the sums' own count), then
 * n_chan pairs of mean and m2 into mean[], m2[].
 */
static ins_status read_sample(mc_ckpt_text *r, long count, size_t n_chan, double *mean, double *m2)
{
    r->line++;
    char *s = mc_ckpt_text_line(r);
    if (s == NULL) {
        return mc_ckpt_text_bad(r, "missing sample line (expected %zu pairs of numbers)", n_chan);
    }
    char *end;
    errno = 0;
    const long n = strtol(s, &end, 10);
    if (errno != 0 || end == s || *end != ' ' || !(s[0] >= '0' && s[0] <= '9') || n != count) {
        return mc_ckpt_text_bad(
            r,
            "the sums' count '%.*s' is not the header's count %ld (expected the "
            "iterations the sums were accumulated over: the header was edited)",
            (int)strcspn(s, " "), s, count);
    }
    s = end + 1;
    for (size_t c = 0; c < 2 * n_chan; ++c) {
        char *end;
        const double x = strtod(s, &end);
        if (end == s || !isfinite(x) || (c % 2 == 1 && x < 0.0) || (*end != ' ' && *end != '\0') ||
            (*end == '\0' && c + 1 < 2 * n_chan) || (*end == ' ' && c + 1 == 2 * n_chan)) {
            return mc_ckpt_text_bad(
                r,
                "value %zu: '%.*s' (expected %zu finite numbers, every second one "
                "non-negative)",
                c + 1, CKPT_QUOTE_CHARS, s, 2 * n_chan);
        }
        (c % 2 == 0 ? mean : m2)[c / 2] = x;
        s = end + (*end == ' ');
    }
    return INS_OK;
}

/*
 * The header's fields against each other and the limits (a checkpoint may have
 * been edited and its checksum recomputed): iterations at most MC_CKPT_MAX_ITERATIONS,
 * blocks at most the ⌊iterations / block_iterations⌋ whole blocks of the
 * run (a checkpoint holds whole blocks only, count ≤ iterations).
 */
static ins_status check_ranges(const mc_ckpt_text *r, const mc_ckpt_info *info)
{
    if (info->iterations > MC_CKPT_MAX_ITERATIONS) {
        ins_err_set(r->err, "%s: iterations: %ld (expected at most %ld, the --iterations limit)",
                    r->path, info->iterations, MC_CKPT_MAX_ITERATIONS);
        return INS_ERR_INPUT;
    }
    const long most = info->iterations / MC_BLOCK_ITERATIONS;
    if (info->blocks > most) {
        ins_err_set(r->err,
                    "%s: blocks: %ld (expected at most %ld, the whole blocks of %d in the run's "
                    "%ld iterations)",
                    r->path, info->blocks, most, MC_BLOCK_ITERATIONS, info->iterations);
        return INS_ERR_INPUT;
    }
    return INS_OK;
}

/* Parse the checked text into *info and a new accumulator. */
static ins_status parse_ckpt(mc_ckpt_text *r, size_t len, mc_ckpt_info *info, mc_acc **out)
{
    long count = 0;
    size_t n_steps = 0, n_chan = 0;
    ins_status st = read_header(r, info, &count, &n_steps, &n_chan);
    if (st == INS_OK) {
        st = check_ranges(r, info);
    }
    if (st != INS_OK) {
        return st;
    }
    /* every value takes at least 2 characters ("0 "): refuse shapes the file cannot hold */
    if (n_steps > len / (4 * n_chan)) {
        return mc_ckpt_text_bad(
            r, "data: %zu samples do not fit in %zu bytes (expected the file's shape)", n_steps,
            len);
    }
    mc_acc *acc = mc_acc_new(n_steps, n_chan);
    double *mean = malloc(2 * n_steps * n_chan * sizeof(double));
    if (acc == NULL || mean == NULL) {
        mc_acc_free(acc);
        free(mean);
        ins_err_set(r->err, "%s: out of memory for %zu samples", r->path, n_steps);
        return INS_ERR_NOMEM;
    }
    double *m2 = mean + n_steps * n_chan;
    for (size_t k = 0; k < n_steps && st == INS_OK; ++k) {
        st = read_sample(r, count, n_chan, mean + k * n_chan, m2 + k * n_chan);
    }
    if (st == INS_OK && *r->p != '\0') {
        r->line++;
        st = mc_ckpt_text_bad(r, "text after the last sample (expected the checksum line)");
    }
    if (st == INS_OK) {
        (void)mc_acc_restore(acc, count, mean, m2);
        *out = acc;
    } else {
        mc_acc_free(acc);
    }
    free(mean);
    return st;
}

ins_status mc_ckpt_read_named(const char *dir, const char *name, mc_ckpt_info *info, mc_acc **acc,
                              ins_err *err)
{
    char path[INS_OUTFILE_PATH_BYTES];
    if ((size_t)snprintf(path, sizeof path, "%s/%s", dir, name) >= sizeof path) {
        ins_err_set(err, "%.64s...: path too long (expected at most %zu bytes)", dir,
                    sizeof path - 1);
        return INS_ERR_INPUT;
    }
    char *buf = NULL;
    size_t len = 0;
    ins_status st = slurp(path, MC_CKPT_MAX_BYTES, &buf, &len, err);
    if (st == INS_ERR_IO) {
        char why[INS_ERR_MSG_BYTES];
        snprintf(why, sizeof why, "%s", err != NULL ? err->msg : "");
        ins_err_set(err, "%s (expected the output directory of a run, holding %s)", why, name);
        return INS_ERR_INPUT;
    }
    if (st != INS_OK) {
        return st;
    }
    if (strlen(buf) != len) {
        ins_err_set(err, "%s: NUL byte in the file (expected text)", path);
        st = INS_ERR_INPUT;
    } else {
        st = check_checksum(path, buf, len, err);
    }
    mc_ckpt_info w;
    memset(&w, 0, sizeof w);
    if (st == INS_OK) {
        mc_ckpt_text r = {path, buf, 1, err};
        st = parse_ckpt(&r, len, &w, acc);
    }
    if (st == INS_OK) {
        *info = w;
    }
    free(buf);
    return st;
}

ins_status mc_ckpt_read(const char *dir, mc_ckpt_info *info, mc_acc **acc, ins_err *err)
{
    return mc_ckpt_read_named(dir, MC_CKPT_FILE, info, acc, err);
}
