/*
 * fuzz_replay.c - main() for a fuzz target built without libFuzzer: runs
 * LLVMFuzzerTestOneInput once on every file given, and on every file in
 * every directory given (not recursive). The normal test suite uses it to
 * replay the seed corpus and every kept crash input (tests/fuzz/regressions)
 * under the ordinary build and under ASan+UBSan.
 *
 *   fuzz_X_replay PATH...    exit 0 when every input ran (a finding aborts),
 *                            1 when a path cannot be read or none was given
 */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "fuzz_input.h"

/* Largest input replayed (bytes), as libFuzzer's usual -max_len order. */
#define REPLAY_MAX_BYTES (16L * 1024L * 1024L)

/* Run the target on one file; returns 0, or -1 when it cannot be read. */
static int replay_file(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        fprintf(stderr, "%s: cannot open\n", path);
        return -1;
    }
    uint8_t *buf = malloc(REPLAY_MAX_BYTES);
    size_t n = buf != NULL ? fread(buf, 1, REPLAY_MAX_BYTES, f) : 0;
    int bad = buf == NULL || ferror(f);
    fclose(f);
    if (!bad) {
        LLVMFuzzerTestOneInput(buf, n);
        printf("ok %s (%zu bytes)\n", path, n);
    }
    free(buf);
    return bad ? -1 : 0;
}

/* Run every regular file of dir; adds to *count. */
static int replay_dir(const char *dir, int *count)
{
    DIR *d = opendir(dir);
    if (d == NULL) {
        fprintf(stderr, "%s: cannot open directory\n", dir);
        return -1;
    }
    int bad = 0;
    struct dirent *ent;
    while ((ent = readdir(d)) != NULL) {
        char path[4096];
        struct stat sb;
        snprintf(path, sizeof path, "%s/%s", dir, ent->d_name);
        if (ent->d_name[0] == '.' || stat(path, &sb) != 0 || !S_ISREG(sb.st_mode)) {
            continue;
        }
        bad |= replay_file(path);
        ++*count;
    }
    closedir(d);
    return bad;
}

int main(int argc, char **argv)
{
    int bad = 0, count = 0;
    for (int i = 1; i < argc; ++i) {
        struct stat sb;
        if (stat(argv[i], &sb) == 0 && S_ISDIR(sb.st_mode)) {
            bad |= replay_dir(argv[i], &count);
        } else {
            bad |= replay_file(argv[i]);
            ++count;
        }
    }
    printf("%d inputs replayed\n", count);
    return bad || count == 0 ? 1 : 0;
}
