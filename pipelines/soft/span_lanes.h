/* pipelines/soft/span_lanes.h: the 8-lane type the span kernels are written over, in one
 * of its two builds (SB_SPAN_AVX2: span_lanes_avx2.h or span_lanes_scalar.h).
 *
 * vf holds 8 floats, vm 8 lane masks (all ones or all zeros). vset1, vload, vstore,
 * vadd, vsub, vmul, vdiv, vsqrt, vmin, vmax as named; vfma(a, b, c) = a b + c and
 * vfnma(a, b, c) = c - a b (fused on AVX2); vmulr(a, b) = a b rounded, never fused into
 * the addition that follows (the AVX2 build would contract it otherwise); vlt, vand, vor, vsel(m, a, b) = m ? a : b,
 * vbits (the mask's lane bits); viota = (0 .. 7); vtail(n): the lanes < n; vmaskload,
 * vmaskstore: only the masked lanes; vrsqrt: 1/sqrt to float accuracy; vround to the
 * nearest integer; vquadrant: the quadrant rule of vsincos; vtranspose8: r[i][j] <-
 * r[j][i]; vfrexp1(x, &e): the mantissa m in [1, 2) and exponent e of a normal x > 0;
 * vpow2i(n): 2^n for integer-valued n in [-126, 127]; vpowi(x, x0, n): x^n for an integer
 * n >= 1 by binary powering in double (every factor and product a double, the result
 * rounded to float once; lanes with x < x0 give 0, x0 being where x^n rounds to 0 in float,
 * so that no product is a double denormal), the same bits in both builds. SB_KERNELS and
 * SB_KERNEL_NAME name the build's kernel table. */
#ifndef SB_SPAN_AVX2
#error "define SB_SPAN_AVX2 to 0 or 1"
#endif

#if SB_SPAN_AVX2
#include "span_lanes_avx2.h"
#else
#include "span_lanes_scalar.h"
#endif
