/* mc_fmt.c - the pieces report writers share (see mc_fmt.h). */
#include "mc_fmt.h"

#include <math.h>

void mc_fmt_csv_num(ins_outfile *o, double v)
{
    if (isfinite(v)) {
        ins_outfile_printf(o, ",%.10g", v);
    } else {
        ins_outfile_printf(o, ",");
    }
}

void mc_fmt_print_num(FILE *out, double v, int width)
{
    if (isfinite(v)) {
        fprintf(out, " %*.4f", width, v);
    } else {
        fprintf(out, " %*s", width, "-");
    }
}

ins_status mc_fmt_open(ins_outfile *o, const char *dir, const char *name, ins_err *err)
{
    ins_status st = ins_outfile_mkdir_p(dir, err);
    return st == INS_OK ? ins_outfile_open(o, dir, name, err) : st;
}

ins_status mc_fmt_finish(ins_outfile *o, ins_err *err)
{
    ins_status st = ins_outfile_close(o, err);
    if (st == INS_OK) {
        st = ins_outfile_commit(o, err);
    }
    ins_outfile_discard(o);
    return st;
}
