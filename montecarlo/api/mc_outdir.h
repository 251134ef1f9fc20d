/*
 * mc_outdir.h - private to libstrapsim's api and the command line: the
 * output directory of a command that writes one (run, budget, modes,
 * compare -o, tradeoff -o, allan, plot, and the library's output_dir),
 * checked, locked and, for a new run over an earlier one, staged
 * (doc/robustness.md, "Outputs").
 *
 *   mc_outdir od;
 *   st = mc_outdir_open(&od, dir, MC_OUTDIR_STAGE, &e);  before the first iteration
 *   ... write into od.write_dir ...
 *   st = mc_outdir_commit(&od, &e);                      the staged files into dir
 *   mc_outdir_close(&od, st == INS_OK);                  unlock; clean up a failure
 *
 * open: dir must be a directory (or creatable: then created, parents too)
 * and writable; an empty path, an existing non-directory (a file,
 * /dev/null) is bad input (INS_ERR_INPUT), a directory that cannot be
 * created or written (read-only file system, permissions) INS_ERR_IO. Then
 * an advisory lock (flock on DIR/.strapsim.lock, not waiting): a second
 * command writing into the same directory fails at once (INS_ERR_IO). Under
 * the lock, the stray temporaries ".NAME.XXXXXX" of strapsim's file names
 * and a stale staging directory are removed.
 *
 * MC_OUTDIR_STAGE (a new run, not --resume): when dir already holds files
 * of a run (MC_OUTDIR_RUN_FILES), the new run writes into dir/.strapsim.new
 * and mc_outdir_commit swaps: the earlier run's files that the new run does
 * not write are removed, the new ones renamed over the old, the checkpoint
 * last. A failed run leaves the earlier run as it was; the checkpoint and
 * the CSVs in dir always belong to the same run.
 *
 * An interrupted re-run is not committed: its checkpoint stays in
 * dir/.strapsim.new and the earlier run in dir as it was; `run --resume`
 * continues it there (MC_OUTDIR_RESUME) and swaps at its end, a new staged
 * run removes it, other commands leave it.
 *
 * close: a failure removes the staging directory, and the directories open
 * created (when empty); the lock file is removed and the lock released.
 */
#ifndef MC_OUTDIR_H
#define MC_OUTDIR_H

#include "ins_outfile.h"
#include <stddef.h>

#include "ins_status.h"

/* mc_outdir_open flags. MC_OUTDIR_RESUME (run --resume): when dir holds the
 * staged checkpoint of an interrupted re-run (mc_outdir_pending), write there
 * and swap at the commit. */
#define MC_OUTDIR_STAGE 1u
#define MC_OUTDIR_RESUME 2u

/* The lock file and the staging directory inside an output directory. */
#define MC_OUTDIR_LOCK ".strapsim.lock"
#define MC_OUTDIR_STAGING ".strapsim.new"

/* Capacity of an output directory's path (bytes): below INS_OUTFILE_PATH_BYTES,
 * so that DIR/.strapsim.new/NAME fits an output file's path. */
#define MC_OUTDIR_PATH_BYTES 4000

/* An open output directory. */
typedef struct mc_outdir {
    char dir[MC_OUTDIR_PATH_BYTES];            /* the output directory */
    char write_dir[MC_OUTDIR_PATH_BYTES + 32]; /* where the files go: dir, or its staging dir */
    char created[MC_OUTDIR_PATH_BYTES];        /* top-most directory open created, or "" */
    int lock_fd;                               /* -1: not locked */
    int staging;                               /* files go to dir/.strapsim.new */
    int pending; /* staging holds an interrupted re-run's checkpoint: kept on failure */
} mc_outdir;

ins_status mc_outdir_open(mc_outdir *od, const char *dir, unsigned flags, ins_err *err);
ins_status mc_outdir_commit(mc_outdir *od, ins_err *err);
void mc_outdir_close(mc_outdir *od, int ok);

/*
 * mc_outdir_none - od for a process that does not write (an MPI rank other
 * than 0): write_dir is dir, no lock, nothing to clean.
 */
void mc_outdir_none(mc_outdir *od, const char *dir);

/*
 * mc_outdir_not_input - refuse an output file path that is one of the n
 * input files (the same file: st_dev and st_ino, so also through a symbolic
 * or hard link, "./", ".."). Returns INS_OK or INS_ERR_INPUT naming both.
 * NULL inputs are skipped.
 */
ins_status mc_outdir_not_input(const char *out, const char *const *inputs, size_t n, ins_err *err);

/*
 * mc_outdir_no_input_inside - refuse an output directory in which a file
 * strapsim writes (MC_OUTDIR_RUN_FILES and the others) is one of the n
 * input files. Returns INS_OK or INS_ERR_INPUT.
 */
ins_status mc_outdir_no_input_inside(const mc_outdir *od, const char *const *inputs, size_t n,
                                     ins_err *err);

/*
 * mc_outdir_pending - 1 when dir holds the staged checkpoint of an
 * interrupted re-run (dir/.strapsim.new/strapsim.ckpt), with that staging
 * directory's path in staging; else 0.
 */
int mc_outdir_pending(const char *dir, char *staging, size_t size);

/*
 * mc_outdir_not_output - refuse a file path that a command writes besides
 * its output directory dir (allan --write-scene FILE) when it is one of the
 * files strapsim writes into dir (DIR/allan.csv with -o DIR): the same
 * directory (by device and inode, or the same text when neither exists
 * yet) and one of those names. Returns INS_OK or INS_ERR_INPUT naming both.
 */
ins_status mc_outdir_not_output(const char *dir, const char *path, ins_err *err);

#endif
