/*
 * ins_rng.c - counter-based Gaussian streams on Random123 Philox4x64-10.
 *
 * Block b of stream s under key (seed, iteration) is
 *     w = philox4x64_R(10, ctr = {s, b, 0, 0}, key = {seed, iteration})
 * and turns into four standard normals:
 *     u_i = ((w_i >> 11) + 1) · 2^-53            53-bit uniforms on (0, 1]
 *     r_0 = sqrt(-2 ln u_0),  z_0 = r_0 cos(2π u_1),  z_1 = r_0 sin(2π u_1)
 *     r_1 = sqrt(-2 ln u_2),  z_2 = r_1 cos(2π u_3),  z_3 = r_1 sin(2π u_3)
 * (Box & Muller 1958). u is never 0, so the logarithm is always finite
 * (|z| <= sqrt(-2 ln 2^-53) = 8.57); u = 1 (probability 2^-53) gives r = 0,
 * which is harmless. A 53-bit uniform cannot be open at 1 in double precision
 * (1 - 2^-54 is not representable), hence (0, 1] rather than (0, 1).
 *
 * Normals come out in the order z_0, z_1, z_2, z_3 of block 0, then block 1,
 * and so on. Values of a block not yet handed out wait in rng->spare, so the
 * sequence of a stream does not depend on how the caller splits its calls.
 */
#include "ins_rng.h"

#include <math.h>
#include <string.h>

#include <Random123/philox.h>

/* 2^-53: the spacing of 53-bit uniforms. */
#define INS_RNG_2POW_M53 (1.0 / 9007199254740992.0)

/* 2π */
#define INS_RNG_TWO_PI 6.28318530717958647692

/*
 * rng_block - the four normals of block `block` of the stream of rng.
 * Given: rng (key and stream; its block index and spares are not used),
 * block index. Returned: z[0..4). Does not change rng.
 */
static inline void rng_block(const ins_rng *rng, uint64_t block, double z[4])
{
    philox4x64_ctr_t ctr = {{rng->stream, block, 0, 0}};
    philox4x64_key_t key = {{rng->key[0], rng->key[1]}};
    philox4x64_ctr_t w = philox4x64_R(10, ctr, key);

    double u0 = (double)((w.v[0] >> 11) + 1) * INS_RNG_2POW_M53;
    double u1 = (double)((w.v[1] >> 11) + 1) * INS_RNG_2POW_M53;
    double u2 = (double)((w.v[2] >> 11) + 1) * INS_RNG_2POW_M53;
    double u3 = (double)((w.v[3] >> 11) + 1) * INS_RNG_2POW_M53;

    double r0 = sqrt(-2.0 * log(u0));
    double r1 = sqrt(-2.0 * log(u2));
    double t0 = INS_RNG_TWO_PI * u1;
    double t1 = INS_RNG_TWO_PI * u3;
    z[0] = r0 * cos(t0);
    z[1] = r0 * sin(t0);
    z[2] = r1 * cos(t1);
    z[3] = r1 * sin(t1);
}

/*
 * ins_rng_stream_id - the stream id of (sensor, axis, source).
 * Layout: sensor in bits 48..63, axis in bits 32..47, source in bits 0..31,
 * so distinct triples (sensor < 2^16, axis < 2^16) give distinct ids, and an
 * id read in hex names its triple (0x0001000200000001 = accel, z, BIS).
 */
uint64_t ins_rng_stream_id(ins_sensor sensor, unsigned axis, ins_source source)
{
    return ((uint64_t)sensor << 48) | ((uint64_t)(axis & 0xffffu) << 32) |
           (uint64_t)(uint32_t)source;
}

/* ins_rng_stream_id_copy - the stream of redundant copy `copy` (see ins_rng.h). */
uint64_t ins_rng_stream_id_copy(ins_sensor sensor, unsigned axis, ins_source source, unsigned copy)
{
    return ins_rng_stream_id(sensor, axis, source) | ((uint64_t)(copy & 0xffffu) << 16);
}

/*
 * ins_rng_init - position rng at block 0 of stream `stream` under the key
 * (seed, iteration), with no spare normals.
 */
void ins_rng_init(ins_rng *rng, uint64_t seed, uint64_t iteration, uint64_t stream)
{
    memset(rng, 0, sizeof *rng);
    rng->key[0] = seed;
    rng->key[1] = iteration;
    rng->stream = stream;
    rng->block = 0;
    rng->n_spare = 0;
}

/*
 * ins_rng_gauss_fill - n standard normals into out[0..n): first the spares
 * of the last block, then whole blocks straight into out, then one more
 * block whose unused tail is kept as spares.
 */
void ins_rng_gauss_fill(ins_rng *rng, double *out, size_t n)
{
    size_t i = 0;

    /* Spares: the unused tail spare[4 - n_spare .. 4) of the last block. */
    while (rng->n_spare > 0 && i < n) {
        out[i++] = rng->spare[4u - rng->n_spare];
        rng->n_spare--;
    }

    /* Whole blocks: the hot loop. */
    uint64_t block = rng->block;
    for (; n - i >= 4; i += 4) {
        rng_block(rng, block++, out + i);
    }

    /* Remainder: one block, hand out its head, keep its tail. */
    if (i < n) {
        rng_block(rng, block++, rng->spare);
        unsigned take = (unsigned)(n - i);
        for (unsigned j = 0; j < take; j++) {
            out[i + j] = rng->spare[j];
        }
        rng->n_spare = 4u - take;
    }
    rng->block = block;
}

/* ins_rng_gauss - one standard normal, the next of the same sequence as _fill. */
double ins_rng_gauss(ins_rng *rng)
{
    if (rng->n_spare == 0) {
        rng_block(rng, rng->block++, rng->spare);
        rng->n_spare = 4;
    }
    double z = rng->spare[4u - rng->n_spare];
    rng->n_spare--;
    return z;
}
