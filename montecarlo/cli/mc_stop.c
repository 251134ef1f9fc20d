/* mc_stop.c - the stop signals of the long commands (mc_stop.h). */
#include "mc_stop.h"

#include <stddef.h>
#include <stdio.h>

/* The signal that asked the job to stop (0: none); set only by on_stop_signal. */
static volatile sig_atomic_t stop_signal;

static const int stop_signals[MC_STOP_N_SIGNALS] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT};

/* A stop signal: ask the driver to stop after the blocks under way; a second
 * signal ends the process at once (the last checkpoint stays intact). */
static void on_stop_signal(int sig)
{
    if (stop_signal != 0) {
        signal(sig, SIG_DFL);
        raise(sig);
        return;
    }
    stop_signal = sig;
}

void mc_stop_install(mc_stop_guard *g)
{
    struct sigaction sa = {0};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    stop_signal = 0;
    for (size_t i = 0; i < MC_STOP_N_SIGNALS; ++i) {
        sigaction(stop_signals[i], NULL, &g->old[i]);
        /* a signal that came ignored stays ignored: a shell starts a script's background
         * jobs with SIGINT and SIGQUIT ignored, nohup with SIGHUP ignored (POSIX) */
        if (g->old[i].sa_handler != SIG_IGN) {
            sigaction(stop_signals[i], &sa, NULL);
        }
    }
}

int mc_stop_restore(mc_stop_guard *g)
{
    for (size_t i = 0; i < MC_STOP_N_SIGNALS; ++i) {
        sigaction(stop_signals[i], &g->old[i], NULL);
    }
    return (int)stop_signal;
}

int mc_stop_requested(void *ctx)
{
    (void)ctx;
    return stop_signal != 0;
}

int mc_stop_report(int sig, const char *what)
{
    fprintf(stderr, "strapsim: interrupted by signal %d %s\n", sig, what);
    return 128 + sig;
}
