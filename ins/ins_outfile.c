/* ins_outfile.c - atomic output files (see ins_outfile.h). */
#include "ins_outfile.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <dirent.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

/*
 * 1 when entry is ".NAME.strapsim-PID.XXXXXX" (the temporary open_temp
 * names) of a process other than this one that no longer exists; the PID
 * in *pid. kill(PID, 0) failing with ESRCH is the test (POSIX): a live
 * process, or one of another user (EPERM), keeps its temporary.
 */
static int stale_temporary(const char *entry, const char *name, long *pid)
{
    static const char mark[] = ".strapsim-";
    const size_t nl = strlen(name), ml = sizeof mark - 1;
    if (entry[0] != '.' || strncmp(entry + 1, name, nl) != 0 ||
        strncmp(entry + 1 + nl, mark, ml) != 0) {
        return 0;
    }
    const char *p = entry + 1 + nl + ml;
    char *end = NULL;
    errno = 0;
    const long v = strtol(p, &end, 10);
    if (errno != 0 || end == p || *p < '1' || *p > '9' || v <= 0 || end[0] != '.' ||
        strlen(end + 1) != 6 || v == (long)getpid()) {
        return 0;
    }
    *pid = v;
    return kill((pid_t)v, 0) != 0 && errno == ESRCH;
}

/*
 * Remove the stale temporaries of DIR/NAME: those a killed strapsim (kill -9,
 * a power cut) left behind. Best effort: a failure leaves them.
 */
static void remove_stale(const char *dir, const char *name)
{
    DIR *d = opendir(dir);
    if (d == NULL) {
        return;
    }
    const struct dirent *ent;
    while ((ent = readdir(d)) != NULL) {
        long pid = 0;
        char path[INS_OUTFILE_PATH_BYTES];
        if (stale_temporary(ent->d_name, name, &pid) &&
            (size_t)snprintf(path, sizeof path, "%s/%s", dir, ent->d_name) < sizeof path) {
            (void)unlink(path);
        }
    }
    closedir(d);
}

/* Create o->tmp_path (a mkstemp template) and open it for writing. */
static ins_status open_temp(ins_outfile *o, ins_err *err)
{
    int fd = mkstemp(o->tmp_path);
    if (fd < 0) {
        o->errnum = errno;
        ins_err_set(err, "%s: cannot create: %s", o->final_path, strerror(errno));
        o->tmp_path[0] = '\0';
        return INS_ERR_IO;
    }
    (void)fchmod(fd, 0644); /* mkstemp makes 0600; results are for sharing */
    o->f = fdopen(fd, "w");
    if (o->f == NULL) {
        o->errnum = errno;
        ins_err_set(err, "%s: cannot open: %s", o->final_path, strerror(errno));
        close(fd);
        unlink(o->tmp_path);
        o->tmp_path[0] = '\0';
        return INS_ERR_IO;
    }
    return INS_OK;
}

/*
 * Follow the symbolic links of path into out (at most 40, Linux's limit):
 * the file a write of path replaces, so the link itself stays. A relative
 * link is read against the directory of the link. Returns 0, or -1 with
 * errno (ELOOP, ENAMETOOLONG, readlink's). A path that does not exist (a
 * new file, a dangling link's target) ends the walk: it is created.
 */
static int follow_links(const char *path, char *out, size_t size)
{
    if ((size_t)snprintf(out, size, "%s", path) >= size) {
        errno = ENAMETOOLONG;
        return -1;
    }
    for (int hop = 0; hop < 40; ++hop) {
        struct stat sb;
        if (lstat(out, &sb) != 0 || !S_ISLNK(sb.st_mode)) {
            return 0;
        }
        char link[INS_OUTFILE_PATH_BYTES];
        const ssize_t n = readlink(out, link, sizeof link);
        if (n < 0) {
            return -1;
        }
        const char *slash = strrchr(out, '/');
        const size_t keep = link[0] == '/' || slash == NULL ? 0 : (size_t)(slash - out) + 1;
        if ((size_t)n >= sizeof link || keep + (size_t)n >= size) {
            errno = ENAMETOOLONG;
            return -1;
        }
        memcpy(out + keep, link, (size_t)n);
        out[keep + (size_t)n] = '\0';
    }
    errno = ELOOP;
    return -1;
}

/* What a file of mode m is, for a message. */
static const char *kind_of(mode_t m)
{
    return S_ISDIR(m)    ? "a directory"
           : S_ISCHR(m)  ? "a character device"
           : S_ISBLK(m)  ? "a block device"
           : S_ISFIFO(m) ? "a FIFO"
           : S_ISSOCK(m) ? "a socket"
           : S_ISLNK(m)  ? "a symbolic link"
                         : "not a regular file";
}

/* INS_OK when target (path's, after its links) is absent or a regular file. */
static ins_status regular_or_new(const char *path, const char *target, ins_err *err)
{
    struct stat sb, tb;
    /* stat(path) too: a link of /proc (/dev/stdout -> /proc/self/fd/1 -> "pipe:[N]" or
     * "/tmp/x (deleted)") names no path, yet stat follows it to the open file */
    const int exists = stat(path, &sb) == 0, walked = lstat(target, &tb) == 0;
    if (exists && !walked && S_ISREG(sb.st_mode)) {
        ins_err_set(err,
                    "%s: a link to an open or deleted file (%s), not replaced (expected a "
                    "regular file, a link to one, or a new name)",
                    path, target);
        errno = EEXIST;
        return INS_ERR_INPUT;
    }
    if (exists && !walked) { /* a pipe or terminal behind a link of /proc */
        target = path;
        tb = sb;
    } else if (!walked || S_ISREG(tb.st_mode)) {
        return INS_OK;
    }
    const int linked = strcmp(path, target) != 0;
    ins_err_set(err,
                "%s: %s%s%sis %s, not replaced (expected a regular file or a new name: an "
                "output is written beside its path and renamed over it)",
                path, linked ? "the target of the link, " : "", linked ? target : "",
                linked ? ", " : "", kind_of(tb.st_mode));
    errno = S_ISDIR(tb.st_mode) ? EISDIR : EEXIST; /* for callers that word their own message */
    return INS_ERR_INPUT;
}

ins_status ins_outfile_target(const char *path, char *target, size_t size, ins_err *err)
{
    if (follow_links(path, target, size) != 0) {
        ins_err_set(err, "%s: cannot follow the symbolic link: %s", path, strerror(errno));
        return INS_ERR_IO;
    }
    return regular_or_new(path, target, err);
}

ins_status ins_outfile_check_target(const char *path, ins_err *err)
{
    char target[INS_OUTFILE_PATH_BYTES];
    return ins_outfile_target(path, target, sizeof target, err);
}

ins_status ins_outfile_rename(const char *tmp, const char *path, ins_err *err)
{
    char target[INS_OUTFILE_PATH_BYTES];
    ins_status st = ins_outfile_target(path, target, sizeof target, err);
    if (st == INS_OK && rename(tmp, target) != 0) {
        ins_err_set(err, "%s: cannot rename into place: %s", path, strerror(errno));
        st = INS_ERR_IO;
    }
    return st;
}

/* Open the temporary of the final path final (messages name it), beside its link's target. */
static ins_status open_at(ins_outfile *o, const char *final, ins_err *err)
{
    memset(o, 0, sizeof *o);
    if ((size_t)snprintf(o->final_path, sizeof o->final_path, "%s", final) >=
        sizeof o->final_path) {
        o->errnum = ENAMETOOLONG;
        ins_err_set(err, "%s: output path too long", final);
        return INS_ERR_IO;
    }
    const ins_status st = ins_outfile_target(final, o->target_path, sizeof o->target_path, err);
    if (st != INS_OK) {
        o->errnum = errno;
        return st;
    }
    const char *t = o->target_path, *slash = strrchr(t, '/');
    const char *name = slash != NULL ? slash + 1 : t;
    const int dir_len = slash == NULL || slash == t ? 1 : (int)(slash - t);
    char dir[INS_OUTFILE_PATH_BYTES];
    snprintf(dir, sizeof dir, "%.*s", dir_len, slash != NULL ? t : ".");
    if ((size_t)snprintf(o->tmp_path, sizeof o->tmp_path, "%s/.%s.strapsim-%ld.XXXXXX", dir, name,
                         (long)getpid()) >= sizeof o->tmp_path) {
        o->errnum = ENAMETOOLONG;
        ins_err_set(err, "%s: output path too long", final);
        o->tmp_path[0] = '\0';
        return INS_ERR_IO;
    }
    remove_stale(dir, name);
    return open_temp(o, err);
}

ins_status ins_outfile_open(ins_outfile *o, const char *dir, const char *name, ins_err *err)
{
    char final[INS_OUTFILE_PATH_BYTES];
    if ((size_t)snprintf(final, sizeof final, "%s/%s", dir, name) >= sizeof final) {
        memset(o, 0, sizeof *o);
        o->errnum = ENAMETOOLONG;
        ins_err_set(err, "%s/%s: output path too long", dir, name);
        return INS_ERR_IO;
    }
    return open_at(o, final, err);
}

ins_status ins_outfile_open_path(ins_outfile *o, const char *path, ins_err *err)
{
    return open_at(o, path, err);
}

/* Write n bytes at p; follow the line and field, keep the first line. */
static void put(ins_outfile *o, const char *p, size_t n)
{
    if (n > 0 && fwrite(p, 1, n, o->f) != n) {
        o->failed = 1;
    }
    for (size_t i = 0; i < n; ++i) {
        if (o->line == 1 && o->head_len + 1 < sizeof o->head) {
            o->head[o->head_len++] = p[i];
        }
        if (p[i] == '\n') {
            o->line++;
            o->field = 0;
        } else if (p[i] == ',') {
            o->field++;
        }
    }
}

/* One conversion's text, formatted with snprintf's rules into buf (or a larger block). */
#define PUTF(...)                                                                                  \
    do {                                                                                           \
        char buf_[512];                                                                            \
        const int n_ = snprintf(buf_, sizeof buf_, __VA_ARGS__);                                   \
        if (n_ < 0) {                                                                              \
            o->failed = 1;                                                                         \
        } else if ((size_t)n_ < sizeof buf_) {                                                     \
            put(o, buf_, (size_t)n_);                                                              \
        } else {                                                                                   \
            char *big_ = malloc((size_t)n_ + 1);                                                   \
            if (big_ == NULL) {                                                                    \
                o->failed = 1;                                                                     \
            } else {                                                                               \
                snprintf(big_, (size_t)n_ + 1, __VA_ARGS__);                                       \
                put(o, big_, (size_t)n_);                                                          \
                free(big_);                                                                        \
            }                                                                                      \
        }                                                                                          \
    } while (0)

/* The value of a conversion with 0, 1 or 2 '*' arguments before it. */
#define PUT_STARS(spec, n_star, stars, value)                                                      \
    do {                                                                                           \
        if ((n_star) == 0) {                                                                       \
            PUTF(spec, value);                                                                     \
        } else if ((n_star) == 1) {                                                                \
            PUTF(spec, (stars)[0], value);                                                         \
        } else {                                                                                   \
            PUTF(spec, (stars)[0], (stars)[1], value);                                             \
        }                                                                                          \
    } while (0)

/* A conversion specification: "%" flags width precision length, and its letter. */
typedef struct conv_spec {
    char text[40];
    int n_star;
    char len[3]; /* "", "hh", "h", "l", "ll", "L", "z", "j", "t" */
    char conv;
} conv_spec;

/* Parse the specification at fmt (just after '%'); returns the characters read, 0 if unknown. */
static size_t parse_spec(const char *fmt, conv_spec *c)
{
    size_t i = strspn(fmt, "-+ #0");
    for (int part = 0; part < 2; ++part) {
        if (part == 1 && fmt[i] != '.') {
            break;
        }
        i += part; /* the '.' */
        if (fmt[i] == '*') {
            c->n_star++;
            i++;
        } else {
            i += strspn(fmt + i, "0123456789");
        }
    }
    const size_t len_at = i;
    if ((fmt[i] == 'h' || fmt[i] == 'l') && fmt[i + 1] == fmt[i]) {
        i += 2;
    } else if (strchr("hlLzjt", fmt[i]) != NULL && fmt[i] != '\0') {
        i += 1;
    }
    if (fmt[i] == '\0' || strchr("diouxXcspfFeEgGaA", fmt[i]) == NULL || i + 2 > sizeof c->text) {
        return 0;
    }
    memcpy(c->len, fmt + len_at, i - len_at);
    c->len[i - len_at] = '\0';
    c->conv = fmt[i];
    c->text[0] = '%';
    memcpy(c->text + 1, fmt, i + 1);
    c->text[i + 2] = '\0';
    return i + 1;
}

/* Remember the first non-finite value x and where it goes. */
static void note_nonfinite(ins_outfile *o, double x)
{
    if (o->bad_line == 0) {
        o->bad_line = o->line;
        o->bad_field = o->field;
        snprintf(o->bad_text, sizeof o->bad_text, "%s%s", signbit(x) ? "-" : "",
                 isnan(x) ? "nan" : "inf");
    }
    o->failed = 1;
}

/* PUT_STARS of the next argument of ap, of type T (fetched once). */
#define PUT_NEXT(o, c, stars, ap, T)                                                               \
    do {                                                                                           \
        const T v_ = va_arg(*(ap), T);                                                             \
        PUT_STARS((c)->text, (c)->n_star, stars, v_);                                              \
    } while (0)

/* An integer conversion of c with its length modifier. */
static void put_integer(ins_outfile *o, const conv_spec *c, const int *stars, va_list *ap)
{
    const int is_signed = c->conv == 'd' || c->conv == 'i';
    const char *l = c->len;
    if (strcmp(l, "l") == 0) {
        if (is_signed) {
            PUT_NEXT(o, c, stars, ap, long);
        } else {
            PUT_NEXT(o, c, stars, ap, unsigned long);
        }
    } else if (strcmp(l, "ll") == 0) {
        if (is_signed) {
            PUT_NEXT(o, c, stars, ap, long long);
        } else {
            PUT_NEXT(o, c, stars, ap, unsigned long long);
        }
    } else if (strcmp(l, "z") == 0) {
        PUT_NEXT(o, c, stars, ap, size_t);
    } else if (strcmp(l, "j") == 0) {
        PUT_NEXT(o, c, stars, ap, intmax_t);
    } else if (strcmp(l, "t") == 0) {
        PUT_NEXT(o, c, stars, ap, ptrdiff_t);
    } else if (is_signed) { /* int, and hh/h (promoted to int) */
        PUT_NEXT(o, c, stars, ap, int);
    } else {
        PUT_NEXT(o, c, stars, ap, unsigned);
    }
}

/* One conversion c, its arguments from *ap. */
static void put_conversion(ins_outfile *o, const conv_spec *c, va_list *ap)
{
    int stars[2] = {0, 0};
    for (int k = 0; k < c->n_star; ++k) {
        stars[k] = va_arg(*ap, int);
    }
    if (strchr("fFeEgGaA", c->conv) != NULL) {
        if (c->len[0] == 'L') {
            const long double x = va_arg(*ap, long double);
            if (!isfinite(x)) {
                note_nonfinite(o, (double)x);
            }
            PUT_STARS(c->text, c->n_star, stars, x);
        } else {
            const double x = va_arg(*ap, double);
            if (!isfinite(x)) {
                note_nonfinite(o, x);
            }
            PUT_STARS(c->text, c->n_star, stars, x);
        }
    } else if (c->conv == 's' && strcmp(c->text, "%s") == 0) {
        const char *str = va_arg(*ap, const char *);
        put(o, str, strlen(str)); /* as is: a checkpoint's text may be large */
    } else if (c->conv == 's') {
        PUT_NEXT(o, c, stars, ap, char *);
    } else if (c->conv == 'c') {
        PUT_NEXT(o, c, stars, ap, int);
    } else if (c->conv == 'p') {
        PUT_NEXT(o, c, stars, ap, void *);
    } else {
        put_integer(o, c, stars, ap);
    }
}

/* The format's literal text and conversions, in order. */
static void put_format(ins_outfile *o, const char *fmt, va_list *ap)
{
    while (*fmt != '\0' && !o->failed) {
        const char *pct = strchr(fmt, '%');
        const size_t lit = pct ? (size_t)(pct - fmt) : strlen(fmt);
        put(o, fmt, lit);
        fmt += lit;
        if (*fmt == '\0') {
            break;
        }
        if (fmt[1] == '%') {
            put(o, "%", 1);
            fmt += 2;
            continue;
        }
        conv_spec c = {0};
        const size_t n = parse_spec(fmt + 1, &c);
        if (n == 0) {
            o->failed = 1; /* %n or a malformed specification: not written */
            break;
        }
        put_conversion(o, &c, ap);
        fmt += 1 + n;
    }
}

void ins_outfile_printf(ins_outfile *o, const char *fmt, ...)
{
    if (o->f == NULL) {
        o->failed = 1;
        return;
    }
    if (o->line == 0) {
        o->line = 1;
    }
    va_list ap;
    va_start(ap, fmt);
    put_format(o, fmt, &ap);
    va_end(ap);
}

void ins_outfile_optional(ins_outfile *o, const char *prefix, const char *fmt, double x)
{
    ins_outfile_printf(o, "%s", prefix);
    if (!isnan(x)) {
        conv_spec c = {0};
        const char *pct = strchr(fmt, '%');
        if (pct == NULL || parse_spec(pct + 1, &c) == 0 || strchr("fFeEgGaA", c.conv) == NULL ||
            c.n_star != 0 || c.len[0] != '\0') {
            o->failed = 1; /* not one double conversion */
            return;
        }
        ins_outfile_printf(o, fmt, x);
    }
}

/* The name of column field of o's first line into out ("" when there is none). */
static void column_name(const ins_outfile *o, unsigned long field, char *out, size_t size)
{
    out[0] = '\0';
    if (o->bad_line < 2) {
        return;
    }
    const char *p = o->head, *end = o->head + o->head_len;
    for (unsigned long k = 0; k < field && p < end; ++k) {
        const char *comma = memchr(p, ',', (size_t)(end - p));
        p = comma ? comma + 1 : end;
    }
    size_t n = 0;
    while (p + n < end && p[n] != ',' && p[n] != '\n' && p[n] != '\r') {
        ++n;
    }
    if (n > 0) {
        snprintf(out, size, " in column %.*s", (int)(n < 200 ? n : 200), p);
    }
}

ins_status ins_outfile_close(ins_outfile *o, ins_err *err)
{
    if (o->f == NULL) {
        o->errnum = EBADF;
        ins_err_set(err, "%s: not open", o->final_path);
        return INS_ERR_IO;
    }
    /* fsync: the data on the disk before ins_outfile_commit renames it into
     * place, so a power cut leaves the old file or the whole new one */
    int bad = o->failed || fflush(o->f) != 0 || ferror(o->f) || fsync(fileno(o->f)) != 0;
    const int saved = errno;
    if (fclose(o->f) != 0) {
        bad = 1;
    }
    o->f = NULL;
    if (o->bad_line != 0) {
        char col[256];
        column_name(o, o->bad_field, col, sizeof col);
        o->errnum = EDOM;
        ins_err_set(err,
                    "%s:%lu: non-finite value %s%s, not written (expected finite numbers: an "
                    "input value is out of the range the model holds for)",
                    o->final_path, o->bad_line, o->bad_text, col);
        unlink(o->tmp_path);
        o->tmp_path[0] = '\0';
        return INS_ERR_NUMERIC;
    }
    if (bad) {
        o->errnum = saved ? saved : errno ? errno : EIO;
        ins_err_set(err, "%s: write failed: %s", o->final_path, strerror(saved ? saved : errno));
        unlink(o->tmp_path);
        o->tmp_path[0] = '\0';
        return INS_ERR_IO;
    }
    return INS_OK;
}

ins_status ins_outfile_commit(ins_outfile *o, ins_err *err)
{
    /* again at the rename: the target may have been replaced since the open */
    ins_status st = regular_or_new(o->final_path, o->target_path, err);
    if (st != INS_OK) {
        o->errnum = errno;
        return st;
    }
    if (rename(o->tmp_path, o->target_path) != 0) {
        o->errnum = errno;
        ins_err_set(err, "%s: cannot rename into place: %s", o->final_path, strerror(errno));
        return INS_ERR_IO;
    }
    o->tmp_path[0] = '\0';
    return INS_OK;
}

void ins_outfile_discard(ins_outfile *o)
{
    if (o->f != NULL) {
        fclose(o->f);
        o->f = NULL;
    }
    if (o->tmp_path[0] != '\0') {
        unlink(o->tmp_path);
        o->tmp_path[0] = '\0';
    }
}

/* Create one directory; an existing one is fine. */
static ins_status mkdir_one(const char *path, ins_err *err)
{
    if (mkdir(path, 0777) != 0 && errno != EEXIST) {
        ins_err_set(err, "%s: cannot create directory: %s", path, strerror(errno));
        return INS_ERR_IO;
    }
    return INS_OK;
}

ins_status ins_outfile_mkdir_p(const char *dir, ins_err *err)
{
    char buf[4096];
    if (strlen(dir) >= sizeof buf) {
        ins_err_set(err, "%s: output directory path too long", dir);
        return INS_ERR_IO;
    }
    strcpy(buf, dir);
    for (char *p = buf + 1; *p != '\0'; ++p) {
        if (*p == '/') {
            *p = '\0';
            if (mkdir_one(buf, err) != INS_OK) {
                return INS_ERR_IO;
            }
            *p = '/';
        }
    }
    if (mkdir_one(buf, err) != INS_OK) {
        return INS_ERR_IO;
    }
    struct stat sb;
    if (stat(buf, &sb) != 0 || !S_ISDIR(sb.st_mode)) {
        ins_err_set(err, "%s: not a directory", buf);
        return INS_ERR_IO;
    }
    return INS_OK;
}
