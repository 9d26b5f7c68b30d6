/*
 * The AVX-512 kernel (F, VL and DQ), compiled with those flags alone and
 * chosen at run time.  Eight vectors' components fill one register of
 * doubles, so every step of the map is one instruction per component.
 *
 * Packed floats go sixteen vectors at a time: three loads hold 48 floats,
 * six two-source permutes (vpermt2ps) pull out x, y and z of vectors 0-7
 * and 8-15, each into the low half of a register that one vcvtps2pd
 * widens; the way back is vcvtpd2ps, one insert per pair of halves, the
 * + 0.0f, and four permutes that put the components in their places.
 * That is 13 shuffles, 12 conversions of two micro-ops each and 30 (36
 * with a translation) multiplies and adds per sixteen vectors, all on the
 * two 512-bit ports.  On the Xeon this was tuned on it runs at about 2.4
 * cycles a vector in cache, some 15% slower than the same conversions
 * and arithmetic on data that needs no shuffle at all; the arithmetic
 * alone already takes more than 1.7 cycles a vector.
 *
 * Floats at other strides are loaded and stored one vector at a time
 * with masked moves and otherwise treated like packed ones.
 */
/*
 * GCC 12's AVX-512 intrinsics pass a deliberately uninitialized "don't
 * care" operand that -Wmaybe-uninitialized then reports wherever they are
 * inlined (GCC bug 105593); the warning is silenced for the header alone.
 */
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <immintrin.h>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#include <stdint.h>

#include "kernel_impl.h"

/* The map's coefficients, each broadcast to all eight lanes. */
struct coef {
	__m512d	m[9];
	__m512d	t[3];
};

static inline void
coef_init(struct coef *c, const struct qr_affine *a)
{
	int i;

	for (i = 0; i < 9; i++)
		c->m[i] = _mm512_set1_pd(a->m[i]);
	for (i = 0; i < 3; i++)
		c->t[i] = _mm512_set1_pd(a->t[i]);
}

/*
 * ((m[0] x + m[1] y) + m[2] z) + t, in that order.  With add_t zero (a
 * constant wherever this is inlined) the last step is left out; callers
 * do that only for float results, whose +0.0f after rounding does its
 * one job of turning -0 into +0.
 */
static inline __m512d
row(const __m512d *m, __m512d t, __m512d x, __m512d y, __m512d z, int add_t)
{
	__m512d s;

	s = _mm512_add_pd(_mm512_mul_pd(m[0], x), _mm512_mul_pd(m[1], y));
	s = _mm512_add_pd(s, _mm512_mul_pd(m[2], z));
	return add_t ? _mm512_add_pd(s, t) : s;
}

/* Applies the map to eight vectors held as x, y and z. */
static inline void
apply8(const struct coef *c, __m512d *x, __m512d *y, __m512d *z, int add_t)
{
	__m512d x0 = *x, y0 = *y, z0 = *z;

	*x = row(&c->m[0], c->t[0], x0, y0, z0, add_t);
	*y = row(&c->m[3], c->t[1], x0, y0, z0, add_t);
	*z = row(&c->m[6], c->t[2], x0, y0, z0, add_t);
}

/* Two results of eight as sixteen floats, each + 0.0f (-0 becomes +0). */
static inline __m512
narrow16(__m512d lo, __m512d hi)
{
	__m512 f = _mm512_insertf32x8(_mm512_castps256_ps512(
	    _mm512_cvtpd_ps(lo)), _mm512_cvtpd_ps(hi), 1);

	return _mm512_add_ps(f, _mm512_setzero_ps());
}

/*
 * Sixteen packed float vectors are floats f[0..47] in registers a (0-15),
 * b (16-31) and c (32-47); component k of vector v is f[3 v + k].  For
 * vectors 0-7 every component lies in a and b, for vectors 8-15 in b and
 * c, so one vpermt2ps (indices 0-15 pick from the first register, 16-31
 * from the second) gathers each half.  Only the low eight lanes matter.
 */
#define IDX_LO(k)	_mm512_setr_epi32(k, k + 3, k + 6, k + 9, k + 12, \
			    k + 15, k + 18, k + 21, 0, 0, 0, 0, 0, 0, 0, 0)
#define IDX_HI(k)	IDX_LO(k + 8)

/*
 * The way back.  With lo = [x'0-7 | y'0-7] and hi = [x'8-15 | y'8-15]
 * (indices 0-7 x, 8-15 y; 16-31 in the second register) and
 * z = [z'0-7 | z'8-15] (16 + vector), a is f[0..15] from lo and z, c is
 * f[32..47] from hi and z, and b takes its x and y from lo and hi and its
 * z lanes (1, 4, 7, 10, 13) from z in a second, masked permute.
 */
#define OUT_A	_mm512_setr_epi32(0, 8, 16, 1, 9, 17, 2, 10, 18, 3, 11, 19, \
		    4, 12, 20, 5)
#define OUT_B_XY _mm512_setr_epi32(13, 0, 6, 14, 0, 7, 15, 0, 16, 24, 0, \
		    17, 25, 0, 18, 26)
#define OUT_B_Z	_mm512_setr_epi32(0, 5, 0, 0, 6, 0, 0, 7, 0, 0, 8, 0, 0, 9, \
		    0, 0)
#define OUT_B_ZMASK	0x2492
#define OUT_C	_mm512_setr_epi32(26, 3, 11, 27, 4, 12, 28, 5, 13, 29, 6, \
		    14, 30, 7, 15, 31)

static inline size_t
packed_f32_loop(const struct qr_affine *a, unsigned char *p, size_t count,
    int add_t)
{
	struct coef c;
	size_t i, n = count & ~(size_t)15;
	const __m512i xl = IDX_LO(0), yl = IDX_LO(1), zl = IDX_LO(2);
	const __m512i xh = IDX_HI(0), yh = IDX_HI(1), zh = IDX_HI(2);
	const __m512i oa = OUT_A, obxy = OUT_B_XY, obz = OUT_B_Z, oc = OUT_C;

	coef_init(&c, a);
	for (i = 0; i < n; i += 16, p += 192) {
		__m512 fa, fb, fc, lo, hi, zz, ob;
		__m512d x0, y0, z0, x1, y1, z1;

		qr_prefetch_ahead(p);
		qr_prefetch_ahead(p + 64);
		qr_prefetch_ahead(p + 128);
		fa = _mm512_loadu_ps(p);
		fb = _mm512_loadu_ps(p + 64);
		fc = _mm512_loadu_ps(p + 128);
		x0 = _mm512_cvtps_pd(_mm512_castps512_ps256(
		    _mm512_permutex2var_ps(fa, xl, fb)));
		y0 = _mm512_cvtps_pd(_mm512_castps512_ps256(
		    _mm512_permutex2var_ps(fa, yl, fb)));
		z0 = _mm512_cvtps_pd(_mm512_castps512_ps256(
		    _mm512_permutex2var_ps(fa, zl, fb)));
		x1 = _mm512_cvtps_pd(_mm512_castps512_ps256(
		    _mm512_permutex2var_ps(fb, xh, fc)));
		y1 = _mm512_cvtps_pd(_mm512_castps512_ps256(
		    _mm512_permutex2var_ps(fb, yh, fc)));
		z1 = _mm512_cvtps_pd(_mm512_castps512_ps256(
		    _mm512_permutex2var_ps(fb, zh, fc)));

		apply8(&c, &x0, &y0, &z0, add_t);
		apply8(&c, &x1, &y1, &z1, add_t);

		lo = narrow16(x0, y0);
		hi = narrow16(x1, y1);
		zz = narrow16(z0, z1);
		ob = _mm512_permutex2var_ps(lo, obxy, hi);
		ob = _mm512_mask_permutexvar_ps(ob, OUT_B_ZMASK, obz, zz);
		_mm512_storeu_ps(p, _mm512_permutex2var_ps(lo, oa, zz));
		_mm512_storeu_ps(p + 64, ob);
		_mm512_storeu_ps(p + 128, _mm512_permutex2var_ps(hi, oc, zz));
	}
	return n;
}

static size_t
packed_f32(const struct qr_affine *a, void *data, size_t count)
{
	if (a->t[0] == 0 && a->t[1] == 0 && a->t[2] == 0)
		return packed_f32_loop(a, data, count, 0);
	return packed_f32_loop(a, data, count, 1);
}

/*
 * Eight packed double vectors are d[0..23] in registers a, b and c.  x of
 * vectors 0-5 (d[0], d[3], ..., d[15]) lies in a and b and one vpermt2pd
 * fetches it; a masked vpermpd then brings x of vectors 6 and 7 from c
 * (lanes 2 and 5).  y and z go the same way, and the way back mirrors it.
 */
static size_t
packed_f64(const struct qr_affine *a, void *data, size_t count)
{
	unsigned char *p = data;
	struct coef c;
	size_t i, n = count & ~(size_t)7;
	/* x: 6 from a and b, 2 from c; y: 5 + 3; z: 5 + 3. */
	const __m512i ix = _mm512_setr_epi64(0, 3, 6, 9, 12, 15, 0, 0);
	const __m512i ixc = _mm512_setr_epi64(0, 0, 0, 0, 0, 0, 2, 5);
	const __m512i iy = _mm512_setr_epi64(1, 4, 7, 10, 13, 0, 0, 0);
	const __m512i iyc = _mm512_setr_epi64(0, 0, 0, 0, 0, 0, 3, 6);
	const __m512i iz = _mm512_setr_epi64(2, 5, 8, 11, 14, 0, 0, 0);
	const __m512i izc = _mm512_setr_epi64(0, 0, 0, 0, 0, 1, 4, 7);
	/*
	 * Back: a = x0 y0 z0 x1 y1 z1 x2 y2 from x and y (0-7 x, 8-15 y)
	 * with z lanes 2 and 5 from z; b = z2 x3 y3 z3 x4 y4 z4 x5 from x
	 * and z (8-15 z) with y lanes 2 and 5 from y; c = y5 z5 x6 y6 z6
	 * x7 y7 z7 from y and z (0-7 y, 8-15 z) with x lanes 2 and 5.
	 */
	const __m512i oa = _mm512_setr_epi64(0, 8, 0, 1, 9, 0, 2, 10);
	const __m512i oaz = _mm512_setr_epi64(0, 0, 0, 0, 0, 1, 0, 0);
	const __m512i ob = _mm512_setr_epi64(10, 3, 0, 11, 4, 0, 12, 5);
	const __m512i oby = _mm512_setr_epi64(0, 0, 3, 0, 0, 4, 0, 0);
	const __m512i oc = _mm512_setr_epi64(5, 13, 0, 6, 14, 0, 7, 15);
	const __m512i ocx = _mm512_setr_epi64(0, 0, 6, 0, 0, 7, 0, 0);

	coef_init(&c, a);
	for (i = 0; i < n; i += 8, p += 192) {
		__m512d da, db, dc, x, y, z, oz;

		qr_prefetch_ahead(p);
		qr_prefetch_ahead(p + 64);
		qr_prefetch_ahead(p + 128);
		da = _mm512_loadu_pd(p);
		db = _mm512_loadu_pd(p + 64);
		dc = _mm512_loadu_pd(p + 128);

		x = _mm512_permutex2var_pd(da, ix, db);
		x = _mm512_mask_permutexvar_pd(x, 0xc0, ixc, dc);
		y = _mm512_permutex2var_pd(da, iy, db);
		y = _mm512_mask_permutexvar_pd(y, 0xe0, iyc, dc);
		z = _mm512_permutex2var_pd(da, iz, db);
		z = _mm512_mask_permutexvar_pd(z, 0xe0, izc, dc);

		apply8(&c, &x, &y, &z, 1);

		oz = _mm512_permutex2var_pd(x, oa, y);
		_mm512_storeu_pd(p, _mm512_mask_permutexvar_pd(oz, 0x24, oaz,
		    z));
		oz = _mm512_permutex2var_pd(x, ob, z);
		_mm512_storeu_pd(p + 64, _mm512_mask_permutexvar_pd(oz, 0x24,
		    oby, y));
		oz = _mm512_permutex2var_pd(y, oc, z);
		_mm512_storeu_pd(p + 128, _mm512_mask_permutexvar_pd(oz, 0x24,
		    ocx, x));
	}
	return n;
}

/*
 * Floats at any other stride, sixteen vectors at a time with masked loads
 * and stores, so that nothing but the twelve bytes of each vector is read
 * or written.  Each vector is loaded into its own 128-bit lane (x y z 0),
 * four to a register, and the lanes are sorted like the packed ones: x of
 * vectors 0-7 is lanes 0, 4, ..., 28 of the first two registers.  On the
 * way back vector v's lane is stored by a masked 512-bit store aimed
 * 16 (v mod 4) bytes below it, so that the lane lands on the vector.
 */
#define S_IN(k)		_mm512_setr_epi32(k, k + 4, k + 8, k + 12, k + 16, \
			    k + 20, k + 24, k + 28, 0, 0, 0, 0, 0, 0, 0, 0)
#define S_OUT(kx, kz)	_mm512_setr_epi32(kx, kx + 8, kz, 0, kx + 1, \
			    kx + 9, kz + 1, 0, kx + 2, kx + 10, kz + 2, 0, \
			    kx + 3, kx + 11, kz + 3, 0)

/* Four vectors at q, q + stride, ... as the four lanes of a register. */
static inline __m512
load_lanes(const unsigned char *q, size_t stride)
{
	__m512 r;

	r = _mm512_castps128_ps512(_mm_maskz_loadu_ps(7, q));
	r = _mm512_insertf32x4(r, _mm_maskz_loadu_ps(7, q + stride), 1);
	r = _mm512_insertf32x4(r, _mm_maskz_loadu_ps(7, q + 2 * stride), 2);
	return _mm512_insertf32x4(r, _mm_maskz_loadu_ps(7, q + 3 * stride),
	    3);
}

/*
 * The inverse: lane j's x y z to q + j * stride.  The store address of
 * lane j is computed as an integer, since it may lie below the data.
 */
static inline void
store_lanes(unsigned char *q, size_t stride, __m512 r)
{
	uintptr_t u = (uintptr_t)q;

	_mm512_mask_storeu_ps((void *)u, 0x7, r);
	_mm512_mask_storeu_ps((void *)(u + stride - 16), 0x70, r);
	_mm512_mask_storeu_ps((void *)(u + 2 * stride - 32), 0x700, r);
	_mm512_mask_storeu_ps((void *)(u + 3 * stride - 48), 0x7000, r);
}

static inline size_t
strided_f32_loop(const struct qr_affine *a, unsigned char *p, size_t count,
    size_t stride, int add_t)
{
	struct coef c;
	size_t i, o, n = count & ~(size_t)15;
	const __m512i xi = S_IN(0), yi = S_IN(1), zi = S_IN(2);
	const __m512i o0 = S_OUT(0, 16), o1 = S_OUT(4, 20);
	const __m512i o2 = S_OUT(0, 24), o3 = S_OUT(4, 28);

	coef_init(&c, a);
	for (i = 0; i < n; i += 16) {
		unsigned char *q = p + i * stride;
		__m512 r0, r1, r2, r3, lo, hi, zz;
		__m512d x0, y0, z0, x1, y1, z1;

		for (o = 0; o < 16 * stride; o += 64)
			qr_prefetch_ahead((const void *)((uintptr_t)q + o));
		r0 = load_lanes(q, stride);
		r1 = load_lanes(q + 4 * stride, stride);
		r2 = load_lanes(q + 8 * stride, stride);
		r3 = load_lanes(q + 12 * stride, stride);
		x0 = _mm512_cvtps_pd(_mm512_castps512_ps256(
		    _mm512_permutex2var_ps(r0, xi, r1)));
		y0 = _mm512_cvtps_pd(_mm512_castps512_ps256(
		    _mm512_permutex2var_ps(r0, yi, r1)));
		z0 = _mm512_cvtps_pd(_mm512_castps512_ps256(
		    _mm512_permutex2var_ps(r0, zi, r1)));
		x1 = _mm512_cvtps_pd(_mm512_castps512_ps256(
		    _mm512_permutex2var_ps(r2, xi, r3)));
		y1 = _mm512_cvtps_pd(_mm512_castps512_ps256(
		    _mm512_permutex2var_ps(r2, yi, r3)));
		z1 = _mm512_cvtps_pd(_mm512_castps512_ps256(
		    _mm512_permutex2var_ps(r2, zi, r3)));

		apply8(&c, &x0, &y0, &z0, add_t);
		apply8(&c, &x1, &y1, &z1, add_t);

		lo = narrow16(x0, y0);
		hi = narrow16(x1, y1);
		zz = narrow16(z0, z1);
		store_lanes(q, stride, _mm512_permutex2var_ps(lo, o0, zz));
		store_lanes(q + 4 * stride, stride,
		    _mm512_permutex2var_ps(lo, o1, zz));
		store_lanes(q + 8 * stride, stride,
		    _mm512_permutex2var_ps(hi, o2, zz));
		store_lanes(q + 12 * stride, stride,
		    _mm512_permutex2var_ps(hi, o3, zz));
	}
	return n;
}

static size_t
strided_f32(const struct qr_affine *a, void *data, size_t count,
    size_t stride)
{
	if (a->t[0] == 0 && a->t[1] == 0 && a->t[2] == 0)
		return strided_f32_loop(a, data, count, stride, 0);
	return strided_f32_loop(a, data, count, stride, 1);
}

const struct qr_kernel_ops qr_kernel_avx512 = {
	packed_f32,
	packed_f64,
	strided_f32
};
