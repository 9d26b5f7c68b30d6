/* The rotation options of the command line; see rotspec.h. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "parse.h"
#include "rotspec.h"

/* Copies comma-separated field number index of s into buf, shortened. */
static const char *
field(const char *s, size_t index, char *buf, size_t len)
{
	size_t n;

	while (index-- > 0 && strchr(s, ',') != NULL)
		s = strchr(s, ',') + 1;
	n = strcspn(s, ",");
	if (n >= len)
		n = len - 1;
	memcpy(buf, s, n);
	buf[n] = '\0';
	return buf;
}

/*
 * Parses n comma-separated numbers, naming what they are (e.g.
 * "W,X,Y,Z") in the message when they do not parse.
 */
static qr_status
numbers(const char *s, double *out, size_t n, const char *names,
    struct qr_diag *diag)
{
	char text[64];
	size_t got, bad;
	qr_status st;

	st = qr_parse_numbers(s, out, n, &got, &bad);
	if (st == QR_OK)
		return QR_OK;
	if (got != n)
		return qr_diag_set(diag, QR_ERR_USAGE, 0,
		    "expected %zu comma-separated numbers %s, got %zu in '%s'",
		    n, names, got, s);
	field(s, bad, text, sizeof(text));
	if (st == QR_ERR_DEGENERATE)
		return qr_diag_set(diag, st, 0, "'%s' is out of range", text);
	return qr_diag_set(diag, st, 0, "'%s' is not a number", text);
}

qr_status
qr_rotspec_vector(const char *arg, struct qr_vec3 *out, struct qr_diag *diag)
{
	static const char *const names[] = { "x", "y", "z" };
	double v[3];
	int i, negative = arg[0] == '-';
	qr_status st;

	for (i = 0; i < 3; i++) {
		if (strcmp(arg + negative, names[i]) == 0) {
			v[0] = v[1] = v[2] = 0;
			v[i] = negative ? -1 : 1;
			out->x = v[0];
			out->y = v[1];
			out->z = v[2];
			return QR_OK;
		}
	}
	if (strchr(arg, ',') == NULL)
		return qr_diag_set(diag, QR_ERR_USAGE, 0,
		    "'%s' is not an axis (x, y, z, -x, -y, -z or X,Y,Z)", arg);
	st = numbers(arg, v, 3, "X,Y,Z", diag);
	if (st != QR_OK)
		return st;
	out->x = v[0];
	out->y = v[1];
	out->z = v[2];
	return QR_OK;
}

/* Splits "a:b" at its only colon into two buffers. */
static qr_status
split_colon(const char *arg, const char *shape, char *left, char *right,
    size_t len, struct qr_diag *diag)
{
	const char *colon = strchr(arg, ':');

	if (colon == NULL || strchr(colon + 1, ':') != NULL)
		return qr_diag_set(diag, QR_ERR_USAGE, 0,
		    "expected %s with one ':', got '%s'", shape, arg);
	if ((size_t)(colon - arg) >= len || strlen(colon + 1) >= len)
		return qr_diag_set(diag, QR_ERR_USAGE, 0, "'%s' is too long", arg);
	memcpy(left, arg, (size_t)(colon - arg));
	left[colon - arg] = '\0';
	strcpy(right, colon + 1);
	return QR_OK;
}

/*
 * Parses an angle with an optional unit: "90", "90deg", "1.5rad",
 * "0.25turn".  *bare is set if no unit was written.
 */
static qr_status
angle(const char *s, double *value, enum qr_angle_unit *unit, int *bare,
    struct qr_diag *diag)
{
	const char *end;
	qr_status st;

	st = qr_parse_number(s, &end, value);
	if (st == QR_ERR_DEGENERATE)
		return qr_diag_set(diag, st, 0, "angle '%s' is out of range", s);
	if (st != QR_OK)
		return qr_diag_set(diag, st, 0, "'%s' is not an angle", s);
	*bare = *end == '\0';
	if (*end == '\0' || strcmp(end, "deg") == 0)
		*unit = QR_DEGREES;
	else if (strcmp(end, "rad") == 0)
		*unit = QR_RADIANS;
	else if (strcmp(end, "turn") == 0)
		*unit = QR_TURNS;
	else
		return qr_diag_set(diag, QR_ERR_USAGE, 0,
		    "unknown angle unit '%s' in '%s' (use deg, rad or turn)",
		    end, s);
	return QR_OK;
}

/* Whether a unit-less angle looks like radians meant: a fraction within 2 pi. */
static int
looks_like_radians(double a)
{
	return a != nearbyint(a) && fabs(a) <= 2 * 3.14159265358979323846;
}

/*
 * Writes the note for the unit-less angles list (n of them, separated by
 * commas, none with a unit) that were read as degrees.
 */
static void
note_radians(const char *list, size_t n, char *note, size_t notelen)
{
	char text[256], fixed[1024] = "";
	size_t i;

	for (i = 0; i < n; i++)
		snprintf(fixed + strlen(fixed), sizeof(fixed) - strlen(fixed),
		    "%s%srad", i > 0 ? "," : "", field(list, i, text,
		    sizeof(text)));
	if (notelen > 0)
		snprintf(note, notelen, "%s read as degrees; write %s for "
		    "radians", list, fixed);
}

/* "-r AXIS:ANGLE" in parts; the texts are kept for messages. */
struct rotate_spec {
	char			axis_text[256], angle_text[256];
	struct qr_vec3		axis;
	double			angle;
	enum qr_angle_unit	unit;
	int			bare;	/* the angle had no unit */
};

static qr_status
rotate_parts(const char *arg, struct rotate_spec *r, struct qr_diag *diag)
{
	qr_status st;

	if ((st = split_colon(arg, "AXIS:ANGLE", r->axis_text, r->angle_text,
	    sizeof(r->axis_text), diag)) != QR_OK ||
	    (st = qr_rotspec_vector(r->axis_text, &r->axis, diag)) !=
	    QR_OK)
		return st;
	return angle(r->angle_text, &r->angle, &r->unit, &r->bare, diag);
}

static qr_status
parse_rotate(const char *arg, struct qr_quat *out, struct qr_diag *diag,
    char *note, size_t notelen)
{
	struct rotate_spec r;
	qr_status st;

	if ((st = rotate_parts(arg, &r, diag)) != QR_OK)
		return st;
	if (qr_quat_from_axis_angle_units(r.axis, r.angle, r.unit, out) !=
	    QR_OK)
		return qr_diag_set(diag, QR_ERR_DEGENERATE, 0,
		    "the axis '%s' is zero", r.axis_text);
	if (r.bare && looks_like_radians(r.angle))
		note_radians(r.angle_text, 1, note, notelen);
	return QR_OK;
}

static qr_status
parse_quat(const char *arg, int scalar_last, struct qr_quat *out,
    struct qr_diag *diag)
{
	double v[4];
	qr_status st;

	st = numbers(arg, v, 4, scalar_last ? "X,Y,Z,W" : "W,X,Y,Z", diag);
	if (st != QR_OK)
		return st;
	*out = scalar_last ? qr_quat_make(v[3], v[0], v[1], v[2]) :
	    qr_quat_make(v[0], v[1], v[2], v[3]);
	if (qr_quat_norm(*out) == 0)
		return qr_diag_set(diag, QR_ERR_DEGENERATE, 0,
		    "the quaternion '%s' is zero", arg);
	return QR_OK;
}

static qr_status
parse_euler(const char *arg, struct qr_quat *out, struct qr_diag *diag,
    char *note, size_t notelen)
{
	char seq[256], list[256], text[256];
	double a[3];
	enum qr_angle_unit unit[3];
	size_t i;
	int bare[3], radians = 0;
	qr_status st;

	if ((st = split_colon(arg, "SEQ:A,B,C", seq, list, sizeof(seq),
	    diag)) != QR_OK)
		return st;
	if (qr_quat_from_euler(seq, (double[3]){ 0, 0, 0 }, QR_DEGREES,
	    out) != QR_OK)
		return qr_diag_set(diag, QR_ERR_USAGE, 0,
		    "'%s' is not an axis sequence (three of x, y, z, all "
		    "lowercase for extrinsic or all uppercase for intrinsic, "
		    "no two neighbours equal)", seq);
	i = 1;
	for (const char *p = list; *p != '\0'; p++)
		i += *p == ',';
	if (i != 3)
		return qr_diag_set(diag, QR_ERR_USAGE, 0,
		    "expected 3 comma-separated angles A,B,C, got %zu in '%s'",
		    i, list);
	for (i = 0; i < 3; i++) {
		if ((st = angle(field(list, i, text, sizeof(text)), &a[i],
		    &unit[i], &bare[i], diag)) != QR_OK)
			return st;
		if (unit[i] != unit[0])
			return qr_diag_set(diag, QR_ERR_USAGE, 0,
			    "the angles in '%s' must share one unit", list);
	}
	if (qr_quat_from_euler(seq, a, unit[0], out) != QR_OK)
		return qr_diag_set(diag, QR_ERR_DEGENERATE, 0,
		    "the angles '%s' are not finite", list);
	/* Radians meant: no unit, none beyond 2 pi, some not whole. */
	for (i = 0; i < 3; i++) {
		if (!bare[i] || fabs(a[i]) > 2 * 3.14159265358979323846)
			break;
		radians |= looks_like_radians(a[i]);
	}
	if (i == 3 && radians)
		note_radians(list, 3, note, notelen);
	return QR_OK;
}

static qr_status
parse_align(const char *arg, struct qr_quat *out, struct qr_diag *diag)
{
	char from_text[256], to_text[256];
	struct qr_vec3 from, to;
	qr_status st;

	if ((st = split_colon(arg, "FROM:TO", from_text, to_text,
	    sizeof(from_text), diag)) != QR_OK ||
	    (st = qr_rotspec_vector(from_text, &from, diag)) != QR_OK ||
	    (st = qr_rotspec_vector(to_text, &to, diag)) != QR_OK)
		return st;
	if (qr_vec3_norm(from) == 0)
		return qr_diag_set(diag, QR_ERR_DEGENERATE, 0,
		    "the direction '%s' is zero", from_text);
	if (qr_vec3_norm(to) == 0)
		return qr_diag_set(diag, QR_ERR_DEGENERATE, 0,
		    "the direction '%s' is zero", to_text);
	if (qr_quat_from_to(from, to, out) != QR_OK)
		return qr_diag_set(diag, QR_ERR_DEGENERATE, 0,
		    "cannot align '%s' with '%s'", from_text, to_text);
	return QR_OK;
}

static qr_status
parse_matrix(const char *arg, struct qr_quat *out, struct qr_diag *diag)
{
	struct qr_mat3 m;
	qr_status st;

	st = numbers(arg, m.m, 9, "R00,R01,...,R22", diag);
	if (st != QR_OK)
		return st;
	if (qr_mat3_to_quat(&m, QR_MATRIX_TOLERANCE, out) != QR_OK)
		return qr_diag_set(diag, QR_ERR_DEGENERATE, 0,
		    "the matrix is not a rotation (orthonormal with "
		    "determinant +1 to within %g)", QR_MATRIX_TOLERANCE);
	return QR_OK;
}

qr_status
qr_rotspec_rotate_part(const char *arg, unsigned long k, unsigned long n,
    struct qr_quat *out, struct qr_diag *diag)
{
	struct rotate_spec r;
	qr_status st;

	if (n == 0)
		return qr_diag_set(diag, QR_ERR_USAGE, 0, "no steps");
	if ((st = rotate_parts(arg, &r, diag)) != QR_OK)
		return st;
	if (qr_quat_from_axis_angle_units(r.axis, r.angle * (double)k /
	    (double)n, r.unit, out) != QR_OK)
		return qr_diag_set(diag, QR_ERR_DEGENERATE, 0,
		    "the axis '%s' is zero", r.axis_text);
	return QR_OK;
}

qr_status
qr_rotspec_rotate_degrees(const char *arg, double *out, struct qr_diag *diag)
{
	struct rotate_spec r;
	qr_status st;

	if ((st = rotate_parts(arg, &r, diag)) != QR_OK)
		return st;
	*out = r.unit == QR_DEGREES ? r.angle : r.unit == QR_TURNS ?
	    360 * r.angle : r.angle * (180 / M_PI);
	return QR_OK;
}

qr_status
qr_rotspec_parse(enum qr_rotspec kind, const char *arg, struct qr_quat *out,
    struct qr_diag *diag)
{
	return qr_rotspec_parse_noting(kind, arg, out, diag, NULL, 0);
}

qr_status
qr_rotspec_parse_noting(enum qr_rotspec kind, const char *arg,
    struct qr_quat *out, struct qr_diag *diag, char *note, size_t notelen)
{
	if (notelen > 0)
		note[0] = '\0';
	switch (kind) {
	case QR_SPEC_ROTATE:
		return parse_rotate(arg, out, diag, note, notelen);
	case QR_SPEC_QUAT:
		return parse_quat(arg, 0, out, diag);
	case QR_SPEC_QUAT_XYZW:
		return parse_quat(arg, 1, out, diag);
	case QR_SPEC_EULER:
		return parse_euler(arg, out, diag, note, notelen);
	case QR_SPEC_ALIGN:
		return parse_align(arg, out, diag);
	case QR_SPEC_MATRIX:
		return parse_matrix(arg, out, diag);
	}
	return qr_diag_set(diag, QR_ERR_USAGE, 0, "unknown rotation option");
}
