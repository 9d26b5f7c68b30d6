/*
 * quatrot: what --print writes.
 */
#include <math.h>
#include <stdio.h>

#include "cli.h"

/* Prints x with %.17g, and -0 as 0. */
static void
print_number(double x, const char *sep)
{
	printf("%.17g%s", x + 0.0, sep);
}

void
quaternion_line(const struct qr_rotation *rot, char *buf, size_t size)
{
	const struct qr_quat *q = &rot->q;

	snprintf(buf, size, "quaternion %.17g %.17g %.17g %.17g", q->w + 0.0,
	    q->x + 0.0, q->y + 0.0, q->z + 0.0);
}

/*
 * The --print format: the quaternion normalized with w >= 0, the axis and
 * angle in degrees (axis 1,0,0 for the identity), the matrix row-major.
 * The angle is computed in long double so that quarter-turns print exact.
 */
void
print_rotation(const struct qr_rotation *rot)
{
	const struct qr_quat *q = &rot->q;
	long double vx = q->x, vy = q->y, vz = q->z;
	long double n = sqrtl(vx * vx + vy * vy + vz * vz);
	long double degrees = 0;
	double axis[3] = { 1, 0, 0 };
	char line[128];
	int i;

	quaternion_line(rot, line, sizeof(line));
	printf("%s\n", line);
	if (n > 0) {
		axis[0] = (double)(vx / n);
		axis[1] = (double)(vy / n);
		axis[2] = (double)(vz / n);
		degrees = 2 * atan2l(n, (long double)q->w) * 180 /
		    3.141592653589793238462643383279502884L;
	}
	printf("axis-angle ");
	for (i = 0; i < 3; i++)
		print_number(axis[i], " ");
	print_number((double)degrees, "\n");
	printf("matrix");
	for (i = 0; i < 9; i++) {
		printf(" ");
		print_number(rot->r.m[i], "");
	}
	printf("\n");
}
