/*
 * Quaternion maths, written literally from the Hamilton form [s, v].
 * See include/quatrot/quat.h for the contract of each function.
 */
#include <math.h>
#include <string.h>

#include "quatrot/quat.h"

#define PI 3.14159265358979323846

static int
vec3_finite(struct qr_vec3 v)
{
	return isfinite(v.x) && isfinite(v.y) && isfinite(v.z);
}

static int
quat_finite(struct qr_quat q)
{
	return isfinite(q.w) && isfinite(q.x) && isfinite(q.y) &&
	    isfinite(q.z);
}

static struct qr_vec3
quat_vector(struct qr_quat q)
{
	struct qr_vec3 v = { q.x, q.y, q.z };

	return v;
}

static struct qr_vec3
vec3_scale(struct qr_vec3 v, double s)
{
	struct qr_vec3 r = { v.x * s, v.y * s, v.z * s };

	return r;
}

double
qr_vec3_dot(struct qr_vec3 a, struct qr_vec3 b)
{
	return a.x * b.x + a.y * b.y + a.z * b.z;
}

struct qr_vec3
qr_vec3_cross(struct qr_vec3 a, struct qr_vec3 b)
{
	struct qr_vec3 r = {
		a.y * b.z - a.z * b.y,
		a.z * b.x - a.x * b.z,
		a.x * b.y - a.y * b.x
	};

	return r;
}

double
qr_vec3_norm(struct qr_vec3 v)
{
	return hypot(hypot(v.x, v.y), v.z);
}

struct qr_quat
qr_quat_make(double w, double x, double y, double z)
{
	struct qr_quat q = { w, x, y, z };

	return q;
}

struct qr_quat
qr_quat_identity(void)
{
	return qr_quat_make(1, 0, 0, 0);
}

struct qr_quat
qr_quat_real(double s)
{
	return qr_quat_make(s, 0, 0, 0);
}

struct qr_quat
qr_quat_pure(struct qr_vec3 v)
{
	return qr_quat_make(0, v.x, v.y, v.z);
}

struct qr_quat
qr_quat_add(struct qr_quat a, struct qr_quat b)
{
	return qr_quat_make(a.w + b.w, a.x + b.x, a.y + b.y, a.z + b.z);
}

struct qr_quat
qr_quat_sub(struct qr_quat a, struct qr_quat b)
{
	return qr_quat_make(a.w - b.w, a.x - b.x, a.y - b.y, a.z - b.z);
}

struct qr_quat
qr_quat_scale(struct qr_quat q, double s)
{
	return qr_quat_make(q.w * s, q.x * s, q.y * s, q.z * s);
}

/* [sa, a][sb, b] = [sa sb - a.b, sa b + sb a + a x b]. */
struct qr_quat
qr_quat_mul(struct qr_quat qa, struct qr_quat qb)
{
	struct qr_vec3 a = quat_vector(qa), b = quat_vector(qb);
	struct qr_vec3 axb = qr_vec3_cross(a, b);

	return qr_quat_make(qa.w * qb.w - qr_vec3_dot(a, b),
	    qa.w * b.x + qb.w * a.x + axb.x,
	    qa.w * b.y + qb.w * a.y + axb.y,
	    qa.w * b.z + qb.w * a.z + axb.z);
}

struct qr_quat
qr_quat_conj(struct qr_quat q)
{
	return qr_quat_make(q.w, -q.x, -q.y, -q.z);
}

double
qr_quat_dot(struct qr_quat a, struct qr_quat b)
{
	return a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
}

double
qr_quat_norm(struct qr_quat q)
{
	return hypot(hypot(q.w, q.x), hypot(q.y, q.z));
}

/*
 * The sum of squares in long double, whose range takes any double's square
 * and whose precision makes q / |q| correctly rounded in nearly all cases
 * (so that (1, 0, 0, 1) normalizes to the double nearest sqrt(1/2)).
 */
static long double
norm_squared_long(struct qr_quat q)
{
	long double w = q.w, x = q.x, y = q.y, z = q.z;

	return w * w + x * x + y * y + z * z;
}

static struct qr_quat
divide_long(struct qr_quat q, long double d)
{
	return qr_quat_make((double)(q.w / d), (double)(q.x / d),
	    (double)(q.y / d), (double)(q.z / d));
}

/* q / |q| (power 1) or q / |q|^2 (power 2), for normalize and inverse. */
static qr_status
divide_by_norm(struct qr_quat q, int power, struct qr_quat *out)
{
	long double n2;

	if (!quat_finite(q))
		return QR_ERR_DEGENERATE;
	n2 = norm_squared_long(q);
	if (n2 == 0)
		return QR_ERR_DEGENERATE;
	*out = divide_long(q, power == 2 ? n2 : sqrtl(n2));
	return QR_OK;
}

qr_status
qr_quat_normalize(struct qr_quat q, struct qr_quat *out)
{
	return divide_by_norm(q, 1, out);
}

/* q^-1 = q* / |q|^2. */
qr_status
qr_quat_inverse(struct qr_quat q, struct qr_quat *out)
{
	return divide_by_norm(qr_quat_conj(q), 2, out);
}

qr_status
qr_quat_angle_between(struct qr_quat a, struct qr_quat b, double *radians)
{
	struct qr_quat ua, ub;
	double c;

	if (qr_quat_normalize(a, &ua) != QR_OK ||
	    qr_quat_normalize(b, &ub) != QR_OK)
		return QR_ERR_DEGENERATE;
	c = qr_quat_dot(ua, ub);
	*radians = acos(c > 1 ? 1 : c < -1 ? -1 : c);
	return QR_OK;
}

/*
 * The rotor [cos_half, sin_half axis / |axis|].  The axis is normalized
 * and scaled in long double, so that an axis such as (1, 0, 1) at 90
 * degrees gives exactly 1/2, not 1/2 + 1 ulp.  QR_ERR_DEGENERATE for a zero
 * or non-finite axis.
 */
static qr_status
rotor(struct qr_vec3 axis, double sin_half, double cos_half,
    struct qr_quat *out)
{
	long double x = axis.x, y = axis.y, z = axis.z, n;

	if (!vec3_finite(axis))
		return QR_ERR_DEGENERATE;
	n = sqrtl(x * x + y * y + z * z);
	if (n == 0)
		return QR_ERR_DEGENERATE;
	n /= sin_half;
	*out = qr_quat_make(cos_half, (double)(x / n + 0.0L),
	    (double)(y / n + 0.0L), (double)(z / n + 0.0L));
	return QR_OK;
}

/* axis / |axis|, divided in long double as in qr_quat_normalize. */
static qr_status
unit_axis(struct qr_vec3 axis, struct qr_vec3 *out)
{
	long double x = axis.x, y = axis.y, z = axis.z, n;

	if (!vec3_finite(axis))
		return QR_ERR_DEGENERATE;
	n = sqrtl(x * x + y * y + z * z);
	if (n == 0)
		return QR_ERR_DEGENERATE;
	out->x = (double)(x / n);
	out->y = (double)(y / n);
	out->z = (double)(z / n);
	return QR_OK;
}

qr_status
qr_quat_from_axis_angle(struct qr_vec3 axis, double radians,
    struct qr_quat *out)
{
	if (!isfinite(radians))
		return QR_ERR_DEGENERATE;
	return rotor(axis, sin(radians / 2), cos(radians / 2), out);
}

/*
 * The sine and cosine of an angle in degrees, exact where the result is
 * 0, +-1/2 or +-1 and correctly signed.  The angle is reduced to
 * [-180, 180] by fmod, which is exact, then to the nearest multiple of 90
 * plus a residue in [-45, 45], also exact; only the residue goes through
 * sin and cos.  Residues of 0 and +-30 and +-45 degrees are tabulated.
 */
static void
sincos_degrees(double degrees, double *s, double *c)
{
	static const double half_root2 = 0.70710678118654752440;
	static const double half_root3 = 0.86602540378443864676;
	double r, rs, rc, t;
	int quadrant;

	r = fmod(degrees, 360);
	if (r > 180)
		r -= 360;
	else if (r < -180)
		r += 360;
	quadrant = (int)lround(r / 90);
	r -= 90.0 * quadrant;
	if (r == 0) {
		rs = 0;
		rc = 1;
	} else if (fabs(r) == 45) {
		rs = copysign(half_root2, r);
		rc = half_root2;
	} else if (fabs(r) == 30) {
		rs = copysign(0.5, r);
		rc = half_root3;
	} else {
		rs = sin(r * (PI / 180));
		rc = cos(r * (PI / 180));
	}
	switch (quadrant & 3) {
	case 0:
		*s = rs;
		*c = rc;
		break;
	case 1:
		*s = rc;
		*c = -rs;
		break;
	case 2:
		*s = -rs;
		*c = -rc;
		break;
	default:
		t = rs;
		*s = -rc;
		*c = t;
		break;
	}
	/* An exact zero is unsigned. */
	*s += 0.0;
	*c += 0.0;
}

/* Half of an angle, in degrees, reduced exactly. */
static double
half_angle_degrees(double angle, enum qr_angle_unit unit)
{
	switch (unit) {
	case QR_TURNS:
		/* A whole number of turns is the identity. */
		return fmod(angle, 2.0) * 180;
	case QR_DEGREES:
	case QR_RADIANS:
		break;
	}
	return fmod(angle, 720.0) / 2;
}

qr_status
qr_quat_from_axis_angle_units(struct qr_vec3 axis, double angle,
    enum qr_angle_unit unit, struct qr_quat *out)
{
	double s, c;

	if (unit == QR_RADIANS)
		return qr_quat_from_axis_angle(axis, angle, out);
	if (!isfinite(angle))
		return QR_ERR_DEGENERATE;
	sincos_degrees(half_angle_degrees(angle, unit), &s, &c);
	return rotor(axis, s, c, out);
}

qr_status
qr_quat_to_axis_angle(struct qr_quat q, struct qr_vec3 *axis,
    double *radians)
{
	struct qr_quat u;
	struct qr_vec3 v;
	double n;

	if (qr_quat_normalize(q, &u) != QR_OK)
		return QR_ERR_DEGENERATE;
	if (u.w < 0)
		u = qr_quat_scale(u, -1);
	v = quat_vector(u);
	n = qr_vec3_norm(v);
	if (n == 0) {
		axis->x = 1;
		axis->y = 0;
		axis->z = 0;
		*radians = 0;
		return QR_OK;
	}
	*axis = vec3_scale(v, 1 / n);
	*radians = 2 * atan2(n, u.w);
	return QR_OK;
}

/* The literal sandwich q [0, v] q^-1. */
qr_status
qr_quat_rotate(struct qr_quat q, struct qr_vec3 v, struct qr_vec3 *out)
{
	struct qr_quat inv, p;

	if (!vec3_finite(v) || qr_quat_inverse(q, &inv) != QR_OK)
		return QR_ERR_DEGENERATE;
	p = qr_quat_mul(qr_quat_mul(q, qr_quat_pure(v)), inv);
	*out = quat_vector(p);
	return QR_OK;
}

qr_status
qr_quat_to_mat3(struct qr_quat q, struct qr_mat3 *out)
{
	struct qr_quat u;
	double w, x, y, z;

	if (qr_quat_normalize(q, &u) != QR_OK)
		return QR_ERR_DEGENERATE;
	w = u.w;
	x = u.x;
	y = u.y;
	z = u.z;
	out->m[0] = 1 - 2 * (y * y + z * z);
	out->m[1] = 2 * (x * y - w * z);
	out->m[2] = 2 * (x * z + w * y);
	out->m[3] = 2 * (x * y + w * z);
	out->m[4] = 1 - 2 * (x * x + z * z);
	out->m[5] = 2 * (y * z - w * x);
	out->m[6] = 2 * (x * z - w * y);
	out->m[7] = 2 * (y * z + w * x);
	out->m[8] = 1 - 2 * (x * x + y * y);
	return QR_OK;
}

static int
mat3_is_rotation(const struct qr_mat3 *r, double tolerance)
{
	const double *m = r->m;
	double det;
	int i, j, k;

	for (i = 0; i < 9; i++)
		if (!isfinite(m[i]))
			return 0;
	/* Columns orthonormal: (M^T M)_ij = delta_ij. */
	for (i = 0; i < 3; i++) {
		for (j = 0; j < 3; j++) {
			double s = 0;

			for (k = 0; k < 3; k++)
				s += m[3 * k + i] * m[3 * k + j];
			if (fabs(s - (i == j)) > tolerance)
				return 0;
		}
	}
	det = m[0] * (m[4] * m[8] - m[5] * m[7]) -
	    m[1] * (m[3] * m[8] - m[5] * m[6]) +
	    m[2] * (m[3] * m[7] - m[4] * m[6]);
	return fabs(det - 1) <= tolerance;
}

/*
 * Shepperd's method: of 4w^2, 4x^2, 4y^2, 4z^2 (each a sum of diagonal
 * entries) take the largest, whose square root is then far from zero, and
 * get the other three components from sums and differences of the
 * off-diagonal entries.  This stays accurate at 180 degrees, where w is 0.
 * It runs in long double, so that exact matrices such as signed axis
 * permutations give correctly rounded components (sqrt(1/2), 1/2).
 */
qr_status
qr_mat3_to_quat(const struct qr_mat3 *r, double tolerance,
    struct qr_quat *out)
{
	long double m[9], t[4], s, q[4];
	int big = 0, i;

	if (!mat3_is_rotation(r, tolerance))
		return QR_ERR_DEGENERATE;
	for (i = 0; i < 9; i++)
		m[i] = r->m[i];
	t[0] = 1 + m[0] + m[4] + m[8];
	t[1] = 1 + m[0] - m[4] - m[8];
	t[2] = 1 - m[0] + m[4] - m[8];
	t[3] = 1 - m[0] - m[4] + m[8];
	for (i = 1; i < 4; i++)
		if (t[i] > t[big])
			big = i;
	s = 2 * sqrtl(t[big]);
	q[big] = s / 4;
	switch (big) {
	case 0:
		q[1] = (m[7] - m[5]) / s;
		q[2] = (m[2] - m[6]) / s;
		q[3] = (m[3] - m[1]) / s;
		break;
	case 1:
		q[0] = (m[7] - m[5]) / s;
		q[2] = (m[1] + m[3]) / s;
		q[3] = (m[2] + m[6]) / s;
		break;
	case 2:
		q[0] = (m[2] - m[6]) / s;
		q[1] = (m[1] + m[3]) / s;
		q[3] = (m[5] + m[7]) / s;
		break;
	default:
		q[0] = (m[3] - m[1]) / s;
		q[1] = (m[2] + m[6]) / s;
		q[2] = (m[5] + m[7]) / s;
		break;
	}
	if (q[0] < 0)
		for (i = 0; i < 4; i++)
			q[i] = -q[i];
	/* A matrix within tolerance of orthonormal needs a final normalize. */
	return qr_quat_normalize(qr_quat_make((double)(q[0] + 0.0L),
	    (double)(q[1] + 0.0L), (double)(q[2] + 0.0L),
	    (double)(q[3] + 0.0L)), out);
}

static struct qr_vec3
principal_axis(int i)
{
	struct qr_vec3 e = { i == 0, i == 1, i == 2 };

	return e;
}

qr_status
qr_quat_from_euler(const char *seq, const double angles[3],
    enum qr_angle_unit unit, struct qr_quat *out)
{
	struct qr_quat q = qr_quat_identity(), step;
	int axes[3], intrinsic, i;

	if (seq == NULL || strlen(seq) != 3)
		return QR_ERR_USAGE;
	intrinsic = seq[0] >= 'X' && seq[0] <= 'Z';
	for (i = 0; i < 3; i++) {
		char base = intrinsic ? 'X' : 'x';

		if (seq[i] < base || seq[i] > base + 2)
			return QR_ERR_USAGE;
		axes[i] = seq[i] - base;
		if (i > 0 && axes[i] == axes[i - 1])
			return QR_ERR_USAGE;
	}
	for (i = 0; i < 3; i++) {
		if (qr_quat_from_axis_angle_units(principal_axis(axes[i]),
		    angles[i], unit, &step) != QR_OK)
			return QR_ERR_DEGENERATE;
		/*
		 * Extrinsic: each new rotation about a fixed axis is applied
		 * after the previous ones, q = q3 q2 q1.  Intrinsic: about
		 * the moving axes, which is the reverse product q1 q2 q3.
		 */
		q = intrinsic ? qr_quat_mul(q, step) : qr_quat_mul(step, q);
	}
	*out = q;
	return QR_OK;
}

qr_status
qr_quat_from_to(struct qr_vec3 from, struct qr_vec3 to, struct qr_quat *out)
{
	struct qr_vec3 a, b, axis;
	double c;

	if (unit_axis(from, &a) != QR_OK || unit_axis(to, &b) != QR_OK)
		return QR_ERR_DEGENERATE;
	c = qr_vec3_dot(a, b);
	if (c <= -1 + 1e-15 && qr_vec3_norm(qr_vec3_cross(a, b)) <= 1e-7) {
		int least = 0, i;
		double m[3] = { fabs(a.x), fabs(a.y), fabs(a.z) };

		for (i = 1; i < 3; i++)
			if (m[i] < m[least])
				least = i;
		axis = qr_vec3_cross(a, principal_axis(least));
		return qr_quat_from_axis_angle_units(axis, 180, QR_DEGREES,
		    out);
	}
	/*
	 * The rotor [1 + a.b, a x b] has twice the half angle's cosine and
	 * sine in proportion, so normalizing it gives the shortest arc.
	 */
	axis = qr_vec3_cross(a, b);
	return qr_quat_normalize(qr_quat_make(1 + c, axis.x, axis.y, axis.z),
	    out);
}

static int
is_unit(struct qr_quat q)
{
	return quat_finite(q) && fabs(qr_quat_norm(q) - 1) <= 1e-9;
}

/* q^t = [cos(t theta), sin(t theta) v] for q = [cos theta, sin theta v]. */
qr_status
qr_quat_pow(struct qr_quat q, double t, struct qr_quat *out)
{
	struct qr_vec3 v;
	double n, theta;

	if (!is_unit(q) || !isfinite(t))
		return QR_ERR_DEGENERATE;
	v = quat_vector(q);
	n = qr_vec3_norm(v);
	if (n == 0) {
		if (q.w > 0)
			*out = qr_quat_identity();
		else if (t == nearbyint(t))
			*out = qr_quat_real(fmod(t, 2) == 0 ? 1 : -1);
		else
			return QR_ERR_DEGENERATE;
		return QR_OK;
	}
	theta = atan2(n, q.w);
	return rotor(v, sin(t * theta), cos(t * theta), out);
}

qr_status
qr_quat_slerp(struct qr_quat a, struct qr_quat b, double t,
    struct qr_quat *out)
{
	struct qr_quat inv, step;

	if (!is_unit(a) || !is_unit(b) || !isfinite(t))
		return QR_ERR_DEGENERATE;
	if (qr_quat_dot(a, b) < 0)
		b = qr_quat_scale(b, -1);
	/* slerp(a, b, t) = a (a^-1 b)^t; a^-1 b has w >= 0 here. */
	inv = qr_quat_conj(a);
	if (qr_quat_pow(qr_quat_mul(inv, b), t, &step) != QR_OK) {
		/* a^-1 b can miss unit length by rounding; renormalize. */
		if (qr_quat_normalize(qr_quat_mul(inv, b), &step) != QR_OK ||
		    qr_quat_pow(step, t, &step) != QR_OK)
			return QR_ERR_DEGENERATE;
	}
	return qr_quat_normalize(qr_quat_mul(a, step), out);
}
