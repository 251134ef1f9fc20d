/* mc_export.c - the export of σ tracks: trajectory CSVs and GeoJSON (mc_export.h). */
#include "mc_export.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ins_geo.h"
#include "ins_outfile.h"
#include "mc_stats.h"

/* Cross-track σ multiples of the exported tracks. */
static const double track_sigmas[2] = {1.0, 5.0};
static const char *const track_names[2] = {MC_EXPORT_TRACK1_CSV, MC_EXPORT_TRACK5_CSV};

/* The truth displaced left of its heading by n_sigma cross-track σ: (N, E)
 * += n·σ·(sin ψ, −cos ψ) (cross > 0 is to the right, mc_run.h). */
static void displaced(const traj *tr, const mc_acc *acc, double n_sigma, size_t k, double p[3])
{
    const double s = n_sigma * mc_acc_sigma(acc, k, MC_CHAN_CROSS);
    const double yaw = tr->att_rad[3 * k + 2];
    p[0] = tr->p_n_m[3 * k] + s * sin(yaw);
    p[1] = tr->p_n_m[3 * k + 1] - s * cos(yaw);
    p[2] = tr->p_n_m[3 * k + 2];
}

/* A copy of the truth with displaced positions (for a trajectory CSV). */
static traj *track_traj(const traj *tr, const mc_acc *acc, double n_sigma)
{
    traj *t = traj_alloc(tr->n);
    if (t == NULL) {
        return NULL;
    }
    const size_t v = 3 * tr->n * sizeof(double);
    memcpy(t->t_s, tr->t_s, tr->n * sizeof(double));
    memcpy(t->v_n_mps, tr->v_n_mps, v);
    memcpy(t->att_rad, tr->att_rad, v);
    memcpy(t->gyro_radps, tr->gyro_radps, v);
    memcpy(t->acc_mps2, tr->acc_mps2, v);
    memcpy(t->grav_mps2, tr->grav_mps2, v);
    for (size_t k = 0; k < tr->n; k++) {
        displaced(tr, acc, n_sigma, k, &t->p_n_m[3 * k]);
    }
    traj_copy_frame(t, tr);
    snprintf(t->generator, sizeof t->generator, "strapsim run export (%g sigma track)", n_sigma);
    snprintf(t->notes, sizeof t->notes,
             "export: the truth displaced %g cross-track sigma to the left of its heading, "
             "sigma of the run's %ld iterations; only the position columns differ from the "
             "truth\n",
             n_sigma, mc_acc_count(acc));
    return t;
}

/* One GeoJSON LineString feature of NED points p[3·count] (stride between
 * points). */
static ins_status geojson_line(ins_outfile *o, const ins_geo_origin *org, const char *name,
                               const double *p, size_t count, size_t stride, int last, ins_err *err)
{
    double *lla = malloc(3 * count * sizeof(double));
    double *ned = malloc(3 * count * sizeof(double));
    if (lla == NULL || ned == NULL) {
        free(lla);
        free(ned);
        ins_err_set(err, "out of memory for the GeoJSON export");
        return INS_ERR_NOMEM;
    }
    for (size_t i = 0; i < count; i++) {
        memcpy(&ned[3 * i], &p[3 * i * stride], 3 * sizeof(double));
    }
    ins_status st = ins_geo_from_ned(org, count, ned, lla, err);
    if (st == INS_OK) {
        ins_outfile_printf(o,
                           "    {\"type\": \"Feature\", \"properties\": {\"name\": \"%s\"},\n"
                           "     \"geometry\": {\"type\": \"LineString\", \"coordinates\": [",
                           name);
        for (size_t i = 0; i < count; i++) {
            ins_outfile_printf(o, "%s[%.9f, %.9f, %.4f]", i ? ", " : "", lla[3 * i + 1], lla[3 * i],
                               lla[3 * i + 2]);
        }
        ins_outfile_printf(o, "]}}%s\n", last ? "" : ",");
    }
    free(lla);
    free(ned);
    return st;
}

/* Points of the written samples (every stride-th and the last) into p[3·m]. */
static size_t pick(const double *all, size_t n, size_t stride, double *p)
{
    size_t m = 0;
    for (size_t k = 0; k < n; k += stride) {
        memcpy(&p[3 * m++], &all[3 * k], 3 * sizeof(double));
    }
    if ((n - 1) % stride != 0) {
        memcpy(&p[3 * m++], &all[3 * (n - 1)], 3 * sizeof(double));
    }
    return m;
}

/* The scene's name as a JSON string body (quotes, backslashes, controls). */
static void json_text(ins_outfile *o, const char *s)
{
    for (; *s != '\0'; s++) {
        const unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\') {
            ins_outfile_printf(o, "\\%c", c);
        } else if (c < 0x20u) {
            ins_outfile_printf(o, "\\u%04x", c);
        } else {
            ins_outfile_printf(o, "%c", c);
        }
    }
}

/* Where the sample iterations' paths go: line it of lines, names[it]. */
typedef struct sample_ctx {
    const traj *tr;
    double *lines;
    char (*names)[64];
} sample_ctx;

/* Iteration it's estimated path (truth + error, NED) and name into its line. */
static void keep_sample_path(void *vctx, long it, const double *e)
{
    const sample_ctx *c = vctx;
    const size_t n = c->tr->n;
    const double *t = c->tr->p_n_m;
    double *p = c->lines + 3 * n * (size_t)it;
    for (size_t k = 0; k < n; k++) {
        p[3 * k] = t[3 * k] + e[MC_N_CHAN * k + MC_CHAN_NORTH];
        p[3 * k + 1] = t[3 * k + 1] + e[MC_N_CHAN * k + MC_CHAN_EAST];
        p[3 * k + 2] = t[3 * k + 2] + e[MC_N_CHAN * k + MC_CHAN_DOWN];
    }
    snprintf(c->names[it], 64, "iteration %ld", it);
}

/* Truth, sample iterations and ±1σ/±5σ tracks as lines of NED points:
 * buf[line][3n]; names into names[line]. Returns the number of lines. */
static ins_status geojson_paths(const mc_run_cfg *cfg, const mc_result *res, double *buf,
                                char names[][64], size_t *n_lines, ins_err *err)
{
    const traj *tr = cfg->tr;
    const size_t n = tr->n;
    size_t line = 0;
    memcpy(buf, tr->p_n_m, 3 * n * sizeof(double));
    snprintf(names[line++], 64, "truth");
    const long n_iter = cfg->iterations < MC_EXPORT_SAMPLE_ITERATIONS ? cfg->iterations
                                                                      : MC_EXPORT_SAMPLE_ITERATIONS;
    sample_ctx sc = {tr, buf + 3 * n * line, names + line};
    ins_status st = mc_iterations_errors(cfg, 0, n_iter, keep_sample_path, &sc, err);
    if (st != INS_OK) {
        return st;
    }
    line += (size_t)n_iter;
    for (int s = 0; s < 2; s++) {
        for (int side = -1; side <= 1; side += 2) { /* −1: left, +1: right */
            double *p = &buf[3 * n * line];
            for (size_t k = 0; k < n; k++) {
                displaced(tr, res->acc, -side * track_sigmas[s], k, &p[3 * k]);
            }
            snprintf(names[line++], 64, "%+g sigma cross-track (%s)", side * track_sigmas[s],
                     side < 0 ? "left" : "right");
        }
    }
    *n_lines = line;
    return INS_OK;
}

/* The GeoJSON file into o (open). */
static ins_status write_geojson(ins_outfile *o, const mc_run_cfg *cfg, const mc_result *res,
                                ins_err *err)
{
    const traj *tr = cfg->tr;
    const size_t n = tr->n, max_lines = 1 + MC_EXPORT_SAMPLE_ITERATIONS + 4;
    const size_t stride = (n - 1 + (MC_EXPORT_MAX_POINTS - 1) - 1) / (MC_EXPORT_MAX_POINTS - 1);
    double *buf = malloc(max_lines * 3 * n * sizeof(double));
    double *pts = malloc(3 * (MC_EXPORT_MAX_POINTS + 1) * sizeof(double));
    char names[1 + MC_EXPORT_SAMPLE_ITERATIONS + 4][64];
    size_t n_lines = 0;
    ins_status st = buf != NULL && pts != NULL ? INS_OK : INS_ERR_NOMEM;
    if (st != INS_OK) {
        ins_err_set(err, "out of memory for the GeoJSON export");
    } else {
        st = geojson_paths(cfg, res, buf, names, &n_lines, err);
    }
    if (st == INS_OK) {
        ins_outfile_printf(o, "{\"type\": \"FeatureCollection\",\n \"properties\": {\"scene\": \"");
        json_text(o, cfg->scene->name);
        ins_outfile_printf(o,
                           "\", \"iterations\": %ld, \"origin\": [%.9f, %.9f, %.4f]},\n"
                           " \"features\": [\n",
                           res->iterations, tr->origin_lon_deg, tr->origin_lat_deg, tr->origin_h_m);
    }
    const ins_geo_origin org = {tr->origin_lat_deg, tr->origin_lon_deg, tr->origin_h_m};
    for (size_t l = 0; l < n_lines && st == INS_OK; l++) {
        const size_t m = pick(&buf[3 * n * l], n, stride, pts);
        st = geojson_line(o, &org, names[l], pts, m, 1, l + 1 == n_lines, err);
    }
    if (st == INS_OK) {
        ins_outfile_printf(o, " ]}\n");
    }
    free(buf);
    free(pts);
    return st;
}

/* dir/.name.export into buf. */
static ins_status temp_name(const char *dir, const char *name, char *buf, size_t size, ins_err *err)
{
    if ((size_t)snprintf(buf, size, "%s/.%s.export", dir, name) >= size) {
        ins_err_set(err, "%s/%s: output path too long", dir, name);
        return INS_ERR_IO;
    }
    return INS_OK;
}

ins_status mc_export_tracks(const char *dir, const mc_run_cfg *cfg, const mc_result *res,
                            ins_err *err)
{
    char tmp[2][INS_OUTFILE_PATH_BYTES];
    int made[2] = {0, 0};
    ins_status st = INS_OK;
    for (int s = 0; s < 2 && st == INS_OK; s++) {
        st = temp_name(dir, track_names[s], tmp[s], sizeof tmp[s], err);
        traj *t = st == INS_OK ? track_traj(cfg->tr, res->acc, track_sigmas[s]) : NULL;
        if (st == INS_OK && t == NULL) {
            ins_err_set(err, "out of memory for the %s export", track_names[s]);
            st = INS_ERR_NOMEM;
        }
        if (st == INS_OK) {
            st = traj_write_csv(t, tmp[s], err);
            made[s] = st == INS_OK;
        }
        traj_free(t);
    }
    ins_outfile o;
    int o_open = 0;
    if (st == INS_OK) {
        st = ins_outfile_open(&o, dir, MC_EXPORT_GEOJSON, err);
        o_open = st == INS_OK;
    }
    if (st == INS_OK) {
        st = write_geojson(&o, cfg, res, err);
    }
    if (st == INS_OK) {
        st = ins_outfile_close(&o, err);
    }
    for (int s = 0; s < 2 && st == INS_OK; s++) {
        char final[INS_OUTFILE_PATH_BYTES];
        snprintf(final, sizeof final, "%s/%s", dir, track_names[s]);
        st = ins_outfile_rename(tmp[s], final, err); /* a link's target, a device refused */
        if (st == INS_OK) {
            made[s] = 0;
        }
    }
    if (st == INS_OK) {
        st = ins_outfile_commit(&o, err);
    }
    if (o_open) {
        ins_outfile_discard(&o);
    }
    for (int s = 0; s < 2; s++) {
        if (made[s]) {
            unlink(tmp[s]);
        }
    }
    return st;
}
