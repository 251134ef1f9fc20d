/* mc_runinfo.c - a run directory described in words (see mc_runinfo.h). */
#include "mc_runinfo.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ins_infile.h"

/* Longest IMU line of a title (bytes): a longer list of terms is cut after a whole term,
 * so the line stays inside a figure 800 px wide. */
#define TITLE_IMU_BYTES 84

/* Most bytes of run.json and of a scene file read. */
#define RUNINFO_READ_BYTES 65536

/* Up to RUNINFO_READ_BYTES of path, NUL-terminated; NULL when it cannot be read. */
static char *read_text(const char *path)
{
    FILE *f = NULL;
    if (ins_infile_open(path, "file", 0, &f, NULL, NULL) != INS_OK) {
        return NULL;
    }
    char *buf = malloc(RUNINFO_READ_BYTES + 1);
    if (buf != NULL) {
        buf[fread(buf, 1, RUNINFO_READ_BYTES, f)] = '\0';
    }
    fclose(f);
    return buf;
}

/* Where the value of "key" begins in json (after `"key": `); NULL when absent. */
static const char *value_at(const char *json, const char *key)
{
    char pat[128];
    snprintf(pat, sizeof pat, "\"%s\": ", key);
    const char *p = strstr(json, pat);
    return p != NULL ? p + strlen(pat) : NULL;
}

/* The JSON string starting at p (at its opening quote) into out, escapes undone (\" \\ \n
 * \u00XX); returns where it ends (after the closing quote), or NULL when p is no string. */
static const char *string_at(const char *p, char *out, size_t size)
{
    size_t n = 0;
    if (p == NULL || *p != '"') {
        out[0] = '\0';
        return NULL;
    }
    for (++p; *p != '\0' && *p != '"'; ++p) {
        char ch = *p;
        if (p[0] == '\\' && p[1] == 'u' && strlen(p) >= 6) {
            ch = (char)strtol((char[]){p[4], p[5], '\0'}, NULL, 16);
            p += 5;
        } else if (p[0] == '\\' && p[1] != '\0') {
            ++p;
            ch = *p == 'n' ? ' ' : *p;
        }
        if (n + 1 < size) {
            out[n++] = ch;
        }
    }
    out[n] = '\0';
    return *p == '"' ? p + 1 : NULL;
}

/* The string value of the first of keys (NULL-terminated) present in json into out. */
static void string_of(const char *json, const char *const *keys, char *out, size_t size)
{
    out[0] = '\0';
    for (; *keys != NULL && out[0] == '\0'; ++keys) {
        string_at(value_at(json, *keys), out, size);
    }
}

/* The number value of key as written (digits, sign, point, exponent) into out; "" absent. */
static void number_of(const char *json, const char *key, char *out, size_t size)
{
    const char *p = value_at(json, key);
    const size_t w = p != NULL ? strspn(p, "0123456789+-.eE") : 0;
    snprintf(out, size, "%.*s", (int)w, p != NULL ? p : "");
}

/* Append text to out (size bytes), truncating. */
static void append(char *out, size_t size, const char *text)
{
    const size_t len = strlen(out);
    snprintf(out + len, size - len, "%s", text);
}

/* The strings of a JSON list of strings at p ("[" ...) joined by sep into out. */
static void string_list(const char *p, const char *sep, char *out, size_t size)
{
    out[0] = '\0';
    if (p == NULL || *p != '[') {
        return;
    }
    char item[MC_RUNINFO_TEXT_BYTES];
    for (++p; p != NULL;) {
        p += strspn(p, " ,\n");
        if (*p != '"') {
            break; /* the closing ] */
        }
        p = string_at(p, item, sizeof item);
        append(out, size, out[0] ? sep : "");
        append(out, size, item);
    }
}

/* "versions": {"strapsim": "0.1.0", "libyaml": ...} as "strapsim 0.1.0, libyaml ...". */
static void versions_of(const char *json, char *out, size_t size)
{
    out[0] = '\0';
    const char *p = value_at(json, "versions");
    const char *end = p != NULL ? strchr(p, '}') : NULL;
    char key[64], val[128], pair[200];
    while (p != NULL && end != NULL && (p = strchr(p, '"')) != NULL && p < end) {
        p = string_at(p, key, sizeof key);
        if (p == NULL || strncmp(p, ": ", 2) != 0) {
            break;
        }
        p += 2;
        if (*p == '"') {
            p = string_at(p, val, sizeof val);
            snprintf(pair, sizeof pair, "%s%s %s", out[0] ? ", " : "", key, val);
            append(out, size, pair);
        }
    }
}

/* One sensor's terms of run.json's "imu" ({"arw_mdps_rthz": {"value": [5, 5, 5], ...}}) as
 * "gyro arw_mdps_rthz=5, bis_dph=5" into out (appended); the values as a list when they
 * differ between the axes. */
static void sensor_terms(const char *imu, const char *sensor, char *out, size_t size)
{
    char pat[32], key[64], text[200];
    snprintf(pat, sizeof pat, "\"%s\": {", sensor);
    const char *p = strstr(imu, pat);
    if (p == NULL || p[strlen(pat)] == '}') {
        return;
    }
    p += strlen(pat);
    const char *end = strstr(p, "}}");
    int first = 1;
    while (end != NULL && p < end && (p = strchr(p, '"')) != NULL && p < end) {
        p = string_at(p, key, sizeof key);
        const char *v = p != NULL ? strstr(p, "\"value\": [") : NULL;
        if (v == NULL) {
            break;
        }
        v += strlen("\"value\": [");
        const size_t w = strcspn(v, "]");
        const size_t w0 = strcspn(v, ",]");
        int same = 1;
        for (const char *q = v + w0; q < v + w && *q == ','; q += 1 + strcspn(q + 1, ",]")) {
            same &= strncmp(q + 2, v, w0) == 0 && (q[2 + w0] == ',' || q[2 + w0] == ']');
        }
        snprintf(text, sizeof text, "%s%s%s%s=%s%.*s%s", first ? (out[0] ? "; " : "") : ", ",
                 first ? sensor : "", first ? " " : "", key, same ? "" : "[", (int)(same ? w0 : w),
                 v, same ? "" : "]");
        append(out, size, text);
        first = 0;
        p = strchr(v, '}');
    }
}

/* The stem of a path: "imu/bosch_bmi088.yaml" -> "bosch_bmi088". */
static void stem_of(const char *path, char *out, size_t size)
{
    const char *base = strrchr(path, '/');
    base = base != NULL ? base + 1 : path;
    const char *dot = strrchr(base, '.');
    const size_t w = dot != NULL && dot > base ? (size_t)(dot - base) : strlen(base);
    snprintf(out, size, "%.*s", (int)w, base);
}

/* The scalar value of top-level key ("imu") in the YAML text scene into out: the file an
 * `imu: FILE` includes; "" when the key is absent, "{" when its value is a mapping. */
static void scene_scalar(const char *scene, const char *key, char *out, size_t size)
{
    const size_t len = strlen(key);
    out[0] = '\0';
    for (const char *line = scene; line != NULL && *line != '\0';) {
        if (strncmp(line, key, len) == 0 && line[len] == ':') {
            const char *v = line + len + 1;
            v += strspn(v, " \t");
            size_t w = strcspn(v, "#\r\n");
            while (w > 0 && (v[w - 1] == ' ' || v[w - 1] == '\t')) {
                --w;
            }
            snprintf(out, size, "%.*s", (int)w, w > 0 ? v : "{");
            return;
        }
        line = strchr(line, '\n');
        line = line != NULL ? line + 1 : NULL;
    }
}

/* A value of the --set list "k=v; k2=v2" for key ("imu"), into out; 0 when not set. */
static int override_of(const char *overrides, const char *key, char *out, size_t size)
{
    const size_t len = strlen(key);
    int found = 0;
    for (const char *p = overrides; *p != '\0';) {
        if (strncmp(p, key, len) == 0 && p[len] == '=') {
            const size_t w = strcspn(p + len + 1, ";");
            snprintf(out, size, "%.*s", (int)w, p + len + 1);
            found = 1;
        }
        p += strcspn(p, ";");
        p += strspn(p, "; ");
    }
    return found;
}

/* The IMU and the hand-over errors: the scene's included files (or --set), else the terms
 * of run.json's "imu" and "inline in the scene". */
static void imu_and_handover(const char *json, mc_runinfo *ri)
{
    char *scene = ri->scene_file[0] ? read_text(ri->scene_file) : NULL;
    char imu[MC_RUNINFO_TEXT_BYTES] = "", init[MC_RUNINFO_TEXT_BYTES] = "";
    const int scene_read = scene != NULL;
    if (scene_read) {
        scene_scalar(scene, "imu", imu, sizeof imu);
        scene_scalar(scene, "initial", init, sizeof init);
        free(scene);
    }
    override_of(ri->overrides, "imu", imu, sizeof imu);
    override_of(ri->overrides, "initial", init, sizeof init);
    string_of(json, (const char *const[]){"imu_name", "imu_file", NULL}, ri->imu, sizeof ri->imu);
    if (ri->imu[0] == '\0' && imu[0] != '\0' && imu[0] != '{') {
        stem_of(imu, ri->imu, sizeof ri->imu);
    }
    const char *terms = value_at(json, "imu");
    if (ri->imu[0] == '\0' && terms != NULL) {
        sensor_terms(terms, "gyro", ri->imu, sizeof ri->imu);
        sensor_terms(terms, "accel", ri->imu, sizeof ri->imu);
    }
    if (ri->imu[0] == '\0' && strcmp(ri->command, "compare") == 0) {
        snprintf(ri->imu, sizeof ri->imu, "one per candidate (compare.csv)");
    }
    string_of(json, (const char *const[]){"handover", "initial_file", "initial", NULL},
              ri->handover, sizeof ri->handover);
    if (ri->handover[0] == '\0') {
        if (init[0] == '{') {
            snprintf(ri->handover, sizeof ri->handover, "inline in the scene");
        } else if (init[0] != '\0' && strcmp(init, "none") != 0) {
            stem_of(init, ri->handover, sizeof ri->handover);
        } else if (scene_read) {
            snprintf(ri->handover, sizeof ri->handover, "none");
        }
    }
}

void mc_runinfo_read(const char *dir, mc_runinfo *ri)
{
    memset(ri, 0, sizeof *ri);
    char path[4200];
    snprintf(path, sizeof path, "%s/run.json", dir);
    char *json = read_text(path);
    if (json == NULL) {
        return;
    }
    ri->has_json = 1;
    string_of(json, (const char *const[]){"scene_name", "scene", "name", NULL}, ri->scene,
              sizeof ri->scene);
    string_of(json, (const char *const[]){"scene_file", NULL}, ri->scene_file,
              sizeof ri->scene_file);
    string_of(json, (const char *const[]){"command", NULL}, ri->command, sizeof ri->command);
    if (ri->command[0] == '\0') {
        snprintf(ri->command, sizeof ri->command, "run");
    }
    string_of(json, (const char *const[]){"navigation", "mode", NULL}, ri->navigation,
              sizeof ri->navigation);
    number_of(json, "iterations", ri->iterations, sizeof ri->iterations);
    number_of(json, "seed", ri->seed, sizeof ri->seed);
    number_of(json, "wall_time_s", ri->wall_time_s, sizeof ri->wall_time_s);
    number_of(json, "stop_from_s", ri->stop_from_s, sizeof ri->stop_from_s);
    const char *set = value_at(json, "set");
    string_list(set != NULL ? set : value_at(json, "overrides"), "; ", ri->overrides,
                sizeof ri->overrides);
    versions_of(json, ri->versions, sizeof ri->versions);
    if (ri->versions[0] == '\0') {
        string_of(json, (const char *const[]){"strapsim_version", NULL}, path, 64);
        snprintf(ri->versions, sizeof ri->versions, "strapsim %s", path);
    }
    imu_and_handover(json, ri);
    free(json);
}

void mc_runinfo_title(const mc_runinfo *ri, const char *dir, char *out, size_t size)
{
    if (!ri->has_json) {
        snprintf(out, size, "%.300s (no run.json)", dir);
        return;
    }
    const char *scene = ri->scene[0] ? ri->scene : "(unnamed scene)";
    int n;
    if (ri->iterations[0] != '\0') {
        n = snprintf(out, size, "%s — %s iterations, seed %s\n", scene, ri->iterations,
                     ri->seed[0] ? ri->seed : "?");
    } else {
        n = snprintf(out, size, "%s — strapsim %s\n", scene, ri->command);
    }
    if (n < 0 || (size_t)n >= size) {
        return;
    }
    /* the IMU on its own line; the hand-over and the --set list beside it while the line
       stays readable at a figure's width, else on a line of their own */
    char imu[260], rest[400];
    snprintf(imu, sizeof imu, "IMU: %.200s", ri->imu[0] ? ri->imu : "?");
    if (strlen(imu) > TITLE_IMU_BYTES) { /* a long list of terms: cut after a whole term */
        char *cut = imu + TITLE_IMU_BYTES - 6;
        while (cut > imu && !(cut[0] == ',' || cut[0] == ';')) {
            --cut;
        }
        snprintf(cut, sizeof imu - (size_t)(cut - imu), ", …");
    }
    /* allan draws the sensors alone: no hand-over there */
    const char *handover = strcmp(ri->command, "allan") != 0 ? ri->handover : "";
    snprintf(rest, sizeof rest, "%s%.120s%s%.200s", handover[0] ? "hand-over: " : "", handover,
             ri->overrides[0] ? (handover[0] ? "; --set " : "--set ") : "", ri->overrides);
    const int wide = strlen(imu) + strlen(rest) > 80;
    snprintf(out + n, size - (size_t)n, "%s%s%s", imu, rest[0] ? (wide ? "\n" : "; ") : "", rest);
}
