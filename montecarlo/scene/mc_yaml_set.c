/* mc_yaml_set.c - a `--set KEY=VALUE` override grafted into a libyaml document (mc_yaml_set.h). */
#include "mc_yaml_set.h"

#include <stdio.h>
#include <string.h>

int mc_yaml_set_check_key(const char *key, size_t len)
{
    int in_name = 0;
    for (size_t i = 0; i < len; i++) {
        const char ch = key[i];
        const int name_char = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
                              (ch >= '0' && ch <= '9') || ch == '_';
        if (ch == '.' && in_name) {
            in_name = 0;
        } else if (name_char) {
            in_name = 1;
        } else {
            return 0;
        }
    }
    return in_name;
}

/*
 * Node id's marks: at line, spanning span bytes of the override's text (ids
 * stay valid when the node array grows). The span is the source node's, so
 * that a reader judging a scalar by its marks (a tag or an anchor makes the
 * span longer than the value) sees what the text held.
 */
static void mark_span(yaml_document_t *doc, int id, unsigned long line, size_t start, size_t end)
{
    yaml_node_t *n = yaml_document_get_node(doc, id);
    n->start_mark.line = line;
    n->end_mark.line = line;
    n->start_mark.index = start;
    n->end_mark.index = end;
}

/* A node made here (a key, a mapping): marked at line, its span its own text's. */
static void mark(yaml_document_t *doc, int id, unsigned long line)
{
    const yaml_node_t *n = yaml_document_get_node(doc, id);
    mark_span(doc, id, line, 0, n->type == YAML_SCALAR_NODE ? n->data.scalar.length : 0);
}

static int node_id(const yaml_document_t *doc, const yaml_node_t *n)
{
    return (int)(n - doc->nodes.start) + 1;
}

/* Copies node id of src (recursively) into dst; the new id, or 0 when out of memory. */
static int copy_node(yaml_document_t *dst, yaml_document_t *src, int id, unsigned long line)
{
    const yaml_node_t *n = yaml_document_get_node(src, id);
    int out = 0;
    switch (n->type) {
    case YAML_SCALAR_NODE:
        out = yaml_document_add_scalar(dst, n->tag, n->data.scalar.value,
                                       (int)n->data.scalar.length, n->data.scalar.style);
        break;
    case YAML_SEQUENCE_NODE:
        out = yaml_document_add_sequence(dst, n->tag, n->data.sequence.style);
        for (int k = 0; out != 0 && n->data.sequence.items.start + k < n->data.sequence.items.top;
             k++) {
            int item = copy_node(dst, src, n->data.sequence.items.start[k], line);
            if (item == 0 || !yaml_document_append_sequence_item(dst, out, item)) {
                return 0;
            }
        }
        break;
    case YAML_MAPPING_NODE:
        out = yaml_document_add_mapping(dst, n->tag, n->data.mapping.style);
        for (int k = 0; out != 0 && n->data.mapping.pairs.start + k < n->data.mapping.pairs.top;
             k++) {
            const yaml_node_pair_t p = n->data.mapping.pairs.start[k];
            int kid = copy_node(dst, src, p.key, line);
            int vid = kid != 0 ? copy_node(dst, src, p.value, line) : 0;
            if (vid == 0 || !yaml_document_append_mapping_pair(dst, out, kid, vid)) {
                return 0;
            }
        }
        break;
    default:
        break;
    }
    if (out != 0) {
        mark_span(dst, out, line, n->start_mark.index, n->end_mark.index);
    }
    return out;
}

/* The value text parsed into doc; its new node id, 0 (why set) or -1 (out of memory). */
static int graft_value(yaml_document_t *doc, const char *value, unsigned long line, char *why,
                       size_t why_size)
{
    yaml_parser_t parser;
    if (!yaml_parser_initialize(&parser)) {
        return -1;
    }
    yaml_parser_set_input_string(&parser, (const unsigned char *)value, strlen(value));
    yaml_document_t v;
    int id = 0;
    if (!yaml_parser_load(&parser, &v)) {
        snprintf(why, why_size, "the value is not YAML (%s)",
                 parser.problem != NULL ? parser.problem : "syntax error");
    } else {
        if (yaml_document_get_root_node(&v) == NULL) {
            snprintf(why, why_size, "empty value");
        } else if ((id = copy_node(doc, &v, 1, line)) == 0) {
            id = -1;
        }
        yaml_document_delete(&v);
    }
    yaml_parser_delete(&parser);
    return id;
}

/* The pair of mapping map whose key is the text name (n bytes), or NULL. */
static yaml_node_pair_t *find_pair(yaml_document_t *doc, yaml_node_t *map, const char *name,
                                   size_t n)
{
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top;
         p++) {
        const yaml_node_t *k = yaml_document_get_node(doc, p->key);
        if (k != NULL && k->type == YAML_SCALAR_NODE && k->data.scalar.length == n &&
            memcmp(k->data.scalar.value, name, n) == 0) {
            return p;
        }
    }
    return NULL;
}

static int is_null(const yaml_node_t *n)
{
    if (n->type != YAML_SCALAR_NODE || n->data.scalar.style != YAML_PLAIN_SCALAR_STYLE) {
        return 0;
    }
    const char *s = (const char *)n->data.scalar.value;
    return n->data.scalar.length == 0 || strcmp(s, "~") == 0 || strcmp(s, "null") == 0 ||
           strcmp(s, "Null") == 0 || strcmp(s, "NULL") == 0;
}

/* Adds name (n bytes) -> value id to mapping map_id; 1, or 0 when out of memory. */
static int add_pair(yaml_document_t *doc, int map_id, const char *name, size_t n, int value_id,
                    unsigned long line)
{
    int kid = yaml_document_add_scalar(doc, NULL, (const yaml_char_t *)name, (int)n,
                                       YAML_PLAIN_SCALAR_STYLE);
    if (kid == 0) {
        return 0;
    }
    mark(doc, kid, line);
    return yaml_document_append_mapping_pair(doc, map_id, kid, value_id);
}

/* The mapping under name in map_id, created when absent or null: its id, 0 (why), -1 (nomem). */
static int child_map(yaml_document_t *doc, int map_id, const char *name, size_t n,
                     unsigned long line, mc_yaml_set_result *res, char *why, size_t why_size)
{
    yaml_node_pair_t *p = find_pair(doc, yaml_document_get_node(doc, map_id), name, n);
    const yaml_node_t *v = p != NULL ? yaml_document_get_node(doc, p->value) : NULL;
    if (v != NULL && v->type == YAML_MAPPING_NODE) {
        return p->value;
    }
    if (v != NULL && v->type == YAML_SCALAR_NODE && !is_null(v)) {
        *res = MC_YAML_SET_DEFERRED;
        return 0;
    }
    if (v != NULL && v->type != YAML_SCALAR_NODE) {
        snprintf(why, why_size, "'%.*s' holds a list (expected a section of keys)", (int)n, name);
        *res = MC_YAML_SET_BAD;
        return 0;
    }
    const int key_of_p = p != NULL ? p->key : 0; /* p moves when the pair array grows */
    int m = yaml_document_add_mapping(doc, NULL, YAML_BLOCK_MAPPING_STYLE);
    if (m == 0) {
        return -1;
    }
    mark(doc, m, line);
    if (key_of_p != 0) { /* a null value: the new mapping takes its place */
        p = find_pair(doc, yaml_document_get_node(doc, map_id), name, n);
        p->value = m;
        return m;
    }
    return add_pair(doc, map_id, name, n, m, line) ? m : -1;
}

mc_yaml_set_result mc_yaml_set(yaml_document_t *doc, const char *key, size_t len, const char *value,
                               unsigned long mark_line, char *why, size_t why_size)
{
    yaml_node_t *root = yaml_document_get_root_node(doc);
    if (root == NULL || root->type != YAML_MAPPING_NODE) {
        snprintf(why, why_size, "the file holds no mapping of keys to set it in");
        return MC_YAML_SET_BAD;
    }
    int map_id = node_id(doc, root);
    const char *name = key, *end = key + len;
    const char *dot = memchr(name, '.', (size_t)(end - name));
    mc_yaml_set_result res = MC_YAML_SET_APPLIED;
    while (dot != NULL) {
        map_id = child_map(doc, map_id, name, (size_t)(dot - name), mark_line, &res, why, why_size);
        if (map_id <= 0) {
            return map_id < 0 ? MC_YAML_SET_NOMEM : res;
        }
        name = dot + 1;
        dot = memchr(name, '.', (size_t)(end - name));
    }
    const int vid = graft_value(doc, value, mark_line, why, why_size);
    if (vid <= 0) {
        return vid < 0 ? MC_YAML_SET_NOMEM : MC_YAML_SET_BAD;
    }
    const size_t n = (size_t)(end - name);
    yaml_node_pair_t *p = find_pair(doc, yaml_document_get_node(doc, map_id), name, n);
    if (p != NULL) {
        p->value = vid;
        mark(doc, p->key, mark_line);
        return MC_YAML_SET_APPLIED;
    }
    return add_pair(doc, map_id, name, n, vid, mark_line) ? MC_YAML_SET_APPLIED : MC_YAML_SET_NOMEM;
}
