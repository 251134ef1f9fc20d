/*
 * traj_make - write the shipped trajectory files from their maneuver files.
 *
 *   traj_make TRAJ_DIR      e.g.  build/trajectories/traj_make trajectories/
 *   traj_make --add-odometry TRAJ_DIR
 *
 * For each entry of the library (traj_library, traj_maneuver.h) reads
 * TRAJ_DIR/maneuvers/<maneuver>, generates it (traj_generate_maneuver) and
 * writes TRAJ_DIR/<csv> (temporary file + rename, traj_write_csv), printing
 * each path. `strapsim generate` writes the same file from one maneuver.
 * The generated files carry the odometry columns (traj_odo.h) of the
 * maneuver's vehicle. --add-odometry instead reads each TRAJ_DIR/<csv> and
 * writes it back with the odometry columns of its maneuver's vehicle added,
 * computed from the file's own rows: the 19 columns stay the same bytes (a
 * fresh generation moves some by rounding, up to 1.4e-13 relative, with the
 * toolchain; test_maneuver's library test allows 1e-12).
 * Exit status 0 on success, 1 on a failure (message on stderr), 2 on wrong
 * usage.
 */
#include <stdio.h>
#include <string.h>

#include "traj.h"
#include "traj_maneuver.h"
#include "traj_odo.h"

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

/* The shipped file csv_path with the odometry columns of m's vehicle added (--add-odometry). */
static ins_status add_odometry(const traj_maneuver *m, const char *csv_path, traj **tr,
                               ins_err *err)
{
    ins_status st = traj_read_csv(csv_path, tr, err);
    if (st == INS_OK) {
        const traj_odo_geometry g = {m->vehicle.cg_to_front_m, m->vehicle.cg_to_rear_m,
                                     m->vehicle.steering_ratio};
        st = traj_odo_attach(*tr, &g, err);
    }
    return st;
}

/* Generate (or with add_odo complete) and write one shipped file; returns 0 or 1. */
static int make_one(const traj_library_entry *e, const char *dir, int add_odo)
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
        st =
            add_odo ? add_odometry(&m, csv_path, &tr, &err) : traj_generate_maneuver(&m, &tr, &err);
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

/* main - traj_make [--add-odometry] TRAJ_DIR. */
int main(int argc, char **argv)
{
    const int add_odo = argc == 3 && strcmp(argv[1], "--add-odometry") == 0;
    if ((argc != 2 && !add_odo) || argv[argc - 1][0] == '\0') {
        fprintf(stderr, "usage: traj_make [--add-odometry] TRAJ_DIR\n"
                        "  writes TRAJ_DIR/<name>.csv from TRAJ_DIR/maneuvers/<name>.yaml for\n"
                        "  every trajectory of the shipped library; --add-odometry: adds the\n"
                        "  odometry columns of the maneuver's vehicle to the existing files\n");
        return 2;
    }
    int failed = 0;
    for (size_t i = 0; i < TRAJ_LIBRARY_COUNT; i++) {
        failed |= make_one(&traj_library[i], argv[argc - 1], add_odo);
    }
    return failed;
}
