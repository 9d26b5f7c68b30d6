/*
 * Unit tests of the mesh a conversion holds (include/quatrot/mesh.h):
 * OBJ corners split into vertices, faces checked and fanned, the OBJ and
 * PLY collecting passes as a mesh sink, and the OFF and STL readers on
 * hostile counts.  Expected values are worked out by hand in comments.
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
#include "mesh_read.h"
#include "quatrot/mesh.h"

/* Value i of a, which these tests' meshes store as float. */
static const float *
vector(const struct qr_mesh *m, const struct qr_array *a, size_t i)
{
	assert_false(m->doubles);
	return (const float *)a->data + (a == &m->texcoords ? 2 : 3) * i;
}

static const float *
position(const struct qr_mesh *m, size_t i)
{
	return vector(m, &m->positions, i);
}

static uint32_t
corner(const struct qr_mesh *m, size_t i)
{
	return ((const uint32_t *)m->corners.data)[i];
}

/* Runs a collecting pass of OBJ (ply 0) or PLY with a mesh sink. */
static qr_status
collect(int ply, const char *input, struct qr_mesh *m)
{
	char path[] = "/tmp/quatrot-mesh-test.XXXXXX";
	int fd = mkstemp(path), err;
	struct qr_reader in;
	struct qr_job job;
	qr_status st;

	assert_true(fd >= 0);
	assert_int_equal(write(fd, input, strlen(input)),
	    (ssize_t)strlen(input));
	close(fd);
	assert_int_equal(qr_reader_open(path, 4096, &in, &err), QR_OK);
	unlink(path);
	memset(&job, 0, sizeof(job));
	qr_bounds_init(&job.bounds);
	qr_mesh_init(m, ply);
	job.mesh = m;
	st = ply ? qr_ply_process(&in, NULL, &job) :
	    qr_obj_process(&in, NULL, &job);
	qr_job_free(&job);
	qr_reader_close(&in);
	return st;
}

/*
 * Two triangles share v 1 and v 3 but not their normals: (1, vn 1) and
 * (1, vn 2) are two vertices, as are (3, vn 1) and (3, vn 2): 4 positions
 * become 6 vertices, 2 of them copies.
 */
static void
test_obj_corners_split(void **state)
{
	struct qr_mesh m;
	uint64_t bad = 0;

	(void)state;
	assert_int_equal(collect(0, "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
	    "vn 0 0 1\nvn 0 0 -1\nf 1//1 2//1 3//1\nf 1//2 3//2 4//2\n", &m),
	    QR_OK);
	assert_int_equal(qr_mesh_finish(&m, &bad), QR_OK);
	assert_int_equal(qr_mesh_vertices(&m), 6);
	assert_int_equal(m.split, 2);
	assert_int_equal(m.normals.count, 6);
	/* The second face's first corner is the copy of v 1 (vertex 4),
	 * its second the copy of v 3 (vertex 5), its third v 4 (3). */
	assert_int_equal(corner(&m, 3), 4);
	assert_int_equal(corner(&m, 4), 5);
	assert_int_equal(corner(&m, 5), 3);
	assert_true(position(&m, 4)[0] == 0 && position(&m, 4)[1] == 0);
	assert_true(position(&m, 5)[0] == 0 && position(&m, 5)[1] == 1);
	assert_true(vector(&m, &m.normals, 4)[2] == -1);
	assert_true(vector(&m, &m.normals, 0)[2] == 1);
	qr_mesh_free(&m);
}

/*
 * Negative references count back from what was read: in the face after
 * three v and one vt, -1 is v 3 and vt 1.  A vt that does not exist is
 * left out and counted; "f 1 2" is dropped and counted; a v that does not
 * exist is an error naming the face.
 */
static void
test_obj_references(void **state)
{
	struct qr_mesh m;
	uint64_t bad = 0;

	(void)state;
	assert_int_equal(collect(0, "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0.5 1\n"
	    "f 1/9 2/1 -1/-1\nf 1 2\n", &m), QR_OK);
	assert_int_equal(qr_mesh_finish(&m, &bad), QR_OK);
	assert_int_equal(m.extra.missing_refs, 1);
	assert_int_equal(m.extra.short_faces, 1);
	assert_int_equal(qr_mesh_faces(&m), 1);
	assert_int_equal(corner(&m, 2), 2);
	qr_mesh_free(&m);
	assert_int_equal(collect(0, "v 0 0 0\nv 1 0 0\nf 1 2 3\n", &m), QR_OK);
	assert_int_equal(qr_mesh_finish(&m, &bad), QR_ERR_PARSE);
	assert_int_equal(bad, 0);
	qr_mesh_free(&m);
}

/*
 * An ascii PLY's colours (uchar over 255), normals and face lists, with
 * a custom property counted once.
 */
static void
test_ply_mesh(void **state)
{
	struct qr_mesh m;
	uint64_t bad = 0;
	const float *c;

	(void)state;
	assert_int_equal(collect(1, "ply\nformat ascii 1.0\nelement vertex 3\n"
	    "property float x\nproperty float y\nproperty float z\n"
	    "property uchar red\nproperty uchar green\nproperty uchar blue\n"
	    "property float quality\nelement face 1\n"
	    "property list uchar int vertex_indices\nend_header\n"
	    "0 0 0 255 0 51 1\n1 0 0 0 255 0 2\n0 1 0 0 0 255 3\n3 0 1 2\n",
	    &m), QR_OK);
	assert_int_equal(qr_mesh_finish(&m, &bad), QR_OK);
	assert_int_equal(qr_mesh_vertices(&m), 3);
	assert_int_equal(qr_mesh_faces(&m), 1);
	assert_int_equal(m.extra.custom, 1);
	c = m.colors.data;
	assert_true(c[0] == 1.0f && c[1] == 0.0f && c[2] == 0.2f && c[3] == 1);
	qr_mesh_free(&m);
}

/* A quad and a pentagon fan into 2 + 3 triangles from their first corner. */
static void
test_triangulate(void **state)
{
	static const int64_t last[3] = { 0, 3, 4 };
	struct qr_mesh m;
	uint64_t bad = 0, split = 0;
	int k;

	(void)state;
	assert_int_equal(collect(0, "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
	    "v 0 2 0\nf 1 2 3 4\nf 1 2 3 4 5\n", &m), QR_OK);
	assert_int_equal(qr_mesh_finish(&m, &bad), QR_OK);
	assert_int_equal(qr_mesh_triangulate(&m, &split), QR_OK);
	assert_int_equal(split, 2);
	assert_int_equal(qr_mesh_faces(&m), 5);
	/* The pentagon's last triangle is (1, 4, 5), 0-based 0 3 4. */
	for (k = 0; k < 3; k++)
		assert_int_equal(corner(&m, 12 + (size_t)k), last[k]);
	qr_mesh_free(&m);
}

/* Counts a file cannot hold are refused before anything is read. */
static void
test_hostile_counts(void **state)
{
	static const char huge_off[] = "OFF\n99999999 1 0\n0 0 0\n";
	unsigned char stl[134];
	struct qr_mesh m;
	struct qr_diag d;

	(void)state;
	memset(&d, 0, sizeof(d));
	qr_mesh_init(&m, 1);
	assert_int_equal(qr_off_read(huge_off, sizeof(huge_off) - 1, &m, &d),
	    QR_ERR_PARSE);
	assert_int_equal(m.positions.count, 0);
	assert_non_null(strstr(d.msg, "cannot hold"));
	qr_mesh_free(&m);
	/* A binary STL claiming 2^28 - 1 triangles in 134 bytes. */
	memset(stl, 0, sizeof(stl));
	stl[80] = 0xff, stl[81] = 0xff, stl[82] = 0xff, stl[83] = 0x0f;
	qr_mesh_init(&m, 1);
	assert_int_equal(qr_stl_read((const char *)stl, sizeof(stl), &m, &d),
	    QR_ERR_PARSE);
	assert_int_equal(m.positions.count, 0);
	qr_mesh_free(&m);
}

/* Corners of equal position in an STL are one vertex: 2 facets, 4. */
static void
test_stl_welds(void **state)
{
	static const char stl[] = "solid s\n"
	    "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
	    "vertex 0 1 0\nendloop\nendfacet\n"
	    "facet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 1 1 0\n"
	    "vertex 0 1 0\nendloop\nendfacet\nendsolid s\n";
	struct qr_mesh m;
	struct qr_diag d;

	(void)state;
	memset(&d, 0, sizeof(d));
	qr_mesh_init(&m, 1);
	assert_int_equal(qr_stl_read(stl, sizeof(stl) - 1, &m, &d), QR_OK);
	assert_int_equal(qr_mesh_vertices(&m), 4);
	assert_int_equal(m.extra.face_normals, 2);
	assert_int_equal(corner(&m, 3), 1);
	assert_int_equal(corner(&m, 5), 2);
	qr_mesh_free(&m);
}

/*
 * An OBJ's vectors are float32 where their tokens have at most 9
 * significant digits: the mesh stores floats, each the nearest float to
 * its token (0.1 is not the double 0.1 rounded twice).
 */
static void
test_obj_floats(void **state)
{
	struct qr_mesh m;
	uint64_t bad;

	(void)state;
	assert_int_equal(collect(0, "v 0.1 0.2 0.3\nv 1e-3 -2 3.5\n"
	    "vt 0.25 0.125\nf 1/1 2/1 1/1\n", &m), QR_OK);
	assert_false(m.doubles);
	assert_false(m.wide);
	assert_true(position(&m, 0)[0] == 0.1f &&
	    position(&m, 0)[1] == 0.2f && position(&m, 0)[2] == 0.3f);
	assert_true(position(&m, 1)[0] == 1e-3f);
	assert_true(vector(&m, &m.texcoords, 0)[1] == 0.125f);
	assert_int_equal(qr_mesh_finish(&m, &bad), QR_OK);
	qr_mesh_free(&m);
}

/*
 * A vector with a token of more than 9 digits (or beyond float's range)
 * is double: from it on the mesh stores doubles, the float vectors before
 * it widened exactly, each vector keeping its own precision.
 */
static void
test_obj_widens(void **state)
{
	struct qr_mesh m;
	double v[3];

	(void)state;
	assert_int_equal(collect(0, "v 0.1 0.2 0.3\nv 0.1234567891234 0.2 "
	    "0.3\nv 0.1 0.2 0.3\nv 1e300 0 0\nvn 0 0 1\n"
	    "vt 0.1 0.1234567891234\n", &m), QR_OK);
	assert_true(m.doubles);
	assert_true(m.wide);
	qr_mesh_get(&m, &m.positions, 0, v);
	assert_true(v[0] == (double)0.1f && v[2] == (double)0.3f);
	qr_mesh_get(&m, &m.positions, 1, v);
	/* The whole vector is read in double, the short tokens too. */
	assert_true(v[0] == 0.1234567891234 && v[1] == 0.2 && v[2] == 0.3);
	qr_mesh_get(&m, &m.positions, 2, v);
	assert_true(v[0] == (double)0.1f);
	qr_mesh_get(&m, &m.positions, 3, v);
	assert_true(v[0] == 1e300);
	qr_mesh_get(&m, &m.normals, 0, v);
	assert_true(v[2] == 1);
	/* A vt is one vector too: its short token read in double. */
	qr_mesh_get(&m, &m.texcoords, 0, v);
	assert_true(v[0] == 0.1 && v[1] == 0.1234567891234);
	qr_mesh_free(&m);
}

/*
 * OFF and ascii STL text follow the same rule: a vector of short tokens
 * is float32, one with a token of more than 9 digits double, and the
 * mesh then holds doubles.
 */
static void
test_off_stl_widen(void **state)
{
	static const char off[] = "OFF\n2 0 0\n0.1 0.2 0.3\n"
	    "0.1 0.1234567891234 0.3\n";
	static const char stl[] = "solid s\nfacet normal 0 0 1\nouter loop\n"
	    "vertex 0.1 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n"
	    "endsolid s\n";
	struct qr_mesh m;
	struct qr_diag d;
	double v[3];

	(void)state;
	memset(&d, 0, sizeof(d));
	qr_mesh_init(&m, 1);
	assert_int_equal(qr_off_read(off, sizeof(off) - 1, &m, &d), QR_OK);
	assert_true(m.doubles && m.wide);
	qr_mesh_get(&m, &m.positions, 0, v);
	assert_true(v[0] == (double)0.1f && v[2] == (double)0.3f);
	qr_mesh_get(&m, &m.positions, 1, v);
	assert_true(v[0] == 0.1 && v[1] == 0.1234567891234 && v[2] == 0.3);
	qr_mesh_free(&m);
	qr_mesh_init(&m, 1);
	assert_int_equal(qr_stl_read(stl, sizeof(stl) - 1, &m, &d), QR_OK);
	assert_false(m.doubles);
	assert_true(position(&m, 0)[0] == 0.1f);
	qr_mesh_free(&m);
}

/*
 * A part in double appended to a mesh of floats widens the mesh; a part
 * of floats appended to a mesh of doubles is widened as it goes in.
 */
static void
test_append_widens(void **state)
{
	struct qr_mesh m, part;
	const double a[3] = { 0.5, 1.5, 2.5 }, b[3] = { 0.1, 0.2, 0.3 };
	double v[3];

	(void)state;
	qr_mesh_init(&m, 0);
	qr_mesh_init(&part, 0);
	qr_mesh_position(&m, a);
	qr_mesh_widen(&part, 1);
	qr_mesh_position(&part, b);
	assert_int_equal(qr_mesh_append(&m, &part), 1);
	assert_true(m.doubles && m.wide);
	qr_mesh_get(&m, &m.positions, 0, v);
	assert_true(v[0] == 0.5 && v[2] == 2.5);
	qr_mesh_get(&m, &m.positions, 1, v);
	assert_true(v[0] == 0.1 && v[2] == 0.3);
	qr_mesh_free(&part);
	qr_mesh_init(&part, 0);
	qr_mesh_position(&part, b);
	assert_int_equal(qr_mesh_append(&m, &part), 1);
	qr_mesh_get(&m, &m.positions, 2, v);
	assert_true(v[0] == (double)0.1f && v[2] == (double)0.3f);
	assert_false(m.failed);
	qr_mesh_free(&part);
	qr_mesh_free(&m);
}

/*
 * Floats so large that a turn (and the pivot's shift) could take them
 * beyond float's range are turned in double: finite, for a target that
 * holds doubles to write.
 */
static void
test_rotate_near_float_limit(void **state)
{
	struct qr_mesh m;
	struct qr_rotation r;
	struct qr_quat q;
	struct qr_vec3 z = { 0, 0, 1 };
	const double p[3] = { 3e38, 3e38, 0 };
	double v[3];
	uint64_t bad;

	(void)state;
	qr_mesh_init(&m, 1);
	qr_mesh_position(&m, p);
	assert_false(m.doubles);
	assert_int_equal(qr_mesh_finish(&m, &bad), QR_OK);
	assert_int_equal(qr_quat_from_axis_angle_units(z, 45, QR_DEGREES, &q),
	    QR_OK);
	assert_int_equal(qr_rotation_init(q, NULL, &r), QR_OK);
	assert_int_equal(qr_mesh_rotate(&m, &r), QR_OK);
	assert_true(m.doubles);
	assert_false(m.wide);
	qr_mesh_get(&m, &m.positions, 0, v);
	assert_true(fabs(v[1] / ((double)3e38f * sqrt(2)) - 1) < 1e-15);
	assert_false(qr_mesh_fits_float(&m));
	qr_mesh_free(&m);
}

/* A PLY's double or 32-bit integer position is held in double. */
static void
test_ply_widens(void **state)
{
	struct qr_mesh m;
	double v[3];

	(void)state;
	assert_int_equal(collect(1, "ply\nformat ascii 1.0\nelement vertex 1\n"
	    "property int x\nproperty int y\nproperty int z\nend_header\n"
	    "16777217 0 -16777217\n", &m), QR_OK);
	assert_true(m.doubles);
	assert_false(m.wide);
	qr_mesh_get(&m, &m.positions, 0, v);
	assert_true(v[0] == 16777217 && v[2] == -16777217);
	qr_mesh_free(&m);
	assert_int_equal(collect(1, "ply\nformat ascii 1.0\nelement vertex 1\n"
	    "property float x\nproperty float y\nproperty double z\n"
	    "end_header\n0.1 0.1 0.1\n", &m), QR_OK);
	assert_true(m.doubles && m.wide);
	qr_mesh_get(&m, &m.positions, 0, v);
	assert_true(v[0] == (double)0.1f && v[2] == 0.1);
	qr_mesh_free(&m);
}

/*
 * A statement longer than the block the OBJ reader reads at a time (4
 * MiB) is read whole into the mesh: a face of 2.4M corners on a 4.8 MB
 * line.  It was copied past the mesh unread, and the face lost.
 */
static void
test_obj_long_statement(void **state)
{
	static const char head[] = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf";
	size_t corners = 2400000, len = sizeof(head) - 1 + 2 * corners + 8, i;
	char *text = malloc(len + 1), *p;
	struct qr_mesh m;
	uint64_t bad;

	(void)state;
	assert_non_null(text);
	p = text + sizeof(head) - 1;
	memcpy(text, head, sizeof(head) - 1);
	for (i = 0; i < corners; i++) {
		*p++ = ' ';
		*p++ = (char)('1' + i % 3);
	}
	memcpy(p, "\n# end\n", 8);
	assert_true(strlen(text) > (4u << 20));
	assert_int_equal(collect(0, text, &m), QR_OK);
	free(text);
	assert_int_equal(qr_mesh_faces(&m), 1);
	assert_int_equal(m.corners.count, corners);
	assert_int_equal(qr_mesh_finish(&m, &bad), QR_OK);
	assert_int_equal(qr_mesh_vertices(&m), 3);
	qr_mesh_free(&m);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_obj_corners_split),
		cmocka_unit_test(test_obj_references),
		cmocka_unit_test(test_ply_mesh),
		cmocka_unit_test(test_triangulate),
		cmocka_unit_test(test_hostile_counts),
		cmocka_unit_test(test_stl_welds),
		cmocka_unit_test(test_obj_floats),
		cmocka_unit_test(test_obj_widens),
		cmocka_unit_test(test_off_stl_widen),
		cmocka_unit_test(test_append_widens),
		cmocka_unit_test(test_rotate_near_float_limit),
		cmocka_unit_test(test_ply_widens),
		cmocka_unit_test(test_obj_long_statement),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
