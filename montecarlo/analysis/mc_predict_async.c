/* mc_predict_async.c - the exact linear prediction on a thread of its own (mc_predict_async.h). */
#include "mc_predict_async.h"

#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

struct mc_predict_async {
    const mc_scene *scene;
    const traj *tr;
    size_t *steps, n_steps;
    mc_predict_stop caller; /* the caller's poll (should_stop NULL: none) */
    atomic_int cancel;      /* 1: mc_predict_async_cancel came */
    pthread_t tid;
    int threaded; /* 1: tid runs it; 0: it ran in mc_predict_async_start */
    ins_status st;
    mc_predict p;
    ins_err err;
};

/* The prediction's poll: a cancel of the job, or the caller's own poll. */
static int job_should_stop(void *ctx)
{
    mc_predict_async *j = ctx;
    return atomic_load(&j->cancel) != 0 || mc_predict_stop_asked(&j->caller);
}

static void *predict_main(void *arg)
{
    mc_predict_async *j = arg;
    const mc_predict_stop stop = {job_should_stop, j};
    j->st = mc_predict_run_until(j->scene, j->tr, j->steps, j->n_steps, &stop, &j->p, &j->err);
    return NULL;
}

ins_status mc_predict_async_start(const mc_scene *scene, const traj *tr, const size_t *steps,
                                  size_t n_steps, const mc_predict_stop *stop,
                                  mc_predict_async **job, ins_err *err)
{
    *job = NULL;
    mc_predict_async *j = calloc(1, sizeof *j);
    if (j != NULL && n_steps > 0) {
        j->steps = malloc(n_steps * sizeof *j->steps);
    }
    if (j == NULL || (n_steps > 0 && j->steps == NULL)) {
        free(j);
        ins_err_set(err, "out of memory for the exact linear prediction's job");
        return INS_ERR_NOMEM;
    }
    if (n_steps > 0) {
        memcpy(j->steps, steps, n_steps * sizeof *steps);
    }
    j->scene = scene;
    j->tr = tr;
    j->n_steps = n_steps;
    if (stop != NULL) {
        j->caller = *stop;
    }
    atomic_init(&j->cancel, 0);
    j->threaded = pthread_create(&j->tid, NULL, predict_main, j) == 0;
    if (!j->threaded) {
        (void)predict_main(j); /* no thread: the same answer, without the overlap */
    }
    *job = j;
    return INS_OK;
}

void mc_predict_async_cancel(mc_predict_async *job)
{
    if (job != NULL) {
        atomic_store(&job->cancel, 1);
    }
}

ins_status mc_predict_async_join(mc_predict_async *job, mc_predict *p, ins_err *err)
{
    if (job == NULL) {
        ins_err_set(err, "no exact linear prediction under way (expected a started job)");
        return INS_ERR_INPUT;
    }
    if (job->threaded) {
        (void)pthread_join(job->tid, NULL);
    }
    const ins_status st = job->st;
    if (st == INS_OK) {
        *p = job->p;
    } else if (err != NULL) {
        *err = job->err;
    }
    free(job->steps);
    free(job);
    return st;
}
