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
 *
 * Speed. glibc's log and sincos cost ~5 and ~24 ns a call here, several
 * times the 2.1 ns of the Philox word each consumes, and do not vectorise.
 * So ln, cos and sin are our own branch-free polynomial kernels (below),
 * and the Box–Muller transform runs over up to INS_RNG_BATCH_BLOCKS blocks
 * at a time in one plain loop over arrays of Philox words (rng_transform)
 * that GCC and clang vectorise: SSE2 baseline, and on x86-64 Linux also
 * AVX2 and AVX-512F copies, one picked at load time (INS_RNG_CLONES).
 * Philox itself stays scalar: SIMD has no 64×64→128-bit multiply.
 * Measured on the 2-core AVX-512 development machine (CPU time, gcc 12
 * -O3, fills of 4096, other jobs running): 15.3 ns per normal with libm,
 * 3.5 ns now, of which 2.1-2.2 ns is Philox; ins_rng_gauss 16.9 → 5.5 ns.
 *
 * Reproducibility. Every block, whether drawn by ins_rng_gauss (8 blocks
 * at a time, into rng->spare) or by ins_rng_gauss_fill, goes through that
 * same loop, and each element through the same IEEE operations in the same
 * order, whether it lands in a vector lane or in the scalar tail: results
 * are bit-identical whatever the split of the calls and whichever copy of
 * the loop runs. That needs two things of the compiler, both set for this
 * file in ins/meson.build: no FMA contraction (-ffp-contract=off; GCC's
 * default under -std=c17 anyway, clang's is not) and no value-changing
 * optimisation (never -ffast-math or -fassociative-math: the 2^52 tricks
 * below depend on (x + C) − C being evaluated as written);
 * -fno-math-errno only lets sqrt become one instruction.
 *
 * Kernels (u = K·2^-53, K = (w >> 11) + 1 in [1, 2^53]):
 *  - u itself, exactly, from two halves of K (rng_uniform_radius).
 *  - ln u: u = 2^k·m with m in [sqrt(1/2), sqrt(2)) split off by bit
 *    manipulation (exact), f = m − 1, s = f/(2 + f), and the fdlibm
 *    __ieee754_log formula ln(1+f) = f − (f²/2 − s·(f²/2 + R(s²))) with
 *    its degree-14 minimax R (Sun Microsystems 1993, e_log.c; the
 *    branch-free form FreeBSD msun and musl use). fdlibm: error < 1 ulp.
 *  - cos(2πu), sin(2πu): q = round(4u) and W = K − q·2^51, so that
 *    u = q/4 + W·2^-53 with |W·2^-53| <= 1/8, both exact integer
 *    operations; θ = 2π·W·2^-53 in [−π/4, π/4); the fdlibm __kernel_sin /
 *    __kernel_cos minimax polynomials (k_sin.c, k_cos.c, in the
 *    branch-free form of FreeBSD's k_sincos.h; error < 1 ulp); then the
 *    rotation by quadrant q with bit masks. The reduction is exact, so
 *    only the rounding of θ = fl(2π)·W·2^-53 is added, unlike
 *    cos(2π·u) in libm, which first rounds 2π·u (up to 6.9e-16 rad off at
 *    u near 1).
 * Accuracy (tests/test_rng.c): the sum of the kernel and rounding errors is
 * at most 6.35·2^-53 relative; measured over 2·10^6 normals against an
 * 80-bit long double reference, max |z − z_exact| / |z| = 3.98·2^-53 (about
 * 2 ulp). Against the all-double libm formula on the same words, max
 * |z − z_libm| = 3.1e-15, almost all of it the libm formula's own rounding
 * of 2π·u (next to the zeros of cos and sin).
 */
#include "ins_rng.h"
#include "ins_trig.h"

#include <math.h>
#include <string.h>

#include <Random123/philox.h>

/*
 * Blocks per batch of ins_rng_gauss_fill: 32 blocks = 128 normals, 1 KiB of
 * Philox words on the stack; long enough for the vector loop to run at full
 * speed (measured: 8 to 64 blocks within 5 % of each other), short enough
 * to stay in L1.
 */
#define INS_RNG_BATCH_BLOCKS 32

/* 2^-53: the spacing of 53-bit uniforms. */
#define INS_RNG_2POW_M53 (1.0 / 9007199254740992.0)

/* 2^-27, 2^52. */
#define INS_RNG_2POW_M27 (1.0 / 134217728.0)
#define INS_RNG_2POW52 4503599627370496.0

/* 2π·2^-53: 2π rounded to double (0x401921FB54442D18), scaled exactly. */
#define INS_RNG_TWO_PI_2POW_M53 (6.28318530717958647692 * INS_RNG_2POW_M53)

/*
 * 1.5·2^52 and its bits: for an integer |W| < 2^51, the bits of 1.5·2^52
 * plus W (two's complement) are the double 1.5·2^52 + W, exactly.
 */
#define INS_RNG_ROUND_MAGIC 6755399441055744.0
#define INS_RNG_ROUND_MAGIC_BITS 0x4338000000000000ULL

/* ln 2 split as in fdlibm e_log.c: ln2_hi has 32 trailing zero bits, so k·ln2_hi is exact. */
#define INS_RNG_LN2_HI 6.93147180369123816490e-01 /* 0x3fe62e42 fee00000 */
#define INS_RNG_LN2_LO 1.90821492927058770002e-10 /* 0x3dea39ef 35793c76 */

/*
 * fdlibm e_log.c: R(z) ~ Lg1·s² + ... + Lg7·s^14, |error| < 2^-58.45 on
 * |s| <= 0.1716 (m in [sqrt(1/2), sqrt(2))).
 */
#define INS_RNG_LG1 6.666666666666735130e-01 /* 3FE55555 55555593 */
#define INS_RNG_LG2 3.999999999940941908e-01 /* 3FD99999 9997FA04 */
#define INS_RNG_LG3 2.857142874366239149e-01 /* 3FD24924 94229359 */
#define INS_RNG_LG4 2.222219843214978396e-01 /* 3FCC71C5 1D8E78AF */
#define INS_RNG_LG5 1.818357216161805012e-01 /* 3FC74664 96CB03DE */
#define INS_RNG_LG6 1.531383769920937332e-01 /* 3FC39A09 D078C69F */
#define INS_RNG_LG7 1.479819860511658591e-01 /* 3FC2F112 DF3E5244 */

/* The sin/cos kernels on [−π/4, π/4]: fdlibm's, shared with the mechanisms (ins_trig.h). */

/*
 * INS_RNG_CLONES - function multi-versioning of the transform (GCC >= 6,
 * clang >= 14): an AVX-512F, an AVX2 and a baseline (SSE2) copy, one picked
 * at load time for the CPU (an ifunc, hence x86-64 Linux only). The copies
 * give bit-identical results (no FMA contraction, see the file header);
 * elsewhere the one baseline copy is built.
 */
#if defined(__x86_64__) && defined(__linux__) &&                                                   \
    ((defined(__clang__) && __clang_major__ >= 14) || (!defined(__clang__) && __GNUC__ >= 6))
#define INS_RNG_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define INS_RNG_CLONES
#endif

/* IEEE 754 binary64 fields. */
#define INS_RNG_MANT_MASK 0x000fffffffffffffULL /* 52 fraction bits */
#define INS_RNG_SIGN_BIT 0x8000000000000000ULL
/* Fraction bits of sqrt(2) rounded to double (0x3ff6a09e667f3bcd). */
#define INS_RNG_SQRT2_MANT 0x6a09e667f3bcdULL
/* Bits of 2^52: or-ing an integer E < 2^52 into them gives the double 2^52 + E. */
#define INS_RNG_2POW52_BITS 0x4330000000000000ULL

/* rng_bits - the binary64 bits of x (memcpy: defined behaviour, and vectorises). */
static inline uint64_t rng_bits(double x)
{
    uint64_t b;
    memcpy(&b, &x, sizeof b);
    return b;
}

/* rng_from_bits - the double whose binary64 bits are b. */
static inline double rng_from_bits(uint64_t b)
{
    double x;
    memcpy(&x, &b, sizeof x);
    return x;
}

/*
 * rng_uniform_radius - the 53-bit uniform u = ((w >> 11) + 1)·2^-53 on
 * (0, 1] of a Philox word, as a double, exactly and without an int-to-double
 * conversion (which SSE2/AVX2 lack for 64-bit integers): the integer
 * K = (w >> 11) + 1 <= 2^53 is split into hi = K >> 26 <= 2^27 and the low
 * 26 bits lo, each becomes a double by the 2^52 trick (the bits of 2^52
 * or-ed with E < 2^52 are the double 2^52 + E), and
 * u = hi·2^-27 + lo·2^-53 (every step exact).
 */
static inline double rng_uniform_radius(uint64_t w)
{
    const uint64_t k = (w >> 11) + 1;
    const double hi = rng_from_bits(INS_RNG_2POW52_BITS | (k >> 26)) - INS_RNG_2POW52;
    const double lo = rng_from_bits(INS_RNG_2POW52_BITS | (k & 0x3ffffffu)) - INS_RNG_2POW52;
    return hi * INS_RNG_2POW_M27 + lo * INS_RNG_2POW_M53;
}

/*
 * rng_ln_unit - ln u for a normal double u in (0, 1] (here a 53-bit uniform),
 * without branches. fdlibm e_log.c scheme (see the file header): u = 2^k·m,
 * m in [sqrt(1/2), sqrt(2)); k and m come from the bits exactly:
 * `half` is 1 when the fraction is >= that of sqrt(2) (the carry of an add,
 * as 64-bit compares are not SSE2), and then m is halved and k raised by one.
 */
static inline double rng_ln_unit(double u)
{
    const uint64_t bits = rng_bits(u);
    const uint64_t mant = bits & INS_RNG_MANT_MASK;
    const uint64_t half = (mant + ((INS_RNG_MANT_MASK + 1) - INS_RNG_SQRT2_MANT)) >> 52;
    const double m = rng_from_bits(mant | ((1023 - half) << 52));
    /* k = biased exponent + half − 1023, converted exactly via 2^52 + E. */
    const double k =
        rng_from_bits(INS_RNG_2POW52_BITS | ((bits >> 52) + half)) - (INS_RNG_2POW52 + 1023.0);

    const double f = m - 1.0; /* exact (Sterbenz) */
    const double s = f / (2.0 + f);
    const double z = s * s;
    const double w = z * z;
    const double t1 = w * (INS_RNG_LG2 + w * (INS_RNG_LG4 + w * INS_RNG_LG6));
    const double t2 = z * (INS_RNG_LG1 + w * (INS_RNG_LG3 + w * (INS_RNG_LG5 + w * INS_RNG_LG7)));
    const double r = t2 + t1;
    const double hfsq = 0.5 * f * f;
    return k * INS_RNG_LN2_HI - ((hfsq - (s * (hfsq + r) + k * INS_RNG_LN2_LO)) - f);
}

/*
 * rng_cos_sin_2pi - cos(2πu) and sin(2πu) of the 53-bit uniform
 * u = K·2^-53, K = (w >> 11) + 1, of a Philox word, without branches (see
 * the file header). The reduction is done on the integer K, exactly:
 * q = round(4u) = (K + 2^50) >> 51 (ties up) in 0..4 and
 * W = K − q·2^51 in [−2^50, 2^50), so that u = q/4 + W·2^-53; W becomes a
 * double by the 1.5·2^52 trick (exact for |W| < 2^51) and
 * θ = 2π·W·2^-53 = 2π·(u − q/4) in [−π/4, π/4). The fdlibm kernels give
 * c = cos θ, s = sin θ; the quadrant q mod 4 rotates:
 *     q = 0: ( c,  s)   1: (−s,  c)   2: (−c, −s)   3: ( s, −c).
 */
static inline void rng_cos_sin_2pi(uint64_t w, double *cos_out, double *sin_out)
{
    const uint64_t k = (w >> 11) + 1;
    const uint64_t q = (k + (UINT64_C(1) << 50)) >> 51;
    const uint64_t w_int = k - (q << 51); /* two's complement of W */
    const double x = (rng_from_bits(INS_RNG_ROUND_MAGIC_BITS + w_int) - INS_RNG_ROUND_MAGIC) *
                     INS_RNG_TWO_PI_2POW_M53;

    const double sn = ins_sin_kernel(x);
    const double cs = ins_cos_kernel(x);

    /* Odd quadrants swap cos and sin; the signs follow the table above. */
    const uint64_t swap = 0u - (q & 1u);
    const uint64_t sn_bits = rng_bits(sn), cs_bits = rng_bits(cs);
    const uint64_t c_bits = (sn_bits & swap) | (cs_bits & ~swap);
    const uint64_t s_bits = (cs_bits & swap) | (sn_bits & ~swap);
    const uint64_t c_sign = ((q + 1u) << 62) & INS_RNG_SIGN_BIT; /* q = 1, 2 */
    const uint64_t s_sign = (q << 62) & INS_RNG_SIGN_BIT;        /* q = 2, 3 */
    *cos_out = rng_from_bits(c_bits ^ c_sign);
    *sin_out = rng_from_bits(s_bits ^ s_sign);
}

/*
 * rng_transform - the Box–Muller transform of Philox words (see
 * ins_rng_box_muller in ins_rng.h): one plain loop, vectorised by the
 * compiler, used for every block drawn. Static, so that the multi-versioned
 * symbol never crosses a translation unit (clang 14 names the dispatcher of
 * an exported target_clones function differently from its callers elsewhere).
 */
INS_RNG_CLONES
static void rng_transform(const uint64_t *restrict w_radius, const uint64_t *restrict w_angle,
                          size_t n_pairs, double *restrict z)
{
    for (size_t j = 0; j < n_pairs; j++) {
        const double r = sqrt(-2.0 * rng_ln_unit(rng_uniform_radius(w_radius[j])));
        double c, s;
        rng_cos_sin_2pi(w_angle[j], &c, &s);
        z[2 * j] = r * c;
        z[2 * j + 1] = r * s;
    }
}

/* ins_rng_box_muller - the transform of every block, exposed (see ins_rng.h). */
void ins_rng_box_muller(const uint64_t *w_radius, const uint64_t *w_angle, size_t n_pairs,
                        double *z)
{
    rng_transform(w_radius, w_angle, n_pairs, z);
}

/*
 * rng_blocks - the normals of blocks block0 .. block0 + n_blocks − 1
 * (n_blocks <= INS_RNG_BATCH_BLOCKS) of the stream of rng into
 * z[0 .. 4·n_blocks). Does not change rng.
 */
static void rng_blocks(const ins_rng *rng, uint64_t block0, size_t n_blocks, double *z)
{
    uint64_t w_radius[2 * INS_RNG_BATCH_BLOCKS];
    uint64_t w_angle[2 * INS_RNG_BATCH_BLOCKS];
    const philox4x64_key_t key = {{rng->key[0], rng->key[1]}};
    for (size_t b = 0; b < n_blocks; b++) {
        philox4x64_ctr_t ctr = {{rng->stream, block0 + b, 0, 0}};
        philox4x64_ctr_t w = philox4x64_R(10, ctr, key);
        /* Pairs (w0, w1) and (w2, w3): normals z0, z1 and z2, z3 of the block. */
        w_radius[2 * b] = w.v[0];
        w_angle[2 * b] = w.v[1];
        w_radius[2 * b + 1] = w.v[2];
        w_angle[2 * b + 1] = w.v[3];
    }
    rng_transform(w_radius, w_angle, 2 * n_blocks, z);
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
 * of the last blocks, then whole blocks straight into out in batches of up
 * to INS_RNG_BATCH_BLOCKS, then one more block whose unused tail is kept as
 * spares.
 */
void ins_rng_gauss_fill(ins_rng *rng, double *out, size_t n)
{
    size_t i = 0;

    /* Spares: the unused tail spare[INS_RNG_SPARE - n_spare ..). */
    while (rng->n_spare > 0 && i < n) {
        out[i++] = rng->spare[INS_RNG_SPARE - rng->n_spare];
        rng->n_spare--;
    }

    /* Whole blocks: the hot loop. */
    uint64_t block = rng->block;
    while (n - i >= 4) {
        size_t n_blocks = (n - i) / 4;
        if (n_blocks > INS_RNG_BATCH_BLOCKS) {
            n_blocks = INS_RNG_BATCH_BLOCKS;
        }
        rng_blocks(rng, block, n_blocks, out + i);
        block += n_blocks;
        i += 4 * n_blocks;
    }

    /* Remainder: one block into the last 4 spares, hand out its head, keep its tail. */
    if (i < n) {
        double *tail = rng->spare + (INS_RNG_SPARE - 4);
        rng_blocks(rng, block++, 1, tail);
        unsigned take = (unsigned)(n - i);
        for (unsigned j = 0; j < take; j++) {
            out[i + j] = tail[j];
        }
        rng->n_spare = 4u - take;
    }
    rng->block = block;
}

/*
 * ins_rng_gauss - one standard normal, the next of the same sequence as
 * _fill. Draws INS_RNG_SPARE / 4 blocks at a time into the spares.
 */
double ins_rng_gauss(ins_rng *rng)
{
    if (rng->n_spare == 0) {
        rng_blocks(rng, rng->block, INS_RNG_SPARE / 4, rng->spare);
        rng->block += INS_RNG_SPARE / 4;
        rng->n_spare = INS_RNG_SPARE;
    }
    double z = rng->spare[INS_RNG_SPARE - rng->n_spare];
    rng->n_spare--;
    return z;
}
