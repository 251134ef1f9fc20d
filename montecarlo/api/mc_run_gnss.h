/*
 * mc_run_gnss.h - private to montecarlo/: the files a finished run writes for its navigation
 * mode beside the report, the same for `strapsim run -o DIR` (cli/cmd_run.c) and for the
 * library's run with an output directory (strapsim.c): the mode's own file (mc_mode.write_extra:
 * ekf_consistency.csv, gnss_handover.csv and gnss_handover_corr.csv), and for navigation mode
 * ekf_gnss (doc/gnss.md) the bridging time of the run, the outage start sweep (gnss.sweep_s,
 * one Monte Carlo per start) with sweep.csv, their print and their keys of run.json.
 */
#ifndef MC_RUN_GNSS_H
#define MC_RUN_GNSS_H

#include <stdio.h>

#include "ins_status.h"
#include "mc_gnss_sweep.h"
#include "mc_run.h"

/* What run writes and prints for its mode (zero: nothing). */
typedef struct mc_run_gnss_out {
    int on;                  /* 1: an ekf_gnss run */
    mc_gnss_bridge bridge;   /* its bridging time */
    const char *margin_src;  /* where the margin came from (mc_gnss_margin_m) */
    mc_gnss_sweep_row *rows; /* the sweep's starts (malloc'd), NULL: no sweep */
    size_t n_rows;
    const char *files[4]; /* the files written beside run.json (the mode's extra_file first),
                             NULL-terminated */
    char json[2048];      /* ekf_gnss: the keys of run.json (mc_gnss_report_json) */
} mc_run_gnss_out;

/*
 * mc_run_mode_outputs - for a finished run cfg with result res: the mode's own file into dir
 * (its write_extra, when it has one), and for an ekf_gnss run the bridging time from res and the
 * sweep when the scene asks for one (refused under mpirun with more than one rank: it runs on
 * the rank that writes), sweep.csv into dir; out->files lists what was written. Every file goes
 * through the atomic writer (ins_outfile.h). INS_OK, or the first error (out then holds what to
 * free).
 */
ins_status mc_run_mode_outputs(const mc_run_cfg *cfg, const mc_result *res, const char *dir,
                               mc_run_gnss_out *out, ins_err *err);

/* mc_run_gnss_print - its lines after the mode's notes (nothing when out->on is 0). */
void mc_run_gnss_print(FILE *fp, const mc_run_cfg *cfg, const mc_run_gnss_out *out);

/* mc_run_gnss_free - release what mc_run_mode_outputs allocated (not out itself). */
void mc_run_gnss_free(mc_run_gnss_out *out);

#endif
