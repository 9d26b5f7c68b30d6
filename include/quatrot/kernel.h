/*
 * In-place rotation of strided runs of 3-vectors, and the choice of the
 * SIMD kernel that does it.
 *
 * A rotation is prepared once (qr_rotation_init) from a quaternion and a
 * pivot; the kernels then apply its matrix to every vector.  All arithmetic
 * is double precision, float data included, in one fixed order with no
 * fused multiply-add, so every kernel gives the same bits:
 *
 *	x' = ((m00 x + m01 y) + m02 z) + t0	(and likewise for y', z')
 *
 * where t = pivot - M pivot for points and t = 0 for directions.  Adding
 * t turns every -0 into +0, and float results get + 0.0f after rounding,
 * so a computed -0 is never written.  For finite input every kernel gives the same
 * bits.  Float results are within 1 ulp of |p| of the exact rotation;
 * double results within 3 ulp (plain double arithmetic on a rounded matrix
 * loses up to about 1 ulp each to the matrix, the products and the sums;
 * the tests see at most 2.2).  A rotation whose matrix is a signed axis
 * permutation (quarter-turns, 120 degrees about (1, 1, 1), ...) moves and
 * negates components instead of multiplying them (for directions, and for
 * points when t = 0): the stored bits move, a sign bit flips, and a zero
 * keeps its sign, so a stored -0 moves with its coordinate and four
 * quarter-turns give back the input.  The identity leaves the data
 * untouched, bit for bit.
 */
#ifndef QUATROT_KERNEL_H
#define QUATROT_KERNEL_H

#include <stddef.h>

#include "quatrot/quat.h"
#include "quatrot/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/*
 * A matrix entry within this distance of 0 or +-1, in a matrix all of
 * whose entries are so close, is taken to be exactly that value: the
 * rotation is then a signed axis permutation and is applied exactly.  The
 * distance is a few units in the last place of 1, far below any rotation
 * a user can mean and above the rounding of sqrt(1/2) or of a normalized
 * axis such as (1, 1, 1).
 */
#define QR_SNAP_TOLERANCE	(16 * 2.220446049250313e-16)

struct qr_rotation {
	struct qr_quat	q;	/* unit, w >= 0; exact for permutations */
	struct qr_mat3	r;	/* row-major rotation matrix */
	double		t[3];	/* pivot - R pivot, added to points */
	int		is_identity;
	int		is_permutation;	/* r is a signed axis permutation */
	int		perm[3];	/* out[i] = sign[i] * in[perm[i]] */
	double		sign[3];
};

/*
 * Prepares the rotation by q (normalized here; it need not be unit) about
 * pivot (NULL means the origin).  The matrix is built in long double and
 * snapped to a signed permutation when within QR_SNAP_TOLERANCE of one, in
 * which case out->q is rebuilt from the exact matrix.
 * QR_ERR_DEGENERATE if q is zero or anything is not finite.
 */
qr_status	qr_rotation_init(struct qr_quat q, const struct qr_vec3 *pivot,
		    struct qr_rotation *out);

/* What the vectors of a run are. */
enum qr_vector_kind {
	QR_POINTS,		/* rotated about the pivot */
	QR_DIRECTIONS		/* rotated about the origin, never translated */
};

/* How one component is stored. */
enum qr_scalar {
	QR_F32,			/* float, host byte order */
	QR_F64,			/* double, host byte order */
	QR_F32_SWAPPED,		/* float, the other byte order */
	QR_F64_SWAPPED		/* double, the other byte order */
};

/*
 * Rotates count vectors in place.  Vector i has its three components,
 * each of the given scalar type, packed at data + i * stride; stride is in
 * bytes, at least 3 * sizeof(component), and need not be a multiple of
 * anything.  data need not be aligned.  count may be 0, and data may then
 * be NULL.  Bytes between the vectors are never touched.  Runs of
 * different kinds interleaved in one record (x y z nx ny nz) take one call
 * each, with the same stride.
 */
void	qr_rotate(const struct qr_rotation *rot, enum qr_vector_kind kind,
	    enum qr_scalar scalar, void *data, size_t count, size_t stride);

enum qr_kernel {
	QR_KERNEL_AUTO,		/* the best this CPU runs */
	QR_KERNEL_SCALAR,	/* portable C, the reference */
	QR_KERNEL_SSE2,
	QR_KERNEL_AVX2,
	QR_KERNEL_AVX512,
	QR_KERNEL_COUNT		/* number of values; not a kernel */
};

/* Its name as --kernel spells it: "auto", "scalar", "sse2", ... */
const char	*qr_kernel_name(enum qr_kernel k);
/* The kernel named name, or QR_ERR_USAGE for a name not listed above. */
qr_status	 qr_kernel_from_name(const char *name, enum qr_kernel *out);
/* Nonzero if this build has k and this CPU can run it. */
int		 qr_kernel_available(enum qr_kernel k);
/*
 * Makes k the kernel qr_rotate uses (AUTO: the best available).
 * QR_ERR_UNSUPPORTED if k is not available.  The first qr_rotate call
 * selects AUTO if nothing was selected.  Not thread-safe: select before
 * rotating from several threads.
 */
qr_status	 qr_kernel_select(enum qr_kernel k);
/* The kernel qr_rotate uses now (never AUTO). */
enum qr_kernel	 qr_kernel_active(void);

#ifdef __cplusplus
}
#endif
#endif /* !QUATROT_KERNEL_H */
