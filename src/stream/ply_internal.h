/*
 * What the PLY files (ply.c, ply_header.c, ply_values.c, ply_binary.c,
 * ply_mesh.c, ply_ascii.c) share: the header as parsed, the property
 * types and their table, what to rotate in the vertex element, and the
 * functions one of them calls in another.  Nothing outside them includes
 * it: the program calls qr_ply_process (format.h).
 */
#ifndef QUATROT_PLY_INTERNAL_H
#define QUATROT_PLY_INTERNAL_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>

#include "format.h"

/* How much of a body is read, or copied, at a time (a longer record whole). */
#define BLOCK		(1u << 20)
/* An element or property name is shorter than this. */
#define NAME_MAX_LEN	64

enum ply_format {
	ASCII,
	BINARY_LE,
	BINARY_BE
};

/* In the order of ply_types; T_NONE for a name that is no type. */
enum ply_type {
	T_INT8, T_UINT8, T_INT16, T_UINT16, T_INT32, T_UINT32, T_FLOAT32,
	T_FLOAT64, T_NONE
};

/*
 * A property type: its two names in a header (the "char" of PLY 1.0 and
 * the "int8" some exporters write) and its size in a binary record.
 */
struct ply_type_info {
	const char	*name;
	const char	*alias;
	size_t		 size;
};

/* Each type but T_NONE, indexed by enum ply_type (ply_values.c). */
extern const struct ply_type_info ply_types[T_NONE];

struct ply_property {
	char		name[NAME_MAX_LEN];
	int		is_list;
	enum ply_type	type;		/* of the value, or of list items */
	enum ply_type	count_type;	/* of a list's count */
	size_t		offset;		/* in a fixed-size record */
};

struct ply_element {
	char			 name[NAME_MAX_LEN];
	uint64_t		 count;
	struct ply_property	*props;
	size_t			 nprops;
	int			 fixed;		/* scalars only */
	size_t			 record_size;	/* if fixed */
	int			 pos[3];	/* property index of x y z, or -1 */
	int			 nrm[3];	/* of nx ny nz, or -1 */
	int			 tex[2];	/* of u v (or s t), or -1 */
	int			 col[4];	/* of red green blue alpha, or
						   -1 */
	int			 faces;		/* "face": the property index of
						   its vertex_indices list, or
						   -1 */
};

struct ply_header {
	enum ply_format		 format;
	struct ply_element	*elems;
	size_t			 nelems;
	size_t			 length;	/* bytes, end_header line included */
	uint64_t		 lines;		/* lines in the header */
};

/* What to rotate in the vertex element, as ply.c plans it. */
struct vertex_plan {
	const struct ply_element *e;
	int		 groups;	/* 1 or 2: points, then directions */
	const int	*idx[2];	/* property indices of each triple */
	enum qr_vector_kind kind[2];
	int		 integer[2];	/* a component is integer-typed */
	enum ply_type	 widest[2];	/* float or double for computing */
};

/*
 * Helpers of a line or two that several parts call in their inner loops,
 * inline as they were when the PLY edit was one file.
 */

/*
 * Whether c is a blank between the words of a header line or the tokens
 * of an ascii body.
 */
static inline int
ply_is_space(char c)
{
	return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' ||
	    c == '\v';
}

/* Whether t is an integer type. */
static inline int
ply_is_integer(enum ply_type t)
{
	return t != T_FLOAT32 && t != T_FLOAT64;
}

/* Sets [*lo, *hi] to the range of the integer type t. */
static inline void
ply_int_range(enum ply_type t, double *lo, double *hi)
{
	static const double ranges[][2] = {
		{ -128, 127 }, { 0, 255 }, { -32768, 32767 }, { 0, 65535 },
		{ -2147483648.0, 2147483647.0 }, { 0, 4294967295.0 }
	};

	*lo = ranges[t][0];
	*hi = ranges[t][1];
}

/* A vertex index read as a double: -1 unless a whole number >= 0. */
static inline int64_t
ply_vertex_index(double v)
{
	return v >= 0 && v <= 0x1p62 && v == nearbyint(v) ? (int64_t)v : -1;
}

/* ply_header.c */

/*
 * Reads and checks the header at in's position, which it does not move,
 * into h: its format, its elements with their properties and layouts,
 * and its length in bytes and lines.  The header must end with
 * "end_header" within the limit ply-header.  Lines end with LF, CR LF or
 * a lone CR.  A line whose keyword quatrot does not know (some exporters
 * write "Created by ...") is kept, as the whole header is, with a warning
 * in job.  Returns QR_OK, or a status with job->diag set; either way h is
 * then freed with ply_header_free().
 */
qr_status	ply_parse_header(struct qr_reader *in, struct ply_header *h,
		    struct qr_job *job);

/* Frees the elements of h and leaves it without any. */
void		ply_header_free(struct ply_header *h);

/* ply_values.c */

/*
 * Reads the binary value of type t (not T_NONE) at p, ply_types[t].size
 * bytes in the other byte order if swap, as a double.
 */
double		ply_load(const unsigned char *p, enum ply_type t, int swap);

/*
 * Whether v can be stored as type t without loss beyond float's own
 * rounding: integers exactly, floats and doubles without overflowing.
 */
int		ply_fits(double v, enum ply_type t);

/*
 * Stores v, known to fit (ply_fits()), as type t at p: ply_types[t].size
 * bytes, in the other byte order if swap.
 */
void		ply_store(unsigned char *p, enum ply_type t, double v,
		    int swap);

/* ply_binary.c */

/*
 * The offset of property k in the binary record at p of element e, whose
 * lists before k are known to lie within the record (its size was
 * measured first); their counts in the other byte order if swap.
 */
size_t		ply_property_offset(const struct ply_element *e,
		    const unsigned char *p, size_t k, int swap);

/*
 * Copies the count fixed-size records of e from in to out, in a rotating
 * pass, or checks that they are there, in a collecting pass.  Returns
 * QR_OK, or a status with job->diag set.
 */
qr_status	ply_copy_fixed(struct qr_reader *in, struct qr_writer *out,
		    struct qr_job *job, const struct ply_element *e);

/*
 * Copies (or checks) the count records of e, which has lists, their
 * counts in the other byte order if swap; a face element's faces go to
 * job->geometry and job->mesh, where set.  Returns QR_OK, or a status
 * with job->diag set.
 */
qr_status	ply_copy_lists(struct qr_reader *in, struct qr_writer *out,
		    struct qr_job *job, const struct ply_element *e, int swap);

/*
 * The binary vertex element plan->e, in the other byte order if swap:
 * its records rotated from in to out, or, in a collecting pass, read for
 * what job asks (positions for its bounds, vectors for its tap, vertices
 * for its mesh).  Fixed-size records go through the kernel a block at a
 * time when a triple is three consecutive floats or doubles; other
 * layouts, and records with lists, are rotated one by one.  Returns
 * QR_OK, or a status with job->diag set (QR_ERR_UNSUPPORTED for a
 * rotated value that its property cannot hold).
 */
qr_status	ply_binary_vertices(struct qr_reader *in, struct qr_writer *out,
		    struct qr_job *job, const struct vertex_plan *plan,
		    int swap);

/*
 * Hands one vertex group of the record at record to the job's tap, each
 * component as its property's type t[j] stores it: v and f32 as for
 * qr_job_tap() (format.h), at[j] and len[j] its bytes in the reader's
 * buffer.
 */
void		ply_tap_group(struct qr_job *job, const void *record,
		    enum qr_vector_kind kind, const enum ply_type t[3],
		    const double v[3], const float *f32,
		    const void *const at[3], const size_t len[3]);

/* ply_mesh.c */

/*
 * Sets idx[j] to the property index of slot j of the mesh in e: x y z,
 * nx ny nz, u v, r g b a; -1 where e has none.
 */
void		ply_mesh_slots(const struct ply_element *e, int idx[12]);

/*
 * Counts in m what the header h says a conversion loses: vertex
 * properties the mesh has no slot for, face properties besides the
 * vertex indices, and elements other than vertex and face; and makes m
 * store doubles (qr_mesh_widen()) where a vector property is a double or
 * a 32-bit integer, which a float cannot hold.
 */
void		ply_mesh_header(struct qr_mesh *m, const struct ply_header *h);

/*
 * Whether a conversion can place the vertices of h: QR_ERR_UNSUPPORTED,
 * with d set, for a vertex element of records without x, y and z (which
 * a mesh cannot hold: its vertices would have no position).
 */
qr_status	ply_mesh_placeable(const struct ply_header *h, struct qr_diag *d);

/*
 * Hands one vertex of e to m: val[j] is the value of slot j (see
 * ply_mesh_slots()), where the element has that property.
 */
void		ply_mesh_vertex(struct qr_mesh *m, const struct ply_element *e,
		    const double val[12]);

/*
 * Hands the binary vertex record of e at p, measured if e has lists, to
 * m; its values in the other byte order if swap.
 */
void		ply_mesh_binary_vertex(struct qr_mesh *m,
		    const struct ply_element *e, const unsigned char *p,
		    int swap);

/*
 * Hands the n fixed-size binary vertex records of e at p (size bytes
 * apart, in the other byte order if swap) to m, a slot group at a time:
 * positions, normals and texture coordinates as doubles (floats in the
 * host's order read as they are), colours record by record.
 */
void		ply_mesh_binary_vertices(struct qr_mesh *m,
		    const struct ply_element *e, const unsigned char *p,
		    size_t n, size_t size, int swap);

/*
 * Makes room in m for what the binary element e will hand it, when the
 * rest of in is large enough to hold that many records: the values of a
 * fixed-size vertex element, or the faces of a face element of triangles
 * or more.  A count the file cannot hold reserves nothing.
 */
void		ply_mesh_reserve(struct qr_mesh *m, const struct ply_element *e,
		    const struct qr_reader *in);

/* ply_ascii.c */

/*
 * The records of the ascii element e, read from in from line *line on
 * (*line is moved past them): copied to out in a rotating pass, where
 * plan (NULL for any element but the vertex element) says what to
 * rotate; in a collecting pass handed to job, its geometry and its mesh.
 * Returns QR_OK, or a status with job->diag set.
 */
qr_status	ply_ascii_element(struct qr_reader *in, struct qr_writer *out,
		    struct qr_job *job, const struct ply_element *e,
		    const struct vertex_plan *plan, uint64_t *line);

/* ply.c */

/*
 * Rotates one record's triple g of plan, held as doubles in v[3], each
 * component of type t[j]: through the kernel in float or double, or
 * exactly for integers.  Returns 0 if a result does not fit its
 * property's type, else 1.
 */
int		ply_rotate_values(const struct qr_rotation *rot,
		    const struct vertex_plan *plan, int g, double v[3],
		    const enum ply_type t[3]);

/*
 * QR_ERR_UNSUPPORTED for a record of more than max bytes that starts on
 * line (ascii), or at the reader's position (binary, line 0).
 */
qr_status	ply_record_too_long(struct qr_job *job,
		    const struct qr_reader *in, uint64_t line, uint64_t max);

#endif /* !QUATROT_PLY_INTERNAL_H */
