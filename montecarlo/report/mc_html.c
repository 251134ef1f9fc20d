/* mc_html.c - the one-page HTML report of an output directory (see mc_html.h). */
#include "mc_html.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ins_infile.h"
#include "ins_outfile.h"
#include "mc_plot_gp.h"
#include "mc_runinfo.h"

#ifndef STRAPSIM_VERSION
#define STRAPSIM_VERSION "unknown"
#endif

/* Largest file read (bytes): an error_vs_time.csv of 10^5 samples, an SVG of 10^4 paths. */
#define HTML_MAX_FILE_BYTES (64L * 1024 * 1024)
/* Dominant terms listed per axis. */
#define HTML_DOMINANT_TERMS 5

/* ---- files: whole, and as a CSV table ---- */

/* dir/name, whole and NUL-terminated, into *out (*len its bytes); 0 when it cannot be read. */
static int read_file(const char *dir, const char *name, char **out, size_t *len)
{
    char path[MC_PLOT_PATH_BYTES];
    FILE *f = NULL;
    if ((size_t)snprintf(path, sizeof path, "%s/%s", dir, name) >= sizeof path ||
        ins_infile_open(path, "file", 0, &f, NULL, NULL) != INS_OK) {
        return 0;
    }
    size_t cap = 65536, n = 0;
    char *buf = malloc(cap + 1);
    while (buf != NULL) {
        n += fread(buf + n, 1, cap - n, f);
        if (n < cap || cap >= (size_t)HTML_MAX_FILE_BYTES) {
            break;
        }
        char *grown = realloc(buf, 2 * cap + 1);
        if (grown == NULL) {
            free(buf);
            buf = NULL;
        }
        buf = grown;
        cap *= 2;
    }
    fclose(f);
    if (buf == NULL) {
        return 0;
    }
    buf[n] = '\0';
    *out = buf;
    *len = n;
    return 1;
}

/* A CSV file as fields: cell[r * n_cols + c], row 0 its header (no quoted fields: the
 * files read here write none). */
typedef struct csv_table {
    char *text;
    char **cell;
    size_t n_rows, n_cols;
} csv_table;

static void csv_free(csv_table *t)
{
    free(t->text);
    free(t->cell);
    memset(t, 0, sizeof *t);
}

/* Split the text of t into its cells; 0 when there is no header or no memory. */
static int csv_split(csv_table *t)
{
    size_t lines = 0, cols = 1;
    for (const char *p = t->text; *p != '\0'; ++p) {
        lines += *p == '\n';
        cols += lines == 0 && *p == ',';
    }
    t->n_cols = cols;
    t->cell = calloc((lines + 1) * cols, sizeof *t->cell);
    if (t->cell == NULL) {
        return 0;
    }
    char *p = t->text;
    for (size_t r = 0; *p != '\0'; ++r) {
        char *end = p + strcspn(p, "\n");
        const int last = *end == '\0';
        *end = '\0';
        if (end > p && end[-1] == '\r') {
            end[-1] = '\0';
        }
        for (size_t c = 0; c < cols; ++c) { /* missing trailing fields stay NULL */
            char *close = *p == '"' ? strstr(p + 1, "\",") : NULL; /* compare's label */
            if (close != NULL) {
                *close = '\0';
                ++p;
                t->cell[r * cols + c] = p;
                p = close + 1;
            } else {
                t->cell[r * cols + c] = p;
                p += strcspn(p, ",");
            }
            if (*p != ',') {
                break;
            }
            *p++ = '\0';
        }
        t->n_rows = r + 1;
        p = last ? end : end + 1;
    }
    return t->n_rows > 0;
}

/* dir/name as a table; 0 when absent or empty. */
static int csv_read(const char *dir, const char *name, csv_table *t)
{
    memset(t, 0, sizeof *t);
    size_t len;
    if (!read_file(dir, name, &t->text, &len)) {
        return 0;
    }
    if (!csv_split(t)) {
        csv_free(t);
        return 0;
    }
    return 1;
}

/* Column of name, or -1. */
static int csv_col(const csv_table *t, const char *name)
{
    for (size_t c = 0; c < t->n_cols; ++c) {
        if (t->cell[c] != NULL && strcmp(t->cell[c], name) == 0) {
            return (int)c;
        }
    }
    return -1;
}

/* Field (r, c), "" when absent (c < 0 or a short row). */
static const char *csv_at(const csv_table *t, size_t r, int c)
{
    const char *s = c >= 0 && r < t->n_rows ? t->cell[r * t->n_cols + (size_t)c] : NULL;
    return s != NULL ? s : "";
}

/* ---- HTML pieces ---- */

/* s as HTML text (& < > " escaped). */
static void html_text(ins_outfile *o, const char *s)
{
    static const char special[] = "&<>\"";
    static const char *const entity[] = {"&amp;", "&lt;", "&gt;", "&quot;"};
    for (; *s != '\0'; ++s) {
        const char *e = strchr(special, *s);
        if (e != NULL) {
            ins_outfile_printf(o, "%s", entity[e - special]);
        } else {
            ins_outfile_printf(o, "%c", *s);
        }
    }
}

/* A number cell: %.4g of the CSV text raw, raw itself in data-value; attrs (already HTML) are
 * added to the tag; an empty field shows a dash, a field that is no finite number its text. */
static void num_cell(ins_outfile *o, const char *raw, const char *attrs)
{
    char *end;
    const double x = strtod(raw, &end);
    ins_outfile_printf(o, "<td class=\"num\" %s data-value=\"", attrs);
    html_text(o, raw);
    ins_outfile_printf(o, "\">");
    if (raw[0] == '\0') {
        ins_outfile_printf(o, "–");
    } else if (*end == '\0' && isfinite(x)) {
        ins_outfile_printf(o, "%.4g", x);
    } else {
        html_text(o, raw);
    }
    ins_outfile_printf(o, "</td>");
}

static const char html_style[] =
    "<style>\n"
    "body{font-family:sans-serif;color:#111;margin:1.5em auto;max-width:1120px;"
    "padding:0 1em;line-height:1.35}\n"
    "h1{font-size:1.45em;margin:0 0 .2em}h2{font-size:1.1em;margin:1em 0 .3em;"
    "border-bottom:1px solid #bbb}\n"
    "dl.id{display:grid;grid-template-columns:max-content auto;gap:.1em 1em;margin:.4em 0}\n"
    "dl.id dt{font-weight:bold}dl.id dd{margin:0}\n"
    "table{border-collapse:collapse;font-size:.92em}th,td{border:1px solid #ccc;"
    "padding:.15em .5em}th{background:#eef2f7}td.num{text-align:right;"
    "font-variant-numeric:tabular-nums}\n"
    ".row{display:flex;gap:2em;flex-wrap:wrap;align-items:flex-start}\n"
    ".figs{display:grid;grid-template-columns:1fr 1fr;gap:1em}\n"
    "figure{margin:0;break-inside:avoid}figure svg{width:100%;height:auto;"
    "border:1px solid #ddd}\n"
    "figcaption{font-size:.85em;color:#444}\n"
    "p.note{font-size:.85em;color:#444}\n"
    "@page{size:A4;margin:10mm}\n"
    "@media print{body{margin:0;max-width:none;font-size:8.5pt}h2{margin:.5em 0 .2em}"
    ".figs{gap:2mm;grid-template-columns:1fr 1fr 1fr}figure{break-inside:avoid}"
    "a{color:inherit;text-decoration:none}}\n"
    "</style>\n";

/* The head, the title and the identity of the run (run.json). */
static void write_identity(ins_outfile *o, const mc_runinfo *ri, const char *dir)
{
    const char *scene = ri->scene[0] ? ri->scene : "(no run.json: scene unknown)";
    ins_outfile_printf(o, "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
                          "<meta name=\"viewport\" content=\"width=device-width\">\n<title>");
    html_text(o, scene);
    ins_outfile_printf(o, " — strapsim report</title>\n%s</head>\n<body>\n<h1 id=\"scene\">",
                       html_style);
    html_text(o, scene);
    ins_outfile_printf(o, "</h1>\n<dl class=\"id\">\n");
    const char *rows[][3] = {
        {"command", "strapsim command", ri->command},
        {"iterations", "iterations", ri->iterations[0] ? ri->iterations : "none (no Monte Carlo)"},
        {"seed", "seed", ri->seed[0] ? ri->seed : "–"},
        {"imu", "IMU", ri->imu[0] ? ri->imu : "?"},
        {"overrides", "overrides (--set)", ri->overrides[0] ? ri->overrides : "none"},
        {"handover", "hand-over errors", ri->handover[0] ? ri->handover : "–"},
        {"navigation", "navigation", ri->navigation[0] ? ri->navigation : "–"},
        {"scene-file", "scene file", ri->scene_file[0] ? ri->scene_file : "–"},
        {"directory", "output directory", dir},
        {"versions", "versions", ri->versions[0] ? ri->versions : "–"},
    };
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; ++i) {
        ins_outfile_printf(o, "<dt>%s</dt><dd id=\"%s\">", rows[i][1], rows[i][0]);
        html_text(o, rows[i][2]);
        ins_outfile_printf(o, "</dd>\n");
    }
    ins_outfile_printf(o, "</dl>\n");
}

/* The columns of summary.csv the key-number table shows per axis, and their headings. */
static const char *const key_cols[][2] = {
    {"3sigma_m", "3σ (m)"},
    {"3sigma_ci95_lo_m", "3σ, 95 % CI low"},
    {"3sigma_ci95_hi_m", "3σ, 95 % CI high"},
    {"sigma_m", "1σ (m)"},
    {"lin_sigma_m", "exact linear 1σ (m)"},
    {"p99.73_m", "99.73 % of |error| (m)"},
};
#define N_KEY_COLS (sizeof key_cols / sizeof key_cols[0])

/* The columns summary.csv had when this page was written: the rest are shown as extra
 * columns, by their names (another version may add worst-point or departure columns). */
static const char *const known_cols[] = {"axis",
                                         "t_s",
                                         "iterations",
                                         "mean_m",
                                         "sigma_m",
                                         "sigma_ci95_lo_m",
                                         "sigma_ci95_hi_m",
                                         "3sigma_m",
                                         "3sigma_ci95_lo_m",
                                         "3sigma_ci95_hi_m",
                                         "cf_sigma_m",
                                         "mc_over_cf",
                                         "lin_sigma_m",
                                         "mc_over_lin",
                                         "cv_mean_m",
                                         "cv_sigma_m",
                                         "cv_sigma_ci95_lo_m",
                                         "cv_sigma_ci95_hi_m",
                                         "resid_sigma_m",
                                         "p50_m",
                                         "p50_ci95_lo_m",
                                         "p50_ci95_hi_m",
                                         "p95_m",
                                         "p95_ci95_lo_m",
                                         "p95_ci95_hi_m",
                                         "p99_m",
                                         "p99_ci95_lo_m",
                                         "p99_ci95_hi_m",
                                         "p99.73_m",
                                         "p99.73_ci95_lo_m",
                                         "p99.73_ci95_hi_m"};

static int is_known_col(const char *name)
{
    for (size_t i = 0; i < sizeof known_cols / sizeof known_cols[0]; ++i) {
        if (strcmp(name, known_cols[i]) == 0) {
            return 1;
        }
    }
    return 0;
}

/* The columns of summary.csv the table shows, into cols: those of key_cols in their order,
 * then every column this page does not know, in the file's order. Returns how many. */
static size_t shown_cols(const csv_table *s, int *cols, size_t max)
{
    size_t n = 0;
    for (size_t k = 0; k < N_KEY_COLS && n < max; ++k) {
        const int c = csv_col(s, key_cols[k][0]);
        if (c >= 0) {
            cols[n++] = c;
        }
    }
    for (size_t c = 0; c < s->n_cols && n < max; ++c) {
        if (!is_known_col(csv_at(s, 0, (int)c))) {
            cols[n++] = (int)c;
        }
    }
    return n;
}

/* The heading of column name: key_cols' words, else the name itself. */
static const char *col_heading(const char *name)
{
    for (size_t k = 0; k < N_KEY_COLS; ++k) {
        if (strcmp(name, key_cols[k][0]) == 0) {
            return key_cols[k][1];
        }
    }
    return name;
}

/* One row of the key numbers: summary.csv row r (axis, time, the columns shown). */
static void key_row(ins_outfile *o, const csv_table *s, size_t r, const int *cols, size_t n)
{
    const char *axis = csv_at(s, r, csv_col(s, "axis"));
    const char *t = csv_at(s, r, csv_col(s, "t_s"));
    char attrs[256];
    ins_outfile_printf(o, "<tr><td>");
    html_text(o, t);
    ins_outfile_printf(o, "</td><th>");
    html_text(o, axis);
    ins_outfile_printf(o, "</th>");
    for (size_t i = 0; i < n; ++i) {
        snprintf(attrs, sizeof attrs, "data-col=\"%.60s\" data-axis=\"%.40s\" data-t=\"%.40s\"",
                 csv_at(s, 0, cols[i]), axis, t); /* names, axes, times: [a-z0-9_.] */
        num_cell(o, csv_at(s, r, cols[i]), attrs);
    }
    ins_outfile_printf(o, "</tr>\n");
}

/* The key numbers of summary.csv: along, cross, down at each report time. */
static void write_key_numbers(ins_outfile *o, const csv_table *s)
{
    int cols[128];
    const size_t n = shown_cols(s, cols, sizeof cols / sizeof cols[0]);
    ins_outfile_printf(o, "<h2>Position error at the report times (summary.csv)</h2>\n"
                          "<table id=\"key-numbers\">\n<tr><th>t (s)</th><th>axis</th>");
    for (size_t i = 0; i < n; ++i) {
        ins_outfile_printf(o, "<th>");
        html_text(o, col_heading(csv_at(s, 0, cols[i])));
        ins_outfile_printf(o, "</th>");
    }
    ins_outfile_printf(o, "</tr>\n");
    /* per report time (the rows of its "along"), along, cross and down in that order */
    static const char *const axes[] = {"along", "cross", "down"};
    const int ia = csv_col(s, "axis"), it = csv_col(s, "t_s");
    for (size_t r = 1; r < s->n_rows; ++r) {
        if (strcmp(csv_at(s, r, ia), "along") != 0) {
            continue;
        }
        for (size_t a = 0; a < sizeof axes / sizeof axes[0]; ++a) {
            for (size_t q = 1; q < s->n_rows; ++q) {
                if (strcmp(csv_at(s, q, ia), axes[a]) == 0 &&
                    strcmp(csv_at(s, q, it), csv_at(s, r, it)) == 0) {
                    key_row(o, s, q, cols, n);
                }
            }
        }
    }
    ins_outfile_printf(o, "</table>\n<p class=\"note\">along and cross: the horizontal error "
                          "in the frame of the true heading (cross &gt; 0: right of the path); "
                          "95 %% CI: the χ² interval of σ. Columns beyond these are shown as "
                          "summary.csv names them.</p>\n");
}

/* The worst point over the stop: the largest 3σ along and cross of error_vs_time.csv, over the
 * rows from from_s on ("": every row; ekf_gnss: the outage, run.json's stop_from_s). */
static void write_worst(ins_outfile *o, const csv_table *e, const char *from_s)
{
    static const char *const axes[] = {"along", "cross", "down"};
    const int it = csv_col(e, "t_s");
    const double from = from_s[0] != '\0' ? strtod(from_s, NULL) : -INFINITY;
    ins_outfile_printf(o, "<div><h2>Worst point over the stop");
    if (from_s[0] != '\0') {
        ins_outfile_printf(o, " from the outage t = %s s", from_s);
    }
    ins_outfile_printf(o, " (error_vs_time.csv)</h2>\n"
                          "<table id=\"worst\">\n<tr><th>axis</th><th>largest 3σ (m)</th>"
                          "<th>at t (s)</th><th>3σ at the end (m)</th></tr>\n");
    for (size_t a = 0; a < sizeof axes / sizeof axes[0]; ++a) {
        char col[64], attrs[160];
        snprintf(col, sizeof col, "%s_3sigma_m", axes[a]);
        const int ic = csv_col(e, col);
        size_t best = 0;
        for (size_t r = 1; ic >= 0 && r < e->n_rows; ++r) {
            if (it >= 0 && !(strtod(csv_at(e, r, it), NULL) >= from)) {
                continue; /* the drive before the outage */
            }
            const double x = strtod(csv_at(e, r, ic), NULL);
            best = best == 0 || x > strtod(csv_at(e, best, ic), NULL) ? r : best;
        }
        if (best == 0) {
            continue;
        }
        ins_outfile_printf(o, "<tr><th>%s</th>", axes[a]);
        snprintf(attrs, sizeof attrs, "data-worst=\"%s\"", col);
        num_cell(o, csv_at(e, best, ic), attrs);
        snprintf(attrs, sizeof attrs, "data-worst-t=\"%s\"", col);
        num_cell(o, csv_at(e, best, it), attrs);
        snprintf(attrs, sizeof attrs, "data-end=\"%s\"", col);
        num_cell(o, csv_at(e, e->n_rows - 1, ic), attrs);
        ins_outfile_printf(o, "</tr>\n");
    }
    ins_outfile_printf(o, "</table></div>\n");
}

/* The HTML_DOMINANT_TERMS terms of the largest share of axis's variance in budget.csv. */
static void dominant_axis(ins_outfile *o, const csv_table *b, const char *axis)
{
    char col[64], attrs[160];
    snprintf(col, sizeof col, "%s_share", axis);
    const int is = csv_col(b, col), iterm = csv_col(b, "term");
    unsigned char *used = calloc(b->n_rows, 1);
    for (int k = 0; used != NULL && is >= 0 && k < HTML_DOMINANT_TERMS; ++k) {
        size_t best = 0;
        for (size_t r = 1; r < b->n_rows; ++r) {
            const char *term = csv_at(b, r, iterm);
            const double x = strtod(csv_at(b, r, is), NULL);
            if (!used[r] && strcmp(term, "all") != 0 && strcmp(term, "root_sum_rows") != 0 &&
                x > 0.0 && (best == 0 || x > strtod(csv_at(b, best, is), NULL))) {
                best = r;
            }
        }
        if (best == 0) {
            break;
        }
        used[best] = 1;
        ins_outfile_printf(o, "<tr><th>%s</th><td>", axis);
        html_text(o, csv_at(b, best, iterm));
        snprintf(attrs, sizeof attrs, "data-share=\"%s\"", axis);
        ins_outfile_printf(o, "</td>");
        num_cell(o, csv_at(b, best, is), attrs);
        ins_outfile_printf(o, "<td class=\"num\">%.1f %%</td></tr>\n",
                           100.0 * strtod(csv_at(b, best, is), NULL));
    }
    free(used);
}

/* The dominant terms and their shares (budget.csv). */
static void write_dominant(ins_outfile *o, const csv_table *b)
{
    ins_outfile_printf(o, "<div><h2>Dominant terms (budget.csv)</h2>\n<table id=\"dominant\">\n"
                          "<tr><th>axis</th><th>term</th><th>share of the variance</th>"
                          "<th>in %%</th></tr>\n");
    dominant_axis(o, b, "cross");
    dominant_axis(o, b, "along");
    ins_outfile_printf(o, "</table></div>\n");
}

/* 1 when column c of t has a value in some data row. */
static int col_used(const csv_table *t, size_t c)
{
    for (size_t r = 1; r < t->n_rows; ++r) {
        if (csv_at(t, r, (int)c)[0] != '\0') {
            return 1;
        }
    }
    return 0;
}

/* compare.csv whole: one row per candidate and time, its label as text, every column that
 * has a value (the Monte Carlo's only with compare --mc). */
static void write_compare(ins_outfile *o, const csv_table *t)
{
    char attrs[160];
    ins_outfile_printf(o, "<h2>Candidates (compare.csv)</h2>\n<table id=\"compare\">\n<tr>");
    for (size_t c = 0; c < t->n_cols; ++c) {
        if (c > 0 && !col_used(t, c)) {
            continue;
        }
        ins_outfile_printf(o, "<th>");
        html_text(o, csv_at(t, 0, (int)c));
        ins_outfile_printf(o, "</th>");
    }
    ins_outfile_printf(o, "</tr>\n");
    for (size_t r = 1; r < t->n_rows; ++r) {
        ins_outfile_printf(o, "<tr><th>");
        html_text(o, csv_at(t, r, 0));
        ins_outfile_printf(o, "</th>");
        for (size_t c = 1; c < t->n_cols; ++c) {
            if (!col_used(t, c)) {
                continue;
            }
            snprintf(attrs, sizeof attrs, "data-col=\"%.60s\" data-row=\"%zu\"",
                     csv_at(t, 0, (int)c), r);
            num_cell(o, csv_at(t, r, (int)c), attrs);
        }
        ins_outfile_printf(o, "</tr>\n");
    }
    ins_outfile_printf(o, "</table>\n<p class=\"note\">lin: the exact linear prediction; "
                          "mc: the Monte Carlo (compare --mc); meets_limit: 1 when the "
                          "candidate meets the requirement.</p>\n");
}

/* The last row of modes.csv: each mode's 1σ along and cross at the end of the stop. */
static void write_modes(ins_outfile *o, const csv_table *t)
{
    char attrs[160];
    const size_t last = t->n_rows - 1;
    ins_outfile_printf(o, "<h2>Navigation modes at t = ");
    html_text(o, csv_at(t, last, csv_col(t, "t_s")));
    ins_outfile_printf(o, " s (modes.csv)</h2>\n<table id=\"modes\">\n"
                          "<tr><th>column</th><th>1σ (m)</th></tr>\n");
    for (size_t c = 0; c < t->n_cols; ++c) {
        const char *name = csv_at(t, 0, (int)c);
        if (strcmp(name, "t_s") == 0) {
            continue;
        }
        ins_outfile_printf(o, "<tr><th>");
        html_text(o, name);
        ins_outfile_printf(o, "</th>");
        snprintf(attrs, sizeof attrs, "data-col=\"%.60s\" data-row=\"%zu\"", name, last);
        num_cell(o, csv_at(t, last, (int)c), attrs);
        ins_outfile_printf(o, "</tr>\n");
    }
    ins_outfile_printf(o, "</table>\n");
}

/* The figures drawn in dir (NAME.svg of mc_plot.h), inlined without their XML prologue;
 * returns how many. */
static int write_figures(ins_outfile *o, const char *dir)
{
    size_t n_figs;
    const mc_plot_figure *figs = mc_plot_figure_list(&n_figs);
    int n = 0;
    for (size_t i = 0; i < n_figs; ++i) {
        char name[160], *svg;
        size_t len;
        snprintf(name, sizeof name, "%s.svg", figs[i].name);
        if (!read_file(dir, name, &svg, &len)) {
            continue;
        }
        const char *start = strstr(svg, "<svg");
        if (start != NULL) {
            ins_outfile_printf(o,
                               "%s<figure id=\"fig-%s\">\n%s\n<figcaption>%s (%s)</figcaption>"
                               "</figure>\n",
                               n == 0 ? "<h2>Figures</h2>\n<div class=\"figs\">\n" : "",
                               figs[i].name, start, figs[i].name, name);
            ++n;
        }
        free(svg);
    }
    if (n > 0) {
        ins_outfile_printf(o, "</div>\n");
    }
    return n;
}

ins_status mc_html_write(const char *dir, ins_err *err)
{
    mc_runinfo ri;
    mc_runinfo_read(dir, &ri);
    csv_table sum, evt, bud, cmp, mod;
    const int has_sum = csv_read(dir, "summary.csv", &sum);
    const int has_evt = csv_read(dir, "error_vs_time.csv", &evt);
    const int has_bud = csv_read(dir, "budget.csv", &bud);
    const int has_cmp = csv_read(dir, "compare.csv", &cmp) && cmp.n_rows > 1;
    const int has_mod = csv_read(dir, "modes.csv", &mod) && mod.n_rows > 1;
    ins_outfile o;
    ins_status st = INS_OK;
    if (!has_sum && !has_evt && !has_bud && !has_cmp && !has_mod) {
        ins_err_set(err,
                    "%s: none of the files a report is made of (summary.csv, "
                    "error_vs_time.csv, budget.csv, compare.csv, modes.csv): is it the output "
                    "directory of strapsim run, budget, compare or modes?",
                    dir);
        st = INS_ERR_INPUT;
    } else {
        st = ins_outfile_open(&o, dir, MC_HTML_REPORT_NAME, err);
    }
    if (st == INS_OK) {
        write_identity(&o, &ri, dir);
        if (has_sum) {
            write_key_numbers(&o, &sum);
        }
        if (has_cmp) {
            write_compare(&o, &cmp);
        }
        if (has_mod) {
            write_modes(&o, &mod);
        }
        ins_outfile_printf(&o, "<div class=\"row\">\n");
        if (has_evt) {
            write_worst(&o, &evt, ri.stop_from_s);
        }
        if (has_bud) {
            write_dominant(&o, &bud);
        }
        ins_outfile_printf(&o, "</div>\n");
        if (write_figures(&o, dir) == 0) {
            ins_outfile_printf(&o, "<p class=\"note\" id=\"no-figures\">No figures: gnuplot drew "
                                   "none in this directory (strapsim plot DIR).</p>\n");
        }
        ins_outfile_printf(&o,
                           "<p class=\"note\">strapsim %s report: every number is the "
                           "CSV's field to 4 significant digits (the field itself in the "
                           "cell's data-value).</p>\n</body>\n</html>\n",
                           STRAPSIM_VERSION);
        st = ins_outfile_close(&o, err);
        if (st == INS_OK) {
            st = ins_outfile_commit(&o, err);
        }
        ins_outfile_discard(&o);
    }
    csv_free(&sum);
    csv_free(&evt);
    csv_free(&bud);
    csv_free(&cmp);
    csv_free(&mod);
    return st;
}
