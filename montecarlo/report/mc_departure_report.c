/* mc_departure_report.c - the departure probabilities in the outputs (mc_departure_report.h). */
#include "mc_departure_report.h"

#include <math.h>

#include "mc_fmt.h"
#include "mc_json.h"

int mc_departure_asked(const mc_departure_in *d, int i)
{
    return d != NULL && d->lane != NULL && i >= 0 && i < MC_DEP_N &&
           mc_dep_margin_m(d->lane, i) > 0.0;
}

/* The six values of answer i: margin, MC p and interval, exact p and err3 (NaN: none). */
static void values_of(const mc_departure_in *d, int i, double v[MC_DEPARTURE_CSV_COLS])
{
    for (int j = 0; j < MC_DEPARTURE_CSV_COLS; ++j) {
        v[j] = NAN;
    }
    if (!mc_departure_asked(d, i)) {
        return;
    }
    v[0] = mc_dep_margin_m(d->lane, i);
    if (d->mc != NULL) {
        v[1] = d->mc->p[i], v[2] = d->mc->lo[i], v[3] = d->mc->hi[i];
    }
    if (d->exact != NULL) {
        v[4] = d->exact->p[i], v[5] = d->exact->err3[i];
    }
}

void mc_departure_csv_header(ins_outfile *o)
{
    ins_outfile_printf(o, ",margin_m,p_mc,p_mc_ci95_lo,p_mc_ci95_hi,p_exact,p_exact_err3");
}

void mc_departure_csv_cells(ins_outfile *o, const mc_departure_in *d, int i)
{
    double v[MC_DEPARTURE_CSV_COLS];
    values_of(d, i, v);
    for (int j = 0; j < MC_DEPARTURE_CSV_COLS; ++j) {
        mc_fmt_csv_num(o, i >= 0 ? v[j] : NAN);
    }
}

void mc_departure_print(FILE *out, const mc_departure_in *d)
{
    int any = 0;
    for (int i = 0; i < MC_DEP_N; ++i) {
        any |= mc_departure_asked(d, i);
    }
    if (!any) {
        return;
    }
    fprintf(out, "departure over the stop: P(the error passes the margin at some sample) "
                 "(doc/departure.md):\n");
    fprintf(out, "  %-8s %9s %10s %23s %10s %9s\n", "side", "margin m", "MC", "95% CI (Clopper-P.)",
            "exact", "+-err3");
    for (int i = 0; i < MC_DEP_N; ++i) {
        if (!mc_departure_asked(d, i)) {
            continue;
        }
        double v[MC_DEPARTURE_CSV_COLS];
        values_of(d, i, v);
        char b[5][24];
        fprintf(out, "  %-8s %9.3f %10s   [%9s, %9s] %10s %9s\n", mc_dep_names[i], v[0],
                mc_fmt_cell(b[0], 24, "%.5f", v[1]), mc_fmt_cell(b[1], 24, "%.5f", v[2]),
                mc_fmt_cell(b[2], 24, "%.5f", v[3]), mc_fmt_cell(b[3], 24, "%.5f", v[4]),
                mc_fmt_cell(b[4], 24, "%.1e", v[5]));
    }
    if (d->exact != NULL) {
        fprintf(out,
                "exact: the linear Gaussian error at %zu samples (every %.3f s), Genz's "
                "rectangle probability with its 3-standard-error bound\n",
                d->exact->n_times, d->exact->grid_dt_s);
    }
}

void mc_departure_json(FILE *out, const mc_departure_in *d)
{
    static const char *const keys[MC_DEPARTURE_CSV_COLS] = {
        "margin_m", "p_mc", "p_mc_ci95_lo", "p_mc_ci95_hi", "p_exact", "p_exact_err3"};
    int first = 1;
    for (int i = 0; i < MC_DEP_N; ++i) {
        if (!mc_departure_asked(d, i)) {
            continue;
        }
        double v[MC_DEPARTURE_CSV_COLS];
        values_of(d, i, v);
        fprintf(out, "%s\"%s\": {", first ? ",\n \"departure\": {" : ",\n  ", mc_dep_names[i]);
        first = 0;
        for (int j = 0; j < MC_DEPARTURE_CSV_COLS; ++j) {
            mc_json_key_number(out, keys[j], v[j], ", ");
        }
        fprintf(out, "\"n_times\": %zu}", d->exact != NULL ? d->exact->n_times : (size_t)0);
    }
    if (!first) {
        fprintf(out, "}");
    }
}

mc_departure_in mc_departure_of_run(const mc_scene *scene, const traj *tr, const mc_result *res,
                                    mc_departure_mc *mc, mc_departure_exact *exact, int *ext_kept,
                                    ins_err *why)
{
    mc_departure_in d = {&scene->lane, NULL, NULL};
    why->msg[0] = '\0';
    *ext_kept = 1;
    if (!scene->lane.on) {
        return d;
    }
    if (res->ext != NULL) {
        mc_departure_mc_of(&scene->lane, res->ext, res->iterations, 0.95, mc);
        d.mc = mc;
    } else {
        *ext_kept = 0;
    }
    ins_err e;
    if (mc_departure_exact_run(scene, tr, res->stop_first, exact, &e) == INS_OK) {
        d.exact = exact;
    } else {
        *why = e;
    }
    return d;
}
