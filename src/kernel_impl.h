/*
 * The internal interface between kernel.c, which chooses and drives a
 * kernel, and the files that implement one: kernel_scalar.c (the portable
 * reference, always built) and one file per instruction set.
 *
 * Every kernel applies the same affine map in the same order, rounding
 * each step to double and never fusing a multiply with an add:
 *
 *	x' = ((m[0] x + m[1] y) + m[2] z) + t[0]
 *	y' = ((m[3] x + m[4] y) + m[5] z) + t[1]
 *	z' = ((m[6] x + m[7] y) + m[8] z) + t[2]
 *
 * so any two kernels give the same bits for the same input.  Float data is
 * widened to double first and the result rounded back to float once.
 */
#ifndef QR_KERNEL_IMPL_H
#define QR_KERNEL_IMPL_H

#include <stddef.h>

#include "quatrot/kernel.h"

/* The map above: a rotation matrix and what is added after it. */
struct qr_affine {
	double	m[9];		/* row-major */
	double	t[3];		/* pivot - R pivot for points, 0 otherwise */
};

/*
 * The strided path converts up to QR_SOA_BLOCK vectors at a time into
 * three double arrays aligned to QR_SOA_ALIGN bytes, padded with zeros to
 * a multiple of QR_SOA_PAD elements, rotates them there and converts them
 * back.
 */
#define QR_SOA_BLOCK	256
#define QR_SOA_ALIGN	64
#define QR_SOA_PAD	8

/*
 * What an instruction-set kernel provides.  The packed routines rotate the
 * first vectors of a run of native-order floats at stride 12 (doubles at
 * stride 24), in whole blocks of their natural width, and return how many
 * they did; the caller finishes the rest with the scalar reference.  data
 * need not be aligned.  soa rotates n vectors held as x[i], y[i], z[i];
 * the arrays are QR_SOA_ALIGN-aligned and n is a multiple of QR_SOA_PAD.
 */
struct qr_kernel_ops {
	size_t	(*packed_f32)(const struct qr_affine *a, void *data,
		    size_t count);
	size_t	(*packed_f64)(const struct qr_affine *a, void *data,
		    size_t count);
	void	(*soa)(const struct qr_affine *a, double *x, double *y,
		    double *z, size_t n);
};

#ifndef QR_SCALAR_ONLY
extern const struct qr_kernel_ops qr_kernel_sse2;
extern const struct qr_kernel_ops qr_kernel_avx2;
extern const struct qr_kernel_ops qr_kernel_avx512;
#endif

/*
 * The reference: applies a to count vectors of the given scalar type at
 * data + i * stride, one vector at a time.  Any stride, any alignment.
 */
void	qr_affine_scalar(const struct qr_affine *a, enum qr_scalar scalar,
	    void *data, size_t count, size_t stride);

/*
 * Applies a signed axis permutation: out[i] = sign[i] in[perm[i]] + t[i],
 * with t the rotation's translation for points and 0 for directions.  No
 * multiplication happens, so with t = 0 every value is moved exactly (only
 * -0 becomes +0); a nonzero t is added in double and rounded once.
 */
void	qr_permute_scalar(const struct qr_rotation *rot,
	    enum qr_vector_kind kind, enum qr_scalar scalar, void *data,
	    size_t count, size_t stride);

/*
 * Converts n vectors at p (stride bytes apart) to doubles in x, y, z, and
 * back.  qr_scatter rounds to float, as a cast does, for float types.
 */
void	qr_gather(enum qr_scalar scalar, const unsigned char *p, size_t n,
	    size_t stride, double *x, double *y, double *z);
void	qr_scatter(enum qr_scalar scalar, unsigned char *p, size_t n,
	    size_t stride, const double *x, const double *y, const double *z);

#endif /* !QR_KERNEL_IMPL_H */
