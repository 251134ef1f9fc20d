/*
 * traj_make - write the shipped trajectory files from their maneuver files.
 *
 *   traj_make TRAJ_DIR      e.g.  build/trajectories/traj_make trajectories/
 *
 * For each entry of the library (traj_library, traj_maneuver.h) reads
 * TRAJ_DIR/maneuvers/<maneuver>, generates it (traj_generate_maneuver) and
 * writes TRAJ_DIR/<csv> (temporary file + rename, traj_write_csv), printing
 * each path. `strapsim generate` writes the same file from one maneuver.
 * Exit status 0 on success, 1 on a failure (message on stderr), 2 on wrong
 * usage.
 */
#include <stdio.h>
#include <string.h>

#include "traj.h"
#include "traj_maneuver.h"

/* dir + "/" + name into buf; returns 0, or 1 when it does not fit. */
static int join(char *buf, size_t size, const char *dir, const char *name)
{
    size_t len = strlen(dir);
    const char *sep = len > 0 && dir[len - 1] == '/' ? "" : "/";
    if (snprintf(buf, size, "%s%s%s", dir, sep, name) >= (int)size) {
        fprintf(stderr, "traj_make: %s%s%s: path too long\n", dir, sep, name);
        return 1;
    }
    return 0;
}

/* Generate and write one shipped file; returns 0 or 1. */
static int make_one(const traj_library_entry *e, const char *dir)
{
    char man_dir[4096], man_path[4096], csv_path[4096];
    if (join(man_dir, sizeof man_dir, dir, "maneuvers") ||
        join(man_path, sizeof man_path, man_dir, e->maneuver) ||
        join(csv_path, sizeof csv_path, dir, e->csv)) {
        return 1;
    }
    traj_maneuver m;
    traj *tr = NULL;
    ins_err err = {{0}};
    ins_status st = traj_maneuver_read(man_path, &m, &err);
    if (st == INS_OK) {
        st = traj_generate_maneuver(&m, &tr, &err);
    }
    if (st == INS_OK) {
        st = traj_write_csv(tr, csv_path, &err);
    }
    traj_free(tr);
    if (st != INS_OK) {
        fprintf(stderr, "traj_make: %s (%s)\n", err.msg, ins_status_name(st));
        return 1;
    }
    printf("%s\n", csv_path);
    return 0;
}

/* main - traj_make TRAJ_DIR. */
int main(int argc, char **argv)
{
    if (argc != 2 || argv[1][0] == '\0') {
        fprintf(stderr, "usage: traj_make TRAJ_DIR\n"
                        "  writes TRAJ_DIR/<name>.csv from TRAJ_DIR/maneuvers/<name>.yaml for\n"
                        "  every trajectory of the shipped library\n");
        return 2;
    }
    int failed = 0;
    for (size_t i = 0; i < TRAJ_LIBRARY_COUNT; i++) {
        failed |= make_one(&traj_library[i], argv[1]);
    }
    return failed;
}
