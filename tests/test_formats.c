/*
 * Unit tests of the OBJ and PLY stream edits (src/stream/obj.c and
 * ply*.c), the token rotation they share (textrot.c) and number text
 * (numtext.cpp).  Each test feeds a small input through the format
 * module from a temporary file and compares the bytes that come out with
 * an expected text written out by hand: for quarter-turns the expected
 * tokens are the input's, moved and negated; for other rotations the
 * values are worked out in the comment.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "format.h"
#include "numtext.h"
#include "quatrot/kernel.h"
#include "textrot.h"
#include "verify_stream.h"

enum fmt { OBJ, PLY };

/* The reader's first buffer size; buffers grow by doubling from it. */
static size_t reader_cap = 4096;
/* The limits run() gives the format module (NULL: the defaults). */
static const struct qr_limits *run_limits;

struct result {
	qr_status	 status;
	char		*out;		/* malloc'd output, NUL-terminated */
	size_t		 len;
	struct qr_job	 job;
};

static char *
temp_file(const void *data, size_t len)
{
	char *path = strdup("/tmp/quatrot-test.XXXXXX");
	int fd = mkstemp(path);

	assert_true(fd >= 0);
	assert_int_equal(write(fd, data, len), (ssize_t)len);
	close(fd);
	return path;
}

static char *
slurp(const char *path, size_t *len)
{
	FILE *f = fopen(path, "rb");
	char *buf;
	long n;

	assert_non_null(f);
	fseek(f, 0, SEEK_END);
	n = ftell(f);
	fseek(f, 0, SEEK_SET);
	buf = malloc((size_t)n + 1);
	assert_int_equal(fread(buf, 1, (size_t)n, f), (size_t)n);
	buf[n] = '\0';
	fclose(f);
	*len = (size_t)n;
	return buf;
}

/*
 * Runs the format module on input with the rotation q about pivot (NULL:
 * origin); digits as --digits.  The output is what the writer committed.
 */
static struct result
run(enum fmt f, const void *input, size_t len, struct qr_quat q,
    const struct qr_vec3 *pivot, int digits)
{
	struct qr_rotation rot;
	struct qr_reader in;
	struct qr_writer out;
	struct result r;
	char *src = temp_file(input, len), *dst = malloc(strlen(src) + 5);
	int err;

	strcpy(dst, src);
	strcat(dst, ".out");
	memset(&r, 0, sizeof(r));
	assert_int_equal(qr_rotation_init(q, pivot, &rot), QR_OK);
	assert_int_equal(qr_reader_open(src, reader_cap, &in, &err), QR_OK);
	assert_int_equal(qr_writer_open(dst, &out, &err), QR_OK);
	r.job.rot = &rot;
	r.job.limits = run_limits;
	r.job.digits = digits;
	r.status = f == OBJ ? qr_obj_process(&in, &out, &r.job) :
	    qr_ply_process(&in, &out, &r.job);
	qr_job_free(&r.job);
	r.job.rot = NULL;
	qr_reader_close(&in);
	if (r.status == QR_OK) {
		assert_int_equal(qr_writer_commit(&out), QR_OK);
		r.out = slurp(dst, &r.len);
		unlink(dst);
	} else {
		qr_writer_abort(&out);
		/* Nothing is left behind on failure. */
		assert_int_equal(access(dst, F_OK), -1);
	}
	unlink(src);
	free(src);
	free(dst);
	return r;
}

static struct qr_quat
deg(double x, double y, double z, double angle)
{
	struct qr_vec3 axis = { x, y, z };
	struct qr_quat q;

	assert_int_equal(qr_quat_from_axis_angle_units(axis, angle,
	    QR_DEGREES, &q), QR_OK);
	return q;
}

static void
expect_text(enum fmt f, const char *input, struct qr_quat q,
    const struct qr_vec3 *pivot, int digits, const char *expected)
{
	struct result r = run(f, input, strlen(input), q, pivot, digits);

	if (r.status != QR_OK)
		fail_msg("status %d: line %llu: %s", r.status,
		    (unsigned long long)r.job.diag.line, r.job.diag.msg);
	if (strcmp(r.out, expected) != 0)
		fail_msg("got:\n%s\nexpected:\n%s", r.out, expected);
	free(r.out);
}

static void
expect_error(enum fmt f, const char *input, size_t len, struct qr_quat q,
    qr_status status, uint64_t line, const char *phrase)
{
	struct result r = run(f, input, len, q, NULL, 0);

	if (r.status != status)
		fail_msg("status %d, expected %d (%s)", r.status, status,
		    r.job.diag.msg);
	if (line != 0 && r.job.diag.line != line)
		fail_msg("line %llu, expected %llu (%s)",
		    (unsigned long long)r.job.diag.line,
		    (unsigned long long)line, r.job.diag.msg);
	if (strstr(r.job.diag.msg, phrase) == NULL)
		fail_msg("message '%s' lacks '%s'", r.job.diag.msg, phrase);
}

/*
 * Checks one rotated number token: its value is within limit of the exact
 * value, and the token is the shortest decimal that reads back as that
 * value in its storage type (float or double), found here by trying
 * 1, 2, ... significant digits.
 */
static void
assert_rotated_token(const char *tok, size_t len, int is_float,
    long double exact, long double limit)
{
	char text[64], shortest[64];
	double v;
	int digits;

	assert_true(len < sizeof(text));
	memcpy(text, tok, len);
	text[len] = '\0';
	v = is_float ? (double)strtof(text, NULL) : strtod(text, NULL);
	if (fabsl((long double)v - exact) > limit)
		fail_msg("%s is %.3Lg from the exact %.21Lg (bound %.3Lg)", text,
		    fabsl((long double)v - exact), exact, limit);
	for (digits = 1; digits <= 17; digits++) {
		snprintf(shortest, sizeof(shortest), "%.*g", digits, v);
		if (is_float ? strtof(shortest, NULL) == (float)v :
		    strtod(shortest, NULL) == v)
			break;
	}
	if (strcmp(text, shortest) != 0)
		fail_msg("%s is not the shortest form of its value (%s)", text,
		    shortest);
}

/* --- OBJ. --- */

/* z:90 takes (x, y, z) to (-y, x, z); every other byte stays. */
static void
test_obj_quarter_turn_moves_tokens(void **state)
{
	(void)state;
	expect_text(OBJ,
	    "# comment v 1 2 3\r\n"
	    "mtllib a.mtl\r\n"
	    "v 1.50 -2.0e1 3 1.0 0.5 0.25 0.125\r\n"
	    "v\t0\t0.000\t-0\r\n"
	    "vt 0.5 0.5\r\n"
	    "vn +1 0 0\r\n"
	    "f 1/1/1 2/1/1 1/1/1\r\n"
	    "  v 7 8 9",
	    deg(0, 0, 1, 90), NULL, 0,
	    "# comment v 1 2 3\r\n"
	    "mtllib a.mtl\r\n"
	    "v 2.0e1 1.50 3 1.0 0.5 0.25 0.125\r\n"
	    "v\t0.000\t0\t-0\r\n"
	    "vt 0.5 0.5\r\n"
	    "vn 0 +1 0\r\n"
	    "f 1/1/1 2/1/1 1/1/1\r\n"
	    "  v -8 7 9");
}

/* A statement continued with a backslash is still one vertex. */
static void
test_obj_continuation(void **state)
{
	(void)state;
	expect_text(OBJ, "v 1 \\\n 2 3\nf 1 1 1\n", deg(1, 0, 0, 90), NULL,
	    0, "v 1 \\\n -3 2\nf 1 1 1\n");
	/* A statement that starts after a continuation is still a vertex. */
	expect_text(OBJ, " \\\n v 1 2 3\n", deg(0, 0, 1, 90), NULL, 0,
	    " \\\n v -2 1 3\n");
	/* A continued face line that looks like a vertex is not one. */
	expect_text(OBJ, "f 1 2 \\\nv 3\n", deg(1, 0, 0, 90), NULL, 0,
	    "f 1 2 \\\nv 3\n");
}

/*
 * 30 degrees about z: (1, 0, 0) goes to (cos 30, sin 30, 0) =
 * (0.8660254, 0.5, 0) in float's shortest form; a vertex with a token of
 * more than 9 significant digits is done in double.
 */
static void
test_obj_general_rotation(void **state)
{
	(void)state;
	expect_text(OBJ, "v 1 0 0\nvn 0 2 0\n", deg(0, 0, 1, 30), NULL, 0,
	    "v 0.8660254 0.5 0\nvn -1 1.7320508 0\n");
	expect_text(OBJ, "v 1 0 0\n", deg(0, 0, 1, 30), NULL, 3,
	    "v 0.866 0.5 0\n");
	{
		struct result r = run(OBJ, "v 1.00000000000 0 0\n", 20,
		    deg(0, 0, 1, 30), NULL, 0);
		const char *x, *y, *z;

		/*
		 * Double: within 3 ulp of |p| = 1 of (sqrt(3) / 2, 1/2),
		 * in the shortest form that reads back as that double, and
		 * not a float's value.
		 */
		assert_int_equal(r.status, QR_OK);
		assert_true(strncmp(r.out, "v ", 2) == 0);
		x = r.out + 2;
		y = strchr(x, ' ') + 1;
		z = strchr(y, ' ') + 1;
		assert_rotated_token(x, (size_t)(y - 1 - x), 0,
		    0.86602540378443864676372317075294L, 3 * 0x1p-52L);
		assert_rotated_token(y, (size_t)(z - 1 - y), 0, 0.5L,
		    3 * 0x1p-52L);
		assert_true((double)strtof(x, NULL) != strtod(x, NULL));
		assert_string_equal(z, "0\n");
		free(r.out);
	}
}

/*
 * Near float's limit a rotated value would overflow to infinity: it is
 * computed and written in double instead (3e38 sqrt2 = 4.2426e38).
 */
static void
test_obj_float_overflow_widens(void **state)
{
	struct result r;
	double x, y, z;

	(void)state;
	r = run(OBJ, "v 3e38 3e38 0\n", 14, deg(0, 0, 1, 45), NULL, 0);
	assert_int_equal(r.status, QR_OK);
	assert_int_equal(sscanf(r.out, "v %lf %lf %lf", &x, &y, &z), 3);
	assert_true(isfinite(y) && fabs(y - 3e38 * sqrt(2)) < 1e24);
	assert_true(fabs(x) < 1e24 && z == 0);
	free(r.out);
}

/* The pivot moves points, never normals. */
static void
test_obj_pivot(void **state)
{
	struct qr_vec3 pivot = { 1, 1, 0 };

	(void)state;
	/* About (1,1,0), z:90: (2,1,0) - p = (1,0,0) -> (0,1,0) + p. */
	expect_text(OBJ, "v 2 1 0\nvn 1 0 0\n", deg(0, 0, 1, 90), &pivot, 0,
	    "v 1 2 0\nvn 0 1 0\n");
}

/* An identity, and four quarter-turns, give the input back. */
static void
test_obj_identity(void **state)
{
	static const char in[] = "v 1.0 -0.0 +3e0\nvn -0 0 1\n";
	struct qr_quat q = qr_quat_mul(deg(1, 0, 0, 90), deg(1, 0, 0, -90));

	(void)state;
	expect_text(OBJ, in, q, NULL, 0, in);
	expect_text(OBJ, in, qr_quat_make(0.25, 0, 0, 0), NULL, 0, in);
}

/* Lines longer than the reader's 4096-byte buffer, on both sides. */
static void
test_obj_long_lines(void **state)
{
	size_t n = 20000;
	char *comment = malloc(n + 1), *gap = malloc(n + 1);
	char *in = malloc(3 * n + 64), *expected = malloc(3 * n + 64);

	(void)state;
	memset(comment, 'c', n);
	comment[n] = '\0';
	memset(gap, ' ', n);
	gap[n] = '\0';
	/* x:180 takes (1, 2, 3) to (1, -2, -3). */
	sprintf(in, "#%s\nv 1 2%s3\nf 1 1 1\n", comment, gap);
	sprintf(expected, "#%s\nv 1 -2%s-3\nf 1 1 1\n", comment, gap);
	expect_text(OBJ, in, deg(1, 0, 0, 180), NULL, 0, expected);
	free(comment);
	free(gap);
	free(in);
	free(expected);
}

/* Many lines, so that statements straddle buffer refills and threads. */
static void
test_obj_many_lines(void **state)
{
	size_t n = 100000, i, len = 0, elen = 0;
	char *in = malloc(n * 32), *expected = malloc(n * 32);

	(void)state;
	for (i = 0; i < n; i++) {
		len += (size_t)sprintf(in + len, "v %zu -%zu 0.5\nf 1 2 3\n",
		    i, i + 1);
		/* y:90 takes (x, y, z) to (z, y, -x). */
		elen += (size_t)sprintf(expected + elen,
		    i == 0 ? "v 0.5 -%zu 0\nf 1 2 3\n" :
		    "v 0.5 -%zu -%zu\nf 1 2 3\n", i + 1, i);
	}
	expect_text(OBJ, in, deg(0, 1, 0, 90), NULL, 0, expected);
	/* An error far down is reported at its line. */
	strcpy(in + len, "v 1 2\n");
	expect_error(OBJ, in, len + 6, deg(0, 1, 0, 90), QR_ERR_PARSE,
	    2 * n + 1, "needs three coordinates");
	free(in);
	free(expected);
}

static void
test_obj_errors(void **state)
{
	char long_token[400];

	(void)state;
	memset(long_token, '0', sizeof(long_token));
	memcpy(long_token, "v 1 2 0.", 8);
	strcpy(long_token + sizeof(long_token) - 3, "1\n");
	expect_error(OBJ, "v 1 2 nan\n", 10, deg(0, 0, 1, 90), QR_ERR_PARSE,
	    1, "not finite");
	expect_error(OBJ, "\n\nv 1 2 1e999\n", 13, deg(0, 0, 1, 30),
	    QR_ERR_PARSE, 3, "not finite");
	expect_error(OBJ, "v 1 2 3x\n", 9, deg(0, 0, 1, 90), QR_ERR_PARSE, 1,
	    "'3x' is not a number");
	expect_error(OBJ, "v 1 \\\n2\n", 8, deg(0, 0, 1, 90), QR_ERR_PARSE,
	    2, "needs three coordinates, found 2");
	expect_error(OBJ, "vn 0x1 0 0\n", 11, deg(0, 0, 1, 90), QR_ERR_PARSE,
	    1, "is not a number");
	/* One sign only: from_chars alone would read "--1" as 1. */
	expect_error(OBJ, "v --1 0 0\n", 10, deg(0, 0, 1, 90), QR_ERR_PARSE,
	    1, "'--1' is not a number");
	expect_error(OBJ, "\\\nv 1 2 x\n", 10, deg(0, 0, 1, 90),
	    QR_ERR_PARSE, 2, "'x' is not a number");
	expect_error(OBJ, "v 1.7e308 1.7e308 0\n", 20, deg(0, 0, 1, 45),
	    QR_ERR_UNSUPPORTED, 1, "overflows a double");
	expect_error(OBJ, long_token, strlen(long_token), deg(0, 0, 1, 90),
	    QR_ERR_PARSE, 1, "too long");
}

/*
 * The longest token a reader takes, negated by a half-turn, gains a sign
 * and must still be read again: the limit does not count the sign, so two
 * half-turns give the input back (a fuzz finding).  OBJ and ascii PLY.
 */
static void
test_longest_token_turns_twice(void **state)
{
	static const char ply_head[] = "ply\nformat ascii 1.0\n"
	    "element vertex 1\nproperty double x\nproperty double y\n"
	    "property double z\nend_header\n";
	char token[QR_TOKEN_MAX + 1], in[2 * QR_TOKEN_MAX], neg[2 * QR_TOKEN_MAX];
	struct result once, twice;
	int f;

	(void)state;
	memset(token, '0', QR_TOKEN_MAX);
	memcpy(token, "1.", 2);
	token[QR_TOKEN_MAX - 1] = '7';
	token[QR_TOKEN_MAX] = '\0';
	for (f = OBJ; f <= PLY; f++) {
		snprintf(in, sizeof(in), "%s%s 2 3\n", f == OBJ ? "v " :
		    ply_head, token);
		snprintf(neg, sizeof(neg), "%s-%s -2 3\n", f == OBJ ? "v " :
		    ply_head, token);
		once = run((enum fmt)f, in, strlen(in), deg(0, 0, 1, 180), NULL, 0);
		assert_int_equal(once.status, QR_OK);
		assert_string_equal(once.out, neg);
		twice = run((enum fmt)f, once.out, once.len, deg(0, 0, 1, 180), NULL, 0);
		assert_int_equal(twice.status, QR_OK);
		assert_string_equal(twice.out, in);
		free(once.out);
		free(twice.out);
	}
	/* One digit more is refused, with or without a sign. */
	snprintf(in, sizeof(in), "v 2 -%s0 3\n", token);
	expect_error(OBJ, in, strlen(in), deg(0, 0, 1, 90), QR_ERR_PARSE, 1,
	    "too long");
}

/* --- --verify: the output read back and compared with the input. --- */

/*
 * Verifies output (len bytes) against input, both of format f, for the
 * rotation q about the origin, into *v.
 */
static void
verify_pair(enum fmt f, const char *input, size_t in_len, const char *output,
    size_t out_len, struct qr_quat q, struct qr_verify *v)
{
	struct qr_rotation rot;
	struct qr_diag diag;
	char *a = temp_file(input, in_len), *b = temp_file(output, out_len);

	assert_int_equal(qr_rotation_init(q, NULL, &rot), QR_OK);
	qr_verify_init(v, &rot, NULL);
	memset(&diag, 0, sizeof(diag));
	assert_int_equal(qr_verify_stream(f == OBJ ? QR_FORMAT_OBJ :
	    QR_FORMAT_PLY, a, b, NULL, v, &diag), QR_OK);
	unlink(a);
	unlink(b);
	free(a);
	free(b);
}

/*
 * A right output passes; one value a float ulp of |p| off, one comment
 * byte, a lost vertex and a flipped binary bit each fail, the first by
 * its bound and the others as changes.  The reference is independent of
 * the output: x:37 of (1, 2, 3) worked out here in long double.
 */
static void
test_verify_stream(void **state)
{
	static const char obj[] = "v 1 2 3 # a\nvn 0 0 1\nf 1 1 1\n";
	struct qr_quat q = deg(1, 0, 0, 37);
	long double c = cosl(37 * 3.14159265358979323846264338327950288L /
	    180), s = sinl(37 * 3.14159265358979323846264338327950288L / 180);
	char good[128], off[128], *p;
	struct result r;
	struct qr_verify v;
	float y = (float)(2 * c - 3 * s), z = (float)(2 * s + 3 * c);
	float up = nextafterf(z, INFINITY);

	(void)state;
	r = run(OBJ, obj, strlen(obj), q, NULL, 0);
	assert_int_equal(r.status, QR_OK);
	verify_pair(OBJ, obj, strlen(obj), r.out, r.len, q, &v);
	assert_true(qr_verify_passed(&v));
	assert_int_equal(v.values, 6);
	assert_true(v.worst_ulp <= 1);
	/* The same numbers written independently pass too. */
	snprintf(good, sizeof(good), "v 1 %.9g %.9g # a\nvn 0 %.9g %.9g\n"
	    "f 1 1 1\n", (double)y, (double)z, (double)(float)-s,
	    (double)(float)c);
	verify_pair(OBJ, obj, strlen(obj), good, strlen(good), q, &v);
	assert_true(qr_verify_passed(&v));
	/* z two float steps up: 2 ulp of |p|, as z = 3.6 and |p| = sqrt(14)
	 * are in the same binade (a step of y = -0.21 is far less). */
	up = nextafterf(up, INFINITY);
	snprintf(off, sizeof(off), "v 1 %.9g %.9g # a\nvn 0 %.9g %.9g\n"
	    "f 1 1 1\n", (double)y, (double)up, (double)(float)-s,
	    (double)(float)c);
	verify_pair(OBJ, obj, strlen(obj), off, strlen(off), q, &v);
	assert_false(qr_verify_passed(&v));
	assert_int_equal(v.over, 1);
	assert_non_null(strstr(v.problem, "z is"));
	/* A comment byte. */
	memcpy(off, good, sizeof(good));
	*strchr(off, 'a') = 'b';
	verify_pair(OBJ, obj, strlen(obj), off, strlen(off), q, &v);
	assert_false(qr_verify_passed(&v));
	assert_int_equal(v.over, 0);
	assert_true(v.changed >= 1);
	/* A vertex lost. */
	p = strchr(good, '\n') + 1;
	verify_pair(OBJ, obj, strlen(obj), p, strlen(p), q, &v);
	assert_false(qr_verify_passed(&v));
	free(r.out);
}

/* Binary PLY: the right output passes, one flipped bit of x fails. */
static void
test_verify_binary(void **state)
{
	static const char head[] = "ply\nformat binary_little_endian 1.0\n"
	    "element vertex 2\nproperty float x\nproperty uchar c\n"
	    "property float y\nproperty float z\nend_header\n";
	float v3[2][3] = { { 1, 2, 3 }, { -0.5f, 0.25f, 8 } };
	unsigned char in[256];
	size_t n = strlen(head), i;
	struct qr_quat q = deg(0, 1, 0, 50);
	struct result r;
	struct qr_verify v;

	(void)state;
	memcpy(in, head, n);
	for (i = 0; i < 2; i++) {
		memcpy(in + n, &v3[i][0], 4);
		in[n + 4] = (unsigned char)(7 + i);
		memcpy(in + n + 5, &v3[i][1], 8);
		n += 13;
	}
	r = run(PLY, in, n, q, NULL, 0);
	assert_int_equal(r.status, QR_OK);
	verify_pair(PLY, (const char *)in, n, r.out, r.len, q, &v);
	assert_true(qr_verify_passed(&v));
	assert_int_equal(v.values, 6);
	r.out[r.len - 13] ^= 0x10;	/* a low bit of the second x */
	verify_pair(PLY, (const char *)in, n, r.out, r.len, q, &v);
	assert_false(qr_verify_passed(&v));
	assert_int_equal(v.over, 1);
	r.out[r.len - 13] ^= 0x10;
	r.out[r.len - 9] ^= 1;		/* the colour byte */
	verify_pair(PLY, (const char *)in, n, r.out, r.len, q, &v);
	assert_false(qr_verify_passed(&v));
	assert_int_equal(v.over, 0);
	assert_int_equal(v.changed, 1);
	free(r.out);
}

/* --- PLY. --- */

static const char ply_ascii_header[] =
    "ply\n"
    "format ascii 1.0\n"
    "element face 1\n"
    "property list uchar int vertex_indices\n"
    "element vertex 2\n"
    "property float x\n"
    "property uchar q\n"
    "property float y\n"
    "property float z\n"
    "property double nx\n"
    "property double ny\n"
    "property double nz\n"
    "end_header\n";

/* Faces before vertices, properties between the coordinates. */
static void
test_ply_ascii_quarter_turn(void **state)
{
	char in[1024], expected[1024];

	(void)state;
	snprintf(in, sizeof(in), "%s3 0 1 1\n1 7 -2 3.5 0 0 1\n"
	    "-0 8  0 1e3 1 0 0\n", ply_ascii_header);
	/* x:90 takes (x, y, z) to (x, -z, y). */
	snprintf(expected, sizeof(expected), "%s3 0 1 1\n1 7 -3.5 -2 0 -1 0\n"
	    "-0 8  -1e3 0 1 0 0\n", ply_ascii_header);
	expect_text(PLY, in, deg(1, 0, 0, 90), NULL, 0, expected);
}

/*
 * Float properties stay float, double ones are written in double.  z:30
 * takes (x, y) to (x cos 30 - y sin 30, x sin 30 + y cos 30), with cos 30 =
 * sqrt(3) / 2 and sin 30 = 1/2 exactly; each rotated component must be
 * within 1 ulp of |p| for float storage and 3 ulp of |p| for double
 * storage (the man page's accuracy), written in its shortest form; the
 * uchar and the zero z are copied as written.
 */
static void
test_ply_ascii_precision(void **state)
{
	static const long double c = 0.86602540378443864676372317075294L;
	/* Per row: x, y (float, |p| = 1 and 2) and nx, ny (double, |n| = 1). */
	const long double want[2][4] = { { c, 0.5L, c, 0.5L },
	    { 2 * c, 1, -0.5L, c } };
	const long double bound[2][4] = {
	    { 0x1p-23L, 0x1p-23L, 3 * 0x1p-52L, 3 * 0x1p-52L },
	    { 0x1p-22L, 0x1p-22L, 3 * 0x1p-52L, 3 * 0x1p-52L } };
	static const char *const kept[2] = { "7", "8" };
	char in[1024];
	struct result r;
	const char *line;
	int row;

	(void)state;
	snprintf(in, sizeof(in), "%s3 0 1 1\n1 7 0 0 1 0 0\n2 8 0 0 0 1 0\n",
	    ply_ascii_header);
	r = run(PLY, in, strlen(in), deg(0, 0, 1, 30), NULL, 0);
	assert_int_equal(r.status, QR_OK);
	/* The header and the face are copied. */
	assert_memory_equal(r.out, in, strlen(ply_ascii_header) + 8);
	line = r.out + strlen(ply_ascii_header) + 8;
	for (row = 0; row < 2; row++) {
		const char *tok[7];
		size_t len[7];
		int k = 0;
		const char *p = line;

		while (k < 7 && *p != '\n' && *p != '\0') {
			tok[k] = p;
			while (*p != ' ' && *p != '\n' && *p != '\0')
				p++;
			len[k] = (size_t)(p - tok[k]);
			k++;
			if (*p == ' ')
				p++;
		}
		assert_int_equal(k, 7);
		assert_int_equal(*p, '\n');
		assert_rotated_token(tok[0], len[0], 1, want[row][0],
		    bound[row][0]);
		assert_true(len[1] == 1 && tok[1][0] == kept[row][0]);
		assert_rotated_token(tok[2], len[2], 1, want[row][1],
		    bound[row][1]);
		assert_true(len[3] == 1 && tok[3][0] == '0');
		assert_rotated_token(tok[4], len[4], 0, want[row][2],
		    bound[row][2]);
		assert_rotated_token(tok[5], len[5], 0, want[row][3],
		    bound[row][3]);
		assert_true(len[6] == 1 && tok[6][0] == '0');
		line = p + 1;
	}
	assert_int_equal(*line, '\0');
	free(r.out);
}

/* A binary record: x at 0, y at 5 and z at 9 (not packed), then normals. */
static void
test_ply_binary_layouts(void **state)
{
	static const char header[] =
	    "ply\nformat binary_big_endian 1.0\nelement vertex 3\n"
	    "property float x\nproperty uchar gap\nproperty float y\n"
	    "property float z\nproperty float nx\nproperty float ny\n"
	    "property float nz\nelement tail 1\nproperty list uchar ushort "
	    "idx\nend_header\n";
	unsigned char in[512], want[512];
	size_t h = strlen(header), rec = 25, i, k;
	struct result r;

	(void)state;
	memcpy(in, header, h);
	for (i = 0; i < 3; i++) {
		/* (x, y, z) = (i, 2i, -3), normal (0, 1, 0), big-endian. */
		float v[6] = { (float)i, (float)(2 * i), -3, 0, 1, 0 };
		size_t at[6] = { 0, 5, 9, 13, 17, 21 };

		in[h + i * rec + 4] = (unsigned char)(0xa0 + i);
		for (k = 0; k < 6; k++) {
			uint32_t u;

			memcpy(&u, &v[k], 4);
			u = __builtin_bswap32(u);
			memcpy(in + h + i * rec + at[k], &u, 4);
		}
	}
	memcpy(in + h + 3 * rec, "\x02\x00\x01\x00\x02trailing", 13);
	memcpy(want, in, h + 3 * rec + 13);
	/* z:90: (x, y, z) -> (-y, x, z); normal (0,1,0) -> (-1, 0, 0). */
	for (i = 0; i < 3; i++) {
		float v[6] = { i == 0 ? 0.0f : -(float)(2 * i), (float)i, -3,
		    -1, 0, 0 };
		size_t at[6] = { 0, 5, 9, 13, 17, 21 };

		for (k = 0; k < 6; k++) {
			uint32_t u;

			memcpy(&u, &v[k], 4);
			u = __builtin_bswap32(u);
			memcpy(want + h + i * rec + at[k], &u, 4);
		}
	}
	r = run(PLY, in, h + 3 * rec + 13, deg(0, 0, 1, 90), NULL, 0);
	assert_int_equal(r.status, QR_OK);
	assert_int_equal(r.len, h + 3 * rec + 13);
	assert_memory_equal(r.out, want, r.len);
	assert_int_equal(r.job.points, 3);
	free(r.out);
}

/* Integer coordinates: quarter-turns move the tokens exactly. */
static void
test_ply_integers(void **state)
{
	static const char ascii[] = "ply\nformat ascii 1.0\nelement vertex 2\n"
	    "property short x\nproperty short y\nproperty short z\n"
	    "end_header\n1 -2 3\n-5 0 5\n";
	struct qr_vec3 pivot = { 1, 0, 0 };

	(void)state;
	/* z:180 takes (x, y, z) to (-x, -y, z). */
	expect_text(PLY, ascii, deg(0, 0, 1, 180), NULL, 0,
	    "ply\nformat ascii 1.0\nelement vertex 2\n"
	    "property short x\nproperty short y\nproperty short z\n"
	    "end_header\n-1 2 3\n5 0 5\n");
	/* About (1, 0, 0): x' = 2 - x, a whole-number shift. */
	expect_text(PLY, ascii, deg(0, 0, 1, 180), &pivot, 0,
	    "ply\nformat ascii 1.0\nelement vertex 2\n"
	    "property short x\nproperty short y\nproperty short z\n"
	    "end_header\n1 2 3\n7 0 5\n");
}

static void
test_ply_integer_refusals(void **state)
{
	static const char shorts[] = "ply\nformat ascii 1.0\nelement vertex 1\n"
	    "property short x\nproperty short y\nproperty short z\n"
	    "end_header\n-32768 0 5\n";
	static const char uchar[] = "ply\nformat ascii 1.0\nelement vertex 1\n"
	    "property uchar x\nproperty uchar y\nproperty uchar z\n"
	    "end_header\n1 2 3\n";

	(void)state;
	/* -(-32768) does not fit a short. */
	expect_error(PLY, shorts, strlen(shorts), deg(0, 0, 1, 180),
	    QR_ERR_UNSUPPORTED, 0, "does not fit its type");
	/* -2 does not fit a uchar. */
	expect_error(PLY, uchar, strlen(uchar), deg(0, 0, 1, 90),
	    QR_ERR_UNSUPPORTED, 0, "does not fit its type");
	expect_error(PLY, uchar, strlen(uchar), deg(0, 0, 1, 45),
	    QR_ERR_UNSUPPORTED, 0, "quarter-turns");
}

/*
 * A binary PLY of n records: x, y, z, nx, ny, nz and a float "quality"
 * (not a coordinate), then four uchars (32 bytes a record, every
 * coordinate a whole word), or with a leading uchar "flag" instead of the
 * four (29 bytes, no coordinate word-aligned).  Coordinate value index bad
 * (record * 6 + component) is NaN, or none if bad < 0; quality is NaN and
 * the uchars 0xff in every record.  *header is the header's length.
 */
static unsigned char *
ply_records(size_t n, int aligned, long bad, size_t *len, size_t *header)
{
	char head[512];
	size_t size = aligned ? 32 : 29, i, k;
	unsigned char *b;
	float nan = NAN;

	*header = (size_t)snprintf(head, sizeof(head), "ply\n"
	    "format binary_little_endian 1.0\nelement vertex %zu\n%s"
	    "property float x\nproperty float y\nproperty float z\n"
	    "property float nx\nproperty float ny\nproperty float nz\n"
	    "property float quality\n%send_header\n", n,
	    aligned ? "" : "property uchar flag\n", aligned ?
	    "property uchar r\nproperty uchar g\nproperty uchar b\n"
	    "property uchar a\n" : "");
	*len = *header + n * size;
	b = malloc(*len);
	assert_non_null(b);
	memcpy(b, head, *header);
	for (i = 0; i < n; i++) {
		unsigned char *r = b + *header + i * size;
		size_t at = aligned ? 0 : 1;

		memset(r, 0xff, size);
		for (k = 0; k < 6; k++) {
			float v = (long)(6 * i + k) == bad ? nan :
			    (float)(i % 7) - 3.0f + 0.25f * (float)k;

			memcpy(r + at + 4 * k, &v, 4);
		}
		memcpy(r + at + 24, &nan, 4);
	}
	return b;
}

/*
 * A quarter-turn about z of many records, over several of ply_binary.c's blocks
 * and reader refills (29 and 32 bytes a record, so blocks end inside
 * records): x and y (and nx, ny) move exactly, every other byte stays.
 * The expected bytes are made here by swapping and negating the floats.
 */
static void
test_ply_binary_many_blocks(void **state)
{
	const size_t n = 200000;
	size_t len, header, i;
	int aligned;

	(void)state;
	for (aligned = 0; aligned < 2; aligned++) {
		unsigned char *b = ply_records(n, aligned, -1, &len, &header);
		unsigned char *want = malloc(len);
		size_t size = aligned ? 32 : 29, at = aligned ? 0 : 1;
		struct result r;
		int g;

		assert_non_null(want);
		memcpy(want, b, len);
		for (i = 0; i < n; i++)
			for (g = 0; g < 2; g++) {
				unsigned char *c = want + header + i * size +
				    at + 12 * g;
				float x, y;

				memcpy(&x, c, 4);
				memcpy(&y, c + 4, 4);
				/* Negating a zero leaves it unsigned. */
				y = y == 0 ? y : -y;
				memcpy(c, &y, 4);
				memcpy(c + 4, &x, 4);
			}
		r = run(PLY, b, len, deg(0, 0, 1, 90), NULL, 0);
		if (r.status != QR_OK)
			fail_msg("aligned %d: %s", aligned, r.job.diag.msg);
		assert_int_equal(r.len, len);
		assert_memory_equal(r.out, want, len);
		free(r.out);
		free(want);
		free(b);
	}
}

/*
 * Non-finite coordinates are found in any record, on both sides of the
 * check's 256-record blocks, word-aligned or not, and nothing else counts:
 * a NaN quality and 0xff bytes beside the coordinates pass.
 */
static void
test_ply_binary_finite_check(void **state)
{
	static const long bad[] = { 0, 5, 6 * 255 + 2, 6 * 256, 6 * 256 + 4,
	    6 * 511 + 5, 6 * 999 };
	const size_t n = 1000;
	size_t len, header, i;
	int aligned;

	(void)state;
	for (aligned = 0; aligned < 2; aligned++) {
		unsigned char *b = ply_records(n, aligned, -1, &len, &header);
		struct result r = run(PLY, b, len, deg(0, 0, 1, 90), NULL, 0);

		if (r.status != QR_OK)
			fail_msg("aligned %d: %s", aligned, r.job.diag.msg);
		assert_int_equal(r.len, len);
		free(r.out);
		free(b);
		for (i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
			size_t size = aligned ? 32 : 29, rec = bad[i] / 6;
			uint64_t at = header + rec * size + (aligned ? 0 : 1) +
			    4 * (bad[i] % 6);

			b = ply_records(n, aligned, bad[i], &len, &header);
			r = run(PLY, b, len, deg(0, 0, 1, 30), NULL, 0);
			if (r.status != QR_ERR_PARSE || !r.job.diag.has_offset ||
			    r.job.diag.offset != at ||
			    strstr(r.job.diag.msg, "not finite") == NULL)
				fail_msg("aligned %d, NaN %ld: status %d, offset "
				    "%llu (expected %llu): %s", aligned, bad[i],
				    r.status,
				    (unsigned long long)r.job.diag.offset,
				    (unsigned long long)at, r.job.diag.msg);
			free(b);
		}
	}
}

static void
test_ply_errors(void **state)
{
	static const char truncated[] = "ply\nformat binary_little_endian 1.0\n"
	    "element vertex 2\nproperty float x\nproperty float y\n"
	    "property float z\nend_header\n0123456789ab01234";
	static const char nan_ascii[] = "ply\nformat ascii 1.0\n"
	    "element vertex 1\nproperty float x\nproperty float y\n"
	    "property float z\nend_header\n1 nan 2\n";
	static const char cr_header[] = "ply\rformat ascii 1.0\r"
	    "element vertex 1\rproperty float x\rproperty float y\r"
	    "property float z\rend_header\r1 2 3\r";

	(void)state;
	expect_error(PLY, truncated, strlen(truncated), deg(0, 0, 1, 90),
	    QR_ERR_PARSE, 0, "file ends inside the vertex element");
	expect_error(PLY, nan_ascii, strlen(nan_ascii), deg(0, 0, 1, 30),
	    QR_ERR_PARSE, 8, "not finite");
	expect_error(PLY, "ply\nformat ascii 2.0\n", 21, deg(0, 0, 1, 90),
	    QR_ERR_PARSE, 2, "expected 'format TYPE 1.0'");
	expect_error(PLY, "plyx\n", 5, deg(0, 0, 1, 90), QR_ERR_PARSE, 1,
	    "signature");
	expect_text(PLY, cr_header, deg(0, 0, 1, 90), NULL, 0,
	    "ply\rformat ascii 1.0\r"
	    "element vertex 1\rproperty float x\rproperty float y\r"
	    "property float z\rend_header\r-2 1 3\r");
}

/* A binary float that would overflow is refused, not written as inf. */
static void
test_ply_float_overflow_refused(void **state)
{
	static const char header[] = "ply\nformat binary_little_endian 1.0\n"
	    "element vertex 1\nproperty float x\nproperty float y\n"
	    "property float z\nend_header\n";
	float xyz[3] = { 3e38f, 3e38f, 0 };
	unsigned char in[256];
	size_t h = strlen(header);

	(void)state;
	memcpy(in, header, h);
	memcpy(in + h, xyz, 12);
	expect_error(PLY, (const char *)in, h + 12, deg(0, 0, 1, 45),
	    QR_ERR_UNSUPPORTED, 0, "does not fit its type");
}

/*
 * The check after rotating is skipped only where it cannot find anything:
 * coordinates below 2^125 and a translation below 2^100.  Just below, a
 * 45-degree turn fits; small coordinates about a far pivot overflow
 * through the translation and are refused all the same.
 */
static void
test_ply_float_overflow_bounds(void **state)
{
	static const char header[] = "ply\nformat binary_little_endian 1.0\n"
	    "element vertex 1\nproperty float x\nproperty float y\n"
	    "property float z\nend_header\n";
	const struct qr_vec3 far = { 3e38, 0, 0 };
	float xyz[3] = { 4e37f, 4e37f, 0 }, out[3];
	unsigned char in[256];
	size_t h = strlen(header);
	struct result r;

	(void)state;
	memcpy(in, header, h);
	memcpy(in + h, xyz, 12);
	r = run(PLY, in, h + 12, deg(0, 0, 1, 45), NULL, 0);
	assert_int_equal(r.status, QR_OK);
	memcpy(out, r.out + h, 12);
	assert_true(isfinite(out[1]) && fabs((double)out[1] - 4e37 * sqrt(2)) < 1e32);
	free(r.out);
	xyz[0] = 1;
	xyz[1] = 0;
	memcpy(in + h, xyz, 12);
	r = run(PLY, in, h + 12, deg(0, 0, 1, 180), &far, 0);
	if (r.status != QR_ERR_UNSUPPORTED ||
	    strstr(r.job.diag.msg, "does not fit its type") == NULL)
		fail_msg("status %d: %s", r.status, r.job.diag.msg);
}

/* A header without end_header is refused, however the reader buffers. */
static void
test_ply_header_too_long(void **state)
{
	size_t n = 2u << 20;
	char *in = malloc(n);

	(void)state;
	memset(in, 'x', n);
	memcpy(in, "ply\nformat ascii 1.0\ncomment ", 30);
	/* 3000 doubles past the 1 MiB header limit, not onto it. */
	reader_cap = 3000;
	expect_error(PLY, in, n, deg(0, 0, 1, 90), QR_ERR_UNSUPPORTED, 0,
	    "over the limit ply-header=1048576");
	reader_cap = 4096;
	free(in);
}

/*
 * Runs input under the default limits, expecting QR_ERR_UNSUPPORTED for
 * limit id, then with that limit set to raised, expecting success; a
 * tiny limit applied to the defaults' run is checked by the first.
 */
static void
expect_limit(enum fmt f, const char *input, size_t len, enum qr_limit id,
    uint64_t lowered, uint64_t raised)
{
	struct qr_limits limits;
	struct result r;
	char name[64];

	qr_limits_default(&limits);
	limits.value[id] = lowered;
	run_limits = &limits;
	r = run(f, input, len, deg(0, 0, 1, 90), NULL, 0);
	snprintf(name, sizeof(name), "over the limit %s=%llu",
	    qr_limit_describe(id)->name, (unsigned long long)lowered);
	if (r.status != QR_ERR_UNSUPPORTED || r.job.diag.limit != id ||
	    strstr(r.job.diag.msg, name) == NULL)
		fail_msg("lowered %s: status %d, limit %d: %s", name, r.status,
		    r.job.diag.limit, r.job.diag.msg);
	limits.value[id] = raised;
	r = run(f, input, len, deg(0, 0, 1, 90), NULL, 0);
	run_limits = NULL;
	if (r.status != QR_OK)
		fail_msg("raised %s: status %d: %s", qr_limit_describe(id)->name,
		    r.status, r.job.diag.msg);
	if (r.len == 0)
		fail_msg("raised %s: empty output", qr_limit_describe(id)->name);
	free(r.out);
}

/*
 * Each PLY and OBJ limit refuses a legitimate input just over it and
 * lets it through when raised, whatever the module's block size.
 */
static void
test_limits(void **state)
{
	size_t n = 6u << 20, h, i;
	char *in = malloc(n + 64), *p;
	static const char face_ascii[] = "ply\nformat ascii 1.0\n"
	    "element vertex 1\nproperty float x\nproperty float y\n"
	    "property float z\nelement face 1\n"
	    "property list uint int vertex_indices\nend_header\n1 2 3\n";
	static const char face_binary[] = "ply\nformat binary_little_endian "
	    "1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
	    "property float z\nelement face 1\n"
	    "property list uint int vertex_indices\nend_header\n";
	uint32_t count = 600000, zero = 0;
	float xyz[3] = { 1, 2, 3 };

	(void)state;
	/* A 2 MiB header of comments: over 1 MiB, under 4 MiB. */
	p = in;
	p += sprintf(p, "ply\nformat ascii 1.0\n");
	while ((size_t)(p - in) < (2u << 20))
		p += sprintf(p, "comment %0100d\n", 0);
	p += sprintf(p, "element vertex 1\nproperty float x\n"
	    "property float y\nproperty float z\nend_header\n1 2 3\n");
	expect_limit(PLY, in, (size_t)(p - in), QR_LIMIT_PLY_HEADER, 1u << 20,
	    4u << 20);

	/* An ascii face of 600000 indices, about 1.2 MiB. */
	h = strlen(face_ascii);
	memcpy(in, face_ascii, h);
	p = in + h;
	p += sprintf(p, "%u", (unsigned)count);
	for (i = 0; i < count; i++) {
		*p++ = ' ';
		*p++ = '0';
	}
	*p++ = '\n';
	expect_limit(PLY, in, (size_t)(p - in), QR_LIMIT_PLY_RECORD, 1u << 20,
	    2u << 20);

	/* The same face in binary: 2.4 MB. */
	h = strlen(face_binary);
	memcpy(in, face_binary, h);
	memcpy(in + h, xyz, 12);
	memcpy(in + h + 12, &count, 4);
	for (i = 0; i < count; i++)
		memcpy(in + h + 16 + 4 * i, &zero, 4);
	expect_limit(PLY, in, h + 16 + 4 * (size_t)count, QR_LIMIT_PLY_RECORD,
	    1u << 20, 4u << 20);

	/* A v statement of 5 MiB, its coordinates padded with blanks. */
	memcpy(in, "v 1 2 3", 7);
	memset(in + 7, ' ', (5u << 20) - 8);
	in[(5u << 20) - 1] = '\n';
	expect_limit(OBJ, in, 5u << 20, QR_LIMIT_OBJ_STATEMENT, 4u << 20,
	    8u << 20);
	free(in);
}

/* A header of LF lines may still end its last line with CR LF. */
static void
test_ply_crlf_end_header(void **state)
{
	static const char header[] = "ply\nformat binary_little_endian 1.0\n"
	    "element vertex 1\nproperty float x\nproperty float y\n"
	    "property float z\nend_header\r\n";
	float in_xyz[3] = { 1, 2, 3 }, want_xyz[3] = { -2, 1, 3 };
	unsigned char in[256], want[256];
	size_t h = strlen(header);
	struct result r;

	(void)state;
	memcpy(in, header, h);
	memcpy(in + h, in_xyz, 12);
	memcpy(want, header, h);
	memcpy(want + h, want_xyz, 12);
	r = run(PLY, in, h + 12, deg(0, 0, 1, 90), NULL, 0);
	assert_int_equal(r.status, QR_OK);
	assert_int_equal(r.len, h + 12);
	assert_memory_equal(r.out, want, h + 12);
	free(r.out);
}

/* --- Shared pieces. --- */

static void
test_numtext(void **state)
{
	struct qr_num n;
	char buf[QR_NUM_MAX];

	(void)state;
	assert_int_equal(qr_num_scan("-0.000", "-0.000" + 6, 0, &n), 1);
	assert_int_equal(n.digits, 0);
	assert_int_equal(n.length, 6);
	assert_int_equal(qr_num_scan("+12.50e1x", "+12.50e1x" + 9, 1, &n), 1);
	assert_int_equal(n.length, 8);
	assert_true(n.digits >= 1 && n.digits <= 9);
	assert_true(n.value == 125 && n.has_double);
	assert_int_equal(qr_num_scan("0.00000000000", "0.00000000000" + 13, 0,
	    &n), 1);
	assert_int_equal(n.digits, 0);
	assert_int_equal(qr_num_scan("-1.234567890", "-1.234567890" + 12, 0,
	    &n), 1);
	assert_int_equal(n.digits, 10);
	assert_true(n.has_double);
	assert_int_equal(qr_num_scan("1e39", "1e39" + 4, 0, &n), 1);
	assert_true(n.finite && n.has_double && n.value == 1e39);
	assert_int_equal(qr_num_scan("1e999", "1e999" + 5, 0, &n), 1);
	assert_false(n.finite);
	assert_int_equal(qr_num_scan("-Infinity", "-Infinity" + 9, 0, &n), 1);
	assert_false(n.finite);
	assert_int_equal(n.length, 9);
	assert_int_equal(qr_num_scan("x", "x" + 1, 0, &n), 0);
	/* 0.1 as a float is 0.100000001490116...; shortest is "0.1". */
	assert_int_equal(qr_num_format_f32(0.1f, 0, buf), 3);
	assert_string_equal(buf, "0.1");
	assert_int_equal(qr_num_format_f64(0.1, 0, buf), 3);
	assert_int_equal(qr_num_format_f64(-0.0, 0, buf), 1);
	assert_string_equal(buf, "0");
	qr_num_format_f64(1.0 / 3, 4, buf);
	assert_string_equal(buf, "0.3333");
	qr_num_format_f32(1e-7f, 0, buf);
	assert_string_equal(buf, "1e-07");
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_obj_quarter_turn_moves_tokens),
		cmocka_unit_test(test_obj_continuation),
		cmocka_unit_test(test_obj_general_rotation),
		cmocka_unit_test(test_obj_pivot),
		cmocka_unit_test(test_obj_float_overflow_widens),
		cmocka_unit_test(test_obj_identity),
		cmocka_unit_test(test_obj_long_lines),
		cmocka_unit_test(test_obj_many_lines),
		cmocka_unit_test(test_obj_errors),
		cmocka_unit_test(test_longest_token_turns_twice),
		cmocka_unit_test(test_verify_stream),
		cmocka_unit_test(test_verify_binary),
		cmocka_unit_test(test_ply_ascii_quarter_turn),
		cmocka_unit_test(test_ply_ascii_precision),
		cmocka_unit_test(test_ply_binary_layouts),
		cmocka_unit_test(test_ply_integers),
		cmocka_unit_test(test_ply_integer_refusals),
		cmocka_unit_test(test_ply_binary_finite_check),
		cmocka_unit_test(test_ply_binary_many_blocks),
		cmocka_unit_test(test_ply_errors),
		cmocka_unit_test(test_ply_crlf_end_header),
		cmocka_unit_test(test_ply_header_too_long),
		cmocka_unit_test(test_limits),
		cmocka_unit_test(test_ply_float_overflow_refused),
		cmocka_unit_test(test_ply_float_overflow_bounds),
		cmocka_unit_test(test_numtext),
	};

	return cmocka_run_group_tests_name("formats", tests, NULL, NULL);
}
