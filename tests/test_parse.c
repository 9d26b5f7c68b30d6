/*
 * Unit tests of strict number parsing (src/core/parse.c) and of the rotation
 * options (src/core/rotspec.c).  Expected rotations are worked out by hand in
 * the comments, or from scipy 1.17.1 where stated.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "parse.h"
#include "quatrot/limits.h"
#include "rotspec.h"

static const double h = 0.70710678118654752440;

static void
assert_same_rotation(struct qr_quat q, double w, double x, double y, double z,
    double eps)
{
	double s = q.w * w + q.x * x + q.y * y + q.z * z < 0 ? -1 : 1;

	if (!(fabs(s * q.w - w) <= eps && fabs(s * q.x - x) <= eps &&
	    fabs(s * q.y - y) <= eps && fabs(s * q.z - z) <= eps))
		fail_msg("got [%.17g, %.17g, %.17g, %.17g], expected "
		    "[%.17g, %.17g, %.17g, %.17g]", q.w, q.x, q.y, q.z, w, x,
		    y, z);
}

static void
test_numbers(void **state)
{
	static const struct {
		const char	*text;
		double		 value;
		size_t		 length;
	} good[] = {
		{ "0", 0, 1 }, { "-1.5", -1.5, 4 }, { "+2", 2, 2 },
		{ ".5", 0.5, 2 }, { "5.", 5, 2 }, { "1e3", 1000, 3 },
		{ "-2.5E-2", -0.025, 7 }, { "1e-400", 0, 6 },
		{ "90deg", 90, 2 }, { "1e", 1, 1 }, { "1e+", 1, 1 },
		{ "3,4", 3, 1 }
	};
	static const char *const bad[] = {
		"", "nan", "NaN", "inf", "-inf", "infinity", "x", "-",
		".", "+.", " 1", "e5", ",1"
	};
	const char *end;
	double v;
	size_t i;

	(void)state;
	for (i = 0; i < sizeof(good) / sizeof(good[0]); i++) {
		v = -99;
		assert_int_equal(qr_parse_number(good[i].text, &end, &v), QR_OK);
		assert_true(v == good[i].value);
		assert_int_equal(end - good[i].text, good[i].length);
	}
	for (i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
		if (qr_parse_number(bad[i], &end, &v) != QR_ERR_USAGE)
			fail_msg("'%s' was accepted", bad[i]);
	}
	/* "0x10" would be 16 to strtod; here only its "0" is a number. */
	assert_int_equal(qr_parse_number("0x10", &end, &v), QR_OK);
	assert_true(v == 0 && *end == 'x');
	assert_int_equal(qr_parse_number("1e999", &end, &v), QR_ERR_DEGENERATE);
	assert_int_equal(qr_parse_number("-1e999", &end, &v),
	    QR_ERR_DEGENERATE);
}

static void
test_number_lists(void **state)
{
	double v[4];
	size_t got, bad;

	(void)state;
	assert_int_equal(qr_parse_numbers("1,2,3", v, 3, &got, &bad), QR_OK);
	assert_true(v[0] == 1 && v[1] == 2 && v[2] == 3);
	assert_int_equal(qr_parse_numbers("1,2", v, 3, &got, &bad),
	    QR_ERR_USAGE);
	assert_int_equal(got, 2);
	assert_int_equal(qr_parse_numbers("1,2,3,", v, 3, &got, &bad),
	    QR_ERR_USAGE);
	assert_int_equal(got, 4);
	assert_int_equal(qr_parse_numbers("1,x,3", v, 3, &got, &bad),
	    QR_ERR_USAGE);
	assert_int_equal(bad, 1);
	assert_int_equal(qr_parse_numbers("1,2,3x", v, 3, &got, &bad),
	    QR_ERR_USAGE);
	assert_int_equal(bad, 2);
	assert_int_equal(qr_parse_numbers("1,,3", v, 3, &got, &bad),
	    QR_ERR_USAGE);
	assert_int_equal(qr_parse_numbers("1, 2,3", v, 3, &got, &bad),
	    QR_ERR_USAGE);
	assert_int_equal(qr_parse_numbers("1,1e999,3", v, 3, &got, &bad),
	    QR_ERR_DEGENERATE);
	assert_int_equal(bad, 1);
}

/* Parses arg as kind, expecting success. */
static struct qr_quat
parse_ok(enum qr_rotspec kind, const char *arg)
{
	struct qr_quat q;
	struct qr_diag why;

	memset(&why, 0, sizeof(why));
	if (qr_rotspec_parse(kind, arg, &q, &why) != QR_OK)
		fail_msg("'%s' refused: %s", arg, why.msg);
	return q;
}

static void
test_rotate_option(void **state)
{
	struct qr_quat q;

	(void)state;
	q = parse_ok(QR_SPEC_ROTATE, "z:90");
	assert_true(q.w == h && q.z == h && q.x == 0 && q.y == 0);
	q = parse_ok(QR_SPEC_ROTATE, "-z:90deg");
	assert_true(q.w == h && q.z == -h);
	q = parse_ok(QR_SPEC_ROTATE, "x:0.25turn");
	assert_true(q.w == h && q.x == h);
	q = parse_ok(QR_SPEC_ROTATE, "0,2,0:180");
	assert_true(q.w == 0 && q.y == 1);
	/* pi/2 rad through sin and cos: within an ulp of the exact rotor. */
	q = parse_ok(QR_SPEC_ROTATE, "y:1.5707963267948966rad");
	assert_same_rotation(q, h, 0, h, 0, 2e-16);
	q = parse_ok(QR_SPEC_ROTATE, "1,1,1:-120");
	assert_same_rotation(q, 0.5, -0.5, -0.5, -0.5, 2e-16);
}

static void
test_quat_options(void **state)
{
	struct qr_quat q;

	(void)state;
	q = parse_ok(QR_SPEC_QUAT, "1,2,3,4");
	assert_true(q.w == 1 && q.x == 2 && q.y == 3 && q.z == 4);
	q = parse_ok(QR_SPEC_QUAT_XYZW, "1,2,3,4");
	assert_true(q.w == 4 && q.x == 1 && q.y == 2 && q.z == 3);
}

static void
test_euler_option(void **state)
{
	struct qr_quat q;

	(void)state;
	/* scipy: from_euler("xyz", [30, 45, 60], degrees=True). */
	q = parse_ok(QR_SPEC_EULER, "xyz:30,45,60");
	assert_same_rotation(q, 0.82236317190599939, 0.022260026714733816,
	    0.43967973954090955, 0.36042340565035591, 3e-16);
	/* scipy: from_euler("ZYX", [30, 45, 60], degrees=True). */
	q = parse_ok(QR_SPEC_EULER, "ZYX:30deg,45deg,60deg");
	assert_same_rotation(q, 0.82236317190599939, 0.36042340565035591,
	    0.43967973954090955, 0.022260026714733816, 3e-16);
	/* By hand: zxz with 90, 0, 0 is 90 about z. */
	q = parse_ok(QR_SPEC_EULER, "zxz:90,0,0");
	assert_true(q.w == h && q.z == h && q.x == 0 && q.y == 0);
	q = parse_ok(QR_SPEC_EULER, "xyz:0.5turn,0turn,0turn");
	assert_same_rotation(q, 0, 1, 0, 0, 0);
}

static void
test_align_and_matrix_options(void **state)
{
	struct qr_quat q;

	(void)state;
	/* Z-up to Y-up: -90 degrees about x. */
	q = parse_ok(QR_SPEC_ALIGN, "z:y");
	assert_same_rotation(q, h, -h, 0, 0, 1e-16);
	q = parse_ok(QR_SPEC_ALIGN, "1,0,0:0,3,0");
	assert_same_rotation(q, h, 0, 0, h, 1e-16);
	/* The matrix of 90 degrees about z, row-major. */
	q = parse_ok(QR_SPEC_MATRIX, "0,-1,0,1,0,0,0,0,1");
	assert_same_rotation(q, h, 0, 0, h, 1e-16);
	/* Within 1e-6 of orthonormal is accepted. */
	q = parse_ok(QR_SPEC_MATRIX, "1,0,0,0,1,0,0,0,1.0000004");
	assert_same_rotation(q, 1, 0, 0, 0, 1e-6);
}

/* Each refused argument, with the status and a phrase of its message. */
static void
test_refusals(void **state)
{
	static const struct {
		enum qr_rotspec	 kind;
		const char	*arg;
		qr_status	 status;
		const char	*phrase;
	} cases[] = {
		{ QR_SPEC_QUAT, "1,2", QR_ERR_USAGE, "expected 4" },
		{ QR_SPEC_QUAT, "1,2,3,4,5", QR_ERR_USAGE, "got 5" },
		{ QR_SPEC_QUAT, "nan,0,0,1", QR_ERR_USAGE, "'nan' is not" },
		{ QR_SPEC_QUAT, "1e999,0,0,1", QR_ERR_DEGENERATE,
		    "'1e999' is out of range" },
		{ QR_SPEC_QUAT, "0,0,0,0", QR_ERR_DEGENERATE, "is zero" },
		{ QR_SPEC_QUAT, "0,0,0,0.0e5", QR_ERR_DEGENERATE, "is zero" },
		{ QR_SPEC_QUAT, "1,0,0,0junk", QR_ERR_USAGE, "'0junk'" },
		{ QR_SPEC_QUAT_XYZW, "0,0,0", QR_ERR_USAGE, "X,Y,Z,W" },
		{ QR_SPEC_ROTATE, "0,0,0:90", QR_ERR_DEGENERATE,
		    "axis '0,0,0' is zero" },
		{ QR_SPEC_ROTATE, "x:90degs", QR_ERR_USAGE,
		    "unknown angle unit 'degs'" },
		{ QR_SPEC_ROTATE, "x:90 ", QR_ERR_USAGE, "unknown angle unit" },
		{ QR_SPEC_ROTATE, "x:nan", QR_ERR_USAGE, "not an angle" },
		{ QR_SPEC_ROTATE, "x:1e999", QR_ERR_DEGENERATE, "out of range" },
		{ QR_SPEC_ROTATE, "x", QR_ERR_USAGE, "AXIS:ANGLE" },
		{ QR_SPEC_ROTATE, "x:90:1", QR_ERR_USAGE, "one ':'" },
		{ QR_SPEC_ROTATE, "w:90", QR_ERR_USAGE, "not an axis" },
		{ QR_SPEC_ROTATE, "X:90", QR_ERR_USAGE, "not an axis" },
		{ QR_SPEC_ROTATE, "1,0:90", QR_ERR_USAGE, "expected 3" },
		{ QR_SPEC_ROTATE, ":90", QR_ERR_USAGE, "not an axis" },
		{ QR_SPEC_ROTATE, "x:", QR_ERR_USAGE, "not an angle" },
		{ QR_SPEC_EULER, "xxz:1,2,3", QR_ERR_USAGE, "axis sequence" },
		{ QR_SPEC_EULER, "xYz:1,2,3", QR_ERR_USAGE, "axis sequence" },
		{ QR_SPEC_EULER, "xyz:1,2", QR_ERR_USAGE, "expected 3" },
		{ QR_SPEC_EULER, "xyz:1,2rad,3", QR_ERR_USAGE, "one unit" },
		{ QR_SPEC_EULER, "xyz:1,2,3,", QR_ERR_USAGE, "expected 3" },
		{ QR_SPEC_ALIGN, "z:0,0,0", QR_ERR_DEGENERATE, "is zero" },
		{ QR_SPEC_ALIGN, "z", QR_ERR_USAGE, "FROM:TO" },
		{ QR_SPEC_MATRIX, "1,0,0,0,1,0,0,0", QR_ERR_USAGE, "expected 9" },
		{ QR_SPEC_MATRIX, "-1,0,0,0,1,0,0,0,1", QR_ERR_DEGENERATE,
		    "not a rotation" },
		{ QR_SPEC_MATRIX, "2,0,0,0,2,0,0,0,2", QR_ERR_DEGENERATE,
		    "not a rotation" },
		{ QR_SPEC_MATRIX, "1,0,0,0,1,0,0,0,1.00001", QR_ERR_DEGENERATE,
		    "not a rotation" },
	};
	size_t i;

	(void)state;
	for (i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
		struct qr_quat q = { 7, 7, 7, 7 };
		struct qr_diag why;
		qr_status st;

		memset(&why, 0, sizeof(why));
		st = qr_rotspec_parse(cases[i].kind, cases[i].arg, &q, &why);
		if (st != cases[i].status)
			fail_msg("'%s': status %d, expected %d (%s)",
			    cases[i].arg, st, cases[i].status, why.msg);
		if (strstr(why.msg, cases[i].phrase) == NULL)
			fail_msg("'%s': message '%s' lacks '%s'", cases[i].arg,
			    why.msg, cases[i].phrase);
	}
}

/*
 * Parts of "-r AXIS:ANGLE" (--frames, --spin): the angle as written,
 * split k/n; quarter-turns come out exact, and 720 degrees is two turns.
 */
static void
test_rotate_parts(void **state)
{
	struct qr_quat q;
	double d;
	struct qr_diag why;

	(void)state;
	assert_int_equal(qr_rotspec_rotate_part("z:360", 1, 4, &q, &why),
	    QR_OK);
	assert_true(q.w == q.z && q.x == 0 && q.y == 0 &&
	    q.w * q.w * 2 > 0.999999999 && q.w * q.w * 2 < 1.000000001);
	assert_int_equal(qr_rotspec_rotate_part("z:360", 2, 4, &q, &why),
	    QR_OK);
	assert_true(q.w == 0 && q.z == 1);
	assert_int_equal(qr_rotspec_rotate_part("x:720", 1, 4, &q, &why),
	    QR_OK);
	assert_true(q.w == 0 && q.x == 1);
	assert_int_equal(qr_rotspec_rotate_part("x:720", 0, 4, &q, &why),
	    QR_OK);
	assert_true(q.w == 1 && q.x == 0);
	assert_int_equal(qr_rotspec_rotate_part("x:90", 1, 0, &q, &why),
	    QR_ERR_USAGE);
	assert_int_equal(qr_rotspec_rotate_part("0,0,0:90", 1, 2, &q, &why),
	    QR_ERR_DEGENERATE);
	assert_int_equal(qr_rotspec_rotate_degrees("y:-270", &d, &why), QR_OK);
	assert_true(d == -270);
	assert_int_equal(qr_rotspec_rotate_degrees("y:2turn", &d, &why), QR_OK);
	assert_true(d == 720);
	assert_int_equal(qr_rotspec_rotate_degrees("y:1rad", &d, &why), QR_OK);
	assert_true(fabs(d - 57.295779513082323) < 1e-12);
	assert_int_equal(qr_rotspec_rotate_degrees("y", &d, &why),
	    QR_ERR_USAGE);
}

/* Limit names and values as --limit and QUATROT_MAX_* give them. */
static void
test_limit_values(void **state)
{
	static const struct {
		enum qr_limit	 id;
		const char	*text;
	} bad[] = {
		{ QR_LIMIT_INPUT, "2T" }, { QR_LIMIT_INPUT, "0" },
		{ QR_LIMIT_INPUT, "" }, { QR_LIMIT_INPUT, "-1" },
		{ QR_LIMIT_INPUT, "1.5M" }, { QR_LIMIT_INPUT, "4MB" },
		{ QR_LIMIT_INPUT, "4m" }, { QR_LIMIT_INPUT, " 4" },
		{ QR_LIMIT_INPUT, "99999999999999999999" },
		{ QR_LIMIT_INPUT, "17179869184T" },
		{ QR_LIMIT_JSON_DEPTH, "1025" },
		{ QR_LIMIT_OBJ_STATEMENT, "1M" }, { QR_LIMIT_NONE, "1" },
	};
	struct qr_limits l;
	enum qr_limit id;
	uint64_t v = 7;
	int k;

	(void)state;
	qr_limits_default(&l);
	for (k = QR_LIMIT_NONE + 1; k < QR_LIMIT_COUNT; k++) {
		const struct qr_limit_info *info =
		    qr_limit_describe((enum qr_limit)k);
		char env[64];
		size_t i;

		assert_non_null(info);
		assert_int_equal(l.value[k], info->def);
		assert_int_equal(qr_limit_get(NULL, (enum qr_limit)k),
		    info->def);
		assert_true(info->min <= info->def && info->def <= info->max);
		assert_int_equal(qr_limit_find(info->name, strlen(info->name),
		    &id), QR_OK);
		assert_int_equal(id, k);
		/* QUATROT_MAX_ and the name, upper case, '-' as '_'. */
		snprintf(env, sizeof(env), "QUATROT_MAX_%s", info->name);
		for (i = 12; env[i] != '\0'; i++)
			env[i] = env[i] == '-' ? '_' : (char)(env[i] - 32);
		assert_string_equal(env, info->env);
	}
	assert_null(qr_limit_describe(QR_LIMIT_NONE));
	assert_null(qr_limit_describe(QR_LIMIT_COUNT));
	assert_int_equal(qr_limit_find("json-depthx", 10, &id), QR_OK);
	assert_int_equal(id, QR_LIMIT_JSON_DEPTH);
	assert_int_equal(qr_limit_find("json", 3, &id), QR_ERR_USAGE);
	assert_int_equal(qr_limit_find("", 0, &id), QR_ERR_USAGE);

	assert_int_equal(qr_limit_parse(QR_LIMIT_INPUT, "123", &v), QR_OK);
	assert_int_equal(v, 123);
	assert_int_equal(qr_limit_parse(QR_LIMIT_INPUT, "3k", &v), QR_OK);
	assert_int_equal(v, 3072);
	assert_int_equal(qr_limit_parse(QR_LIMIT_INPUT, "5M", &v), QR_OK);
	assert_int_equal(v, 5u << 20);
	assert_int_equal(qr_limit_parse(QR_LIMIT_INPUT, "8G", &v), QR_OK);
	assert_int_equal(v, (uint64_t)8 << 30);
	assert_int_equal(qr_limit_parse(QR_LIMIT_INPUT, "1T", &v), QR_OK);
	assert_int_equal(v, (uint64_t)1 << 40);
	v = 7;
	for (k = 0; k < (int)(sizeof(bad) / sizeof(bad[0])); k++)
		if (qr_limit_parse(bad[k].id, bad[k].text, &v) != QR_ERR_USAGE)
			fail_msg("'%s' accepted for limit %d", bad[k].text,
			    (int)bad[k].id);
	assert_int_equal(v, 7);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_numbers),
		cmocka_unit_test(test_number_lists),
		cmocka_unit_test(test_rotate_option),
		cmocka_unit_test(test_quat_options),
		cmocka_unit_test(test_euler_option),
		cmocka_unit_test(test_align_and_matrix_options),
		cmocka_unit_test(test_refusals),
		cmocka_unit_test(test_limit_values),
		cmocka_unit_test(test_rotate_parts),
	};

	return cmocka_run_group_tests_name("parse", tests, NULL, NULL);
}
