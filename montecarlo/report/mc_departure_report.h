/*
 * mc_departure_report.h - the lane-departure and overrun probabilities of a run
 * (mc_departure.h) in the run's table, summary.csv and --json (doc/departure.md).
 */
#ifndef MC_DEPARTURE_REPORT_H
#define MC_DEPARTURE_REPORT_H

#include <stdio.h>

#include "ins_outfile.h"
#include "mc_departure.h"

/* What a run knows of its departure probabilities: NULL members when it has none. */
typedef struct mc_departure_in {
    const mc_lane *lane;             /* the scene's lane (on = 0: nothing asked) */
    const mc_departure_mc *mc;       /* the Monte Carlo's answers, or NULL */
    const mc_departure_exact *exact; /* the exact linear Gaussian ones, or NULL */
} mc_departure_in;

/*
 * mc_departure_of_run - the answers of the finished run res of scene on tr for its report: the
 * Monte Carlo's into *mc from the iterations' extremes (left out when res->ext is NULL: a
 * resumed run keeps none), the exact ones into *exact on the run's own stop (res->stop_first,
 * mc_departure_exact_run). Returned: the lane and what is there (nothing with the lane off);
 * *ext_kept 0 when the Monte Carlo's are left out, why the reason when the exact ones are
 * (why->msg "" otherwise).
 */
mc_departure_in mc_departure_of_run(const mc_scene *scene, const traj *tr, const mc_result *res,
                                    mc_departure_mc *mc, mc_departure_exact *exact, int *ext_kept,
                                    ins_err *why);

/* The number of summary.csv columns mc_departure_csv_cells writes (each led by a comma). */
#define MC_DEPARTURE_CSV_COLS 6

/* mc_departure_csv_header - ",margin_m,p_mc,p_mc_ci95_lo,p_mc_ci95_hi,p_exact,p_exact_err3". */
void mc_departure_csv_header(ins_outfile *o);

/* mc_departure_csv_cells - the columns of answer i (i < 0: empty ones). */
void mc_departure_csv_cells(ins_outfile *o, const mc_departure_in *d, int i);

/* mc_departure_asked - 1 when answer i has a margin (a row of its own in summary.csv). */
int mc_departure_asked(const mc_departure_in *d, int i);

/* mc_departure_print - the table of the asked answers (nothing when none is). */
void mc_departure_print(FILE *out, const mc_departure_in *d);

/*
 * mc_departure_json - ", \"departure\": {\"left\": {\"margin_m\", \"p_mc\", \"p_mc_ci95_lo\",
 * \"p_mc_ci95_hi\", \"p_exact\", \"p_exact_err3\", \"n_times\"}, ...}" with the asked ones
 * (nothing when none is).
 */
void mc_departure_json(FILE *out, const mc_departure_in *d);

#endif
