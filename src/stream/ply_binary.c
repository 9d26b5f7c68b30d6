/*
 * Binary PLY bodies: elements of fixed-size records copied a block at a
 * time, records with lists measured one by one (faces handed to a
 * preview's geometry and a conversion's mesh), and the vertex element,
 * its fixed-size records rotated in place a block at a time by the
 * strided kernel and checked finite, other records one by one.  In a
 * collecting pass each vector goes to the job's tap through
 * ply_tap_group(), which the ascii bodies call too.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "ply_internal.h"

/* Makes n bytes available or reports the body as truncated. */
static qr_status
need(struct qr_reader *in, size_t n, struct qr_job *job, const char *what)
{
	qr_status st;

	if (qr_reader_fill(in, n, &st) >= n)
		return QR_OK;
	if (st != QR_OK)
		return qr_diag_set(&job->diag, st, 0, "read failed");
	return qr_diag_offset(&job->diag, QR_ERR_PARSE,
	    in->offset + in->end, "file ends inside %s", what);
}

qr_status
ply_copy_fixed(struct qr_reader *in, struct qr_writer *out, struct qr_job *job,
    const struct ply_element *e)
{
	uint64_t left;
	qr_status st;

	if (e->record_size != 0 && e->count > UINT64_MAX / e->record_size)
		return qr_diag_set(&job->diag, QR_ERR_PARSE, 0,
		    "element '%s' is too large", e->name);
	left = e->count * e->record_size;
	while (left > 0) {
		size_t n = left < BLOCK ? (size_t)left : BLOCK;

		if ((st = need(in, n, job, e->name)) != QR_OK)
			return st;
		if (job->rot != NULL)
			qr_writer_put(out, in->buf + in->start, n);
		in->start += n;
		left -= n;
	}
	return QR_OK;
}

/* Whether e's records are one list with a uchar count (the usual face). */
static int
uchar_list(const struct ply_element *e)
{
	return e->nprops == 1 && e->props[0].is_list &&
	    e->props[0].count_type == T_UINT8;
}

/* The size of the record at p, which has lists; 0 if it runs past avail. */
static size_t
record_size(const struct ply_element *e, const unsigned char *p,
    size_t avail, int swap, int *bad_count)
{
	size_t at = 0, i;

	*bad_count = 0;
	/* The usual face, one list with a uchar count, without conversions:
	 * most of a mesh's records. */
	if (uchar_list(e)) {
		at = avail > 0 ? 1 + (size_t)p[0] *
		    ply_types[e->props[0].type].size : 0;
		return at <= avail ? at : 0;
	}
	for (i = 0; i < e->nprops; i++) {
		const struct ply_property *q = &e->props[i];

		if (!q->is_list) {
			at += ply_types[q->type].size;
			continue;
		}
		if (at + ply_types[q->count_type].size > avail)
			return 0;
		{
			double c = ply_load(p + at, q->count_type, swap);

			at += ply_types[q->count_type].size;
			if (c < 0) {
				*bad_count = 1;
				return 0;
			}
			at += (size_t)c * ply_types[q->type].size;
		}
		if (at > avail)
			return 0;
	}
	return at <= avail ? at : 0;
}

size_t
ply_property_offset(const struct ply_element *e, const unsigned char *p,
    size_t k, int swap)
{
	size_t at = 0, i;

	for (i = 0; i < k; i++) {
		const struct ply_property *q = &e->props[i];

		if (q->is_list)
			at += ply_types[q->count_type].size +
			    (size_t)ply_load(p + at, q->count_type, swap) *
			    ply_types[q->type].size;
		else
			at += ply_types[q->type].size;
	}
	return at;
}

/*
 * A vertex index of a face stored as type t at p: -1 unless a whole
 * number >= 0.  The usual int indices in the host's order are read as
 * they are; any other type through ply_load().
 */
static inline int64_t
face_index(const unsigned char *p, enum ply_type t, int swap)
{
	int32_t i32;

	if (swap || t != T_INT32)
		return ply_vertex_index(ply_load(p, t, swap));
	memcpy(&i32, p, 4);
	return i32 >= 0 ? i32 : -1;
}

/*
 * Hands the vertex_indices list of the binary face record at p (measured
 * by record_size()) as a polygon to g and to m (a per-vertex mesh), each
 * if not NULL.
 */
static void
binary_face(const struct ply_element *e, const unsigned char *p, int swap,
    struct qr_geometry *g, struct qr_mesh *m)
{
	const struct ply_property *q = &e->props[e->faces];
	size_t at = ply_property_offset(e, p, (size_t)e->faces, swap), n, k;
	size_t step = ply_types[q->type].size;
	uint32_t *c;

	n = (size_t)ply_load(p + at, q->count_type, swap);
	at += ply_types[q->count_type].size;
	if (m != NULL && (c = qr_mesh_face_vertices(m, n)) != NULL)
		for (k = 0; k < n; k++) {
			int64_t v = face_index(p + at + k * step, q->type,
			    swap);

			c[k] = v >= 0 && v < QR_MESH_NO_VERTEX ? (uint32_t)v :
			    QR_MESH_NO_VERTEX;
		}
	if (g == NULL)
		return;
	qr_geometry_face_begin(g);
	for (k = 0; k < n; k++)
		qr_geometry_face(g, face_index(p + at + k * step, q->type,
		    swap));
	qr_geometry_face_end(g);
}

void
ply_tap_group(struct qr_job *job, const void *record, enum qr_vector_kind kind,
    const enum ply_type t[3], const double v[3], const float *f32,
    const void *const at[3], const size_t len[3])
{
	enum qr_tap_type type[3];
	int j;

	for (j = 0; j < 3; j++)
		type[j] = t[j] == T_FLOAT32 ? QR_TAP_F32 : t[j] == T_FLOAT64 ?
		    QR_TAP_F64 : QR_TAP_INTEGER;
	qr_job_tap(job, record, kind, type, v, f32, at, len);
}

/*
 * Rotates the triples of one binary record at p (offsets off[g][j]), or,
 * when rot is NULL, hands its position to job.
 */
static int
rotate_record(const struct qr_rotation *rot, const struct vertex_plan *plan,
    unsigned char *p, size_t off[2][3], int swap, struct qr_job *job)
{
	int g, j;

	for (g = 0; g < plan->groups; g++) {
		double v[3];
		enum ply_type t[3];

		for (j = 0; j < 3; j++) {
			t[j] = plan->e->props[plan->idx[g][j]].type;
			v[j] = ply_load(p + off[g][j], t[j], swap);
		}
		if (rot == NULL) {
			if (plan->kind[g] == QR_POINTS)
				qr_job_position(job, v);
			if (job->tap != NULL) {
				const void *at[3];
				size_t len[3];

				for (j = 0; j < 3; j++) {
					at[j] = p + off[g][j];
					len[j] = ply_types[t[j]].size;
				}
				ply_tap_group(job, p, plan->kind[g], t, v, NULL,
				    at, len);
			}
			continue;
		}
		if (!ply_rotate_values(rot, plan, g, v, t))
			return 0;
		for (j = 0; j < 3; j++)
			ply_store(p + off[g][j], t[j], v[j], swap);
	}
	return 1;
}

/* Whether the float or double stored at p is NaN or infinite. */
static int
stored_non_finite(const unsigned char *p, enum ply_type t, int swap)
{
	if (t == T_FLOAT32) {
		uint32_t u;

		memcpy(&u, p, 4);
		if (swap)
			u = __builtin_bswap32(u);
		return (u & 0x7f800000u) == 0x7f800000u;
	} else {
		uint64_t u;

		memcpy(&u, p, 8);
		if (swap)
			u = __builtin_bswap64(u);
		return (u & 0x7ff0000000000000u) == 0x7ff0000000000000u;
	}
}

/* Records checked at a time by check_finite(). */
#define FINITE_BLOCK	256

/* Whether every coordinate is a float32 at a 4-byte offset of records of
 * a multiple of 4 bytes. */
static int
words_aligned(size_t size, const size_t *at,
    const struct ply_property *const *prop, int count)
{
	int k;

	if (size % 4 != 0)
		return 0;
	for (k = 0; k < count; k++)
		if (prop[k]->type != T_FLOAT32 || at[k] % 4 != 0)
			return 0;
	return 1;
}

/*
 * Whether any of the n 32-bit words at p has all the bits of mask set.
 * Chunks of a fixed count are tested with no branch, a loop gcc
 * vectorizes at -O2; the rest one by one.
 */
static int
any_word_masked(const unsigned char *p, size_t n, uint32_t mask)
{
	enum { CHUNK = 256 };
	unsigned any = 0;
	size_t i = 0, k;

	for (; i + CHUNK <= n && !any; i += CHUNK)
		for (k = 0; k < CHUNK; k++) {
			uint32_t u;

			memcpy(&u, p + 4 * (i + k), 4);
			any |= (u & mask) == mask;
		}
	for (; i < n && !any; i++) {
		uint32_t u;

		memcpy(&u, p + 4 * i, 4);
		any |= (u & mask) == mask;
	}
	return any != 0;
}

/*
 * Checks a block of n binary records, size bytes apart from p, for
 * non-finite coordinates, and names the first.  One pass over the records
 * tests every float or double coordinate of each, without a branch: the
 * exponent bits against a mask in the stored byte order, so that the loop
 * runs at the speed of its loads; only a block of records with a flagged
 * value is searched again.  (A pass per coordinate, each stopping at the
 * first bad value, made this check 30% of a binary PLY's time.)
 *
 * The mask flags the top quarter of the exponents: non-finite values and
 * magnitudes of 2^125 (float) or 2^1021 (double) and up.  *large (if not
 * NULL) tells whether a finite coordinate was among them: only then can a
 * rotation whose translation is small overflow, since a rotated vector is
 * no longer than the original and each of its coordinates is at most
 * sqrt(3) times the largest original one.
 */
static qr_status
check_finite(const struct vertex_plan *plan, const unsigned char *p,
    size_t n, size_t size, size_t off[2][3], int swap,
    uint64_t offset, struct qr_job *job, int *large)
{
	uint32_t m32 = swap ? 0x0000007eu : 0x7e000000u;
	uint64_t m64 = swap ? 0x000000000000c07full : 0x7fc0000000000000ull;
	const struct ply_property *prop[6];
	size_t at[6], start, i;
	int k, count = 0, g, j;

	if (large != NULL)
		*large = 0;
	for (g = 0; g < plan->groups; g++)
		for (j = 0; j < 3; j++) {
			const struct ply_property *q =
			    &plan->e->props[plan->idx[g][j]];

			/* Integers are always finite. */
			if (ply_is_integer(q->type))
				continue;
			at[count] = off[g][j];
			prop[count++] = q;
		}
	for (start = 0; start < n && count > 0; start += FINITE_BLOCK) {
		size_t end = n - start < FINITE_BLOCK ? n : start + FINITE_BLOCK;
		unsigned any = 0;

		if (words_aligned(size, at, prop, count)) {
			/* Every coordinate is a whole word of the block: a
			 * scan of all its words misses none (other words
			 * may be flagged; the search below tells). */
			if (!any_word_masked(p + start * size,
			    (end - start) * size / 4, m32))
				continue;
			any = 1;
		}
		for (i = start; i < end && !any; i++)
			for (k = 0; k < count; k++) {
				const unsigned char *v = p + i * size + at[k];

				if (prop[k]->type == T_FLOAT32) {
					uint32_t u;

					memcpy(&u, v, 4);
					any |= (u & m32) == m32;
				} else {
					uint64_t u;

					memcpy(&u, v, 8);
					any |= (u & m64) == m64;
				}
			}
		for (i = start; any && i < end; i++)
			for (k = 0; k < count; k++) {
				const unsigned char *v = p + i * size + at[k];
				enum ply_type t = prop[k]->type;

				if (stored_non_finite(v, t, swap))
					return qr_diag_offset(&job->diag,
					    QR_ERR_PARSE, offset + i * size +
					    at[k], "vertex %s is not finite",
					    prop[k]->name);
				if (large != NULL &&
				    fabs(ply_load(v, t, swap)) >=
				    (t == T_FLOAT32 ? 0x1p125 : 0x1p1021))
					*large = 1;
			}
	}
	return QR_OK;
}

/* How many components of a record an exact rotation only moves. */
static uint64_t
exact_components(const struct qr_rotation *rot, const struct vertex_plan *plan)
{
	uint64_t n = 0;
	int g, j;

	if (!rot->is_permutation)
		return 0;
	for (g = 0; g < plan->groups; g++)
		for (j = 0; j < 3; j++)
			n += plan->kind[g] == QR_DIRECTIONS || rot->t[j] == 0;
	return n;
}

/*
 * The vertex element of fixed-size records: the triples the kernel can
 * take (packed[g], at offsets off[g]) rotated in place a block at a
 * time, the others one record at a time; each block checked finite
 * before and, near a type's limit, after.
 */
static qr_status
fixed_vertices(struct qr_reader *in, struct qr_writer *out,
    struct qr_job *job, const struct vertex_plan *plan, int swap,
    size_t off[2][3], const int packed[2])
{
	const struct ply_element *e = plan->e;
	uint64_t left = e->count;
	int g;
	qr_status st;
	size_t size = e->record_size, per = BLOCK / size + 1;
	struct vertex_plan rest = *plan;
	size_t rest_off[2][3];
	/* A translation this small cannot make a coordinate below
	 * check_finite()'s "large" overflow. */
	int large = 0, far = job->rot != NULL &&
	    (fabs(job->rot->t[0]) >= 0x1p100 ||
	    fabs(job->rot->t[1]) >= 0x1p100 ||
	    fabs(job->rot->t[2]) >= 0x1p100);

	/* The triples the kernel does not take go one by one. */
	rest.groups = 0;
	for (g = 0; g < plan->groups; g++) {
		if (packed[g] && job->rot != NULL)
			continue;
		rest.idx[rest.groups] = plan->idx[g];
		rest.kind[rest.groups] = plan->kind[g];
		rest.integer[rest.groups] = plan->integer[g];
		rest.widest[rest.groups] = plan->widest[g];
		memcpy(rest_off[rest.groups], off[g],
		    sizeof(rest_off[0]));
		rest.groups++;
	}

	while (left > 0) {
		size_t n = left < per ? (size_t)left : per, i;
		size_t buffered = (in->end - in->start) / size;
		unsigned char *p;

		/* Whole records already buffered go first, so that a
		 * refill moves at most a partial record to the
		 * front of the buffer, not half a block. */
		if (buffered < n / 2 + 1 && (st = need(in, n * size,
		    job, "the vertex element")) != QR_OK)
			return st;
		buffered = (in->end - in->start) / size;
		n = n < buffered ? n : buffered;
		p = (unsigned char *)in->buf + in->start;
		if ((st = check_finite(plan, p, n, size, off, swap,
		    in->offset + in->start, job, &large)) != QR_OK)
			return st;
		if (job->mesh != NULL)
			ply_mesh_binary_vertices(job->mesh, e, p, n, size,
			    swap);
		for (g = 0; g < plan->groups; g++) {
			enum ply_type t =
			    e->props[plan->idx[g][0]].type;
			enum qr_scalar sc = t == T_FLOAT64 ?
			    (swap ? QR_F64_SWAPPED : QR_F64) :
			    (swap ? QR_F32_SWAPPED : QR_F32);

			if (job->rot == NULL || !packed[g])
				continue;
			qr_rotate(job->rot, plan->kind[g], sc,
			    p + off[g][0], n, size);
		}
		/* Near a type's limit a rotated value can overflow. */
		if (job->rot != NULL && (large || far) &&
		    (st = check_finite(plan, p, n, size, off, swap,
		    in->offset + in->start, job, NULL)) != QR_OK) {
			snprintf(job->diag.msg, sizeof(job->diag.msg),
			    "a rotated coordinate does not fit its "
			    "type");
			return QR_ERR_UNSUPPORTED;
		}
		/* A conversion measures nothing here: it turns its mesh. */
		for (i = 0; i < n && rest.groups > 0 && job->mesh == NULL;
		    i++)
			if (!rotate_record(job->rot, &rest,
			    p + i * size, rest_off, swap, job))
				return qr_diag_offset(&job->diag,
				    QR_ERR_UNSUPPORTED, in->offset +
				    in->start + i * size, "a rotated "
				    "coordinate does not fit its "
				    "type");
		if (job->rot != NULL) {
			qr_writer_put(out, p, n * size);
			job->exact += exact_components(job->rot, plan) *
			    n;
			job->points += plan->kind[0] == QR_POINTS ? n :
			    0;
			job->directions += plan->groups == 2 ||
			    plan->kind[0] == QR_DIRECTIONS ? n : 0;
		}
		in->start += n * size;
		left -= n;
	}
	return QR_OK;
}

qr_status
ply_binary_vertices(struct qr_reader *in, struct qr_writer *out,
    struct qr_job *job, const struct vertex_plan *plan, int swap)
{
	const struct ply_element *e = plan->e;
	size_t off[2][3];
	int g, j, packed[2] = { 0, 0 };
	uint64_t left = e->count;
	uint64_t record_max = qr_limit_get(job->limits, QR_LIMIT_PLY_RECORD);
	qr_status st;

	for (g = 0; g < plan->groups; g++) {
		enum ply_type t0 = e->props[plan->idx[g][0]].type;

		for (j = 0; j < 3; j++)
			off[g][j] = e->props[plan->idx[g][j]].offset;
		packed[g] = e->fixed && !plan->integer[g] &&
		    e->props[plan->idx[g][1]].type == t0 &&
		    e->props[plan->idx[g][2]].type == t0 &&
		    off[g][1] == off[g][0] + ply_types[t0].size &&
		    off[g][2] == off[g][1] + ply_types[t0].size;
	}
	if (e->fixed)
		return fixed_vertices(in, out, job, plan, swap, off, packed);
	/* Records with lists: find each one's size, then its offsets. */
	while (left > 0) {
		size_t avail = qr_reader_fill(in, 4096, &st), size, o[2][3];
		unsigned char *p = (unsigned char *)in->buf + in->start;
		int bad;

		if (st != QR_OK)
			return qr_diag_set(&job->diag, st, 0, "read failed");
		size = record_size(e, p, avail, swap, &bad);
		if (size == 0 && !bad && !in->eof && avail < record_max) {
			qr_reader_fill(in, avail * 2 + 64, &st);
			continue;
		}
		if (size == 0 && !bad && !in->eof)
			return ply_record_too_long(job, in, 0, record_max);
		if (size == 0)
			return qr_diag_offset(&job->diag, QR_ERR_PARSE,
			    in->offset + in->start, bad ? "negative list "
			    "count in the vertex element" :
			    "file ends inside the vertex element");
		for (g = 0; g < plan->groups; g++)
			for (j = 0; j < 3; j++)
				o[g][j] = ply_property_offset(e, p,
				    (size_t)plan->idx[g][j], swap);
		if ((st = check_finite(plan, p, 1, size, o, swap, in->offset +
		    in->start, job, NULL)) != QR_OK)
			return st;
		if (!rotate_record(job->rot, plan, p, o, swap, job))
			return qr_diag_offset(&job->diag, QR_ERR_UNSUPPORTED,
			    in->offset + in->start, "a rotated coordinate "
			    "does not fit its type");
		if (job->mesh != NULL)
			ply_mesh_binary_vertex(job->mesh, e, p, swap);
		if (job->rot != NULL) {
			qr_writer_put(out, p, size);
			job->exact += exact_components(job->rot, plan);
			job->points += plan->kind[0] == QR_POINTS;
			job->directions += plan->groups == 2 ||
			    plan->kind[0] == QR_DIRECTIONS;
		}
		in->start += size;
		left--;
	}
	return QR_OK;
}

qr_status
ply_copy_lists(struct qr_reader *in, struct qr_writer *out, struct qr_job *job,
    const struct ply_element *e, int swap)
{
	uint64_t left = e->count;
	uint64_t record_max = qr_limit_get(job->limits, QR_LIMIT_PLY_RECORD);
	qr_status st;

	while (left > 0) {
		size_t avail = qr_reader_fill(in, BLOCK, &st), used = 0;
		const unsigned char *p = (const unsigned char *)in->buf +
		    in->start;
		int bad = 0;

		if (st != QR_OK)
			return qr_diag_set(&job->diag, st, 0, "read failed");
		/* The usual face copied through (see record_size()): only
		 * its count is read. */
		if (uchar_list(e) && job->geometry == NULL && job->mesh == NULL)
			for (size_t item = ply_types[e->props[0].type].size;
			    left > 0 && used < avail &&
			    1 + p[used] * item <= avail - used; left--)
				used += 1 + p[used] * item;
		while (left > 0) {
			size_t size = record_size(e, p + used, avail - used,
			    swap, &bad);

			if (size == 0)
				break;
			if ((job->geometry != NULL || job->mesh != NULL) &&
			    e->faces >= 0)
				binary_face(e, p + used, swap, job->geometry,
				    job->mesh);
			used += size;
			left--;
		}
		if (bad)
			return qr_diag_offset(&job->diag, QR_ERR_PARSE,
			    in->offset + in->start + used, "negative list "
			    "count in element '%s'", e->name);
		if (used == 0 && !in->eof && avail >= record_max)
			return ply_record_too_long(job, in, 0, record_max);
		if (used == 0 && in->eof)
			return qr_diag_offset(&job->diag, QR_ERR_PARSE,
			    in->offset + in->start, "file ends inside "
			    "element '%s'", e->name);
		if (used == 0) {
			qr_reader_fill(in, avail * 2 + 64, &st);
			continue;
		}
		if (job->rot != NULL)
			qr_writer_put(out, p, used);
		in->start += used;
	}
	return QR_OK;
}
