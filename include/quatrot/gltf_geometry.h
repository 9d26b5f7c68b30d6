/*
 * The drawable geometry of a loaded glTF asset, for --preview.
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

#ifdef __cplusplus
}
#endif
#endif /* !QUATROT_GLTF_GEOMETRY_H */
