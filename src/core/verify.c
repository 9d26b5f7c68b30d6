/*
 * The bounds of --verify; see include/quatrot/verify.h.
 */
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "quatrot/verify.h"

void
qr_verify_init(struct qr_verify *v, const struct qr_rotation *rot,
    const struct qr_vec3 *pivot)
{
	long double w = rot->q.w, x = rot->q.x, y = rot->q.y, z = rot->q.z;
	long double n = sqrtl(w * w + x * x + y * y + z * z);
	int i, j;

	memset(v, 0, sizeof(*v));
	if (rot->is_permutation) {
		for (i = 0; i < 3; i++)
			for (j = 0; j < 3; j++)
				v->m[i][j] = j == rot->perm[i] ? rot->sign[i] :
				    0;
	} else {
		/* The rotation matrix of the unit quaternion (w, x, y, z). */
		w /= n;
		x /= n;
		y /= n;
		z /= n;
		v->m[0][0] = 1 - 2 * (y * y + z * z);
		v->m[0][1] = 2 * (x * y - w * z);
		v->m[0][2] = 2 * (x * z + w * y);
		v->m[1][0] = 2 * (x * y + w * z);
		v->m[1][1] = 1 - 2 * (x * x + z * z);
		v->m[1][2] = 2 * (y * z - w * x);
		v->m[2][0] = 2 * (x * z - w * y);
		v->m[2][1] = 2 * (y * z + w * x);
		v->m[2][2] = 1 - 2 * (x * x + y * y);
	}
	if (pivot != NULL) {
		v->c[0] = pivot->x;
		v->c[1] = pivot->y;
		v->c[2] = pivot->z;
	}
}

void
qr_verify_reference(const struct qr_verify *v, enum qr_vector_kind kind,
    const long double p[3], long double out[3])
{
	long double d[3];
	int i;

	for (i = 0; i < 3; i++)
		d[i] = kind == QR_POINTS ? p[i] - v->c[i] : p[i];
	for (i = 0; i < 3; i++) {
		out[i] = v->m[i][0] * d[0] + v->m[i][1] * d[1] +
		    v->m[i][2] * d[2];
		if (kind == QR_POINTS)
			out[i] += v->c[i];
	}
}

static long double
norm3(const long double a[3])
{
	return sqrtl(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

/* One ulp of storage type at magnitude s (the smallest step at 0). */
static long double
ulp_at(enum qr_storage type, long double s)
{
	if (type == QR_STORE_INTEGER)
		return 1;
	if (type == QR_STORE_F32)
		return s < FLT_MIN ? FLT_TRUE_MIN :
		    ldexpl(1, ilogbl(s) - 23);
	return s < DBL_MIN ? DBL_TRUE_MIN : ldexpl(1, ilogbl(s) - 52);
}

/* The reference rounded to its storage. */
static long double
rounded(enum qr_storage type, long double r)
{
	if (type == QR_STORE_F32)
		return (float)r;
	if (type == QR_STORE_F64)
		return (double)r;
	return nearbyintl(r);
}

/* The magnitude of a point p turned into ref about v's pivot. */
static long double
point_scale(const struct qr_verify *v, const long double p[3],
    const long double ref[3])
{
	long double d[3];
	int i;

	for (i = 0; i < 3; i++)
		d[i] = p[i] - v->c[i];
	return fmaxl(fmaxl(norm3(p), norm3(ref)), fmaxl(norm3(v->c),
	    norm3(d)));
}

int
qr_verify_vector(struct qr_verify *v, enum qr_vector_kind kind,
    const enum qr_storage type[3], const double in[3], const double out[3],
    const char *what, uint64_t at)
{
	long double p[3], ref[3], s;
	int i, ok = 1;

	for (i = 0; i < 3; i++)
		p[i] = in[i];
	qr_verify_reference(v, kind, p, ref);
	s = kind == QR_POINTS ? point_scale(v, p, ref) :
	    fmaxl(norm3(p), norm3(ref));
	for (i = 0; i < 3; i++) {
		long double unit = ulp_at(type[i], s);
		long double err = fabsl((long double)out[i] - ref[i]);
		/* Double results: 3 ulp, and the reference's own error. */
		long double bound = type[i] == QR_STORE_F32 ? unit :
		    type[i] == QR_STORE_F64 ? 3 * unit + ldexpl(s, -60) : 0;
		double ulps = (double)(err / unit);

		v->values++;
		if ((long double)out[i] == rounded(type[i], ref[i]))
			v->exact++;
		if (ulps > v->worst_ulp)
			v->worst_ulp = ulps;
		if (err <= bound || (type[i] == QR_STORE_INTEGER &&
		    (long double)out[i] == rounded(type[i], ref[i])))
			continue;
		v->over++;
		if (ok && v->problem[0] == '\0')
			snprintf(v->problem, sizeof(v->problem), "%s %llu: %c "
			    "is %.17g, the exact rotation %.17Lg (%.3g ulp of "
			    "|p| off, %s)", what, (unsigned long long)at,
			    "xyz"[i], out[i], ref[i],
			    ulps, type[i] == QR_STORE_F32 ? "float" :
			    type[i] == QR_STORE_F64 ? "double" : "integer");
		ok = 0;
	}
	return ok;
}

int
qr_verify_component(struct qr_verify *v, long double ref, double out,
    long double tolerance, long double scale, int axis, const char *what,
    uint64_t at)
{
	long double unit = ulp_at(QR_STORE_F32, scale);
	long double err = fabsl((long double)out - ref);
	/* Both sides were placed in double: a few of its ulp. */
	long double bound = tolerance + ldexpl(scale, -48);
	double ulps = (double)(err / unit);

	v->values++;
	if ((long double)out == rounded(QR_STORE_F64, ref))
		v->exact++;
	if (ulps > v->worst_ulp)
		v->worst_ulp = ulps;
	if (err <= bound)
		return 1;
	v->over++;
	if (v->problem[0] == '\0')
		snprintf(v->problem, sizeof(v->problem), "%s %llu: %c is %.17g, "
		    "the exact rotation %.17Lg (%.3g float ulp of |p| off, "
		    "%.3g allowed)", what, (unsigned long long)at, "xyz"[axis],
		    out, ref, ulps,
		    (double)(bound / unit));
	return 0;
}

int
qr_verify_point(struct qr_verify *v, const double in[3], const double out[3],
    double tolerance, const char *what, uint64_t at)
{
	long double p[3], ref[3], s;
	int i, ok = 1;

	for (i = 0; i < 3; i++)
		p[i] = in[i];
	qr_verify_reference(v, QR_POINTS, p, ref);
	s = point_scale(v, p, ref);
	for (i = 0; i < 3; i++)
		ok &= qr_verify_component(v, ref[i], out[i], tolerance, s, i,
		    what, at);
	return ok;
}

void
qr_verify_changed(struct qr_verify *v, const char *fmt, ...)
{
	va_list ap;

	v->changed++;
	if (v->problem[0] != '\0')
		return;
	va_start(ap, fmt);
	vsnprintf(v->problem, sizeof(v->problem), fmt, ap);
	va_end(ap);
}

int
qr_verify_passed(const struct qr_verify *v)
{
	return v->over == 0 && v->changed == 0;
}
