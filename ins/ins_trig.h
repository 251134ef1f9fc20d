/*
 * ins_trig.h - sine and cosine for the mechanisms' hot loops, without a
 * libm call.
 *
 * glibc's sincos costs about 24 ns here (it handles every argument to the
 * last bit and sets errno); a strap-down step needs the sine and cosine of
 * three Euler angles at each of four RK4 stages. ins_sincos evaluates both
 * in a few nanoseconds, branch-free for |x| <= INS_TRIG_FAST_MAX, within
 * 2 ulp of the exact values (tests/test_trig.c measures it against libm), and
 * falls back to libm beyond (and for NaN and infinities).
 *
 * Method (Cody & Waite 1980; the three-part π/2 of fdlibm's __ieee754_rem_pio2):
 *   n = round(x·2/π),  r = ((x − n·P1) − n·P2) − n·P3,   |r| <= π/4 (+ tiny)
 * with P1, P2 the leading 33-bit pieces of π/2 (n·P1, n·P2 are exact for
 * |n| < 2^20, and x − n·P1 is exact by Sterbenz's lemma) and P3 the 53-bit
 * rest (computed from 80 digits of π in exact rational arithmetic); then
 * fdlibm's minimax kernels for sin r and cos r (below) and the quadrant
 * n mod 4. Plain IEEE additions and multiplications only: the result is the
 * same on every machine and under every vectorisation (the project builds
 * with -ffp-contract=off, so no FMA is contracted in).
 */
#ifndef INS_TRIG_H
#define INS_TRIG_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

/* Largest |x| taken by the polynomial path (|n| <= 2^17, far inside 2^20). */
#define INS_TRIG_FAST_MAX 1.0e5

/* 2/π and π/2 = P1 + P2 + P3 (see the file comment). */
#define INS_TRIG_2_OVER_PI 0x1.45f306dc9c883p-1
#define INS_TRIG_PIO2_P1 0x1.921fb54400000p+0
#define INS_TRIG_PIO2_P2 0x1.0b4611a600000p-34
#define INS_TRIG_PIO2_P3 0x1.3198a2e037073p-69
/* 1.5·2^52: adding and subtracting it rounds a double of magnitude < 2^51 to an integer. */
#define INS_TRIG_SHIFTER 0x1.8p52

/*
 * The kernels: fdlibm's k_sin.c and k_cos.c (Sun Microsystems 1993, as kept
 * in FreeBSD's msun), with their minimax coefficients (hex in the comments,
 * checked bit for bit), for |r| <= π/4 and no tail word:
 *   |sin r / r − (1 + S1 r² + ... + S6 r^12)| <= 2^-58,
 *   |cos r − (1 − r²/2 + C1 r^4 + ... + C6 r^14)| <= 2^-58.
 * Shared by the mechanisms (ins_sincos) and the Box–Muller transform
 * (ins_rng.c), which reduces its own argument 2π·u exactly.
 */
#define INS_TRIG_S1 -1.66666666666666324348e-01 /* 0xBFC55555, 0x55555549 */
#define INS_TRIG_S2 8.33333333332248946124e-03  /* 0x3F811111, 0x1110F8A6 */
#define INS_TRIG_S3 -1.98412698298579493134e-04 /* 0xBF2A01A0, 0x19C161D5 */
#define INS_TRIG_S4 2.75573137070700676789e-06  /* 0x3EC71DE3, 0x57B1FE7D */
#define INS_TRIG_S5 -2.50507602534068634195e-08 /* 0xBE5AE5E6, 0x8A2B9CEB */
#define INS_TRIG_S6 1.58969099521155010221e-10  /* 0x3DE5D93A, 0x5ACFD57C */
#define INS_TRIG_C1 4.16666666666666019037e-02  /* 0x3FA55555, 0x5555554C */
#define INS_TRIG_C2 -1.38888888888741095749e-03 /* 0xBF56C16C, 0x16C15177 */
#define INS_TRIG_C3 2.48015872894767294178e-05  /* 0x3EFA01A0, 0x19CB1590 */
#define INS_TRIG_C4 -2.75573143513906633035e-07 /* 0xBE927E4F, 0x809C52AD */
#define INS_TRIG_C5 2.08757232129817482790e-09  /* 0x3E21EE9E, 0xBDB4B1C4 */
#define INS_TRIG_C6 -1.13596475577881948265e-11 /* 0xBDA8FAE9, 0xBE8838D4 */

/* ins_sin_kernel - sin r for |r| <= π/4 (fdlibm __kernel_sin with y = 0). */
static inline double ins_sin_kernel(double r)
{
    const double z = r * r, zz = z * z;
    const double rs = INS_TRIG_S2 + z * (INS_TRIG_S3 + z * INS_TRIG_S4) +
                      z * zz * (INS_TRIG_S5 + z * INS_TRIG_S6);
    return r + z * r * (INS_TRIG_S1 + z * rs);
}

/*
 * ins_cos_kernel - cos r for |r| <= π/4 (fdlibm __kernel_cos with y = 0):
 * 1 − z/2 rounded once, its rounding error added back.
 */
static inline double ins_cos_kernel(double r)
{
    const double z = r * r, zz = z * z;
    const double rc = z * (INS_TRIG_C1 + z * (INS_TRIG_C2 + z * INS_TRIG_C3)) +
                      zz * zz * (INS_TRIG_C4 + z * (INS_TRIG_C5 + z * INS_TRIG_C6));
    const double hz = 0.5 * z, w = 1.0 - hz;
    return w + (((1.0 - w) - hz) + z * rc);
}

/*
 * ins_sincos_poly - the polynomial path of ins_sincos alone: *s = sin x,
 * *c = cos x. Only for |x| <= INS_TRIG_FAST_MAX, which the caller checks
 * (beyond, the values are meaningless). Branch-free, so a loop over an array
 * of arguments vectorises (ins_sincos_array).
 */
static inline void ins_sincos_poly(double x, double *s, double *c)
{
    /* round to nearest by the 1.5·2^52 shifter (|x·2/π| < 2^51; no libm call):
     * t = 1.5·2^52 + n exactly, so the low bits of t's significand, 2^51 + n,
     * give n mod 4 (also for n < 0) */
    const double t = x * INS_TRIG_2_OVER_PI + INS_TRIG_SHIFTER;
    const double n = t - INS_TRIG_SHIFTER;
    const double r = ((x - n * INS_TRIG_PIO2_P1) - n * INS_TRIG_PIO2_P2) - n * INS_TRIG_PIO2_P3;
    const double sr = ins_sin_kernel(r), cr = ins_cos_kernel(r);
    uint64_t t_bits, sr_bits, cr_bits;
    memcpy(&t_bits, &t, sizeof t_bits);
    memcpy(&sr_bits, &sr, sizeof sr_bits);
    memcpy(&cr_bits, &cr, sizeof cr_bits);
    /* quadrant n mod 4: odd swaps sine and cosine; the sign flips (negation,
     * done on the sign bit) of sin for 2, 3 and of cos for 1, 2. Integer
     * masks of the doubles' width, so a loop of this vectorises on SSE2 too. */
    const uint64_t quadrant = t_bits & 3u;
    const uint64_t swap = (uint64_t)0 - (quadrant & 1u);
    const uint64_t s_abs = (cr_bits & swap) | (sr_bits & ~swap);
    const uint64_t c_abs = (sr_bits & swap) | (cr_bits & ~swap);
    const uint64_t s_bits = s_abs ^ ((quadrant & 2u) << 62);
    const uint64_t c_bits = c_abs ^ (((quadrant + 1u) & 2u) << 62);
    memcpy(s, &s_bits, sizeof s_bits);
    memcpy(c, &c_bits, sizeof c_bits);
}

/*
 * ins_sincos - *s = sin x, *c = cos x (see the file comment for method and
 * accuracy). Any x: the polynomial path for |x| <= INS_TRIG_FAST_MAX, libm
 * otherwise (NaN and ±inf give NaN, as libm's).
 */
static inline void ins_sincos(double x, double *s, double *c)
{
    if (!(fabs(x) <= INS_TRIG_FAST_MAX)) {
        *s = sin(x);
        *c = cos(x);
        return;
    }
    ins_sincos_poly(x, s, c);
}

/*
 * ins_sincos_array - s[i], c[i] = ins_sincos(x[i]) for i < count, bit for
 * bit: the polynomial path for every element in one branch-free loop (an
 * out-of-range argument replaced by 0 there), then libm for the elements
 * beyond INS_TRIG_FAST_MAX or non-finite. x must not overlap s or c.
 */
static inline void ins_sincos_array(const double *x, double *s, double *c, size_t count)
{
    for (size_t i = 0; i < count; ++i) {
        /* x[i], or +0 beyond the polynomial path (a mask, not a branch) */
        const uint64_t keep = (uint64_t)0 - (uint64_t)(fabs(x[i]) <= INS_TRIG_FAST_MAX);
        uint64_t x_bits;
        memcpy(&x_bits, &x[i], sizeof x_bits);
        x_bits &= keep;
        double xi;
        memcpy(&xi, &x_bits, sizeof xi);
        ins_sincos_poly(xi, &s[i], &c[i]);
    }
    for (size_t i = 0; i < count; ++i) {
        if (!(fabs(x[i]) <= INS_TRIG_FAST_MAX)) {
            s[i] = sin(x[i]);
            c[i] = cos(x[i]);
        }
    }
}

#endif
