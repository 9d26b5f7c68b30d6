/*
 * The SSE2 kernel, the x86-64 baseline.  Two vectors' components fill one
 * register of doubles.  Packed floats go four vectors (three loads) at a
 * time: each register's halves are widened to double and shufpd pairs
 * them into x, y and z; packed doubles go two vectors at a time with the
 * same shuffles.
 */
#include <emmintrin.h>
#include <string.h>

#include "kernel_impl.h"

struct coef {
	__m128d	m[9];
	__m128d	t[3];
};

static inline void
coef_init(struct coef *c, const struct qr_affine *a)
{
	int i;

	for (i = 0; i < 9; i++)
		c->m[i] = _mm_set1_pd(a->m[i]);
	for (i = 0; i < 3; i++)
		c->t[i] = _mm_set1_pd(a->t[i]);
}

/* ((m[0] x + m[1] y) + m[2] z) + t, in that order; see add_t below. */
static inline __m128d
row(const __m128d *m, __m128d t, __m128d x, __m128d y, __m128d z, int add_t)
{
	__m128d s;

	s = _mm_add_pd(_mm_mul_pd(m[0], x), _mm_mul_pd(m[1], y));
	s = _mm_add_pd(s, _mm_mul_pd(m[2], z));
	return add_t ? _mm_add_pd(s, t) : s;
}

/*
 * Applies the map to the vectors held as x, y and z.  add_t zero leaves
 * out the final + t, which only float results with t = 0 may do: their
 * + 0.0f after rounding turns -0 into +0 just as + t would have.
 */
static inline void
apply2(const struct coef *c, __m128d *x, __m128d *y, __m128d *z, int add_t)
{
	__m128d x0 = *x, y0 = *y, z0 = *z;

	*x = row(&c->m[0], c->t[0], x0, y0, z0, add_t);
	*y = row(&c->m[3], c->t[1], x0, y0, z0, add_t);
	*z = row(&c->m[6], c->t[2], x0, y0, z0, add_t);
}

/*
 * Two vectors as stored: a = x0 y0, b = z0 x1, c = y1 z1.  Then
 * x = (a0, b1), y = (a1, c0), z = (b0, c1), and back again.
 */
static inline void
split2(__m128d a, __m128d b, __m128d c, __m128d *x, __m128d *y, __m128d *z)
{
	*x = _mm_shuffle_pd(a, b, 0x2);
	*y = _mm_shuffle_pd(a, c, 0x1);
	*z = _mm_shuffle_pd(b, c, 0x2);
}

static inline void
join2(__m128d x, __m128d y, __m128d z, __m128d *a, __m128d *b, __m128d *c)
{
	*a = _mm_shuffle_pd(x, y, 0x0);
	*b = _mm_shuffle_pd(z, x, 0x2);
	*c = _mm_shuffle_pd(y, z, 0x3);
}

static inline __m128
load4f(const unsigned char *p)
{
	__m128 f;

	memcpy(&f, p, sizeof(f));
	return f;
}

static inline void
store4f(unsigned char *p, __m128 f)
{
	memcpy(p, &f, sizeof(f));
}

static inline __m128d
load2d(const unsigned char *p)
{
	__m128d d;

	memcpy(&d, p, sizeof(d));
	return d;
}

static inline void
store2d(unsigned char *p, __m128d d)
{
	memcpy(p, &d, sizeof(d));
}

/* Both halves of four floats as doubles, and four floats from two pairs. */
static inline void
widen(__m128 f, __m128d *lo, __m128d *hi)
{
	*lo = _mm_cvtps_pd(f);
	*hi = _mm_cvtps_pd(_mm_movehl_ps(f, f));
}

/* Rounding to float adds +0.0f, so that -0 becomes +0. */
static inline __m128
narrow(__m128d lo, __m128d hi)
{
	return _mm_add_ps(_mm_movelh_ps(_mm_cvtpd_ps(lo), _mm_cvtpd_ps(hi)),
	    _mm_setzero_ps());
}

static inline size_t
packed_f32_loop(const struct qr_affine *a, unsigned char *p, size_t count,
    int add_t)
{
	struct coef c;
	size_t i, n = count & ~(size_t)3;

	coef_init(&c, a);
	for (i = 0; i < n; i += 4, p += 48) {
		__m128d d[6], x0, y0, z0, x1, y1, z1;

		qr_prefetch_ahead(p);

		widen(load4f(p), &d[0], &d[1]);
		widen(load4f(p + 16), &d[2], &d[3]);
		widen(load4f(p + 32), &d[4], &d[5]);
		split2(d[0], d[1], d[2], &x0, &y0, &z0);
		split2(d[3], d[4], d[5], &x1, &y1, &z1);
		apply2(&c, &x0, &y0, &z0, add_t);
		apply2(&c, &x1, &y1, &z1, add_t);
		join2(x0, y0, z0, &d[0], &d[1], &d[2]);
		join2(x1, y1, z1, &d[3], &d[4], &d[5]);
		store4f(p, narrow(d[0], d[1]));
		store4f(p + 16, narrow(d[2], d[3]));
		store4f(p + 32, narrow(d[4], d[5]));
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
	size_t i, n = count & ~(size_t)1;

	coef_init(&c, a);
	for (i = 0; i < n; i += 2, p += 48) {
		__m128d x, y, z, d0, d1, d2;

		qr_prefetch_ahead(p);

		split2(load2d(p), load2d(p + 16), load2d(p + 32), &x, &y, &z);
		apply2(&c, &x, &y, &z, 1);
		join2(x, y, z, &d0, &d1, &d2);
		store2d(p, d0);
		store2d(p + 16, d1);
		store2d(p + 32, d2);
	}
	return n;
}

const struct qr_kernel_ops qr_kernel_sse2 = {
	packed_f32,
	packed_f64,
	NULL
};
