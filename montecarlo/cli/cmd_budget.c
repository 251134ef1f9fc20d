/*
 * cmd_budget.c - `strapsim budget`: one Monte Carlo per noise term (sensor
 * × axis × source, only that term on) and one with every term, beside the
 * exact linear prediction and the closed forms (mc_budget.h).
 *
 *   strapsim budget [SCENE] [-o DIR] [--iterations N] [--seed S] [--threads T]
 */
#include <getopt.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "mc_budget.h"
#include "mc_mpi.h"
#include "mc_cli.h"
#include "mc_outdir.h"
#include "mc_scene.h"
#include "traj.h"
#include "traj_nav.h"

static const char budget_help[] =
    "usage: strapsim budget [SCENE] [options]\n"
    "      Error budget of the scene: one Monte Carlo per noise term (sensor x axis x\n"
    "      source, only that term on) plus one with all terms, each with the scene's\n"
    "      iterations; prints the final 1 sigma cross- and along-track per term, sorted by\n"
    "      share of the variance, beside the exact linear prediction and the closed form.\n"
    "\n"
    "options:\n"
    "  -o, --output DIR      output directory (default: out/<scene file stem>)\n"
    "  -n, --iterations N    iterations per Monte Carlo (overrides the scene), 1 .. 1e9\n"
    "  -s, --seed S          random seed (overrides the scene), 0 .. 2^64-1\n"
    "  -t, --threads T       worker threads (default: online cores), 1 .. 256\n"
    "  -q, --quiet           no progress on stderr (iterations, elapsed time, time left)\n"
    "      --progress-s S    when stderr is not a terminal (a log file): a progress line\n"
    "                        every S seconds (default 10; 0: none)\n"
    "      --plot            then draw the budget and convergence figures into DIR\n"
    "      --set KEY=VALUE   override a scene key, as if the file held it (repeatable;\n"
    "                        e.g. --set imu.gyro.bis_dph=5; see scenarios/README.md)\n"
    "  -j, --json            print the budget as one JSON object instead of the table\n"
    "  -h, --help            this text\n"
    "\n"
    "outputs (all three unless the scene's `outputs:` names some of them):\n"
    "  budget.csv          per term and all: final 1 sigma, 3 sigma, 95% CIs, exact linear\n"
    "                      and closed-form 1 sigma, share of the variance, for north, east,\n"
    "                      down, along, cross (m)\n"
    "  budget_vs_time.csv  per term and sample: Monte-Carlo and exact linear 1 sigma (m)\n"
    "  convergence.csv     per term, after each tenth of the iterations: 1 sigma, the\n"
    "                      half-width of its 95% CI, the wall time\n"
    "\n"
    "exit status: 0 ok, 2 bad input or usage, 1 other failure\n";

static const struct option budget_opts[] = {
    MC_CLI_OPT_OUTPUT,   MC_CLI_OPT_ITERATIONS, MC_CLI_OPT_SEED, MC_CLI_OPT_THREADS,
    MC_CLI_OPT_QUIET,    MC_CLI_OPT_PLOT,       MC_CLI_OPT_SET,  MC_CLI_OPT_JSON,
    MC_CLI_OPT_PROGRESS, MC_CLI_OPT_HELP,       MC_CLI_OPT_END};

static const mc_cli_spec budget_spec = {
    .cmd = "budget",
    .help = budget_help,
    .shorts = ":o:n:s:t:qjh",
    .opts = budget_opts,
    .min_iterations = 1,
    .positional = "scene",
};

/* The budget's outputs into the output directory, its table and notes on stdout. */
static ins_status budget_outputs(mc_cli_common *a, mc_budget *b, const mc_cli_inputs *in,
                                 ins_err *e)
{
    const char *dir = mc_cli_out_dir(a, a->scene_path);
    ins_status st = mc_budget_write(dir, b, &in->scene, in->tr, e);
    if (a->json) {
        mc_budget_print_json(stdout, b, &in->scene, in->tr);
        return st;
    }
    mc_budget_print(stdout, b, &in->scene, in->tr);
    fputs(b->pred.note, stdout);
    if (st == INS_OK) {
        printf("outputs in %s/\n", dir);
    }
    return st;
}

int mc_cmd_budget(int argc, char **argv)
{
    mc_cli_common a = {0};
    int rc = mc_cli_parse(&budget_spec, argc, argv, &a, NULL);
    if (rc != 0) {
        return rc < 0 ? MC_EXIT_OK : rc;
    }
    mc_cli_inputs in;
    if ((rc = mc_cli_open_scene(&a, &in)) != 0) {
        return rc;
    }
    if (a.has_seed) {
        in.scene.seed = (uint64_t)a.seed;
    }
    const mc_run_cfg cfg = mc_cli_run_cfg(&a, &in, in.scene.iterations, in.scene.seed);
    ins_err e;
    mc_budget b;
    mc_outdir od; /* checked and locked before the first iteration (mc_outdir.h) */
    const char *dir = mc_cli_out_dir(&a, a.scene_path);
    mc_outdir_none(&od, dir);
    const char *inputs[] = {in.scene.path, in.scene.trajectory_path};
    ins_status st = mc_outdir_no_input_inside(&od, inputs, 2, &e); /* inputs are never outputs */
    if (st == INS_OK && mc_mpi_is_root()) {
        st = mc_outdir_open(&od, dir, 0u, &e);
    }
    if (st != INS_OK) {
        mc_cli_inputs_free(&in);
        return mc_cli_fail(st, &e);
    }
    st = mc_budget_predict(&cfg, &b, &e);
    if (st == INS_OK) {
        fputs(b.note, stderr);
        st = mc_budget_monte_carlo(&cfg, &b, &e);
    }
    if (st == INS_OK) {
        /* mpirun: the outputs are rank 0's */
        st = mc_mpi_is_root() ? budget_outputs(&a, &b, &in, &e) : INS_OK;
        mc_budget_free(&b);
    }
    mc_cli_inputs_free(&in);
    if (st != INS_OK) {
        mc_outdir_close(&od, 0);
        return mc_cli_fail(st, &e);
    }
    rc = a.plot && mc_mpi_is_root() ? mc_cli_plot(a.dir_buf) : MC_EXIT_OK;
    mc_outdir_close(&od, 1);
    return rc;
}
