/*
 * fuzz_ckpt.c - libFuzzer target: the checkpoint reader (mc_ckpt_read) on
 * arbitrary bytes. An input without "checksum: " gets a correct checksum
 * line appended (mc_ckpt_fnv1a64 over it), so the fuzzer reaches the header
 * and data parser behind the checksum; the others are read as they are. It must return a status for
 * every input and never crash, leak or read out of bounds; an accepted checkpoint must hold whole
 * blocks.
 */
#define _GNU_SOURCE /* memmem */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "fuzz_input.h"
#include "mc_checkpoint.h"
#include "mc_run.h"

static void require(int cond, const char *what)
{
    if (!cond) {
        fprintf(stderr, "fuzz_ckpt: broken promise: %s\n", what);
        abort();
    }
}

/* The directory the checkpoint is read from (made on the first call, removed at exit). */
static char dir[256];

static void remove_dir(void)
{
    char path[300];
    snprintf(path, sizeof path, "%s/%s", dir, MC_CKPT_FILE);
    unlink(path);
    rmdir(dir);
}

/* A tmpfs when there is one: rewriting a file on ext4 flushes it at close. */
static const char *tmp_base(void)
{
    const char *base = getenv("TMPDIR");
    if (base != NULL && base[0] != '\0') {
        return base;
    }
    return access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
}

static const char *fuzz_dir(void)
{
    if (dir[0] == '\0') {
        snprintf(dir, sizeof dir, "%s/strapsim-fuzz-ckpt.XXXXXX", tmp_base());
        if (mkdtemp(dir) == NULL) {
            dir[0] = '\0';
            return NULL;
        }
        atexit(remove_dir);
    }
    return dir;
}

/* Write the checkpoint file: data, plus a valid checksum line when asked. */
static int write_input(const char *dir, const uint8_t *data, size_t size, int add_checksum)
{
    char path[300];
    snprintf(path, sizeof path, "%s/%s", dir, MC_CKPT_FILE);
    unlink(path); /* a new file, not a truncated one */
    FILE *f = fopen(path, "wb");
    if (f == NULL) {
        return -1;
    }
    int bad = fwrite(data, 1, size, f) != size;
    if (add_checksum) {
        bad |= fprintf(f, "checksum: %016" PRIx64 "\n",
                       mc_ckpt_fnv1a64(MC_FNV1A64_OFFSET, data, size)) < 0;
    }
    return fclose(f) != 0 || bad ? -1 : 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *d = fuzz_dir();
    const int add_checksum = memmem(data, size, "checksum: ", 10) == NULL;
    if (d == NULL || write_input(d, data, size, add_checksum) != 0) {
        return 0;
    }
    mc_ckpt_info info;
    mc_acc *acc = NULL;
    ins_err e;
    ins_status st = mc_ckpt_read(d, &info, &acc, &e);
    if (st != INS_OK) {
        require(acc == NULL, "output untouched on failure");
        require(memchr(e.msg, '\0', sizeof e.msg) != NULL && e.msg[0] != '\0', "a message");
        return 0;
    }
    require(mc_acc_count(acc) == info.blocks * MC_BLOCK_ITERATIONS, "whole blocks");
    mc_acc_free(acc);
    return 0;
}
