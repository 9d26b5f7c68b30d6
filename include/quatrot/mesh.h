/*
 * A mesh held in memory for converting between formats: what a collecting
 * pass of the OBJ and PLY readers, or the OFF and STL readers, hands over
 * (struct qr_job's mesh sink), turned once by the rotation in double, and
 * given to a writer of another format.
 *
 * The builder keeps what the reader read as it read it: OBJ's separate
 * pools of normals and texture coordinates with a (v, vt, vn) triple per
 * face corner; PLY's, OFF's and STL's values one per vertex.
 * qr_mesh_finish() then gives every distinct corner triple its own vertex,
 * so that each vertex has one position, normal, texture coordinate and
 * colour, as PLY, OFF, STL and glTF need.  Arrays grow as the reader
 * hands values over, so a header that claims a huge count allocates
 * nothing.  An allocation failure is sticky: failed is set, the rest is
 * dropped, and qr_mesh_finish() returns QR_ERR_NOMEM.
 *
 * Positions, normals and texture coordinates are stored as float, as
 * every float format holds them and as a text vector of at most 9
 * significant digits is read (float32, as the rotation of such a vector
 * takes it), until a value needs double: qr_mesh_widen() then makes every
 * one of them double, exactly.  A mesh of floats takes half the memory.
 *
 * What a target format cannot hold is counted in struct qr_mesh_kept and
 * reported by the caller (see qr_mesh_losses()).
 */
#ifndef QUATROT_MESH_H
#define QUATROT_MESH_H

#include <stddef.h>
#include <stdint.h>

#include "quatrot/geometry.h"
#include "quatrot/kernel.h"
#include "quatrot/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The vertex index of a corner that names no vertex. */
#define QR_MESH_NO_VERTEX	UINT32_MAX

/* What the input held beside the mesh, counted for the loss report. */
struct qr_mesh_extra {
	uint64_t	groups;		/* OBJ o and g statements */
	uint64_t	materials;	/* OBJ usemtl and mtllib statements */
	uint64_t	smoothing;	/* OBJ s statements */
	uint64_t	lines;		/* OBJ l statements, PLY edge records */
	uint64_t	point_statements; /* OBJ p statements */
	uint64_t	weights;	/* OBJ v with a fourth (w) value */
	uint64_t	other_statements; /* OBJ statements of no other kind */
	uint64_t	custom;		/* PLY properties besides those read */
	uint64_t	elements;	/* PLY elements besides vertex, face */
	uint64_t	face_normals;	/* STL facet normals */
	uint64_t	face_colors;	/* OFF or PLY face colours */
	/* OBJ corners naming a vt or vn that does not exist: left out. */
	uint64_t	missing_refs;
	/* Faces of fewer than three corners (OBJ "f 1 2"): left out. */
	uint64_t	short_faces;
	/* OBJ vt and vn that no face corner names: left out. */
	uint64_t	unnamed_refs;
	/* Vertices with no normal or no texture coordinate in a mesh that
	 * has them: written with zeros. */
	uint64_t	no_normal, no_texcoord;
};

struct qr_mesh {
	/* float, or double where doubles is set: */
	struct qr_array	positions;	/* x y z */
	struct qr_array	normals;	/* x y z */
	struct qr_array	texcoords;	/* u v */
	struct qr_array	colors;		/* float r g b a, in [0, 1] */
	struct qr_array	corners;	/* uint32_t vertex of each corner */
	/*
	 * OBJ: the int32_t vt (ref_t) and vn (ref_n) index of each corner,
	 * -1 for none, each made at the first corner that names one (the
	 * corners before it named none); freed by qr_mesh_finish().
	 */
	struct qr_array	ref_t, ref_n;
	struct qr_array	faces;		/* uint32_t corners in each face */
	/*
	 * Normals, texture coordinates and colours are one per vertex (PLY,
	 * OFF, STL) rather than pools that corners index (OBJ).
	 */
	int		per_vertex;
	/* A corner counted back from the last value (OBJ's negative index). */
	int		relative;
	int		has_alpha;	/* a colour had its own alpha */
	int		wide;		/* an input value needs double */
	int		doubles;	/* the vectors are stored as double */
	struct qr_mesh_extra extra;
	int		failed;		/* an allocation failed */
	/* Set by qr_mesh_finish(): every array one entry per vertex. */
	int		finished;
	uint64_t	split;		/* vertices added for corner triples */
};

/* Starts an empty mesh; frees one and starts it empty again. */
void		qr_mesh_init(struct qr_mesh *m, int per_vertex);
void		qr_mesh_free(struct qr_mesh *m);
/* Empties m as qr_mesh_init() starts it, keeping its memory for reuse. */
void		qr_mesh_empty(struct qr_mesh *m);

/* The number of vertices (after qr_mesh_finish(), of output vertices). */
size_t		qr_mesh_vertices(const struct qr_mesh *m);
size_t		qr_mesh_faces(const struct qr_mesh *m);

/*
 * Adds a position, a normal, a texture coordinate (u v) or a colour
 * (r g b a in [0, 1]) to its array.
 */
void		qr_mesh_position(struct qr_mesh *m, const double p[3]);
void		qr_mesh_normal(struct qr_mesh *m, const double n[3]);
void		qr_mesh_texcoord(struct qr_mesh *m, const double uv[2]);
void		qr_mesh_color(struct qr_mesh *m, const float rgba[4]);

/*
 * Makes m store its positions, normals and texture coordinates as double
 * from now on, the values it holds widened exactly; does nothing if it
 * does already.  wide says whether an input value needs double (which a
 * float format then reports as rounded) or only the computation that made
 * the values does (a glTF asset's placed vertices).  Memory running out
 * sets m->failed.
 */
void		qr_mesh_widen(struct qr_mesh *m, int wide);

/*
 * Number k (counting numbers, not vectors) of positions, normals or
 * texcoords of m, as a double, whichever way m stores them.
 */
static inline double
qr_mesh_number(const struct qr_mesh *m, const struct qr_array *a, size_t k)
{
	return m->doubles ? ((const double *)a->data)[k] :
	    (double)((const float *)a->data)[k];
}

/*
 * Value i of positions, normals (3 numbers) or texcoords (2) of m, as
 * doubles into out, whichever way m stores them.
 */
void		qr_mesh_get(const struct qr_mesh *m, const struct qr_array *a,
		    size_t i, double *out);

/*
 * Adds n items at once to one of m's value arrays (positions, normals,
 * texcoords, colors) and returns where the caller writes them, as the
 * functions above would: float or double vectors as m->doubles says,
 * float colours.  NULL when memory runs out (m->failed set).
 */
void		*qr_mesh_values(struct qr_mesh *m, struct qr_array *a,
		    size_t n);

/*
 * Makes room in one of m's arrays for n more items that the caller knows
 * will come (see qr_array_reserve()); 0 when memory runs out.
 */
int		qr_mesh_reserve(struct qr_mesh *m, struct qr_array *a, size_t n);

/*
 * Adds a face of n corners to a per-vertex mesh and returns where the
 * caller writes its n vertex indices (QR_MESH_NO_VERTEX for none); NULL
 * when memory runs out (m->failed set).
 */
uint32_t	*qr_mesh_face_vertices(struct qr_mesh *m, size_t n);

/*
 * A face, one corner at a time between qr_mesh_face_begin() and
 * qr_mesh_face_end().  Indices are 0-based (the reader resolves OBJ's
 * negative ones), -1 for none; for a per-vertex mesh t and n are
 * ignored.  A v beyond 32 bits is kept as one that names no vertex.
 */
void		qr_mesh_face_begin(struct qr_mesh *m);
void		qr_mesh_face_corner(struct qr_mesh *m, int64_t v, int64_t t,
		    int64_t n);
void		qr_mesh_face_end(struct qr_mesh *m);

/*
 * What m holds at one moment, and going back to it: a reader that reads
 * a record again from its start forgets what it added of it.
 */
struct qr_mesh_mark {
	size_t		positions, normals, texcoords, colors, corners;
	size_t		ref_t, ref_n, faces;
};

void		qr_mesh_save(const struct qr_mesh *m, struct qr_mesh_mark *k);
void		qr_mesh_rewind(struct qr_mesh *m, const struct qr_mesh_mark *k);

/*
 * Appends the unfinished mesh part, read from the input right after what
 * m holds, to m, as if one reader had handed m both in order: a reader
 * on two threads reads the second half of a block into a part of its own.
 * A part's OBJ corners name values by their number in the whole input,
 * so they stay as they are.  Returns 0, changing nothing, where the part
 * cannot follow m like that: it has a relative corner (which counted
 * back from the part's own values), or its vertices have colours where
 * m's have none or the other way round; the caller then reads that input
 * again into m itself.  Memory running out sets m->failed.
 */
int		qr_mesh_append(struct qr_mesh *m, const struct qr_mesh *part);

/*
 * Checks every corner against the arrays, then gives each distinct
 * corner triple its own vertex: afterwards positions, normals (if any),
 * texcoords (if any) and colors (if any) have one entry per vertex, and
 * every corner is a vertex index.  A vertex that no face names keeps its
 * place; OBJ vt and vn that no corner names are dropped.
 * A corner's t or n naming no value is made -1 and counted in
 * extra.missing_refs; a face of fewer than three corners is dropped and
 * counted in extra.short_faces; a vertex left with no normal or texture
 * coordinate where the mesh has them gets zeros, counted.  QR_ERR_NOMEM;
 * QR_ERR_PARSE for a corner naming a vertex that does not exist, with
 * *bad_face set to the face's 0-based number.
 */
qr_status	qr_mesh_finish(struct qr_mesh *m, uint64_t *bad_face);

/*
 * Rotates a finished mesh: positions as points, normals as directions,
 * in double through the kernel (signed axis permutations exactly), each
 * result stored as m stores it.  Floats that the turn could take beyond
 * float's range are widened first.  QR_ERR_NOMEM if that fails.
 */
qr_status	qr_mesh_rotate(struct qr_mesh *m, const struct qr_rotation *rot);

/*
 * Whether every position, normal and texture coordinate of m is within
 * the range of float, which every writer but OBJ's and OFF's stores
 * (always, for a mesh of floats).
 */
int		qr_mesh_fits_float(const struct qr_mesh *m);

/*
 * Splits each face of more than three corners into a fan of triangles
 * from its first corner, and returns how many faces were split.
 * QR_ERR_NOMEM leaves the mesh as it was.
 */
qr_status	qr_mesh_triangulate(struct qr_mesh *m, uint64_t *split);

#ifdef __cplusplus
}
#endif
#endif /* !QUATROT_MESH_H */
