/*
 * Quaternion maths for quatrot, in double precision.
 *
 * A quaternion is written in Hamilton form [s, v] = s + xi + yj + zk, with
 * s the scalar part (the member w).  Vectors are struct qr_vec3.  Matrices
 * are 3x3, row-major: m[3 * row + col], acting on column vectors (v' = M v).
 * Angles are radians unless a function says otherwise.
 *
 * Rotations follow the right-hand rule: looking from the tip of the axis
 * back at the origin, a positive angle turns counter-clockwise.  Rotating
 * by a * b rotates by b first, then by a.
 *
 * Functions that cannot fail return their result.  Functions that can fail
 * return a qr_status and write the result through their last parameter,
 * which is left unchanged on failure.  Degenerate input (a zero axis or
 * quaternion, a non-finite component) gives QR_ERR_DEGENERATE, never a
 * silent identity.  No function allocates, prints or keeps state.
 */
#ifndef QUATROT_QUAT_H
#define QUATROT_QUAT_H

#include "quatrot/status.h"

#ifdef __cplusplus
extern "C" {
#endif

struct qr_vec3 {
	double	x, y, z;
};

struct qr_quat {
	double	w;		/* scalar part s */
	double	x, y, z;	/* vector part v */
};

struct qr_mat3 {
	double	m[9];		/* row-major */
};

/* Units of an angle given to the *_units functions. */
enum qr_angle_unit {
	QR_DEGREES,
	QR_RADIANS,
	QR_TURNS
};

/* Construction. */
struct qr_quat	qr_quat_make(double w, double x, double y, double z);
struct qr_quat	qr_quat_identity(void);
/* The real quaternion [s, 0]. */
struct qr_quat	qr_quat_real(double s);
/* The pure quaternion [0, v]. */
struct qr_quat	qr_quat_pure(struct qr_vec3 v);

/* Arithmetic: a + b, a - b, s * q. */
struct qr_quat	qr_quat_add(struct qr_quat a, struct qr_quat b);
struct qr_quat	qr_quat_sub(struct qr_quat a, struct qr_quat b);
struct qr_quat	qr_quat_scale(struct qr_quat q, double s);
/*
 * The Hamilton product a b = [sa sb - a.b, sa b + sb a + a x b].
 * It is not commutative: i j = k but j i = -k.
 */
struct qr_quat	qr_quat_mul(struct qr_quat a, struct qr_quat b);
/* The conjugate q* = [s, -v]. */
struct qr_quat	qr_quat_conj(struct qr_quat q);
/* The four-dimensional dot product sa sb + xa xb + ya yb + za zb. */
double		qr_quat_dot(struct qr_quat a, struct qr_quat b);
/* The norm |q| = sqrt(q q*), computed without overflow or underflow. */
double		qr_quat_norm(struct qr_quat q);

/* q / |q|.  QR_ERR_DEGENERATE if q is zero or not finite. */
qr_status	qr_quat_normalize(struct qr_quat q, struct qr_quat *out);
/* q^-1 = q* / |q|^2.  QR_ERR_DEGENERATE if q is zero or not finite. */
qr_status	qr_quat_inverse(struct qr_quat q, struct qr_quat *out);
/*
 * The angle theta in [0, pi] between a and b seen as four-vectors:
 * cos theta = a.b / (|a| |b|).  QR_ERR_DEGENERATE if either is zero or
 * not finite.  (The rotations a and b differ by 2 min(theta, pi - theta).)
 */
qr_status	qr_quat_angle_between(struct qr_quat a, struct qr_quat b,
		    double *radians);

/*
 * The unit rotor [cos(angle/2), sin(angle/2) axis/|axis|].  The axis need
 * not be unit.  QR_ERR_DEGENERATE if the axis is zero or anything is not
 * finite.
 */
qr_status	qr_quat_from_axis_angle(struct qr_vec3 axis, double radians,
		    struct qr_quat *out);
/*
 * As qr_quat_from_axis_angle, with the angle in the given unit.  Degrees
 * and turns are reduced exactly before sin and cos, so multiples of 90
 * degrees give exact 0, +-1 and +-sqrt(1/2) halves (and 60 degrees an
 * exact 1/2).
 */
qr_status	qr_quat_from_axis_angle_units(struct qr_vec3 axis, double angle,
		    enum qr_angle_unit unit, struct qr_quat *out);
/*
 * The rotation of q as a unit axis and an angle in [0, pi] (the shorter
 * way round; q and -q give the same result).  The identity gives axis
 * (1, 0, 0) and angle 0.  QR_ERR_DEGENERATE if q is zero or not finite.
 */
qr_status	qr_quat_to_axis_angle(struct qr_quat q, struct qr_vec3 *axis,
		    double *radians);

/*
 * Rotates v by q as the literal sandwich q [0, v] q^-1, which does not
 * depend on |q|.  QR_ERR_DEGENERATE if q is zero or anything is not finite.
 */
qr_status	qr_quat_rotate(struct qr_quat q, struct qr_vec3 v,
		    struct qr_vec3 *out);

/*
 * The rotation matrix of q (of q / |q| if q is not unit).
 * QR_ERR_DEGENERATE if q is zero or not finite.
 */
qr_status	qr_quat_to_mat3(struct qr_quat q, struct qr_mat3 *out);
/*
 * The unit quaternion, with w >= 0, of a rotation matrix.  The matrix must
 * be orthonormal with determinant +1 to within tolerance (each entry of
 * M^T M - I and det - 1 at most tolerance in magnitude), else
 * QR_ERR_DEGENERATE.  Robust for every angle, 180 degrees included.
 */
qr_status	qr_mat3_to_quat(const struct qr_mat3 *m, double tolerance,
		    struct qr_quat *out);

/*
 * The rotation of three elemental rotations, scipy's convention: seq is
 * three letters of "xyz" with no two neighbours equal ("xyz", "zxz", ...);
 * lowercase means extrinsic (about the fixed axes, the first angle applied
 * first), uppercase intrinsic (about the moving axes).  Mixed case, other
 * letters or a repeated neighbour give QR_ERR_USAGE; non-finite angles
 * give QR_ERR_DEGENERATE.
 */
qr_status	qr_quat_from_euler(const char *seq, const double angles[3],
		    enum qr_angle_unit unit, struct qr_quat *out);

/*
 * The shortest-arc rotation taking direction from onto direction to.
 * Antiparallel directions give 180 degrees about from x e, where e is the
 * principal axis least aligned with from (ties: x before y before z).
 * QR_ERR_DEGENERATE if either vector is zero or not finite.
 */
qr_status	qr_quat_from_to(struct qr_vec3 from, struct qr_vec3 to,
		    struct qr_quat *out);

/*
 * q^t for a unit-length rotation q: the same axis, t times the angle.
 * q must be unit within 1e-9; q = -1 with a non-integer t has no axis.
 * Either gives QR_ERR_DEGENERATE, as does non-finite input.
 */
qr_status	qr_quat_pow(struct qr_quat q, double t, struct qr_quat *out);
/*
 * Spherical linear interpolation from a (t = 0) to b (t = 1) along the
 * shorter arc (b is negated first when a.b < 0).  a and b must be unit
 * within 1e-9, else QR_ERR_DEGENERATE.
 */
qr_status	qr_quat_slerp(struct qr_quat a, struct qr_quat b, double t,
		    struct qr_quat *out);

/* Vector helpers used with the above. */
double		qr_vec3_dot(struct qr_vec3 a, struct qr_vec3 b);
struct qr_vec3	qr_vec3_cross(struct qr_vec3 a, struct qr_vec3 b);
double		qr_vec3_norm(struct qr_vec3 v);

#ifdef __cplusplus
}
#endif
#endif /* !QUATROT_QUAT_H */
