/* mc_stop.c - the stop signals of run and budget (mc_stop.h). */
#include "mc_stop.h"

#include <stddef.h>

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
        sigaction(stop_signals[i], &sa, &g->old[i]);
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
