/*
 * traj_make - write the shipped trajectory files from the generator.
 *
 *   traj_make OUTDIR      e.g.  build/trajectories/traj_make trajectories/
 *
 * Writes each file of the table below into OUTDIR (temporary file + rename,
 * traj_write_csv) and prints its path. Exit status 0 on success, 1 on a
 * failure (message on stderr), 2 on wrong usage.
 */
#include <stdio.h>
#include <string.h>

#include "traj.h"

/* One shipped file: its name and the parameters of the generator. */
typedef struct shipped_file {
    const char *name;
    void (*params)(traj_stop_params *p);
} shipped_file;

static const shipped_file shipped[] = {
    {"aggressive_in_lane_stop_10s.csv", traj_stop_params_in_lane},
};

/* Generate and write one shipped file into outdir; returns 0 or 1. */
static int make_one(const shipped_file *sf, const char *outdir)
{
    char path[4096];
    size_t len = strlen(outdir);
    const char *sep = len > 0 && outdir[len - 1] == '/' ? "" : "/";
    if (snprintf(path, sizeof path, "%s%s%s", outdir, sep, sf->name) >= (int)sizeof path) {
        fprintf(stderr, "traj_make: %s%s%s: path too long\n", outdir, sep, sf->name);
        return 1;
    }
    traj_stop_params p;
    sf->params(&p);
    traj *tr = NULL;
    ins_err err = {{0}};
    ins_status st = traj_generate_stop(&p, &tr, &err);
    if (st == INS_OK) {
        st = traj_write_csv(tr, path, &err);
    }
    traj_free(tr);
    if (st != INS_OK) {
        fprintf(stderr, "traj_make: %s (%s)\n", err.msg, ins_status_name(st));
        return 1;
    }
    printf("%s\n", path);
    return 0;
}

/* main - traj_make OUTDIR. */
int main(int argc, char **argv)
{
    if (argc != 2 || argv[1][0] == '\0') {
        fprintf(stderr, "usage: traj_make OUTDIR\n"
                        "  writes the shipped trajectory files into OUTDIR\n");
        return 2;
    }
    int failed = 0;
    for (size_t i = 0; i < sizeof shipped / sizeof shipped[0]; i++) {
        failed |= make_one(&shipped[i], argv[1]);
    }
    return failed;
}
