/*
 * mc_modes_run.h - private to montecarlo/: `strapsim modes` without its options and its signal
 * handlers, the same for the command (cli/cmd_modes.c) and for the library
 * (strapsim_modes_json, strapsim.c): one scene free inertial, dead reckoned and EKF-aided, and
 * for a scene in navigation mode ekf_gnss (a gnss: receiver and outage_s) the fused filter
 * (the GNSS-aided drive, then the stop from its own hand-over; doc/gnss.md); each row's budget,
 * the files modes.csv, modes_budget.csv and run.json, the table and the --json object
 * (doc/output.md).
 *
 *   mc_modes_out m = {0};
 *   st = mc_modes_prepare(cfg.scene, cfg.tr, &m, &e);
 *   st = st == INS_OK ? mc_modes_run(&cfg, nb, NULL, &m, &done, &e) : st;
 *   if (st == INS_OK) mc_modes_print_json(stdout, &cfg, &m, dir);
 *   mc_modes_free(&m);
 */
#ifndef MC_MODES_RUN_H
#define MC_MODES_RUN_H

#include <stdio.h>

#include "ins_status.h"
#include "mc_budget.h"
#include "mc_predict.h"
#include "mc_run.h"
#include "mc_scene.h"
#include "traj.h"
#include "traj_nav.h"

/* The rows: free inertial, dead reckoning, ekf, and for an ekf_gnss scene ekf_gnss. */
#define MC_MODES_MAX_ROWS 4

/* Iterations of each Monte Carlo of the EKF's budget by default: 15 configurations on a
 * shipped ekf scene, about 0.05 s of one core per iteration of its 10 s at 200 Hz. */
#define MC_MODES_EKF_BUDGET_ITERATIONS 200

/* What mc_modes_prepare and mc_modes_run fill; zero it first. */
typedef struct mc_modes_out {
    int n_rows; /* 3, or MC_MODES_MAX_ROWS with the ekf_gnss row */
    mc_result res[MC_MODES_MAX_ROWS];
    mc_predict pred[MC_MODES_MAX_ROWS]; /* the exact budgets: free inertial, dead reckoning,
                                           ekf_gnss */
    int have_pred[MC_MODES_MAX_ROWS];
    mc_scene ekf_scene;   /* the scene in mode ekf, the budget's */
    mc_budget ekf_budget; /* a Monte Carlo per source (mc_budget.h, b->ekf) */
    int have_ekf_budget;
    /* The three modes' scene and trajectory: the scene's own; for an ekf_gnss scene its stop
     * (mc_load_stop, owned: stop_tr, stop_nav), the scene in mode ekf without its receiver.
     * tr[i]: row i's trajectory, all ending at the stop's end (ekf_gnss: the whole drive). */
    mc_scene stop_scene;
    traj *stop_tr;
    traj_nav_input stop_nav;
    const traj *tr[MC_MODES_MAX_ROWS];
    const char *gnss_omitted;  /* why there is no ekf_gnss row (NULL: there is one) */
    const char *gnss_no_exact; /* why the ekf_gnss row has no exact budget (NULL: it has) */
} mc_modes_out;

/*
 * mc_modes_ekf_budget_iterations - the iterations of each Monte Carlo of the EKF's budget when
 * none are asked: MC_MODES_EKF_BUDGET_ITERATIONS, or iterations (the rows') if fewer.
 */
long mc_modes_ekf_budget_iterations(long iterations);

/*
 * mc_modes_prepare - the rows of scene (its trajectory tr) into m: the three modes on the scene
 * and tr; for a scene in mode ekf_gnss (tr the drive and the stop) they run its stop
 * (mc_load_stop), the scene in mode ekf without its receiver (what the loader gives every other
 * mode), and the fourth row the scene as it is. INS_OK, or INS_ERR_NOMEM. m is the caller's
 * to free (mc_modes_free) either way.
 */
ins_status mc_modes_prepare(const mc_scene *scene, const traj *tr, mc_modes_out *m, ins_err *e);

/*
 * mc_modes_run - the rows' Monte Carlos of cfg (its scene and trajectory those given to
 * mc_modes_prepare; each row in its own mode), the EKF's budget (ekf_budget_iterations per
 * Monte Carlo, 0: none) and the exact predictions into m; *done the rows run to their end.
 * stop (NULL: none) ends a row's Monte Carlo after its blocks under way through its
 * should_stop, and what follows is skipped; the EKF's budget and the predictions, which cannot
 * stop, finish first. INS_OK (also when stopped: see *done and m->res[i].interrupted), or the
 * first error.
 */
ins_status mc_modes_run(const mc_run_cfg *cfg, long ekf_budget_iterations,
                        const mc_run_resume *stop, mc_modes_out *m, int *done, ins_err *e);

/*
 * mc_modes_write - modes.csv (the sigma(t) curves of the rows and the EKF's own sigma),
 * modes_budget.csv (the per-term budgets at the end) and run.json of the run cfg into dir,
 * each through the atomic writer. INS_OK or the first error.
 */
ins_status mc_modes_write(const char *dir, const mc_run_cfg *cfg, const mc_modes_out *m,
                          ins_err *e);

/* mc_modes_print_table - the command's table and its lines on fp (cfg's scene). */
void mc_modes_print_table(FILE *fp, const mc_scene *sc, const mc_modes_out *m);

/* mc_modes_print_json - the --json object on fp (doc/output.md), its output_dir dir (NULL:
 * null). */
void mc_modes_print_json(FILE *fp, const mc_run_cfg *cfg, const mc_modes_out *m, const char *dir);

/* mc_modes_free - release what mc_modes_prepare and mc_modes_run allocated in m. */
void mc_modes_free(mc_modes_out *m);

#endif
