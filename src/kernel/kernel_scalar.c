/*
 * The portable reference kernel, the exact path for signed permutations,
 * and the copies the strided path makes.  Every component is loaded and
 * stored with memcpy, so data may sit at any address and any stride, and
 * nothing outside the three components of a vector is read or written.
 */
#include <stdint.h>
#include <string.h>

#include "kernel_impl.h"

static inline uint32_t
swap32(uint32_t u)
{
	return (u >> 24) | ((u >> 8) & 0xff00) | ((u << 8) & 0xff0000) |
	    (u << 24);
}

static inline uint64_t
swap64(uint64_t u)
{
	return ((uint64_t)swap32((uint32_t)u) << 32) |
	    swap32((uint32_t)(u >> 32));
}

/* Reads one component of the given type as a double. */
static inline double
load(enum qr_scalar scalar, const unsigned char *p)
{
	float f;
	double d;
	uint32_t u;
	uint64_t v;

	switch (scalar) {
	case QR_F32:
		memcpy(&f, p, sizeof(f));
		return (double)f;
	case QR_F32_SWAPPED:
		memcpy(&u, p, sizeof(u));
		u = swap32(u);
		memcpy(&f, &u, sizeof(f));
		return (double)f;
	case QR_F64:
		memcpy(&d, p, sizeof(d));
		return d;
	case QR_F64_SWAPPED:
		memcpy(&v, p, sizeof(v));
		v = swap64(v);
		memcpy(&d, &v, sizeof(d));
		return d;
	}
	return 0;
}

/*
 * Writes d as one component of the given type.  A float is rounded and
 * then has +0.0f added: a tiny negative double rounds to -0.0f, and this
 * turns it into +0 as every other zero result is.
 */
static inline void
store(enum qr_scalar scalar, unsigned char *p, double d)
{
	float f;
	uint32_t u;
	uint64_t v;

	switch (scalar) {
	case QR_F32:
		f = (float)d + 0.0f;
		memcpy(p, &f, sizeof(f));
		break;
	case QR_F32_SWAPPED:
		f = (float)d + 0.0f;
		memcpy(&u, &f, sizeof(u));
		u = swap32(u);
		memcpy(p, &u, sizeof(u));
		break;
	case QR_F64:
		memcpy(p, &d, sizeof(d));
		break;
	case QR_F64_SWAPPED:
		memcpy(&v, &d, sizeof(v));
		v = swap64(v);
		memcpy(p, &v, sizeof(v));
		break;
	}
}

static inline size_t
width(enum qr_scalar scalar)
{
	return scalar == QR_F32 || scalar == QR_F32_SWAPPED ? 4 : 8;
}

/*
 * The whole loop for one scalar type.  Being inlined with a constant
 * scalar, each copy has its loads and stores resolved at compile time.
 */
static inline void
affine_loop(const struct qr_affine *a, enum qr_scalar scalar,
    unsigned char *p, size_t count, size_t stride)
{
	/*
	 * Copies, so that the stores below, which may alias anything, do
	 * not force the coefficients to be reloaded for every vector.
	 */
	const double m0 = a->m[0], m1 = a->m[1], m2 = a->m[2];
	const double m3 = a->m[3], m4 = a->m[4], m5 = a->m[5];
	const double m6 = a->m[6], m7 = a->m[7], m8 = a->m[8];
	const double t0 = a->t[0], t1 = a->t[1], t2 = a->t[2];
	size_t i, w = width(scalar);

	for (i = 0; i < count; i++) {
		unsigned char *v = p + i * stride;
		double x = load(scalar, v);
		double y = load(scalar, v + w);
		double z = load(scalar, v + 2 * w);

		store(scalar, v, ((m0 * x + m1 * y) + m2 * z) + t0);
		store(scalar, v + w, ((m3 * x + m4 * y) + m5 * z) + t1);
		store(scalar, v + 2 * w, ((m6 * x + m7 * y) + m8 * z) + t2);
	}
}

void
qr_affine_scalar(const struct qr_affine *a, enum qr_scalar scalar,
    void *data, size_t count, size_t stride)
{
	switch (scalar) {
	case QR_F32:
		affine_loop(a, QR_F32, data, count, stride);
		break;
	case QR_F32_SWAPPED:
		affine_loop(a, QR_F32_SWAPPED, data, count, stride);
		break;
	case QR_F64:
		affine_loop(a, QR_F64, data, count, stride);
		break;
	case QR_F64_SWAPPED:
		affine_loop(a, QR_F64_SWAPPED, data, count, stride);
		break;
	}
}

/* One component's bits, byte-swapped if swapped is nonzero. */
static inline uint32_t
get32(int swapped, const unsigned char *p)
{
	uint32_t u;

	memcpy(&u, p, sizeof(u));
	return swapped ? swap32(u) : u;
}

static inline void
put32(int swapped, unsigned char *p, uint32_t u)
{
	if (swapped)
		u = swap32(u);
	memcpy(p, &u, sizeof(u));
}

static inline uint64_t
get64(int swapped, const unsigned char *p)
{
	uint64_t u;

	memcpy(&u, p, sizeof(u));
	return swapped ? swap64(u) : u;
}

static inline void
put64(int swapped, unsigned char *p, uint64_t u)
{
	if (swapped)
		u = swap64(u);
	memcpy(p, &u, sizeof(u));
}

/*
 * A signed permutation with t = 0, as bits: each component is moved, and
 * negated by flipping its sign bit unless it is zero.  A zero keeps its
 * sign, as a zero token does in text (textrot.c): no -0 appears that the
 * input did not store, a stored -0 moves with its coordinate, and four
 * quarter-turns give back the input's bits.  There is no arithmetic, so
 * infinities stay infinite and NaNs keep their payloads.  Every kernel
 * uses this one routine.
 */
static inline uint32_t
negate32(uint32_t u, uint32_t flip)
{
	return u ^ (flip & (uint32_t)-(uint32_t)((u & UINT32_C(0x7fffffff)) != 0));
}

static inline uint64_t
negate64(uint64_t u, uint64_t flip)
{
	return u ^ (flip &
	    (uint64_t)-(uint64_t)((u & UINT64_C(0x7fffffffffffffff)) != 0));
}

static inline void
permute32(const int perm[3], const uint32_t flip[3], int swapped,
    unsigned char *p, size_t count, size_t stride)
{
	/* Copies, which the stores below cannot alias. */
	const size_t o0 = 4 * (size_t)perm[0], o1 = 4 * (size_t)perm[1];
	const size_t o2 = 4 * (size_t)perm[2];
	const uint32_t f0 = flip[0], f1 = flip[1], f2 = flip[2];
	size_t i;

	for (i = 0; i < count; i++) {
		unsigned char *v = p + i * stride;
		uint32_t x, y, z;

		qr_prefetch_ahead(v);
		x = negate32(get32(swapped, v + o0), f0);
		y = negate32(get32(swapped, v + o1), f1);
		z = negate32(get32(swapped, v + o2), f2);

		put32(swapped, v, x);
		put32(swapped, v + 4, y);
		put32(swapped, v + 8, z);
	}
}

static inline void
permute64(const int perm[3], const uint64_t flip[3], int swapped,
    unsigned char *p, size_t count, size_t stride)
{
	const size_t o0 = 8 * (size_t)perm[0], o1 = 8 * (size_t)perm[1];
	const size_t o2 = 8 * (size_t)perm[2];
	const uint64_t f0 = flip[0], f1 = flip[1], f2 = flip[2];
	size_t i;

	for (i = 0; i < count; i++) {
		unsigned char *v = p + i * stride;
		uint64_t x, y, z;

		qr_prefetch_ahead(v);
		x = negate64(get64(swapped, v + o0), f0);
		y = negate64(get64(swapped, v + o1), f1);
		z = negate64(get64(swapped, v + o2), f2);

		put64(swapped, v, x);
		put64(swapped, v + 8, y);
		put64(swapped, v + 16, z);
	}
}

/* With a translation: the negated value plus t, in double, rounded once. */
static inline void
permute_loop(const int perm[3], const double sign[3], const double t[3],
    enum qr_scalar scalar, unsigned char *p, size_t count, size_t stride)
{
	size_t i, w = width(scalar);
	int k;

	for (i = 0; i < count; i++) {
		unsigned char *v = p + i * stride;
		double in[3];

		in[0] = load(scalar, v);
		in[1] = load(scalar, v + w);
		in[2] = load(scalar, v + 2 * w);
		for (k = 0; k < 3; k++) {
			double c = in[perm[k]];

			store(scalar, v + k * w, (sign[k] < 0 ? -c : c) + t[k]);
		}
	}
}

void
qr_permute_scalar(const struct qr_rotation *rot, enum qr_vector_kind kind,
    enum qr_scalar scalar, void *data, size_t count, size_t stride)
{
	const int *perm = rot->perm;
	uint32_t flip32[3];
	uint64_t flip64[3];
	int k;

	for (k = 0; k < 3; k++) {
		flip32[k] = rot->sign[k] < 0 ? UINT32_C(0x80000000) : 0;
		flip64[k] = (uint64_t)flip32[k] << 32;
	}
	if (kind == QR_POINTS &&
	    (rot->t[0] != 0 || rot->t[1] != 0 || rot->t[2] != 0)) {
		switch (scalar) {
		case QR_F32:
			permute_loop(perm, rot->sign, rot->t, QR_F32, data,
			    count, stride);
			break;
		case QR_F32_SWAPPED:
			permute_loop(perm, rot->sign, rot->t, QR_F32_SWAPPED,
			    data, count, stride);
			break;
		case QR_F64:
			permute_loop(perm, rot->sign, rot->t, QR_F64, data,
			    count, stride);
			break;
		case QR_F64_SWAPPED:
			permute_loop(perm, rot->sign, rot->t, QR_F64_SWAPPED,
			    data, count, stride);
			break;
		}
		return;
	}
	switch (scalar) {
	case QR_F32:
		permute32(perm, flip32, 0, data, count, stride);
		break;
	case QR_F32_SWAPPED:
		permute32(perm, flip32, 1, data, count, stride);
		break;
	case QR_F64:
		permute64(perm, flip64, 0, data, count, stride);
		break;
	case QR_F64_SWAPPED:
		permute64(perm, flip64, 1, data, count, stride);
		break;
	}
}

/*
 * The strided path's copies.  Host-order components move as one block of
 * bytes; swapped ones one at a time through a byte swap.
 */
void
qr_pack(enum qr_scalar scalar, const unsigned char *p, size_t n,
    size_t stride, unsigned char *buf)
{
	size_t i;
	int k;

	switch (scalar) {
	case QR_F32:
		for (i = 0; i < n; i++)
			memcpy(buf + 12 * i, p + i * stride, 12);
		break;
	case QR_F64:
		for (i = 0; i < n; i++)
			memcpy(buf + 24 * i, p + i * stride, 24);
		break;
	case QR_F32_SWAPPED:
		for (i = 0; i < n; i++)
			for (k = 0; k < 3; k++)
				put32(0, buf + 12 * i + 4 * k,
				    get32(1, p + i * stride + 4 * k));
		break;
	case QR_F64_SWAPPED:
		for (i = 0; i < n; i++)
			for (k = 0; k < 3; k++)
				put64(0, buf + 24 * i + 8 * k,
				    get64(1, p + i * stride + 8 * k));
		break;
	}
}

void
qr_unpack(enum qr_scalar scalar, unsigned char *p, size_t n, size_t stride,
    const unsigned char *buf)
{
	size_t i;
	int k;

	switch (scalar) {
	case QR_F32:
		for (i = 0; i < n; i++)
			memcpy(p + i * stride, buf + 12 * i, 12);
		break;
	case QR_F64:
		for (i = 0; i < n; i++)
			memcpy(p + i * stride, buf + 24 * i, 24);
		break;
	case QR_F32_SWAPPED:
		for (i = 0; i < n; i++)
			for (k = 0; k < 3; k++)
				put32(1, p + i * stride + 4 * k,
				    get32(0, buf + 12 * i + 4 * k));
		break;
	case QR_F64_SWAPPED:
		for (i = 0; i < n; i++)
			for (k = 0; k < 3; k++)
				put64(1, p + i * stride + 8 * k,
				    get64(0, buf + 24 * i + 8 * k));
		break;
	}
}
