/* mc_stdout.c - the non-finite guard on standard output (see mc_stdout.h). */
#include "mc_stdout.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "mc_cli.h"

/* 1 when c may stand beside a number in a table (mc_stdout.h). */
static int separator(char c)
{
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == ',' || c == ';' || c == '|' ||
           c == '(' || c == ')' || c == '[' || c == ']' || c == '=' || c == ':' || c == '%';
}

/* 1 when text[i..j) is one of the words printf writes for a non-finite value. */
static int nonfinite_word(const char *w, size_t len)
{
    static const char *const words[] = {"nan", "inf", "infinity", "NAN", "INF", "INFINITY"};
    for (size_t k = 0; k < sizeof words / sizeof words[0]; ++k) {
        if (strlen(words[k]) == len && memcmp(w, words[k], len) == 0) {
            return 1;
        }
    }
    return 0;
}

const char *mc_stdout_nonfinite(const char *text, size_t n, size_t *line, size_t *field)
{
    size_t ln = 1, fd = 1;
    int in_field = 0;
    for (size_t i = 0; i < n; ++i) {
        const char c = text[i];
        if (c == '\n') {
            ln++;
            fd = 1;
            in_field = 0;
            continue;
        }
        if (c == ' ' || c == '\t' || c == ',') {
            fd += in_field;
            in_field = 0;
            continue;
        }
        const int at_start = i == 0 || separator(text[i - 1]);
        in_field = 1;
        if (!at_start) {
            continue;
        }
        size_t s = i + (c == '-' || c == '+');
        size_t e = s;
        while (e < n &&
               ((text[e] >= 'a' && text[e] <= 'z') || (text[e] >= 'A' && text[e] <= 'Z'))) {
            e++;
        }
        if (e > s && (e == n || separator(text[e])) && nonfinite_word(text + s, e - s)) {
            *line = ln;
            *field = fd;
            return text + i;
        }
    }
    return NULL;
}

void mc_stdout_begin(mc_stdout_hold *h)
{
    memset(h, 0, sizeof *h);
    h->saved = -1;
    fflush(stdout);
    h->tmp = tmpfile();
    if (h->tmp == NULL || (h->saved = dup(STDOUT_FILENO)) < 0 ||
        dup2(fileno(h->tmp), STDOUT_FILENO) < 0) {
        fprintf(stderr,
                "strapsim: note: standard output not held for the non-finite check "
                "(no temporary file: %s)\n",
                strerror(errno));
        if (h->saved >= 0) {
            close(h->saved);
        }
        if (h->tmp != NULL) {
            fclose(h->tmp);
        }
        memset(h, 0, sizeof *h);
        return;
    }
    h->active = 1;
}

/* The held text (malloc'd, *n bytes), or NULL when it cannot be read back. */
static char *held_text(FILE *tmp, size_t *n)
{
    const long size = ftell(tmp);
    char *buf = size >= 0 ? malloc((size_t)size + 1) : NULL;
    if (buf == NULL || fseek(tmp, 0, SEEK_SET) != 0 ||
        fread(buf, 1, (size_t)size, tmp) != (size_t)size) {
        free(buf);
        return NULL;
    }
    *n = (size_t)size;
    return buf;
}

int mc_stdout_end(mc_stdout_hold *h, const char *cmd, int rc)
{
    if (!h->active) {
        return rc;
    }
    fflush(stdout);
    /* the temporary's position follows fd 1 (one open file description) */
    const int bad_write = ferror(stdout);
    const int restored = dup2(h->saved, STDOUT_FILENO) >= 0;
    close(h->saved);
    clearerr(stdout);
    size_t n = 0;
    char *text =
        restored && !bad_write && fseek(h->tmp, 0, SEEK_END) == 0 ? held_text(h->tmp, &n) : NULL;
    fclose(h->tmp);
    h->active = 0;
    if (text == NULL) {
        fprintf(stderr, "strapsim: error: standard output: the held %s table cannot be read back\n",
                cmd);
        return rc == MC_EXIT_OK ? MC_EXIT_FAILURE : rc;
    }
    size_t line = 0, field = 0;
    const char *bad = mc_stdout_nonfinite(text, n, &line, &field);
    if (bad != NULL) {
        size_t len = 0;
        while (bad + len < text + n && !separator(bad[len])) {
            len++;
        }
        const char *from = bad, *to = bad;
        while (from > text && from[-1] != '\n') {
            from--;
        }
        while (to < text + n && *to != '\n') {
            to++;
        }
        fprintf(stderr,
                "strapsim: error: standard output: non-finite value %.*s at line %zu, field %zu "
                "of the %s table (\"%.*s\"); nothing printed (expected finite numbers)\n",
                (int)len, bad, line, field, cmd, (int)(to - from > 200 ? 200 : to - from), from);
        free(text);
        return rc == MC_EXIT_OK ? MC_EXIT_FAILURE : rc;
    }
    fwrite(text, 1, n, stdout);
    free(text);
    return rc;
}
