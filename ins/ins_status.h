/*
 * ins_status.h - the one status enum and error-message carrier of strapsim.
 *
 * Every fallible function of strapsim returns an ins_status and, on failure,
 * writes a human-readable message into an ins_err supplied by the caller
 * (NULL is allowed and discards the message). Messages about input files are
 * of the form "file:line: what is wrong (expected ...)". On failure a function
 * leaves its outputs untouched. No function of the libraries ends the process.
 */
#ifndef INS_STATUS_H
#define INS_STATUS_H

#include <stddef.h>

typedef enum ins_status {
    INS_OK = 0,          /* success */
    INS_ERR_INPUT = 1,   /* bad input: file contents, scene values, arguments */
    INS_ERR_NOMEM = 2,   /* allocation failed or a size would overflow */
    INS_ERR_IO = 3,      /* a file could not be opened, read or written */
    INS_ERR_NUMERIC = 4, /* numerical failure: singularity, non-finite result */
    INS_CANCELLED = 5    /* stopped on its caller's request before its end: no result, and no
                            fault of the input (a prediction's stop poll, mc_predict.h) */
} ins_status;

/* Capacity of an error message in bytes (including the terminating NUL);
 * room for several "file:line: ..." problems, one per line. */
#define INS_ERR_MSG_BYTES 4096

/* Caller-allocated carrier of one error message. */
typedef struct ins_err {
    char msg[INS_ERR_MSG_BYTES];
} ins_err;

/*
 * ins_err_set - format a message into err (printf style).
 * Given: err (may be NULL: the message is dropped), fmt and arguments.
 * Notes: messages longer than INS_ERR_MSG_BYTES-1 are truncated.
 */
void ins_err_set(ins_err *err, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/*
 * ins_problems - several problems of one input file gathered into one
 * ins_err: one per line, in the order found; the first line is exactly the
 * first problem's message; at most INS_PROBLEMS_SHOWN lines are spelled out
 * (whole lines only, while they fit), the rest are counted in a closing
 * "... and N more problems" line. Caller-allocated; start with
 * ins_problems_init.
 */
#define INS_PROBLEMS_SHOWN 10

typedef struct ins_problems {
    ins_err *err;     /* destination (may be NULL) */
    ins_status first; /* status of the first problem; INS_OK while none */
    size_t n_found;   /* problems found */
    size_t n_shown;   /* of them, written into err */
    size_t used;      /* bytes of err->msg in use (without the NUL) */
} ins_problems;

/* ins_problems_init - an empty list writing into err (NULL: count only). */
void ins_problems_init(ins_problems *pl, ins_err *err);

/*
 * ins_problems_add - record one problem of status st, msg "path:line: ...".
 * A later problem is appended as a new line while fewer than
 * INS_PROBLEMS_SHOWN are shown, every earlier one is shown and it fits with
 * room left for the "more" line; otherwise it is only counted.
 */
void ins_problems_add(ins_problems *pl, ins_status st, const char *msg);

/*
 * ins_problems_finish - append "... and N more problem(s)" for the problems
 * not shown. Returns the status of the first problem, INS_OK when none.
 */
ins_status ins_problems_finish(ins_problems *pl);

/* ins_status_name - a short constant name for a status ("ok", "bad input", ...). */
const char *ins_status_name(ins_status status);

#endif
