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
    INS_OK = 0,         /* success */
    INS_ERR_INPUT = 1,  /* bad input: file contents, scene values, arguments */
    INS_ERR_NOMEM = 2,  /* allocation failed or a size would overflow */
    INS_ERR_IO = 3,     /* a file could not be opened, read or written */
    INS_ERR_NUMERIC = 4 /* numerical failure: singularity, non-finite result */
} ins_status;

/* Capacity of an error message in bytes (including the terminating NUL). */
#define INS_ERR_MSG_BYTES 1024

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

/* ins_status_name - a short constant name for a status ("ok", "bad input", ...). */
const char *ins_status_name(ins_status status);

#endif
