/*
 * Unit tests of the quaternion module (src/core/quat.c) and of rotation
 * preparation (src/core/rotation.c).
 *
 * The first group reproduces the worked examples of the quaternion
 * lecture the project grew from, with its own numbers.  The others check algebraic properties on pseudo-random input
 * and compare with values computed independently: by hand (stated in the
 * comment) or with scipy 1.17.1 (scipy.spatial.transform.Rotation), whose
 * output is pasted here with the call that produced it.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "quatrot/kernel.h"
#include "quatrot/quat.h"

#define SQRT2	1.41421356237309504880
#define SQRT3	1.73205080756887729353
#define PI	3.14159265358979323846

/* Fails the test if |a - b| > eps, printing both. */
#define assert_near(a, b, eps) do {					\
	double a_ = (a), b_ = (b);					\
	if (!(fabs(a_ - b_) <= (eps)))					\
		fail_msg("%s = %.17g, expected %.17g (eps %g)", #a, a_,	\
		    b_, (double)(eps));					\
} while (0)

static void
assert_quat_near(struct qr_quat q, double w, double x, double y, double z,
    double eps)
{
	assert_near(q.w, w, eps);
	assert_near(q.x, x, eps);
	assert_near(q.y, y, eps);
	assert_near(q.z, z, eps);
}

/* q and -q are the same rotation: compare up to that sign. */
static void
assert_same_rotation(struct qr_quat q, struct qr_quat e, double eps)
{
	if (qr_quat_dot(q, e) < 0)
		q = qr_quat_scale(q, -1);
	assert_quat_near(q, e.w, e.x, e.y, e.z, eps);
}

static void
assert_vec_near(struct qr_vec3 v, double x, double y, double z, double eps)
{
	assert_near(v.x, x, eps);
	assert_near(v.y, y, eps);
	assert_near(v.z, z, eps);
}

static struct qr_vec3
vec(double x, double y, double z)
{
	struct qr_vec3 v = { x, y, z };

	return v;
}

static const struct qr_vec3 ex = { 1, 0, 0 }, ey = { 0, 1, 0 },
    ez = { 0, 0, 1 };

/* xorshift64*, so that the property tests see the same numbers each run. */
static uint64_t rng_state = 0x9e3779b97f4a7c15u;

static double
uniform(double lo, double hi)
{
	rng_state ^= rng_state >> 12;
	rng_state ^= rng_state << 25;
	rng_state ^= rng_state >> 27;
	return lo + (hi - lo) * (double)((rng_state * 2685821657736338717u)
	    >> 11) / 9007199254740992.0;
}

static struct qr_quat
random_quat(void)
{
	return qr_quat_make(uniform(-2, 2), uniform(-2, 2), uniform(-2, 2),
	    uniform(-2, 2));
}

static struct qr_quat
random_unit(void)
{
	struct qr_quat u;

	assert_int_equal(qr_quat_normalize(random_quat(), &u), QR_OK);
	return u;
}

static struct qr_vec3
random_vec(void)
{
	return vec(uniform(-3, 3), uniform(-3, 3), uniform(-3, 3));
}

static struct qr_quat
rotor_deg(struct qr_vec3 axis, double degrees)
{
	struct qr_quat q;

	assert_int_equal(qr_quat_from_axis_angle_units(axis, degrees,
	    QR_DEGREES, &q), QR_OK);
	return q;
}

/* --- The lecture's worked examples. --- */

/* ij = k, jk = i, ki = j, ji = -k, kj = -i, ik = -j. */
static void
test_lecture_unit_products(void **state)
{
	struct qr_quat i = qr_quat_make(0, 1, 0, 0), j = qr_quat_make(0, 0, 1,
	    0), k = qr_quat_make(0, 0, 0, 1);

	(void)state;
	assert_quat_near(qr_quat_mul(i, j), 0, 0, 0, 1, 0);
	assert_quat_near(qr_quat_mul(j, k), 0, 1, 0, 0, 0);
	assert_quat_near(qr_quat_mul(k, i), 0, 0, 1, 0, 0);
	assert_quat_near(qr_quat_mul(j, i), 0, 0, 0, -1, 0);
	assert_quat_near(qr_quat_mul(k, j), 0, -1, 0, 0, 0);
	assert_quat_near(qr_quat_mul(i, k), 0, 0, -1, 0, 0);
}

/* i^2 = j^2 = k^2 = ijk = -1. */
static void
test_lecture_squares(void **state)
{
	struct qr_quat i = qr_quat_make(0, 1, 0, 0), j = qr_quat_make(0, 0, 1,
	    0), k = qr_quat_make(0, 0, 0, 1);

	(void)state;
	assert_quat_near(qr_quat_mul(i, i), -1, 0, 0, 0, 0);
	assert_quat_near(qr_quat_mul(j, j), -1, 0, 0, 0, 0);
	assert_quat_near(qr_quat_mul(k, k), -1, 0, 0, 0, 0);
	assert_quat_near(qr_quat_mul(qr_quat_mul(i, j), k), -1, 0, 0, 0, 0);
}

/* |[1, 4i + 4j - 4k]| = 7, normalized (1/7, 4/7, 4/7, -4/7). */
static void
test_lecture_norm(void **state)
{
	struct qr_quat q = qr_quat_make(1, 4, 4, -4), u;

	(void)state;
	assert_near(qr_quat_norm(q), 7, 0);
	assert_int_equal(qr_quat_normalize(q, &u), QR_OK);
	assert_quat_near(u, 1.0 / 7, 4.0 / 7, 4.0 / 7, -4.0 / 7, 1e-16);
	assert_near(qr_quat_norm(u), 1, 2e-16);
}

/* [cos 45, sin 45 k] [0, 2i] = [0, sqrt2 i + sqrt2 j]: 90 degrees in xy. */
static void
test_lecture_rotor_about_k(void **state)
{
	struct qr_quat q = rotor_deg(ez, 90), p = qr_quat_make(0, 2, 0, 0);

	(void)state;
	assert_quat_near(q, SQRT2 / 2, 0, 0, SQRT2 / 2, 0);
	assert_quat_near(qr_quat_mul(q, p), 0, SQRT2, SQRT2, 0, 1e-15);
}

/*
 * The rotor about v = (sqrt2/2) i + (sqrt2/2) k: q p alone gives
 * [-1, sqrt2 i + j], whose vector has length sqrt3, not 2 ("this does not
 * look right"); q^-1 = 1/2 [sqrt2, -i - k] and the sandwich q p q^-1 gives
 * [0, i + sqrt2 j + k], of length 2 again.
 */
static void
test_lecture_sandwich(void **state)
{
	struct qr_quat q = rotor_deg(vec(SQRT2 / 2, 0, SQRT2 / 2), 90);
	struct qr_quat p = qr_quat_make(0, 2, 0, 0), qp, inv, qpq;
	struct qr_vec3 r;

	(void)state;
	assert_quat_near(q, SQRT2 / 2, 0.5, 0, 0.5, 1e-16);
	qp = qr_quat_mul(q, p);
	assert_quat_near(qp, -1, SQRT2, 1, 0, 1e-15);
	assert_near(qr_vec3_norm(vec(qp.x, qp.y, qp.z)), SQRT3, 1e-15);
	assert_int_equal(qr_quat_inverse(q, &inv), QR_OK);
	assert_quat_near(inv, SQRT2 / 2, -0.5, 0, -0.5, 1e-16);
	qpq = qr_quat_mul(qp, inv);
	assert_quat_near(qpq, 0, 1, SQRT2, 1, 1e-15);
	assert_near(qr_quat_norm(qpq), 2, 1e-15);
	assert_int_equal(qr_quat_rotate(q, vec(2, 0, 0), &r), QR_OK);
	assert_vec_near(r, 1, SQRT2, 1, 1e-15);
}

/* --- Algebraic properties, on pseudo-random quaternions. --- */

static void
test_product_norm_and_conjugate(void **state)
{
	int n;

	(void)state;
	for (n = 0; n < 1000; n++) {
		struct qr_quat a = random_quat(), b = random_quat();
		struct qr_quat ab = qr_quat_mul(a, b);
		struct qr_quat lhs = qr_quat_conj(ab);
		struct qr_quat rhs = qr_quat_mul(qr_quat_conj(b),
		    qr_quat_conj(a));

		/* |ab| = |a||b|. */
		assert_near(qr_quat_norm(ab), qr_quat_norm(a) * qr_quat_norm(b),
		    1e-14 * qr_quat_norm(ab));
		/* (ab)* = b* a*. */
		assert_quat_near(lhs, rhs.w, rhs.x, rhs.y, rhs.z, 1e-14);
	}
}

static void
test_inverse(void **state)
{
	int n;

	(void)state;
	for (n = 0; n < 1000; n++) {
		struct qr_quat q = random_quat(), inv;

		assert_int_equal(qr_quat_inverse(q, &inv), QR_OK);
		assert_quat_near(qr_quat_mul(q, inv), 1, 0, 0, 0, 1e-15);
		assert_quat_near(qr_quat_mul(inv, q), 1, 0, 0, 0, 1e-15);
	}
	/* Large and small norms do not overflow or underflow. */
	{
		struct qr_quat inv;

		assert_int_equal(qr_quat_inverse(qr_quat_make(1e200, 0, 0, 0),
		    &inv), QR_OK);
		assert_near(inv.w, 1e-200, 1e-215);
		assert_int_equal(qr_quat_inverse(qr_quat_make(0, 1e-200, 0, 0),
		    &inv), QR_OK);
		assert_near(inv.x, -1e200, 1e185);
	}
}

static void
test_arithmetic(void **state)
{
	struct qr_quat a = qr_quat_make(1, 2, 3, 4), b = qr_quat_make(-5, 6,
	    0.5, 2);

	(void)state;
	assert_quat_near(qr_quat_add(a, b), -4, 8, 3.5, 6, 0);
	assert_quat_near(qr_quat_sub(a, b), 6, -4, 2.5, 2, 0);
	assert_quat_near(qr_quat_scale(a, -2), -2, -4, -6, -8, 0);
	assert_quat_near(qr_quat_conj(a), 1, -2, -3, -4, 0);
	/* By hand: -5 + 12 + 1.5 + 8. */
	assert_near(qr_quat_dot(a, b), 16.5, 0);
	/*
	 * By hand from [sa sb - a.b, sa b + sb a + a x b]: a.b = 12 + 1.5 + 8
	 * = 21.5; a x b = (3*2 - 4*0.5, 4*6 - 2*2, 2*0.5 - 3*6) = (4, 20,
	 * -17); sa b + sb a = (6, 0.5, 2) - 5 (2, 3, 4) = (-4, -14.5, -18).
	 */
	assert_quat_near(qr_quat_mul(a, b), -26.5, 0, 5.5, -35, 0);
	assert_quat_near(qr_quat_real(3), 3, 0, 0, 0, 0);
	assert_quat_near(qr_quat_pure(vec(1, 2, 3)), 0, 1, 2, 3, 0);
	assert_quat_near(qr_quat_identity(), 1, 0, 0, 0, 0);
}

/* q and -q rotate identically; |q| does not matter to the sandwich. */
static void
test_sign_and_scale_invariance(void **state)
{
	int n;

	(void)state;
	for (n = 0; n < 1000; n++) {
		struct qr_quat q = random_quat();
		struct qr_vec3 p = random_vec(), a, b, c;

		assert_int_equal(qr_quat_rotate(q, p, &a), QR_OK);
		assert_int_equal(qr_quat_rotate(qr_quat_scale(q, -1), p, &b),
		    QR_OK);
		assert_int_equal(qr_quat_rotate(qr_quat_scale(q, 37.5), p, &c),
		    QR_OK);
		assert_vec_near(b, a.x, a.y, a.z, 1e-14);
		assert_vec_near(c, a.x, a.y, a.z, 1e-14);
		/* A rotation keeps lengths. */
		assert_near(qr_vec3_norm(a), qr_vec3_norm(p), 1e-14);
	}
}

/* Rotating by a b is rotating by b, then by a. */
static void
test_composition_order(void **state)
{
	struct qr_quat a = rotor_deg(ez, 90), b = rotor_deg(ex, 90);
	struct qr_vec3 r;
	int n;

	(void)state;
	/* By hand: x 90 takes y to z; then z 90 leaves z. */
	assert_int_equal(qr_quat_rotate(qr_quat_mul(a, b), ey, &r), QR_OK);
	assert_vec_near(r, 0, 0, 1, 1e-15);
	/* The other order: z 90 takes y to -x; then x 90 leaves -x. */
	assert_int_equal(qr_quat_rotate(qr_quat_mul(b, a), ey, &r), QR_OK);
	assert_vec_near(r, -1, 0, 0, 1e-15);
	for (n = 0; n < 500; n++) {
		struct qr_quat qa = random_quat(), qb = random_quat();
		struct qr_vec3 p = random_vec(), step, two, one;

		assert_int_equal(qr_quat_rotate(qb, p, &step), QR_OK);
		assert_int_equal(qr_quat_rotate(qa, step, &two), QR_OK);
		assert_int_equal(qr_quat_rotate(qr_quat_mul(qa, qb), p, &one),
		    QR_OK);
		assert_vec_near(one, two.x, two.y, two.z, 1e-13);
	}
}

/*
 * The rotation matrix of a unit quaternion, written out here from the
 * sandwich q [0, e_k] q* on each basis vector (Vince, ch. 7), so that it
 * does not come from the module under test.
 */
static void
matrix_of(struct qr_quat q, double m[9])
{
	double n = sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
	double w = q.w / n, x = q.x / n, y = q.y / n, z = q.z / n;

	m[0] = 1 - 2 * (y * y + z * z);
	m[1] = 2 * (x * y - w * z);
	m[2] = 2 * (x * z + w * y);
	m[3] = 2 * (x * y + w * z);
	m[4] = 1 - 2 * (x * x + z * z);
	m[5] = 2 * (y * z - w * x);
	m[6] = 2 * (x * z - w * y);
	m[7] = 2 * (y * z + w * x);
	m[8] = 1 - 2 * (x * x + y * y);
}

/* The largest entry of |a - b| for 3x3 matrices. */
static double
matrix_distance(const double a[9], const double b[9])
{
	double d = 0;
	int i;

	for (i = 0; i < 9; i++)
		if (fabs(a[i] - b[i]) > d)
			d = fabs(a[i] - b[i]);
	return d;
}

static void
matrix_product(const double a[9], const double b[9], double out[9])
{
	int r, c;

	for (r = 0; r < 3; r++)
		for (c = 0; c < 3; c++)
			out[3 * r + c] = a[3 * r] * b[c] +
			    a[3 * r + 1] * b[3 + c] + a[3 * r + 2] * b[6 + c];
}

/*
 * The product order, on random pairs that do not commute: the matrix of
 * a b is the matrix product M(a) M(b), and it is far from M(b) M(a); a b
 * itself equals the product written out component by component from the
 * lecture's table (ij = k, jk = i, ki = j, ji = -k, kj = -i, ik = -j).
 * |ab| = |a||b| and the composition loop above hold for b a as well;
 * these do not.
 */
static void
test_product_order(void **state)
{
	int n, distinct = 0;

	(void)state;
	for (n = 0; n < 500; n++) {
		struct qr_quat a = random_unit(), b = random_unit();
		struct qr_quat ab = qr_quat_mul(a, b);
		double ma[9], mb[9], mab[9], mamb[9], mbma[9];
		/* Expanded by hand from the table, term by term. */
		double w = a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z;
		double x = a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y;
		double y = a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x;
		double z = a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w;

		assert_quat_near(ab, w, x, y, z, 1e-15);
		matrix_of(a, ma);
		matrix_of(b, mb);
		matrix_of(ab, mab);
		matrix_product(ma, mb, mamb);
		matrix_product(mb, ma, mbma);
		if (matrix_distance(mamb, mbma) < 1e-3)
			continue;
		distinct++;
		if (matrix_distance(mab, mamb) > 1e-14)
			fail_msg("pair %d: M(ab) differs from M(a) M(b) by %g",
			    n, matrix_distance(mab, mamb));
	}
	/* Random rotations almost never commute. */
	assert_true(distinct > 450);
}

/*
 * The sandwich against Rodrigues' formula, computed here from the axis
 * and angle: v cos t + (u x v) sin t + u (u . v)(1 - cos t).  A sandwich
 * taken the wrong way round (q^-1 p q) rotates by -t and fails.
 */
static void
test_rotate_rodrigues(void **state)
{
	int n;

	(void)state;
	for (n = 0; n < 500; n++) {
		struct qr_vec3 axis = random_vec(), v = random_vec(), r;
		double t = uniform(-PI, PI), len, ux, uy, uz, d, c, s;
		struct qr_quat q;

		len = sqrt(axis.x * axis.x + axis.y * axis.y + axis.z *
		    axis.z);
		ux = axis.x / len;
		uy = axis.y / len;
		uz = axis.z / len;
		d = ux * v.x + uy * v.y + uz * v.z;
		c = cos(t);
		s = sin(t);
		assert_int_equal(qr_quat_from_axis_angle(axis, t, &q), QR_OK);
		assert_int_equal(qr_quat_rotate(q, v, &r), QR_OK);
		assert_vec_near(r,
		    v.x * c + (uy * v.z - uz * v.y) * s + ux * d * (1 - c),
		    v.y * c + (uz * v.x - ux * v.z) * s + uy * d * (1 - c),
		    v.z * c + (ux * v.y - uy * v.x) * s + uz * d * (1 - c),
		    1e-14);
	}
}

/* --- Axis-angle, against scipy and exact values. --- */

/*
 * Expected values from scipy 1.17.1:
 * Rotation.from_rotvec(radians(angle) * axis / |axis|).as_quat(), reordered
 * scalar first; and .apply([0.3, -1.7, 2.5]).
 */
static void
test_axis_angle_scipy(void **state)
{
	struct qr_quat q;
	struct qr_vec3 r;

	(void)state;
	q = rotor_deg(vec(1, 2, 3), 37);
	assert_quat_near(q, 0.94832365520619932, 0.084803236535420032,
	    0.16960647307084006, 0.25440970960626008, 2e-16);
	assert_int_equal(qr_quat_rotate(q, vec(0.3, -1.7, 2.5), &r), QR_OK);
	assert_vec_near(r, 1.9273791235113786, -1.4884553307499409,
	    1.8165105126628345, 1e-15);
	/*
	 * scipy's q is scalar-negative here; the same rotation.  scipy turns
	 * -250 degrees into radians before cos, which costs it a few ulp:
	 * cos(125 degrees) = -0.57357643635104609611 (to 20 digits, from
	 * cos 55 degrees), where scipy has ...4660.  Hence 1e-15.
	 */
	q = rotor_deg(vec(-2, 0.5, 1), -250);
	assert_same_rotation(q, qr_quat_make(-0.5735764363510466,
	    0.71501452354897554, -0.17875363088724389, -0.35750726177448777),
	    1e-15);
	assert_near(fabs(q.w), 0.57357643635104609611, 1.2e-16);
	/*
	 * scipy's .apply() gives (0.5704265726235983, 2.8892483144754544,
	 * 0.74622898800946924), off by 3.4e-15 through that rotor error.
	 * The expected values are from mpmath 1.3 at 40 digits instead.
	 */
	assert_int_equal(qr_quat_rotate(q, vec(0.3, -1.7, 2.5), &r), QR_OK);
	assert_vec_near(r, 0.57042657262359696125, 2.8892483144754562260,
	    0.74622898800946580950, 1e-15);
	/* Radians give the same rotor: 37 degrees = 37 pi / 180. */
	assert_int_equal(qr_quat_from_axis_angle(vec(1, 2, 3), 37 * PI / 180,
	    &q), QR_OK);
	assert_quat_near(q, 0.94832365520619932, 0.084803236535420032,
	    0.16960647307084006, 0.25440970960626008, 2e-16);
}

/*
 * Degrees are reduced exactly: where scipy gives 0.70710678118654746 and
 * 2.2e-16 for 90 degrees about z, these are exact.
 */
static void
test_axis_angle_exact_degrees(void **state)
{
	struct qr_quat q;
	const double h = 0.70710678118654752440;

	(void)state;
	q = rotor_deg(ez, 90);
	assert_true(q.w == h && q.z == h && q.x == 0 && q.y == 0);
	q = rotor_deg(ez, -90);
	assert_true(q.w == h && q.z == -h);
	q = rotor_deg(ex, 180);
	assert_true(q.w == 0 && q.x == 1 && !signbit(q.w));
	q = rotor_deg(ey, 360);
	assert_true(q.w == -1 && q.y == 0 && !signbit(q.y));
	q = rotor_deg(ey, 720);
	assert_true(q.w == 1 && q.y == 0);
	q = rotor_deg(ez, 270);
	assert_true(q.w == -h && q.z == h);
	/* 1000080 = 11112 * 90: still exact. */
	q = rotor_deg(ez, 1000080);
	assert_true(q.w == 1 && q.z == 0);
	q = rotor_deg(ez, 120);
	assert_true(q.w == 0.5);
	q = rotor_deg(ez, 60);
	assert_true(q.z == 0.5);
	assert_int_equal(qr_quat_from_axis_angle_units(ez, 0.25, QR_TURNS,
	    &q), QR_OK);
	assert_true(q.w == h && q.z == h);
	assert_int_equal(qr_quat_from_axis_angle_units(ez, 3, QR_TURNS, &q),
	    QR_OK);
	assert_true(q.w == -1 && q.z == 0);
	/* A residue that needs sin: 100 = 90 + 10 degrees, half 50. */
	q = rotor_deg(ez, 100);
	assert_near(q.w, cos(50 * PI / 180), 2e-16);
	assert_near(q.z, sin(50 * PI / 180), 2e-16);
}

static void
test_to_axis_angle(void **state)
{
	struct qr_vec3 axis;
	double a;

	(void)state;
	assert_int_equal(qr_quat_to_axis_angle(rotor_deg(vec(0, 0, 3), 90),
	    &axis, &a), QR_OK);
	assert_vec_near(axis, 0, 0, 1, 0);
	assert_near(a, PI / 2, 1e-15);
	/* -q is the same rotation. */
	assert_int_equal(qr_quat_to_axis_angle(qr_quat_scale(rotor_deg(
	    vec(1, 2, 3), 37), -1), &axis, &a), QR_OK);
	assert_vec_near(axis, 1 / sqrt(14), 2 / sqrt(14), 3 / sqrt(14), 1e-15);
	assert_near(a, 37 * PI / 180, 1e-15);
	/* The identity: axis x, angle 0. */
	assert_int_equal(qr_quat_to_axis_angle(qr_quat_real(5), &axis, &a),
	    QR_OK);
	assert_vec_near(axis, 1, 0, 0, 0);
	assert_near(a, 0, 0);
	/* 250 degrees is 110 the other way. */
	assert_int_equal(qr_quat_to_axis_angle(rotor_deg(ez, 250), &axis, &a),
	    QR_OK);
	assert_vec_near(axis, 0, 0, -1, 1e-15);
	assert_near(a, 110 * PI / 180, 1e-15);
}

/* --- Matrices. --- */

/*
 * Expected matrix from scipy 1.17.1:
 * Rotation.from_rotvec(radians(37) * (1, 2, 3) / sqrt(14)).as_matrix().
 */
static void
test_matrix_scipy(void **state)
{
	static const double expected[9] = {
		0.81301868790105769, -0.45375913575998295, 0.36483319453963614,
		0.51129184717504217, 0.85616822146235205, -0.074542763366582082,
		-0.27853412741704731, 0.24714089761175964, 0.92808411073117603
	};
	struct qr_mat3 m;
	struct qr_quat q;
	int i;

	(void)state;
	assert_int_equal(qr_quat_to_mat3(rotor_deg(vec(1, 2, 3), 37), &m),
	    QR_OK);
	for (i = 0; i < 9; i++)
		assert_near(m.m[i], expected[i], 1e-15);
	memcpy(m.m, expected, sizeof(expected));
	assert_int_equal(qr_mat3_to_quat(&m, 1e-12, &q), QR_OK);
	assert_quat_near(q, 0.94832365520619932, 0.084803236535420032,
	    0.16960647307084006, 0.25440970960626008, 1e-15);
}

/* Round trips, with angles near and at 180 degrees about many axes. */
static void
test_matrix_round_trip(void **state)
{
	static const double angles[] = { 0, 1e-9, 90, 179.999999, 180, 37 };
	static const struct qr_vec3 axes[] = {
		{ 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, { 1, 1, 0 },
		{ 1, -1, 1 }, { -0.2, 0.1, 3 }
	};
	size_t i, j;
	int n;

	(void)state;
	for (i = 0; i < sizeof(angles) / sizeof(angles[0]); i++) {
		for (j = 0; j < sizeof(axes) / sizeof(axes[0]); j++) {
			struct qr_quat q = rotor_deg(axes[j], angles[i]), back;
			struct qr_mat3 m;

			assert_int_equal(qr_quat_to_mat3(q, &m), QR_OK);
			assert_int_equal(qr_mat3_to_quat(&m, 1e-12, &back),
			    QR_OK);
			assert_true(back.w >= 0);
			assert_same_rotation(back, q, 1e-15);
		}
	}
	for (n = 0; n < 1000; n++) {
		struct qr_quat q = random_unit(), back;
		struct qr_mat3 m;
		struct qr_vec3 p = random_vec(), viaq;

		assert_int_equal(qr_quat_to_mat3(q, &m), QR_OK);
		assert_int_equal(qr_quat_rotate(q, p, &viaq), QR_OK);
		assert_near(m.m[0] * p.x + m.m[1] * p.y + m.m[2] * p.z, viaq.x,
		    1e-14);
		assert_near(m.m[3] * p.x + m.m[4] * p.y + m.m[5] * p.z, viaq.y,
		    1e-14);
		assert_near(m.m[6] * p.x + m.m[7] * p.y + m.m[8] * p.z, viaq.z,
		    1e-14);
		assert_int_equal(qr_mat3_to_quat(&m, 1e-12, &back), QR_OK);
		assert_same_rotation(back, q, 1e-15);
	}
}

static void
test_matrix_not_rotation(void **state)
{
	struct qr_mat3 reflect = { { -1, 0, 0, 0, 1, 0, 0, 0, 1 } };
	struct qr_mat3 scaled = { { 2, 0, 0, 0, 2, 0, 0, 0, 2 } };
	struct qr_mat3 sheared = { { 1, 0.001, 0, 0, 1, 0, 0, 0, 1 } };
	struct qr_mat3 nan = { { NAN, 0, 0, 0, 1, 0, 0, 0, 1 } };
	struct qr_mat3 near = { { 1, 1e-8, 0, -1e-8, 1, 0, 0, 0, 1 } };
	struct qr_quat q = qr_quat_make(9, 9, 9, 9);

	(void)state;
	assert_int_equal(qr_mat3_to_quat(&reflect, 1e-6, &q),
	    QR_ERR_DEGENERATE);
	assert_int_equal(qr_mat3_to_quat(&scaled, 1e-6, &q), QR_ERR_DEGENERATE);
	assert_int_equal(qr_mat3_to_quat(&sheared, 1e-6, &q),
	    QR_ERR_DEGENERATE);
	assert_int_equal(qr_mat3_to_quat(&nan, 1e-6, &q), QR_ERR_DEGENERATE);
	/* The output is left alone on failure. */
	assert_quat_near(q, 9, 9, 9, 9, 0);
	assert_int_equal(qr_mat3_to_quat(&near, 1e-6, &q), QR_OK);
}

/* --- Euler angles, against scipy. --- */

/*
 * scipy 1.17.1: Rotation.from_euler(seq, [30, 45, 60], degrees=True)
 * .as_quat(), reordered scalar first.
 */
static const struct {
	const char	*seq;
	double		 q[4];
} euler_scipy[] = {
	{ "xyz", { 0.82236317190599939, 0.022260026714733816, 0.43967973954090955, 0.36042340565035591 } },
	{ "xzy", { 0.72331741136471184, 0.39190383732911988, 0.53197569518216681, 0.20056212114657512 } },
	{ "yxz", { 0.72331741136471184, 0.20056212114657512, 0.39190383732911988, 0.53197569518216681 } },
	{ "yzx", { 0.82236317190599939, 0.36042340565035591, 0.022260026714733816, 0.43967973954090955 } },
	{ "zxy", { 0.82236317190599939, 0.43967973954090955, 0.36042340565035591, 0.022260026714733816 } },
	{ "zyx", { 0.72331741136471184, 0.53197569518216681, 0.20056212114657512, 0.39190383732911988 } },
	{ "xyx", { 0.6532814824381884, 0.65328148243818818, 0.36964381061438611, 0.099045760541287595 } },
	{ "xzx", { 0.6532814824381884, 0.65328148243818818, -0.099045760541287595, 0.36964381061438611 } },
	{ "yxy", { 0.6532814824381884, 0.36964381061438611, 0.65328148243818818, -0.099045760541287595 } },
	{ "yzy", { 0.6532814824381884, 0.099045760541287595, 0.65328148243818818, 0.36964381061438611 } },
	{ "zxz", { 0.6532814824381884, 0.36964381061438611, 0.099045760541287595, 0.65328148243818818 } },
	{ "zyz", { 0.6532814824381884, -0.099045760541287595, 0.36964381061438611, 0.65328148243818818 } },
	{ "XYZ", { 0.72331741136471184, 0.39190383732911988, 0.20056212114657512, 0.53197569518216681 } },
	{ "XZY", { 0.82236317190599939, 0.022260026714733816, 0.36042340565035591, 0.43967973954090955 } },
	{ "YXZ", { 0.82236317190599939, 0.43967973954090955, 0.022260026714733816, 0.36042340565035591 } },
	{ "YZX", { 0.72331741136471184, 0.53197569518216681, 0.39190383732911988, 0.20056212114657512 } },
	{ "ZXY", { 0.72331741136471184, 0.20056212114657512, 0.53197569518216681, 0.39190383732911988 } },
	{ "ZYX", { 0.82236317190599939, 0.36042340565035591, 0.43967973954090955, 0.022260026714733816 } },
	{ "XYX", { 0.6532814824381884, 0.65328148243818818, 0.36964381061438611, -0.099045760541287595 } },
	{ "XZX", { 0.6532814824381884, 0.65328148243818818, 0.099045760541287595, 0.36964381061438611 } },
	{ "YXY", { 0.6532814824381884, 0.36964381061438611, 0.65328148243818818, 0.099045760541287595 } },
	{ "YZY", { 0.6532814824381884, -0.099045760541287595, 0.65328148243818818, 0.36964381061438611 } },
	{ "ZXZ", { 0.6532814824381884, 0.36964381061438611, -0.099045760541287595, 0.65328148243818818 } },
	{ "ZYZ", { 0.6532814824381884, 0.099045760541287595, 0.36964381061438611, 0.65328148243818818 } },
};

static void
test_euler_scipy(void **state)
{
	static const double angles[3] = { 30, 45, 60 };
	static const double radians[3] = { PI / 6, PI / 4, PI / 3 };
	size_t i;

	(void)state;
	for (i = 0; i < sizeof(euler_scipy) / sizeof(euler_scipy[0]); i++) {
		const double *e = euler_scipy[i].q;
		struct qr_quat q;

		assert_int_equal(qr_quat_from_euler(euler_scipy[i].seq, angles,
		    QR_DEGREES, &q), QR_OK);
		assert_same_rotation(q, qr_quat_make(e[0], e[1], e[2], e[3]),
		    3e-16);
		assert_int_equal(qr_quat_from_euler(euler_scipy[i].seq,
		    radians, QR_RADIANS, &q), QR_OK);
		assert_same_rotation(q, qr_quat_make(e[0], e[1], e[2], e[3]),
		    1e-15);
	}
}

static void
test_euler_bad_sequences(void **state)
{
	static const char *const bad[] = {
		"xxy", "xyy", "xYz", "abc", "xy", "xyzx", "", "XXY", "xy1"
	};
	static const double a[3] = { 1, 2, 3 }, nan3[3] = { 1, NAN, 3 };
	struct qr_quat q;
	size_t i;

	(void)state;
	for (i = 0; i < sizeof(bad) / sizeof(bad[0]); i++)
		assert_int_equal(qr_quat_from_euler(bad[i], a, QR_DEGREES, &q),
		    QR_ERR_USAGE);
	assert_int_equal(qr_quat_from_euler(NULL, a, QR_DEGREES, &q),
	    QR_ERR_USAGE);
	assert_int_equal(qr_quat_from_euler("xyz", nan3, QR_DEGREES, &q),
	    QR_ERR_DEGENERATE);
}

/* --- Shortest arc. --- */

static void
test_from_to(void **state)
{
	const double h = 0.70710678118654752440;
	struct qr_quat q;
	struct qr_vec3 r;
	int n;

	(void)state;
	/* Z-up to Y-up is -90 degrees about x (by hand). */
	assert_int_equal(qr_quat_from_to(ez, ey, &q), QR_OK);
	assert_quat_near(q, h, -h, 0, 0, 1e-16);
	/* Antiparallel: x's least aligned axis is y (tie y, z): about z. */
	assert_int_equal(qr_quat_from_to(ex, vec(-2, 0, 0), &q), QR_OK);
	assert_quat_near(q, 0, 0, 0, 1, 0);
	/* z's least aligned axis is x (tie x, y): z x x = y. */
	assert_int_equal(qr_quat_from_to(ez, vec(0, 0, -1), &q), QR_OK);
	assert_quat_near(q, 0, 0, 1, 0, 0);
	/* (1,1,1): all tie, x wins: (1,1,1) x (1,0,0) = (0,1,-1). */
	assert_int_equal(qr_quat_from_to(vec(1, 1, 1), vec(-1, -1, -1), &q),
	    QR_OK);
	assert_quat_near(q, 0, 0, h, -h, 1e-16);
	/* Parallel: the identity. */
	assert_int_equal(qr_quat_from_to(vec(0, 3, 0), ey, &q), QR_OK);
	assert_quat_near(q, 1, 0, 0, 0, 0);
	for (n = 0; n < 1000; n++) {
		struct qr_vec3 a = random_vec(), b = random_vec();
		double na = qr_vec3_norm(a), nb = qr_vec3_norm(b), angle;
		struct qr_vec3 axis;

		assert_int_equal(qr_quat_from_to(a, b, &q), QR_OK);
		assert_int_equal(qr_quat_rotate(q, a, &r), QR_OK);
		assert_vec_near(r, b.x * na / nb, b.y * na / nb, b.z * na / nb,
		    1e-13);
		/* The shortest arc turns by the angle between a and b. */
		assert_int_equal(qr_quat_to_axis_angle(q, &axis, &angle),
		    QR_OK);
		assert_near(angle, acos(qr_vec3_dot(a, b) / (na * nb)), 1e-7);
		assert_near(qr_vec3_dot(axis, a), 0, 1e-12);
	}
	assert_int_equal(qr_quat_from_to(vec(0, 0, 0), ey, &q),
	    QR_ERR_DEGENERATE);
	assert_int_equal(qr_quat_from_to(ey, vec(INFINITY, 0, 0), &q),
	    QR_ERR_DEGENERATE);
}

/* --- Slerp, power, angle between. --- */

static void
test_pow_and_slerp(void **state)
{
	struct qr_quat z90 = rotor_deg(ez, 90), q;
	int n;

	(void)state;
	assert_int_equal(qr_quat_pow(z90, 1.0 / 3, &q), QR_OK);
	assert_same_rotation(q, rotor_deg(ez, 30), 1e-15);
	assert_int_equal(qr_quat_pow(z90, 2, &q), QR_OK);
	assert_same_rotation(q, rotor_deg(ez, 180), 1e-15);
	assert_int_equal(qr_quat_pow(z90, 0, &q), QR_OK);
	assert_quat_near(q, 1, 0, 0, 0, 0);
	assert_int_equal(qr_quat_pow(z90, -1, &q), QR_OK);
	assert_same_rotation(q, rotor_deg(ez, -90), 1e-15);
	assert_int_equal(qr_quat_pow(qr_quat_real(-1), 0.5, &q),
	    QR_ERR_DEGENERATE);
	assert_int_equal(qr_quat_pow(qr_quat_make(2, 0, 0, 0), 0.5, &q),
	    QR_ERR_DEGENERATE);

	assert_int_equal(qr_quat_slerp(qr_quat_identity(), z90, 0.5, &q),
	    QR_OK);
	assert_same_rotation(q, rotor_deg(ez, 45), 1e-15);
	assert_int_equal(qr_quat_slerp(qr_quat_identity(), z90, 0, &q), QR_OK);
	assert_quat_near(q, 1, 0, 0, 0, 1e-16);
	/* Within an ulp: the end points go through sin and cos too. */
	assert_int_equal(qr_quat_slerp(qr_quat_identity(), z90, 1, &q), QR_OK);
	assert_same_rotation(q, z90, 2.3e-16);
	/* The shorter arc: -z90 is the same rotation, the same halfway. */
	assert_int_equal(qr_quat_slerp(qr_quat_identity(),
	    qr_quat_scale(z90, -1), 0.5, &q), QR_OK);
	assert_same_rotation(q, rotor_deg(ez, 45), 1e-15);
	/* slerp(a, b, t) turns at a constant rate: angle(a, .) = t angle(a, b). */
	for (n = 0; n < 500; n++) {
		struct qr_quat a = random_unit(), b = random_unit();
		double t = uniform(0, 1), whole, part;

		if (qr_quat_dot(a, b) < 0)
			b = qr_quat_scale(b, -1);
		assert_int_equal(qr_quat_slerp(a, b, t, &q), QR_OK);
		assert_int_equal(qr_quat_angle_between(a, b, &whole), QR_OK);
		assert_int_equal(qr_quat_angle_between(a, q, &part), QR_OK);
		assert_near(part, t * whole, 1e-7);
		assert_near(qr_quat_norm(q), 1, 1e-15);
	}
}

static void
test_angle_between(void **state)
{
	double a;

	(void)state;
	/* cos theta = cos 45 degrees: the four-vector angle is half the turn. */
	assert_int_equal(qr_quat_angle_between(qr_quat_identity(),
	    rotor_deg(ez, 90), &a), QR_OK);
	assert_near(a, PI / 4, 1e-15);
	/* By hand: [1,0,0,0] and [0,1,0,0] are orthogonal. */
	assert_int_equal(qr_quat_angle_between(qr_quat_real(2),
	    qr_quat_make(0, 3, 0, 0), &a), QR_OK);
	assert_near(a, PI / 2, 1e-15);
	assert_int_equal(qr_quat_angle_between(qr_quat_real(2),
	    qr_quat_real(-1), &a), QR_OK);
	assert_near(a, PI, 1e-15);
	assert_int_equal(qr_quat_angle_between(qr_quat_real(0),
	    qr_quat_real(1), &a), QR_ERR_DEGENERATE);
}

/* --- Degenerate input is an error, never a silent identity. --- */

static void
test_degenerate(void **state)
{
	struct qr_quat q = qr_quat_make(7, 7, 7, 7);
	struct qr_vec3 v = vec(7, 7, 7);
	struct qr_mat3 m;
	struct qr_rotation rot;

	(void)state;
	assert_int_equal(qr_quat_normalize(qr_quat_real(0), &q),
	    QR_ERR_DEGENERATE);
	assert_int_equal(qr_quat_inverse(qr_quat_real(0), &q),
	    QR_ERR_DEGENERATE);
	assert_int_equal(qr_quat_normalize(qr_quat_make(NAN, 0, 0, 1), &q),
	    QR_ERR_DEGENERATE);
	assert_int_equal(qr_quat_normalize(qr_quat_make(INFINITY, 0, 0, 1),
	    &q), QR_ERR_DEGENERATE);
	assert_int_equal(qr_quat_from_axis_angle(vec(0, 0, 0), 1, &q),
	    QR_ERR_DEGENERATE);
	assert_int_equal(qr_quat_from_axis_angle(ex, NAN, &q),
	    QR_ERR_DEGENERATE);
	assert_int_equal(qr_quat_from_axis_angle_units(vec(0, 0, 0), 90,
	    QR_DEGREES, &q), QR_ERR_DEGENERATE);
	assert_int_equal(qr_quat_from_axis_angle_units(ex, INFINITY,
	    QR_DEGREES, &q), QR_ERR_DEGENERATE);
	assert_int_equal(qr_quat_from_axis_angle_units(vec(NAN, 0, 1), 90,
	    QR_TURNS, &q), QR_ERR_DEGENERATE);
	assert_quat_near(q, 7, 7, 7, 7, 0);
	assert_int_equal(qr_quat_rotate(qr_quat_real(0), ex, &v),
	    QR_ERR_DEGENERATE);
	assert_int_equal(qr_quat_rotate(qr_quat_identity(), vec(NAN, 0, 0),
	    &v), QR_ERR_DEGENERATE);
	assert_vec_near(v, 7, 7, 7, 0);
	assert_int_equal(qr_quat_to_mat3(qr_quat_real(0), &m),
	    QR_ERR_DEGENERATE);
	assert_int_equal(qr_quat_to_axis_angle(qr_quat_real(0), &v, &m.m[0]),
	    QR_ERR_DEGENERATE);
	assert_int_equal(qr_rotation_init(qr_quat_real(0), NULL, &rot),
	    QR_ERR_DEGENERATE);
	assert_int_equal(qr_rotation_init(qr_quat_make(1, NAN, 0, 0), NULL,
	    &rot), QR_ERR_DEGENERATE);
	v = vec(0, INFINITY, 0);
	assert_int_equal(qr_rotation_init(qr_quat_identity(), &v, &rot),
	    QR_ERR_DEGENERATE);
}

/* --- Preparing a rotation: exact permutations and the identity. --- */

static void
assert_matrix_exact(const struct qr_rotation *rot, const double e[9])
{
	int i;

	for (i = 0; i < 9; i++) {
		if (rot->r.m[i] != e[i] ||
		    (e[i] == 0 && signbit(rot->r.m[i])))
			fail_msg("m[%d] = %.17g, expected exactly %g", i,
			    rot->r.m[i], e[i]);
	}
}

static void
test_rotation_permutations(void **state)
{
	static const double z90[9] = { 0, -1, 0, 1, 0, 0, 0, 0, 1 };
	static const double cyc[9] = { 0, 0, 1, 1, 0, 0, 0, 1, 0 };
	static const double xy180[9] = { 0, 1, 0, 1, 0, 0, 0, 0, -1 };
	static const double x270[9] = { 1, 0, 0, 0, 0, 1, 0, -1, 0 };
	struct qr_rotation rot;
	struct qr_quat q;
	struct qr_vec3 pivot = vec(1, 2, 3);

	(void)state;
	/* scipy gives 2.2e-16 on this diagonal; quatrot gives exact 0. */
	assert_int_equal(qr_rotation_init(rotor_deg(ez, 90), NULL, &rot),
	    QR_OK);
	assert_true(rot.is_permutation && !rot.is_identity);
	assert_matrix_exact(&rot, z90);
	assert_true(rot.perm[0] == 1 && rot.sign[0] == -1);
	/* 120 degrees about (1,1,1) maps x to y, y to z, z to x. */
	assert_int_equal(qr_rotation_init(rotor_deg(vec(1, 1, 1), 120), NULL,
	    &rot), QR_OK);
	assert_true(rot.is_permutation);
	assert_matrix_exact(&rot, cyc);
	assert_true(rot.q.w == 0.5 && rot.q.x == 0.5 && rot.q.y == 0.5 &&
	    rot.q.z == 0.5);
	/* 180 degrees about (1,1,0) swaps x and y and negates z. */
	assert_int_equal(qr_rotation_init(rotor_deg(vec(1, 1, 0), 180), NULL,
	    &rot), QR_OK);
	assert_matrix_exact(&rot, xy180);
	/* An unnormalized quaternion of the same rotation as x:-90. */
	assert_int_equal(qr_rotation_init(qr_quat_make(3, -3, 0, 0), NULL,
	    &rot), QR_OK);
	assert_matrix_exact(&rot, x270);
	assert_true(rot.q.w == 0.70710678118654752440 &&
	    rot.q.x == -0.70710678118654752440);
	/* x:90 then x:-90 composes to the identity, exactly. */
	q = qr_quat_mul(rotor_deg(ex, -90), rotor_deg(ex, 90));
	assert_int_equal(qr_rotation_init(q, &pivot, &rot), QR_OK);
	assert_true(rot.is_identity);
	assert_true(rot.t[0] == 0 && rot.t[1] == 0 && rot.t[2] == 0);
	/* With a pivot, t = p - R p: (1,2,3) - (-2,1,3) = (3,1,0). */
	assert_int_equal(qr_rotation_init(rotor_deg(ez, 90), &pivot, &rot),
	    QR_OK);
	assert_true(rot.t[0] == 3 && rot.t[1] == 1 && rot.t[2] == 0 &&
	    !signbit(rot.t[2]));
	/* A general rotation is not snapped. */
	assert_int_equal(qr_rotation_init(rotor_deg(ez, 1e-6), NULL, &rot),
	    QR_OK);
	assert_false(rot.is_permutation);
	assert_true(rot.r.m[1] != 0);
	assert_int_equal(qr_rotation_init(rotor_deg(vec(1, 2, 3), 37), NULL,
	    &rot), QR_OK);
	assert_false(rot.is_permutation || rot.is_identity);
	assert_near(rot.r.m[0], 0.81301868790105769, 2e-16);
	assert_near(rot.r.m[5], -0.074542763366582082, 2e-16);
	assert_true(rot.q.w > 0);
}

/*
 * The permutation of a product of quarter-turns, from matrix_of (written
 * in this file): row i has its one entry near +-1 in column perm[i].
 */
static void
expected_permutation(struct qr_quat q, double m[9], int perm[3],
    double sign[3])
{
	int i, j;

	matrix_of(q, m);
	for (i = 0; i < 3; i++)
		for (j = 0; j < 3; j++) {
			double e = m[3 * i + j];

			m[3 * i + j] = e > 0.5 ? 1 : e < -0.5 ? -1 : 0;
			if (m[3 * i + j] != 0) {
				perm[i] = j;
				sign[i] = m[3 * i + j];
			}
		}
}

/*
 * All 24 signed permutations of determinant +1 are found, each as the
 * permutation it is: the matrix, perm and sign agree with one computed
 * independently, and all 24 occur.
 */
static void
test_rotation_all_permutations(void **state)
{
	int a, b, c, i, k, found = 0, kinds = 0;
	double seen[64][9];
	struct qr_quat q;
	struct qr_rotation rot;

	(void)state;
	for (a = 0; a < 4; a++)
		for (b = 0; b < 4; b++)
			for (c = 0; c < 4; c++) {
				double m[9], sign[3];
				int perm[3];

				q = qr_quat_mul(rotor_deg(ez, 90 * c),
				    qr_quat_mul(rotor_deg(ey, 90 * b),
				    rotor_deg(ex, 90 * a)));
				assert_int_equal(qr_rotation_init(q, NULL,
				    &rot), QR_OK);
				assert_true(rot.is_permutation);
				expected_permutation(q, m, perm, sign);
				assert_matrix_exact(&rot, m);
				for (i = 0; i < 3; i++) {
					assert_int_equal(rot.perm[i], perm[i]);
					assert_true(rot.sign[i] == sign[i]);
				}
				for (k = 0; k < kinds; k++)
					if (memcmp(seen[k], m, sizeof(m)) == 0)
						break;
				if (k == kinds)
					memcpy(seen[kinds++], m, sizeof(m));
				found++;
			}
	assert_int_equal(found, 64);
	assert_int_equal(kinds, 24);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_lecture_unit_products),
		cmocka_unit_test(test_lecture_squares),
		cmocka_unit_test(test_lecture_norm),
		cmocka_unit_test(test_lecture_rotor_about_k),
		cmocka_unit_test(test_lecture_sandwich),
		cmocka_unit_test(test_product_norm_and_conjugate),
		cmocka_unit_test(test_inverse),
		cmocka_unit_test(test_arithmetic),
		cmocka_unit_test(test_sign_and_scale_invariance),
		cmocka_unit_test(test_composition_order),
		cmocka_unit_test(test_product_order),
		cmocka_unit_test(test_rotate_rodrigues),
		cmocka_unit_test(test_axis_angle_scipy),
		cmocka_unit_test(test_axis_angle_exact_degrees),
		cmocka_unit_test(test_to_axis_angle),
		cmocka_unit_test(test_matrix_scipy),
		cmocka_unit_test(test_matrix_round_trip),
		cmocka_unit_test(test_matrix_not_rotation),
		cmocka_unit_test(test_euler_scipy),
		cmocka_unit_test(test_euler_bad_sequences),
		cmocka_unit_test(test_from_to),
		cmocka_unit_test(test_pow_and_slerp),
		cmocka_unit_test(test_angle_between),
		cmocka_unit_test(test_degenerate),
		cmocka_unit_test(test_rotation_permutations),
		cmocka_unit_test(test_rotation_all_permutations),
	};

	return cmocka_run_group_tests_name("quat", tests, NULL, NULL);
}
