/*
 * The OFF and STL readers of a conversion: a whole file in memory, read
 * into a mesh (include/quatrot/mesh.h).  OpenMesh's readers are not used
 * for these either: every count is checked against the file's size here
 * before anything is read, and the mesh grows only with what was read.
 */
#ifndef QUATROT_MESH_READ_H
#define QUATROT_MESH_READ_H

#include <stddef.h>

#include "format.h"
#include "quatrot/mesh.h"

/*
 * Reads the OFF file data[0, len) (the [ST][C][N]OFF variants of three
 * dimensions, comments after '#') into m, which must be per-vertex.
 * QR_ERR_PARSE with d naming the line; QR_ERR_UNSUPPORTED for 4OFF and
 * nOFF of another dimension; QR_ERR_NOMEM.
 */
qr_status	qr_off_read(const char *data, size_t len, struct qr_mesh *m,
		    struct qr_diag *d);

/*
 * Reads the STL file data[0, len), binary or ascii, into m (per-vertex):
 * each facet a face, corners of equal position (bit for bit) one vertex.
 * Facet normals are counted in m->extra.face_normals.  QR_ERR_PARSE with
 * d naming the line or offset; QR_ERR_NOMEM.
 */
qr_status	qr_stl_read(const char *data, size_t len, struct qr_mesh *m,
		    struct qr_diag *d);

/* Whether data[0, len) is a binary STL: its count matches its size. */
int		qr_stl_is_binary(const char *data, size_t len);

#endif /* !QUATROT_MESH_READ_H */
