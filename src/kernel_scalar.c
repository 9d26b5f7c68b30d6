/*
 * The portable reference kernel, and the conversions the other kernels
 * share.  Every component is loaded and stored with memcpy, so data may
 * sit at any address and any stride; nothing outside the three components
 * of a vector is read or written.
 */
#include <stdint.h>
#include <string.h>

#include "kernel_impl.h"

static uint32_t
swap32(uint32_t u)
{
	return (u >> 24) | ((u >> 8) & 0xff00) | ((u << 8) & 0xff0000) |
	    (u << 24);
}

static uint64_t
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

/* Writes d as one component of the given type, rounding it for floats. */
static inline void
store(enum qr_scalar scalar, unsigned char *p, double d)
{
	float f;
	uint32_t u;
	uint64_t v;

	switch (scalar) {
	case QR_F32:
		f = (float)d;
		memcpy(p, &f, sizeof(f));
		break;
	case QR_F32_SWAPPED:
		f = (float)d;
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

			/*
			 * Negation is exact, and so is adding t = 0, which
			 * only turns -0 into +0.  For floats the double sum
			 * is then rounded once, which for t = 0 gives back
			 * the float unchanged.
			 */
			store(scalar, v + k * w, (sign[k] < 0 ? -c : c) + t[k]);
		}
	}
}

void
qr_permute_scalar(const struct qr_rotation *rot, enum qr_vector_kind kind,
    enum qr_scalar scalar, void *data, size_t count, size_t stride)
{
	static const double zero[3] = { 0, 0, 0 };
	const double *t = kind == QR_POINTS ? rot->t : zero;

	switch (scalar) {
	case QR_F32:
		permute_loop(rot->perm, rot->sign, t, QR_F32, data, count,
		    stride);
		break;
	case QR_F32_SWAPPED:
		permute_loop(rot->perm, rot->sign, t, QR_F32_SWAPPED, data,
		    count, stride);
		break;
	case QR_F64:
		permute_loop(rot->perm, rot->sign, t, QR_F64, data, count,
		    stride);
		break;
	case QR_F64_SWAPPED:
		permute_loop(rot->perm, rot->sign, t, QR_F64_SWAPPED, data,
		    count, stride);
		break;
	}
}

static inline void
gather_loop(enum qr_scalar scalar, const unsigned char *p, size_t n,
    size_t stride, double *x, double *y, double *z)
{
	size_t i, w = width(scalar);

	for (i = 0; i < n; i++) {
		const unsigned char *v = p + i * stride;

		x[i] = load(scalar, v);
		y[i] = load(scalar, v + w);
		z[i] = load(scalar, v + 2 * w);
	}
}

void
qr_gather(enum qr_scalar scalar, const unsigned char *p, size_t n,
    size_t stride, double *x, double *y, double *z)
{
	switch (scalar) {
	case QR_F32:
		gather_loop(QR_F32, p, n, stride, x, y, z);
		break;
	case QR_F32_SWAPPED:
		gather_loop(QR_F32_SWAPPED, p, n, stride, x, y, z);
		break;
	case QR_F64:
		gather_loop(QR_F64, p, n, stride, x, y, z);
		break;
	case QR_F64_SWAPPED:
		gather_loop(QR_F64_SWAPPED, p, n, stride, x, y, z);
		break;
	}
}

static inline void
scatter_loop(enum qr_scalar scalar, unsigned char *p, size_t n,
    size_t stride, const double *x, const double *y, const double *z)
{
	size_t i, w = width(scalar);

	for (i = 0; i < n; i++) {
		unsigned char *v = p + i * stride;

		store(scalar, v, x[i]);
		store(scalar, v + w, y[i]);
		store(scalar, v + 2 * w, z[i]);
	}
}

void
qr_scatter(enum qr_scalar scalar, unsigned char *p, size_t n, size_t stride,
    const double *x, const double *y, const double *z)
{
	switch (scalar) {
	case QR_F32:
		scatter_loop(QR_F32, p, n, stride, x, y, z);
		break;
	case QR_F32_SWAPPED:
		scatter_loop(QR_F32_SWAPPED, p, n, stride, x, y, z);
		break;
	case QR_F64:
		scatter_loop(QR_F64, p, n, stride, x, y, z);
		break;
	case QR_F64_SWAPPED:
		scatter_loop(QR_F64_SWAPPED, p, n, stride, x, y, z);
		break;
	}
}
