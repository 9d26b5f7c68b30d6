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
 * widened to double first, the result rounded back to float once, and
 * + 0.0f added to that: a tiny negative result rounds to -0.0f, and -0 is
 * never written.  For float data with t = 0 the kernels may leave out the
 * + t, whose only effect there (-0 to +0) the + 0.0f has as well.
 */
#ifndef QR_KERNEL_IMPL_H
#define QR_KERNEL_IMPL_H

#include <stddef.h>
#include <stdint.h>

#include "quatrot/kernel.h"

/* The map above: a rotation matrix and what is added after it. */
struct qr_affine {
	double	m[9];		/* row-major */
	double	t[3];		/* pivot - R pivot for points, 0 otherwise */
};

/*
 * Layouts no routine takes directly are copied, QR_BLOCK vectors at a
 * time, into a packed host-order scratch buffer, rotated there with the
 * packed routine and copied back.
 */
#define QR_BLOCK	256

/*
 * How far ahead of its loads, in bytes, a loop over a run prefetches.  In
 * memory-sized runs the hardware prefetcher alone leaves the loop waiting;
 * 2 KiB ahead it keeps up with the memory system (measured on the Xeon the
 * kernels were tuned on).
 */
#define QR_PREFETCH	2048

/*
 * Hints that the cache line QR_PREFETCH bytes past p will be read soon.
 * The line may lie past the data, as a prefetch never faults; its address
 * is formed as an integer so that no pointer leaves the data.
 */
static inline void
qr_prefetch_ahead(const void *p)
{
#if defined(__GNUC__)
	__builtin_prefetch((const void *)((uintptr_t)p + QR_PREFETCH));
#else
	(void)p;
#endif
}

/*
 * What an instruction-set kernel provides: routines that rotate the first
 * vectors of a run of host-order floats at stride 12 (doubles at stride
 * 24), in whole blocks of their natural width, and return how many they
 * did; the caller finishes the rest with the scalar reference.  data need
 * not be aligned.  strided_f32, which may be NULL, does the same for
 * host-order floats at any stride; without it such runs go through the
 * packed routine by way of a scratch buffer.
 */
struct qr_kernel_ops {
	size_t	(*packed_f32)(const struct qr_affine *a, void *data,
		    size_t count);
	size_t	(*packed_f64)(const struct qr_affine *a, void *data,
		    size_t count);
	size_t	(*strided_f32)(const struct qr_affine *a, void *data,
		    size_t count, size_t stride);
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
 * multiplication happens, so with t = 0 every value is moved exactly, as
 * bits (a zero keeps its sign, negated or not); a nonzero t is added in
 * double and rounded once.
 */
void	qr_permute_scalar(const struct qr_rotation *rot,
	    enum qr_vector_kind kind, enum qr_scalar scalar, void *data,
	    size_t count, size_t stride);

/*
 * Copies n vectors of the given type at p, stride bytes apart, into buf,
 * packed (3 components a vector) and in host byte order; qr_unpack copies
 * them back.  Only the components are read and written at p.
 */
void	qr_pack(enum qr_scalar scalar, const unsigned char *p, size_t n,
	    size_t stride, unsigned char *buf);
void	qr_unpack(enum qr_scalar scalar, unsigned char *p, size_t n,
	    size_t stride, const unsigned char *buf);

#endif /* !QR_KERNEL_IMPL_H */
