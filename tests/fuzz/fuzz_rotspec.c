/*
 * libFuzzer harness for the rotation options (qr_rotspec_parse and
 * qr_rotspec_vector, src/core/rotspec.c) and the number parsers under them
 * (qr_parse_number and qr_parse_numbers, src/core/parse.c).
 *
 * The input is cut at newlines and NUL bytes into NUL-terminated
 * arguments, and each goes to every parser:
 *
 *	- every rotation option kind: a usage or degenerate status with a
 *	  message that ends inside its struct qr_diag and says something,
 *	  or a finite rotation checked against an independent one;
 *	- qr_parse_number, against an independent scanner of the grammar
 *	  parse.h gives (the same length, the value strtod gives);
 *	- qr_parse_numbers for several counts, against qr_parse_number
 *	  field by field, into arrays of exactly the given size.
 *
 * Every rotation parsed is prepared by qr_rotation_init, with and without
 * a pivot, and checked: an orthonormal matrix with determinant 1 (within
 * 1e-12) that agrees with the quaternion's; a signed permutation exactly
 * 0 and +-1 where is_permutation is set; the pivot kept in place; and the
 * same bits from every kernel on a batch of vectors.
 */
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "parse.h"
#include "quatrot/kernel.h"
#include "quatrot/quat.h"
#include "rotspec.h"

/* Inputs above this are skipped; an argument is at most this long. */
#define INPUT_MAX	4096
#define TOLERANCE	1e-12
/* Vectors per kernel batch: more than one SIMD block, and a tail. */
#define BATCH		37

static enum qr_kernel kernels[QR_KERNEL_COUNT];
static int	 nkernels;

static void	fail(const char *, const char *, ...)
		    __attribute__((format(printf, 2, 3), noreturn));

/* Prints the broken invariant with the argument, and aborts. */
static void
fail(const char *arg, const char *fmt, ...)
{
	va_list ap;

	fputs("fuzz invariant broken: ", stderr);
	va_start(ap, fmt);
	vfprintf(stderr, fmt, ap);
	va_end(ap);
	fprintf(stderr, "\nargument: '%.300s'\n", arg);
	abort();
}

static int
finite_quat(struct qr_quat q)
{
	return isfinite(q.w) && isfinite(q.x) && isfinite(q.y) &&
	    isfinite(q.z);
}

/*
 * The length of the number at s by parse.h's grammar: an optional sign,
 * digits with an optional fraction (at least one digit in all), and an
 * optional exponent that counts only if it has a digit.  0 if none.
 */
static size_t
grammar_length(const char *s)
{
	size_t i = 0, mantissa = 0, j;

	if (s[i] == '+' || s[i] == '-')
		i++;
	for (; s[i] >= '0' && s[i] <= '9'; i++)
		mantissa++;
	if (s[i] == '.')
		for (i++; s[i] >= '0' && s[i] <= '9'; i++)
			mantissa++;
	if (mantissa == 0)
		return 0;
	if (s[i] != 'e' && s[i] != 'E')
		return i;
	j = i + 1;
	if (s[j] == '+' || s[j] == '-')
		j++;
	if (s[j] < '0' || s[j] > '9')
		return i;
	while (s[j] >= '0' && s[j] <= '9')
		j++;
	return j;
}

/* strtod of s[0, n), which holds a number by the grammar. */
static double
reference_value(const char *s, size_t n)
{
	char *copy = malloc(n + 1), *end;
	double v;

	if (copy == NULL)
		fail(s, "out of memory");
	memcpy(copy, s, n);
	copy[n] = '\0';
	v = strtod(copy, &end);
	if (end != copy + n)
		fail(s, "strtod stopped at %zu of %zu", (size_t)(end - copy),
		    n);
	free(copy);
	return v;
}

/* Whether two doubles are the same value (-0 and 0 apart). */
static int
same_double(double a, double b)
{
	return memcmp(&a, &b, sizeof(a)) == 0;
}

static void
check_number(const char *arg)
{
	const char *end = NULL;
	size_t n = grammar_length(arg);
	double v = 0, want;
	qr_status st;

	st = qr_parse_number(arg, &end, &v);
	if (n == 0) {
		if (st != QR_ERR_USAGE)
			fail(arg, "qr_parse_number: status %d for no number",
			    (int)st);
		return;
	}
	/* parse.c copies the number into 512 bytes: longer is refused. */
	if (n >= 512) {
		if (st != QR_ERR_USAGE)
			fail(arg, "qr_parse_number: status %d for a number of "
			    "%zu characters", (int)st, n);
		return;
	}
	want = reference_value(arg, n);
	if (isinf(want)) {
		if (st != QR_ERR_DEGENERATE)
			fail(arg, "qr_parse_number: status %d for an overflow",
			    (int)st);
		return;
	}
	if (st != QR_OK)
		fail(arg, "qr_parse_number: status %d for a number", (int)st);
	if (end != arg + n)
		fail(arg, "qr_parse_number: %td characters, the grammar says "
		    "%zu", end - arg, n);
	if (!same_double(v, want))
		fail(arg, "qr_parse_number: %.17g, strtod says %.17g", v,
		    want);
}

/* Field i of a comma-separated list, as a new string. */
static char *
field_copy(const char *s, size_t i)
{
	const char *end;
	char *copy;

	while (i-- > 0)
		s = strchr(s, ',') + 1;
	end = strchr(s, ',');
	if (end == NULL)
		end = s + strlen(s);
	if ((copy = malloc((size_t)(end - s) + 1)) == NULL)
		abort();
	memcpy(copy, s, (size_t)(end - s));
	copy[end - s] = '\0';
	return copy;
}

static void
check_numbers(const char *arg, size_t n)
{
	size_t fields = 1, got = SIZE_MAX, bad = SIZE_MAX, i;
	double *out = malloc(n * sizeof(double));
	qr_status st, want = QR_OK;
	const char *p;

	if (out == NULL)
		abort();
	for (p = arg; *p != '\0'; p++)
		fields += *p == ',';
	st = qr_parse_numbers(arg, out, n, &got, &bad);
	if (got != fields)
		fail(arg, "qr_parse_numbers: %zu fields, there are %zu", got,
		    fields);
	if (fields != n) {
		if (st != QR_ERR_USAGE)
			fail(arg, "qr_parse_numbers: status %d for %zu fields "
			    "of %zu", (int)st, fields, n);
		free(out);
		return;
	}
	/* Field by field: the first that fails decides. */
	for (i = 0; i < n && want == QR_OK; i++) {
		char *f = field_copy(arg, i);
		const char *end;
		double v;

		want = qr_parse_number(f, &end, &v);
		if (want == QR_OK && *end != '\0')
			want = QR_ERR_USAGE;
		if (want == QR_OK && st == QR_OK && !same_double(v, out[i]))
			fail(arg, "qr_parse_numbers: field %zu is %.17g, "
			    "alone %.17g", i, out[i], v);
		if (want != QR_OK && st == want && bad != i)
			fail(arg, "qr_parse_numbers: bad field %zu, it is "
			    "%zu", bad, i);
		free(f);
	}
	if (st != want)
		fail(arg, "qr_parse_numbers: status %d, field by field %d",
		    (int)st, (int)want);
	free(out);
}

/* Each entry of a, b within TOLERANCE. */
static int
near_mat(const double a[9], const double b[9])
{
	int i;

	for (i = 0; i < 9; i++)
		if (!(fabs(a[i] - b[i]) <= TOLERANCE))
			return 0;
	return 1;
}

/*
 * A batch of vectors through every kernel, as floats and doubles, packed
 * and strided: the same bits as the scalar reference.
 */
static void
check_kernels(const char *arg, const struct qr_rotation *rot)
{
	static float f32[QR_KERNEL_COUNT][BATCH * 4];
	static double f64[QR_KERNEL_COUNT][BATCH * 3];
	int k, i;

	for (k = 0; k < nkernels; k++) {
		for (i = 0; i < BATCH * 4; i++)
			f32[k][i] = (float)((i * 7919) % 2003 - 1001) / 8.0f;
		for (i = 0; i < BATCH * 3; i++)
			f64[k][i] = ((i * 104729) % 40009 - 20004) / 16.0;
		if (qr_kernel_select(kernels[k]) != QR_OK)
			fail(arg, "cannot select kernel %s",
			    qr_kernel_name(kernels[k]));
		qr_rotate(rot, QR_POINTS, QR_F32, f32[k], BATCH / 2,
		    3 * sizeof(float));
		qr_rotate(rot, QR_DIRECTIONS, QR_F32,
		    f32[k] + 3 * (BATCH / 2), BATCH / 4, 4 * sizeof(float));
		qr_rotate(rot, QR_POINTS, QR_F64, f64[k], BATCH,
		    3 * sizeof(double));
		if (k > 0 && (memcmp(f32[k], f32[0], sizeof(f32[0])) != 0 ||
		    memcmp(f64[k], f64[0], sizeof(f64[0])) != 0))
			fail(arg, "kernel %s differs from %s",
			    qr_kernel_name(kernels[k]),
			    qr_kernel_name(kernels[0]));
	}
	(void)qr_kernel_select(QR_KERNEL_AUTO);
}

/* The invariants of the rotation prepared from a parsed quaternion. */
static void
check_rotation(const char *arg, struct qr_quat q)
{
	static const struct qr_vec3 pivot = { 1, 2, 3 };
	struct qr_rotation rot, moved;
	struct qr_mat3 mq, mr;
	const double *r;
	double rrt[9], det, n;
	int i, j, k, used[3] = { 0, 0, 0 };

	if (qr_rotation_init(q, NULL, &rot) != QR_OK)
		fail(arg, "qr_rotation_init refused [%.17g %.17g %.17g %.17g]",
		    q.w, q.x, q.y, q.z);
	r = rot.r.m;
	for (i = 0; i < 3; i++)
		for (j = 0; j < 3; j++) {
			double s = 0;

			for (k = 0; k < 3; k++)
				s += r[3 * i + k] * r[3 * j + k];
			rrt[3 * i + j] = s;
		}
	if (!near_mat(rrt, (double[9]){ 1, 0, 0, 0, 1, 0, 0, 0, 1 }))
		fail(arg, "the matrix is not orthonormal");
	det = r[0] * (r[4] * r[8] - r[5] * r[7]) -
	    r[1] * (r[3] * r[8] - r[5] * r[6]) +
	    r[2] * (r[3] * r[7] - r[4] * r[6]);
	if (!(fabs(det - 1) <= TOLERANCE))
		fail(arg, "the determinant is %.17g", det);
	n = qr_quat_norm(rot.q);
	if (!(fabs(n - 1) <= TOLERANCE) || !(rot.q.w >= 0))
		fail(arg, "rot.q [%.17g %.17g %.17g %.17g] is not unit with "
		    "w >= 0", rot.q.w, rot.q.x, rot.q.y, rot.q.z);
	if (qr_quat_to_mat3(q, &mq) != QR_OK ||
	    qr_quat_to_mat3(rot.q, &mr) != QR_OK)
		fail(arg, "qr_quat_to_mat3 refused a parsed rotation");
	if (!near_mat(mq.m, r) || !near_mat(mr.m, r))
		fail(arg, "the matrix is not the quaternion's");
	if (rot.t[0] != 0 || rot.t[1] != 0 || rot.t[2] != 0)
		fail(arg, "a translation without a pivot");
	if (rot.is_permutation) {
		for (i = 0; i < 3; i++) {
			if (rot.perm[i] < 0 || rot.perm[i] > 2 ||
			    used[rot.perm[i]]++ ||
			    (rot.sign[i] != 1 && rot.sign[i] != -1))
				fail(arg, "perm and sign are not a signed "
				    "permutation");
			for (j = 0; j < 3; j++)
				if (r[3 * i + j] != (j == rot.perm[i] ?
				    rot.sign[i] : 0.0) ||
				    !!signbit(r[3 * i + j]) != (j ==
				    rot.perm[i] && rot.sign[i] < 0))
					fail(arg, "a permutation entry r[%d] "
					    "is %.17g", 3 * i + j,
					    r[3 * i + j]);
		}
	}
	if (rot.is_identity && (!rot.is_permutation || rot.perm[0] != 0 ||
	    rot.perm[1] != 1 || rot.perm[2] != 2 || rot.sign[0] != 1 ||
	    rot.sign[1] != 1 || rot.sign[2] != 1))
		fail(arg, "is_identity for a matrix that is not I");

	if (qr_rotation_init(q, &pivot, &moved) != QR_OK)
		fail(arg, "qr_rotation_init refused a pivot");
	if (memcmp(moved.r.m, rot.r.m, sizeof(rot.r.m)) != 0 ||
	    moved.is_permutation != rot.is_permutation)
		fail(arg, "the pivot changed the matrix");
	{
		double p[3] = { pivot.x, pivot.y, pivot.z };

		for (i = 0; i < 3; i++) {
			double rp = r[3 * i] * p[0] + r[3 * i + 1] * p[1] +
			    r[3 * i + 2] * p[2];

			if (!(fabs(moved.t[i] - (p[i] - rp)) <= 8 * TOLERANCE))
				fail(arg, "t[%d] is %.17g, p - R p is %.17g",
				    i, moved.t[i], p[i] - rp);
		}
	}
	check_kernels(arg, &moved);
}

/*
 * One rotation option kind over one argument: a status of its own, and a
 * message (NUL-terminated within struct qr_diag) exactly when it fails.
 */
static void
check_spec(const char *arg, enum qr_rotspec kind)
{
	struct qr_diag why;
	struct qr_quat q;
	qr_status st;

	memset(&why, 0x5a, sizeof(why));
	st = qr_rotspec_parse(kind, arg, &q, &why);
	if (st != QR_OK) {
		if (st != QR_ERR_USAGE && st != QR_ERR_DEGENERATE)
			fail(arg, "kind %d: status %d", (int)kind, (int)st);
		if (memchr(why.msg, '\0', sizeof(why.msg)) == NULL ||
		    why.msg[0] == '\0')
			fail(arg, "kind %d: no message", (int)kind);
		return;
	}
	if (!finite_quat(q) || qr_quat_norm(q) == 0)
		fail(arg, "kind %d: parsed [%.17g %.17g %.17g %.17g]",
		    (int)kind, q.w, q.x, q.y, q.z);
	check_rotation(arg, q);
}

static void
check_vector(const char *arg)
{
	struct qr_vec3 v;
	struct qr_diag why;
	qr_status st;

	memset(&why, 0, sizeof(why));
	st = qr_rotspec_vector(arg, &v, &why);
	if (st == QR_OK) {
		if (!isfinite(v.x) || !isfinite(v.y) || !isfinite(v.z))
			fail(arg, "qr_rotspec_vector: not finite");
	} else if ((st != QR_ERR_USAGE && st != QR_ERR_DEGENERATE) ||
	    why.msg[0] == '\0') {
		fail(arg, "qr_rotspec_vector: status %d, message '%s'",
		    (int)st, why.msg);
	}
}

static void
check_argument(const char *arg)
{
	static const size_t counts[] = { 1, 2, 3, 4, 9 };
	size_t i, fields = 1;
	const char *p;
	int kind;

	for (kind = QR_SPEC_ROTATE; kind <= QR_SPEC_MATRIX; kind++)
		check_spec(arg, (enum qr_rotspec)kind);
	check_vector(arg);
	check_number(arg);
	for (i = 0; i < sizeof(counts) / sizeof(counts[0]); i++)
		check_numbers(arg, counts[i]);
	for (p = arg; *p != '\0'; p++)
		fields += *p == ',';
	if (fields > 4 && fields != 9 && fields <= 64)
		check_numbers(arg, fields);
}

int	LLVMFuzzerInitialize(int *, char ***);
int	LLVMFuzzerTestOneInput(const uint8_t *, size_t);

int
LLVMFuzzerInitialize(int *argc, char ***argv)
{
	int k;

	(void)argc;
	(void)argv;
	for (k = QR_KERNEL_SCALAR; k < QR_KERNEL_COUNT; k++)
		if (qr_kernel_available((enum qr_kernel)k))
			kernels[nkernels++] = (enum qr_kernel)k;
	return 0;
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	char *buf, *p, *end;

	if (size > INPUT_MAX)
		return 0;
	/* A copy of exactly size + 1 bytes, for ASan to guard. */
	if ((buf = malloc(size + 1)) == NULL)
		return 0;
	memcpy(buf, data, size);
	buf[size] = '\0';
	for (p = buf; p < buf + size; p++)
		if (*p == '\n')
			*p = '\0';
	for (p = buf; p <= buf + size; p = end + 1) {
		end = p + strlen(p);
		check_argument(p);
	}
	free(buf);
	return 0;
}
