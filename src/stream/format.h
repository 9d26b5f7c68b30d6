/*
 * What the format modules (obj.c, ply*.c) share: the job they are given and
 * the diagnostic they return.
 *
 * A format module reads its input from a qr_reader and, in a rotating
 * pass, writes the rotated asset to a qr_writer; in a collecting pass
 * (job->rot == NULL) it only gathers the positions' bounds and sum, for a
 * pivot at the centre or the centroid, and, when job->geometry is set,
 * what --preview draws: every position, and the faces, lines and points
 * that index them, and, when job->mesh is set, the mesh a conversion
 * writes in another format (a collecting pass with a geometry sink or a
 * tap reads OBJ on one thread, in order; with a mesh, the second half of
 * a block goes into a part of its own, appended after the first, see
 * qr_mesh_append()).  It never prints: what went wrong and where is left
 * in job->diag (struct qr_diag, quatrot/diag.h) for src/cli.
 */
#ifndef QUATROT_FORMAT_H
#define QUATROT_FORMAT_H

#include <stdint.h>

#include "io.h"
#include "quatrot/diag.h"
#include "quatrot/geometry.h"
#include "quatrot/kernel.h"
#include "quatrot/limits.h"
#include "quatrot/mesh.h"
#include "quatrot/status.h"


struct qr_bounds {
	double		min[3], max[3];
	long double	sum[3];
	uint64_t	count;
};

/* How one component of a vector is stored, for --verify. */
enum qr_tap_type {
	QR_TAP_F32,		/* float32: text of at most 9 digits in OBJ */
	QR_TAP_F64,		/* double */
	QR_TAP_INTEGER		/* an integer PLY property */
};

/*
 * One vector a collecting pass read: the statement or record it is in
 * (the input offset of its first byte, the same for every vector of a PLY
 * record), each component's storage as the rotating pass takes it, its
 * value as the nearest double and as the nearest float (the same value
 * for binary data), and its bytes in the file.
 */
struct qr_tapped {
	uint64_t		record;
	enum qr_vector_kind	kind;
	enum qr_tap_type	type[3];
	double			value[3];
	float			value_f32[3];
	uint64_t		offset[3];
	uint32_t		length[3];
};

/*
 * A collecting pass with a tap hands every position and direction to
 * vector(ctx, v), in file order, on one thread.  Pointers handed to
 * qr_job_tap() point into in's buffer, which gives their offsets.
 */
struct qr_tap {
	void		(*vector)(void *ctx, const struct qr_tapped *v);
	void		*ctx;
	const struct qr_reader *in;
};

struct qr_job {
	const struct qr_rotation *rot;	/* NULL: collect bounds only */
	const struct qr_limits *limits;	/* NULL: the defaults */
	int		 digits;	/* text output digits, 0 = shortest */
	struct qr_bounds bounds;	/* filled by a collecting pass */
	/* Collecting pass: NULL, or where the geometry goes. */
	struct qr_geometry *geometry;
	/* Collecting pass: NULL, or where every vector goes. */
	const struct qr_tap *tap;
	/* Collecting pass: NULL, or the mesh a conversion builds. */
	struct qr_mesh	*mesh;
	/*
	 * OBJ: a block of at least this many bytes is read on two threads,
	 * a half each; 0 for the default.  Tests set it to compare the two
	 * ways of reading the same input.
	 */
	size_t		 obj_split_min;
	uint64_t	 points;	/* positions rotated */
	uint64_t	 directions;	/* normals rotated */
	uint64_t	 exact;		/* numbers moved exactly as text */
	/* OBJ, rotating pass: the names given to mtllib, each ending in NUL. */
	struct qr_buf	 libs;
	struct qr_diag	 diag;
	/* Warnings for src/cli, one a line, as many as fit; the rest counted. */
	char		 warnings[1024];
	unsigned	 warnings_dropped;
};

/*
 * Adds a warning to job->warnings, if it fits: "line N: " (unless line is
 * 0), the printf-like message, and a newline.
 */
void		qr_job_warn(struct qr_job *job, uint64_t line, const char *fmt,
		    ...) __attribute__((format(printf, 3, 4)));

/*
 * Frees what a format pass allocated in job (the OBJ pass's libs); the
 * rest of job stays as it is.  Every caller of qr_obj_process and
 * qr_ply_process calls it once it is done with the job, whatever the
 * status.
 */
void		qr_job_free(struct qr_job *job);

/*
 * A collecting pass read the position p: added to job->bounds and, with
 * a sink, to job->geometry.
 */
void		qr_job_position(struct qr_job *job, const double p[3]);

/*
 * A collecting pass read a vector of kind, in the record starting at
 * record: hands it to job->tap, if any.  at[i] and len[i] are the bytes
 * of component i in the reader's buffer; f32 is NULL for binary values.
 */
void		qr_job_tap(struct qr_job *job, const void *record,
		    enum qr_vector_kind kind, const enum qr_tap_type type[3],
		    const double value[3], const float *f32,
		    const void *const at[3], const size_t len[3]);

/* Starts empty bounds, adds one finite position, or adds other bounds. */
void		qr_bounds_init(struct qr_bounds *b);
void		qr_bounds_add(struct qr_bounds *b, const double p[3]);
void		qr_bounds_merge(struct qr_bounds *b, const struct qr_bounds *o);

qr_status	qr_obj_process(struct qr_reader *in, struct qr_writer *out,
		    struct qr_job *job);
qr_status	qr_ply_process(struct qr_reader *in, struct qr_writer *out,
		    struct qr_job *job);

#endif /* !QUATROT_FORMAT_H */
