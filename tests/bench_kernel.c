/*
 * Kernel throughput against memcpy, for make bench.
 *
 * For every kernel this CPU runs, rotates (37 degrees about (1, 2, 3), as
 * points) packed floats and doubles and floats at stride 24 (the x y z of
 * a PLY vertex x y z nx ny nz), each in cache (32768 vectors, rotated
 * many times) and in memory (10M vectors), and copies the same bytes with
 * memcpy into a second, prefaulted buffer.  An in-place rotation reads and
 * writes every byte once, as memcpy does between two buffers, so the
 * ratio of the two rates says how close a kernel comes to the memory
 * system.  A quarter turn about x, which is exact data movement shared by
 * all kernels, is timed on the packed float runs.  Each figure is the
 * best of several timed runs, the kernels taking turns, printed as
 *
 *	BENCH <name> <value> <unit>
 *
 * glibc's memcpy switches to non-temporal stores only above a size set
 * from the cache sizes; on the machine this was written on the 120 MB
 * copy stays below it and runs at about half the rate of the 240 MB ones.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "quatrot/kernel.h"

#define PI	3.14159265358979323846

static double
now(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* Prints value as 2.31e9 (large) or 1.05 (small). */
static void
report(const char *name, double value, const char *unit)
{
	int e = 0;
	double m = value;

	if (value >= 1e4) {
		while (m >= 10) {
			m /= 10;
			e++;
		}
		printf("BENCH %s %.2fe%d %s\n", name, m, e, unit);
	} else
		printf("BENCH %s %.3g %s\n", name, value, unit);
	fflush(stdout);
}

/* A layout to time: count vectors of the given type at stride bytes. */
struct bench_case {
	const char	*name;
	enum qr_scalar	 scalar;
	size_t		 stride;
	size_t		 count;
	int		 runs;		/* timed runs; the best counts */
	int		 reps;		/* rotations of the buffer per run */
};

static const struct bench_case cases[] = {
	{ "f32_32k", QR_F32, 12, 32768, 40, 50 },
	{ "f64_32k", QR_F64, 24, 32768, 40, 25 },
	{ "s24_32k", QR_F32, 24, 32768, 40, 25 },
	{ "f32_10m", QR_F32, 12, 10000000, 10, 1 },
	{ "f64_10m", QR_F64, 24, 10000000, 8, 1 },
	{ "s24_10m", QR_F32, 24, 10000000, 8, 1 },
};

static unsigned char *
alloc_filled(const struct bench_case *c, size_t bytes)
{
	unsigned char *p = aligned_alloc(64, (bytes + 63) / 64 * 64);
	unsigned int seed = 1;
	size_t i;

	if (p == NULL) {
		fprintf(stderr, "bench_kernel: out of memory\n");
		exit(1);
	}
	/* Values in [-100, 100]; the bytes between vectors get them too. */
	for (i = 0; i + 8 <= bytes; i += 8) {
		double d;
		float f[2];

		seed = seed * 1103515245 + 12345;
		d = (double)(seed >> 8) / 16777216.0 * 200 - 100;
		f[0] = (float)d;
		f[1] = (float)-d;
		if (c->scalar == QR_F64)
			memcpy(p + i, &d, sizeof(d));
		else
			memcpy(p + i, f, sizeof(f));
	}
	return p;
}

/* The best time of c->runs runs of memcpy of bytes bytes, per byte. */
static double
memcpy_rate(const struct bench_case *c, size_t bytes)
{
	unsigned char *src = alloc_filled(c, bytes);
	unsigned char *dst = alloc_filled(c, bytes);
	double best = HUGE_VAL, t;
	int run, rep;

	memcpy(dst, src, bytes);
	for (run = 0; run < c->runs; run++) {
		t = now();
		for (rep = 0; rep < c->reps; rep++) {
			memcpy(dst, src, bytes);
			/* Keep the copies from being merged or dropped. */
			__asm__ __volatile__("" : : "r"(dst) : "memory");
		}
		t = now() - t;
		if (t < best)
			best = t;
	}
	free(src);
	free(dst);
	return (double)bytes * c->reps / best;
}

/* The time of c->reps rotations of the whole buffer. */
static double
rotate_time(const struct bench_case *c, const struct qr_rotation *rot,
    unsigned char *buf)
{
	double t = now();
	int rep;

	for (rep = 0; rep < c->reps; rep++)
		qr_rotate(rot, QR_POINTS, c->scalar, buf, c->count, c->stride);
	return now() - t;
}

int
main(void)
{
	double h = 37 * PI / 360, s = sin(h) / sqrt(14.0);
	struct qr_quat q = { cos(h), 1 * s, 2 * s, 3 * s };
	struct qr_quat qx = { sqrt(0.5), sqrt(0.5), 0, 0 };
	struct qr_rotation rot, quarter;
	enum qr_kernel k;
	char name[96];
	size_t ci;

	if (qr_rotation_init(q, NULL, &rot) != QR_OK ||
	    qr_rotation_init(qx, NULL, &quarter) != QR_OK) {
		fprintf(stderr, "bench_kernel: cannot prepare the rotation\n");
		return 1;
	}
	for (ci = 0; ci < sizeof(cases) / sizeof(cases[0]); ci++) {
		const struct bench_case *c = &cases[ci];
		size_t bytes = c->count * c->stride;
		double copy = memcpy_rate(c, bytes), best[QR_KERNEL_COUNT], t;
		unsigned char *buf = alloc_filled(c, bytes);
		int run;

		snprintf(name, sizeof(name), "memcpy_%s", c->name);
		report(name, copy, "bytes/s");
		/*
		 * The kernels take turns, run after run, so that a slow spell
		 * of the machine does not fall on one of them alone.
		 */
		for (k = QR_KERNEL_AUTO; k < QR_KERNEL_COUNT; k++)
			best[k] = HUGE_VAL;
		for (run = 0; run < c->runs; run++) {
			for (k = QR_KERNEL_SCALAR; k < QR_KERNEL_COUNT; k++) {
				if (!qr_kernel_available(k) ||
				    qr_kernel_select(k) != QR_OK)
					continue;
				if (run == 0)
					(void)rotate_time(c, &rot, buf);
				if ((t = rotate_time(c, &rot, buf)) < best[k])
					best[k] = t;
			}
		}
		for (k = QR_KERNEL_SCALAR; k < QR_KERNEL_COUNT; k++) {
			double v;

			if (best[k] == HUGE_VAL)
				continue;
			v = (double)c->count * c->reps / best[k];
			snprintf(name, sizeof(name), "kernel_%s_%s",
			    qr_kernel_name(k), c->name);
			report(name, v, "vertices/s");
			snprintf(name, sizeof(name), "kernel_%s_%s_vs_memcpy",
			    qr_kernel_name(k), c->name);
			report(name, v * (double)c->stride / copy, "ratio");
		}
		/*
		 * A quarter turn about x, which every kernel applies with
		 * the same exact data movement, on the packed float runs.
		 */
		if (c->scalar == QR_F32 && c->stride == 12) {
			double tp = HUGE_VAL, v;

			for (run = 0; run < c->runs; run++)
				if ((t = rotate_time(c, &quarter, buf)) < tp)
					tp = t;
			v = (double)c->count * c->reps / tp;
			snprintf(name, sizeof(name), "quarter_turn_%s",
			    c->name);
			report(name, v, "vertices/s");
			snprintf(name, sizeof(name),
			    "quarter_turn_%s_vs_memcpy", c->name);
			report(name, v * (double)c->stride / copy, "ratio");
		}
		free(buf);
	}
	return 0;
}
