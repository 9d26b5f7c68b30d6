/*
 * The AVX2 kernel, compiled with -mavx2 alone (no FMA) and chosen at run
 * time.  Four vectors' components fill one register of doubles.
 *
 * Packed floats go eight vectors at a time, converted on the way in: each
 * vcvtps2pd reads four floats straight from memory, so the six registers
 * of doubles hold the vectors in their stored order, and two groups of
 * four vectors are sorted into x, y and z with one lane swap, two blends
 * and three in-lane shuffles each.  On the way out the same steps run
 * backwards and each vcvtpd2ps result, plus 0.0f, is one 16-byte store.
 * Floats at other strides go four vectors at a time (strided_f32); other
 * layouts reach the packed routines through kernel.c's scratch buffer.
 */
#include <immintrin.h>
#include <string.h>

#include "kernel_impl.h"

struct coef {
	__m256d	m[9];
	__m256d	t[3];
};

static inline void
coef_init(struct coef *c, const struct qr_affine *a)
{
	int i;

	for (i = 0; i < 9; i++)
		c->m[i] = _mm256_set1_pd(a->m[i]);
	for (i = 0; i < 3; i++)
		c->t[i] = _mm256_set1_pd(a->t[i]);
}

/* ((m[0] x + m[1] y) + m[2] z) + t, in that order; see add_t below. */
static inline __m256d
row(const __m256d *m, __m256d t, __m256d x, __m256d y, __m256d z, int add_t)
{
	__m256d s;

	s = _mm256_add_pd(_mm256_mul_pd(m[0], x), _mm256_mul_pd(m[1], y));
	s = _mm256_add_pd(s, _mm256_mul_pd(m[2], z));
	return add_t ? _mm256_add_pd(s, t) : s;
}

/*
 * Applies the map to the vectors held as x, y and z.  add_t zero leaves
 * out the final + t, which only float results with t = 0 may do: their
 * + 0.0f after rounding turns -0 into +0 just as + t would have.
 */
static inline void
apply4(const struct coef *c, __m256d *x, __m256d *y, __m256d *z, int add_t)
{
	__m256d x0 = *x, y0 = *y, z0 = *z;

	*x = row(&c->m[0], c->t[0], x0, y0, z0, add_t);
	*y = row(&c->m[3], c->t[1], x0, y0, z0, add_t);
	*z = row(&c->m[6], c->t[2], x0, y0, z0, add_t);
}

/*
 * Four vectors as stored, in three registers (| separates the 128-bit
 * lanes):  a = x0 y0 | z0 x1,  b = y1 z1 | x2 y2,  c = z2 x3 | y3 z3.
 * Then  u = x0 y0 | x2 y2 (blend a, b),  v = z0 x1 | z2 x3 (a's high
 * lane, c's low lane),  w = y1 z1 | y3 z3 (blend b, c),  and each
 * component is one in-lane shuffle of two of them.
 */
static inline void
split4(__m256d a, __m256d b, __m256d c, __m256d *x, __m256d *y, __m256d *z)
{
	__m256d u = _mm256_blend_pd(a, b, 0xc);
	__m256d v = _mm256_permute2f128_pd(a, c, 0x21);
	__m256d w = _mm256_blend_pd(b, c, 0xc);

	*x = _mm256_shuffle_pd(u, v, 0xa);
	*y = _mm256_shuffle_pd(u, w, 0x5);
	*z = _mm256_shuffle_pd(v, w, 0xa);
}

/* The inverse of split4. */
static inline void
join4(__m256d x, __m256d y, __m256d z, __m256d *a, __m256d *b, __m256d *c)
{
	__m256d u = _mm256_shuffle_pd(x, y, 0x0);
	__m256d v = _mm256_shuffle_pd(z, x, 0xa);
	__m256d w = _mm256_shuffle_pd(y, z, 0xf);

	*a = _mm256_permute2f128_pd(u, v, 0x20);
	*b = _mm256_blend_pd(w, u, 0xc);
	*c = _mm256_permute2f128_pd(v, w, 0x31);
}

/* Loads four floats from anywhere as four doubles; stores them back. */
static inline __m256d
load4f(const unsigned char *p)
{
	__m128 f;

	memcpy(&f, p, sizeof(f));
	return _mm256_cvtps_pd(f);
}

/* The store rounds to float and adds +0.0f, so that -0 becomes +0. */
static inline void
store4f(unsigned char *p, __m256d d)
{
	__m128 f = _mm_add_ps(_mm256_cvtpd_ps(d), _mm_setzero_ps());

	memcpy(p, &f, sizeof(f));
}

static inline __m256d
load4d(const unsigned char *p)
{
	__m256d d;

	memcpy(&d, p, sizeof(d));
	return d;
}

static inline void
store4d(unsigned char *p, __m256d d)
{
	memcpy(p, &d, sizeof(d));
}

static inline size_t
packed_f32_loop(const struct qr_affine *a, unsigned char *p, size_t count,
    int add_t)
{
	struct coef c;
	size_t i, n = count & ~(size_t)7;

	coef_init(&c, a);
	for (i = 0; i < n; i += 8, p += 96) {
		__m256d x0, y0, z0, x1, y1, z1, d0, d1, d2;

		qr_prefetch_ahead(p);
		qr_prefetch_ahead(p + 64);

		split4(load4f(p), load4f(p + 16), load4f(p + 32), &x0, &y0,
		    &z0);
		split4(load4f(p + 48), load4f(p + 64), load4f(p + 80), &x1,
		    &y1, &z1);
		apply4(&c, &x0, &y0, &z0, add_t);
		apply4(&c, &x1, &y1, &z1, add_t);
		join4(x0, y0, z0, &d0, &d1, &d2);
		store4f(p, d0);
		store4f(p + 16, d1);
		store4f(p + 32, d2);
		join4(x1, y1, z1, &d0, &d1, &d2);
		store4f(p + 48, d0);
		store4f(p + 64, d1);
		store4f(p + 80, d2);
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

static size_t
packed_f64(const struct qr_affine *a, void *data, size_t count)
{
	unsigned char *p = data;
	struct coef c;
	size_t i, n = count & ~(size_t)3;

	coef_init(&c, a);
	for (i = 0; i < n; i += 4, p += 96) {
		__m256d x, y, z, d0, d1, d2;

		qr_prefetch_ahead(p);
		qr_prefetch_ahead(p + 64);

		split4(load4d(p), load4d(p + 32), load4d(p + 64), &x, &y, &z);
		apply4(&c, &x, &y, &z, 1);
		join4(x, y, z, &d0, &d1, &d2);
		store4d(p, d0);
		store4d(p + 32, d1);
		store4d(p + 64, d2);
	}
	return n;
}

/*
 * Floats at any stride (13 bytes or more), four vectors at a time: each
 * vector is one 16-byte load, the four bytes after its three carried
 * along, the four transposed into x, y and z, and each stored back as 16
 * bytes with those four as they were.  Stores go in order, so where the
 * four bytes are the next vector's first (strides under 16), its own
 * store comes after and settles them.  The last vector of the run is left
 * to the scalar reference: 16 bytes from it may reach past the run.
 */
static inline size_t
strided_f32_loop(const struct qr_affine *a, unsigned char *p, size_t count,
    size_t stride, int add_t)
{
	struct coef c;
	size_t i, k, n = (count - 1) & ~(size_t)3;

	coef_init(&c, a);
	for (i = 0; i < n; i += 4, p += 4 * stride) {
		__m128 v[4], r[4], x, y, z, w;
		__m256d xd, yd, zd;

		for (k = 0; k < 4; k++)
			memcpy(&v[k], p + k * stride, sizeof(v[k]));
		x = v[0], y = v[1], z = v[2], w = v[3];
		_MM_TRANSPOSE4_PS(x, y, z, w);
		xd = _mm256_cvtps_pd(x);
		yd = _mm256_cvtps_pd(y);
		zd = _mm256_cvtps_pd(z);
		apply4(&c, &xd, &yd, &zd, add_t);
		/* + 0.0f: -0 becomes +0, as store4f() makes it. */
		x = _mm_add_ps(_mm256_cvtpd_ps(xd), _mm_setzero_ps());
		y = _mm_add_ps(_mm256_cvtpd_ps(yd), _mm_setzero_ps());
		z = _mm_add_ps(_mm256_cvtpd_ps(zd), _mm_setzero_ps());
		/* w, untouched, puts each fourth float back. */
		_MM_TRANSPOSE4_PS(x, y, z, w);
		r[0] = x, r[1] = y, r[2] = z, r[3] = w;
		for (k = 0; k < 4; k++)
			memcpy(p + k * stride, &r[k], sizeof(r[k]));
	}
	return n;
}

static size_t
strided_f32(const struct qr_affine *a, void *data, size_t count,
    size_t stride)
{
	if (count == 0)
		return 0;
	if (a->t[0] == 0 && a->t[1] == 0 && a->t[2] == 0)
		return strided_f32_loop(a, data, count, stride, 0);
	return strided_f32_loop(a, data, count, stride, 1);
}

const struct qr_kernel_ops qr_kernel_avx2 = {
	packed_f32,
	packed_f64,
	strided_f32
};
