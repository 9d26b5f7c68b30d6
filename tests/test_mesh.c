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

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "format.h"
#include "mesh_read.h"
#include "quatrot/mesh.h"

static const double *
position(const struct qr_mesh *m, size_t i)
{
	return (const double *)m->positions.data + 3 * i;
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
	assert_true(((const double *)m.normals.data)[3 * 4 + 2] == -1);
	assert_true(((const double *)m.normals.data)[3 * 0 + 2] == 1);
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
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
