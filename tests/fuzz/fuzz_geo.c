/*
 * fuzz_geo.c - libFuzzer target: the geodetic-log reader of `strapsim
 * import` (traj_import_geodetic: the CSV reader, its bounds, the smooth fits
 * and the IMU columns derived from them) on arbitrary bytes. It must return
 * a status with a message for every input and never crash, leak or read out
 * of bounds; a trajectory it returns must be finite (traj.h: n >= 2,
 * dt_s > 0), as the writer and every later reader require.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_input.h"
#include "traj.h"
#include "traj_import.h"

/* Abort (a finding) when a promise of traj_import_geodetic is broken. */
static void require(int cond, const char *what)
{
    if (!cond) {
        fprintf(stderr, "fuzz_geo: broken promise: %s\n", what);
        abort();
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fuzz_input_file(data, size);
    if (path == NULL) {
        return 0;
    }
    traj_import_opts o;
    traj_import_opts_init(&o);
    traj *tr = NULL;
    ins_err e;
    ins_status st = traj_import_geodetic(path, &o, &tr, &e);
    if (st != INS_OK) {
        require(tr == NULL, "output untouched on failure");
        require(memchr(e.msg, '\0', sizeof e.msg) != NULL && e.msg[0] != '\0', "a message");
        return 0;
    }
    require(tr->n >= 2, "n >= 2");
    require(isfinite(tr->dt_s) && tr->dt_s > 0.0, "dt_s finite and positive");
    for (size_t k = 0; k < 3 * tr->n; ++k) {
        require(isfinite(tr->p_n_m[k]) && isfinite(tr->v_n_mps[k]) && isfinite(tr->att_rad[k]) &&
                    isfinite(tr->gyro_radps[k]) && isfinite(tr->acc_mps2[k]),
                "finite values");
    }
    traj_free(tr);
    return 0;
}
