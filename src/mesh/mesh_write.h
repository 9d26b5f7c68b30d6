/*
 * Writing a finished mesh (include/quatrot/mesh.h) in a format other than
 * the input's: OBJ and glTF by quatrot, PLY, OFF and STL through
 * OpenMesh's writers (mesh_openmesh.cpp).
 */
#ifndef QUATROT_MESH_WRITE_H
#define QUATROT_MESH_WRITE_H

#include <stddef.h>
#include <stdint.h>

#include "quatrot/diag.h"
#include "quatrot/limits.h"
#include "quatrot/mesh.h"
#include "quatrot/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The formats OpenMesh writes for quatrot. */
enum qr_mesh_format {
	QR_MESH_PLY,
	QR_MESH_OFF,
	QR_MESH_STL
};

/* How a mesh is written: the encoding, and what became of its faces. */
struct qr_mesh_written {
	unsigned char	*data;		/* malloc'd, the whole file (NULL
					   for a file handed over) */
	size_t		 len;
	/*
	 * Faces a halfedge mesh cannot hold as they are (a non-manifold
	 * edge or vertex): written with vertices of their own.
	 */
	uint64_t	 duplicated;
	/* Faces that name one vertex twice: not written. */
	uint64_t	 dropped;
	/* Normals that were not of unit length, written normalized (glTF). */
	uint64_t	 normalized;
	/* Zero normals: glTF cannot hold them, so NORMAL is left out. */
	uint64_t	 zero_normals;
	/* Draco: the quantization bits of positions, normals, colours
	 * and texture coordinates, in that order. */
	int		 quantized[4];
};

/*
 * How a Draco file was encoded: a mesh (else a point cloud), sequentially
 * (else edgebreaker or kd-tree), and the quantization bits of its first
 * position, normal, colour and texture coordinate attributes (0 none, -1
 * not quantized).
 */
struct qr_drc_info {
	int		 mesh, sequential;
	int		 bits[4];
	int		 over_limit;	/* a limit refused it */
};

/*
 * Writes m (finished) as PLY (binary: 0 ascii, 1 little-endian, 2
 * big-endian), OFF (ascii) or STL (binary 0 ascii, else binary; faces
 * must be triangles) with OpenMesh's writer into out.  Floats are written
 * with 9 significant digits, which reads back as the same float.
 * QR_ERR_UNSUPPORTED (diag set) for PLY or STL with a value beyond the
 * range of float; QR_ERR_NOMEM, or QR_ERR_INTERNAL with diag set when
 * OpenMesh fails.
 */
qr_status	qr_mesh_write_openmesh(const struct qr_mesh *m,
		    enum qr_mesh_format format, int binary,
		    struct qr_mesh_written *out, struct qr_diag *diag);

/*
 * Writes m (finished) as OBJ text: v (with r g b where the mesh has
 * colours), vt, vn and f statements, numbers in the shortest form that
 * reads back as the double (digits 0) or with digits significant digits.
 */
qr_status	qr_mesh_write_obj(const struct qr_mesh *m, int digits,
		    const char *generator, struct qr_mesh_written *out);

/* Where a streamed writer hands its bytes, in order. */
typedef void	(*qr_mesh_put)(void *ctx, const void *data, size_t len);

/*
 * Writes m (finished; faces triangles) as a GLB, handed to put a piece at
 * a time, never held whole: one buffer, one mesh of one primitive
 * (TRIANGLES, or POINTS when m has no faces) with POSITION and its
 * bounds, NORMAL (normalized; left out if one is zero), TEXCOORD_0 (v
 * flipped, as glTF's origin is the top left), COLOR_0 and indices, one
 * node, one scene.  generator names the writer; out->len is the length.
 * QR_ERR_UNSUPPORTED for a value beyond the range of float or a file over
 * 4 GiB (nothing handed over then); QR_ERR_NOMEM.
 */
qr_status	qr_mesh_write_glb(const struct qr_mesh *m,
		    const char *generator, qr_mesh_put put, void *ctx,
		    struct qr_mesh_written *out);

/*
 * The same document as a .gltf into out->data, its buffer as the file
 * bin_uri names, handed to put_bin to be written beside it (bin_uri is
 * written into the JSON as it is, so it must need no escaping) or,
 * bin_uri NULL, as a data: URI inside the JSON.
 */
qr_status	qr_mesh_write_gltf(const struct qr_mesh *m,
		    const char *generator, const char *bin_uri,
		    qr_mesh_put put_bin, void *ctx,
		    struct qr_mesh_written *out);

/*
 * Reads the Draco file data[0, len) into m (per-vertex) with Draco's
 * decoder, once its header's counts are within draco-ratio of its size:
 * positions, normals, texture coordinates, colours and faces; other
 * attributes counted in m->extra.custom.  *info says how it was encoded.
 * QR_ERR_PARSE or QR_ERR_UNSUPPORTED (over a limit) with diag set;
 * QR_ERR_NOMEM.
 */
qr_status	qr_drc_read(const char *data, size_t len,
		    const struct qr_limits *lim, struct qr_mesh *m,
		    struct qr_drc_info *info, struct qr_diag *diag);

/*
 * Writes m (finished; faces triangles) as a Draco file with Draco's
 * encoder: the method and quantization of info (a .drc input's), or, info
 * NULL, edgebreaker (kd-tree for points) and 14, 10, 8 and 12 bits for
 * positions, normals, colours and texture coordinates.  A face naming
 * one vertex twice is dropped (out->dropped).  The stream is decoded
 * again and must give as many faces (points).  QR_ERR_UNSUPPORTED
 * for quantization over draco-symbols, QR_ERR_INTERNAL, QR_ERR_NOMEM,
 * each with diag set.
 */
qr_status	qr_drc_write(const struct qr_mesh *m,
		    const struct qr_drc_info *info,
		    const struct qr_limits *lim, struct qr_mesh_written *out,
		    struct qr_diag *diag);

void		qr_mesh_written_free(struct qr_mesh_written *w);

#ifdef __cplusplus
}
#endif
#endif /* !QUATROT_MESH_WRITE_H */
