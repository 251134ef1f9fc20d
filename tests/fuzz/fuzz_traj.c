/*
 * fuzz_traj.c - libFuzzer target: the trajectory CSV reader
 * (traj_read_csv) on arbitrary bytes. It must return a status for every
 * input, never crash, leak or read out of bounds; a trajectory it accepts
 * must satisfy what traj.h promises (n >= 2, finite values, dt_s > 0).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_input.h"
#include "traj.h"

/* Abort (a finding) when a promise of traj_read_csv is broken. */
static void require(int cond, const char *what)
{
    if (!cond) {
        fprintf(stderr, "fuzz_traj: broken promise: %s\n", what);
        abort();
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fuzz_input_file(data, size);
    if (path == NULL) {
        return 0;
    }
    traj *tr = NULL;
    ins_err e;
    ins_status st = traj_read_csv(path, &tr, &e);
    if (st != INS_OK) {
        require(tr == NULL, "output untouched on failure");
        require(memchr(e.msg, '\0', sizeof e.msg) != NULL && e.msg[0] != '\0', "a message");
        return 0;
    }
    require(tr->n >= 2, "n >= 2");
    require(isfinite(tr->dt_s) && tr->dt_s > 0.0, "dt_s finite and positive");
    for (size_t k = 0; k < tr->n; ++k) {
        require(isfinite(tr->t_s[k]) && isfinite(tr->gyro_radps[3 * k]), "finite values");
    }
    traj_free(tr);
    return 0;
}
