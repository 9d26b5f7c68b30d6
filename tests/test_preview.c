/*
 * Unit tests of --preview: the geometry the OBJ and PLY collecting passes
 * and the glTF scene walk hand over (include/quatrot/geometry.h,
 * gltf_geometry.h), and the renderer (src/preview/render.c).  Expected
 * values are worked out by hand in the comments: the indices a face
 * names, the pixels a triangle covers, the pixels a quarter-turn maps a
 * silhouette to, the glyphs of "no geometry".
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "format.h"
#include "quatrot/geometry.h"
#include "quatrot/gltf_geometry.h"
#include "quatrot/kernel.h"
#include "render.h"

/* --- Geometry from OBJ and PLY. --- */

/* Runs a collecting pass with a geometry sink over input. */
static qr_status
collect(int ply, const void *input, size_t len, struct qr_geometry *g)
{
	char path[] = "/tmp/quatrot-preview-test.XXXXXX";
	int fd = mkstemp(path), err;
	struct qr_reader in;
	struct qr_job job;
	qr_status st;

	assert_true(fd >= 0);
	assert_int_equal(write(fd, input, len), (ssize_t)len);
	close(fd);
	assert_int_equal(qr_reader_open(path, 4096, &in, &err), QR_OK);
	memset(&job, 0, sizeof(job));
	qr_bounds_init(&job.bounds);
	qr_geometry_init(g);
	job.geometry = g;
	st = ply ? qr_ply_process(&in, NULL, &job) :
	    qr_obj_process(&in, NULL, &job);
	qr_job_free(&job);
	qr_reader_close(&in);
	unlink(path);
	if (st == QR_OK)
		st = qr_geometry_finish(g);
	return st;
}

/* Whether array a holds exactly the n uint32 values of want. */
static void
assert_indices(const struct qr_array *a, size_t per, const uint32_t *want,
    size_t n)
{
	assert_int_equal(a->count * per, n);
	assert_memory_equal(a->data, want, n * sizeof(uint32_t));
}

static void
test_obj_geometry(void **state)
{
	/*
	 * Six vertices; a triangle in each reference form; a quad with
	 * negative references (-6 is vertex 0, -1 is vertex 5) fanned from
	 * its first vertex; a polyline of three segments; two points; a
	 * comment after a face; a face naming vertex 9, which is not there;
	 * a continued face.
	 */
	static const char obj[] =
	    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\n"
	    "vt 0 0\nvn 0 0 1\n"
	    "f 1 2 3\n"
	    "f 1/1 2/1 3/1\n"
	    "f 1//1 2//1 3//1\n"
	    "f 1/1/1 2/1/1 3/1/1 # a comment\n"
	    "f -6 -5 -4 -3\n"
	    "l 1 2 3 4\n"
	    "p 5 6\n"
	    "f 1 2 9\n"
	    "f 4 5 \\\n 6\n";
	static const uint32_t tris[] = {
		0, 1, 2, 0, 1, 2, 0, 1, 2, 0, 1, 2,
		0, 1, 2, 0, 2, 3,	/* the quad, fanned */
		3, 4, 5
	};
	static const uint32_t lines[] = { 0, 1, 1, 2, 2, 3 };
	static const uint32_t points[] = { 4, 5 };
	struct qr_geometry g;

	(void)state;
	assert_int_equal(collect(0, obj, strlen(obj), &g), QR_OK);
	assert_int_equal(qr_geometry_vertices(&g), 6);
	assert_true(qr_geometry_position(&g, 5)[0] == 1.0f &&
	    qr_geometry_position(&g, 5)[2] == 1.0f);
	assert_indices(&g.triangles, 3, tris, 21);
	assert_indices(&g.lines, 2, lines, 6);
	assert_indices(&g.points, 1, points, 2);
	assert_int_equal(g.dropped, 1);
	qr_geometry_free(&g);
}

static void
test_ply_ascii_geometry(void **state)
{
	/* A quad and a triangle; faces before nothing else. */
	static const char ply[] =
	    "ply\nformat ascii 1.0\n"
	    "element vertex 4\nproperty float x\nproperty float y\n"
	    "property float z\n"
	    "element face 2\nproperty list uchar int vertex_indices\n"
	    "end_header\n"
	    "0 0 0\n1 0 0\n1 1 0\n0 1 0\n"
	    "4 0 1 2 3\n3 3 2 1\n";
	static const uint32_t tris[] = { 0, 1, 2, 0, 2, 3, 3, 2, 1 };
	struct qr_geometry g;

	(void)state;
	assert_int_equal(collect(1, ply, strlen(ply), &g), QR_OK);
	assert_int_equal(qr_geometry_vertices(&g), 4);
	assert_indices(&g.triangles, 3, tris, 9);
	qr_geometry_free(&g);
}

/*
 * A binary PLY of three vertices and one face whose record has a uchar
 * before its vertex_index list (ushort count, uint indices), in either
 * byte order.
 */
static size_t
binary_ply(int big, unsigned char *buf)
{
	const char *head = big ? "ply\nformat binary_big_endian 1.0\n" :
	    "ply\nformat binary_little_endian 1.0\n";
	static const char rest[] =
	    "element vertex 3\nproperty float x\nproperty float y\n"
	    "property float z\n"
	    "element face 1\nproperty uchar flags\n"
	    "property list ushort uint vertex_index\n"
	    "end_header\n";
	static const float v[9] = { 0, 0, 0, 2, 0, 0, 0, 3, 0 };
	static const uint32_t idx[3] = { 2, 0, 1 };
	size_t n = 0, i;

	memcpy(buf, head, strlen(head));
	n += strlen(head);
	memcpy(buf + n, rest, strlen(rest));
	n += strlen(rest);
	for (i = 0; i < 9; i++) {
		uint32_t u;

		memcpy(&u, &v[i], 4);
		if (big)
			u = __builtin_bswap32(u);
		memcpy(buf + n, &u, 4);
		n += 4;
	}
	buf[n++] = 7;				/* flags */
	buf[n++] = big ? 0 : 3;			/* count 3, ushort */
	buf[n++] = big ? 3 : 0;
	for (i = 0; i < 3; i++) {
		uint32_t u = big ? __builtin_bswap32(idx[i]) : idx[i];

		memcpy(buf + n, &u, 4);
		n += 4;
	}
	return n;
}

static void
test_ply_binary_geometry(void **state)
{
	static const uint32_t tris[] = { 2, 0, 1 };
	unsigned char buf[512];
	struct qr_geometry g;
	int big;

	(void)state;
	for (big = 0; big < 2; big++) {
		size_t n = binary_ply(big, buf);

		assert_int_equal(collect(1, buf, n, &g), QR_OK);
		assert_int_equal(qr_geometry_vertices(&g), 3);
		assert_true(qr_geometry_position(&g, 1)[0] == 2.0f);
		assert_true(qr_geometry_position(&g, 2)[1] == 3.0f);
		assert_indices(&g.triangles, 3, tris, 3);
		qr_geometry_free(&g);
	}
}

/*
 * An ascii PLY whose faces run over several reads of the body (1 MiB at
 * a time): a face cut at the end of a read is read again from its
 * start, and must be added once.  Each face is a polygon of 50 corners,
 * so that a cut almost always falls where part of its fan was added.
 */
static void
test_ply_ascii_faces_across_reads(void **state)
{
	enum { FACES = 40000, CORNERS = 50 };
	size_t cap = 256 + (size_t)FACES * (3 + 2 * CORNERS), n, i;
	char *ply = malloc(cap);
	struct qr_geometry g;
	uint32_t *t;
	int k;

	(void)state;
	assert_non_null(ply);
	n = (size_t)snprintf(ply, cap, "ply\nformat ascii 1.0\n"
	    "element vertex 4\nproperty float x\nproperty float y\n"
	    "property float z\nelement face %d\n"
	    "property list uchar int vertex_indices\nend_header\n"
	    "0 0 0\n1 0 0\n1 1 0\n0 1 0\n", FACES);
	for (i = 0; i < FACES; i++) {
		n += (size_t)snprintf(ply + n, cap - n, "%d", CORNERS);
		for (k = 0; k < CORNERS; k++)
			n += (size_t)snprintf(ply + n, cap - n, " %d", k % 4);
		n += (size_t)snprintf(ply + n, cap - n, "\n");
	}
	assert_true(n > 3 * (1u << 20));
	assert_int_equal(collect(1, ply, n, &g), QR_OK);
	/* Each face fans into 48 triangles (0, k - 1, k), k = 2 ... 49,
	 * corner k being vertex k % 4. */
	assert_int_equal(g.triangles.count, (size_t)FACES * (CORNERS - 2));
	t = g.triangles.data;
	for (i = 0; i < g.triangles.count; i++) {
		k = (int)(i % (CORNERS - 2)) + 2;
		assert_true(t[3 * i] == 0 && t[3 * i + 1] == (uint32_t)(k - 1) %
		    4 && t[3 * i + 2] == (uint32_t)k % 4);
	}
	qr_geometry_free(&g);
	free(ply);
}

/* --- Geometry from glTF. --- */

static void
base64(const unsigned char *p, size_t n, char *out)
{
	static const char digits[] =
	    "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
	size_t i;

	for (i = 0; i < n; i += 3) {
		uint32_t v = (uint32_t)p[i] << 16 |
		    (i + 1 < n ? (uint32_t)p[i + 1] << 8 : 0) |
		    (i + 2 < n ? p[i + 2] : 0);

		*out++ = digits[v >> 18 & 63];
		*out++ = digits[v >> 12 & 63];
		*out++ = i + 1 < n ? digits[v >> 6 & 63] : '=';
		*out++ = i + 2 < n ? digits[v & 63] : '=';
	}
	*out = '\0';
}

static void
test_gltf_geometry(void **state)
{
	/*
	 * A triangle A (with indices 0 1 2), a strip B of four vertices and
	 * the same four as a line strip, A again as points; node 0 moved by
	 * (10, 0, 0) and its child node 1 scaled by 2 under it: 14 vertices
	 * an instance.
	 */
	static const float a[9] = { 0, 0, 0, 1, 0, 0, 0, 1, 0 };
	static const float b[12] = { 0, 0, 0, 0, 1, 0, 1, 0, 0, 1, 1, 0 };
	static const uint16_t idx[4] = { 0, 1, 2, 0 };
	static const char json[] =
	    "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,"
	    "\"scenes\":[{\"nodes\":[0]}],"
	    "\"nodes\":[{\"mesh\":0,\"translation\":[10,0,0],\"children\":[1]},"
	    "{\"mesh\":0,\"scale\":[2,2,2]}],"
	    "\"meshes\":[{\"primitives\":["
	    "{\"attributes\":{\"POSITION\":0},\"indices\":1},"
	    "{\"attributes\":{\"POSITION\":2},\"mode\":5},"
	    "{\"attributes\":{\"POSITION\":2},\"mode\":3},"
	    "{\"attributes\":{\"POSITION\":0},\"mode\":0}]}],"
	    "\"buffers\":[{\"byteLength\":92,\"uri\":"
	    "\"data:application/octet-stream;base64,%s\"}],"
	    "\"bufferViews\":[{\"buffer\":0,\"byteOffset\":0,\"byteLength\":36},"
	    "{\"buffer\":0,\"byteOffset\":36,\"byteLength\":6},"
	    "{\"buffer\":0,\"byteOffset\":44,\"byteLength\":48}],"
	    "\"accessors\":["
	    "{\"bufferView\":0,\"componentType\":5126,\"count\":3,"
	    "\"type\":\"VEC3\",\"min\":[0,0,0],\"max\":[1,1,0]},"
	    "{\"bufferView\":1,\"componentType\":5123,\"count\":3,"
	    "\"type\":\"SCALAR\"},"
	    "{\"bufferView\":2,\"componentType\":5126,\"count\":4,"
	    "\"type\":\"VEC3\",\"min\":[0,0,0],\"max\":[1,1,0]}]}";
	/* Instance 0 at vertex 0, instance 1 at vertex 14; in each, A at
	 * 0, B at 3, B again at 7, A as points at 11. */
	static const uint32_t tris[] = {
		0, 1, 2, 3, 4, 5, 4, 6, 5,
		14, 15, 16, 17, 18, 19, 18, 20, 19
	};
	static const uint32_t lines[] = {
		7, 8, 8, 9, 9, 10, 21, 22, 22, 23, 23, 24
	};
	static const uint32_t points[] = { 11, 12, 13, 25, 26, 27 };
	unsigned char buf[92];
	char b64[200], text[2048];
	struct qr_gltf *g = NULL;
	struct qr_diag diag;
	struct qr_geometry geo;
	const float *p;

	(void)state;
	memset(buf, 0, sizeof(buf));
	memcpy(buf, a, sizeof(a));
	memcpy(buf + 36, idx, sizeof(idx));
	memcpy(buf + 44, b, sizeof(b));
	base64(buf, sizeof(buf), b64);
	snprintf(text, sizeof(text), json, b64);
	assert_int_equal(qr_gltf_load(text, strlen(text), NULL, NULL, &g,
	    &diag), QR_OK);
	qr_geometry_init(&geo);
	assert_int_equal(qr_gltf_scene_geometry(g, &geo, &diag), QR_OK);
	assert_int_equal(qr_geometry_finish(&geo), QR_OK);
	assert_int_equal(qr_geometry_vertices(&geo), 28);
	/* A's (1, 0, 0): at (11, 0, 0), then at 2 * 1 + 10 = 12. */
	p = qr_geometry_position(&geo, 1);
	assert_true(p[0] == 11.0f && p[1] == 0.0f && p[2] == 0.0f);
	p = qr_geometry_position(&geo, 15);
	assert_true(p[0] == 12.0f && p[1] == 0.0f);
	/* B's (1, 1, 0) in instance 1: (12, 2, 0). */
	p = qr_geometry_position(&geo, 14 + 3 + 3);
	assert_true(p[0] == 12.0f && p[1] == 2.0f);
	assert_indices(&geo.triangles, 3, tris, 18);
	assert_indices(&geo.lines, 2, lines, 12);
	assert_indices(&geo.points, 1, points, 6);
	qr_geometry_free(&geo);
	qr_gltf_free(g);
}

/* --- The renderer. --- */

static const unsigned char black[3] = { 0, 0, 0 };
static const unsigned char grey[3] = { 128, 128, 128 };

/* A geometry of n vertices (x y z each) and m triangles. */
static void
make(struct qr_geometry *g, const double *v, size_t n, const int *t,
    size_t m)
{
	size_t i;

	qr_geometry_init(g);
	for (i = 0; i < n; i++)
		qr_geometry_vertex(g, v + 3 * i);
	for (i = 0; i < m; i++)
		qr_geometry_triangle(g, t[3 * i], t[3 * i + 1], t[3 * i + 2]);
	assert_int_equal(qr_geometry_finish(g), QR_OK);
}

/*
 * Draws g into a new size x size picture im in the front view, at scale
 * 1 about the origin, which lands at (x, y); mask as qr_render_view's.
 */
static void
front(const struct qr_geometry *g, double x, double y, int size,
    struct qr_image *im, unsigned char *mask)
{
	struct qr_frame f = { { 0, 0, 0 }, 1, x, y };
	struct qr_rect all = { 0, 0, size, size };

	assert_int_equal(qr_image_init(im, size, size, black), QR_OK);
	assert_int_equal(qr_render_view(im, all, QR_VIEW_FRONT, &f, g,
	    qr_geometry_position(g, 0), grey, mask), QR_OK);
}

static void
test_triangle_pixels(void **state)
{
	/*
	 * The front view puts world (x, y) at screen (10.25 - x, 10.25 - y)
	 * with scale 1 about the origin: the triangle (0, 0), (-8, 0),
	 * (0, 9) lands at (10.25, 10.25), (18.25, 10.25), (10.25, 1.25).
	 * Pixel centres (i + 0.5, j + 0.5) inside it: j from 1 to 9, i >=
	 * 10, and left of the edge from (18.25, 10.25) to (10.25, 1.25),
	 * x < 10.25 + 8 (y - 1.25) / 9: row 1 (y = 1.5) has no centre
	 * before 10.47, row 2 one (before 11.36), row 3 two (12.25), row 4
	 * three (13.14), row 5 four (14.03), row 6 five (14.92), row 7 six
	 * (15.81), row 8 seven (16.69), row 9 eight (17.58).  No centre
	 * lies on an edge.  (Sampled at pixel corners instead, the
	 * triangle would cover the same shape one pixel down and right.)
	 */
	static const char *const want[20] = {
		"....................",
		"....................",
		"..........#.........",
		"..........##........",
		"..........###.......",
		"..........####......",
		"..........#####.....",
		"..........######....",
		"..........#######...",
		"..........########..",
		"....................",
	};
	static const double v[9] = { 0, 0, 0, -8, 0, 0, 0, 9, 0 };
	static const int t[3] = { 0, 1, 2 };
	unsigned char mask[400];
	struct qr_image im;
	struct qr_geometry g;
	int x, y;

	(void)state;
	make(&g, v, 3, t, 1);
	front(&g, 10.25, 10.25, 20, &im, mask);
	for (y = 0; y < 20; y++)
		for (x = 0; x < 20; x++) {
			int ink = want[y] != NULL && want[y][x] == '#';

			assert_int_equal(mask[20 * y + x], ink);
			/* Facing the eye: lit fully, the colour itself. */
			assert_int_equal(im.rgb[3 * (20 * y + x)], ink ? 128 : 0);
		}
	qr_image_free(&im);
	qr_geometry_free(&g);
}

static void
test_fill_rule(void **state)
{
	/*
	 * A triangle whose edges run through pixel centres: at screen
	 * (2.5, 2.5), (6.5, 2.5), (2.5, 6.5) (world (7.5, 7.5), (3.5, 7.5),
	 * (7.5, 3.5) in the front view at (10 - x, 10 - y)).  Its top edge
	 * (row 2) and left edge (column 2) keep their centres, its
	 * hypotenuse (i + j = 8) does not: pixels i, j >= 2 with i + j <= 7,
	 * 4 + 3 + 2 + 1 of them, in either winding.
	 */
	static const double v[9] = { 7.5, 7.5, 0, 3.5, 7.5, 0, 7.5, 3.5, 0 };
	static const int t[2][3] = { { 0, 1, 2 }, { 0, 2, 1 } };
	unsigned char mask[144];
	struct qr_image im;
	struct qr_geometry g;
	int k, x, y;

	(void)state;
	for (k = 0; k < 2; k++) {
		make(&g, v, 3, t[k], 1);
		front(&g, 10, 10, 12, &im, mask);
		for (y = 0; y < 12; y++)
			for (x = 0; x < 12; x++)
				assert_int_equal(mask[12 * y + x], x >= 2 &&
				    y >= 2 && x + y <= 7);
		qr_image_free(&im);
		qr_geometry_free(&g);
	}
}

static void
test_zbuffer(void **state)
{
	/*
	 * Two squares in the front view: one facing the eye at z = 0 to the
	 * far side, at screen 2..8 x 2..8, and one nearer the eye (at -Z),
	 * tilted so that it is shaded darker, at screen 4..10 x 4..10.  On
	 * the pixels they share the nearer one shows, whichever is drawn
	 * first.
	 */
	static const double v[24] = {
		0, 0, 0, -6, 0, 0, -6, -6, 0, 0, -6, 0,
		-2, -2, -1, -8, -2, -1, -8, -8, -7, -2, -8, -7
	};
	static const int order[2][12] = {
		{ 0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7 },
		{ 4, 5, 6, 4, 6, 7, 0, 1, 2, 0, 2, 3 }
	};
	struct qr_image im;
	struct qr_geometry g;
	int k, x, y;

	(void)state;
	for (k = 0; k < 2; k++) {
		unsigned char far_rgb, near_rgb;

		make(&g, v, 8, order[k], 4);
		front(&g, 2, 2, 12, &im, NULL);
		far_rgb = im.rgb[3 * (12 * 3 + 3)];
		near_rgb = im.rgb[3 * (12 * 9 + 9)];
		assert_int_equal(far_rgb, 128);
		assert_true(near_rgb != far_rgb && near_rgb != 0);
		for (y = 4; y < 8; y++)
			for (x = 4; x < 8; x++)
				assert_int_equal(im.rgb[3 * (12 * y + x)],
				    near_rgb);
		qr_image_free(&im);
		qr_geometry_free(&g);
	}
}

static void
test_edge_on_sheet(void **state)
{
	/*
	 * A flat sheet seen exactly edge on, the quad y = 0.25, x from -3.5
	 * to 1.5, z from 0 to 2, in the front view at (10 - x, 10 - y): no
	 * area, so it is drawn as its edges, the segment from (8.5, 9.75)
	 * to (13.5, 9.75): pixels 8 to 13 of row 9, and nothing else.
	 */
	static const double v[12] = {
		1.5, 0.25, 0, -3.5, 0.25, 0, -3.5, 0.25, 2, 1.5, 0.25, 2
	};
	static const int t[6] = { 0, 1, 2, 0, 2, 3 };
	unsigned char mask[400];
	struct qr_image im;
	struct qr_geometry g;
	int x, y;

	(void)state;
	make(&g, v, 4, t, 2);
	front(&g, 10, 10, 20, &im, mask);
	for (y = 0; y < 20; y++)
		for (x = 0; x < 20; x++)
			assert_int_equal(mask[20 * y + x], y == 9 && x >= 8 &&
			    x <= 13);
	qr_image_free(&im);
	qr_geometry_free(&g);
}

/* Renders view v of the n vertices at pos (of g's topology) into a 64 x 64
 * mask, at 4 pixels a unit about the origin, the origin at (32, 32). */
static void
silhouette(const struct qr_geometry *g, const float *pos, enum qr_view v,
    unsigned char mask[64 * 64])
{
	struct qr_frame f = { { 0, 0, 0 }, 4, 32, 32 };
	struct qr_rect all = { 0, 0, 64, 64 };
	struct qr_image im;

	assert_int_equal(qr_image_init(&im, 64, 64, black), QR_OK);
	assert_int_equal(qr_render_view(&im, all, v, &f, g, pos, grey, mask),
	    QR_OK);
	qr_image_free(&im);
}

/* An L of two boxes, [0.25, 5.25] x [-1.75, 0.25] x [1, 2] and
 * [0.25, 1.25] x [0.25, 3.25] x [-0.5, 2], as 24 triangles. */
static void
l_shape(struct qr_geometry *g)
{
	static const double box[2][2][3] = {
		{ { 0.25, -1.75, 1 }, { 5.25, 0.25, 2 } },
		{ { 0.25, 0.25, -0.5 }, { 1.25, 3.25, 2 } }
	};
	static const int quads[6][4] = {
		{ 0, 1, 3, 2 }, { 4, 6, 7, 5 }, { 0, 4, 5, 1 },
		{ 2, 3, 7, 6 }, { 0, 2, 6, 4 }, { 1, 5, 7, 3 }
	};
	int b, c, q;

	qr_geometry_init(g);
	for (b = 0; b < 2; b++) {
		int first = (int)qr_geometry_vertices(g);

		/* Corner c has x from bit 0, y from bit 1, z from bit 2. */
		for (c = 0; c < 8; c++) {
			double p[3] = { box[b][c & 1][0], box[b][c >> 1 & 1][1],
			    box[b][c >> 2 & 1][2] };

			qr_geometry_vertex(g, p);
		}
		for (q = 0; q < 6; q++) {
			qr_geometry_triangle(g, first + quads[q][0],
			    first + quads[q][1], first + quads[q][2]);
			qr_geometry_triangle(g, first + quads[q][0],
			    first + quads[q][2], first + quads[q][3]);
		}
	}
	assert_int_equal(qr_geometry_finish(g), QR_OK);
}

/*
 * An L-shaped plate facing view v, 1.5 from the origin along the axis
 * the view looks along: the rectangles [0.25, 5.25] x [-1.75, 0.25] and
 * [0.25, 1.25] x [0.25, 3.25] of the plane's (u, v), as four triangles.
 * (Faces seen exactly edge on are drawn as lines, which a quarter-turn
 * in pixel space does not map exactly, so the plate has none.)
 */
static void
l_plate(struct qr_geometry *g, enum qr_view v)
{
	static const double rect[2][4] = {
		{ 0.25, -1.75, 5.25, 0.25 }, { 0.25, 0.25, 1.25, 3.25 }
	};
	int r, c;

	qr_geometry_init(g);
	for (r = 0; r < 2; r++) {
		int first = (int)qr_geometry_vertices(g);

		for (c = 0; c < 4; c++) {
			double u = rect[r][c == 1 || c == 2 ? 2 : 0];
			double w = rect[r][c >= 2 ? 3 : 1];
			double p[3] = { u, w, 1.5 };

			if (v == QR_VIEW_SIDE) {
				p[0] = 1.5, p[1] = w, p[2] = u;
			} else if (v == QR_VIEW_TOP) {
				p[0] = u, p[1] = 1.5, p[2] = w;
			}
			qr_geometry_vertex(g, p);
		}
		qr_geometry_triangle(g, first, first + 1, first + 2);
		qr_geometry_triangle(g, first, first + 2, first + 3);
	}
	assert_int_equal(qr_geometry_finish(g), QR_OK);
}

static void
test_silhouette_turns_with_the_asset(void **state)
{
	/*
	 * A quarter-turn about the axis a view looks along turns its picture
	 * by a quarter about the origin's pixel corner (32, 32), exactly at
	 * 4 pixels a unit (every vertex lands on a pixel corner):
	 *	front, +90 about z: world (x, y) -> (-y, x), screen (32 - x,
	 *	32 - y) -> (32 + y, 32 - x), so pixel (i, j) -> (63 - j, i);
	 *	side, +90 about x: (y, z) -> (-z, y), screen (32 - z, 32 - y)
	 *	-> (32 - y, 32 + z), so pixel (i, j) -> (j, 63 - i);
	 *	top, +90 about y: (x, z) -> (z, -x), screen (32 - x, 32 - z)
	 *	-> (32 - z, 32 + x), so pixel (i, j) -> (j, 63 - i).
	 * The turned asset's silhouette must be the original's so turned;
	 * the L has no symmetry that would hide a turn the wrong way, and
	 * lies off the origin, so that a turn about another point shows.
	 */
	static const struct {
		enum qr_view	v;
		double		axis[3];
		int		front;	/* the mapping of front, else side's */
	} cases[] = {
		{ QR_VIEW_FRONT, { 0, 0, 1 }, 1 },
		{ QR_VIEW_SIDE, { 1, 0, 0 }, 0 },
		{ QR_VIEW_TOP, { 0, 1, 0 }, 0 }
	};
	static unsigned char before[64 * 64], after[64 * 64];
	struct qr_geometry g;
	size_t k, n;
	float *turned;

	(void)state;
	for (k = 0; k < sizeof(cases) / sizeof(cases[0]); k++) {
		struct qr_vec3 axis = { cases[k].axis[0], cases[k].axis[1],
		    cases[k].axis[2] };
		struct qr_quat q;
		struct qr_rotation rot;
		int i, j, ink = 0, moved = 0;

		l_plate(&g, cases[k].v);
		n = qr_geometry_vertices(&g);
		turned = malloc(3 * n * sizeof(float));
		assert_non_null(turned);
		assert_int_equal(qr_quat_from_axis_angle_units(axis, 90,
		    QR_DEGREES, &q), QR_OK);
		assert_int_equal(qr_rotation_init(q, NULL, &rot), QR_OK);
		memcpy(turned, g.positions.data, 3 * n * sizeof(float));
		qr_rotate(&rot, QR_POINTS, QR_F32, turned, n,
		    3 * sizeof(float));
		silhouette(&g, qr_geometry_position(&g, 0), cases[k].v, before);
		silhouette(&g, turned, cases[k].v, after);
		for (j = 0; j < 64; j++)
			for (i = 0; i < 64; i++) {
				int ti = cases[k].front ? 63 - j : j;
				int tj = cases[k].front ? i : 63 - i;

				assert_int_equal(after[64 * tj + ti],
				    before[64 * j + i]);
				ink += before[64 * j + i];
				moved += before[64 * j + i] !=
				    after[64 * j + i];
			}
		/* Something was drawn, and the turn changed the picture. */
		assert_true(ink > 50);
		assert_true(moved > 50);
		free(turned);
		qr_geometry_free(&g);
	}
}

/*
 * The glyphs of "no geometry", written out by hand here (5 x 8 each,
 * rows from the top) for an independent check of the font.
 */
static const struct {
	char		 c;
	const char	*rows[8];
} letters[] = {
	{ 'n', { ".....", ".....", "####.", "#...#", "#...#", "#...#",
	    "#...#", "....." } },
	{ 'o', { ".....", ".....", ".###.", "#...#", "#...#", "#...#",
	    ".###.", "....." } },
	{ 'g', { ".....", ".....", ".####", "#...#", "#...#", ".####",
	    "....#", ".###." } },
	{ 'e', { ".....", ".....", ".###.", "#...#", "#####", "#....",
	    ".###.", "....." } },
	{ 'm', { ".....", ".....", "##.#.", "#.#.#", "#.#.#", "#.#.#",
	    "#.#.#", "....." } },
	{ 't', { ".#...", ".#...", "####.", ".#...", ".#...", ".#..#",
	    "..##.", "....." } },
	{ 'r', { ".....", ".....", "#.##.", "##..#", "#....", "#....",
	    "#....", "....." } },
	{ 'y', { ".....", ".....", "#...#", "#...#", "#...#", ".####",
	    "....#", ".###." } },
	{ ' ', { ".....", ".....", ".....", ".....", ".....", ".....",
	    ".....", "....." } }
};

/* The pixels of text at scale 1: 8 rows, a column between glyphs. */
static void
pattern(const char *text, char rows[8][128])
{
	size_t i, k, n = strlen(text);
	int j;

	for (j = 0; j < 8; j++) {
		rows[j][0] = '\0';
		for (i = 0; i < n; i++) {
			for (k = 0; letters[k].c != text[i]; k++)
				assert_true(k + 1 < sizeof(letters) /
				    sizeof(letters[0]));
			if (i > 0)
				strcat(rows[j], ".");
			strcat(rows[j], letters[k].rows[j]);
		}
	}
}

/* How many places of im show the pixels rows[8] (ink: rgb), exactly. */
static int
occurrences(const struct qr_image *im, char rows[8][128],
    const unsigned char rgb[3])
{
	int w = (int)strlen(rows[0]), x, y, i, j, found = 0;

	for (y = 0; y + 8 <= im->height; y++)
		for (x = 0; x + w <= im->width; x++) {
			int same = 1;

			for (j = 0; j < 8 && same; j++)
				for (i = 0; i < w && same; i++) {
					const unsigned char *p = im->rgb + 3 *
					    ((size_t)(y + j) * (size_t)im->width +
					    (size_t)(x + i));

					same = (memcmp(p, rgb, 3) == 0) ==
					    (rows[j][i] == '#');
				}
			found += same;
		}
	return found;
}

/* Draws the preview of g (after: the same positions) at 300 x 200. */
static void
draw(const struct qr_geometry *g, struct qr_image *im)
{
	struct qr_preview p;

	memset(&p, 0, sizeof(p));
	p.geometry = g;
	p.after = qr_geometry_vertices(g) > 0 ?
	    qr_geometry_position(g, 0) : NULL;
	p.caption = "quaternion 1 0 0 0";
	assert_int_equal(qr_image_init(im, 300, 200, black), QR_OK);
	assert_int_equal(qr_preview_draw(&p, im), QR_OK);
}

static void
test_empty_says_no_geometry(void **state)
{
	char rows[8][128];
	struct qr_geometry g;
	struct qr_image im;

	(void)state;
	pattern("no geometry", rows);
	/* Nothing: the words in each of the six views. */
	qr_geometry_init(&g);
	draw(&g, &im);
	assert_int_equal(occurrences(&im, rows, qr_text_rgb), 6);
	qr_image_free(&im);
	/* A triangle: not once. */
	l_shape(&g);
	draw(&g, &im);
	assert_int_equal(occurrences(&im, rows, qr_text_rgb), 0);
	qr_image_free(&im);
	qr_geometry_free(&g);
}

static void
test_preview_colours(void **state)
{
	struct qr_geometry g;
	struct qr_image im;
	size_t i, n;
	int k, seen[5] = { 0, 0, 0, 0, 0 };

	(void)state;
	/* The axes in red, green and blue and the pivot (the origin, by
	 * the L) in magenta are all in the picture. */
	l_shape(&g);
	draw(&g, &im);
	n = (size_t)im.width * (size_t)im.height;
	for (i = 0; i < n; i++) {
		for (k = 0; k < 3; k++)
			seen[k] += memcmp(im.rgb + 3 * i, qr_axis_rgb[k], 3) ==
			    0;
		seen[3] += memcmp(im.rgb + 3 * i, qr_pivot_rgb, 3) == 0;
		seen[4] += memcmp(im.rgb + 3 * i, qr_text_rgb, 3) == 0;
	}
	for (k = 0; k < 5; k++)
		assert_true(seen[k] > 20);
	qr_image_free(&im);
	qr_geometry_free(&g);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_obj_geometry),
		cmocka_unit_test(test_ply_ascii_geometry),
		cmocka_unit_test(test_ply_binary_geometry),
		cmocka_unit_test(test_ply_ascii_faces_across_reads),
		cmocka_unit_test(test_gltf_geometry),
		cmocka_unit_test(test_triangle_pixels),
		cmocka_unit_test(test_fill_rule),
		cmocka_unit_test(test_zbuffer),
		cmocka_unit_test(test_edge_on_sheet),
		cmocka_unit_test(test_silhouette_turns_with_the_asset),
		cmocka_unit_test(test_empty_says_no_geometry),
		cmocka_unit_test(test_preview_colours),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
