/*
 * Rotating a loaded glTF asset (see quatrot/gltf.h for loading).
 *
 * The output is the input's bytes with the rotation's edits spliced into
 * the JSON (json_splice.hpp): every byte the rotation does not change --
 * numbers as written, key order, unknown extensions, extras, images,
 * buffers -- survives.  A GLB stays a GLB with its other chunks copied as
 * they are; a .gltf stays JSON, its external files untouched.
 *
 * Functions return a qr_status, write results through their last
 * parameter and fill diag on failure; they never print.
 */
#ifndef QUATROT_GLTF_ROTATE_H
#define QUATROT_GLTF_ROTATE_H

#include <stddef.h>

#include "quatrot/gltf.h"
#include "quatrot/kernel.h"
#include "quatrot/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A malloc'd output file image; free with qr_gltf_output_free(). */
struct qr_gltf_output {
	unsigned char	*data;
	size_t		 len;
};

/*
 * --mode root: each scene gets one new root node, appended to "nodes",
 * carrying the rotation (and, for a pivot, the translation pivot - R
 * pivot), whose children are the scene's old roots.  No vertex byte
 * changes.  bytes[0, len) is what g was loaded from.  An identity
 * rotation gives the input back unchanged.
 */
qr_status	qr_gltf_rotate_root(const struct qr_gltf *g, const void *bytes,
		    size_t len, const struct qr_rotation *rot,
		    struct qr_gltf_output *out, struct qr_gltf_diag *diag);

/*
 * The world-space bounding-box centre and the mean of all POSITION values
 * of the default scene ("scene", else scene 0) at rest with default morph
 * weights, for pivots "center" and "centroid".  QR_ERR_UNSUPPORTED when a
 * position cannot be read here (Draco or meshopt compressed).
 */
qr_status	qr_gltf_scene_pivots(const struct qr_gltf *g,
		    struct qr_vec3 *center, struct qr_vec3 *centroid,
		    struct qr_gltf_diag *diag);

void		qr_gltf_output_free(struct qr_gltf_output *out);

#ifdef __cplusplus
}
#endif
#endif /* !QUATROT_GLTF_ROTATE_H */
