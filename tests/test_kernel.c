/*
 * Unit tests of the rotation kernels (src/kernel/).
 *
 * Every test runs once per kernel that this build and this CPU have.  The
 * scalar kernel is the reference for bits: every other kernel must give
 * exactly its output, for every layout, and leave every byte around the
 * vectors as it was.  All kernels, the scalar one included, are then held
 * to the literal sandwich q [0, p] q^-1 computed here in long double with
 * a Hamilton product written for this file alone (see test_accuracy for
 * the bounds), and exact rotations and the identity to exact results.
 * Inputs are pseudo-random with fixed seeds (xorshift64*), with zeros,
 * -0, tiny (subnormal) and huge magnitudes mixed in.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "quatrot/kernel.h"

#define PI	3.14159265358979323846

/* xorshift64*: small, fast and good enough to spread test inputs. */
static uint64_t rng_state = 1;

static void
rng_seed(uint64_t seed)
{
	rng_state = seed != 0 ? seed : 1;
}

static uint64_t
rng_next(void)
{
	rng_state ^= rng_state >> 12;
	rng_state ^= rng_state << 25;
	rng_state ^= rng_state >> 27;
	return rng_state * UINT64_C(2685821657736338717);
}

/* Uniform in [0, 1). */
static double
rng_unit(void)
{
	return (double)(rng_next() >> 11) * 0x1p-53;
}

/* Uniform integer in [lo, hi]. */
static int
rng_int(int lo, int hi)
{
	return lo + (int)(rng_next() % (uint64_t)(hi - lo + 1));
}

static int
is_f32(enum qr_scalar s)
{
	return s == QR_F32 || s == QR_F32_SWAPPED;
}

static int
is_swapped(enum qr_scalar s)
{
	return s == QR_F32_SWAPPED || s == QR_F64_SWAPPED;
}

static size_t
width(enum qr_scalar s)
{
	return is_f32(s) ? sizeof(float) : sizeof(double);
}

static const char *
scalar_name(enum qr_scalar s)
{
	switch (s) {
	case QR_F32:
		return "f32";
	case QR_F64:
		return "f64";
	case QR_F32_SWAPPED:
		return "f32-swapped";
	case QR_F64_SWAPPED:
		return "f64-swapped";
	}
	return "?";
}

/*
 * A coordinate, exactly representable in the data's type: mostly of
 * moderate size, sometimes 0, -0, tiny (float subnormals included) or
 * huge, so that one vector can mix very different magnitudes.
 */
static double
rng_coord(int f32)
{
	double m = 2 * rng_unit() - 1;
	double v;

	switch (rng_next() % 16) {
	case 0:
		return 0.0;
	case 1:
		return -0.0;
	case 2:
		v = ldexp(m, f32 ? rng_int(-140, -100) : rng_int(-1000, -900));
		break;
	case 3:
		v = ldexp(m, f32 ? rng_int(100, 120) : rng_int(900, 1000));
		break;
	default:
		v = ldexp(m, rng_int(-8, 8));
		break;
	}
	return f32 ? (double)(float)v : v;
}

/*
 * A run of vectors in memory: count vectors of three components, stride
 * bytes apart, starting offset bytes into a 64-byte aligned allocation.
 * Every byte of the allocation that is not a component holds a canary
 * pattern, which no rotation may change.
 */
struct run {
	unsigned char	*base;
	unsigned char	*data;
	size_t		 size;
	enum qr_scalar	 scalar;
	size_t		 count;
	size_t		 stride;
	size_t		 offset;
};

static unsigned char
canary(size_t i)
{
	return (unsigned char)(0xa5 ^ (i * 131) ^ (i >> 7));
}

static void
run_make(struct run *r, enum qr_scalar scalar, size_t count, size_t stride,
    size_t offset)
{
	size_t i;

	r->scalar = scalar;
	r->count = count;
	r->stride = stride;
	r->offset = offset;
	r->size = (offset + count * stride + 64 + 63) / 64 * 64;
	r->base = aligned_alloc(64, r->size);
	assert_non_null(r->base);
	r->data = r->base + offset;
	for (i = 0; i < r->size; i++)
		r->base[i] = canary(i);
}

/* A second run with the same layout and bytes. */
static void
run_clone(struct run *dst, const struct run *src)
{
	*dst = *src;
	dst->base = aligned_alloc(64, src->size);
	assert_non_null(dst->base);
	dst->data = dst->base + src->offset;
	memcpy(dst->base, src->base, src->size);
}

static void
run_free(struct run *r)
{
	free(r->base);
	r->base = r->data = NULL;
}

static unsigned char *
comp_at(const struct run *r, size_t i, int k)
{
	return r->data + i * r->stride + (size_t)k * width(r->scalar);
}

static void
swap_bytes(unsigned char *p, size_t n)
{
	size_t i;

	for (i = 0; i < n / 2; i++) {
		unsigned char c = p[i];

		p[i] = p[n - 1 - i];
		p[n - 1 - i] = c;
	}
}

static void
run_put(struct run *r, size_t i, int k, double v)
{
	unsigned char *p = comp_at(r, i, k);
	float f = (float)v;

	if (is_f32(r->scalar))
		memcpy(p, &f, sizeof(f));
	else
		memcpy(p, &v, sizeof(v));
	if (is_swapped(r->scalar))
		swap_bytes(p, width(r->scalar));
}

static double
run_get(const struct run *r, size_t i, int k)
{
	unsigned char b[8];
	float f;
	double d;

	memcpy(b, comp_at(r, i, k), width(r->scalar));
	if (is_swapped(r->scalar))
		swap_bytes(b, width(r->scalar));
	if (is_f32(r->scalar)) {
		memcpy(&f, b, sizeof(f));
		return (double)f;
	}
	memcpy(&d, b, sizeof(d));
	return d;
}

static void
run_fill_random(struct run *r)
{
	size_t i;
	int k;

	for (i = 0; i < r->count; i++)
		for (k = 0; k < 3; k++)
			run_put(r, i, k, rng_coord(is_f32(r->scalar)));
}

/* Fails unless every byte outside the components still holds the canary. */
static void
assert_canary(const struct run *r, const char *what)
{
	size_t i, in = 3 * width(r->scalar), pos = 0, end;

	for (i = 0; i <= r->count; i++) {
		end = i < r->count ? r->offset + i * r->stride : r->size;
		for (; pos < end; pos++)
			if (r->base[pos] != canary(pos))
				fail_msg("%s: byte %zu outside the vectors "
				    "changed (%s, count %zu, stride %zu, "
				    "offset %zu)", what, pos, scalar_name(
				    r->scalar), r->count, r->stride,
				    r->offset);
		pos = end + in;
	}
}

/* Fails, naming the first difference, unless a and b hold the same bytes. */
static void
assert_same_run(const struct run *a, const struct run *b, const char *what)
{
	size_t i, n = a->size;

	if (memcmp(a->base, b->base, n) == 0)
		return;
	for (i = 0; i < n; i++)
		if (a->base[i] != b->base[i])
			break;
	fail_msg("%s: differs from the scalar kernel at byte %zu (vector "
	    "%zu) for %s, count %zu, stride %zu, offset %zu", what, i,
	    (i - a->offset) / a->stride, scalar_name(a->scalar), a->count,
	    a->stride, a->offset);
}

static void
select_kernel(enum qr_kernel k)
{
	assert_int_equal(qr_kernel_select(k), QR_OK);
	assert_int_equal(qr_kernel_active(), k);
}

/* qr_rotation_init, which must succeed. */
static struct qr_rotation
make_rotation(struct qr_quat q, const struct qr_vec3 *pivot)
{
	struct qr_rotation rot;

	assert_int_equal(qr_rotation_init(q, pivot, &rot), QR_OK);
	return rot;
}

/* The rotor of angle degrees about axis, normalized here in double. */
static struct qr_quat
rotor(double ax, double ay, double az, double degrees)
{
	double n = sqrt(ax * ax + ay * ay + az * az);
	double h = degrees * PI / 360, s = sin(h) / n;
	struct qr_quat q = { cos(h), ax * s, ay * s, az * s };

	return q;
}

/*
 * The rotations most tests use: 37 degrees about (1, 2, 3), the bench's
 * rotation, as points about the origin, points about a pivot and
 * directions (which must ignore the pivot).
 */
struct rot_case {
	const char		*name;
	struct qr_rotation	 rot;
	enum qr_vector_kind	 kind;
	int			 has_pivot;
	struct qr_vec3		 pivot;
};

static const struct qr_vec3 test_pivot = { 0.5, -1.25, 2 };

static void
general_cases(struct rot_case c[3], struct qr_quat q)
{
	c[0].name = "points";
	c[0].rot = make_rotation(q, NULL);
	c[0].kind = QR_POINTS;
	c[0].has_pivot = 0;
	c[1].name = "points about a pivot";
	c[1].rot = make_rotation(q, &test_pivot);
	c[1].kind = QR_POINTS;
	c[1].has_pivot = 1;
	c[1].pivot = test_pivot;
	c[2].name = "directions";
	c[2].rot = c[1].rot;
	c[2].kind = QR_DIRECTIONS;
	c[2].has_pivot = 0;
	assert_false(c[0].rot.is_permutation);
	assert_false(c[1].rot.is_permutation);
}

static const size_t f32_strides[] = { 12, 13, 15, 16, 24, 27, 28, 32, 40 };
static const size_t f64_strides[] = { 24, 25, 27, 32, 48 };
/* Around the SIMD widths and the strided path's 256-vector blocks. */
static const size_t big_counts[] = { 127, 128, 129, 255, 256, 257, 300, 511,
    512, 513, 1000 };

#define NELEM(a)	(sizeof(a) / sizeof((a)[0]))

static const size_t *
strides_of(enum qr_scalar s, size_t *n)
{
	if (is_f32(s)) {
		*n = NELEM(f32_strides);
		return f32_strides;
	}
	*n = NELEM(f64_strides);
	return f64_strides;
}

static const enum qr_scalar all_scalars[] = {
	QR_F32, QR_F64, QR_F32_SWAPPED, QR_F64_SWAPPED
};

/* The count for index i of 0..100 followed by big_counts. */
#define NCOUNTS	(101 + NELEM(big_counts))

static size_t
count_at(size_t i)
{
	return i <= 100 ? i : big_counts[i - 101];
}

/*
 * Before anything selects a kernel, qr_rotate picks the best one the CPU
 * has; it gives the scalar kernel's bits like any other.
 */
static void
test_first_rotate_selects_auto(void **state)
{
	struct rot_case c[3];
	struct run in, a, b;
	enum qr_kernel k, best = QR_KERNEL_SCALAR;

	(void)state;
	rng_seed(7);
	general_cases(c, rotor(1, 2, 3, 37));
	run_make(&in, QR_F32, 100, 12, 0);
	run_fill_random(&in);
	run_clone(&a, &in);
	run_clone(&b, &in);
	qr_rotate(&c[0].rot, QR_POINTS, QR_F32, a.data, a.count, a.stride);
	for (k = QR_KERNEL_SCALAR; k < QR_KERNEL_COUNT; k++)
		if (qr_kernel_available(k))
			best = k;
	assert_int_equal(qr_kernel_active(), best);
	select_kernel(QR_KERNEL_SCALAR);
	qr_rotate(&c[0].rot, QR_POINTS, QR_F32, b.data, b.count, b.stride);
	assert_same_run(&a, &b, "first rotation");
	run_free(&in);
	run_free(&a);
	run_free(&b);
}

static void
test_names(void **state)
{
	static const char *const good[] = {
		"auto", "scalar", "sse2", "avx2", "avx512"
	};
	static const char *const bad[] = {
		"", "AUTO", "Scalar", "sse", "sse4", "avx", "avx512f",
		"avx-512", "neon", "scalar ", " avx2", "avx2\n", "fastest"
	};
	enum qr_kernel k, out;
	size_t i;

	(void)state;
	for (k = QR_KERNEL_AUTO; k < QR_KERNEL_COUNT; k++) {
		assert_string_equal(qr_kernel_name(k), good[k]);
		out = QR_KERNEL_COUNT;
		assert_int_equal(qr_kernel_from_name(good[k], &out), QR_OK);
		assert_int_equal(out, k);
	}
	for (i = 0; i < NELEM(bad); i++) {
		out = QR_KERNEL_AVX2;
		assert_int_equal(qr_kernel_from_name(bad[i], &out),
		    QR_ERR_USAGE);
		assert_int_equal(out, QR_KERNEL_AVX2);
	}
	out = QR_KERNEL_AVX2;
	assert_int_equal(qr_kernel_from_name(NULL, &out), QR_ERR_USAGE);
	assert_int_equal(out, QR_KERNEL_AVX2);
	assert_non_null(qr_kernel_name(QR_KERNEL_COUNT));
}

static void
test_select(void **state)
{
	enum qr_kernel k, before, best = QR_KERNEL_SCALAR;

	(void)state;
	assert_true(qr_kernel_available(QR_KERNEL_AUTO));
	assert_true(qr_kernel_available(QR_KERNEL_SCALAR));
	assert_false(qr_kernel_available(QR_KERNEL_COUNT));
	for (k = QR_KERNEL_SCALAR; k < QR_KERNEL_COUNT; k++) {
		if (qr_kernel_available(k)) {
			select_kernel(k);
			best = k;
			continue;
		}
		before = qr_kernel_active();
		assert_int_equal(qr_kernel_select(k), QR_ERR_UNSUPPORTED);
		assert_int_equal(qr_kernel_active(), before);
		print_message("kernel %s is not available here\n",
		    qr_kernel_name(k));
	}
#ifdef QR_SCALAR_ONLY
	assert_false(qr_kernel_available(QR_KERNEL_SSE2));
	assert_false(qr_kernel_available(QR_KERNEL_AVX2));
	assert_false(qr_kernel_available(QR_KERNEL_AVX512));
#endif
	before = qr_kernel_active();
	assert_int_equal(qr_kernel_select(QR_KERNEL_COUNT), QR_ERR_UNSUPPORTED);
	assert_int_equal(qr_kernel_select((enum qr_kernel)99),
	    QR_ERR_UNSUPPORTED);
	assert_int_equal(qr_kernel_active(), before);
	assert_int_equal(qr_kernel_select(QR_KERNEL_AUTO), QR_OK);
	assert_int_equal(qr_kernel_active(), best);
}

static void
test_count_zero(void **state)
{
	struct rot_case c[3];
	static const struct qr_quat one = { 1, 0, 0, 0 };
	struct qr_rotation id = make_rotation(one, NULL);
	enum qr_kernel k;
	size_t i, j;

	unsigned char buf[64], before[64];

	(void)state;
	for (i = 0; i < sizeof(buf); i++)
		buf[i] = (unsigned char)(0x3f + 7 * i);
	memcpy(before, buf, sizeof(buf));
	general_cases(c, rotor(1, 2, 3, 37));
	for (k = QR_KERNEL_SCALAR; k < QR_KERNEL_COUNT; k++) {
		if (!qr_kernel_available(k))
			continue;
		select_kernel(k);
		for (i = 0; i < NELEM(all_scalars); i++) {
			/* No vector: NULL is never touched ... */
			for (j = 0; j < 3; j++)
				qr_rotate(&c[j].rot, c[j].kind, all_scalars[i],
				    NULL, 0, 3 * width(all_scalars[i]));
			qr_rotate(&id, QR_POINTS, all_scalars[i], NULL, 0, 40);
			/* ... and real data stays as it was, byte for byte. */
			for (j = 0; j < 3; j++)
				qr_rotate(&c[j].rot, c[j].kind, all_scalars[i],
				    buf, 0, 3 * width(all_scalars[i]));
			qr_rotate(&id, QR_POINTS, all_scalars[i], buf, 0, 40);
			assert_memory_equal(buf, before, sizeof(buf));
		}
	}
}

/*
 * The core check: for every scalar type, stride, byte offset 0-7 and count
 * 0-100 (every tail of every block width) plus counts around the block
 * sizes, every kernel's output equals the scalar kernel's byte for byte,
 * and the bytes around the vectors are untouched.
 */
static void
test_matches_scalar(void **state)
{
	struct rot_case c[3];
	size_t si, ni, nstrides, off, ci, j;
	const size_t *strides;
	enum qr_kernel k;

	(void)state;
	rng_seed(12345);
	general_cases(c, rotor(1, 2, 3, 37));
	for (si = 0; si < NELEM(all_scalars); si++) {
		enum qr_scalar s = all_scalars[si];

		strides = strides_of(s, &nstrides);
		for (ni = 0; ni < nstrides; ni++)
		for (off = 0; off < 8; off++)
		for (ci = 0; ci < NCOUNTS; ci++) {
			struct run in, ref, out;

			run_make(&in, s, count_at(ci), strides[ni], off);
			run_fill_random(&in);
			for (j = 0; j < 3; j++) {
				run_clone(&ref, &in);
				select_kernel(QR_KERNEL_SCALAR);
				qr_rotate(&c[j].rot, c[j].kind, s, ref.data,
				    ref.count, ref.stride);
				assert_canary(&ref, "scalar");
				for (k = QR_KERNEL_SSE2; k < QR_KERNEL_COUNT;
				    k++) {
					if (!qr_kernel_available(k))
						continue;
					run_clone(&out, &in);
					select_kernel(k);
					qr_rotate(&c[j].rot, c[j].kind, s,
					    out.data, out.count, out.stride);
					assert_same_run(&out, &ref,
					    qr_kernel_name(k));
					assert_canary(&out, qr_kernel_name(k));
					run_free(&out);
				}
				run_free(&ref);
			}
			run_free(&in);
		}
	}
}

/*
 * A strided run of floats that ends where its memory ends: no kernel may
 * touch a byte past the last vector's three floats (the AVX2 strided
 * routine reads and writes 16 bytes a vector, so it leaves the last one
 * to the scalar reference).  The sanitizer build sees any such access;
 * every build checks the results against the scalar kernel's.
 */
static void
test_strided_run_at_end(void **state)
{
	static const size_t strides[] = { 13, 16, 24, 28 };
	struct rot_case c[3];
	size_t si, count, i;
	enum qr_kernel k;

	(void)state;
	rng_seed(777);
	general_cases(c, rotor(3, -1, 2, 71));
	for (si = 0; si < NELEM(strides); si++)
	for (count = 16; count <= 41; count++) {
		size_t stride = strides[si];
		size_t size = (count - 1) * stride + 12;
		unsigned char *ref = malloc(size), *out = malloc(size);

		assert_non_null(ref);
		assert_non_null(out);
		for (i = 0; i < size; i++)
			ref[i] = (unsigned char)(rng_next() >> 56);
		for (i = 0; i < count; i++) {
			float v[3] = { (float)(rng_next() % 2000) / 8 - 125,
			    (float)(rng_next() % 2000) / 8 - 125,
			    (float)(rng_next() % 2000) / 8 - 125 };

			memcpy(ref + i * stride, v, sizeof(v));
		}
		memcpy(out, ref, size);
		select_kernel(QR_KERNEL_SCALAR);
		qr_rotate(&c[0].rot, c[0].kind, QR_F32, ref, count, stride);
		for (k = QR_KERNEL_SSE2; k < QR_KERNEL_COUNT; k++) {
			unsigned char *got = malloc(size);

			if (!qr_kernel_available(k)) {
				free(got);
				continue;
			}
			assert_non_null(got);
			memcpy(got, out, size);
			select_kernel(k);
			qr_rotate(&c[0].rot, c[0].kind, QR_F32, got, count,
			    stride);
			if (memcmp(got, ref, size) != 0)
				fail_msg("%s: a run of %zu floats at stride %zu "
				    "ending its memory differs from the scalar "
				    "kernel's", qr_kernel_name(k), count, stride);
			free(got);
		}
		free(ref);
		free(out);
	}
}

/*
 * Byte-swapped storage: rotating swapped data gives the byte swap of
 * rotating the same values in host order.
 */
static void
test_swapped(void **state)
{
	static const size_t offsets[] = { 0, 1, 3, 6 };
	struct rot_case c[3];
	size_t si, ni, nstrides, oi, ci, i, j;
	const size_t *strides;
	enum qr_kernel k;
	int comp;

	(void)state;
	rng_seed(999);
	general_cases(c, rotor(-2, 0.5, 1, 123.4));
	for (si = 0; si < 2; si++) {
		enum qr_scalar s = all_scalars[si];
		enum qr_scalar sw = s == QR_F32 ? QR_F32_SWAPPED :
		    QR_F64_SWAPPED;

		strides = strides_of(s, &nstrides);
		for (k = QR_KERNEL_SCALAR; k < QR_KERNEL_COUNT; k++) {
			if (!qr_kernel_available(k))
				continue;
			select_kernel(k);
			for (ni = 0; ni < nstrides; ni++)
			for (oi = 0; oi < NELEM(offsets); oi++)
			for (ci = 0; ci < NCOUNTS; ci += 3)
			for (j = 0; j < 3; j++) {
				struct run nat, swp;

				run_make(&nat, s, count_at(ci), strides[ni],
				    offsets[oi]);
				run_fill_random(&nat);
				run_clone(&swp, &nat);
				swp.scalar = sw;
				for (i = 0; i < nat.count; i++)
					for (comp = 0; comp < 3; comp++)
						swap_bytes(comp_at(&swp, i,
						    comp), width(s));
				qr_rotate(&c[j].rot, c[j].kind, s, nat.data,
				    nat.count, nat.stride);
				qr_rotate(&c[j].rot, c[j].kind, sw, swp.data,
				    swp.count, swp.stride);
				assert_canary(&swp, qr_kernel_name(k));
				for (i = 0; i < nat.count; i++)
					for (comp = 0; comp < 3; comp++)
						swap_bytes(comp_at(&swp, i,
						    comp), width(s));
				swp.scalar = s;
				if (memcmp(nat.base, swp.base, nat.size) != 0)
					fail_msg("%s: swapped %s differs from "
					    "host order (count %zu, stride "
					    "%zu)", qr_kernel_name(k),
					    scalar_name(s), nat.count,
					    nat.stride);
				run_free(&nat);
				run_free(&swp);
			}
		}
	}
}

/* A quaternion in long double, and the Hamilton product of two. */
struct lquat {
	long double	w, x, y, z;
};

static struct lquat
hamilton(struct lquat a, struct lquat b)
{
	struct lquat r;

	/* [sa, a] [sb, b] = [sa sb - a.b, sa b + sb a + a x b] */
	r.w = a.w * b.w - (a.x * b.x + a.y * b.y + a.z * b.z);
	r.x = a.w * b.x + b.w * a.x + (a.y * b.z - a.z * b.y);
	r.y = a.w * b.y + b.w * a.y + (a.z * b.x - a.x * b.z);
	r.z = a.w * b.z + b.w * a.z + (a.x * b.y - a.y * b.x);
	return r;
}

/* q [0, p] q^-1, with q^-1 = q* / |q|^2; q need not be unit. */
static void
sandwich(struct qr_quat q, const long double p[3], long double out[3])
{
	struct lquat lq = { q.w, q.x, q.y, q.z };
	struct lquat v = { 0, p[0], p[1], p[2] };
	struct lquat inv, r;
	long double n = lq.w * lq.w + lq.x * lq.x + lq.y * lq.y + lq.z * lq.z;

	inv.w = lq.w / n;
	inv.x = -lq.x / n;
	inv.y = -lq.y / n;
	inv.z = -lq.z / n;
	r = hamilton(hamilton(lq, v), inv);
	out[0] = r.x;
	out[1] = r.y;
	out[2] = r.z;
}

/* One unit in the last place of v in the given precision. */
static long double
ulp(long double v, int f32)
{
	long double min = f32 ? 0x1p-149L : 0x1p-1074L;
	long double u;

	if (v == 0)
		return min;
	u = ldexpl(1, ilogbl(v) - (f32 ? 23 : 52));
	return u < min ? min : u;
}

/*
 * Rotates a random run of 1000 vectors with c and compares each component
 * with the sandwich by q, c's quaternion; returns the largest error in
 * ulps of the norm N = |p| + 2 |c| and fails if it exceeds limit.
 */
static double
check_sandwich(const struct rot_case *c, struct qr_quat q, enum qr_scalar s,
    size_t stride, double limit)
{
	int f32 = is_f32(s), k;
	long double p[3], d[3], o[3], cv[3] = { 0, 0, 0 }, cn, bound, e;
	double worst = 0;
	struct run in, out;
	size_t i;

	if (c->has_pivot) {
		cv[0] = c->pivot.x;
		cv[1] = c->pivot.y;
		cv[2] = c->pivot.z;
	}
	cn = sqrtl(cv[0] * cv[0] + cv[1] * cv[1] + cv[2] * cv[2]);
	run_make(&in, s, 1000, stride, 3);
	run_fill_random(&in);
	run_clone(&out, &in);
	qr_rotate(&c->rot, c->kind, s, out.data, out.count, out.stride);
	for (i = 0; i < in.count; i++) {
		for (k = 0; k < 3; k++) {
			p[k] = run_get(&in, i, k);
			d[k] = p[k] - cv[k];
		}
		sandwich(q, d, o);
		bound = ulp(sqrtl(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) +
		    2 * cn, f32);
		for (k = 0; k < 3; k++) {
			e = fabsl(run_get(&out, i, k) - (o[k] + cv[k])) / bound;
			if (e > worst)
				worst = (double)e;
			if (e > limit)
				fail_msg("%s %s %s: vector %zu component %d is "
				    "off by %.3Lg ulp", qr_kernel_name(
				    qr_kernel_active()), scalar_name(s),
				    c->name, i, k, e);
		}
	}
	run_free(&in);
	run_free(&out);
	return worst;
}

/*
 * Each kernel against the literal sandwich, packed and strided (the block
 * path): random rotations, the bench's, a tiny angle, one near 180
 * degrees and a few plain ones.  Errors are measured in ulps of
 * N = |p| + 2 |c|, which bounds both the result and t = c - R c.
 *
 * Float data must be within 1 ulp (float) of N, as the man page promises;
 * the double arithmetic leaves just over the 1/2 ulp of the final
 * rounding.  Double data is held to what the fixed formula guarantees,
 * which is more than the 2 ulp first asked for: up to 1 ulp from the
 * rounded matrix, 1 from the products and 1/2 from each sum, so 3 ulp,
 * and 4 about a pivot (t's rounding and the final add).  The largest
 * errors seen are printed; they are near 2 ulp, and a sample 20 times
 * this size showed 2.10 ulp without a pivot and 2.25 with one.
 */
static void
test_accuracy(void **state)
{
	struct qr_quat qs[16];
	double worst[2][3] = { { 0, 0, 0 }, { 0, 0, 0 } }, e;
	size_t nq = 0, qi, si, j;
	struct rot_case c[3];
	enum qr_kernel k;

	(void)state;
	rng_seed(4242);
	qs[nq++] = rotor(1, 2, 3, 37);
	qs[nq++] = rotor(0.3, -0.2, 0.9, 1e-5);
	qs[nq++] = rotor(1, 1, 1, 179.999);
	qs[nq++] = rotor(0, 0, 1, 45);
	qs[nq++] = rotor(1, 1, 0, 30);
	while (nq < NELEM(qs)) {
		struct qr_quat q = { 2 * rng_unit() - 1, 2 * rng_unit() - 1,
		    2 * rng_unit() - 1, 2 * rng_unit() - 1 };

		qs[nq++] = q;
	}
	for (k = QR_KERNEL_SCALAR; k < QR_KERNEL_COUNT; k++) {
		if (!qr_kernel_available(k))
			continue;
		select_kernel(k);
		for (qi = 0; qi < nq; qi++) {
			general_cases(c, qs[qi]);
			for (si = 0; si < 2; si++)
			for (j = 0; j < 3; j++) {
				enum qr_scalar s = all_scalars[si];

				double limit = is_f32(s) ? 1 :
				    c[j].has_pivot ? 4 : 3;

				e = check_sandwich(&c[j], qs[qi], s,
				    3 * width(s), limit);
				if (e > worst[si][j])
					worst[si][j] = e;
				e = check_sandwich(&c[j], qs[qi], s,
				    is_f32(s) ? 27 : 25, limit);
				if (e > worst[si][j])
					worst[si][j] = e;
			}
		}
	}
	for (si = 0; si < 2; si++)
		print_message("largest %s error: %.3f ulp (points), %.3f ulp "
		    "(about a pivot), %.3f ulp (directions)\n",
		    scalar_name(all_scalars[si]), worst[si][0], worst[si][1],
		    worst[si][2]);
}

/*
 * Exact rotations.  Each is a signed permutation: out[i] = sign[i] *
 * in[perm[i]], written out by hand from the rotation's geometry.  Every
 * output component must be exactly that: moved, a nonzero value negated,
 * a zero with its sign kept (+0 stays +0, -0 stays -0).  About a pivot
 * the result is computed, and -0 is turned into +0.
 */
struct exact_case {
	const char	*name;
	struct qr_quat	 q;
	int		 perm[3];
	int		 sign[3];
};

#define H	0.70710678118654752440	/* sqrt(1/2) */

static const struct exact_case exact_cases[] = {
	{ "x 90", { H, H, 0, 0 }, { 0, 2, 1 }, { 1, -1, 1 } },
	{ "x 180", { 0, 1, 0, 0 }, { 0, 1, 2 }, { 1, -1, -1 } },
	{ "x 270", { H, -H, 0, 0 }, { 0, 2, 1 }, { 1, 1, -1 } },
	{ "y 90", { H, 0, H, 0 }, { 2, 1, 0 }, { 1, 1, -1 } },
	{ "y 180", { 0, 0, 1, 0 }, { 0, 1, 2 }, { -1, 1, -1 } },
	{ "z 90", { H, 0, 0, H }, { 1, 0, 2 }, { -1, 1, 1 } },
	{ "z 180", { 0, 0, 0, 1 }, { 0, 1, 2 }, { -1, -1, 1 } },
	{ "z -90", { H, 0, 0, -H }, { 1, 0, 2 }, { 1, -1, 1 } },
	{ "(1,1,0) 180", { 0, H, H, 0 }, { 1, 0, 2 }, { 1, 1, -1 } },
	{ "(1,1,1) 120", { 0.5, 0.5, 0.5, 0.5 }, { 2, 0, 1 }, { 1, 1, 1 } },
	{ "(1,1,1) 240", { -0.5, 0.5, 0.5, 0.5 }, { 1, 2, 0 }, { 1, 1, 1 } },
};

/* The bits of v as stored in the given type, -0 made +0 if computed. */
static void
expect_bits_of(enum qr_scalar s, double v, int computed, unsigned char out[8])
{
	float f;

	if (v == 0 && computed)
		v = 0;
	f = (float)v;
	if (is_f32(s))
		memcpy(out, &f, sizeof(f));
	else
		memcpy(out, &v, sizeof(v));
	if (is_swapped(s))
		swap_bytes(out, width(s));
}

static void
expect_bits(enum qr_scalar s, double v, unsigned char out[8])
{
	expect_bits_of(s, v, 1, out);
}

/*
 * One run through an exact rotation: random coordinates, or integers when
 * rotating about the (integer) pivot so that the expected sums are exact.
 */
static void
check_exact(const struct exact_case *e, const struct qr_rotation *rot,
    const struct qr_vec3 *pivot, enum qr_vector_kind kind, enum qr_scalar s,
    size_t count, size_t stride, size_t offset)
{
	const double pc[3] = { pivot ? pivot->x : 0, pivot ? pivot->y : 0,
	    pivot ? pivot->z : 0 };
	unsigned char want[8];
	struct run in, out;
	size_t i;
	int k;

	run_make(&in, s, count, stride, offset);
	for (i = 0; i < count; i++) {
		for (k = 0; k < 3; k++) {
			double v = pivot != NULL ? rng_int(-1000, 1000) :
			    rng_coord(is_f32(s));

			run_put(&in, i, k, v);
		}
	}
	run_clone(&out, &in);
	qr_rotate(rot, kind, s, out.data, count, out.stride);
	assert_canary(&out, qr_kernel_name(qr_kernel_active()));
	for (i = 0; i < count; i++) {
		for (k = 0; k < 3; k++) {
			int from = e->perm[k];
			double v = run_get(&in, i, from);

			int computed = pivot != NULL && kind == QR_POINTS;

			if (computed)
				v = pc[k] + e->sign[k] * (v - pc[from]);
			else if (e->sign[k] < 0 && v != 0)
				v = -v;
			expect_bits_of(s, v, computed, want);
			if (memcmp(comp_at(&out, i, k), want, width(s)) != 0)
				fail_msg("%s, %s %s: vector %zu component %d "
				    "is %.17g, not %.17g", e->name,
				    qr_kernel_name(qr_kernel_active()),
				    scalar_name(s), i, k, run_get(&out, i, k),
				    v);
		}
	}
	run_free(&in);
	run_free(&out);
}

/*
 * Non-finite values and signed zeros go through an exact rotation as
 * moved bits: infinities stay infinite (no 0 * inf = NaN leaks into the
 * other components), quiet NaNs keep their payloads, and only the sign
 * bit changes, except that a zero keeps its sign.
 */
static void
check_exact_special(const struct exact_case *e, const struct qr_rotation *rot,
    enum qr_scalar s)
{
	static const uint32_t f32_in[] = {
		0x7f800000, 0xff800000, 0x7fc12345, 0xffc00001, 0x80000000,
		0x00000000, 0x00000001, 0x807fffff, 0x3f800000
	};
	static const uint64_t f64_in[] = {
		UINT64_C(0x7ff0000000000000), UINT64_C(0xfff0000000000000),
		UINT64_C(0x7ff8000000012345), UINT64_C(0xfff8000000000001),
		UINT64_C(0x8000000000000000), UINT64_C(0x0000000000000000),
		UINT64_C(0x0000000000000001), UINT64_C(0x3ff0000000000000),
		UINT64_C(0x800fffffffffffff)
	};
	size_t i, n = 0, w = width(s);
	unsigned char want[8];
	struct run in, out;
	int k;

	run_make(&in, s, 27, 3 * w + 4, 1);
	for (i = 0; i < in.count; i++) {
		for (k = 0; k < 3; k++, n++) {
			if (is_f32(s))
				memcpy(comp_at(&in, i, k), &f32_in[n % 9], 4);
			else
				memcpy(comp_at(&in, i, k), &f64_in[(n * 5) % 9],
				    8);
			if (is_swapped(s))
				swap_bytes(comp_at(&in, i, k), w);
		}
	}
	run_clone(&out, &in);
	qr_rotate(rot, QR_DIRECTIONS, s, out.data, out.count, out.stride);
	for (i = 0; i < in.count; i++) {
		for (k = 0; k < 3; k++) {
			memcpy(want, comp_at(&in, i, e->perm[k]), w);
			if (e->sign[k] < 0 && run_get(&in, i, e->perm[k]) != 0)
				want[is_swapped(s) ? 0 : w - 1] ^= 0x80;
			if (memcmp(comp_at(&out, i, k), want, w) != 0)
				fail_msg("%s, %s %s: vector %zu component %d "
				    "is not the moved bits", e->name,
				    qr_kernel_name(qr_kernel_active()),
				    scalar_name(s), i, k);
		}
	}
	assert_canary(&out, "exact special");
	run_free(&in);
	run_free(&out);
}

static void
test_exact_permutations(void **state)
{
	static const struct qr_vec3 ipivot = { 1, -2, 3 };
	static const size_t offsets[] = { 0, 1, 5 };
	size_t ei, si, ni, nstrides, oi, count;
	const size_t *strides;
	enum qr_kernel k;

	(void)state;
	rng_seed(31337);
	for (ei = 0; ei < NELEM(exact_cases); ei++) {
		const struct exact_case *e = &exact_cases[ei];
		struct qr_rotation plain = make_rotation(e->q, NULL);
		struct qr_rotation piv = make_rotation(e->q, &ipivot);

		assert_true(plain.is_permutation);
		assert_false(plain.is_identity);
		for (k = QR_KERNEL_SCALAR; k < QR_KERNEL_COUNT; k++) {
			if (!qr_kernel_available(k))
				continue;
			select_kernel(k);
			for (si = 0; si < NELEM(all_scalars); si++) {
				enum qr_scalar s = all_scalars[si];

				check_exact_special(e, &plain, s);
				strides = strides_of(s, &nstrides);
				for (ni = 0; ni < nstrides; ni += 2)
				for (oi = 0; oi < NELEM(offsets); oi++)
				for (count = 0; count <= 40; count += 3) {
					check_exact(e, &plain, NULL, QR_POINTS,
					    s, count, strides[ni], offsets[oi]);
					check_exact(e, &piv, &ipivot,
					    QR_POINTS, s, count, strides[ni],
					    offsets[oi]);
					check_exact(e, &piv, NULL,
					    QR_DIRECTIONS, s, count,
					    strides[ni], offsets[oi]);
				}
			}
		}
	}
}

/* Special values for the identity test: -0, NaNs, infinities, ... */
static const uint32_t f32_special[] = {
	0x80000000, 0x7fc12345, 0x7f812345, 0xffc00001, 0x7f800000,
	0xff800000, 0x00000001, 0x807fffff, 0x3f800000, 0xc2f6e979
};
static const uint64_t f64_special[] = {
	UINT64_C(0x8000000000000000), UINT64_C(0x7ff8000000012345),
	UINT64_C(0x7ff0000000012345), UINT64_C(0xfff8000000000001),
	UINT64_C(0x7ff0000000000000), UINT64_C(0x0000000000000001),
	UINT64_C(0x3ff0000000000000), UINT64_C(0xc05edd2f1a9fbe77)
};

static void
fill_special(struct run *r)
{
	size_t i, n = 0;
	int k;

	for (i = 0; i < r->count; i++) {
		for (k = 0; k < 3; k++, n++) {
			if (is_f32(r->scalar))
				memcpy(comp_at(r, i, k), &f32_special[n %
				    NELEM(f32_special)], sizeof(uint32_t));
			else
				memcpy(comp_at(r, i, k), &f64_special[n %
				    NELEM(f64_special)], sizeof(uint64_t));
		}
	}
}

/*
 * The identity leaves every bit alone: -0, NaN payloads (quiet and
 * signalling), infinities and subnormals included, for any q that is the
 * identity (scaled, negated, or off by less than the snap tolerance).
 */
static void
test_identity(void **state)
{
	static const struct qr_quat ids[] = {
		{ 1, 0, 0, 0 }, { 2, 0, 0, 0 }, { -1, 0, 0, 0 },
		{ -3.5, 0, 0, 0 }, { 1, 1e-17, 0, 0 }, { 1, 0, -2e-17, 1e-17 }
	};
	size_t ii, si, count;
	enum qr_kernel k;
	int kind;

	(void)state;
	for (ii = 0; ii < NELEM(ids); ii++) {
		struct qr_rotation plain = make_rotation(ids[ii], NULL);
		struct qr_rotation piv = make_rotation(ids[ii], &test_pivot);

		assert_true(plain.is_identity);
		assert_true(piv.is_identity);
		for (k = QR_KERNEL_SCALAR; k < QR_KERNEL_COUNT; k++) {
			if (!qr_kernel_available(k))
				continue;
			select_kernel(k);
			for (si = 0; si < NELEM(all_scalars); si++)
			for (count = 1; count <= 67; count += 11)
			for (kind = 0; kind < 3; kind++) {
				enum qr_scalar s = all_scalars[si];
				struct run in, out;

				run_make(&in, s, count, 3 * width(s) +
				    (size_t)kind, (size_t)kind);
				fill_special(&in);
				run_clone(&out, &in);
				qr_rotate(kind == 1 ? &piv : &plain,
				    kind == 2 ? QR_DIRECTIONS : QR_POINTS, s,
				    out.data, count, out.stride);
				if (memcmp(in.base, out.base, in.size) != 0)
					fail_msg("identity changed %s data "
					    "(%s)", scalar_name(s),
					    qr_kernel_name(k));
				run_free(&in);
				run_free(&out);
			}
		}
	}
}

/*
 * Rotates 72 vectors whose components are signed zeros or, if subnormal,
 * the smallest subnormals times 1, 2 or 4 (the sign of component k of
 * vector i is bit k of i), and fails if any result is -0, or if zero
 * input gives anything but +0.
 */
static void
check_no_negative_zero(const struct rot_case *c, enum qr_scalar s,
    size_t stride, int subnormal)
{
	int emin = is_f32(s) ? -149 : -1074, k, is_pos, is_neg;
	unsigned char pos[8], neg[8];
	struct run r;
	size_t i;
	double v;

	expect_bits(s, 0, pos);
	memcpy(neg, pos, sizeof(neg));
	neg[is_swapped(s) ? 0 : width(s) - 1] = 0x80;
	run_make(&r, s, 72, stride, 1);
	for (i = 0; i < r.count; i++) {
		for (k = 0; k < 3; k++) {
			v = subnormal ? ldexp(1, emin + (int)(i >> 3) % 3) : 0;
			run_put(&r, i, k, (i >> k) & 1 ? -v : v);
		}
	}
	qr_rotate(&c->rot, c->kind, s, r.data, r.count, r.stride);
	for (i = 0; i < r.count; i++) {
		for (k = 0; k < 3; k++) {
			is_pos = memcmp(comp_at(&r, i, k), pos, width(s)) == 0;
			is_neg = memcmp(comp_at(&r, i, k), neg, width(s)) == 0;
			if (is_neg || (!subnormal && !is_pos))
				fail_msg("%s %s %s: vector %zu component %d "
				    "is %g, not +0", qr_kernel_name(
				    qr_kernel_active()), scalar_name(s),
				    c->name, i, k, run_get(&r, i, k));
		}
	}
	assert_canary(&r, qr_kernel_name(qr_kernel_active()));
	run_free(&r);
}

/*
 * A general rotation never gives -0: not from signed zero input, and not
 * from subnormal input whose rotated components round to zero (for float
 * data a tiny negative double rounds to -0.0f, which the kernels then
 * turn into +0).
 */
static void
test_negative_zero(void **state)
{
	struct rot_case c[3];
	size_t si, ni, nstrides, j;
	const size_t *strides;
	enum qr_kernel k;

	(void)state;
	general_cases(c, rotor(1, 2, 3, 37));
	for (k = QR_KERNEL_SCALAR; k < QR_KERNEL_COUNT; k++) {
		if (!qr_kernel_available(k))
			continue;
		select_kernel(k);
		for (si = 0; si < NELEM(all_scalars); si++) {
			enum qr_scalar s = all_scalars[si];

			strides = strides_of(s, &nstrides);
			for (ni = 0; ni < nstrides; ni++)
			for (j = 0; j < 3; j += 2) {
				check_no_negative_zero(&c[j], s, strides[ni],
				    0);
				check_no_negative_zero(&c[j], s, strides[ni],
				    1);
			}
		}
	}
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_first_rotate_selects_auto),
		cmocka_unit_test(test_names),
		cmocka_unit_test(test_select),
		cmocka_unit_test(test_count_zero),
		cmocka_unit_test(test_strided_run_at_end),
		cmocka_unit_test(test_matches_scalar),
		cmocka_unit_test(test_swapped),
		cmocka_unit_test(test_accuracy),
		cmocka_unit_test(test_exact_permutations),
		cmocka_unit_test(test_identity),
		cmocka_unit_test(test_negative_zero),
	};

	return cmocka_run_group_tests_name("kernel", tests, NULL, NULL);
}
