/*
 * Rotating a loaded glTF asset (see quatrot/gltf.h for loading).
 *
 * The output is the input's bytes with the rotation's edits spliced into
 * the JSON (json_splice.hpp): every byte the rotation does not change --
 * numbers as written, key order, unknown extensions, extras, images,
 * buffers -- survives.  A GLB stays a GLB with its other chunks copied as
 * they are; a .gltf stays JSON, its unchanged external files untouched.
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

enum qr_gltf_mode {
	QR_GLTF_BAKE,		/* vertex data rotated, nodes conjugated */
	QR_GLTF_ROOT,		/* one new root node per scene */
	QR_GLTF_LOCAL		/* each mesh's data rotated in its own frame */
};

enum qr_gltf_container {
	QR_GLTF_KEEP,		/* GLB in, GLB out; .gltf in, .gltf out */
	QR_GLTF_TO_GLB,		/* every buffer with data and every image
				   (files, data: URIs, bufferViews) in the
				   one BIN chunk */
	QR_GLTF_TO_GLTF		/* the BIN chunk becomes bin_stem.bin, or a
				   data: URI when bin_stem is NULL */
};

struct qr_gltf_request {
	enum qr_gltf_mode	 mode;
	enum qr_gltf_container	 container;
	/*
	 * The output's file name without its extension (no folder), or
	 * NULL when the output has no name (stdout).  Used for the .bin
	 * of -t gltf, and, when rename_buffers is set, for every external
	 * buffer that changes: it is written as bin_stem.bin (bin_stem-N.bin
	 * for buffer N when several change) instead of over its old name.
	 */
	const char		*bin_stem;
	int			 rename_buffers;
	/* local mode: pivots "center" and "centroid" are per mesh. */
	int			 local_pivot;	/* 0 given point, 1 center,
						   2 centroid */
	/*
	 * --spin, when spin_count is 2 or more: an animation named
	 * "quatrot-spin" is added that turns every scene about spin_pivot
	 * after the rotation, its LINEAR rotation keys spin_keys[0, count)
	 * (unit quaternions, the first the identity, each step under 180
	 * degrees) at times spin_duration * k / (count - 1) seconds.
	 */
	const struct qr_quat	*spin_keys;
	size_t			 spin_count;
	double			 spin_duration;
	struct qr_vec3		 spin_pivot;
};

/* A run of output bytes. */
struct qr_gltf_piece {
	const unsigned char	*data;
	size_t			 len;
};

/* One output file: its bytes are the pieces, in order. */
struct qr_gltf_file {
	const char		*path;		/* relative to the output's
						   folder ("" for the output
						   itself) */
	int64_t			 buffer;	/* the buffer it holds, or -1 */
	const struct qr_gltf_piece *pieces;
	size_t			 piece_count;
};

/* What a rotation did, for -v. */
struct qr_gltf_report {
	size_t	accessors;	/* accessors whose data was transformed */
	size_t	elements;	/* their elements (vertices, keys, ...) */
	size_t	nodes_changed;	/* existing nodes edited */
	size_t	nodes_added;	/* new roots and carriers */
	size_t	samplers;	/* animation samplers whose output changed */
	size_t	draco;		/* Draco streams decoded and encoded again */
	size_t	meshopt;	/* meshopt views decoded and encoded again */
	size_t	widened;	/* quantized accessors widened to float */
	size_t	warnings;	/* lines in warnings */
};

/*
 * The result of a rotation: files[0] is the .gltf or .glb itself, the
 * others are the buffers of a .gltf that changed (to be written next to
 * it; unchanged buffers and images are not listed).  warnings holds
 * lines ("PLACE: what", each ending in a newline) or is empty; notes
 * likewise holds lines saying what was done.  Pieces
 * may point into the caller's bytes.  Free with qr_gltf_output_free().
 */
struct qr_gltf_output {
	const struct qr_gltf_file *files;
	size_t			 file_count;
	const char		*warnings;
	const char		*notes;		/* lines like warnings, for -v
						   only: what was done */
	struct qr_gltf_report	 report;
	void			*owner;		/* what the pieces point into */
};

/*
 * Rotates the asset g, loaded from bytes[0, len), by rot as req says.
 * bytes and the buffers g loaded are rotated in place: after the call
 * they hold the output's data (and are no longer the input's).  An
 * identity rotation changes nothing (a container conversion still
 * happens).  Errors: QR_ERR_UNSUPPORTED for what this version cannot do
 * losslessly (nothing is then written), QR_ERR_NOMEM, QR_ERR_INTERNAL.
 *
 * --mode root: each scene gets one new root node, appended to "nodes",
 * carrying the rotation (and, for a pivot, the translation pivot - R
 * pivot), whose children are the scene's old roots.  No vertex byte
 * changes.  A scene without nodes has nothing to parent and stays as it
 * is; when no scene has nodes nothing changes and a note says so.
 * --mode bake and local: see gltf_bake.cpp and gltf_local.cpp.
 *
 * --spin (req->spin_count >= 2): after the mode's edit, each scene with
 * nodes gets two more nodes above its roots (as root mode places its
 * node): "quatrot-spin" with translation spin_pivot and the animated
 * rotation, and under it "quatrot-spin-pivot" with translation
 * -spin_pivot.  The new animation "quatrot-spin" has one sampler (its
 * times and keys appended to buffer 0, or to a new buffer when buffer 0
 * holds no data) and one channel per scene.  Existing nodes and
 * animations keep their indices.
 */
qr_status	qr_gltf_rotate(const struct qr_gltf *g, void *bytes, size_t len,
		    const struct qr_rotation *rot,
		    const struct qr_gltf_request *req,
		    struct qr_gltf_output *out, struct qr_diag *diag);

/*
 * The world-space bounding-box centre and the mean of all POSITION values
 * of the default scene ("scene", else scene 0) at rest with default morph
 * weights, for pivots "center" and "centroid", Draco streams and meshopt
 * views decoded.  QR_ERR_NOMEM, QR_ERR_INTERNAL, and the errors of
 * compressed data that does not decode or is over its limit.
 */
qr_status	qr_gltf_scene_pivots(const struct qr_gltf *g,
		    struct qr_vec3 *center, struct qr_vec3 *centroid,
		    struct qr_diag *diag);

void		qr_gltf_output_free(struct qr_gltf_output *out);

#ifdef __cplusplus
}
#endif
#endif /* !QUATROT_GLTF_ROTATE_H */
