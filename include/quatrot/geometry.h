/*
 * The drawable geometry of an asset: positions, and the triangles, line
 * segments and points that index them, gathered for --preview by a
 * collecting pass of the OBJ and PLY readers (struct qr_job's geometry
 * sink) or by a walk of a glTF scene (gltf_geometry.h).
 *
 * Arrays grow as the reader hands over what it read, so they never
 * grow beyond the data actually read: a header that claims a huge count
 * allocates nothing.  An allocation failure is sticky: the geometry
 * keeps failed set, drops whatever follows, and the reader returns
 * QR_ERR_NOMEM.  Indices are 0-based, into positions; one that names no
 * position is dropped by qr_geometry_finish(), which counts it.
 */
#ifndef QUATROT_GEOMETRY_H
#define QUATROT_GEOMETRY_H

#include <stddef.h>
#include <stdint.h>

#include "quatrot/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A growable array of count items of a fixed size. */
struct qr_array {
	void	*data;
	size_t	 count, cap;
};

/*
 * Makes room for one more item of size bytes at the end of a and returns
 * where it goes; NULL, with *failed set, when memory runs out, and at
 * once when *failed is already set.
 */
void		*qr_array_grow(struct qr_array *a, size_t size, int *failed);

/*
 * The same for n items at once: returns where the first goes, the n
 * items uninitialized (n may be 0: never NULL but on failure).  The
 * capacity at least doubles when it grows.
 */
void		*qr_array_extend(struct qr_array *a, size_t size, size_t n,
		    int *failed);

/*
 * Makes room for n more items of size bytes without adding them, for a
 * caller that knows how many will come (a count checked against the
 * input's size, never one a header merely claims).  The pages of a large
 * reservation are faulted in at once.  Returns 0, with *failed set, when
 * memory runs out.
 */
int		qr_array_reserve(struct qr_array *a, size_t size, size_t n,
		    int *failed);

struct qr_geometry {
	struct qr_array	positions;	/* float x y z, one per vertex */
	struct qr_array	triangles;	/* uint32_t a b c */
	struct qr_array	lines;		/* uint32_t a b */
	struct qr_array	points;		/* uint32_t a */
	uint64_t	dropped;	/* primitives naming a missing vertex */
	int		failed;		/* an allocation failed */
	/* The polygon being fanned into triangles (see qr_geometry_face). */
	int64_t		face_first, face_prev;
	size_t		face_size;
};

/* Starts an empty geometry. */
void		qr_geometry_init(struct qr_geometry *g);
/* Frees g's arrays and starts it empty again. */
void		qr_geometry_free(struct qr_geometry *g);

/* The number of vertices, and vertex i's x y z. */
size_t		qr_geometry_vertices(const struct qr_geometry *g);
const float	*qr_geometry_position(const struct qr_geometry *g, size_t i);

/* Adds one vertex (stored as float). */
void		qr_geometry_vertex(struct qr_geometry *g, const double p[3]);

/*
 * Adds a triangle, a segment or a point by 0-based vertex indices; an
 * index out of range for uint32_t (negative included) drops the
 * primitive, counted in g->dropped.
 */
void		qr_geometry_triangle(struct qr_geometry *g, int64_t a,
		    int64_t b, int64_t c);
void		qr_geometry_line(struct qr_geometry *g, int64_t a, int64_t b);
void		qr_geometry_point(struct qr_geometry *g, int64_t a);

/*
 * A polygon, one vertex at a time between qr_geometry_face_begin() and
 * qr_geometry_face_end(): three or more vertices are fanned into
 * triangles from the first, two make a segment, one a point.
 */
void		qr_geometry_face_begin(struct qr_geometry *g);
void		qr_geometry_face(struct qr_geometry *g, int64_t index);
void		qr_geometry_face_end(struct qr_geometry *g);

/*
 * What g holds at one moment, and going back to it: a reader that reads
 * a record again from its start forgets what it added of it.
 */
struct qr_geometry_mark {
	size_t		positions, triangles, lines, points;
	uint64_t	dropped;
};

void		qr_geometry_save(const struct qr_geometry *g,
		    struct qr_geometry_mark *m);
void		qr_geometry_rewind(struct qr_geometry *g,
		    const struct qr_geometry_mark *m);

/*
 * Drops every primitive that names a vertex beyond the last one, adding
 * them to g->dropped.  QR_ERR_NOMEM if an allocation failed earlier.
 */
qr_status	qr_geometry_finish(struct qr_geometry *g);

#ifdef __cplusplus
}
#endif
#endif /* !QUATROT_GEOMETRY_H */
