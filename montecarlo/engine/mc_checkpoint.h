/*
 * mc_checkpoint.h - checkpoints of a Monte-Carlo run, for resuming and
 * extending it (`strapsim run --resume DIR`).
 *
 * A checkpoint is the merged statistics of the first `blocks` whole blocks
 * of MC_BLOCK_ITERATIONS iterations (mc_run.h), saved bit for bit, with what
 * is needed to refuse resuming a different run: the strapsim version, the
 * scene file (absolute path and a hash of its bytes), a hash of the
 * trajectory's values, the seed and the iteration target. Because the driver
 * merges blocks strictly in block order, merging blocks [blocks, n) into the
 * saved total gives the same bits as an uninterrupted run.
 *
 * File DIR/strapsim.ckpt, text, written to a temporary name and renamed
 * (ins_outfile.h):
 *
 *   strapsim checkpoint 2                the format's version (an older one is refused)
 *   version: 0.1.0
 *   configuration: run                   what the sums are of: "run", or a budget's
 *                                        "budget row R of N" (budget_RR.ckpt)
 *   scene_file: /abs/path/scene.yaml
 *   scene_fnv1a64: 0123456789abcdef      FNV-1a 64 of the scene file's bytes
 *   scene_set: imu.gyro.bis_dph=5        one line per --set override, in order (none
 *                                        without overrides)
 *   model_fnv1a64: 0123456789abcdef      mc_ckpt_model_hash: the model as read, so
 *                                        also its imu:, initial:, covariance_file:
 *                                        and kalibr: files
 *   trajectory_fnv1a64: 0123456789abcdef mc_ckpt_traj_hash
 *   seed: 1
 *   iterations: 3000                     the run's target
 *   block_iterations: 50
 *   blocks: 20                           merged whole blocks
 *   count: 1000                          = blocks · block_iterations
 *   data: 2001 5                         samples, channels (5; 20 with the control
 *                                        variate, 8 of an ekf run); then one line per
 *   1000 0x0p+0 0x0p+0 ...               sample: the count the sums hold (= count),
 *                                        mean, m2 per channel (C99 %a)
 *   checksum: 0123456789abcdef           FNV-1a 64 of every byte before this line
 *
 * Hexadecimal floating point is exact: strtod reads back the same bits.
 */
#ifndef MC_CHECKPOINT_H
#define MC_CHECKPOINT_H

#include <stddef.h>
#include <stdint.h>

#include "ins_status.h"
#include "mc_scene.h"
#include "mc_stats.h"
#include "traj.h"

/* File name of the checkpoint inside the output directory. */
#define MC_CKPT_FILE "strapsim.ckpt"

/* Largest checkpoint file read (bytes): 2^30, about 20 million values. */
#define MC_CKPT_MAX_BYTES (1024L * 1024L * 1024L)

/* Largest iteration target of a checkpoint: the --iterations limit (mc_cli.c). */
#define MC_CKPT_MAX_ITERATIONS 1000000000L

/*
 * Bytes a checkpoint takes at most: MC_CKPT_HEADER_BYTES for the header
 * (the scene's path is at most MC_SCENE_PATH_BYTES) and the checksum, and
 * per sample the count (at most 10 digits, MC_CKPT_MAX_ITERATIONS, and a
 * separator) and 2·MC_N_CHAN values of at most 25 characters ("%a" of a
 * double: "-0x1.fffffffffffffp-1022" and a separator). A run whose
 * trajectory makes the bound exceed MC_CKPT_MAX_BYTES is refused at start
 * (mc_ckpt_info_init): about 4.10 million samples.
 */
#define MC_CKPT_HEADER_BYTES (MC_SCENE_PATH_BYTES + 1024L)
#define MC_CKPT_VALUE_BYTES 25L
#define MC_CKPT_COUNT_BYTES 11L

/* What identifies the run a checkpoint belongs to. */
typedef struct mc_ckpt_info {
    char version[64]; /* strapsim version that wrote it */
    char config[64];  /* "run" (MC_CKPT_RUN_CONFIG, also when "") or "budget row R of N" */
    char scene_path[MC_SCENE_PATH_BYTES]; /* absolute path of the scene file */
    uint64_t scene_hash;                  /* FNV-1a 64 of the scene file's bytes */
    char sets[MC_SCENE_SETS_BYTES];       /* the --set overrides (mc_scene.sets), "" none */
    uint64_t model_hash;                  /* mc_ckpt_model_hash of the scene as read */
    uint64_t traj_hash;                   /* mc_ckpt_traj_hash of its trajectory */
    uint64_t seed;                        /* random seed of the run */
    long iterations;                      /* iteration target of the run */
    long blocks;                          /* merged whole blocks (set by the writer) */
} mc_ckpt_info;

/* The configuration of a run's checkpoint (mc_ckpt_info.config). */
#define MC_CKPT_RUN_CONFIG "run"

/* Where the checkpoints of a running run go: the context of mc_ckpt_callback. */
typedef struct mc_ckpt_sink {
    const char *dir;   /* output directory (created when the first checkpoint is written) */
    mc_ckpt_info info; /* the run's identity; blocks is filled per checkpoint */
    ins_status status; /* of the latest checkpoint: INS_OK, or why it was not written */
    ins_err err;       /* its message when status is not INS_OK */
} mc_ckpt_sink;

/*
 * mc_ckpt_fnv1a64 - continue the 64-bit FNV-1a hash h over n bytes at p
 * (start with MC_FNV1A64_OFFSET). Fowler, Noll, Vo: offset basis
 * 0xcbf29ce484222325, prime 0x100000001b3. Not cryptographic: it detects
 * accidental change, not tampering.
 */
#define MC_FNV1A64_OFFSET 0xcbf29ce484222325ULL
uint64_t mc_ckpt_fnv1a64(uint64_t h, const void *p, size_t n);

/*
 * mc_ckpt_text - a cursor over the text of a checkpoint file read into memory and
 * NUL-terminated (a run's, and a budget's index, mc_budget_ckpt.h): path for the messages, p the
 * next unread character, line the 1-based line of p as its reader counts it, err where a
 * refusal goes.
 */
typedef struct mc_ckpt_text {
    const char *path;
    char *p;
    unsigned long line;
    ins_err *err;
} mc_ckpt_text;

/* mc_ckpt_text_line - the next line of t (its '\n' replaced by NUL in place), or NULL at the
 * end of the text. t->line is not changed: the reader counts the lines it means. */
char *mc_ckpt_text_line(mc_ckpt_text *t);

/* mc_ckpt_text_bad - the refusal "PATH:LINE: " and what printf makes of fmt into t->err;
 * returns INS_ERR_INPUT. */
ins_status mc_ckpt_text_bad(const mc_ckpt_text *t, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/*
 * mc_ckpt_traj_hash - FNV-1a 64 of a trajectory's sample count and the bits
 * of every value the run uses (times, positions, velocities, attitudes, body
 * rates, accelerations, gravity vectors and magnitude).
 */
uint64_t mc_ckpt_traj_hash(const traj *tr);

/*
 * mc_ckpt_model_hash - FNV-1a 64 of every value of the scene's model that a
 * run draws from: the IMU's noise and its redundancy and ΔT, the initial
 * errors (their 1σ keys or covariance file), vibration, odometry, the EKF's
 * keys, the noise record, the 1/f generator, the mechanism, gravity and
 * navigation mode, and where a `gnss:` section is given (mode ekf_gnss) the
 * receiver's model, what navigates the stop and outage_s (without one the
 * hash is what it was before gnss: existed). So a changed `imu:`, `initial:`, `covariance_file:` or
 * `kalibr:` file is seen whatever its path (the scene's own bytes are
 * scene_hash, the trajectory traj_hash); iterations, seed, name and outputs
 * are not part of it. Field by field, so padding never enters.
 */
uint64_t mc_ckpt_model_hash(const mc_scene *scene);

/*
 * mc_ckpt_config_match - INS_OK when the checkpoint saved (read from path)
 * holds the configuration config, else INS_ERR_INPUT naming both (a
 * budget_01.ckpt copied from budget_00.ckpt).
 */
ins_status mc_ckpt_config_match(const char *path, const mc_ckpt_info *saved, const char *config,
                                ins_err *err);

/*
 * mc_ckpt_sets_match - INS_OK when the n --set overrides kv given again with
 * a resume are the checkpoint's saved->sets (same texts, same order), or
 * none are given; else INS_ERR_INPUT naming both.
 */
ins_status mc_ckpt_sets_match(const char *path, const mc_ckpt_info *saved, const char *const *kv,
                              size_t n, ins_err *err);

/*
 * mc_ckpt_info_init - the identity of the run of scene (read from
 * scene->path) and tr with seed and iterations: version STRAPSIM_VERSION,
 * configuration MC_CKPT_RUN_CONFIG, the scene's absolute path and hashes;
 * blocks 0. Returns INS_OK, or
 * INS_ERR_IO when the scene file cannot be resolved or read again, or
 * INS_ERR_INPUT when the checkpoint could not be read back: a scene path
 * holding a line break, a trajectory whose checkpoint could exceed
 * MC_CKPT_MAX_BYTES.
 */
ins_status mc_ckpt_info_init(mc_ckpt_info *info, const mc_scene *scene, const traj *tr,
                             uint64_t seed, long iterations, ins_err *err);

/*
 * mc_ckpt_info_match - check that a checkpoint (saved, read from path) can
 * be resumed by the run now: same version, scene bytes, model (the included
 * files), trajectory values, --set overrides and seed (the configuration is
 * mc_ckpt_config_match's). Returns INS_OK or INS_ERR_INPUT naming what differs.
 */
ins_status mc_ckpt_info_match(const char *path, const mc_ckpt_info *saved, const mc_ckpt_info *now,
                              ins_err *err);

/*
 * mc_ckpt_write - write DIR/strapsim.ckpt for info (blocks as given) and
 * acc, whose count must be blocks · MC_BLOCK_ITERATIONS. Temporary + rename:
 * an existing checkpoint is replaced only by a complete one. DIR must exist.
 * Returns INS_OK, INS_ERR_INPUT (count does not match blocks) or INS_ERR_IO
 * (with the path and the reason, e.g. "No space left on device").
 */
ins_status mc_ckpt_write(const char *dir, const mc_ckpt_info *info, const mc_acc *acc,
                         ins_err *err);

/*
 * mc_ckpt_read - read and check DIR/strapsim.ckpt: the checksum first, then
 * every header line, the ranges of the fields (iterations at most
 * MC_CKPT_MAX_ITERATIONS, blocks at most ⌊iterations / block_iterations⌋),
 * the sizes (at most MC_CKPT_MAX_BYTES, the data's shape against the file's
 * size) and every value (finite; m2 >= 0). Returns INS_OK
 * with *info and *acc (free with mc_acc_free), or INS_ERR_INPUT ("path:line:
 * what is wrong (expected ...)"; a missing file or a directory is bad input
 * too) or INS_ERR_NOMEM, with *info and *acc untouched.
 */
ins_status mc_ckpt_read(const char *dir, mc_ckpt_info *info, mc_acc **acc, ins_err *err);

/*
 * mc_ckpt_write_text - write len bytes of text and the line "checksum: H"
 * (H = mc_ckpt_fnv1a64 of the text, 16 hex digits) atomically to dir/name
 * (ins_outfile: a temporary, then renamed). The run's and the budget's
 * checkpoint files end so. INS_OK or INS_ERR_IO.
 */
ins_status mc_ckpt_write_text(const char *dir, const char *name, const char *text, size_t len,
                              ins_err *err);

/*
 * mc_ckpt_write_named, mc_ckpt_read_named - mc_ckpt_write and mc_ckpt_read
 * of DIR/NAME instead of DIR/strapsim.ckpt (a budget keeps one checkpoint per
 * configuration, mc_budget.h).
 */
ins_status mc_ckpt_write_named(const char *dir, const char *name, const mc_ckpt_info *info,
                               const mc_acc *acc, ins_err *err);
ins_status mc_ckpt_read_named(const char *dir, const char *name, mc_ckpt_info *info, mc_acc **acc,
                              ins_err *err);

/*
 * mc_ckpt_callback - an mc_checkpoint_fn (mc_run.h) for ctx = mc_ckpt_sink:
 * creates the directory when needed and writes the checkpoint of blocks.
 * A failed write does not stop the run (what is computed is kept in memory
 * for the outputs): it is recorded in sink->status and sink->err, and
 * INS_OK is returned; a later checkpoint that succeeds clears it. The caller
 * checks sink->status after the run.
 */
ins_status mc_ckpt_callback(void *ctx, const mc_acc *total, long blocks, ins_err *err);

#endif
