/*
 * PLY (ascii, binary_little_endian, binary_big_endian) as a stream edit.
 *
 * The header is copied byte for byte.  In the "vertex" element, x y z are
 * rotated as a point and nx ny nz (or normal_x normal_y normal_z) as a
 * direction; every other element and property is copied exactly.  Float
 * and double keep their type.  Integer coordinates can only be moved and
 * negated, so a rotation that is not a signed axis permutation, or a pivot
 * shift that is not a whole number, is refused (QR_ERR_UNSUPPORTED) before
 * anything is written.
 *
 * Binary vertex records of scalars only have one size; they are rotated in
 * place, a block at a time, by the strided kernel (byte-swapped for the
 * other byte order).  Other records are walked one by one.
 *
 * This file decides what to rotate in the vertex element and walks the
 * body's elements in order; the header is read in ply_header.c, binary
 * values in ply_values.c, binary and ascii bodies in ply_binary.c and
 * ply_ascii.c, and a conversion's mesh is built in ply_mesh.c.  What they
 * share is in ply_internal.h.
 */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "ply_internal.h"

/* --- What to rotate in the vertex element. --- */

/*
 * Decides what to rotate, and refuses up front what cannot be done
 * exactly: integer coordinates under a rotation that is not a signed axis
 * permutation, or shifted by a pivot that is not a whole number.
 */
static qr_status
plan_vertices(const struct ply_header *h, const struct qr_rotation *rot,
    struct vertex_plan *plan, struct qr_diag *d)
{
	size_t i;
	int g, j;

	memset(plan, 0, sizeof(*plan));
	for (i = 0; i < h->nelems; i++)
		if (strcmp(h->elems[i].name, "vertex") == 0)
			plan->e = &h->elems[i];
	if (plan->e == NULL || plan->e->count == 0)
		return QR_OK;
	for (g = 0; g < 2; g++) {
		const int *idx = g == 0 ? plan->e->pos : plan->e->nrm;
		int found = (idx[0] >= 0) + (idx[1] >= 0) + (idx[2] >= 0);

		if (found == 0)
			continue;
		if (found != 3)
			return qr_diag_set(d, QR_ERR_UNSUPPORTED, h->lines,
			    "the vertex element has only %d of the three %s "
			    "properties", found, g == 0 ? "position" :
			    "normal");
		plan->idx[plan->groups] = idx;
		plan->kind[plan->groups] = g == 0 ? QR_POINTS : QR_DIRECTIONS;
		plan->widest[plan->groups] = T_FLOAT32;
		for (j = 0; j < 3; j++) {
			enum ply_type t = plan->e->props[idx[j]].type;

			if (ply_is_integer(t))
				plan->integer[plan->groups] = 1;
			if (t == T_FLOAT64)
				plan->widest[plan->groups] = T_FLOAT64;
		}
		if (rot != NULL && plan->integer[plan->groups]) {
			if (!rot->is_permutation)
				return qr_diag_set(d, QR_ERR_UNSUPPORTED,
				    h->lines, "integer %s can only be turned "
				    "by quarter-turns and other axis "
				    "permutations, not by this rotation",
				    g == 0 ? "coordinates" : "normals");
			for (j = 0; j < 3 && g == 0; j++)
				if (rot->t[j] != nearbyint(rot->t[j]))
					return qr_diag_set(d,
					    QR_ERR_UNSUPPORTED, h->lines,
					    "integer coordinates cannot be "
					    "moved by the pivot's fractional "
					    "offset %.17g", rot->t[j]);
		}
		plan->groups++;
	}
	return QR_OK;
}

int
ply_rotate_values(const struct qr_rotation *rot, const struct vertex_plan *plan,
    int g, double v[3], const enum ply_type t[3])
{
	int j;

	/* The identity leaves every value, -0 and NaN payloads included. */
	if (rot->is_identity)
		return 1;
	if (plan->integer[g]) {
		double r[3];

		for (j = 0; j < 3; j++)
			r[j] = rot->sign[j] * v[rot->perm[j]] +
			    (plan->kind[g] == QR_POINTS ? rot->t[j] : 0);
		memcpy(v, r, sizeof(r));
	} else if (plan->widest[g] == T_FLOAT64) {
		qr_rotate(rot, plan->kind[g], QR_F64, v, 1, 3 * sizeof(double));
	} else {
		float f[3] = { (float)v[0], (float)v[1], (float)v[2] };

		qr_rotate(rot, plan->kind[g], QR_F32, f, 1, sizeof(f));
		for (j = 0; j < 3; j++)
			v[j] = f[j];
	}
	/*
	 * Each result must fit the property it goes to: a whole number in
	 * range for integers (a float moved into an int property may not
	 * be), a value that stays finite for floats and doubles.
	 */
	for (j = 0; j < 3; j++) {
		if (!ply_fits(v[j], t[j]))
			return 0;
		/*
		 * An exact rotation stays exact: a double moved into a float
		 * property must be a float already.
		 */
		if (rot->is_permutation && t[j] == T_FLOAT32 &&
		    (double)(float)v[j] != v[j])
			return 0;
	}
	return 1;
}

/* --- The body, element by element. --- */

qr_status
ply_record_too_long(struct qr_job *job, const struct qr_reader *in,
    uint64_t line, uint64_t max)
{
	qr_diag_limit(&job->diag, line, QR_LIMIT_PLY_RECORD, max,
	    "a longer record");
	if (line == 0) {
		job->diag.offset = in->offset + in->start;
		job->diag.has_offset = 1;
	}
	return QR_ERR_UNSUPPORTED;
}

static int
host_is_little(void)
{
	const uint16_t one = 1;

	return *(const unsigned char *)&one == 1;
}

/* Copies whatever follows the last element, as it is. */
static qr_status
copy_rest(struct qr_reader *in, struct qr_writer *out, struct qr_job *job)
{
	qr_status st;

	for (;;) {
		size_t have = qr_reader_fill(in, BLOCK, &st);

		if (st != QR_OK)
			return qr_diag_set(&job->diag, st, 0, "read failed");
		if (have == 0)
			return QR_OK;
		if (job->rot != NULL)
			qr_writer_put(out, in->buf + in->start, have);
		in->start += have;
	}
}

/* The elements after the header, in order, then whatever follows them. */
static qr_status
body(struct qr_reader *in, struct qr_writer *out, struct qr_job *job,
    const struct ply_header *h, const struct vertex_plan *plan)
{
	uint64_t line = h->lines + 1;
	int swap = h->format != ASCII &&
	    (h->format == BINARY_LE) != host_is_little();
	size_t i;
	qr_status st = QR_OK;

	for (i = 0; i < h->nelems && st == QR_OK; i++) {
		const struct ply_element *e = &h->elems[i];
		int is_vertex = e == plan->e && plan->groups > 0;

		if (h->format != ASCII && job->mesh != NULL)
			ply_mesh_reserve(job->mesh, e, in);
		if (h->format == ASCII)
			st = ply_ascii_element(in, out, job, e,
			    is_vertex ? plan : NULL, &line);
		else if (is_vertex)
			st = ply_binary_vertices(in, out, job, plan, swap);
		else if (e->fixed)
			st = ply_copy_fixed(in, out, job, e);
		else
			st = ply_copy_lists(in, out, job, e, swap);
	}
	if (st == QR_OK)
		st = copy_rest(in, out, job);
	return st;
}

qr_status
qr_ply_process(struct qr_reader *in, struct qr_writer *out,
    struct qr_job *job)
{
	struct ply_header h;
	struct vertex_plan plan;
	qr_status st;

	if ((st = ply_parse_header(in, &h, job)) != QR_OK)
		goto done;
	if ((st = plan_vertices(&h, job->rot, &plan, &job->diag)) == QR_OK &&
	    job->mesh != NULL)
		st = ply_mesh_placeable(&h, &job->diag);
	if (st != QR_OK) {
		/*
		 * Exit status 3 is for valid input only: check the body in a
		 * collecting pass first, so a malformed file still gives 1.
		 */
		struct qr_job check = *job;

		if (st != QR_ERR_UNSUPPORTED)
			goto done;
		/* The vertex element is then checked as a plain element. */
		check.rot = NULL;
		check.mesh = NULL;
		memset(&plan, 0, sizeof(plan));
		in->start += h.length;
		if ((st = body(in, NULL, &check, &h, &plan)) != QR_OK)
			job->diag = check.diag;
		else
			st = QR_ERR_UNSUPPORTED;
		goto done;
	}
	if (job->rot != NULL)
		qr_writer_put(out, in->buf + in->start, h.length);
	if (job->mesh != NULL)
		ply_mesh_header(job->mesh, &h);
	in->start += h.length;
	st = body(in, out, job, &h, &plan);
done:
	ply_header_free(&h);
	return st;
}
