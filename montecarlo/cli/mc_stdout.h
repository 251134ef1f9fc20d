/*
 * mc_stdout.h - the non-finite guard on standard output: the
 * tables of run, predict, budget, tradeoff, compare, check, allan, import and modes
 * are held until the command ends (its file descriptor 1 on an unlinked
 * temporary file) and checked as a whole; a table holding a non-finite
 * number ("nan", "-nan", "inf", "-inf" as printf's %e/%f/%g write them) is
 * not printed: the command fails (exit 1) with the line and the field.
 *
 *   mc_stdout_hold h;
 *   mc_stdout_begin(&h);
 *   rc = command(...);
 *   rc = mc_stdout_end(&h, "run", rc);
 */
#ifndef MC_STDOUT_H
#define MC_STDOUT_H

#include <stddef.h>
#include <stdio.h>

/* Standard output held in a temporary file. */
typedef struct mc_stdout_hold {
    int active; /* 1: fd 1 is the temporary */
    int saved;  /* the real fd 1 (dup) */
    FILE *tmp;  /* the temporary (tmpfile) */
} mc_stdout_hold;

/*
 * mc_stdout_begin - hold standard output. When no temporary can be made
 * (no writable TMPDIR), it is not held and h->active is 0: the output goes
 * out unchecked, as before (a note on stderr says so).
 */
void mc_stdout_begin(mc_stdout_hold *h);

/*
 * mc_stdout_end - restore standard output and write the held text to it,
 * unless it holds a non-finite number: then nothing is written, a message
 * "standard output: non-finite value TOKEN at line L, field F of the CMD
 * table ..." goes to stderr and the result is MC_EXIT_FAILURE (rc when the
 * command had failed already). Returns rc otherwise.
 */
int mc_stdout_end(mc_stdout_hold *h, const char *cmd, int rc);

/*
 * mc_stdout_nonfinite - the first non-finite number in text[0..n): a word
 * "nan", "inf", "infinity" (or in capitals, as %E/%G write them) with an
 * optional sign, between separators of a table (start or end, blank, tab,
 * line end, ',', ';', '|', '(', ')', '[', ']', '=', ':', '%'); so "info",
 * "nan.csv" or "/tmp/inf/" are not. Returns a pointer to it (its sign
 * included) and its 1-based line and blank- or comma-separated field in
 * *line, *field; NULL when there is none.
 */
const char *mc_stdout_nonfinite(const char *text, size_t n, size_t *line, size_t *field);

#endif
