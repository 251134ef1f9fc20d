/*
 * mc_scene_imu.c - the imu: section of a scene (mc_scene_keys.h): imu.gyro
 * and imu.accel, whose keys are made from the rows of ins_noise_kinds.h,
 * redundancy, delta_temp_k, and a Kalibr imu.yaml (imu.kalibr); the section
 * may be the name of a file holding it.
 */
#include "mc_scene_keys.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ins_noise_kinds.h"
#include "ins_tolerance.h"

/* Most redundant sensors averaged (imu.redundancy). */
#define SCENE_MAX_REDUNDANCY 1000u

/*
 * The values of a kind whose shape is not AXES (ins_noise_kinds.h ins_value_shape):
 * n_vals numbers (3 per axis, 6 for the misalignments) or, when scalar_ok, one for
 * all; signed_ok: a fixed (one unit's) value may be negative; each of magnitude below
 * the row's max_si (key_desc max). fmt is what messages expect, of the key's unit and
 * the bound (the row's bound_text, or max_si in that unit).
 */
typedef struct value_shape {
    value_fn parse;
    int n_vals;
    int scalar_ok;
    int signed_ok;
    const char *fmt;
} value_shape;

static const value_shape *shape_of(const key_desc *d);

/* The items of a list of r->n_vals values, or of one scalar for all when allowed. */
static ins_status coef_items(const parse_ctx *c, const key_desc *d, const char *key_path,
                             yaml_node_t *value, const value_shape *r, yaml_node_t **items)
{
    if (value->type != YAML_SEQUENCE_NODE) {
        if (!r->scalar_ok) {
            return mc_sk_fail_at(c, mc_sk_node_line(value), "%s: one number (expected %s)",
                                 key_path, d->expected);
        }
        for (int i = 0; i < r->n_vals; i++) {
            items[i] = value;
        }
        return INS_OK;
    }
    ptrdiff_t n = value->data.sequence.items.top - value->data.sequence.items.start;
    if (n != r->n_vals) {
        return mc_sk_fail_at(c, mc_sk_node_line(value), "%s: list of %td values (expected %s)",
                             key_path, n, d->expected);
    }
    for (int i = 0; i < r->n_vals; i++) {
        items[i] = yaml_document_get_node(c->doc, value->data.sequence.items.start[i]);
    }
    return INS_OK;
}

/* The values of d's shape into v[0..n_vals) in SI. */
static ins_status parse_coefs(const parse_ctx *c, const key_desc *d, const char *key_path,
                              yaml_node_t *value, double *v)
{
    const value_shape *r = shape_of(d);
    yaml_node_t *items[6];
    ins_status st = coef_items(c, d, key_path, value, r, items);
    for (int i = 0; i < r->n_vals && st == INS_OK; i++) {
        st = mc_sk_get_number(c, d, key_path, items[i], &v[i]);
        if (st != INS_OK) {
            break;
        }
        if (v[i] < 0.0 && !r->signed_ok) {
            return mc_sk_fail_at(c, mc_sk_node_line(items[i]), "%s: %s is negative (expected %s)",
                                 key_path, mc_sk_scalar_text(items[i]), d->expected);
        }
        v[i] *= d->factor;
        if (d->max > 0.0 && !(fabs(v[i]) < d->max)) {
            return mc_sk_fail_at(c, mc_sk_node_line(items[i]),
                                 "%s: %s is too large in magnitude (expected %s)", key_path,
                                 mc_sk_scalar_text(items[i]), d->expected);
        }
    }
    return st;
}

/* Three values (SCALE, SCALE_SIGNED) into the field. */
static ins_status parse_coef3(const parse_ctx *c, const key_desc *d, const char *key_path,
                              yaml_node_t *value)
{
    double v[3];
    ins_status st = parse_coefs(c, d, key_path, value, v);
    if (st == INS_OK) {
        memcpy(mc_sk_field(c, d), v, sizeof v);
    }
    return st;
}

/*
 * Six misalignments [xy, xz, yx, yz, zx, zy] (m_ab: axis a senses m_ab·x_b; PAIRS,
 * PAIRS_SIGNED) into the two rows INS_KIND_MIS_A (b = a+1) and INS_KIND_MIS_B (b = a+2),
 * which follow each other in scene.imu.value (the field is the first).
 */
static ins_status parse_pairs(const parse_ctx *c, const key_desc *d, const char *key_path,
                              yaml_node_t *value)
{
    double v[6];
    ins_status st = parse_coefs(c, d, key_path, value, v);
    if (st != INS_OK) {
        return st;
    }
    double *out = mc_sk_field(c, d); /* [row A: x, y, z][row B: x, y, z] */
    for (int i = 0; i < 6; i++) {
        const int a = i / 2, b = (i % 2 == 0) ? (a == 0 ? 1 : 0) : (a == 2 ? 1 : 2);
        const int shift = (b - a + 3) % 3; /* 1: row A, 2: row B */
        out[3 * (shift - 1) + a] = v[i];
    }
    return INS_OK;
}

/* The handler and the message of each shape; the bounds are the rows' (max_si, bound_text). */
static const value_shape value_shapes[INS_N_SHAPES] = {
    [INS_SHAPE_AXES] = {mc_sk_parse_triplet, 3, 1, 0, NOISE_EXPECTED("%s (at most %s)")},
    [INS_SHAPE_SCALE] = {parse_coef3, 3, 1, 0, NOISE_EXPECTED("%s") ", each below %s"},
    [INS_SHAPE_SCALE_SIGNED] = {parse_coef3, 3, 1, 1,
                                "[x, y, z] of signed numbers in %s, or one number for all axes, "
                                "each of magnitude below %s"},
    [INS_SHAPE_PAIRS] = {parse_pairs, 6, 1, 0,
                         "[xy, xz, yx, yz, zx, zy] of non-negative numbers in %s (m_ab: axis a "
                         "senses m_ab times axis b), or one number for all six, each below %s"},
    [INS_SHAPE_PAIRS_SIGNED] = {parse_pairs, 6, 0, 1,
                                "[xy, xz, yx, yz, zx, zy] of signed numbers in %s (m_ab: axis a "
                                "senses m_ab times axis b), each of magnitude below %s"},
};

static const value_shape *shape_of(const key_desc *d)
{
    return &value_shapes[d->shape];
}

/* The row of a kind key of imu.gyro / imu.accel (its field is scene.imu.value[s][k]). */
static const ins_noise_kind *row_of(const key_desc *d)
{
    const size_t cell = (d->offset - FIELD(scene.imu.value)) / sizeof(double[3]);
    return &ins_noise_kinds[cell % INS_N_KINDS];
}

/*
 * A qualified value {QUALIFIER: VALUE} (ins_tolerance.h): one pair whose key the row takes;
 * its value, of the key's usual shape, into *inner, and the factor to the row's value.
 */
static ins_status qualified(const parse_ctx *c, const key_desc *d, const char *key_path,
                            yaml_node_t *value, yaml_node_t **inner, double *factor)
{
    const ins_noise_kind *row = row_of(d);
    char takes[64];
    ins_qualifiers_of(row, takes, sizeof takes);
    const yaml_node_pair_t *p = value->data.mapping.pairs.start;
    const ptrdiff_t n = value->data.mapping.pairs.top - p;
    yaml_node_t *key = n == 1 ? yaml_document_get_node(c->doc, p->key) : NULL;
    if (takes[0] == '\0') {
        return mc_sk_fail_at(c, mc_sk_node_line(value),
                             "%s: a qualifier for a value that is not a distribution (a fixed "
                             "value of one unit, an output stage, a parameter; expected %s)",
                             key_path, d->expected);
    }
    if (key == NULL || key->type != YAML_SCALAR_NODE) {
        return mc_sk_fail_at(c, mc_sk_node_line(value),
                             "%s: a mapping of %td pairs (expected %s, or one pair {QUALIFIER: "
                             "VALUE} with QUALIFIER one of %s)",
                             key_path, n, d->expected, takes);
    }
    ins_qualifier q;
    const char *name = (const char *)key->data.scalar.value;
    *factor = ins_qualifier_parse(name, &q) ? ins_qualifier_factor(row, q) : 0.0;
    if (!(*factor > 0.0)) {
        return mc_sk_fail_at(c, mc_sk_node_line(key),
                             "%s: qualifier '%s' (expected one of %s for %s; scenarios/README.md, "
                             "\"Tolerances as written\")",
                             key_path, name, takes,
                             row->spread ? "a spread across units" : "a level every unit has");
    }
    *inner = yaml_document_get_node(c->doc, p->value);
    return INS_OK;
}

/* A kind's value: as its shape reads it, or qualified {typ: v}, {max: v}, ... and mapped. */
static ins_status parse_kind_value(const parse_ctx *c, const key_desc *d, const char *key_path,
                                   yaml_node_t *value)
{
    if (value->type != YAML_MAPPING_NODE) {
        return shape_of(d)->parse(c, d, key_path, value);
    }
    yaml_node_t *inner = NULL;
    double factor = 1.0;
    ins_status st = qualified(c, d, key_path, value, &inner, &factor);
    st = st == INS_OK ? shape_of(d)->parse(c, d, key_path, inner) : st;
    if (st == INS_OK) {
        double *v = mc_sk_field(c, d); /* a PAIRS shape fills its row and the next */
        for (int i = 0; i < shape_of(d)->n_vals; i++) {
            v[i] *= factor;
        }
    }
    return st;
}

/* The number of redundant sensors: a whole number 1 .. SCENE_MAX_REDUNDANCY. */
static ins_status parse_redundancy(const parse_ctx *c, const key_desc *d, const char *key_path,
                                   yaml_node_t *value)
{
    uint64_t v = 0;
    ins_status st = mc_sk_get_count(c, d, key_path, value, 1u, SCENE_MAX_REDUNDANCY, &v);
    if (st == INS_OK) {
        *(int *)mc_sk_field(c, d) = (int)v;
    }
    return st;
}

/*
 * The keys of imu.gyro and imu.accel, made from the rows of
 * ins_noise_kinds.h: every unit of every kind's quantity
 * ("<quantity>_<suffix>", factor to SI and bound from ins_unit_table.h and
 * the row), filling scene.imu.value[sensor][kind]. The first INS_N_KINDS
 * keys are the kinds' canonical units in kind order (the keys messages
 * list); the other units follow.
 */
typedef struct sensor_keys {
    key_desc keys[SCENE_MAX_KEYS];
    char names[SCENE_MAX_KEYS][SCENE_KEY_BYTES];
    char expected[SCENE_MAX_KEYS][SCENE_LIST_BYTES];
    char map_expected[SCENE_LIST_BYTES + 16]; /* "a mapping of " + the list */
    size_t n;                                 /* keys made */
    size_t n_listed; /* the first n_listed: each kind's canonical key (the ones messages list) */
} sensor_keys;

/* Appends the key of unit u of kind k on sensor s to t. */
static void sensor_key_add(ins_sensor s, size_t k, size_t u, sensor_keys *t)
{
    const ins_kind_sensor *ks = &ins_noise_kinds[k].sensor[s];
    const ins_unit *unit = ins_kind_sensor_unit(ks, u);
    const size_t i = t->n++;
    ins_kind_sensor_key(ks, u, t->names[i], sizeof t->names[i]);
    const ins_noise_kind *row = &ins_noise_kinds[k];
    const value_shape *shape = &value_shapes[row->shape];
    char bound[SCENE_KEY_BYTES];
    snprintf(bound, sizeof bound, "%.6g", ks->max_si / unit->si_per_unit);
    snprintf(t->expected[i], sizeof t->expected[i], shape->fmt, unit->text,
             row->bound_text != NULL ? row->bound_text : bound);
    t->keys[i] = (key_desc){.name = t->names[i],
                            .parse = parse_kind_value,
                            .shape = (int)row->shape,
                            .offset = FIELD(scene.imu.value) +
                                      ((size_t)s * INS_N_KINDS + k) * sizeof(double[3]),
                            .factor = unit->si_per_unit,
                            .max = ks->max_si,
                            .group = ks->quantity,
                            .expected = t->expected[i]};
}

static void sensor_keys_make(ins_sensor s, sensor_keys *t)
{
    char list[SCENE_LIST_BYTES];
    t->n = 0;
    for (size_t k = 0; k < INS_N_KINDS; k++) {
        if (ins_kind_sensor_n_units(&ins_noise_kinds[k].sensor[s]) > 0) {
            sensor_key_add(s, k, 0, t); /* no units: read with another row's key, or none here */
        }
    }
    t->n_listed = t->n;
    for (size_t k = 0; k < INS_N_KINDS; k++) {
        const size_t n_units = ins_kind_sensor_n_units(&ins_noise_kinds[k].sensor[s]);
        for (size_t u = 1; u < n_units; u++) {
            sensor_key_add(s, k, u, t);
        }
    }
    mc_sk_list_keys(t->keys, t->n_listed, list,
                    sizeof list); /* the canonical keys, as messages do */
    snprintf(t->map_expected, sizeof t->map_expected, "a mapping of %s", list);
}

/*
 * A sensor mapping: one quantity in one unit only. Two keys of one group
 * (arw_mdps_rthz and arw_deg_rthr) are an error at the later one's line,
 * naming both.
 */
static ins_status check_one_unit(const parse_ctx *c, const key_desc *d, const char *key_path,
                                 const yaml_node_t *map, const unsigned long *lines,
                                 const unsigned char *bad)
{
    (void)map;
    (void)bad;
    ins_status st = INS_OK;
    for (size_t i = 0; i < d->n_sub; i++) {
        for (size_t j = 0; j < d->n_sub && lines[i] != 0; j++) {
            if (j != i && lines[j] != 0 && lines[j] < lines[i] &&
                strcmp(d->sub[i].group, d->sub[j].group) == 0) {
                char at[MC_SCENE_PATH_BYTES];
                st = mc_sk_fail_at(c, lines[i],
                                   "%s: %s and %s (%s) both give %s (expected one unit per "
                                   "quantity)",
                                   key_path, d->sub[i].name, d->sub[j].name,
                                   mc_sk_line_ref(c, lines[j], at, sizeof at), d->sub[i].group);
                break;
            }
        }
    }
    return st;
}

/*
 * imu.gyro / imu.accel: a scale-factor nonlinearity (ppm of full scale) needs
 * the range of its axis (the full scale); not judged when a value was refused.
 */
/* The sensor of imu.gyro / imu.accel: its row's field is scene.imu.value[sensor]. */
static ins_sensor sensor_of(const key_desc *d)
{
    return (ins_sensor)((d->offset - FIELD(scene.imu.value)) / sizeof(double[INS_N_KINDS][3]));
}

/* A kind with a second value per axis (its row's param_kind, the Gauss–Markov τ) needs that
 * value wherever the kind is on: the generator cannot draw without it. */
static ins_status check_params(const parse_ctx *c, const key_desc *d, const char *key_path,
                               const yaml_node_t *map, const unsigned long *lines,
                               const unsigned char *bad)
{
    const ins_sensor s = sensor_of(d);
    const double(*v)[3] = c->work->scene.imu.value[s];
    static const char axes[3] = {'x', 'y', 'z'};
    for (size_t k = 0; k < INS_N_KINDS; ++k) {
        const ins_kind p = ins_noise_kinds[k].param_kind;
        const char *quantity = ins_noise_kinds[k].sensor[s].quantity;
        if (p == 0 || quantity == NULL || mc_sk_bad_of_group(d, bad, quantity)) {
            continue;
        }
        char param_key[SCENE_KEY_BYTES];
        ins_kind_sensor_key(&ins_noise_kinds[p].sensor[s], 0, param_key, sizeof param_key);
        for (int a = 0; a < 3; ++a) {
            if (v[k][a] != 0.0 && !(v[p][a] > 0.0)) {
                const int j = mc_sk_given_of_group(d, lines, quantity);
                return mc_sk_fail_at(c, j >= 0 ? lines[j] : mc_sk_node_line(map),
                                     "%s.%s: on axis %c without its %s.%s (expected a positive "
                                     "%s on that axis)",
                                     key_path, j >= 0 ? d->sub[j].name : quantity, axes[a],
                                     key_path, param_key, param_key);
            }
        }
    }
    return INS_OK;
}

static ins_status check_sensor(const parse_ctx *c, const key_desc *d, const char *key_path,
                               const yaml_node_t *map, const unsigned long *lines,
                               const unsigned char *bad)
{
    const ins_sensor s = sensor_of(d);
    const double(*v)[3] = c->work->scene.imu.value[s];
    ins_status st = check_one_unit(c, d, key_path, map, lines, bad);
    st = st == INS_OK ? check_params(c, d, key_path, map, lines, bad) : st;
    if (st != INS_OK) {
        return st;
    }
    const ins_kind_sensor *range = &ins_noise_kinds[INS_KIND_RANGE].sensor[s];
    char range_key[SCENE_KEY_BYTES];
    ins_kind_sensor_key(range, 0, range_key, sizeof range_key);
    static const ins_kind nl[2] = {INS_KIND_NONLIN, INS_KIND_NONLIN_FIXED};
    static const char axes[3] = {'x', 'y', 'z'};
    for (int i = 0; i < 2; ++i) {
        const char *quantity = ins_noise_kinds[nl[i]].sensor[s].quantity;
        if (mc_sk_bad_of_group(d, bad, quantity) || mc_sk_bad_of_group(d, bad, range->quantity)) {
            continue;
        }
        for (int a = 0; a < 3; ++a) {
            if (v[nl[i]][a] != 0.0 && !(v[INS_KIND_RANGE][a] > 0.0)) {
                const int j = mc_sk_given_of_group(d, lines, quantity);
                return mc_sk_fail_at(c, j >= 0 ? lines[j] : mc_sk_node_line(map),
                                     "%s.%s: a nonlinearity on axis %c without a range (expected "
                                     "%s.%s, the full scale, on that axis)",
                                     key_path, j >= 0 ? d->sub[j].name : quantity, axes[a],
                                     key_path, range_key);
            }
        }
    }
    return INS_OK;
}

/* imu.gyro / imu.accel: a mapping walked against the keys of the kinds. */
static ins_status parse_sensor(const parse_ctx *c, const key_desc *d, const char *key_path,
                               yaml_node_t *value)
{
    const ins_sensor s = sensor_of(d);
    sensor_keys *t = malloc(sizeof *t);
    if (t == NULL) {
        return mc_sk_fail_nomem(c);
    }
    sensor_keys_make(s, t);
    key_desc m = *d;
    m.sub = t->keys;
    m.n_sub = t->n;
    m.n_listed = t->n_listed;
    m.check = check_sensor;
    m.expected = t->map_expected;
    ins_status st = mc_sk_walk_map(c, &m, key_path, value);
    free(t);
    return st;
}

/* The mapping node of key d walked against the keys sub[0..n_sub) (an imported file's or an
 * import key's own), then check. */
static ins_status walk_keys(const parse_ctx *c, const key_desc *d, const char *key_path,
                            yaml_node_t *node, const key_desc *sub, size_t n_sub, check_fn check)
{
    key_desc m = *d;
    m.sub = sub;
    m.n_sub = n_sub;
    m.check = check;
    return mc_sk_walk_map(c, &m, key_path, node);
}

/* ---- Kalibr's imu.yaml (imu.kalibr) ----------------------------------- */

/* Where each Kalibr density goes: sensor, kind (the same value on all three axes). */
static const int kalibr_target[4][2] = {{INS_SENSOR_ACCEL, INS_KIND_WHITE},
                                        {INS_SENSOR_ACCEL, INS_KIND_RRW},
                                        {INS_SENSOR_GYRO, INS_KIND_WHITE},
                                        {INS_SENSOR_GYRO, INS_KIND_RRW}};

/*
 * A value of an imported file (Kalibr, imu_utils) in SI: a number of mc_sk_get_signed, positive
 * (positive 1) or not negative (0), at most max (the bound of the noise kind it goes to, as the
 * key itself has no d->max), into d's field.
 */
static ins_status parse_si_at_most(const parse_ctx *c, const key_desc *d, const char *key_path,
                                   yaml_node_t *value, int positive, double max)
{
    double x = 0.0;
    ins_status st = mc_sk_get_signed(c, d, key_path, value, positive, &x);
    if (st == INS_OK && x > max) {
        st = mc_sk_fail_at(c, mc_sk_node_line(value),
                           "%s: %s is above the physical bound %.6g (expected %s)", key_path,
                           mc_sk_scalar_text(value), max, d->expected);
    }
    if (st == INS_OK) {
        *(double *)mc_sk_field(c, d) = x;
    }
    return st;
}

/* A Kalibr density: a non-negative number of SI, at most its row's bound. */
static ins_status parse_kalibr_value(const parse_ctx *c, const key_desc *d, const char *key_path,
                                     yaml_node_t *value)
{
    const size_t i = (d->offset - offsetof(scene_work, kalibr)) / sizeof(double);
    const double max = ins_noise_kinds[kalibr_target[i][1]].sensor[kalibr_target[i][0]].max_si;
    return parse_si_at_most(c, d, key_path, value, 0, max);
}

/* update_rate: read and checked (a positive number of Hz), not used. */
static ins_status parse_kalibr_rate(const parse_ctx *c, const key_desc *d, const char *key_path,
                                    yaml_node_t *value)
{
    double x = 0.0;
    return mc_sk_get_signed(c, d, key_path, value, 1, &x);
}

/* rostopic: any one-line text, not used. */
static ins_status parse_kalibr_topic(const parse_ctx *c, const key_desc *d, const char *key_path,
                                     yaml_node_t *value)
{
    const char *s = NULL;
    return mc_sk_get_text(c, d, key_path, value, MC_SCENE_PATH_BYTES, &s);
}

/* The first n keys of the section d are required: a message per missing one. */
static ins_status require_first(const parse_ctx *c, const key_desc *d, const char *key_path,
                                const yaml_node_t *map, const unsigned long *lines, size_t n)
{
    ins_status st = INS_OK;
    for (size_t i = 0; i < n; i++) {
        if (lines[i] == 0) {
            st = mc_sk_fail_at(c, mc_sk_node_line(map), "%s: missing key '%s' (expected %s)",
                               key_path, d->sub[i].name, d->sub[i].expected);
        }
    }
    return st;
}

/* The four densities are required. */
static ins_status check_kalibr(const parse_ctx *c, const key_desc *d, const char *key_path,
                               const yaml_node_t *map, const unsigned long *lines,
                               const unsigned char *bad)
{
    (void)bad;
    snprintf(c->work->scene.kalibr_path, sizeof c->work->scene.kalibr_path, "%s", c->path);
    return require_first(c, d, key_path, map, lines, 4);
}

#define KALIBR_FIELD(i) (offsetof(scene_work, kalibr) + (i) * sizeof(double))
/* A Kalibr density: key, its slot in scene_work.kalibr (kalibr_target), the message. */
#define KALIBR_KEY(key, i, text)                                                                   \
    {                                                                                              \
        .name = key, .parse = parse_kalibr_value, .offset = KALIBR_FIELD(i), .expected = text      \
    }

/* Kalibr's keys (github.com/ethz-asl/kalibr, wiki "IMU Noise Model"), in SI. */
static const key_desc kalibr_keys[] = {
    KALIBR_KEY("accelerometer_noise_density", 0,
               "a non-negative number of m/s^2/rtHz (the VRW density)"),
    KALIBR_KEY("accelerometer_random_walk", 1,
               "a non-negative number of m/s^3/rtHz (the bias random walk)"),
    KALIBR_KEY("gyroscope_noise_density", 2,
               "a non-negative number of rad/s/rtHz (the ARW density)"),
    KALIBR_KEY("gyroscope_random_walk", 3,
               "a non-negative number of rad/s^2/rtHz (the bias random walk)"),
    {.name = "update_rate",
     .parse = parse_kalibr_rate,
     .expected = "a positive number of Hz (read, not used)"},
    {.name = "rostopic", .parse = parse_kalibr_topic, .expected = "a one-line text (not used)"},
};

static ins_status kalibr_section(const parse_ctx *c, const key_desc *d, const char *key_path,
                                 yaml_node_t *root)
{
    return walk_keys(c, d, key_path, root, kalibr_keys, COUNT(kalibr_keys), check_kalibr);
}

static ins_status parse_kalibr(const parse_ctx *c, const key_desc *d, const char *key_path,
                               yaml_node_t *value)
{
    return mc_sk_parse_included(c, d, key_path, value, kalibr_section, "Kalibr file");
}

/* ---- imu_utils' imu_param.yaml (imu.imu_utils) ------------------------ */

/* imu_utils' slots of an axis map: 0 avg-axis, 1..3 x..z-axis; q 0 *_n, 1 *_w. */
#define IU_FIELD(s, slot, q) FIELD(imu_utils[s][slot][q])

/* *_n: a positive number (the per-sample σ of the white term); *_w: a non-negative σ_BIS
 * at most the bias instability's bound. */
static ins_status parse_iu_value(const parse_ctx *c, const key_desc *d, const char *key_path,
                                 yaml_node_t *value)
{
    const size_t i = (d->offset - IU_FIELD(0, 0, 0)) / sizeof(double);
    const int q = (int)(i % 2);
    const ins_sensor s = (ins_sensor)(i / 8);
    const double max = ins_noise_kinds[INS_KIND_BIS].sensor[s].max_si;
    return parse_si_at_most(c, d, key_path, value, q == 0, q == 1 ? max : INFINITY);
}

/* Both values of an axis are required. */
static ins_status check_iu_axis(const parse_ctx *c, const key_desc *d, const char *key_path,
                                const yaml_node_t *map, const unsigned long *lines,
                                const unsigned char *bad)
{
    (void)bad;
    return require_first(c, d, key_path, map, lines, 2);
}

#define IU_GYR_N "a positive number of rad/s (gyr_n: the white density times sqrt(rate_hz))"
#define IU_GYR_W "a non-negative number of rad/s (gyr_w: the bias instability floor sigma_BIS)"
#define IU_ACC_N "a positive number of m/s^2 (acc_n: the white density times sqrt(rate_hz))"
#define IU_ACC_W "a non-negative number of m/s^2 (acc_w: the bias instability floor sigma_BIS)"
#define IU_LEAF(key, s, slot, q, text)                                                             \
    {                                                                                              \
        .name = key, .parse = parse_iu_value, .offset = IU_FIELD(s, slot, q), .expected = text     \
    }
#define IU_AXIS(s, slot, n, w, tn, tw)                                                             \
    {                                                                                              \
        IU_LEAF(n, s, slot, 0, tn), IU_LEAF(w, s, slot, 1, tw)                                     \
    }
/* The two values of each slot, per sensor (imu_utils' src/imu_an.cpp writeYAML). */
static const key_desc iu_axis_keys[INS_N_SENSORS][4][2] = {
    [INS_SENSOR_GYRO] = {IU_AXIS(INS_SENSOR_GYRO, 0, "gyr_n", "gyr_w", IU_GYR_N, IU_GYR_W),
                         IU_AXIS(INS_SENSOR_GYRO, 1, "gyr_n", "gyr_w", IU_GYR_N, IU_GYR_W),
                         IU_AXIS(INS_SENSOR_GYRO, 2, "gyr_n", "gyr_w", IU_GYR_N, IU_GYR_W),
                         IU_AXIS(INS_SENSOR_GYRO, 3, "gyr_n", "gyr_w", IU_GYR_N, IU_GYR_W)},
    [INS_SENSOR_ACCEL] = {IU_AXIS(INS_SENSOR_ACCEL, 0, "acc_n", "acc_w", IU_ACC_N, IU_ACC_W),
                          IU_AXIS(INS_SENSOR_ACCEL, 1, "acc_n", "acc_w", IU_ACC_N, IU_ACC_W),
                          IU_AXIS(INS_SENSOR_ACCEL, 2, "acc_n", "acc_w", IU_ACC_N, IU_ACC_W),
                          IU_AXIS(INS_SENSOR_ACCEL, 3, "acc_n", "acc_w", IU_ACC_N, IU_ACC_W)},
};

/* unit: what imu_utils writes for the sensor (" rad/s", " m/s^2"), blanks aside. */
static ins_status parse_iu_unit(const parse_ctx *c, const key_desc *d, const char *key_path,
                                yaml_node_t *value)
{
    const char *s = NULL;
    ins_status st = mc_sk_get_text(c, d, key_path, value, MC_SCENE_NAME_BYTES, &s);
    if (st != INS_OK) {
        return st;
    }
    while (*s == ' ') {
        s++;
    }
    const char *want = d->offset == IU_FIELD(INS_SENSOR_GYRO, 0, 0) ? "rad/s" : "m/s^2";
    if (strcmp(s, want) != 0) {
        return mc_sk_fail_at(c, mc_sk_node_line(value),
                             "%s: '%s' is not imu_utils' unit (expected %s)", key_path, s,
                             d->expected);
    }
    return INS_OK;
}

/* A sensor's axes: each its own values where given, else avg-axis's. */
static ins_status check_iu_sensor(const parse_ctx *c, const key_desc *d, const char *key_path,
                                  const yaml_node_t *map, const unsigned long *lines,
                                  const unsigned char *bad)
{
    const ins_sensor s =
        (ins_sensor)((d->sub[0].offset - IU_FIELD(0, 0, 0)) / sizeof(double[4][2]));
    double(*v)[2] = c->work->imu_utils[s];
    for (int slot = 1; slot <= 3; slot++) {
        if (lines[1 + slot] != 0 || bad[1 + slot] || bad[1]) {
            continue;
        }
        if (lines[1] == 0) {
            return mc_sk_fail_at(c, mc_sk_node_line(map),
                                 "%s: missing key '%s' (expected %s or avg-axis)", key_path,
                                 d->sub[1 + slot].name, d->sub[1 + slot].name);
        }
        v[slot][0] = v[0][0];
        v[slot][1] = v[0][1];
    }
    return INS_OK;
}

#define IU_SLOT(key, s, slot, text)                                                                \
    {                                                                                              \
        .name = key, .parse = mc_sk_parse_map, .sub = iu_axis_keys[s][slot], .n_sub = 2,           \
        .check = check_iu_axis, .expected = text                                                   \
    }
#define IU_SENSOR(s, unit, n, w)                                                                   \
    {                                                                                              \
        {.name = "unit",                                                                           \
         .parse = parse_iu_unit,                                                                   \
         .offset = IU_FIELD(s, 0, 0),                                                              \
         .expected = "\"" unit "\""},                                                              \
            IU_SLOT("avg-axis", s, 0, "the mean of the axes: {" n ", " w "}"),                     \
            IU_SLOT("x-axis", s, 1, "{" n ", " w "}"), IU_SLOT("y-axis", s, 2, "{" n ", " w "}"),  \
            IU_SLOT("z-axis", s, 3, "{" n ", " w "}"),                                             \
    }
static const key_desc iu_sensor_keys[INS_N_SENSORS][5] = {
    [INS_SENSOR_GYRO] = IU_SENSOR(INS_SENSOR_GYRO, " rad/s", "gyr_n", "gyr_w"),
    [INS_SENSOR_ACCEL] = IU_SENSOR(INS_SENSOR_ACCEL, " m/s^2", "acc_n", "acc_w"),
};

/* type: IMU, as imu_utils writes it. */
static ins_status parse_iu_type(const parse_ctx *c, const key_desc *d, const char *key_path,
                                yaml_node_t *value)
{
    const char *s = NULL;
    ins_status st = mc_sk_get_text(c, d, key_path, value, MC_SCENE_NAME_BYTES, &s);
    if (st == INS_OK && strcmp(s, "IMU") != 0) {
        st = mc_sk_fail_at(c, mc_sk_node_line(value),
                           "%s: '%s' is not imu_utils' type (expected %s)", key_path, s,
                           d->expected);
    }
    return st;
}

/* name: any one-line text, not used. */
static ins_status parse_iu_name(const parse_ctx *c, const key_desc *d, const char *key_path,
                                yaml_node_t *value)
{
    const char *s = NULL;
    return mc_sk_get_text(c, d, key_path, value, MC_SCENE_PATH_BYTES, &s);
}

/* Both sensors are required: a file without them is not imu_utils'. */
static ins_status check_iu_file(const parse_ctx *c, const key_desc *d, const char *key_path,
                                const yaml_node_t *map, const unsigned long *lines,
                                const unsigned char *bad)
{
    (void)bad;
    ins_status st = INS_OK;
    for (size_t i = 2; i < 4; i++) {
        if (lines[i] == 0) {
            st = mc_sk_fail_at(c, mc_sk_node_line(map),
                               "%s: missing key '%s' (expected %s; not an imu_utils "
                               "imu_param.yaml?)",
                               key_path, d->sub[i].name, d->sub[i].expected);
        }
    }
    return st;
}

static const key_desc iu_file_keys[] = {
    {.name = "type", .parse = parse_iu_type, .expected = "IMU"},
    {.name = "name", .parse = parse_iu_name, .expected = "a one-line text (not used)"},
    {.name = "Gyr",
     .parse = mc_sk_parse_map,
     .sub = iu_sensor_keys[INS_SENSOR_GYRO],
     .n_sub = 5,
     .check = check_iu_sensor,
     .expected = "the gyro: unit, avg-axis, x-axis, y-axis, z-axis (gyr_n, gyr_w)"},
    {.name = "Acc",
     .parse = mc_sk_parse_map,
     .sub = iu_sensor_keys[INS_SENSOR_ACCEL],
     .n_sub = 5,
     .check = check_iu_sensor,
     .expected = "the accelerometer: unit, avg-axis, x-axis, y-axis, z-axis (acc_n, acc_w)"},
};

static ins_status iu_file_section(const parse_ctx *c, const key_desc *d, const char *key_path,
                                  yaml_node_t *root)
{
    return walk_keys(c, d, key_path, root, iu_file_keys, COUNT(iu_file_keys), check_iu_file);
}

static ins_status parse_iu_file(const parse_ctx *c, const key_desc *d, const char *key_path,
                                yaml_node_t *value)
{
    return mc_sk_parse_included(c, d, key_path, value, iu_file_section, "imu_utils file");
}

/* The file and its rate are required (the file does not carry the rate its *_n needs). */
static ins_status check_iu(const parse_ctx *c, const key_desc *d, const char *key_path,
                           const yaml_node_t *map, const unsigned long *lines,
                           const unsigned char *bad)
{
    (void)bad;
    return require_first(c, d, key_path, map, lines, 2);
}

static const key_desc iu_keys[] = {
    {.name = "file",
     .parse = parse_iu_file,
     .expected = "the path of an imu_utils <name>_imu_param.yaml (Gyr, Acc: avg-axis, x-axis, "
                 "y-axis, z-axis with gyr_n, gyr_w / acc_n, acc_w)"},
    VALUE_KEY("rate_hz", mc_sk_parse_positive, imu_utils_rate_hz,
              "a positive number of Hz: the rate of the log imu_utils analysed (its *_n are "
              "per-sample)"),
};

static ins_status imu_utils_section(const parse_ctx *c, const key_desc *d, const char *key_path,
                                    yaml_node_t *value)
{
    return walk_keys(c, d, key_path, value, iu_keys, COUNT(iu_keys), check_iu);
}

/* Line of the first key of quantity q in the mapping under key `sensor` of map, or 0. */
static unsigned long quantity_line(const parse_ctx *c, const yaml_node_t *map, const char *sensor,
                                   const char *q)
{
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top;
         p++) {
        yaml_node_t *key = yaml_document_get_node(c->doc, p->key);
        yaml_node_t *v = yaml_document_get_node(c->doc, p->value);
        if (key->type != YAML_SCALAR_NODE || strcmp(mc_sk_scalar_text(key), sensor) != 0 ||
            v->type != YAML_MAPPING_NODE) {
            continue;
        }
        for (yaml_node_pair_t *r = v->data.mapping.pairs.start; r < v->data.mapping.pairs.top;
             r++) {
            yaml_node_t *k = yaml_document_get_node(c->doc, r->key);
            size_t n = strlen(q);
            if (k->type == YAML_SCALAR_NODE && strncmp(mc_sk_scalar_text(k), q, n) == 0 &&
                mc_sk_scalar_text(k)[n] == '_') {
                return mc_sk_node_line(k);
            }
        }
    }
    return 0;
}

/*
 * imu.imu_utils: per sensor and axis *_n/√rate_hz is the white density, *_w the bias
 * instability's value σ_BIS (ins_noise_kinds: the value of INS_KIND_BIS is the floor,
 * 0.664 B); a kind given by imu.gyro / imu.accel or kalibr too is an error.
 */
static ins_status merge_imu_utils(const parse_ctx *c, const yaml_node_t *map, const char *key_path,
                                  unsigned long iline, unsigned long kline)
{
    static const ins_kind kinds[2] = {INS_KIND_WHITE, INS_KIND_BIS};
    const double sqrt_rate = sqrt(c->work->imu_utils_rate_hz);
    char at[MC_SCENE_PATH_BYTES];
    for (int s = 0; s < INS_N_SENSORS; s++) {
        for (int q = 0; q < 2; q++) {
            const ins_kind_sensor *ks = &ins_noise_kinds[kinds[q]].sensor[s];
            const unsigned long qline =
                quantity_line(c, map, ins_sensor_name((ins_sensor)s), ks->quantity);
            const unsigned long other = qline != 0 ? qline : q == 0 ? kline : 0;
            if (other != 0) {
                /* imu.gyro: arw ..., or imu.kalibr: gyro arw ... */
                return mc_sk_fail_at(
                    c, other,
                    "%s.%s: %s%s%s is given by %s.imu_utils too (%s) (expected each "
                    "quantity once)",
                    key_path, qline != 0 ? ins_sensor_name((ins_sensor)s) : "kalibr",
                    qline != 0 ? "" : ins_sensor_name((ins_sensor)s), qline != 0 ? "" : " ",
                    ks->quantity, key_path, mc_sk_line_ref(c, iline, at, sizeof at));
            }
            for (int a = 0; a < 3; a++) {
                const double raw = c->work->imu_utils[s][1 + a][q];
                const double x = q == 0 ? raw / sqrt_rate : raw;
                const char axis = "xyz"[a];
                if (x > ks->max_si) {
                    return mc_sk_fail_at(c, iline,
                                         "%s.imu_utils: %s %s on axis %c is %.6g SI, above the "
                                         "physical bound %.6g (expected a real IMU's)",
                                         key_path, ins_sensor_name((ins_sensor)s), ks->quantity,
                                         axis, x, ks->max_si);
                }
                c->work->scene.imu.value[s][kinds[q]][a] = x;
            }
        }
    }
    return INS_OK;
}

/*
 * imu: the Kalibr densities go to their kinds on all three axes; a kind
 * given both by kalibr and by imu.gyro / imu.accel is an error; then imu_utils'.
 */
static ins_status check_imu(const parse_ctx *c, const key_desc *d, const char *key_path,
                            const yaml_node_t *map, const unsigned long *lines,
                            const unsigned char *bad)
{
    snprintf(c->work->scene.imu_path, sizeof c->work->scene.imu_path, "%s", c->path);
    const unsigned long kline = mc_sk_line_of(d, lines, "kalibr");
    const unsigned long iline = mc_sk_line_of(d, lines, "imu_utils");
    if (iline != 0 && !mc_sk_bad_of(d, bad, "imu_utils")) {
        ins_status ist = merge_imu_utils(c, map, key_path, iline, kline);
        if (ist != INS_OK) {
            return ist;
        }
    }
    if (kline == 0 || mc_sk_bad_of(d, bad, "kalibr")) {
        return INS_OK;
    }
    ins_status st = INS_OK;
    for (int i = 0; i < 4; i++) {
        const ins_sensor sn = (ins_sensor)kalibr_target[i][0];
        const ins_kind_sensor *ks = &ins_noise_kinds[kalibr_target[i][1]].sensor[sn];
        const unsigned long qline = quantity_line(c, map, ins_sensor_name(sn), ks->quantity);
        if (qline != 0) {
            char at[MC_SCENE_PATH_BYTES];
            st = mc_sk_fail_at(c, qline,
                               "%s.%s: %s is given by %s.kalibr too (%s) (expected each "
                               "quantity once)",
                               key_path, ins_sensor_name(sn), ks->quantity, key_path,
                               mc_sk_line_ref(c, kline, at, sizeof at));
            continue;
        }
        for (int a = 0; a < 3; a++) {
            c->work->scene.imu.value[sn][kalibr_target[i][1]][a] = c->work->kalibr[i];
        }
    }
    return st;
}

static const key_desc imu_keys[] = {
    {.name = "gyro", .parse = parse_sensor, .offset = FIELD(scene.imu.value[INS_SENSOR_GYRO])},
    {.name = "accel", .parse = parse_sensor, .offset = FIELD(scene.imu.value[INS_SENSOR_ACCEL])},
    VALUE_KEY("redundancy", parse_redundancy, scene.imu.redundancy,
              "a whole number of identical sensors averaged, 1 to 1000"),
    VALUE_KEY("delta_temp_k", mc_sk_parse_real, scene.imu.delta_temp_k,
              "a finite number of kelvin (temperature change over the trajectory)"),
    {.name = "kalibr",
     .parse = parse_kalibr,
     .expected = "a Kalibr imu.yaml (accelerometer_noise_density, accelerometer_random_walk, "
                 "gyroscope_noise_density, gyroscope_random_walk, update_rate, rostopic)"},
    {.name = "imu_utils",
     .parse = imu_utils_section,
     .expected = "{file: an imu_utils <name>_imu_param.yaml, rate_hz: the log's rate in Hz}"},
};

_Static_assert(COUNT(imu_keys) <= SCENE_MAX_KEYS, "raise SCENE_MAX_KEYS");

const mc_sk_section mc_sk_imu = {imu_keys, COUNT(imu_keys), check_imu, "IMU file", NULL};
