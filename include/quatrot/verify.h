/*
 * The certificate of --verify: each value written compared with the exact
 * rotation of the value read, computed in long double, against the
 * bounds quatrot promises.
 *
 * A value stored as float32 must be within 1 ulp of |p| (the float32 ulp
 * at the vector's magnitude) of the exact result, one stored as double
 * within 3 ulp of |p|, an integer exactly the result.  The magnitude is
 * the largest of |p|, |R p|, and, for a point turned about a pivot c,
 * |c| and |p - c|.  A rotation that quatrot applies as a signed axis
 * permutation must come out exact: its reference is that permutation.
 * "Exact" counts values equal to the reference rounded to their storage.
 */
#ifndef QUATROT_VERIFY_H
#define QUATROT_VERIFY_H

#include <stdint.h>

#include "quatrot/kernel.h"
#include "quatrot/quat.h"

#ifdef __cplusplus
extern "C" {
#endif

enum qr_storage {
	QR_STORE_F32,
	QR_STORE_F64,
	QR_STORE_INTEGER
};

struct qr_verify {
	/* The reference rotation, in long double. */
	long double	m[3][3];
	long double	c[3];		/* the pivot */
	/* What was found. */
	uint64_t	values;		/* components compared */
	uint64_t	exact;		/* equal to the rounded reference */
	uint64_t	over;		/* outside their bound */
	uint64_t	changed;	/* other bytes or structure that differ */
	double		worst_ulp;	/* the largest error, in ulp of |p| */
	/* The first problem, "" if none, for a message after a place. */
	char		problem[200];
};

/*
 * Starts v for the rotation rot about pivot (NULL: the origin): rot says
 * whether quatrot applies it as a permutation, else its quaternion gives
 * the reference matrix.
 */
void	qr_verify_init(struct qr_verify *v, const struct qr_rotation *rot,
	    const struct qr_vec3 *pivot);

/*
 * Compares out, a vector of kind as written, with the rotation of in as
 * read, component i stored as type[i].  Returns 1 if every component is
 * within its bound, else 0, with the first problem described in
 * v->problem, the vector named "WHAT AT" (such as "output byte 120";
 * formatted only then).
 */
int	qr_verify_vector(struct qr_verify *v, enum qr_vector_kind kind,
	    const enum qr_storage type[3], const double in[3],
	    const double out[3], const char *what, uint64_t at);

/*
 * Compares out, a point computed from stored values (a glTF vertex
 * placed in the world), with the exact rotation of in: within tolerance
 * (what its storage allows), and the reference's own error, per
 * component.  Returns 1 if so, else 0 as qr_verify_vector() does.  Its
 * error is counted in float32 ulp of |p|.
 */
int	qr_verify_point(struct qr_verify *v, const double in[3],
	    const double out[3], double tolerance, const char *what,
	    uint64_t at);

/*
 * One component (axis 0, 1 or 2) of such a point: out against the exact
 * ref, within tolerance and the reference's own error; scale is the
 * point's magnitude, for counting the error in float32 ulp of |p|.
 */
int	qr_verify_component(struct qr_verify *v, long double ref, double out,
	    long double tolerance, long double scale, int axis,
	    const char *what, uint64_t at);

/*
 * Records a difference other than a value's (a byte, a count); the first
 * one becomes v->problem if there is none yet.  what is printf-like.
 */
void	qr_verify_changed(struct qr_verify *v, const char *fmt, ...)
	    __attribute__((format(printf, 2, 3)));

/*
 * The exact rotation of p (moved about the pivot when kind is
 * QR_POINTS), for callers that judge by other bounds.
 */
void	qr_verify_reference(const struct qr_verify *v,
	    enum qr_vector_kind kind, const long double p[3],
	    long double out[3]);

/* Whether nothing outside a bound or changed was found. */
int	qr_verify_passed(const struct qr_verify *v);

#ifdef __cplusplus
}
#endif
#endif /* !QUATROT_VERIFY_H */
