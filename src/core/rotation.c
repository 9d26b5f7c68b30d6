/*
 * Preparing a rotation for the kernels: its matrix, built in long double
 * and snapped to a signed axis permutation where it is one, and the
 * translation that puts the pivot back in place.
 */
#include <math.h>

#include "quatrot/kernel.h"

/* The rotation matrix of q / |q|, row-major, in long double. */
static void
matrix_of(struct qr_quat q, long double m[9])
{
	long double w = q.w, x = q.x, y = q.y, z = q.z;
	long double n = w * w + x * x + y * y + z * z;

	m[0] = (w * w + x * x - y * y - z * z) / n;
	m[1] = 2 * (x * y - w * z) / n;
	m[2] = 2 * (x * z + w * y) / n;
	m[3] = 2 * (x * y + w * z) / n;
	m[4] = (w * w - x * x + y * y - z * z) / n;
	m[5] = 2 * (y * z - w * x) / n;
	m[6] = 2 * (x * z - w * y) / n;
	m[7] = 2 * (y * z + w * x) / n;
	m[8] = (w * w - x * x - y * y + z * z) / n;
}

/*
 * If every entry of m is within QR_SNAP_TOLERANCE of 0 or +-1 and each row
 * and column has exactly one +-1, makes m exactly that signed permutation,
 * fills perm and sign, and returns 1; otherwise returns 0 and leaves m.
 */
static int
snap_permutation(long double m[9], int perm[3], double sign[3])
{
	long double snapped[9];
	int row, col, ones, column_used[3] = { 0, 0, 0 };

	for (row = 0; row < 3; row++) {
		ones = 0;
		for (col = 0; col < 3; col++) {
			long double v = m[3 * row + col];
			long double r = roundl(v);

			if (fabsl(v - r) > QR_SNAP_TOLERANCE || fabsl(r) > 1)
				return 0;
			snapped[3 * row + col] = r + 0.0L;
			if (r != 0) {
				ones++;
				perm[row] = col;
				sign[row] = (double)r;
			}
		}
		if (ones != 1 || column_used[perm[row]]++)
			return 0;
	}
	for (col = 0; col < 9; col++)
		m[col] = snapped[col];
	return 1;
}

/* q / |q| with w >= 0 (normalized in long double by qr_quat_normalize). */
static struct qr_quat
unit_positive(struct qr_quat q)
{
	struct qr_quat u;

	(void)qr_quat_normalize(q, &u);		/* q was checked above */
	if (u.w < 0)
		u = qr_quat_scale(u, -1);
	return qr_quat_make(u.w + 0.0, u.x + 0.0, u.y + 0.0, u.z + 0.0);
}

qr_status
qr_rotation_init(struct qr_quat q, const struct qr_vec3 *pivot,
    struct qr_rotation *out)
{
	struct qr_rotation rot;
	long double m[9], p[3] = { 0, 0, 0 };
	int i;

	if (!isfinite(q.w) || !isfinite(q.x) || !isfinite(q.y) ||
	    !isfinite(q.z) || (q.w == 0 && q.x == 0 && q.y == 0 && q.z == 0))
		return QR_ERR_DEGENERATE;
	if (pivot != NULL) {
		if (!isfinite(pivot->x) || !isfinite(pivot->y) ||
		    !isfinite(pivot->z))
			return QR_ERR_DEGENERATE;
		p[0] = pivot->x;
		p[1] = pivot->y;
		p[2] = pivot->z;
	}
	matrix_of(q, m);
	rot.is_permutation = snap_permutation(m, rot.perm, rot.sign);
	rot.is_identity = rot.is_permutation && rot.perm[0] == 0 &&
	    rot.perm[1] == 1 && rot.perm[2] == 2 && rot.sign[0] > 0 &&
	    rot.sign[1] > 0 && rot.sign[2] > 0;
	for (i = 0; i < 9; i++)
		rot.r.m[i] = (double)(m[i] + 0.0L);
	/* A permutation's quaternion is rebuilt from its exact matrix. */
	if (!rot.is_permutation ||
	    qr_mat3_to_quat(&rot.r, 0, &rot.q) != QR_OK)
		rot.q = unit_positive(q);
	/* t = p - R p, exact for permutations before its one rounding. */
	for (i = 0; i < 3; i++) {
		long double rp = m[3 * i] * p[0] + m[3 * i + 1] * p[1] +
		    m[3 * i + 2] * p[2];

		rot.t[i] = (double)(p[i] - rp + 0.0L);
	}
	if (rot.is_identity) {
		rot.t[0] = rot.t[1] = rot.t[2] = 0;
	}
	*out = rot;
	return QR_OK;
}
