/*
 * The world-space geometry of a loaded glTF asset: what --preview draws
 * and what --verify compares.
 */
#ifndef QUATROT_GLTF_GEOMETRY_H
#define QUATROT_GLTF_GEOMETRY_H

#include "quatrot/geometry.h"
#include "quatrot/gltf.h"

#ifdef __cplusplus
extern "C" {
#endif

/*
 * Adds to out the world-space geometry of the default scene ("scene",
 * else scene 0) at rest pose with default morph weights, the same
 * positions that qr_gltf_scene_pivots() measures: the POSITION values of
 * every mesh instance placed by its node's world matrix, and each
 * primitive's triangles (modes 4, 5 and 6), line segments (1, 2 and 3)
 * or points (0), through its indices or in vertex order.  An asset with
 * no scene adds nothing.  QR_ERR_UNSUPPORTED, with diag naming the
 * primitive or accessor, for positions or indices that cannot be read
 * here (Draco or meshopt compressed); QR_ERR_NOMEM; QR_ERR_INTERNAL.
 * On failure out may hold part of the geometry.
 */
qr_status	qr_gltf_scene_geometry(const struct qr_gltf *g,
		    struct qr_geometry *out, struct qr_diag *diag);

/*
 * What flattening a glTF asset into one mesh leaves behind, counted for
 * the loss report of a conversion.
 */
struct qr_gltf_flat {
	uint64_t	animations, skins, cameras, materials;
	uint64_t	scenes;		/* besides the default one */
	uint64_t	non_triangles;	/* primitives of points or lines */
	/* Vertices of primitives without NORMAL (TEXCOORD_0) in a mesh
	 * where others have them: zeros written. */
	uint64_t	no_normal, no_texcoord;
};

/*
 * Adds to out (per-vertex, empty) every mesh instance of the default
 * scene at rest pose with default morph weights, in world space, as one
 * mesh: positions placed as qr_gltf_scene_points() places them (skinned
 * ones by their joints), NORMAL by the inverse transpose of the same
 * matrix and made unit length, TEXCOORD_0 with v flipped to the bottom
 * left origin of OBJ and PLY, COLOR_0 (alpha 1 where it has none), and
 * the triangles of modes 4, 5 and 6; flat counts what is left out.
 * Meshopt views and Draco streams are decoded.  QR_ERR_NOMEM;
 * QR_ERR_INTERNAL; the errors of compressed data that does not decode or
 * is over its limit.
 */
struct qr_mesh;
qr_status	qr_gltf_scene_mesh(const struct qr_gltf *g,
		    struct qr_mesh *out, struct qr_gltf_flat *flat,
		    struct qr_diag *diag);

/*
 * The same positions in double, in the same order (node rotations read
 * as unit quaternions; a skinned mesh placed by its joints, world matrix
 * times inverse bind matrix, by weights scaled to add up to 1, as glTF
 * skins at rest), each with
 * how far its stored value may be from exact once placed in the world:
 * the Frobenius norm of the node's world matrix (of each joint matrix,
 * weighted, plus what float storage of the inverse bind matrices moves)
 * times sqrt(3) times one step of storage (a float's ulp at the vector's
 * norm, a normalized code's 1 / scale, an integer's 1), widened by the
 * weights of the morph targets added.  Draco streams and meshopt views
 * are decoded, a Draco quantization step widening the tolerance.  *out
 * is freed by qr_gltf_points_free(); it stays valid after g is rotated
 * or freed.  QR_ERR_NOMEM; QR_ERR_INTERNAL, and the errors of a Draco
 * stream or meshopt view that does not decode.
 */
struct qr_gltf_points;
qr_status	qr_gltf_scene_points(const struct qr_gltf *g,
		    struct qr_gltf_points **out, struct qr_diag *diag);

/*
 * Judges after, the points of a rotated asset, against before, the
 * input's, into v (qr_verify_init() called for the rotation): point by
 * point by qr_verify_point() with after's tolerances, and the points of
 * a compressed primitive, which a Draco stream orders as it likes, as
 * sorted columns.  Different counts are one difference.  QR_ERR_NOMEM.
 */
struct qr_verify;
qr_status	qr_gltf_points_compare(const struct qr_gltf_points *before,
		    const struct qr_gltf_points *after, struct qr_verify *v);
void		qr_gltf_points_free(struct qr_gltf_points *p);

/*
 * Digests of what no rotation changes (gltf_verify.cpp): every attribute
 * of every primitive and morph target but positions, normals and
 * tangents, indices, animation key times and morph weight values, by
 * where the asset holds them (accessors are followed, not numbered, so a
 * copy made for a rotation still matches), and every image's bytes (of
 * a bufferView, a data: URI or a file).  A
 * Draco primitive's attributes, in its stream, are left out.  *out is
 * freed by qr_gltf_digest_free().  QR_ERR_NOMEM, QR_ERR_INTERNAL, or the
 * error of a meshopt view that does not decode.
 */
struct qr_gltf_digest;
qr_status	qr_gltf_data_digest(const struct qr_gltf *g,
		    struct qr_gltf_digest **out, struct qr_diag *diag);
/*
 * Records in v each of before's pieces that after lacks or changed
 * (after may hold more).  QR_ERR_NOMEM.
 */
qr_status	qr_gltf_digest_compare(const struct qr_gltf_digest *before,
		    const struct qr_gltf_digest *after, struct qr_verify *v);
/* How many pieces d holds. */
size_t		qr_gltf_digest_count(const struct qr_gltf_digest *d);
void		qr_gltf_digest_free(struct qr_gltf_digest *d);

#ifdef __cplusplus
}
#endif
#endif /* !QUATROT_GLTF_GEOMETRY_H */
