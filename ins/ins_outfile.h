/*
 * ins_outfile.h - output files written under a temporary name and renamed
 * into place when complete, so a reader never sees half a file.
 *
 *   ins_outfile o;
 *   if (ins_outfile_open(&o, dir, "x.csv", err) == INS_OK) {
 *       ins_outfile_printf(&o, "...");
 *       st = ins_outfile_close(&o, err);      (checks every write and the close)
 *       if (st == INS_OK) st = ins_outfile_commit(&o, err);   (rename)
 *       ins_outfile_discard(&o);              (removes the temporary, if any)
 *   }
 *
 * The temporary is "DIR/.NAME.strapsim-PID.XXXXXX" (mkstemp; PID this
 * process's), in the same directory as the final file (the target of a
 * symbolic link at the path: "What an output replaces" below), so the
 * rename is atomic. Opening DIR/NAME first removes the temporaries of DIR/NAME that a
 * killed strapsim left (kill -9, a power cut): those whose PID is not a live
 * process (kill(PID, 0) fails with ESRCH); a live one's stays. ins_outfile_close fsyncs the
 * temporary before the rename, so a power cut leaves the old file or the whole new one. Every
 * output file of strapsim (the montecarlo/ reports and traj_write_csv) goes through here.
 */
#ifndef INS_OUTFILE_H
#define INS_OUTFILE_H

#include <stdio.h>

#include "ins_status.h"

/* Capacity of an output path in bytes. */
#define INS_OUTFILE_PATH_BYTES 4200

/* Bytes of a file's first line kept to name the column of a non-finite value. */
#define INS_OUTFILE_HEAD_BYTES 2048

/* One output file being written under a temporary name. */
typedef struct ins_outfile {
    char final_path[INS_OUTFILE_PATH_BYTES];
    char target_path[INS_OUTFILE_PATH_BYTES]; /* final_path after its symbolic links */
    char tmp_path[INS_OUTFILE_PATH_BYTES];    /* "" once renamed or removed */
    FILE *f;                                  /* NULL once closed */
    int failed;                               /* a write failed */
    int errnum;          /* errno of the step that failed (0 while none): for callers
                          * that word their own messages */
    unsigned long line;  /* 1-based line being written */
    unsigned long field; /* 0-based comma-separated field of that line */
    unsigned long bad_line,
        bad_field;     /* where the first non-finite value went (bad_line 0: none) */
    char bad_text[16]; /* how it was printed ("inf", "-nan") */
    char head[INS_OUTFILE_HEAD_BYTES]; /* the first line (a CSV's column names), cut */
    size_t head_len;
} ins_outfile;

/*
 * ins_outfile_open - create the temporary of DIR/NAME (DIR must exist).
 * Returns INS_OK, or INS_ERR_IO with the path and the reason in err (o then
 * holds nothing to discard).
 */
ins_status ins_outfile_open(ins_outfile *o, const char *dir, const char *name, ins_err *err);

/*
 * ins_outfile_open_path - as ins_outfile_open, for the final file PATH (its
 * directory must exist; "NAME" alone is in "."), the temporary beside it.
 */
ins_status ins_outfile_open_path(ins_outfile *o, const char *path, ins_err *err);

/*
 * What an output replaces. A symbolic link at the path is followed (to
 * its end, relative links against their directory) and its target is
 * written, the link staying; the temporary goes beside the target, so the
 * rename is atomic there. A target that exists and is not a regular file
 * (a device node such as /dev/null, a FIFO, a socket, a directory) is
 * refused, INS_ERR_INPUT naming it: a rename would replace it, for every
 * user of it. _open, _open_path and _commit (again, just before the
 * rename) apply this rule; so do the helpers below.
 *
 * ins_outfile_target - the target of path into target (size bytes), or
 * INS_ERR_INPUT (not a regular file) / INS_ERR_IO (a link that cannot be
 * followed: a loop, too long) with the path in err.
 * ins_outfile_check_target - the same check alone, for a command to run it
 * before its work.
 * ins_outfile_rename - rename tmp over the target of path, after the check.
 */
ins_status ins_outfile_target(const char *path, char *target, size_t size, ins_err *err);
ins_status ins_outfile_check_target(const char *path, ins_err *err);
ins_status ins_outfile_rename(const char *tmp, const char *path, ins_err *err);

/*
 * ins_outfile_printf - formatted write; a failure is remembered for _close.
 * The final guard of every output file: a floating-point argument
 * (%e %f %g %a, with any flags, width, precision) that is not finite fails
 * the file, and _close names where it went ("PATH:LINE: non-finite value inf
 * in column NAME", NAME from the file's first line). The conversions of C17
 * 7.21.6.1 without %n are understood; the bytes are those of vfprintf.
 */
void ins_outfile_printf(ins_outfile *o, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/*
 * ins_outfile_optional - prefix, then x in format fmt (one double
 * conversion) unless x is NaN, which marks a value that does not exist (a
 * term without an exact prediction or closed form): an empty field, as in
 * every CSV of strapsim. An infinite x still fails the file.
 */
void ins_outfile_optional(ins_outfile *o, const char *prefix, const char *fmt, double x);

/*
 * ins_outfile_close - flush and close. Returns INS_OK when every byte reached
 * the temporary; else INS_ERR_IO, or INS_ERR_NUMERIC when a non-finite value
 * was printed (errnum EDOM), and the temporary is removed.
 */
ins_status ins_outfile_close(ins_outfile *o, ins_err *err);

/*
 * ins_outfile_commit - rename a closed temporary to its final name (to
 * the target of its link, if it is one). Returns INS_OK, INS_ERR_INPUT when
 * the target is now not a regular file, or INS_ERR_IO (the temporary stays
 * for _discard).
 */
ins_status ins_outfile_commit(ins_outfile *o, ins_err *err);

/* ins_outfile_discard - close if open and remove the temporary if any is left. */
void ins_outfile_discard(ins_outfile *o);

/*
 * ins_outfile_mkdir_p - create dir and its parents (mode 0777 less umask); an
 * existing directory is fine. Returns INS_OK or INS_ERR_IO naming the
 * component that failed.
 */
ins_status ins_outfile_mkdir_p(const char *dir, ins_err *err);

#endif
