/* mc_plot_figs.c - the gnuplot scripts of the figures (see mc_plot_gp.h). */
#include "mc_plot_gp.h"
#include "ins_infile.h"
#include "ins_noise_kinds.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef STRAPSIM_VERSION
#define STRAPSIM_VERSION "unknown"
#endif

/* Per-iteration path columns of samples.csv looked for (mc_samples.h). */
#define PLOT_MAX_PATHS 1000

/* 1 when the header has the column name. */
static int has_column(const mc_plot_ctx *c, const char *name)
{
    char pat[160];
    snprintf(pat, sizeof pat, ",%s,", name);
    return strstr(c->header, pat) != NULL;
}

/* 1 when the header has the column chan + suffix ("along" "_sigma_m"). */
static int has_chan_column(const mc_plot_ctx *c, const char *chan, const char *suffix)
{
    char name[128];
    snprintf(name, sizeof name, "%s%s", chan, suffix);
    return has_column(c, name);
}

/* ---- the scripts ---- */

/* Column of the exact linear 1σ prediction in error_vs_time.csv ("along" + this). */
#define LIN_SUFFIX "_lin_sigma_m"

/* One axis of a figure of error against time. */
typedef struct chan_style {
    const char *chan;  /* column prefix */
    const char *name;  /* in words */
    const char *label; /* axis label, with unit */
    const char *color; /* line colour of the log–log figure */
    /* the Monte-Carlo line there: width, and points every 40 samples, so that curves of
       nearly equal σ (along and cross of a straight stop) are told apart: along wide
       under the others */
    const char *width;
    const char *points;
} chan_style;

static const chan_style error_chans[] = {
    {"along", "along-track", "along-track error (m)", "#1f77b4", "lw 6", "pt 6 pi 40 ps 1.2"},
    {"cross", "cross-track", "cross-track error (m), > 0: right", "#d62728", "lw 2.5",
     "pt 2 pi 40 ps 1.2"},
    {"down", "down", "down error (m)", "#2ca02c", "lw 2.5", "pt 8 pi 40 ps 1.2"},
};
#define N_ERROR_CHANS (sizeof error_chans / sizeof error_chans[0])

/* Header of every script: comments, the output loop, the terminal. */
static void gp_begin(ins_outfile *o, const mc_plot_ctx *c)
{
    const mc_plot_figure *f = c->fig;
    ins_outfile_printf(o,
                       "# %s.gp - drawn by strapsim %s from %s (strapsim plot DIR).\n"
                       "# Restyle freely, then run `gnuplot %s.gp` in this directory: it writes\n"
                       "# %s.svg and %s.png (gnuplot -e \"formats='png'\" %s.gp: the PNG only).\n"
                       "# Column names and units: doc/formats.md, \"Output files\".\n"
                       "if (!exists(\"out\")) out = \"%s\"\n"
                       "if (!exists(\"formats\")) formats = \"svg png\"\n"
                       "run_title = \"%s\"\n",
                       f->name, STRAPSIM_VERSION, f->csv, f->name, f->name, f->name, f->name,
                       f->name, c->title);
    if (f->data != NULL) {
        f->data(o, c);
    }
    ins_outfile_printf(
        o,
        "do for [fmt in formats] {\n"
        "if (fmt eq \"svg\") {\n"
        "    set terminal svg size %d,%d enhanced font \"Sans,12\" background \"white\"\n"
        "} else {\n"
        "    set terminal pngcairo size %d,%d enhanced font \"Sans,12\" background "
        "\"white\"\n"
        "}\n"
        "set output out . \".\" . fmt\n"
        "reset\n"
        "set encoding utf8\n"
        "set datafile separator comma\n",
        f->width_px, f->height_px, f->width_px, f->height_px);
}

static void gp_end(ins_outfile *o)
{
    ins_outfile_printf(o, "unset output\n}\n");
}

/* ±k·column lines of one prediction: 4 series (+k, −k for k = 3, 1), one titled. */
static void gp_pm_lines(ins_outfile *o, const char *col, const char *style, const char *title)
{
    static const char *const exprs[] = {"3*", "-3*", "", "-"};
    for (int i = 0; i < 4; ++i) {
        ins_outfile_printf(o, ", \\\n     \"\" using \"t_s\":(%scolumn(\"%s\")) with lines %s ",
                           exprs[i], col, style);
        if (i == 0) {
            ins_outfile_printf(o, "title \"%s\"", title);
        } else {
            ins_outfile_printf(o, "notitle");
        }
    }
}

/* On the cross panel: the requirement ±limit_m and the lane edges ±lane_m/2 (plot --limit-m,
 * --lane-m), as horizontal lines. */
static void gp_cross_limits(ins_outfile *o, const mc_plot_ctx *c)
{
    if (c->limit_m > 0.0) {
        ins_outfile_printf(o,
                           ", \\\n     %.10g with lines lw 2 lc \"#a50f15\" title \"requirement: "
                           "3σ within ±%g m\", \\\n     %.10g with lines lw 2 lc \"#a50f15\" "
                           "notitle",
                           c->limit_m, c->limit_m, -c->limit_m);
    }
    if (c->lane_m > 0.0) {
        ins_outfile_printf(o,
                           ", \\\n     %.10g with lines dt 4 lw 2 lc \"#54278f\" title \"lane "
                           "edges (lane %g m, from its centre)\", \\\n     %.10g with lines "
                           "dt 4 lw 2 lc \"#54278f\" notitle",
                           c->lane_m / 2, c->lane_m, -c->lane_m / 2);
    }
}

/* One panel of error_vs_time: 3σ and 1σ bands, mean, closed form (and exact linear). */
static void gp_error_panel(ins_outfile *o, const mc_plot_ctx *c, const chan_style *s, int bottom)
{
    const char *ch = s->chan;
    ins_outfile_printf(o, "set ylabel \"%s\"\n", s->label);
    ins_outfile_printf(o, bottom ? "set xlabel \"time since the start (s)\"\n" : "unset xlabel\n");
    ins_outfile_printf(o,
                       "plot \"%s\" using \"t_s\":(column(\"%s_mean_m\")-column(\"%s_3sigma_m\")):"
                       "(column(\"%s_mean_m\")+column(\"%s_3sigma_m\")) with filledcurves "
                       "fc \"#c6dbef\" title \"Monte Carlo mean ± 3σ\", \\\n"
                       "     \"\" using \"t_s\":(column(\"%s_mean_m\")-column(\"%s_sigma_m\")):"
                       "(column(\"%s_mean_m\")+column(\"%s_sigma_m\")) with filledcurves "
                       "fc \"#6baed6\" title \"Monte Carlo mean ± 1σ\", \\\n"
                       "     \"\" using \"t_s\":\"%s_mean_m\" with lines lw 1.5 lc \"#08306b\" "
                       "title \"Monte Carlo mean\"",
                       c->fig->csv, ch, ch, ch, ch, ch, ch, ch, ch, ch);
    char col[128];
    snprintf(col, sizeof col, "%s_cf_sigma_m", ch);
    gp_pm_lines(o, col, "dt 2 lw 2 lc \"black\"", "closed form ±1σ, ±3σ");
    if (has_chan_column(c, ch, LIN_SUFFIX)) {
        snprintf(col, sizeof col, "%s" LIN_SUFFIX, ch);
        gp_pm_lines(o, col, "dt 3 lw 2 lc \"#e6550d\"", "exact linear ±1σ, ±3σ");
    }
    if (strcmp(ch, "cross") == 0) {
        gp_cross_limits(o, c);
    }
    ins_outfile_printf(o, "\n");
}

/* Figure 1: error against time, three panels. */
static void gp_error_vs_time(ins_outfile *o, const mc_plot_ctx *c)
{
    ins_outfile_printf(o, "set grid\n"
                          "set key top left Left reverse box opaque samplen 2 font \",10\"\n"
                          "set lmargin 12\n"
                          "set multiplot layout 3,1 title run_title . \"\\nposition error against "
                          "time\" noenhanced\n");
    for (size_t i = 0; i < N_ERROR_CHANS; ++i) {
        gp_error_panel(o, c, &error_chans[i], i + 1 == N_ERROR_CHANS);
        ins_outfile_printf(o, "unset key\n"); /* the first panel's key serves all three */
    }
    ins_outfile_printf(o, "unset multiplot\n");
}

/* Figure 1b: 1σ against time on log–log axes, with slope guides. */
static void gp_error_loglog(ins_outfile *o, const mc_plot_ctx *c)
{
    ins_outfile_printf(
        o,
        "# t_end: the last time; s_end: the along-track 1σ there (anchors the slope guides)\n"
        "stats \"%s\" using (t_end = column(\"t_s\"), s_end = column(\"along_sigma_m\"), 0) "
        "nooutput\n"
        "guide(t, p) = s_end / 10 * (t / t_end)**p\n"
        "set logscale xy\n"
        "set format y \"10^{%%L}\"\n"
        "set xrange [t_end / 100 : t_end]\n"
        "set grid xtics ytics mxtics mytics\n"
        "# the key under the plot, two columns: it covers no curve\n"
        "set key below horizontal Left reverse box maxcols 2 width -6 samplen 2 font \",9\"\n"
        "set title run_title . \"\\n1σ position error against time, log–log\" noenhanced\n"
        "set xlabel \"time since the start (s)\" offset 0, 0.8\n"
        "set ylabel \"1σ position error (m)\"\n"
        "plot ",
        c->fig->csv);
    const int lin = has_chan_column(c, "along", LIN_SUFFIX);
    for (size_t i = 0; i < N_ERROR_CHANS; ++i) {
        const chan_style *s = &error_chans[i];
        const char *name = s->chan;
        ins_outfile_printf(
            o,
            "\"%s\" using (column(\"t_s\") > 0 ? column(\"t_s\") : NaN):"
            "\"%s_sigma_m\" with linespoints %s %s lc \"%s\" title \"%s, Monte Carlo\", \\\n"
            "     \"\" using \"t_s\":\"%s_cf_sigma_m\" with lines dt 2 lw 2 lc \"%s\" "
            "title \"%s, closed form\", \\\n",
            c->fig->csv, name, s->width, s->points, s->color, name, name, s->color, name);
        if (lin) {
            ins_outfile_printf(o,
                               "     \"\" using \"t_s\":\"%s" LIN_SUFFIX "\" with lines dt 3 lw 2 "
                               "lc \"%s\" title \"%s, exact linear\", \\\n",
                               name, s->color, name);
        }
    }
    ins_outfile_printf(o, "     guide(x, 1) with lines dt 1 lw 1.5 lc \"#8c6d31\" title \"∝ t "
                          "(hand-over velocity error)\", \\\n"
                          "     guide(x, 2) with lines dt 2 lw 1.5 lc \"#8c6d31\" title \"∝ t^2 "
                          "(hand-over attitude, accel. bias)\", \\\n"
                          "     guide(x, 1.5) with lines dt 4 lw 1.5 lc \"gray40\" title \"∝ "
                          "t^{3/2} (accelerometer white noise)\", \\\n"
                          "     guide(x, 2.5) with lines dt 5 lw 1.5 lc \"gray40\" title \"∝ "
                          "t^{5/2} (gyro angle random walk)\", \\\n"
                          "     guide(x, 3) with lines dt 1 lw 1.5 lc \"gray60\" title \"∝ t^3 "
                          "(gyro bias instability)\"\n");
}

/* Iterations whose paths samples.csv holds (est0_n_m, est1_n_m, ...). */
static int sample_paths(const mc_plot_ctx *c)
{
    int n = 0;
    char col[64];
    for (; n < PLOT_MAX_PATHS; ++n) {
        snprintf(col, sizeof col, "est%d_n_m", n);
        if (!has_column(c, col)) {
            break;
        }
    }
    return n;
}

/* Lane width drawn on the bird's-eye view when none is given (m): a motorway lane (the
 * in-lane stop's road; 3.5 m to 3.75 m in most countries), named as assumed in the key. */
#define BIRDSEYE_LANE_DEFAULT_M 3.5

/* The lane width of the bird's-eye view (m): plot --lane-m, else the default. */
static double birdseye_lane_m(const mc_plot_ctx *c)
{
    return c->lane_m > 0.0 ? c->lane_m : BIRDSEYE_LANE_DEFAULT_M;
}

/* Lines beside the truth at a fixed cross-track distance: the requirement (±limit_m) and
 * the lane edges (±lane/2: plot --lane-m, else BIRDSEYE_LANE_DEFAULT_M), as two series
 * each, through xy(d) (a "using" of the panel: E and N, or offset and distance). */
static void gp_birdseye_offsets(ins_outfile *o, const mc_plot_ctx *c, const char *xf,
                                const char *yf)
{
    static const char *const fmt =
        ", \\\n     \"\" using (%s(%.10g)):(%s(%.10g)) with lines %s title \"%s\""
        ", \\\n     \"\" using (%s(%.10g)):(%s(%.10g)) with lines %s notitle";
    char title[96];
    if (c->limit_m > 0.0) {
        const double d = c->limit_m;
        snprintf(title, sizeof title, "requirement: ±%g m cross-track", d);
        ins_outfile_printf(o, fmt, xf, d, yf, d, "lw 2 lc \"#a50f15\"", title, xf, -d, yf, -d,
                           "lw 2 lc \"#a50f15\"");
    }
    const double d = birdseye_lane_m(c) / 2;
    snprintf(title, sizeof title, "lane edges (lane %g m%s)", 2 * d,
             c->lane_m > 0.0 ? "" : ", assumed");
    ins_outfile_printf(o, fmt, xf, d, yf, d, "dt 4 lw 2 lc \"#54278f\"", title, xf, -d, yf, -d,
                       "dt 4 lw 2 lc \"#54278f\"");
}

/* The plot command of one bird's-eye panel: truth and its 1σ bounds (3 series); with
 * paths, before them each iteration's estimated path, after them its end point (2n more;
 * the paths are not told apart at the scale of the whole path). */
static void gp_birdseye_plot(ins_outfile *o, const mc_plot_ctx *c, int paths)
{
    ins_outfile_printf(o, "plot ");
    if (paths) {
        ins_outfile_printf(
            o,
            "for [i=0:n_paths-1] \"%s\" using (column(sprintf(\"est%%d_e_m\", i))):"
            "(column(sprintf(\"est%%d_n_m\", i))) with lines lw 1 lc rgb \"#603182bd\" "
            "title (i == 0 ? sprintf(\"estimated, %%d iterations\", n_paths) : \"\"), \\\n     ",
            c->fig->csv);
    }
    ins_outfile_printf(
        o,
        "\"%s\" using \"true_e_m\":\"true_n_m\" with lines lw 2.5 lc \"black\" "
        "title \"truth\", \\\n"
        "     \"\" using (bound_e(1)):(bound_n(1)) with lines dt 2 lw 2 lc \"black\" "
        "title \"truth ± 1σ cross-track\", \\\n"
        "     \"\" using (bound_e(-1)):(bound_n(-1)) with lines dt 2 lw 2 lc \"black\" notitle",
        c->fig->csv);
    gp_birdseye_offsets(o, c, "offset_e", "offset_n");
    if (paths) {
        ins_outfile_printf(
            o, ", \\\n"
               "     for [i=0:n_paths-1] \"\" using (at_end(sprintf(\"est%%d_e_m\", i))):"
               "(at_end(sprintf(\"est%%d_n_m\", i))) with points pt 7 ps 0.6 "
               "lc rgb \"#08519c\" title (i == 0 ? \"where they stop\" : \"\")");
    }
    ins_outfile_printf(o, "\n");
}

/*
 * The left panel of the bird's-eye view: the whole stop unrolled, each iteration's lateral
 * offset from the true path (its estimate minus the truth on (−sin ψ, cos ψ): > 0 right)
 * against the distance driven along it, the lateral scale magnified, with the 1σ bounds and
 * the lane edges: where the car is in its lane all along the stop, on a straight stop too.
 */
static void gp_birdseye_unrolled(ins_outfile *o, const mc_plot_ctx *c)
{
    const double lane_half = birdseye_lane_m(c) / 2;
    ins_outfile_printf(
        o,
        "# distance along the true path up to this row (read in file order; row 0 starts it)\n"
        "dist(x) = ($0 == 0 ? (d_acc = 0, pn = column(\"true_n_m\"), pe = column(\"true_e_m\"), "
        "0) : (d_acc = d_acc + sqrt((column(\"true_n_m\") - pn)**2 + (column(\"true_e_m\") - "
        "pe)**2), pn = column(\"true_n_m\"), pe = column(\"true_e_m\"), d_acc))\n"
        "lat(i) = -(column(sprintf(\"est%%d_n_m\", i)) - column(\"true_n_m\")) * "
        "sin(column(\"true_yaw_rad\")) + (column(sprintf(\"est%%d_e_m\", i)) - "
        "column(\"true_e_m\")) * cos(column(\"true_yaw_rad\"))\n"
        "ident(d) = d\n"
        "dist_at(d) = dist(0)\n"
        "stats \"%s\" using (dist(0)) name \"D\" nooutput\n"
        "lat_span = max(max(4 * s_cross, %.10g), 0.5)\n"
        "set size 0.30, 0.57\n"
        "set origin 0.0, 0.28\n"
        "set xrange [-lat_span : lat_span]\n"
        "set yrange [0 : D_max + 0.02 * D_max + 1]\n"
        "lat_step = lat_span > 1.5 ? 1 : lat_span > 0.6 ? 0.5 : 0.2\n"
        "set xtics lat_step font \",9\"\n"
        "set title \"the whole stop, unrolled\\n(lateral scale magnified)\" font \",10\"\n"
        "set xlabel \"offset from the path (m), > 0: right\" font \",10\"\n"
        "set ylabel \"distance along the path (m)\" font \",10\"\n"
        "plot for [i=0:n_paths-1] \"%s\" using (lat(i)):(dist(0)) with lines lw 1 "
        "lc rgb \"#603182bd\" notitle, \\\n"
        "     \"\" using (0):(dist(0)) with lines lw 2.5 lc \"black\" notitle, \\\n"
        "     \"\" using (column(\"cross_sigma_m\")):(dist(0)) with lines dt 2 lw 2 "
        "lc \"black\" notitle, \\\n"
        "     \"\" using (-column(\"cross_sigma_m\")):(dist(0)) with lines dt 2 lw 2 "
        "lc \"black\" notitle",
        c->fig->csv, 1.25 * (c->limit_m > lane_half ? c->limit_m : lane_half), c->fig->csv);
    gp_birdseye_offsets(o, c, "ident", "dist_at");
    ins_outfile_printf(o, "\n");
}

/* Figure 2: bird's-eye view (seed Figure 2.13): the whole stop unrolled, the end magnified
 * with equal scales. */
static void gp_birdseye(ins_outfile *o, const mc_plot_ctx *c)
{
    ins_outfile_printf(
        o,
        "n_paths = %d\n"
        "# the first line names the columns (needed where a function reads them by name)\n"
        "set datafile columnheaders\n"
        "# the last row: true end position and the 1σ there\n"
        "stats \"%s\" using (t_end = column(\"t_s\"), n_end = column(\"true_n_m\"), "
        "e_end = column(\"true_e_m\"), "
        "s_along = column(\"along_sigma_m\"), s_cross = column(\"cross_sigma_m\"), 0) nooutput\n"
        "# 1σ cross-track bound: truth + s·σ_cross·(−sin ψ, cos ψ) in (N, E), s = ±1\n"
        "bound_n(s) = column(\"true_n_m\") - s * column(\"cross_sigma_m\") * "
        "sin(column(\"true_yaw_rad\"))\n"
        "bound_e(s) = column(\"true_e_m\") + s * column(\"cross_sigma_m\") * "
        "cos(column(\"true_yaw_rad\"))\n"
        "# a line beside the truth at cross-track distance d (requirement, lane edges)\n"
        "offset_n(d) = column(\"true_n_m\") - d * sin(column(\"true_yaw_rad\"))\n"
        "offset_e(d) = column(\"true_e_m\") + d * cos(column(\"true_yaw_rad\"))\n"
        "at_end(col) = column(\"t_s\") >= t_end ? column(col) : NaN\n"
        "max(a, b) = a > b ? a : b\n"
        "# the magnified end: 4σ, the requirement and a lane given by plot --lane-m in view\n"
        "zoom = max(max(4 * max(s_along, s_cross), 0.5), %.10g)\n"
        "set multiplot title run_title . \"\\nbird's-eye view of the stop\" noenhanced\n"
        "set grid\n"
        "unset key\n",
        sample_paths(c), c->fig->csv,
        1.2 * (c->limit_m > c->lane_m / 2 ? c->limit_m : c->lane_m / 2));
    gp_birdseye_unrolled(o, c);
    ins_outfile_printf(
        o, "set size ratio -1 0.70, 0.84\n"
           "set xtics autofreq font \",12\"\n"
           "set ytics autofreq\n"
           "set origin 0.30, 0.0\n"
           "set xrange [e_end - zoom : e_end + zoom]\n"
           "set yrange [n_end - zoom : n_end + zoom]\n"
           "set title sprintf(\"the end, north up, equal scales: ±%%.2g m around it\", zoom) "
           "font \",12\"\n"
           "set xlabel \"east (m)\" font \",12\"\n"
           "set ylabel \"north (m)\" font \",12\"\n"
           "# the key goes under the unrolled panel\n"
           "set key at screen 0.01, 0.25 left top Left reverse samplen 2 "
           "font \",9\"\n");
    gp_birdseye_plot(o, c, 1);
    ins_outfile_printf(o, "unset multiplot\n");
}

/* ---- figures of the budget, convergence, trade-off and Allan outputs ---- */

/* Index of column name in a header line "a,b,c" (no newline); -1 when absent. */
static int column_index(const char *line, const char *name)
{
    const size_t len = strlen(name);
    int i = 0;
    for (const char *p = line;; ++i) {
        const size_t w = strcspn(p, ",");
        if (w == len && strncmp(p, name, len) == 0) {
            return i;
        }
        if (p[w] == '\0') {
            return -1;
        }
        p += w + 1;
    }
}

/* Field i of a CSV line into out ("" when absent). */
static void field_of(const char *line, int i, char *out, size_t size)
{
    const char *p = line;
    for (int k = 0; k < i && p != NULL; ++k) {
        p = strchr(p, ',');
        p = p != NULL ? p + 1 : NULL;
    }
    const size_t w = p != NULL ? strcspn(p, ",\r\n") : 0;
    snprintf(out, size, "%.*s", (int)w, p != NULL ? p : "");
}

/* 1 when field i of line reads want (want NULL: any). */
static int field_is(const char *line, int i, const char *want)
{
    char v[128];
    if (want == NULL) {
        return 1;
    }
    field_of(line, i, v, sizeof v);
    return strcmp(v, want) == 0;
}

/*
 * dir/csv opened (ins_infile_open: a regular file, not a FIFO that would block) with its
 * header line read into header, size bytes, the line end cut off; NULL when the file cannot
 * be opened or is empty. Close with fclose.
 */
static FILE *open_csv(const char *dir, const char *csv, char *header, int size)
{
    char path[MC_PLOT_PATH_BYTES];
    snprintf(path, sizeof path, "%s/%s", dir, csv);
    FILE *f = NULL;
    if (ins_infile_open(path, "file", 0, &f, NULL, NULL) != INS_OK) {
        return NULL;
    }
    if (fgets(header, size, f) == NULL) {
        fclose(f);
        return NULL;
    }
    header[strcspn(header, "\r\n")] = '\0';
    return f;
}

/*
 * 1 when a row of dir/csv (allan.csv, psd.csv: small files) of that sensor
 * and axis (NULL: any axis) has a value > 0 in column col.
 */
static int any_positive(const char *dir, const char *csv, const char *sensor, const char *axis,
                        const char *col)
{
    char buf[4096], v[128];
    FILE *f = open_csv(dir, csv, buf, sizeof buf);
    if (f == NULL) {
        return 0;
    }
    const int is = column_index(buf, "sensor"), ia = column_index(buf, "axis"),
              ic = column_index(buf, col);
    int found = 0;
    while (!found && is >= 0 && ia >= 0 && ic >= 0 && fgets(buf, sizeof buf, f) != NULL) {
        if (field_is(buf, is, sensor) && field_is(buf, ia, axis)) {
            field_of(buf, ic, v, sizeof v);
            found = strtod(v, NULL) > 0.0;
        }
    }
    fclose(f);
    return found;
}

/* Axes of the budget bars: along, cross, down (the lane's; budget.csv's rows come sorted
 * by share of the cross-track variance, largest first, "all" last). */
static const char *const budget_chans[] = {"along", "cross", "down"};
#define N_BUDGET_CHANS (sizeof budget_chans / sizeof budget_chans[0])

/* Terms drawn as bars per panel; the rest are one bar "others". */
#define BUDGET_TOP_TERMS 8
/* Rows of budget.csv read (terms, "all"). */
#define BUDGET_MAX_ROWS 256

/* The quantities of a budget bar, per axis: budget.csv's column suffixes. */
enum { BV_SIGMA, BV_LO, BV_HI, BV_LIN, BV_CF, BV_SHARE, N_BV };
static const char *const budget_suffixes[N_BV] = {
    "_sigma_m", "_sigma_ci95_lo_m", "_sigma_ci95_hi_m", "_lin_sigma_m", "_cf_sigma_m", "_share"};

/* One row of budget.csv. */
typedef struct budget_row {
    char term[64];
    double v[N_BUDGET_CHANS][N_BV];
} budget_row;

/* The rows of dir/budget.csv into rows (at most max); their number, 0 when unreadable. */
static size_t budget_read(const mc_plot_ctx *c, budget_row *rows, size_t max)
{
    char line[8192], f[64];
    FILE *in = open_csv(c->dir, c->fig->csv, line, sizeof line);
    if (in == NULL) {
        return 0;
    }
    int col[N_BUDGET_CHANS][N_BV];
    const int iterm = column_index(line, "term");
    for (size_t a = 0; a < N_BUDGET_CHANS; ++a) {
        for (int q = 0; q < N_BV; ++q) {
            snprintf(f, sizeof f, "%s%s", budget_chans[a], budget_suffixes[q]);
            col[a][q] = column_index(line, f);
        }
    }
    size_t n = 0;
    while (iterm >= 0 && n < max && fgets(line, sizeof line, in) != NULL) {
        budget_row *r = &rows[n++];
        field_of(line, iterm, r->term, sizeof r->term);
        for (size_t a = 0; a < N_BUDGET_CHANS; ++a) {
            for (int q = 0; q < N_BV; ++q) {
                field_of(line, col[a][q], f, sizeof f);
                r->v[a][q] = col[a][q] >= 0 && f[0] != '\0' ? strtod(f, NULL) : 0.0;
            }
        }
    }
    fclose(in);
    return n;
}

/* 1 when row r is a noise term (not "all" nor the root sum of the rows). */
static int budget_is_term(const budget_row *r)
{
    return strcmp(r->term, "all") != 0 && strcmp(r->term, "root_sum_rows") != 0;
}

/* One bar of the datablock: label, 1σ, its 95 % interval (NaN: none), exact linear, closed
 * form, share of the axis's variance, and where its share label goes (m). */
static void budget_bar(ins_outfile *o, const char *label, const double *v)
{
    double right = v[BV_SIGMA];
    for (int q = BV_HI; q <= BV_CF; ++q) {
        right = v[q] > right ? v[q] : right;
    }
    ins_outfile_printf(o, "\"%s\"", label);
    for (int q = 0; q < N_BV; ++q) {
        if (isnan(v[q])) {
            ins_outfile_printf(o, " NaN"); /* gnuplot's word for it; no number is written */
        } else {
            ins_outfile_printf(o, " %.6g", v[q]);
        }
    }
    ins_outfile_printf(o, " %.6g\n", right);
}

/*
 * The datablock $ax of axis a: "all terms", the BUDGET_TOP_TERMS terms of the largest share
 * of that axis's variance, then "others (K terms)": the K other terms of a nonzero share,
 * their shares summed, their 1σ (Monte Carlo, exact linear, closed form) root-sum-squared
 * (the terms are independent, so their variances add), no interval. Returns the bars, and
 * the largest x drawn in *right_m.
 */
static int budget_block(ins_outfile *o, const budget_row *rows, size_t n, size_t a, double *right_m)
{
    int used[BUDGET_MAX_ROWS] = {0}, bars = 0;
    double others[N_BV] = {0.0, NAN, NAN, 0.0, 0.0, 0.0};
    size_t k_others = 0;
    ins_outfile_printf(o, "$%s << EOD\n", budget_chans[a]);
    for (size_t i = 0; i < n; ++i) {
        if (strcmp(rows[i].term, "all") == 0) {
            budget_bar(o, "all terms", rows[i].v[a]);
            ++bars;
        }
    }
    for (int t = 0; t < BUDGET_TOP_TERMS; ++t) { /* the largest remaining share, in turn */
        size_t best = n;
        for (size_t i = 0; i < n; ++i) {
            if (!used[i] && budget_is_term(&rows[i]) && rows[i].v[a][BV_SHARE] > 0.0 &&
                (best == n || rows[i].v[a][BV_SHARE] > rows[best].v[a][BV_SHARE])) {
                best = i;
            }
        }
        if (best == n) {
            break;
        }
        used[best] = 1;
        budget_bar(o, rows[best].term, rows[best].v[a]);
        ++bars;
    }
    for (size_t i = 0; i < n; ++i) {
        if (!used[i] && budget_is_term(&rows[i]) && rows[i].v[a][BV_SHARE] > 0.0) {
            ++k_others;
            others[BV_SHARE] += rows[i].v[a][BV_SHARE];
            static const int rss[] = {BV_SIGMA, BV_LIN, BV_CF};
            for (size_t j = 0; j < sizeof rss / sizeof rss[0]; ++j) {
                others[rss[j]] += rows[i].v[a][rss[j]] * rows[i].v[a][rss[j]];
            }
        }
    }
    if (k_others > 0) {
        char label[64];
        snprintf(label, sizeof label, "others (%zu terms)", k_others);
        others[BV_SIGMA] = sqrt(others[BV_SIGMA]);
        others[BV_LIN] = sqrt(others[BV_LIN]);
        others[BV_CF] = sqrt(others[BV_CF]);
        budget_bar(o, label, others);
        ++bars;
    }
    ins_outfile_printf(o, "EOD\n");
    *right_m = 0.0;
    for (size_t i = 0; i < n; ++i) {
        for (int q = BV_SIGMA; q <= BV_CF; ++q) {
            *right_m = rows[i].v[a][q] > *right_m ? rows[i].v[a][q] : *right_m;
        }
    }
    return bars;
}

/* One panel of the budget: horizontal bars of datablock $ax, largest on top (bars, right_m:
 * its number of bars and largest x, set by the script from gp_budget_data). */
static void budget_panel(ins_outfile *o, size_t a, int bottom)
{
    const char *ch = budget_chans[a];
    ins_outfile_printf(
        o,
        "set yrange [bars - 0.5 : -0.5]\n"
        "set xrange [0 : 1.3 * right_m]\n"
        "set title \"%s error at the final time\"\n"
        "%s"
        "plot $%s using (column(2) / 2):0:(column(2) / 2):(0.35):"
        "(bar_color(strcol(1))):ytic(spaced(strcol(1))) with boxxy lc rgb variable "
        "title \"Monte Carlo 1σ\", \\\n"
        "     $%s using 2:0:3:4 with xerrorbars pt 0 lw 1.5 lc \"black\" "
        "title \"its 95%% interval\", \\\n"
        "     $%s using 6:($0 - 0.4):(0):(0.8) with vectors nohead dt 2 lw 2.5 lc \"black\" "
        "title \"closed form\", \\\n"
        "     $%s using 5:0 with points pt 13 ps 1.3 lc \"#e6550d\" title \"exact linear\", "
        "\\\n"
        "     $%s using 8:0:(sprintf(\"  %%.1f %%%%\", 100 * column(7))) with labels left "
        "font \",10\" notitle\n"
        "unset key\n",
        a == 2   ? "down"
        : a == 1 ? "cross-track"
                 : "along-track",
        bottom ? "set xlabel \"1σ position error (m)\"\n" : "", ch, ch, ch, ch, ch);
}

/*
 * Figure 3: the error budget, one panel per navigation axis: horizontal bars of the terms
 * that matter (the BUDGET_TOP_TERMS largest shares of that axis's variance) and one bar for
 * the rest, each labelled with its share, the whole run's 1σ on top. The bars are written
 * into the script as datablocks (budget_block), from budget.csv.
 */
static void gp_budget(ins_outfile *o, const mc_plot_ctx *c)
{
    (void)c; /* the bars are the datablocks of gp_budget_data */
    ins_outfile_printf(
        o,
        "# term labels: gyro_x_arw -> gyro x arw\n"
        "spaced(s) = (p = strstrt(s, \"_\")) ? spaced(s[1:p-1] . \" \" . s[p+1:]) : s\n"
        "# gyro terms blue, accelerometer gray, hand-over (init) purple, all terms dark, "
        "others light\n"
        "bar_color(s) = s eq \"all terms\" ? 0x08306b : (s[1:4] eq \"gyro\" ? 0x3182bd : "
        "(s[1:4] eq \"init\" ? 0x756bb1 : (s[1:6] eq \"others\" ? 0xd9d9d9 : 0x969696)))\n"
        "set datafile separator whitespace\n"
        "set style fill solid 0.85 border lc \"black\"\n"
        "set grid xtics\n"
        "set ytics noenhanced font \",10\" nomirror\n"
        "set lmargin 20\n"
        "set rmargin 4\n"
        "set key bottom right Left reverse box opaque samplen 2 font \",9\"\n"
        "set multiplot layout 3,1 title run_title . \"\\nerror budget: 1σ per term, the %d "
        "largest shares of each axis's variance, the rest as others\\nbars: blue gyro, gray "
        "accelerometer, purple hand-over; %%: share of the variance\" "
        "noenhanced\n",
        BUDGET_TOP_TERMS);
    for (size_t a = 0; a < N_BUDGET_CHANS; ++a) {
        ins_outfile_printf(o, "bars = bars_%s; right_m = right_%s\n", budget_chans[a],
                           budget_chans[a]);
        budget_panel(o, a, a + 1 == N_BUDGET_CHANS);
    }
    ins_outfile_printf(o, "unset multiplot\n");
}

/* The datablocks of the budget figure (budget_block), one per axis, from budget.csv. */
static void gp_budget_data(ins_outfile *o, const mc_plot_ctx *c)
{
    budget_row *r = malloc(BUDGET_MAX_ROWS * sizeof *r);
    const size_t n = r != NULL ? budget_read(c, r, BUDGET_MAX_ROWS) : 0;
    ins_outfile_printf(o, "# the bars of each panel: term, 1σ, its 95%% interval, exact "
                          "linear, closed form, share, where the share's label goes (m)\n");
    for (size_t a = 0; a < N_BUDGET_CHANS; ++a) {
        double right_m;
        const int bars = budget_block(o, r, n, a, &right_m);
        ins_outfile_printf(o, "bars_%s = %d; right_%s = %.6g\n", budget_chans[a], bars,
                           budget_chans[a], right_m > 0.0 ? right_m : 1.0);
    }
    free(r);
}

/* Figure 6: convergence of the all-terms σ with the iterations. */
static void gp_convergence(ins_outfile *o, const mc_plot_ctx *c)
{
    ins_outfile_printf(
        o, "# rows of the run with every term on (term \"all\")\n"
           "all(col) = strcol(\"term\") eq \"all\" ? column(col) : NaN\n"
           "set grid\n"
           "set lmargin 12\n"
           "set multiplot layout 3,1 title run_title . \"\\nconvergence: 1σ at the final time "
           "against iterations, all terms\" noenhanced\n"
           "set key bottom right Right box opaque samplen 2 font \",10\"\n");
    for (size_t i = 0; i < N_ERROR_CHANS; ++i) {
        const char *ch = error_chans[i].chan;
        ins_outfile_printf(
            o,
            "set ylabel \"%s 1σ (m)\"\n"
            "%s"
            "plot \"%s\" using (all(\"iterations\")):(all(\"%s_sigma_m\") - "
            "column(\"%s_ci95_half_m\")):(all(\"%s_sigma_m\") + column(\"%s_ci95_half_m\")) "
            "with filledcurves fc \"#c6dbef\" title \"95%% confidence interval\", \\\n"
            "     \"\" using (all(\"iterations\")):(all(\"%s_sigma_m\")) with linespoints pt 7 "
            "lw 2 lc \"#08519c\" title \"Monte Carlo 1σ\", \\\n"
            "     \"\" using (all(\"iterations\")):(all(\"%s_lin_sigma_m\")) with lines dt 3 lw 2 "
            "lc \"#e6550d\" title \"exact linear\"\n"
            "unset key\n",
            error_chans[i].name, i + 1 == N_ERROR_CHANS ? "set xlabel \"iterations\"\n" : "",
            c->fig->csv, ch, ch, ch, ch, ch, ch);
    }
    ins_outfile_printf(o, "unset multiplot\n");
}

/* "cross_3sigma_m" -> "3σ cross-track error" (tradeoff.csv's third column). */
static void requirement_words(const char *col, char *out, size_t size)
{
    char axis[32] = "", k[32] = "";
    const char *u = strchr(col, '_');
    if (u == NULL || strstr(u, "sigma_m") == NULL) {
        snprintf(out, size, "%s", col);
        return;
    }
    snprintf(axis, sizeof axis, "%.*s", (int)(u - col), col);
    snprintf(k, sizeof k, "%.*s", (int)(strstr(u, "sigma_m") - u - 1), u + 1);
    for (size_t i = 0; i < N_ERROR_CHANS; ++i) {
        if (strcmp(axis, error_chans[i].chan) == 0) {
            snprintf(axis, sizeof axis, "%s", error_chans[i].name);
        }
    }
    snprintf(out, size, "%sσ %s error", k, axis);
}

/* Field i (0-based) of the CSV header ",a,b,c," into out. */
static void header_field(const char *header, int i, char *out, size_t size)
{
    field_of(header + 1, i, out, size);
}

/* The distinct t_s values (column 3) of dir/tradeoff.csv in file order, as printed. */
static int tradeoff_times(const mc_plot_ctx *c, char times[][32], int max)
{
    char line[512], t[32];
    FILE *f = open_csv(c->dir, c->fig->csv, line, sizeof line);
    int n = 0;
    if (f == NULL) {
        return 0;
    }
    while (fgets(line, sizeof line, f) != NULL) {
        field_of(line, 3, t, sizeof t);
        if (t[0] != '\0' && (n == 0 || strcmp(times[n - 1], t) != 0) && n < max) {
            snprintf(times[n++], 32, "%s", t);
        }
    }
    fclose(f);
    return n;
}

/* Axis label of a map column ("gyro_bis_dph" -> "gyro bias instability (°/h)"). */
static const char *tradeoff_label(const char *col)
{
    static const char *const labels[][2] = {
        {"gyro_arw_mdps_rthz", "gyro angle random walk (mdps/√Hz)"},
        {"gyro_bis_dph", "gyro bias instability (°/h)"},
        {"accel_vrw_ug_rthz", "accelerometer velocity random walk (µg/√Hz)"},
        {"accel_bis_ug", "accelerometer bias instability (µg)"}};
    for (size_t i = 0; i < sizeof labels / sizeof labels[0]; ++i) {
        if (strcmp(col, labels[i][0]) == 0) {
            return labels[i][1];
        }
    }
    return col;
}

/* Figure 5: trade-off map, white noise against bias instability, one frontier per time, and
 * the scene's own IMU (tradeoff_scene.csv) when it is there. */
static void gp_tradeoff(ins_outfile *o, const mc_plot_ctx *c)
{
    static const char *const colors[] = {"#006d2c", "#08519c", "#a63603", "#54278f",
                                         "#a50f15", "#252525", "#7f2704", "#3f007d"};
    char xcol[64], ycol[64], req[64], words[160], times[8][32];
    header_field(c->header, 0, xcol, sizeof xcol);
    header_field(c->header, 1, ycol, sizeof ycol);
    header_field(c->header, 2, req, sizeof req);
    requirement_words(req, words, sizeof words);
    const int n_times = tradeoff_times(c, times, 8);
    ins_outfile_printf(o,
                       "# the requirement: the value of %s (m) on the frontiers\n"
                       "stats \"%s\" using (limit_m = column(\"%s\"), 0) nooutput\n"
                       "at(t, col) = column(\"t_s\") == t ? column(col) : NaN\n"
                       "set grid\n"
                       "set xrange [0:*]\n"
                       "set yrange [0:*]\n"
                       "set key top right box opaque samplen 2 font \",10\"\n"
                       "set title run_title . sprintf(\"\\ntrade-off: pairs with %s = %%.3g m "
                       "(below a line: met at that time)\", limit_m) noenhanced\n"
                       "set xlabel \"%s\"\n"
                       "set ylabel \"%s\"\n"
                       "set style fill transparent solid 0.12 noborder\n"
                       "plot ",
                       req, c->fig->csv, req, words, tradeoff_label(xcol), tradeoff_label(ycol));
    for (int j = 0; j < n_times; ++j) {
        const char *col = colors[j % 8];
        ins_outfile_printf(o,
                           "%s\"%s\" using (at(%s, \"%s\")):(at(%s, \"%s\")) with filledcurves "
                           "x1 fc \"%s\" notitle, \\\n"
                           "     \"\" using (at(%s, \"%s\")):(at(%s, \"%s\")) with lines lw 2.5 "
                           "lc \"%s\" title \"t = %s s\"",
                           j == 0 ? "" : ", \\\n     ", c->fig->csv, times[j], xcol, times[j], ycol,
                           col, times[j], xcol, times[j], ycol, col, times[j]);
    }
    char scene_csv[MC_PLOT_PATH_BYTES];
    snprintf(scene_csv, sizeof scene_csv, "%s/tradeoff_scene.csv", c->dir);
    FILE *f = fopen(scene_csv, "r");
    if (f != NULL) {
        fclose(f);
        ins_outfile_printf(o,
                           ", \\\n     \"tradeoff_scene.csv\" every ::0::0 using \"%s\":\"%s\" "
                           "with points pt 7 ps 2 lc \"black\" title \"this scene's IMU\"",
                           xcol, ycol);
    }
    ins_outfile_printf(o, "\n");
}

/* A sensor of allan.csv / psd.csv: its name there, its plot unit and scale from SI. */
typedef struct allan_sensor {
    const char *name;       /* "gyro", "accel" */
    const char *adev_label; /* axis label of the deviation, with its plot unit */
    const char *psd_label;  /* axis label of the PSD, in that unit squared per Hz */
    const char *scale;      /* gnuplot expression: plot unit per SI unit (rad/s, m/s²) */
} allan_sensor;

static const allan_sensor allan_sensors[] = {
    {"gyro", "Allan deviation (°/h)", "PSD, two-sided ((°/h)²/Hz)", "180 / pi * 3600"},
    {"accel", "Allan deviation (µg)", "PSD, two-sided (µg²/Hz)", "1 / 9.80665e-6"},
};
#define N_ALLAN_SENSORS (sizeof allan_sensors / sizeof allan_sensors[0])

/* Fitted columns of allan.csv (strapsim allan: the fit's terms and their sum). */
static const char *const allan_fit_terms[][2] = {
    {"fit_white", "white"},
    {"fit_bis", "bias instability"},
    {"fit_rrw", "rate random walk"},
    {"fit_ramp", "rate ramp"},
};
#define N_ALLAN_FIT_TERMS (sizeof allan_fit_terms / sizeof allan_fit_terms[0])

/*
 * The fit on the Allan panel: its sum per axis (dash-dot, the axis's colour,
 * over the cluster times the fit used: fit_used = 1) and the fitted terms of
 * axis x (thin, the colour of axis x).
 */
static void gp_allan_fit(ins_outfile *o, const mc_plot_ctx *c, const allan_sensor *s,
                         const char *csv, const char *const *colors)
{
    static const char *const axes[] = {"x", "y", "z"};
    int first = 1;
    for (int a = 0; a < 3; ++a) {
        if (!any_positive(c->dir, csv, s->name, axes[a], "fit_total")) {
            continue;
        }
        ins_outfile_printf(o,
                           ", \\\n     \"%s\" using \"tau_s\":(column(\"fit_used\") > 0 ? "
                           "on(\"%s\", \"fit_total\") : NaN) with lines dt 4 lw 2.5 lc \"%s\" "
                           "%s",
                           csv, axes[a], colors[a],
                           first ? "title \"fit, sum of terms\"" : "notitle");
        first = 0;
    }
    for (size_t t = 0; t < N_ALLAN_FIT_TERMS; ++t) {
        if (any_positive(c->dir, csv, s->name, "x", allan_fit_terms[t][0])) {
            ins_outfile_printf(o,
                               ", \\\n     \"%s\" using \"tau_s\":(on(\"x\", \"%s\")) with lines "
                               "dt %zu lw 1 lc \"%s\" title \"fit: %s (x)\"",
                               csv, allan_fit_terms[t][0], t + 2, colors[0], allan_fit_terms[t][1]);
        }
    }
}

/*
 * The theory lines of axis x other than the total: the column theory_<name>
 * of each kind with an Allan line (ins_noise_kinds.h), thin and grey, with
 * the row's legend name, dash types 3, 4, ... in table order.
 */
static void gp_allan_terms(ins_outfile *o, const mc_plot_ctx *c, const allan_sensor *s,
                           const char *csv, const char *xcol)
{
    size_t t = 0;
    for (int k = 0; k < INS_N_KINDS; ++k) {
        const ins_noise_kind *kind = &ins_noise_kinds[k];
        if (kind->adev == NULL) {
            continue;
        }
        char col[64];
        snprintf(col, sizeof col, "theory_%s", kind->name);
        if (any_positive(c->dir, csv, s->name, "x", col)) {
            ins_outfile_printf(o,
                               ", \\\n     \"%s\" using \"%s\":(on(\"x\", \"%s\")) with lines "
                               "dt %zu lw 1.5 lc \"gray40\" title \"%s (x)\"",
                               csv, xcol, col, t + 3, kind->title);
        }
        t++;
    }
}

/* One panel: measured curve and theory total per axis, the terms of axis x. */
static void gp_allan_panel(ins_outfile *o, const mc_plot_ctx *c, const allan_sensor *s,
                           const char *csv, int psd)
{
    static const char *const axes[] = {"x", "y", "z"};
    static const char *const colors[] = {"#1f77b4", "#d62728", "#2ca02c"};
    const char *xcol = psd ? "f_hz" : "tau_s", *ycol = psd ? "psd2_per_hz" : "adev";
    const char *pw = psd ? "**2" : "";
    if (!any_positive(c->dir, csv, s->name, NULL, ycol)) {
        return; /* nothing of this sensor in csv: the panel stays empty */
    }
    ins_outfile_printf(o,
                       "sc = %s\n"
                       "on(ax, col) = strcol(\"sensor\") eq \"%s\" && strcol(\"axis\") eq ax ? "
                       "column(col) * (sc)%s : NaN\n"
                       "set xlabel \"%s\"\n"
                       "set ylabel \"%s\"\n"
                       "set title \"%s %s\"\n"
                       "# the key bottom left, below the curves: the range extends down for it\n"
                       "set key bottom left Left reverse box opaque samplen 2 font \",8\"\n"
                       "set offsets 0, 0, 0, graph 0.7\n"
                       "plot ",
                       s->scale, s->name, pw, psd ? "frequency (Hz)" : "cluster time τ (s)",
                       psd ? s->psd_label : s->adev_label, s->name,
                       psd ? "power spectral density" : "Allan deviation");
    int first = 1;
    for (int a = 0; a < 3; ++a) {
        if (!any_positive(c->dir, csv, s->name, axes[a], ycol)) {
            continue;
        }
        ins_outfile_printf(
            o,
            "%s\"%s\" using \"%s\":(on(\"%s\", \"%s\")) with %s lw 1.5 lc \"%s\" "
            "title \"%s axis\", \\\n"
            "     \"\" using \"%s\":(on(\"%s\", \"theory_total\")) with lines dt 2 lw 2 "
            "lc \"black\" %s",
            first ? "" : ", \\\n     ", csv, xcol, axes[a], ycol,
            psd ? "lines" : "linespoints pt 7 ps 0.5", colors[a], axes[a], xcol, axes[a],
            first ? "title \"theory, all terms\"" : "notitle");
        first = 0;
    }
    gp_allan_terms(o, c, s, csv, xcol);
    if (!psd) {
        gp_allan_fit(o, c, s, csv, colors);
    }
    ins_outfile_printf(o, "\n");
}

/* Figure 4: Allan deviation and PSD beside it, one row per sensor. */
static void gp_allan(ins_outfile *o, const mc_plot_ctx *c)
{
    unsigned rows = 0;
    for (size_t i = 0; i < N_ALLAN_SENSORS; ++i) {
        rows += any_positive(c->dir, c->fig->csv, allan_sensors[i].name, NULL, "adev");
    }
    ins_outfile_printf(o,
                       "set logscale xy\n"
                       "set format xy \"10^{%%L}\"\n"
                       "set grid xtics ytics\n"
                       "set multiplot layout %u,2 title run_title . \"\\nsensor noise: Allan "
                       "deviation and spectral density\" noenhanced\n",
                       rows ? rows : 1);
    for (size_t i = 0; i < N_ALLAN_SENSORS; ++i) {
        const allan_sensor *s = &allan_sensors[i];
        if (!any_positive(c->dir, c->fig->csv, s->name, NULL, "adev")) {
            continue;
        }
        gp_allan_panel(o, c, s, "allan.csv", 0);
        gp_allan_panel(o, c, s, "psd.csv", 1);
    }
    ins_outfile_printf(o, "unset multiplot\n");
}

/* A row of compare.csv after its first field, the quoted candidate label "...", (the row
 * itself when it does not start with one). */
static const char *after_label(const char *row)
{
    const char *p = row[0] == '"' ? strstr(row + 1, "\",") : NULL;
    return p != NULL ? p + 2 : row;
}

/* The distinct t_s values (column 1) of dir/compare.csv, as printed; their number. */
static int compare_times(const mc_plot_ctx *c, char times[][32], int max)
{
    char line[4096], t[32];
    FILE *f = open_csv(c->dir, c->fig->csv, line, sizeof line);
    if (f == NULL) {
        return 0;
    }
    int n = 0;
    while (fgets(line, sizeof line, f) != NULL) {
        field_of(after_label(line), 0, t, sizeof t);
        int seen = 0;
        for (int i = 0; i < n; ++i) {
            seen |= strcmp(times[i], t) == 0;
        }
        if (t[0] != '\0' && !seen && n < max) {
            snprintf(times[n++], 32, "%s", t);
        }
    }
    fclose(f);
    return n;
}

/* 1 when the first data row of compare.csv has a Monte-Carlo 3σ (compare --mc). */
static int compare_has_mc(const mc_plot_ctx *c)
{
    char line[4096], v[64], row[4096];
    FILE *f = open_csv(c->dir, c->fig->csv, line, sizeof line);
    if (f == NULL) {
        return 0;
    }
    int has = 0;
    const int i = column_index(line, "along_mc_3sigma_m");
    if (i > 0 && fgets(row, sizeof row, f) != NULL) {
        field_of(after_label(row), i - 1, v, sizeof v);
        has = v[0] != '\0';
    }
    fclose(f);
    return has;
}

/* The end of a plot line: the requirement 3σ <= limit_m (compare, modes, plot --limit-m) as a
 * horizontal line when there is one, then the newline. */
static void gp_limit_line(ins_outfile *o, const mc_plot_ctx *c)
{
    if (c->limit_m > 0.0) {
        ins_outfile_printf(o,
                           ", \\\n     %.10g with lines lw 2.5 lc \"#a50f15\" title "
                           "\"requirement: 3σ within %g m\"",
                           c->limit_m, c->limit_m);
    }
    ins_outfile_printf(o, "\n");
}

/*
 * Figure 7: the candidates of `compare` side by side: 3σ along, cross and
 * down per candidate (and time), the Monte Carlo's with --mc, else the exact
 * linear prediction's, on a log scale, against the requirement line (compare
 * --limit-m, or plot --limit-m).
 */
static void gp_compare(ins_outfile *o, const mc_plot_ctx *c)
{
    static const char *const colors[] = {"#1f77b4", "#d62728", "#2ca02c"};
    char times[8][32], when[300] = "";
    const int n_times = compare_times(c, times, 8);
    for (int j = 0; j < n_times; ++j) {
        const size_t len = strlen(when);
        snprintf(when + len, sizeof when - len, "%s%s", j == 0 ? "" : ", ", times[j]);
    }
    const int mc = compare_has_mc(c);
    const char *kind = mc ? "mc_3sigma_m" : "lin_3sigma_m";
    ins_outfile_printf(o,
                       "# bars: 3σ of each candidate (%s), three per candidate and time\n"
                       "ntimes = %d\n"
                       "label(s, t) = ntimes > 1 ? sprintf(\"%%s, %%g s\", s, t) : s\n"
                       "set style fill solid 0.85 border lc \"black\"\n"
                       "set boxwidth 0.8\n"
                       "set logscale y\n"
                       "set grid ytics mytics\n"
                       "set xrange [-0.8:*]\n"
                       "set xtics noenhanced rotate by 30 right font \",10\"\n"
                       "set ylabel \"3σ position error (m)\"\n"
                       "set bmargin 10\n"
                       "set lmargin 14\n"
                       "# the key under the candidates' names, clear of the title\n"
                       "set key below center horizontal samplen 2 font \",10\"\n"
                       "set title run_title . \"\\ncandidates: 3σ %s at t = %s s\" noenhanced\n"
                       "plot ",
                       mc ? "Monte Carlo" : "exact linear prediction", n_times,
                       mc ? "(Monte Carlo)" : "(exact linear prediction)", when);
    static const char *const chans[] = {"along", "cross", "down"};
    for (int i = 0; i < 3; ++i) {
        ins_outfile_printf(o,
                           "%s\"%s\" using ($0 * 4 + %d):\"%s_%s\":(0.9)%s with boxes "
                           "lc \"%s\" title \"%s%s\"",
                           i == 0 ? "" : ", \\\n     ", c->fig->csv, i, chans[i], kind,
                           i == 1 ? ":xtic(label(strcol(1), column(2)))" : "", colors[i], chans[i],
                           i < 2 ? "-track" : "");
    }
    gp_limit_line(o, c);
}

/*
 * Figure 8: `strapsim modes`: 3σ along (top) and cross (bottom) against time
 * of the three navigation modes, the EKF's own 3σ (its covariance) dashed
 * beside its Monte Carlo, the fused filter's (ekf_gnss, when modes.csv has
 * it: absolute, and since the outage dashed), and the requirement line
 * (modes --limit-m).
 */
static void gp_modes_panel(ins_outfile *o, const mc_plot_ctx *c, const char *chan, int bottom)
{
    static const char *const modes[][3] = {{"free_inertial", "free inertial", "#1f77b4"},
                                           {"dead_reckoning", "dead reckoning", "#ff7f0e"},
                                           {"ekf", "EKF", "#2ca02c"}};
    ins_outfile_printf(o, "set ylabel \"3σ %s-track (m)\"\n%s", chan,
                       bottom ? "set xlabel \"time (s)\"\n" : "unset xlabel\n");
    ins_outfile_printf(o, "plot ");
    for (int i = 0; i < 3; ++i) {
        ins_outfile_printf(o,
                           "%s\"%s\" using 1:(3*column(\"%s_%s_sigma_m\")) with lines lw 2.5 "
                           "lc \"%s\" title \"%s (Monte Carlo)\"",
                           i == 0 ? "" : ", \\\n     ", c->fig->csv, modes[i][0], chan, modes[i][2],
                           modes[i][1]);
    }
    ins_outfile_printf(o,
                       ", \\\n     \"%s\" using 1:(3*column(\"ekf_filter_%s_sigma_m\")) with "
                       "lines lw 2 dt 2 lc \"#2ca02c\" title \"EKF (its own covariance)\"",
                       c->fig->csv, chan);
    if (has_column(c, "ekf_gnss_along_sigma_m")) { /* a scene with a gnss: receiver */
        ins_outfile_printf(o,
                           ", \\\n     \"%s\" using 1:(3*column(\"ekf_gnss_%s_sigma_m\")) with "
                           "lines lw 2.5 lc \"#9467bd\" title \"GNSS-aided drive, then the stop "
                           "(absolute)\", \\\n     \"%s\" using "
                           "1:(3*column(\"ekf_gnss_since_outage_%s_sigma_m\")) with lines lw 2 "
                           "dt 2 lc \"#9467bd\" title \"the same, since the outage\"",
                           c->fig->csv, chan, c->fig->csv, chan);
    }
    gp_limit_line(o, c);
}

static void gp_modes(ins_outfile *o, const mc_plot_ctx *c)
{
    ins_outfile_printf(o, "set grid\n"
                          "set key top left Left reverse box opaque samplen 2 font \",10\"\n"
                          "set lmargin 12\n"
                          "# from 0, and room above the highest line (the requirement too)\n"
                          "set yrange [0:*]\n"
                          "set offsets 0, 0, graph 0.12, 0\n"
                          "set multiplot layout 2,1 title run_title . \"\\nfree inertial, dead "
                          "reckoning and EKF-aided: 3σ position error\" noenhanced\n");
    gp_modes_panel(o, c, "along", 0);
    ins_outfile_printf(o, "unset key\n"); /* the first panel's key serves both */
    gp_modes_panel(o, c, "cross", 1);
    ins_outfile_printf(o, "unset multiplot\n");
}

static const mc_plot_figure figures[] = {
    {"error_vs_time", "error_vs_time.csv", "a run with outputs: [error_vs_time]", "run", 800, 960,
     gp_error_vs_time, NULL},
    {"error_vs_time_loglog", "error_vs_time.csv", "a run with outputs: [error_vs_time]", "run", 800,
     720, gp_error_loglog, NULL},
    {"birdseye", "samples.csv", "a run with outputs: [samples]", "run", 800, 640, gp_birdseye,
     NULL},
    {"budget", "budget.csv", "strapsim budget", "budget", 800, 1000, gp_budget, gp_budget_data},
    {"allan", "allan.csv", "strapsim allan", "allan", 800, 760, gp_allan, NULL},
    {"tradeoff", "tradeoff.csv", "strapsim tradeoff -o DIR", "tradeoff", 800, 600, gp_tradeoff,
     NULL},
    {"convergence", "convergence.csv", "strapsim budget", "budget", 800, 900, gp_convergence, NULL},
    {"compare", "compare.csv", "strapsim compare -o DIR", "compare", 800, 600, gp_compare, NULL},
    {"modes", "modes.csv", "strapsim modes", "modes", 800, 900, gp_modes, NULL},
};
#define N_FIGURES (sizeof figures / sizeof figures[0])

const mc_plot_figure *mc_plot_figure_list(size_t *n)
{
    *n = N_FIGURES;
    return figures;
}

void mc_plot_write_gp(ins_outfile *o, const mc_plot_ctx *c)
{
    gp_begin(o, c);
    c->fig->body(o, c);
    gp_end(o);
}
