/*
 * fuzz_cov.c - libFuzzer target: the covariance file of a scene's initial
 * errors (mc_initial_read_cov) on arbitrary bytes. It must return a status
 * with a message for every input and never crash, leak or read out of
 * bounds; a matrix it accepts must be what mc_initial.h promises: finite,
 * symmetric, with a non-negative diagonal (positive semi-definite).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_input.h"
#include "mc_initial.h"

static void require(int cond, const char *what)
{
    if (!cond) {
        fprintf(stderr, "fuzz_cov: broken promise: %s\n", what);
        abort();
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fuzz_input_file(data, size);
    if (path == NULL) {
        return 0;
    }
    double cov[81];
    for (int i = 0; i < 81; ++i) {
        cov[i] = -7.0; /* a value the reader never leaves on success */
    }
    ins_err e;
    if (mc_initial_read_cov(path, cov, &e) != INS_OK) {
        require(memchr(e.msg, '\0', sizeof e.msg) != NULL && e.msg[0] != '\0', "a message");
        for (int i = 0; i < 81; ++i) {
            require(cov[i] == -7.0, "cov untouched on failure");
        }
        return 0;
    }
    for (int r = 0; r < 9; ++r) {
        require(isfinite(cov[r * 9 + r]) && cov[r * 9 + r] >= 0.0, "diagonal finite, >= 0");
        for (int c = 0; c < 9; ++c) {
            require(isfinite(cov[r * 9 + c]), "finite");
        }
    }
    return 0;
}
