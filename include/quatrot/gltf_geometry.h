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
		    struct qr_geometry *out, struct qr_gltf_diag *diag);

/*
 * The same positions in double, in the same order (node rotations read
 * as unit quaternions; skinned mesh instances, which their joints place,
 * counted and left out), each with how far
 * its stored value may be from exact once placed in the world: the
 * Frobenius norm of the node's world matrix times sqrt(3) times one
 * step of storage (a float's ulp at the vector's norm, a normalized
 * code's 1 / scale, an integer's 1), widened by the weights of the morph
 * targets added.  Compressed primitives are counted, not read.  *out is
 * freed by qr_gltf_points_free(); it stays valid after g is rotated or
 * freed.  QR_ERR_NOMEM; QR_ERR_INTERNAL.
 */
struct qr_gltf_points;
qr_status	qr_gltf_scene_points(const struct qr_gltf *g,
		    struct qr_gltf_points **out, struct qr_gltf_diag *diag);
size_t		qr_gltf_points_count(const struct qr_gltf_points *p);
/* Point i's world position (three doubles) and its *tolerance. */
const double	*qr_gltf_points_world(const struct qr_gltf_points *p,
		    size_t i, double *tolerance);
/* Primitives left out: their positions are Draco or meshopt data. */
size_t		qr_gltf_points_compressed(const struct qr_gltf_points *p);
/* Skinned mesh instances left out. */
size_t		qr_gltf_points_skinned(const struct qr_gltf_points *p);
void		qr_gltf_points_free(struct qr_gltf_points *p);

#ifdef __cplusplus
}
#endif
#endif /* !QUATROT_GLTF_GEOMETRY_H */
