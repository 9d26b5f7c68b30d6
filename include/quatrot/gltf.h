/*
 * glTF 2.0 (.gltf) and GLB (.glb) assets, loaded and checked before any
 * byte of them is used.
 *
 * qr_gltf_load() takes a whole file in memory.  Before any parser sees
 * the bytes it checks the GLB container (magic, version, lengths, chunk
 * order and alignment) and bounds the JSON nesting depth; it then parses
 * the JSON itself (duplicate keys refused), checks every object quatrot
 * follows -- buffers, bufferViews, accessors (sparse included), meshes,
 * nodes, scenes, skins, animations -- against the real byte lengths and
 * array sizes, loads buffers (external files only inside base_dir, data:
 * URIs strictly decoded under a size limit), and finally reads the data
 * that has to be valid before anything is rotated (index ranges, sparse indices, non-finite floats, joints,
 * inverse bind matrices).  What quatrot does not follow (materials,
 * textures, images, samplers, camera parameters, asset) is not checked.
 *
 * Like the rest of the library these functions never print and never
 * exit: they return a qr_status, results go through the last parameter,
 * and what went wrong and where is left in a struct qr_diag.
 * Nothing here throws: the C++ behind it catches every exception.
 *
 * Indices (buffer, view, accessor, ...) are those of the JSON arrays.
 * Accessor functions return QR_ERR_USAGE for an index out of range.
 * Pointers returned stay valid until qr_gltf_free().  This is what C
 * reads of an asset; the nodes, scenes, skins and animations are read
 * only by the C++ editor, from the loader's own model of the asset
 * (src/gltf/gltf_internal.hpp), and have no C form.
 */
#ifndef QUATROT_GLTF_H
#define QUATROT_GLTF_H

#include <stddef.h>
#include <stdint.h>

#include "quatrot/diag.h"
#include "quatrot/limits.h"
#include "quatrot/status.h"

#ifdef __cplusplus
extern "C" {
#endif

struct qr_gltf;

/*
 * A glTF function's struct qr_diag (quatrot/diag.h): msg is "PLACE: what
 * is wrong", PLACE being a JSON pointer (RFC 6901, e.g.
 * /accessors/3/byteOffset) or "byte N" (an offset into the input, e.g.
 * into the GLB container).  The place is also given apart: pointer (empty
 * when the place is an offset) and offset/has_offset.  Set on every
 * failure, untouched on success.
 */

/*
 * Loads the asset in bytes[0, len): GLB if it starts with "glTF", else
 * JSON.  bytes must stay valid and unchanged until qr_gltf_free(): a GLB
 * BIN chunk is used where it is, never copied (cgltf does the same), so
 * memory stays near the file size.  base_dir is the folder of the
 * asset: external URIs resolve inside it and may not leave it (no
 * absolute path, no ".." above it, also percent-encoded, no symbolic
 * link that leads outside); NULL refuses every external URI (an asset
 * read from stdin).  On success *out is the asset, to be released with
 * qr_gltf_free(); on failure *out is NULL and diag says why:
 * QR_ERR_PARSE for malformed input, QR_ERR_UNSUPPORTED for input over a
 * limit or that quatrot cannot follow, QR_ERR_IO for a file that
 * exists but cannot be read, QR_ERR_NOMEM, QR_ERR_INTERNAL (a caught
 * exception; its what() is in the message).
 */
qr_status	qr_gltf_load(const void *bytes, size_t len, const char *base_dir,
		    const struct qr_limits *limits, struct qr_gltf **out,
		    struct qr_diag *diag);

/* What qr_gltf_load_with() does beyond qr_gltf_load(). */
enum qr_gltf_load_flag {
	/*
	 * Also lets tinygltf, a reader independent of quatrot's, build its
	 * own model of the asset, and compares the two: QR_ERR_UNSUPPORTED
	 * where tinygltf refuses the asset or reads what quatrot follows
	 * differently.  It costs a second parse; --verify reads its output
	 * so.
	 */
	QR_GLTF_CROSS_CHECK = 1u << 0
};

/* qr_gltf_load() with flags, a set of enum qr_gltf_load_flag. */
qr_status	qr_gltf_load_with(const void *bytes, size_t len,
		    const char *base_dir, const struct qr_limits *limits,
		    unsigned flags, struct qr_gltf **out, struct qr_diag *diag);

/* Releases g; NULL is allowed. */
void		qr_gltf_free(struct qr_gltf *g);

/* What the JSON holds, by top-level array. */
enum qr_gltf_kind {
	QR_GLTF_BUFFERS,
	QR_GLTF_BUFFER_VIEWS,
	QR_GLTF_ACCESSORS,
	QR_GLTF_MESHES,
	QR_GLTF_NODES,
	QR_GLTF_SCENES,
	QR_GLTF_SKINS,
	QR_GLTF_ANIMATIONS,
	QR_GLTF_CAMERAS,
	QR_GLTF_IMAGES,
	QR_GLTF_MATERIALS,
	QR_GLTF_KIND_MAX
};

/* Number of elements of that array (0 when absent). */
size_t		qr_gltf_count(const struct qr_gltf *g, enum qr_gltf_kind kind);

/* 1 if the asset was a GLB, 0 for .gltf. */
int		qr_gltf_is_glb(const struct qr_gltf *g);

/*
 * The first entry of extensionsRequired that quatrot does not know, or
 * NULL; *index (if not NULL) is its position in that array.  The caller
 * decides whether to refuse (the CLI: exit 3 unless --allow-unknown).
 */
const char	*qr_gltf_unknown_required(const struct qr_gltf *g,
		    size_t *index);

/* Where a buffer's bytes come from. */
enum qr_gltf_source {
	QR_GLTF_SOURCE_NONE,	/* no data: an EXT_meshopt_compression
				   fallback buffer without uri */
	QR_GLTF_SOURCE_GLB,	/* the GLB BIN chunk, in the caller's bytes */
	QR_GLTF_SOURCE_DATA,	/* a data: URI */
	QR_GLTF_SOURCE_FILE	/* a file inside base_dir */
};

struct qr_gltf_buffer_info {
	const unsigned char	*data;		/* NULL for SOURCE_NONE */
	uint64_t		 byte_length;	/* as declared */
	uint64_t		 data_size;	/* bytes at data, >= byte_length
						   (files and BIN chunks may
						   carry padding), 0 if none */
	enum qr_gltf_source	 source;
	const char		*uri;		/* as written, or NULL */
	const char		*path;		/* the file read (inside
						   base_dir), or NULL */
};

struct qr_gltf_buffer_view_info {
	uint32_t		 buffer;
	uint64_t		 byte_offset;
	uint64_t		 byte_length;
	uint32_t		 byte_stride;	/* 0 when not given */
	uint32_t		 target;	/* 34962, 34963, or 0 when not
						   given (never inferred) */
	int			 meshopt;	/* has EXT_meshopt_compression:
						   the real bytes are compressed
						   elsewhere, see the JSON */
	const unsigned char	*data;		/* the view's first byte; NULL
						   when meshopt or no data */
};

struct qr_gltf_accessor_info {
	int64_t			 buffer_view;	/* -1: no view (zeros) */
	uint64_t		 byte_offset;	/* within the view */
	uint64_t		 count;		/* elements, >= 1 */
	uint32_t		 component_type; /* 5120, 5121, 5122, 5123,
						   5125 or 5126 */
	uint32_t		 component_size; /* 1, 2 or 4 */
	uint32_t		 components;	/* 1, 2, 3, 4, 4 (MAT2), 9, 16 */
	uint32_t		 element_size;	/* bytes of one element, matrix
						   column padding included */
	uint32_t		 stride;	/* bytes between elements */
	int			 normalized;
	const char		*type;		/* "SCALAR", "VEC3", "MAT4", ... */
	const unsigned char	*data;		/* first element, or NULL: no
						   view, or its bytes are not
						   available (meshopt) */
	/* sparse (sparse_count 0 when the accessor is not sparse) */
	uint64_t		 sparse_count;
	uint32_t		 sparse_index_type; /* 5121, 5123 or 5125 */
	int64_t			 sparse_indices_view;
	uint64_t		 sparse_indices_offset;
	int64_t			 sparse_values_view;
	uint64_t		 sparse_values_offset;
	const unsigned char	*sparse_indices; /* sparse_count indices,
						   strictly increasing, each
						   < count; NULL if meshopt */
	const unsigned char	*sparse_values;	/* sparse_count elements, tightly
						   packed; NULL if meshopt */
};

qr_status	qr_gltf_buffer(const struct qr_gltf *g, size_t i,
		    struct qr_gltf_buffer_info *out);
qr_status	qr_gltf_buffer_view(const struct qr_gltf *g, size_t i,
		    struct qr_gltf_buffer_view_info *out);
qr_status	qr_gltf_accessor(const struct qr_gltf *g, size_t i,
		    struct qr_gltf_accessor_info *out);

struct qr_gltf_primitive_info {
	uint32_t	mode;			/* 0 (POINTS) to 6 */
	int64_t		indices;		/* accessor, or -1 */
	int64_t		material;		/* as written (not checked), or -1 */
	size_t		attribute_count;
	size_t		target_count;		/* morph targets */
	int64_t		draco_buffer_view;	/* KHR_draco_mesh_compression's
						   bufferView, or -1 */
};

/* Primitives of mesh m (0 if m is out of range). */
size_t		qr_gltf_primitive_count(const struct qr_gltf *g, size_t m);
qr_status	qr_gltf_primitive(const struct qr_gltf *g, size_t m, size_t p,
		    struct qr_gltf_primitive_info *out);

/*
 * The k-th attribute of primitive (m, p), target -1 for the primitive
 * itself or a morph target's index: its semantic and accessor.
 */
qr_status	qr_gltf_attribute(const struct qr_gltf *g, size_t m, size_t p,
		    int64_t target, size_t k, const char **semantic,
		    uint32_t *accessor);

/* The accessor of semantic in (m, p, target), or -1 if it has none. */
int64_t		qr_gltf_find_attribute(const struct qr_gltf *g, size_t m,
		    size_t p, int64_t target, const char *semantic);

/* The Draco attribute id of semantic in (m, p), or -1. */
int64_t		qr_gltf_draco_attribute(const struct qr_gltf *g, size_t m,
		    size_t p, const char *semantic);

/* How an image's uri resolved (images are never decoded or checked). */
enum qr_gltf_image_source {
	QR_GLTF_IMAGE_VIEW,	/* stored in a bufferView */
	QR_GLTF_IMAGE_DATA,	/* a data: URI */
	QR_GLTF_IMAGE_FILE,	/* a regular file inside base_dir: path */
	QR_GLTF_IMAGE_MISSING,	/* a relative URI naming no readable file */
	QR_GLTF_IMAGE_REFUSED	/* a URI that must not be followed (other
				   scheme, absolute, escapes base_dir,
				   malformed); why says which */
};

struct qr_gltf_image_info {
	enum qr_gltf_image_source source;
	int64_t		 buffer_view;	/* -1 unless SOURCE_VIEW */
	const char	*uri;		/* as written, or NULL */
	const char	*path;		/* for IMAGE_FILE, else NULL */
	const char	*why;		/* for MISSING and REFUSED, else NULL */
};

qr_status	qr_gltf_image(const struct qr_gltf *g, size_t i,
		    struct qr_gltf_image_info *out);

#ifdef __cplusplus
}
#endif
#endif /* !QUATROT_GLTF_H */
