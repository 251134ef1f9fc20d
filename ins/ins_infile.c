/* ins_infile.c - open an input file safely (see ins_infile.h). */
#include "ins_infile.h"

#include <errno.h>
#include <fcntl.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

const char *ins_infile_kind(unsigned int st_mode)
{
    if (S_ISREG(st_mode)) {
        return "a regular file";
    }
    if (S_ISFIFO(st_mode)) {
        return "a FIFO";
    }
    if (S_ISDIR(st_mode)) {
        return "a directory";
    }
    if (S_ISCHR(st_mode)) {
        return "a character device";
    }
    if (S_ISBLK(st_mode)) {
        return "a block device";
    }
    if (S_ISSOCK(st_mode)) {
        return "a socket";
    }
    return "not a regular file";
}

/* "PATH: cannot open the NOUN (why)" from errno e. */
static ins_status open_failed(const char *path, const char *noun, const char *verb, int e,
                              ins_err *err)
{
    char why[128];
    if (strerror_r(e, why, sizeof why) != 0) {
        snprintf(why, sizeof why, "error %d", e);
    }
    ins_err_set(err, "%s: cannot %s the %s (%s)", path, verb, noun, why);
    return INS_ERR_IO;
}

/* The fstat checks on an open descriptor: a regular file within max_bytes. */
static ins_status check_fd(int fd, const char *path, const char *noun, unsigned long long max_bytes,
                           unsigned long long *size_bytes, ins_err *err)
{
    struct stat sb;
    if (fstat(fd, &sb) != 0) {
        return open_failed(path, noun, "stat", errno, err);
    }
    if (!S_ISREG(sb.st_mode)) {
        /* a FIFO or device may never end (or never begin): refuse before reading */
        ins_err_set(err, "%s: the %s is %s (expected a regular file)", path, noun,
                    ins_infile_kind((unsigned int)sb.st_mode));
        return INS_ERR_IO;
    }
    unsigned long long size = sb.st_size > 0 ? (unsigned long long)sb.st_size : 0u;
    if (max_bytes > 0 && size > max_bytes) {
        ins_err_set(err, "%s: the %s has %llu bytes (expected at most %llu bytes)", path, noun,
                    size, max_bytes);
        return INS_ERR_INPUT;
    }
    *size_bytes = size;
    return INS_OK;
}

ins_status ins_infile_open(const char *path, const char *noun, unsigned long long max_bytes,
                           FILE **out, unsigned long long *size_bytes, ins_err *err)
{
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
        return open_failed(path, noun, "open", errno, err);
    }
    unsigned long long size = 0;
    ins_status st = check_fd(fd, path, noun, max_bytes, &size, err);
    int flags = st == INS_OK ? fcntl(fd, F_GETFL) : 0;
    if (st == INS_OK && (flags < 0 || fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) != 0)) {
        st = open_failed(path, noun, "open", errno, err);
    }
    FILE *f = st == INS_OK ? fdopen(fd, "rb") : NULL;
    if (st == INS_OK && f == NULL) {
        st = open_failed(path, noun, "open", errno, err);
    }
    if (st != INS_OK) {
        close(fd);
        return st;
    }
    *out = f;
    if (size_bytes != NULL) {
        *size_bytes = size;
    }
    return INS_OK;
}

const char *ins_infile_line(char *line, size_t got, unsigned long lineno, char **start)
{
    *start = line;
    if (strlen(line) != got) {
        return "NUL byte in the line (expected text)";
    }
    size_t len = got;
    if (len > 0 && line[len - 1] == '\n') {
        line[--len] = '\0';
    }
    if (len > 0 && line[len - 1] == '\r') {
        line[--len] = '\0';
    }
    if (memchr(line, '\r', len) != NULL) {
        return "carriage return inside the line (expected LF or CRLF line ends, not CR alone)";
    }
    if (lineno == 1 && strncmp(line, "\xEF\xBB\xBF", 3) == 0) {
        *start = line + 3; /* UTF-8 byte order mark */
    }
    return NULL;
}
