#include "ins_status.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

/* Room kept for the closing "... and N more problems" line (bytes). */
#define INS_PROBLEMS_MORE_BYTES 48

void ins_err_set(ins_err *err, const char *fmt, ...)
{
    if (err == NULL) {
        return;
    }
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->msg, sizeof err->msg, fmt, ap);
    va_end(ap);
}

const char *ins_status_name(ins_status status)
{
    switch (status) {
    case INS_OK:
        return "ok";
    case INS_ERR_INPUT:
        return "bad input";
    case INS_ERR_NOMEM:
        return "out of memory";
    case INS_ERR_IO:
        return "i/o error";
    case INS_ERR_NUMERIC:
        return "numerical failure";
    case INS_CANCELLED:
        return "cancelled";
    }
    return "unknown status";
}

void ins_problems_init(ins_problems *pl, ins_err *err)
{
    pl->err = err;
    pl->first = INS_OK;
    pl->n_found = 0;
    pl->n_shown = 0;
    pl->used = 0;
}

void ins_problems_add(ins_problems *pl, ins_status st, const char *msg)
{
    pl->n_found++;
    if (pl->n_found == 1) {
        pl->first = st;
        pl->n_shown = 1;
        if (pl->err != NULL) {
            snprintf(pl->err->msg, sizeof pl->err->msg, "%s", msg);
            pl->used = strlen(pl->err->msg);
        }
        return;
    }
    const size_t len = strlen(msg);
    if (pl->err == NULL || pl->n_shown + 1 != pl->n_found || pl->n_shown >= INS_PROBLEMS_SHOWN ||
        pl->used + 1 + len + INS_PROBLEMS_MORE_BYTES >= sizeof pl->err->msg) {
        return;
    }
    pl->err->msg[pl->used++] = '\n';
    memcpy(pl->err->msg + pl->used, msg, len + 1);
    pl->used += len;
    pl->n_shown++;
}

ins_status ins_problems_finish(ins_problems *pl)
{
    const size_t more = pl->n_found - pl->n_shown;
    if (more > 0 && pl->err != NULL && pl->used + INS_PROBLEMS_MORE_BYTES <= sizeof pl->err->msg) {
        snprintf(pl->err->msg + pl->used, sizeof pl->err->msg - pl->used,
                 "\n... and %zu more problem%s", more, more == 1 ? "" : "s");
    }
    return pl->first;
}
