/*
 * mc_stop.h - private to montecarlo/cli: the signals that stop a long
 * command (run, budget with a checkpoint; modes, compare with nothing
 * written): SIGINT (Ctrl-C), SIGTERM (kill), SIGHUP (a closed terminal),
 * SIGQUIT (Ctrl-\). The first one asks the driver to stop after the blocks
 * under way (mc_stop_requested as the mc_run_resume.should_stop); a second
 * one ends the process at once (the last checkpoint stays intact). A stop
 * signal that the process inherited ignored (SIGINT and SIGQUIT of a
 * script's background job, SIGHUP under nohup) stays ignored. SIGXFSZ is
 * ignored (main.c).
 *
 *   mc_stop_guard g;
 *   mc_stop_install(&g);
 *   ... mc_run_resumable(cfg, &{.should_stop = mc_stop_requested}, ...) ...
 *   int sig = mc_stop_restore(&g);         the signal that came, or 0
 */
#ifndef MC_STOP_H
#define MC_STOP_H

#include <signal.h>

#define MC_STOP_N_SIGNALS 4

/* The handlers replaced by mc_stop_install. */
typedef struct mc_stop_guard {
    struct sigaction old[MC_STOP_N_SIGNALS];
} mc_stop_guard;

/* mc_stop_install - catch the stop signals not ignored (and forget an earlier one). */
void mc_stop_install(mc_stop_guard *g);

/* mc_stop_restore - put the earlier handlers back; returns the stop signal that came, or 0. */
int mc_stop_restore(mc_stop_guard *g);

/* mc_stop_requested - an mc_run_resume.should_stop: non-zero once a stop signal has come. */
int mc_stop_requested(void *ctx);

/*
 * mc_stop_report - the line "strapsim: interrupted by signal SIG WHAT" on
 * stderr (WHAT: how far the command came, what it left); returns the exit
 * status 128 + sig.
 */
int mc_stop_report(int sig, const char *what);

#endif
