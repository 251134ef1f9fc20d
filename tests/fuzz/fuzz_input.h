/*
 * fuzz_input.h - what the fuzz targets share: the readers take a path, so
 * each input is handed to them as a file. Private to tests/fuzz/.
 *
 * The targets are libFuzzer entry points (LLVMFuzzerTestOneInput); built
 * with fuzz_replay.c instead of -fsanitize=fuzzer they replay files given on
 * the command line (the regression tests of the normal suite).
 */
#ifndef FUZZ_INPUT_H
#define FUZZ_INPUT_H

#include <stddef.h>
#include <stdint.h>

/* libFuzzer's entry point, defined by each target. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/*
 * fuzz_input_file - put data into one in-memory file (memfd, made on the
 * first call and reused) and return its path "/proc/self/fd/N", or NULL when
 * the file cannot be made or written (the input is then skipped).
 */
const char *fuzz_input_file(const uint8_t *data, size_t size);

#endif
