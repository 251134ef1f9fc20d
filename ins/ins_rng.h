/*
 * ins_rng.h - counter-based random streams (Random123 Philox4x64-10).
 *
 * A stream is keyed by (seed, iteration) and named by a stream id that says
 * which sensor, axis and noise source it feeds; the Philox counter is
 * (stream id, block index). Iteration k of a run therefore draws the same
 * numbers whatever thread or process runs it, and switching one noise term
 * off does not change the numbers of any other term.
 *
 * An ins_rng is a small caller-allocated value (no heap); copy it freely.
 */
#ifndef INS_RNG_H
#define INS_RNG_H

#include <stddef.h>
#include <stdint.h>

/* Sensor kinds, axes and noise sources, used to name streams. */
typedef enum ins_sensor { INS_SENSOR_GYRO = 0, INS_SENSOR_ACCEL = 1 } ins_sensor;

typedef enum ins_source {
    INS_SOURCE_WHITE = 0,          /* ARW (gyro) or VRW (accel) */
    INS_SOURCE_BIS = 1,            /* 1/f bias instability */
    INS_SOURCE_RRW = 2,            /* rate random walk (ins_noise_terms.h) */
    INS_SOURCE_TURN_ON = 3,        /* constant turn-on bias */
    INS_SOURCE_QUANT = 4,          /* quantization (white angle error) */
    INS_SOURCE_TEMP_RAMP = 5,      /* temperature ramp (deterministic: draws nothing) */
    INS_SOURCE_COUNT_RESERVED = 16 /* room for later sources */
} ins_source;

typedef struct ins_rng {
    uint64_t key[2];  /* (seed, iteration) */
    uint64_t stream;  /* stream id, counter word 0 */
    uint64_t block;   /* next block index, counter word 1 */
    double spare[4];  /* unused normals of the last block */
    unsigned n_spare; /* how many of spare[] are unused */
} ins_rng;

/*
 * ins_rng_stream_id - the stream id of (sensor, axis 0..2, source).
 * Returns a distinct id for every distinct triple.
 */
uint64_t ins_rng_stream_id(ins_sensor sensor, unsigned axis, ins_source source);

/*
 * ins_rng_stream_id_copy - the stream id of (sensor, axis, source) of
 * redundant sensor number `copy` (seed §A.6: N identical sensors averaged).
 * Copy 0 is ins_rng_stream_id's stream; copies 1..65535 put the copy number
 * in bits 16..31 (sources stay below 2^16), so every copy has its own
 * numbers and adding copies leaves copy 0's numbers unchanged.
 */
uint64_t ins_rng_stream_id_copy(ins_sensor sensor, unsigned axis, ins_source source, unsigned copy);

/*
 * ins_rng_init - position rng at the start of stream `stream` of (seed, iteration).
 */
void ins_rng_init(ins_rng *rng, uint64_t seed, uint64_t iteration, uint64_t stream);

/*
 * ins_rng_gauss_fill - n independent standard normal variates into out[0..n).
 * Method: Philox4x64-10 gives 4×64 bits per block → 4 uniforms on (0,1]
 * (53-bit, never 0, so the logarithm is finite) → 2 Box–Muller pairs. The sequence for a stream
 * does not depend on how it is split into calls.
 */
void ins_rng_gauss_fill(ins_rng *rng, double *out, size_t n);

/* ins_rng_gauss - one standard normal variate (same sequence as _fill). */
double ins_rng_gauss(ins_rng *rng);

#endif
