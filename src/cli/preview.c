/*
 * quatrot: --preview FILE.png, the asset drawn before and after the
 * rotation (src/preview renders it), written atomically beside the
 * asset's own output.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "png.h"
#include "render.h"

int
preview_open(const struct request *req, const struct qr_geometry *geo,
    const struct qr_rotation *rot, struct qr_writer *png)
{
	static const unsigned char white[3] = { 255, 255, 255 };
	size_t n = qr_geometry_vertices(geo);
	struct qr_preview p;
	struct qr_image im;
	struct qr_buf bytes = { NULL, 0, 0, 0 };
	char caption[128];
	float *after;
	int err = 0;
	qr_status st;

	/* The pose after: every position turned about the pivot. */
	if ((after = malloc(n > 0 ? 3 * n * sizeof(float) : 1)) == NULL) {
		say("%s: %s: preview: out of memory\n", progname,
		    input_name(req));
		return EXIT_INPUT;
	}
	if (n > 0)
		memcpy(after, geo->positions.data, 3 * n * sizeof(float));
	qr_rotate(rot, QR_POINTS, QR_F32, after, n, 3 * sizeof(float));
	quaternion_line(rot, caption, sizeof(caption));
	memset(&p, 0, sizeof(p));
	p.geometry = geo;
	p.after = after;
	p.caption = caption;
	p.pivot[0] = req->pivot == PIVOT_ORIGIN ? 0 : req->pivot_point.x;
	p.pivot[1] = req->pivot == PIVOT_ORIGIN ? 0 : req->pivot_point.y;
	p.pivot[2] = req->pivot == PIVOT_ORIGIN ? 0 : req->pivot_point.z;
	st = qr_image_init(&im, req->preview_w, req->preview_h, white);
	if (st == QR_OK && (st = qr_preview_draw(&p, &im)) == QR_OK)
		st = qr_png_encode(&im, &bytes);
	qr_image_free(&im);
	free(after);
	if (st != QR_OK) {
		qr_buf_free(&bytes);
		say("%s: %s: preview: %s\n", progname, input_name(req),
		    qr_strerror(st));
		return EXIT_INPUT;
	}
	if (qr_writer_open(req->preview, png, &err) != QR_OK) {
		qr_buf_free(&bytes);
		say("%s: %s: cannot write: %s\n", progname, req->preview,
		    strerror(err));
		return EXIT_INPUT;
	}
	qr_writer_put(png, bytes.data, bytes.len);
	qr_buf_free(&bytes);
	return 0;
}

int
preview_commit(const struct request *req, const struct qr_geometry *geo,
    struct qr_writer *png)
{
	if (qr_writer_commit(png) != QR_OK) {
		say("%s: %s: %s\n", progname, req->preview,
		    strerror(png->error));
		return EXIT_INPUT;
	}
	if (geo->dropped > 0 && !req->quiet)
		say("%s: %s: warning: preview: %llu faces, lines or points "
		    "name vertices the input does not have: not drawn\n",
		    progname, input_name(req),
		    (unsigned long long)geo->dropped);
	if (req->verbose)
		say("%s: %s: preview %s, %dx%d: %zu vertices, %zu triangles, "
		    "%zu segments, %zu points\n", progname, input_name(req),
		    req->preview, req->preview_w, req->preview_h,
		    qr_geometry_vertices(geo), geo->triangles.count,
		    geo->lines.count, geo->points.count);
	return 0;
}
