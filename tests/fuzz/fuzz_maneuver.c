/*
 * fuzz_maneuver.c - libFuzzer target: the maneuver reader
 * (traj_maneuver_read, YAML through libyaml and traj_yaml_guard) on
 * arbitrary bytes. It must return a status with a message for every input,
 * never crash, leak, read out of bounds or take long (the depth and event
 * limits); a maneuver it accepts must hold finite numbers in its ranges
 * (duration and rate positive).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_input.h"
#include "traj_maneuver.h"

/* Abort (a finding) when a promise of traj_maneuver_read is broken. */
static void require(int cond, const char *what)
{
    if (!cond) {
        fprintf(stderr, "fuzz_maneuver: broken promise: %s\n", what);
        abort();
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fuzz_input_file(data, size);
    if (path == NULL) {
        return 0;
    }
    traj_maneuver m;
    ins_err e;
    ins_status st = traj_maneuver_read(path, &m, &e);
    if (st != INS_OK) {
        require(memchr(e.msg, '\0', sizeof e.msg) != NULL && e.msg[0] != '\0', "a message");
        return 0;
    }
    require(isfinite(m.duration_s) && m.duration_s > 0.0, "duration finite and positive");
    require(isfinite(m.fs_hz) && m.fs_hz > 0.0, "rate finite and positive");
    require(isfinite(m.g_mps2) && m.g_mps2 > 0.0, "gravity finite and positive");
    return 0;
}
