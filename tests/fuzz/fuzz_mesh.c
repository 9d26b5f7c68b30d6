/*
 * libFuzzer harness for the mesh a conversion builds (src/mesh): the OFF
 * and STL readers (qr_off_read, qr_stl_read), the Draco file reader
 * (qr_drc_read, Draco's decoder behind quatrot's checks), and the OBJ and
 * PLY collecting passes with a mesh sink, each over the same input.  The
 * OBJ pass runs twice, on one thread and with every block split between
 * two, and must read the same mesh (or fail at the same line) both ways.
 *
 * Every mesh that reads is finished (qr_mesh_finish) and checked: each
 * corner names a vertex, each per-vertex array holds one entry a vertex,
 * faces have three corners or more and their corners add up.  It is then
 * turned by 90 degrees about x four times, which must give every
 * position and normal back exactly; turned by a general rotation; fanned
 * into triangles (each face then of three corners, as many as the fans
 * make); and written as OBJ (a line a value and a face), as GLB, whose
 * header must give its real length and whose chunks must be aligned, and
 * as a .gltf with its buffer inside; a Draco file is also written
 * again as it was encoded.  ASan, UBSan and LSan run throughout.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "format.h"
#include "mesh_read.h"
#include "mesh_write.h"
#include "quatrot/kernel.h"
#include "quatrot/mesh.h"
#include "quatrot/quat.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void
fail(const char *what, const char *how)
{
	fprintf(stderr, "invariant: %s: %s\n", what, how);
	abort();
}

/* The rotation by degrees about (x, y, z) about the origin. */
static void
rotation(double x, double y, double z, double degrees, struct qr_rotation *r)
{
	struct qr_quat q;
	struct qr_vec3 axis = { x, y, z };

	if (qr_quat_from_axis_angle(axis, degrees * M_PI / 180, &q) != QR_OK ||
	    qr_rotation_init(q, NULL, r) != QR_OK)
		fail("rotation", "could not be made");
}

/* The shape a finished mesh must have. */
static void
check_finished(const struct qr_mesh *m, const char *what)
{
	const uint32_t *faces = m->faces.data;
	const uint32_t *c = m->corners.data;
	size_t nv = m->positions.count, i, sum = 0;

	if ((m->normals.count != 0 && m->normals.count != nv) ||
	    (m->texcoords.count != 0 && m->texcoords.count != nv) ||
	    (m->colors.count != 0 && m->colors.count != nv))
		fail(what, "an array of another length than the vertices");
	for (i = 0; i < m->faces.count; i++) {
		if (faces[i] < 3)
			fail(what, "a face of fewer than three corners");
		sum += faces[i];
	}
	if (sum != m->corners.count)
		fail(what, "corners and faces do not add up");
	for (i = 0; i < m->corners.count; i++)
		if (c[i] >= nv)
			fail(what, "a corner names no vertex");
}

/* Four quarter-turns give every position and normal back exactly. */
static void
check_quarter_turns(struct qr_mesh *m, const char *what)
{
	struct qr_rotation r;
	size_t np = m->positions.count, nn = m->normals.count, i;
	double *p = malloc(3 * np * sizeof(double) + 1);
	double *n = malloc(3 * nn * sizeof(double) + 1);
	double v[3];
	int k;

	if (p == NULL || n == NULL)
		fail(what, "out of memory");
	for (i = 0; i < np; i++)
		qr_mesh_get(m, &m->positions, i, p + 3 * i);
	for (i = 0; i < nn; i++)
		qr_mesh_get(m, &m->normals, i, n + 3 * i);
	rotation(1, 0, 0, 90, &r);
	for (k = 0; k < 4; k++)
		if (qr_mesh_rotate(m, &r) != QR_OK)
			fail(what, "out of memory");
	for (i = 0; i < np; i++) {
		qr_mesh_get(m, &m->positions, i, v);
		if (memcmp(v, p + 3 * i, sizeof(v)) != 0)
			fail(what, "four quarter-turns moved a position");
	}
	for (i = 0; i < nn; i++) {
		qr_mesh_get(m, &m->normals, i, v);
		if (memcmp(v, n + 3 * i, sizeof(v)) != 0)
			fail(what, "four quarter-turns moved a normal");
	}
	free(p);
	free(n);
}

/* The little-endian 32-bit value at p. */
static uint32_t
le32(const unsigned char *p)
{
	return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 |
	    (uint32_t)p[3] << 24;
}

/* A growable buffer that qr_mesh_put appends to. */
struct bytes {
	unsigned char	*data;
	size_t		 len, cap;
};

static void
bytes_put(void *ctx, const void *data, size_t len)
{
	struct bytes *b = ctx;

	if (b->len + len > b->cap) {
		b->cap = (b->len + len) * 2;
		if ((b->data = realloc(b->data, b->cap)) == NULL)
			fail("bytes", "out of memory");
	}
	memcpy(b->data + b->len, data, len);
	b->len += len;
}

static void
check_glb(const struct bytes *w, const char *what)
{
	uint32_t json;

	if (w->len < 20 || memcmp(w->data, "glTF", 4) != 0 ||
	    le32(w->data + 8) != w->len)
		fail(what, "a GLB header that does not give its length");
	json = le32(w->data + 12);
	if (json % 4 != 0 || 20 + (size_t)json > w->len ||
	    (20 + json != w->len && (w->len - 20 - json < 8 ||
	    le32(w->data + 20 + json) % 4 != 0 ||
	    28 + (size_t)json + le32(w->data + 20 + json) != w->len)))
		fail(what, "GLB chunks that do not fill the file, aligned");
}

/* Everything a read mesh goes through in a conversion. */
static void
convert(struct qr_mesh *m, const char *what)
{
	struct qr_rotation r;
	struct qr_mesh_written w;
	struct bytes glb = { NULL, 0, 0 };
	uint64_t bad, split, fans = 0;
	size_t i;
	qr_status st;

	if ((st = qr_mesh_finish(m, &bad)) != QR_OK) {
		if (st != QR_ERR_PARSE && st != QR_ERR_NOMEM)
			fail(what, "finish gave an unexpected status");
		if (st == QR_ERR_PARSE && bad >= m->faces.count)
			fail(what, "a bad face that does not exist");
		return;
	}
	check_finished(m, what);
	check_quarter_turns(m, what);
	rotation(1, 2, 3, 37, &r);
	if (qr_mesh_rotate(m, &r) != QR_OK)
		return;
	for (i = 0; i < m->faces.count; i++)
		fans += ((uint32_t *)m->faces.data)[i] - 2;
	if (qr_mesh_write_obj(m, 0, "fuzz", &w) == QR_OK) {
		size_t lines = 0, want = 1 + m->positions.count +
		    m->texcoords.count + m->normals.count + m->faces.count;

		for (i = 0; i < w.len; i++)
			lines += w.data[i] == '\n';
		if (lines != want || (w.len > 0 && w.data[w.len - 1] != '\n'))
			fail(what, "OBJ of other lines than the mesh holds");
		qr_mesh_written_free(&w);
	}
	if (qr_mesh_triangulate(m, &split) != QR_OK)
		return;
	if (m->faces.count != fans)
		fail(what, "triangles of another number than the fans make");
	check_finished(m, what);
	if (qr_mesh_write_glb(m, "fuzz", bytes_put, &glb, &w) == QR_OK) {
		if (w.len != glb.len)
			fail(what, "a GLB of another length than it says");
		check_glb(&glb, what);
	}
	free(glb.data);
	glb.data = NULL;
	glb.len = glb.cap = 0;
	if (qr_mesh_write_gltf(m, "fuzz", "out.bin", bytes_put, &glb, &w) ==
	    QR_OK) {
		if (w.len < 3 || w.data[0] != '{' ||
		    memcmp(w.data + w.len - 2, "}\n", 2) != 0)
			fail(what, "a .gltf that is not one JSON object");
		qr_mesh_written_free(&w);
	}
	free(glb.data);
}

/*
 * A Draco file that read is written again as it was encoded, if its faces
 * are triangles (convert() fans them): the writer decodes what it wrote
 * and compares, and says why when it refuses.
 */
static void
check_drc(const struct qr_mesh *m, const struct qr_drc_info *info)
{
	struct qr_mesh_written w;
	struct qr_diag d;
	size_t i;

	for (i = 0; i < m->faces.count; i++)
		if (((const uint32_t *)m->faces.data)[i] != 3)
			return;
	if (!m->finished)
		return;
	memset(&d, 0, sizeof(d));
	if (qr_drc_write(m, info, NULL, &w, &d) != QR_OK) {
		if (d.msg[0] == '\0')
			fail("DRC", "written again, refused without a reason");
		return;
	}
	if (w.len == 0)
		fail("DRC", "written again as nothing");
	qr_mesh_written_free(&w);
}

/*
 * A collecting pass of process over the input in fd with a mesh sink into
 * m (which the caller frees), OBJ blocks split between two threads from
 * split_min bytes (0: the default).  Returns its status, its diagnostic
 * in *diag.
 */
static qr_status
read_into(qr_status (*process)(struct qr_reader *, struct qr_writer *,
    struct qr_job *), int fd, size_t split_min, struct qr_mesh *m,
    struct qr_diag *diag, const char *what)
{
	struct qr_reader in;
	struct qr_job job;
	char path[64];
	int err = 0;
	qr_status st;

	snprintf(path, sizeof(path), "/proc/self/fd/%d", fd);
	if (qr_reader_open(path, 4096, &in, &err) != QR_OK)
		fail(what, "the input cannot be opened");
	memset(&job, 0, sizeof(job));
	qr_bounds_init(&job.bounds);
	job.mesh = m;
	job.obj_split_min = split_min;
	st = process(&in, NULL, &job);
	*diag = job.diag;
	qr_job_free(&job);
	qr_reader_close(&in);
	return st;
}

/* Whether arrays a and b hold the same bytes (items of size bytes). */
static int
same_array(const struct qr_array *a, const struct qr_array *b, size_t size)
{
	return a->count == b->count && (a->count == 0 ||
	    memcmp(a->data, b->data, a->count * size) == 0);
}

/*
 * The OBJ reader on one thread and on two (every block split, the second
 * half read into a part of its own and appended, or read again) must
 * read the same mesh, or fail the same way at the same line.
 */
static void
compare_threads(int fd)
{
	struct qr_mesh one, two;
	struct qr_diag d1, d2;
	qr_status s1, s2;
	size_t number;

	qr_mesh_init(&one, 0);
	qr_mesh_init(&two, 0);
	s1 = read_into(qr_obj_process, fd, SIZE_MAX, &one, &d1, "OBJ");
	s2 = read_into(qr_obj_process, fd, 1, &two, &d2, "OBJ split");
	number = one.doubles ? sizeof(double) : sizeof(float);
	if (s1 != s2)
		fail("OBJ split", "another status than on one thread");
	if (s1 != QR_OK && (d1.line != d2.line || strcmp(d1.msg, d2.msg) != 0))
		fail("OBJ split", "another error than on one thread");
	if (s1 == QR_OK && (one.doubles != two.doubles ||
	    !same_array(&one.positions, &two.positions, 3 * number) ||
	    !same_array(&one.normals, &two.normals, 3 * number) ||
	    !same_array(&one.texcoords, &two.texcoords, 2 * number) ||
	    !same_array(&one.colors, &two.colors, 4 * sizeof(float)) ||
	    !same_array(&one.corners, &two.corners, sizeof(uint32_t)) ||
	    !same_array(&one.faces, &two.faces, sizeof(uint32_t)) ||
	    !same_array(&one.ref_t, &two.ref_t, sizeof(int32_t)) ||
	    !same_array(&one.ref_n, &two.ref_n, sizeof(int32_t)) ||
	    memcmp(&one.extra, &two.extra, sizeof(one.extra)) != 0 ||
	    one.wide != two.wide || one.has_alpha != two.has_alpha))
		fail("OBJ split", "another mesh than on one thread");
	if (s1 == QR_OK)
		convert(&two, "OBJ");
	qr_mesh_free(&one);
	qr_mesh_free(&two);
}

/* A collecting pass of process over the input in fd, converted. */
static void
collect(qr_status (*process)(struct qr_reader *, struct qr_writer *,
    struct qr_job *), int fd, int per_vertex, const char *what)
{
	struct qr_mesh m;
	struct qr_diag d;

	qr_mesh_init(&m, per_vertex);
	if (read_into(process, fd, 0, &m, &d, what) == QR_OK)
		convert(&m, what);
	qr_mesh_free(&m);
}

int
LLVMFuzzerInitialize(int *argc, char ***argv)
{
	(void)argc;
	(void)argv;
	return 0;
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct qr_diag d;
	struct qr_mesh m;
	struct qr_drc_info drc;
	int fd;

	if (size > 65536)
		return 0;
	memset(&d, 0, sizeof(d));
	qr_mesh_init(&m, 1);
	if (qr_off_read((const char *)data, size, &m, &d) == QR_OK)
		convert(&m, "OFF");
	qr_mesh_free(&m);
	memset(&d, 0, sizeof(d));
	qr_mesh_init(&m, 1);
	if (qr_stl_read((const char *)data, size, &m, &d) == QR_OK)
		convert(&m, "STL");
	qr_mesh_free(&m);
	qr_mesh_init(&m, 1);
	memset(&d, 0, sizeof(d));
	if (qr_drc_read((const char *)data, size, NULL, &m, &drc, &d) ==
	    QR_OK) {
		convert(&m, "DRC");
		check_drc(&m, &drc);
	}
	qr_mesh_free(&m);
	if ((fd = memfd_create("fuzz_mesh", 0)) < 0)
		fail("memfd", "cannot be made");
	if (size > 0 && write(fd, data, size) != (ssize_t)size)
		fail("memfd", "cannot be written");
	compare_threads(fd);
	collect(qr_ply_process, fd, 1, "PLY");
	close(fd);
	return 0;
}
