/*
 * mc_fmt.h - small pieces every report writer shares: a CSV number or an
 * empty field, a table cell or "-", and one CSV opened in a directory and
 * then committed whole (ins_outfile.h: a temporary renamed when complete).
 */
#ifndef MC_FMT_H
#define MC_FMT_H

#include <stdio.h>

#include "ins_outfile.h"
#include "ins_status.h"

/* mc_fmt_csv_num - ",v" with %.10g, or "," alone for a value that is not finite. */
void mc_fmt_csv_num(ins_outfile *o, double v);

/* mc_fmt_print_num - " v" right-aligned in width with 4 decimals, or "-" there when v is not
 * finite (a table cell without a value). */
void mc_fmt_print_num(FILE *out, double v, int width);

/* mc_fmt_open - dir (created if needed) and the temporary of dir/name in o; INS_OK or the
 * failure (nothing open then). */
ins_status mc_fmt_open(ins_outfile *o, const char *dir, const char *name, ins_err *err);

/* mc_fmt_finish - close o and rename it into place, or remove it; INS_OK or the failure. */
ins_status mc_fmt_finish(ins_outfile *o, ins_err *err);

#endif
