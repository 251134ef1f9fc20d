#include "ins_status.h"

#include <stdarg.h>
#include <stdio.h>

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
    }
    return "unknown status";
}
