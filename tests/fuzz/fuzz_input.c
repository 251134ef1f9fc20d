/* fuzz_input.c - inputs handed to the readers as an in-memory file (see fuzz_input.h). */
#define _GNU_SOURCE /* memfd_create */
#include "fuzz_input.h"

#include <stdio.h>
#include <sys/mman.h>
#include <unistd.h>

const char *fuzz_input_file(const uint8_t *data, size_t size)
{
    /* One file for the whole process: the harness is single-threaded. */
    static int fd = -1;
    static char path[64];
    if (fd < 0) {
        fd = memfd_create("strapsim-fuzz", 0);
        if (fd < 0) {
            return NULL;
        }
        snprintf(path, sizeof path, "/proc/self/fd/%d", fd);
    }
    if (ftruncate(fd, 0) != 0) {
        return NULL;
    }
    size_t done = 0;
    while (done < size) {
        ssize_t n = pwrite(fd, data + done, size - done, (off_t)done);
        if (n <= 0) {
            return NULL;
        }
        done += (size_t)n;
    }
    return path;
}
