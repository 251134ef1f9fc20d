/*
 * mc_run_gnss.c - a run's files of its mode: the mode's own, and the bridging time and the
 * outage start sweep of an ekf_gnss run (mc_run_gnss.h).
 */
#include "mc_run_gnss.h"

#include <stdlib.h>

#include "mc_gnss_report.h"
#include "mc_mode.h"
#include "mc_mpi.h"

/* The sweep of cfg's scene into out->rows and sweep.csv in dir. */
static ins_status run_sweep(const mc_run_cfg *cfg, const char *dir, mc_run_gnss_out *out,
                            ins_err *err)
{
    const size_t n = mc_gnss_sweep_count(cfg->scene);
    if (n == 0) {
        return INS_OK;
    }
    if (mc_mpi_size() > 1) {
        ins_err_set(err,
                    "%s: gnss.sweep_s: the outage start sweep runs on one process (expected a "
                    "run without mpirun, or the scene without sweep_s)",
                    cfg->scene->gnss.sweep_at);
        return INS_ERR_INPUT;
    }
    out->rows = calloc(n, sizeof *out->rows);
    if (out->rows == NULL) {
        ins_err_set(err, "gnss.sweep_s: out of memory for %zu starts", n);
        return INS_ERR_NOMEM;
    }
    if (cfg->progress) {
        fprintf(stderr, "strapsim: outage start sweep: %zu Monte Carlos of %ld iterations\n", n,
                cfg->iterations);
    }
    ins_status st = mc_gnss_sweep_run(cfg, out->rows, err);
    if (st == INS_OK) {
        out->n_rows = n;
        st = mc_gnss_sweep_write(dir, out->rows, n, err);
    }
    return st;
}

/* The bridging time of an ekf_gnss run, its sweep (sweep.csv into dir) and its run.json keys;
 * files: where out->files goes on. */
static ins_status gnss_outputs(const mc_run_cfg *cfg, const mc_result *res, const char *dir,
                               mc_run_gnss_out *out, size_t files, ins_err *err)
{
    out->on = 1;
    out->files[files++] = "gnss_handover_corr.csv"; /* written by the mode's write_extra */
    const double margin = mc_gnss_margin_m(cfg->scene, &out->margin_src);
    ins_status st =
        mc_gnss_bridging(res->acc, cfg->tr->t_s[0], cfg->tr->dt_s, margin, &out->bridge, err);
    if (st == INS_OK) {
        st = run_sweep(cfg, dir, out, err);
    }
    if (st == INS_OK && out->n_rows > 0) {
        out->files[files] = MC_GNSS_SWEEP_FILE;
    }
    if (st == INS_OK) {
        mc_gnss_report_json(out->json, sizeof out->json, &out->bridge, out->margin_src, out->rows,
                            out->n_rows);
    }
    return st;
}

ins_status mc_run_mode_outputs(const mc_run_cfg *cfg, const mc_result *res, const char *dir,
                               mc_run_gnss_out *out, ins_err *err)
{
    const mc_mode *mode = mc_mode_of_cfg(cfg);
    size_t files = 0;
    if (mode->write_extra != NULL) {
        ins_status st = mode->write_extra(res->acc, cfg->tr->t_s[0], cfg->tr->dt_s, dir, err);
        if (st != INS_OK) {
            return st;
        }
        if (mode->extra_file != NULL) {
            out->files[files++] = mode->extra_file;
        }
    }
    return mode->id == MC_NAV_EKF_GNSS ? gnss_outputs(cfg, res, dir, out, files, err) : INS_OK;
}

void mc_run_gnss_print(FILE *fp, const mc_run_cfg *cfg, const mc_run_gnss_out *out)
{
    if (!out->on) {
        return;
    }
    const char *stop = cfg->scene->gnss.stop == MC_GNSS_STOP_FREE_INERTIAL
                           ? "free inertial"
                           : "the filter on wheel speed and NHC";
    mc_gnss_bridge_print(fp, &out->bridge, out->margin_src, stop);
    mc_gnss_sweep_print(fp, out->rows, out->n_rows);
}

void mc_run_gnss_free(mc_run_gnss_out *out)
{
    free(out->rows);
    out->rows = NULL;
    out->n_rows = 0;
}
