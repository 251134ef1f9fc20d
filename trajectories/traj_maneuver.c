/*
 * traj_maneuver.c - maneuver files (YAML, libyaml's document API) →
 * traj_maneuver (traj_maneuver.h). Keys and units: trajectories/README.md
 * "Maneuver files". Every error names the file and line.
 */
#include "traj_maneuver.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <yaml.h>

#include "ins_infile.h"
#include "ins_units.h"
#include "traj_yaml_guard.h"

/* Largest maneuver file accepted (bytes). */
#define MAN_MAX_BYTES (256u * 1024u)

typedef struct man_ctx {
    const char *path;
    yaml_document_t *doc;
    traj_maneuver *m;
    ins_err *err;
} man_ctx;

/* A number key of a mapping: name, range, unit factor to SI, destination. */
typedef struct num_key {
    const char *name;
    double lo, hi; /* accepted range in the file's unit */
    double factor; /* file unit → SI */
    double *dst;
} num_key;

static unsigned long line_of(const yaml_node_t *n)
{
    return (unsigned long)n->start_mark.line + 1u;
}

static ins_status fail(const man_ctx *c, const yaml_node_t *n, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

static ins_status fail(const man_ctx *c, const yaml_node_t *n, const char *fmt, ...)
{
    char what[INS_ERR_MSG_BYTES];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    ins_err_set(c->err, "%s:%lu: %s", c->path, n != NULL ? line_of(n) : 1ul, what);
    return INS_ERR_INPUT;
}

static yaml_node_t *node(const man_ctx *c, int id)
{
    return yaml_document_get_node(c->doc, id);
}

static const char *text(const yaml_node_t *n)
{
    return (const char *)n->data.scalar.value;
}

/* A finite plain number in [lo, hi]. */
static ins_status get_num(const man_ctx *c, const char *key, const yaml_node_t *n, double lo,
                          double hi, double *out)
{
    if (n->type != YAML_SCALAR_NODE) {
        return fail(c, n, "%s: got %s (expected a number from %g to %g)", key,
                    n->type == YAML_SEQUENCE_NODE ? "a list" : "a mapping", lo, hi);
    }
    const char *s = text(n);
    char *end = NULL;
    errno = 0;
    double x = strtod(s, &end);
    /* plain, and no tag or anchor (`!!str 60`): libyaml marks the node from
     * its property, so a tagged one-line value spans more than its text */
    const int plain = n->data.scalar.style == YAML_PLAIN_SCALAR_STYLE &&
                      n->end_mark.index - n->start_mark.index == n->data.scalar.length;
    if (!plain || end == s || *end != '\0' || strpbrk(s, "xXnNiI") != NULL) {
        return fail(c, n, "%s: '%.40s' is not a number (expected a number from %g to %g)", key, s,
                    lo, hi);
    }
    if (!(isfinite(x) && x >= lo && x <= hi)) {
        return fail(c, n, "%s: %.40s is out of range (expected a number from %g to %g)", key, s, lo,
                    hi);
    }
    *out = x;
    return INS_OK;
}

/* Requires a mapping; `what` names the keys for the message. */
static ins_status need_map(const man_ctx *c, const char *key, const yaml_node_t *n,
                           const char *what)
{
    if (n->type != YAML_MAPPING_NODE) {
        return fail(c, n, "%s: got %s (expected a mapping of %s)", key,
                    n->type == YAML_SEQUENCE_NODE ? "a list" : "a single value", what);
    }
    return INS_OK;
}

/* Index of name in names[0..n) or −1. */
static int find(const char *const *names, size_t n, const char *name)
{
    for (size_t i = 0; i < n; i++) {
        if (strcmp(names[i], name) == 0) {
            return (int)i;
        }
    }
    return -1;
}

/*
 * Walks mapping n whose keys must be among names (each at most once);
 * lines[i] receives the line of names[i] (0 if absent) and values[i] its
 * value node. `where` names the mapping for messages.
 */
static ins_status walk(const man_ctx *c, const char *where, const yaml_node_t *n,
                       const char *const *names, size_t n_names, unsigned long *lines,
                       yaml_node_t **values)
{
    char list[256] = "";
    for (size_t i = 0; i < n_names; i++) {
        lines[i] = 0;
        values[i] = NULL;
        size_t len = strlen(list);
        snprintf(list + len, sizeof list - len, "%s%s", i ? ", " : "", names[i]);
    }
    for (yaml_node_pair_t *p = n->data.mapping.pairs.start; p < n->data.mapping.pairs.top; p++) {
        yaml_node_t *k = node(c, p->key);
        if (k->type != YAML_SCALAR_NODE) {
            return fail(c, k, "%s: a key is not text (expected one of: %s)", where, list);
        }
        int i = find(names, n_names, text(k));
        if (i < 0) {
            return fail(c, k, "unknown key '%.40s' in %s (expected one of: %s)", text(k), where,
                        list);
        }
        if (lines[i] != 0) {
            return fail(c, k, "duplicate key '%s' in %s (first given at line %lu)", names[i], where,
                        lines[i]);
        }
        lines[i] = line_of(k);
        values[i] = node(c, p->value);
    }
    return INS_OK;
}

/* A mapping of number keys only. */
static ins_status num_map(const man_ctx *c, const char *where, const yaml_node_t *n,
                          const num_key *keys, size_t n_keys)
{
    const char *names[32];
    unsigned long lines[32];
    yaml_node_t *values[32];
    char what[256] = "";
    for (size_t i = 0; i < n_keys; i++) {
        names[i] = keys[i].name;
        size_t len = strlen(what);
        snprintf(what + len, sizeof what - len, "%s%s", i ? ", " : "", keys[i].name);
    }
    ins_status st = need_map(c, where, n, what);
    if (st == INS_OK) {
        st = walk(c, where, n, names, n_keys, lines, values);
    }
    for (size_t i = 0; i < n_keys && st == INS_OK; i++) {
        if (values[i] != NULL) {
            char key[96];
            snprintf(key, sizeof key, "%s.%s", where, keys[i].name);
            double x = 0.0;
            st = get_num(c, key, values[i], keys[i].lo, keys[i].hi, &x);
            *keys[i].dst = x * keys[i].factor;
        }
    }
    return st;
}

/* Text value into out (at most size − 1 bytes, no control characters). */
static ins_status get_text(const man_ctx *c, const char *key, const yaml_node_t *n, char *out,
                           size_t size)
{
    if (n->type != YAML_SCALAR_NODE || n->data.scalar.length == 0 ||
        n->data.scalar.length >= size) {
        return fail(c, n, "%s: expected a one-line text of 1 to %zu bytes", key, size - 1);
    }
    for (const char *s = text(n); *s != '\0'; s++) {
        if ((unsigned char)*s < 0x20u) {
            return fail(c, n, "%s: contains a control character (expected a one-line text)", key);
        }
    }
    memcpy(out, text(n), n->data.scalar.length + 1);
    return INS_OK;
}

/* ---- sections ----------------------------------------------------------- */

static ins_status parse_road(const man_ctx *c, const yaml_node_t *n)
{
    double grade_pct = 0.0;
    traj_maneuver *m = c->m;
    const num_key keys[] = {
        {"heading_deg", -360.0, 360.0, INS_RAD_PER_DEG, &m->heading_rad},
        {"grade_pct", -50.0, 50.0, 1.0, &grade_pct},
        {"bank_deg", -30.0, 30.0, INS_RAD_PER_DEG, &m->bank_rad},
    };
    ins_status st = num_map(c, "road", n, keys, sizeof keys / sizeof keys[0]);
    m->grade_rad = atan(grade_pct / 100.0);
    return st;
}

static ins_status parse_origin(const man_ctx *c, const yaml_node_t *n)
{
    traj_maneuver *m = c->m;
    const num_key keys[] = {
        {"lat_deg", -90.0, 90.0, 1.0, &m->origin_lat_deg},
        {"lon_deg", -180.0, 180.0, 1.0, &m->origin_lon_deg},
        {"h_m", -1000.0, 10000.0, 1.0, &m->origin_h_m},
    };
    const char *names[] = {"lat_deg", "lon_deg", "h_m"};
    unsigned long lines[3];
    yaml_node_t *values[3];
    ins_status st = num_map(c, "origin", n, keys, 3);
    if (st == INS_OK) {
        st = walk(c, "origin", n, names, 3, lines, values);
    }
    if (st == INS_OK && (!lines[0] || !lines[1] || !lines[2])) {
        return fail(c, n, "origin: incomplete (expected all of lat_deg, lon_deg, h_m)");
    }
    m->has_origin = 1;
    return st;
}

static ins_status parse_vehicle(const man_ctx *c, const yaml_node_t *n)
{
    traj_vehicle *v = &c->m->vehicle;
    const double per_g = INS_RAD_PER_DEG / INS_G0_MPS2;
    const num_key keys[] = {
        {"mass_kg", 100.0, 100000.0, 1.0, &v->mass_kg},
        {"yaw_inertia_kgm2", 10.0, 1e7, 1.0, &v->yaw_inertia_kgm2},
        {"cg_to_front_m", 0.1, 20.0, 1.0, &v->cg_to_front_m},
        {"cg_to_rear_m", 0.1, 20.0, 1.0, &v->cg_to_rear_m},
        {"cf_n_per_rad", 1000.0, 1e8, 1.0, &v->cf_n_per_rad},
        {"cr_n_per_rad", 1000.0, 1e8, 1.0, &v->cr_n_per_rad},
        {"steering_ratio", 1.0, 100.0, 1.0, &v->steering_ratio},
        {"roll_gradient_deg_per_g", 0.0, 20.0, per_g, &v->roll_gradient_rad_per_mps2},
        {"roll_freq_hz", 0.1, 20.0, 1.0, &v->roll_freq_hz},
        {"roll_damping", 0.01, 5.0, 1.0, &v->roll_damping},
        {"pitch_gradient_deg_per_g", 0.0, 20.0, per_g, &v->pitch_gradient_rad_per_mps2},
        {"pitch_freq_hz", 0.1, 20.0, 1.0, &v->pitch_freq_hz},
        {"pitch_damping", 0.01, 5.0, 1.0, &v->pitch_damping},
        {"width_m", 0.5, 5.0, 1.0, &v->width_m},
    };
    return num_map(c, "vehicle", n, keys, sizeof keys / sizeof keys[0]);
}

static ins_status parse_driver(const man_ctx *c, const yaml_node_t *n)
{
    traj_maneuver *m = c->m;
    const num_key keys[] = {
        {"bandwidth_radps", 0.1, 20.0, 1.0, &m->driver_bandwidth_radps},
        {"damping", 0.1, 5.0, 1.0, &m->driver_damping},
    };
    return num_map(c, "driver", n, keys, sizeof keys / sizeof keys[0]);
}

/* Speed at the end of the acceleration segments seg[0..k) from v0 (each ramp's mean: the
 * average of its end values, for the raised cosine and the line alike). */
static double speed_after(double v0_mps, const traj_segment *seg, size_t k)
{
    double v = v0_mps, a = 0.0;
    for (size_t i = 0; i < k; i++) {
        v += 0.5 * (a + seg[i].to) * seg[i].duration_s;
        a = seg[i].to;
    }
    return v;
}

/*
 * `until: stop` on the braking segment seg[k-1] (its ramp to D < 0 just
 * parsed): a hold at D and a raised-cosine release over release_s to zero
 * acceleration at standstill, v1 + D·h + D·release/2 = 0 with v1 the speed
 * after the ramp. Appended to seg (*k grows by 2, or 1 when h is 0).
 */
static ins_status until_stop(const man_ctx *c, const yaml_node_t *e, const char *sub,
                             double release_s, traj_segment *seg, size_t *k)
{
    const double d = seg[*k - 1].to;
    const double v1 = speed_after(c->m->v0_mps, seg, *k);
    if (!(d < 0.0) || !(v1 > 0.0)) {
        return fail(c, e,
                    "%s: until: stop needs a braking ramp (to_mps2 < 0) that ends while the car "
                    "still moves (speed after it %.4g m/s, to_mps2 %.4g)",
                    sub, v1, d);
    }
    const double hold_s = -v1 / d - 0.5 * release_s;
    if (hold_s < 0.0) {
        return fail(c, e,
                    "%s: release_s %.4g s is too long: the car stops %.4g s after the ramp at "
                    "%.4g m/s^2 (expected release_s at most %.4g s)",
                    sub, release_s, -v1 / d, -d, -2.0 * v1 / d);
    }
    if (*k + 2 > TRAJ_MAN_MAX_SEGMENTS) {
        return fail(c, e, "%s: more than %d segments with the stop's hold and release", sub,
                    TRAJ_MAN_MAX_SEGMENTS);
    }
    if (hold_s > 0.0) {
        seg[(*k)++] = (traj_segment){hold_s, d, TRAJ_SHAPE_LINEAR};
    }
    seg[(*k)++] = (traj_segment){release_s, 0.0, TRAJ_SHAPE_RAISED_COSINE};
    return INS_OK;
}

/* until: stop and its release_s (speed segments only): 1 in *until when given. */
static ins_status parse_until(const man_ctx *c, const char *sub, yaml_node_t *until,
                              yaml_node_t *release, int *on, double *release_s)
{
    *on = 0;
    *release_s = 0.5;
    if (until == NULL) {
        return release == NULL ? INS_OK
                               : fail(c, release, "%s: release_s without until: stop", sub);
    }
    if (until->type != YAML_SCALAR_NODE || strcmp(text(until), "stop") != 0) {
        return fail(c, until, "%s.until: '%.40s' (expected stop)", sub,
                    until->type == YAML_SCALAR_NODE ? text(until) : "a list or a mapping");
    }
    *on = 1;
    return release != NULL ? get_num(c, "release_s", release, 1e-3, 1e3, release_s) : INS_OK;
}

/* A list of segments {duration_s, <to_key>, shape} into seg[], *count. */
static ins_status parse_segments(const man_ctx *c, const char *where, const yaml_node_t *n,
                                 const char *to_key, double to_lim, double factor,
                                 traj_segment *seg, size_t *count)
{
    if (n->type != YAML_SEQUENCE_NODE ||
        n->data.sequence.items.top == n->data.sequence.items.start) {
        return fail(c, n, "%s: expected a non-empty list of {duration_s, %s, shape}", where,
                    to_key);
    }
    size_t k = *count;
    for (yaml_node_item_t *it = n->data.sequence.items.start; it < n->data.sequence.items.top;
         it++) {
        yaml_node_t *e = node(c, *it);
        if (k == TRAJ_MAN_MAX_SEGMENTS) {
            return fail(c, e, "%s: more than %d segments", where, TRAJ_MAN_MAX_SEGMENTS);
        }
        /* speed segments also take until: stop (and its release_s) */
        const char *names[] = {"duration_s", to_key, "shape", "until", "release_s"};
        const size_t n_names = strcmp(to_key, "to_mps2") == 0 ? 5 : 3;
        unsigned long lines[5] = {0};
        yaml_node_t *values[5] = {NULL};
        char sub[64];
        snprintf(sub, sizeof sub, "%s[%zu]", where, k - *count);
        char what[96];
        snprintf(what, sizeof what, "duration_s, %s, shape", to_key);
        ins_status st = need_map(c, sub, e, what);
        if (st == INS_OK) {
            st = walk(c, sub, e, names, n_names, lines, values);
        }
        if (st == INS_OK && (!lines[0] || !lines[1])) {
            return fail(c, e, "%s: missing %s (expected duration_s and %s)", sub,
                        !lines[0] ? "duration_s" : to_key, to_key);
        }
        double d = 0.0, to = 0.0;
        if (st == INS_OK) {
            st = get_num(c, "duration_s", values[0], 1e-3, 1e5, &d);
        }
        if (st == INS_OK) {
            st = get_num(c, to_key, values[1], -to_lim, to_lim, &to);
        }
        traj_shape shape = TRAJ_SHAPE_RAISED_COSINE;
        if (st == INS_OK && values[2] != NULL) {
            const char *s = values[2]->type == YAML_SCALAR_NODE ? text(values[2]) : "";
            if (strcmp(s, "linear") == 0) {
                shape = TRAJ_SHAPE_LINEAR;
            } else if (strcmp(s, "raised_cosine") != 0) {
                return fail(c, values[2],
                            "%s.shape: unknown '%.40s' (expected raised_cosine or "
                            "linear)",
                            sub, s);
            }
        }
        int until = 0;
        double release_s = 0.0;
        if (st == INS_OK) {
            st = parse_until(c, sub, values[3], values[4], &until, &release_s);
        }
        if (st != INS_OK) {
            return st;
        }
        seg[k++] = (traj_segment){d, to * factor, shape};
        if (until && it + 1 < n->data.sequence.items.top) {
            return fail(c, e, "%s: until: stop must be the last segment", sub);
        }
        if (until && (st = until_stop(c, e, sub, release_s, seg, &k)) != INS_OK) {
            return st;
        }
    }
    *count = k;
    return INS_OK;
}

static ins_status parse_stop(const man_ctx *c, const yaml_node_t *n)
{
    double start = 0.0, onset = 1.0, release = 1.0, at = 0.0;
    const num_key keys[] = {
        {"start_s", 0.0, 1e5, 1.0, &start},
        {"onset_s", 1e-3, 1e5, 1.0, &onset},
        {"release_s", 1e-3, 1e5, 1.0, &release},
        {"at_s", 1e-3, 1e5, 1.0, &at},
    };
    ins_status st = num_map(c, "speed.stop", n, keys, 4);
    if (st == INS_OK && at == 0.0) {
        return fail(c, n, "speed.stop: missing at_s (expected the time of standstill, s)");
    }
    if (st == INS_OK) {
        ins_err e;
        st = traj_maneuver_stop_segments(c->m, start, onset, release, at, &e);
        if (st != INS_OK) {
            return fail(c, n, "speed.%s", e.msg);
        }
    }
    return st;
}

static ins_status parse_speed(const man_ctx *c, const yaml_node_t *n)
{
    static const char *const names[] = {"v0_kmh", "segments", "stop"};
    unsigned long lines[3];
    yaml_node_t *values[3];
    ins_status st = need_map(c, "speed", n, "v0_kmh, segments, stop");
    if (st == INS_OK) {
        st = walk(c, "speed", n, names, 3, lines, values);
    }
    if (st == INS_OK && !lines[0]) {
        return fail(c, n, "speed: missing v0_kmh (expected the initial speed, km/h)");
    }
    double v0 = 0.0;
    if (st == INS_OK) {
        st = get_num(c, "speed.v0_kmh", values[0], 0.0, 500.0, &v0);
        c->m->v0_mps = v0 / 3.6;
    }
    if (st == INS_OK && values[1] != NULL) {
        st = parse_segments(c, "speed.segments", values[1], "to_mps2", 30.0, 1.0, c->m->accel,
                            &c->m->n_accel);
    }
    if (st == INS_OK && values[2] != NULL && c->m->n_accel > 0 &&
        speed_after(c->m->v0_mps, c->m->accel, c->m->n_accel) <= 0.0) {
        return fail(c, values[2],
                    "speed.stop: the segments already end at standstill (until: stop; expected "
                    "one of the two)");
    }
    if (st == INS_OK && values[2] != NULL) {
        st = parse_stop(c, values[2]); /* after the segments */
    }
    return st;
}

static ins_status parse_path(const man_ctx *c, const yaml_node_t *n)
{
    traj_maneuver *m = c->m;
    if (n->type != YAML_SEQUENCE_NODE ||
        n->data.sequence.items.top == n->data.sequence.items.start) {
        return fail(c, n,
                    "lateral.path: expected a non-empty list of {start_m, length_m, "
                    "offset_m}");
    }
    for (yaml_node_item_t *it = n->data.sequence.items.start; it < n->data.sequence.items.top;
         it++) {
        yaml_node_t *e = node(c, *it);
        if (m->n_lane == TRAJ_MAN_MAX_LANE_CHANGES) {
            return fail(c, e, "lateral.path: more than %d lane changes", TRAJ_MAN_MAX_LANE_CHANGES);
        }
        traj_lane_change lc = {-1.0, 0.0, NAN};
        const num_key keys[] = {
            {"start_m", 0.0, 1e6, 1.0, &lc.start_m},
            {"length_m", 1.0, 1e5, 1.0, &lc.length_m},
            {"offset_m", -100.0, 100.0, 1.0, &lc.offset_m},
        };
        char where[48];
        snprintf(where, sizeof where, "lateral.path[%zu]", m->n_lane);
        ins_status st = num_map(c, where, e, keys, 3);
        if (st != INS_OK) {
            return st;
        }
        if (lc.start_m < 0.0 || lc.length_m == 0.0 || isnan(lc.offset_m)) {
            return fail(c, e, "%s: incomplete (expected all of start_m, length_m, offset_m)",
                        where);
        }
        m->lane[m->n_lane++] = lc;
    }
    return INS_OK;
}

static ins_status parse_lateral(const man_ctx *c, const yaml_node_t *n)
{
    static const char *const names[] = {"path", "steering_wheel"};
    unsigned long lines[2];
    yaml_node_t *values[2];
    ins_status st = need_map(c, "lateral", n, "path or steering_wheel");
    if (st == INS_OK) {
        st = walk(c, "lateral", n, names, 2, lines, values);
    }
    if (st != INS_OK) {
        return st;
    }
    if (lines[0] && lines[1]) {
        return fail(c, values[1],
                    "lateral: both path and steering_wheel given (expected one: "
                    "a path the driver follows, or an open-loop steering input)");
    }
    if (values[0] != NULL) {
        c->m->lateral = TRAJ_LATERAL_PATH;
        return parse_path(c, values[0]);
    }
    if (values[1] != NULL) {
        c->m->lateral = TRAJ_LATERAL_STEERING;
        return parse_segments(c, "lateral.steering_wheel", values[1], "to_deg", 720.0,
                              INS_RAD_PER_DEG, c->m->steer, &c->m->n_steer);
    }
    return fail(c, n, "lateral: empty (expected path or steering_wheel)");
}

/* The top-level mapping. */
static ins_status parse_top(const man_ctx *c, const yaml_node_t *root)
{
    static const char *const names[] = {"name", "fs_hz",   "duration_s", "gravity_mps2", "origin",
                                        "road", "vehicle", "speed",      "lateral",      "driver"};
    enum { K_NAME, K_FS, K_DUR, K_G, K_ORIGIN, K_ROAD, K_VEH, K_SPEED, K_LAT, K_DRIVER, N_K };
    unsigned long lines[N_K];
    yaml_node_t *v[N_K];
    ins_status st = need_map(c, "the maneuver", root, "name, duration_s, speed, ...");
    if (st == INS_OK) {
        st = walk(c, "the maneuver", root, names, N_K, lines, v);
    }
    if (st != INS_OK) {
        return st;
    }
    const int required[] = {K_NAME, K_DUR, K_SPEED};
    for (size_t i = 0; i < 3; i++) {
        if (!lines[required[i]]) {
            return fail(c, root, "missing key '%s' (expected name, duration_s and speed)",
                        names[required[i]]);
        }
    }
    traj_maneuver *m = c->m;
    st = get_text(c, "name", v[K_NAME], m->name, sizeof m->name);
    if (st == INS_OK && v[K_FS] != NULL) {
        st = get_num(c, "fs_hz", v[K_FS], 1.0, 100000.0, &m->fs_hz);
    }
    if (st == INS_OK) {
        st = get_num(c, "duration_s", v[K_DUR], 1e-3, 1e5, &m->duration_s);
    }
    const double steps = m->duration_s * m->fs_hz;
    if (st == INS_OK && fabs(steps - round(steps)) > 1e-9 * round(steps)) {
        return fail(c, v[K_DUR],
                    "duration_s·fs_hz = %.10g (expected a whole number of samples: duration_s "
                    "a multiple of 1/fs_hz)",
                    steps);
    }
    if (st == INS_OK && v[K_G] != NULL) {
        st = get_num(c, "gravity_mps2", v[K_G], 1.0, 30.0, &m->g_mps2);
    }
    if (st == INS_OK && v[K_ORIGIN] != NULL) {
        st = parse_origin(c, v[K_ORIGIN]);
    }
    if (st == INS_OK && v[K_ROAD] != NULL) {
        st = parse_road(c, v[K_ROAD]);
    }
    if (st == INS_OK && v[K_VEH] != NULL) {
        st = parse_vehicle(c, v[K_VEH]);
    }
    m->line_speed = lines[K_SPEED];
    m->line_lateral = lines[K_LAT];
    if (st == INS_OK) {
        st = parse_speed(c, v[K_SPEED]);
    }
    if (st == INS_OK && v[K_LAT] != NULL) {
        st = parse_lateral(c, v[K_LAT]);
    }
    if (st == INS_OK && v[K_DRIVER] != NULL) {
        st = parse_driver(c, v[K_DRIVER]);
    }
    return st;
}

/* Whole file into a buffer. */
static ins_status slurp(const char *path, unsigned char **buf, size_t *len, ins_err *err)
{
    FILE *f = NULL;
    ins_status opened = ins_infile_open(path, "maneuver file", 0, &f, NULL, err);
    if (opened != INS_OK) {
        return opened;
    }
    unsigned char *b = malloc(MAN_MAX_BYTES + 1u);
    size_t n = b != NULL ? fread(b, 1, MAN_MAX_BYTES + 1u, f) : 0;
    int bad = ferror(f);
    fclose(f);
    if (b == NULL || bad) {
        free(b);
        ins_err_set(err, "%s: cannot read the maneuver file (%s)", path,
                    b == NULL ? "out of memory" : "read error or a directory");
        return b == NULL ? INS_ERR_NOMEM : INS_ERR_IO;
    }
    if (n > MAN_MAX_BYTES || n == 0) {
        free(b);
        ins_err_set(err, "%s:1: %s (expected a short maneuver file)", path,
                    n == 0 ? "empty file" : "file too large");
        return INS_ERR_INPUT;
    }
    *buf = b;
    *len = n;
    return INS_OK;
}

ins_status traj_maneuver_read(const char *path, traj_maneuver *out, ins_err *err)
{
    unsigned char *buf = NULL;
    size_t len = 0;
    ins_status st = slurp(path, &buf, &len, err);
    if (st != INS_OK) {
        return st;
    }
    unsigned long guard_line = 1;
    char guard_why[128];
    st = traj_yaml_guard(buf, len, &guard_line, guard_why, sizeof guard_why);
    if (st != INS_OK) {
        free(buf);
        if (st == INS_ERR_NOMEM) {
            ins_err_set(err, "%s: out of memory", path);
        } else {
            ins_err_set(err, "%s:%lu: %s", path, guard_line, guard_why);
        }
        return st;
    }
    traj_maneuver *m = malloc(sizeof *m);
    yaml_parser_t parser;
    yaml_document_t doc;
    if (m == NULL || !yaml_parser_initialize(&parser)) {
        free(m);
        free(buf);
        ins_err_set(err, "%s: out of memory", path);
        return INS_ERR_NOMEM;
    }
    traj_maneuver_init(m);
    snprintf(m->source, sizeof m->source, "%s", path);
    yaml_parser_set_input_string(&parser, buf, len);
    if (!yaml_parser_load(&parser, &doc)) {
        ins_err_set(err, "%s:%lu: YAML syntax error: %s (expected a YAML mapping)", path,
                    (unsigned long)parser.problem_mark.line + 1u,
                    parser.problem ? parser.problem : "unknown problem");
        st = INS_ERR_INPUT;
    } else {
        man_ctx c = {path, &doc, m, err};
        yaml_node_t *root = yaml_document_get_root_node(&doc);
        if (root == NULL) {
            st = fail(&c, NULL, "no keys (expected name, duration_s, speed, ...)");
        } else {
            st = parse_top(&c, root);
        }
        yaml_document_delete(&doc);
    }
    yaml_parser_delete(&parser);
    if (st == INS_OK) {
        *out = *m;
    }
    free(m);
    free(buf);
    return st;
}
