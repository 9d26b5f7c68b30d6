/*
 * quatrot: --frames N, turntable frames: N files, the k-th rotated by the
 * k/N part of the rotation (k = 0 ... N-1), each written as a single
 * rotation would be.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "rotspec.h"

int
frames_pattern_check(const char *pattern)
{
	const char *p;
	int conversions = 0;

	for (p = pattern; *p != '\0'; p++) {
		if (*p != '%')
			continue;
		if (p[1] == '%') {
			p++;
			continue;
		}
		/* Only %d, %Nd and %0Nd: a flag, a width and the d. */
		p++;
		if (*p == '0')
			p++;
		while (*p >= '0' && *p <= '9')
			p++;
		if (*p != 'd')
			return 0;
		conversions++;
	}
	return conversions == 1;
}

/*
 * The output name of frame k: pattern (checked by frames_pattern_check)
 * with k in place of its conversion, malloc'd.
 */
static char *
frame_name(const char *pattern, unsigned long k)
{
	int n;
	char *name;

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
	n = snprintf(NULL, 0, pattern, (int)k);
	if (n < 0 || (name = malloc((size_t)n + 1)) == NULL)
		return NULL;
	snprintf(name, (size_t)n + 1, pattern, (int)k);
#pragma GCC diagnostic pop
	return name;
}

int
run_frames(const struct request *req, struct qr_quat total,
    const char *single_rotate, unsigned long n)
{
	unsigned long k;
	struct qr_diag why;

	for (k = 0; k < n; k++) {
		struct request frame = *req;
		struct qr_quat q;
		char *name = frame_name(req->output, k);
		int status;

		if (name == NULL) {
			say("%s: out of memory\n", progname);
			return EXIT_INPUT;
		}
		/*
		 * One -r keeps its angle as written; anything else goes the
		 * shortest way, q^(k/n).
		 */
		if (single_rotate != NULL) {
			if (qr_rotspec_rotate_part(single_rotate, k, n, &q,
			    &why) != QR_OK)
				usage_error("option -r: %s", why.msg);
		} else if (qr_quat_pow(total, (double)k / (double)n, &q) !=
		    QR_OK) {
			usage_error("the composed rotation is degenerate");
		}
		frame.output = name;
		frame.own_buffers = 1;
		plan_output(&frame);
		if (req->verbose)
			say("%s: frame %lu of %lu: %s\n", progname, k + 1, n,
			    name);
		status = rotate_asset(&frame, q);
		free(name);
		if (status != 0)
			return status;
	}
	return 0;
}
