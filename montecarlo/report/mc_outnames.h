/*
 * mc_outnames.h - the names strapsim writes into an output directory, and
 * the one check that none of them is a file the command or the library
 * read: every writer with an output directory (run, budget, modes,
 * tradeoff, allan, compare, the library's output_dir) and every single-file
 * writer (import, generate, imu, allan --write-scene) calls it before its
 * work.
 */
#ifndef MC_OUTNAMES_H
#define MC_OUTNAMES_H

#include <stddef.h>

#include "ins_status.h"

/* The files a run writes (mc_report.c, mc_export.h, the run's figures, the checkpoint last:
 * a staged directory's commit moves it in after the others), and the further names of the
 * other commands and their figures. */
extern const char *const mc_outnames_run[];
extern const size_t mc_outnames_n_run;
extern const char *const mc_outnames_other[];
extern const size_t mc_outnames_n_other;

/*
 * mc_outnames_not_input - refuse an output file path that is one of the n
 * input files (the same file: st_dev and st_ino, so also through a symbolic
 * or hard link, "./", ".."), or whose target is not a regular file
 * (ins_outfile_check_target). Returns INS_OK or INS_ERR_INPUT naming both.
 * NULL inputs are skipped.
 */
ins_status mc_outnames_not_input(const char *out, const char *const *inputs, size_t n,
                                 ins_err *err);

/* mc_outnames_dir_not_input - mc_outnames_not_input for DIR/NAME of every name above. */
ins_status mc_outnames_dir_not_input(const char *dir, const char *const *inputs, size_t n,
                                     ins_err *err);

#endif
