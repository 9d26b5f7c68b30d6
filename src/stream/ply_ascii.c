/*
 * ASCII PLY bodies: each record read as tokens and checked against its
 * properties' types, the vertex element's triples rotated as text
 * (textrot.c) or computed, and written back with every other byte of the
 * record as it was; faces handed to a preview's geometry and a
 * conversion's mesh.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "numtext.h"
#include "ply_internal.h"
#include "textrot.h"

struct ascii_token {
	const char	*p;
	size_t		 len;
};

/*
 * Scans the next token from *at in [.., end), counting newlines into
 * *lines.  Returns 1 with the token in *t, 0 if the buffer ends first
 * (read more and retry), or -1 if the input ends first.
 */
static int
next_token(const char **at, const char *end, int at_eof,
    struct ascii_token *t, uint64_t *lines)
{
	const char *p = *at;

	while (p < end && ply_is_space(*p)) {
		if (*p == '\n' || (*p == '\r' && (p + 1 == end || p[1] != '\n')))
			(*lines)++;
		p++;
	}
	if (p == end)
		return at_eof ? -1 : 0;
	t->p = p;
	while (p < end && !ply_is_space(*p))
		p++;
	if (p == end && !at_eof)
		return 0;
	t->len = (size_t)(p - t->p);
	*at = p;
	return 1;
}

/*
 * The token t quoted for a message in buf: 'TOKEN', or, since a message
 * is text that ends at a NUL byte, "'BEFORE' and a NUL byte" for a token
 * holding one.
 */
static const char *
quote_token(const struct ascii_token *t, char *buf, size_t size)
{
	const char *nul = memchr(t->p, '\0', t->len);

	if (nul == NULL)
		snprintf(buf, size, "'%.*s'", (int)t->len, t->p);
	else if (nul == t->p)
		snprintf(buf, size, "a NUL byte");
	else
		snprintf(buf, size, "'%.*s' and a NUL byte",
		    (int)(nul - t->p), t->p);
	return buf;
}

/* Whether exact rotations of this kind move tokens without computing. */
static int
rot_is_textual(const struct qr_rotation *rot, enum qr_vector_kind kind)
{
	return rot->is_permutation && (kind == QR_DIRECTIONS ||
	    (rot->t[0] == 0 && rot->t[1] == 0 && rot->t[2] == 0));
}

/* Writes v, known to fit, as a decimal of type t; returns its length. */
static size_t
format_as(double v, enum ply_type t, int digits, char *buf)
{
	if (t == T_FLOAT64)
		return qr_num_format_f64(v, digits, buf);
	if (t == T_FLOAT32)
		return qr_num_format_f32((float)v, digits, buf);
	return (size_t)snprintf(buf, QR_NUM_MAX, "%.0f", v + 0.0);
}

/* Checks that an ascii token is a number fit for type t. */
static int
ascii_value(const struct ascii_token *t, enum ply_type type,
    struct qr_num *num)
{
	if (!qr_token_fits(t->p, t->len) ||
	    !qr_num_scan(t->p, t->p + t->len, type != T_FLOAT32, num) ||
	    num->length != t->len)
		return 0;
	if (ply_is_integer(type)) {
		double lo, hi;

		ply_int_range(type, &lo, &hi);
		if (!num->finite || num->value != nearbyint(num->value) ||
		    num->value < lo || num->value > hi)
			return 0;
	}
	return 1;
}

/* QR_ERR_UNSUPPORTED for a rotated value that its property cannot hold. */
static int
does_not_fit(struct qr_job *job, uint64_t line, qr_status *status)
{
	*status = qr_diag_set(&job->diag, QR_ERR_UNSUPPORTED, line, "a rotated "
	    "coordinate does not fit its type");
	return -1;
}

/*
 * The count entries of list property q of element e at *p (to faces when
 * it is e's face list and faces is not NULL).  Returns 1, 0 if the
 * buffer ended first, or -1 with job->diag set.
 */
static int
ascii_list(const struct ply_element *e, const struct ply_property *q,
    size_t count, const char **p, const char *end, int at_eof,
    uint64_t *lines, struct qr_geometry *faces, struct qr_mesh *mesh,
    struct qr_job *job, qr_status *status)
{
	struct ascii_token t;
	struct qr_num num;
	char quoted[160];
	size_t k;
	int got;

	if (faces != NULL)
		qr_geometry_face_begin(faces);
	if (mesh != NULL)
		qr_mesh_face_begin(mesh);
	for (k = 0; k < count; k++) {
		if ((got = next_token(p, end, at_eof, &t, lines)) != 1) {
			if (got == 0)
				return 0;
			*status = qr_diag_set(&job->diag, QR_ERR_PARSE, *lines,
			    "file ends inside element '%s'", e->name);
			return -1;
		}
		if (!ascii_value(&t, q->type, &num)) {
			*status = qr_diag_set(&job->diag, QR_ERR_PARSE, *lines,
			    "%s is not a %s", quote_token(&t, quoted,
			    sizeof(quoted)), ply_types[q->type].name);
			return -1;
		}
		if (faces != NULL)
			qr_geometry_face(faces, ply_vertex_index(num.value));
		if (mesh != NULL)
			qr_mesh_face_corner(mesh, ply_vertex_index(num.value),
			    -1, -1);
	}
	if (faces != NULL)
		qr_geometry_face_end(faces);
	if (mesh != NULL)
		qr_mesh_face_end(mesh);
	return 1;
}

/*
 * Rotates vertex group g (its three tokens in vec) into rotated, or, in a
 * collecting pass, adds its position to the bounds.  Returns 0, or -1
 * with job->diag set.
 */
static int
ascii_group(const struct ply_element *e, const struct vertex_plan *plan,
    int g, const char *record, const struct qr_text_vec *vec,
    struct qr_text_out *rotated, uint64_t lines, struct qr_job *job,
    qr_status *status)
{
	int j, exact;

	if (job->rot == NULL) {
		double v[3] = { vec->num[0].value, vec->num[1].value,
		    vec->num[2].value };

		if (plan->kind[g] == QR_POINTS)
			qr_job_position(job, v);
		if (job->tap != NULL) {
			enum ply_type t[3];
			const void *at[3];
			float f32[3];

			for (j = 0; j < 3; j++) {
				t[j] = e->props[plan->idx[g][j]].type;
				at[j] = vec->tok[j];
				f32[j] = vec->num[j].value_f32;
			}
			ply_tap_group(job, record, plan->kind[g], t, v, f32, at,
			    vec->len);
		}
		return 0;
	}
	if (plan->integer[g] && !rot_is_textual(job->rot, plan->kind[g])) {
		/* Shifted integers: computed exactly. */
		double v[3];
		enum ply_type t[3];

		for (j = 0; j < 3; j++) {
			v[j] = vec->num[j].value;
			t[j] = e->props[plan->idx[g][j]].type;
		}
		if (!ply_rotate_values(job->rot, plan, g, v, t))
			return does_not_fit(job, lines, status);
		for (j = 0; j < 3; j++) {
			char *b = rotated->buf[j];

			rotated->len[j] = format_as(v[j], t[j], job->digits, b);
			rotated->ptr[j] = b;
		}
		return 0;
	}
	exact = qr_text_rotate(job->rot, plan->kind[g],
	    plan->widest[g] == T_FLOAT64 ? QR_TEXT_F64 : QR_TEXT_F32,
	    job->digits, vec, rotated);
	/*
	 * Computed in the widest type of the three; each is written in its
	 * own property's type, and must fit.
	 */
	for (j = 0; j < 3 && exact >= 0; j++) {
		enum ply_type t = e->props[plan->idx[g][j]].type;

		if (!rotated->computed[j])
			continue;
		if (!ply_fits(rotated->value[j], t))
			exact = -1;
		else if (t != plan->widest[g])
			rotated->len[j] = format_as(rotated->value[j], t,
			    job->digits, rotated->buf[j]);
	}
	if (exact < 0)
		return does_not_fit(job, lines, status);
	job->exact += (uint64_t)exact;
	/* An integer property: a negated unsigned or minimum value. */
	for (j = 0; j < 3 && plan->integer[g]; j++) {
		struct qr_num check;
		struct ascii_token r = { rotated->ptr[j], rotated->len[j] };

		if (!ascii_value(&r, e->props[plan->idx[g][j]].type, &check))
			return does_not_fit(job, lines, status);
	}
	return 0;
}

/*
 * Writes the record [start, end) with each vertex token (toks[prop_tok[i]]
 * for property i) replaced by its rotated text, in order.
 */
static void
ascii_write(const struct ply_element *e, const struct vertex_plan *plan,
    const int *prop_tok, const struct ascii_token *toks,
    const struct qr_text_out *rotated, const char *start, const char *end,
    struct qr_writer *out)
{
	const char *from = start;
	size_t i;
	int g, j;

	for (i = 0; i < e->nprops; i++)
		for (g = 0; g < plan->groups; g++)
			for (j = 0; j < 3; j++) {
				const struct ascii_token *t;

				if (plan->idx[g][j] != (int)i)
					continue;
				t = &toks[prop_tok[i]];
				qr_writer_put(out, from, (size_t)(t->p - from));
				qr_writer_put(out, rotated[g].ptr[j],
				    rotated[g].len[j]);
				from = t->p + t->len;
			}
	qr_writer_put(out, from, (size_t)(end - from));
}

/*
 * Processes one ascii record at *at.  Returns 1 when done, 0 if the buffer
 * ended first (the caller reads more and retries), or -1 with job->diag set.
 */
static int
ascii_record(const struct ply_element *e, const struct vertex_plan *plan,
    const char **at, const char *end, int at_eof, uint64_t *line,
    struct qr_writer *out, struct qr_job *job, qr_status *status)
{
	const char *start = *at, *p = *at;
	struct ascii_token toks[64];
	struct qr_num nums[64];
	char quoted[160];
	size_t i, ntok = 0;
	uint64_t lines = *line;
	int g, j, got, rotate = plan != NULL && plan->e == e;
	int prop_tok[64];
	struct qr_geometry *faces = job->geometry != NULL && e->faces >= 0 ?
	    job->geometry : NULL;

	if (rotate && e->nprops > 64) {
		*status = qr_diag_set(&job->diag, QR_ERR_UNSUPPORTED, *line,
		    "vertex element with more than 64 properties");
		return -1;
	}

	/* Tokens of scalar properties are kept for the vertex element. */
	for (i = 0; i < e->nprops; i++) {
		const struct ply_property *q = &e->props[i];
		struct ascii_token t;
		struct qr_num num;
		double count = 1;

		if ((got = next_token(&p, end, at_eof, &t, &lines)) != 1) {
			if (got == 0)
				return 0;
			*status = qr_diag_set(&job->diag, QR_ERR_PARSE, lines,
			    "file ends inside element '%s'", e->name);
			return -1;
		}
		if (q->is_list) {
			if (!ascii_value(&t, q->count_type, &num) ||
			    num.value < 0) {
				*status = qr_diag_set(&job->diag,
				    QR_ERR_PARSE, lines, "bad list count %s "
				    "in element '%s'", quote_token(&t, quoted,
				    sizeof(quoted)), e->name);
				return -1;
			}
			count = num.value;
			got = ascii_list(e, q, (size_t)count, &p, end, at_eof,
			    &lines, (int)i == e->faces ? faces : NULL,
			    (int)i == e->faces ? job->mesh : NULL, job,
			    status);
			if (got != 1)
				return got;
			prop_tok[i < 64 ? i : 63] = -1;
			continue;
		}
		if (!ascii_value(&t, q->type, &num)) {
			*status = qr_diag_set(&job->diag, QR_ERR_PARSE, lines,
			    "%s is not a %s", quote_token(&t, quoted,
			    sizeof(quoted)), ply_types[q->type].name);
			return -1;
		}
		if (rotate && i < 64) {
			toks[ntok] = t;
			nums[ntok] = num;
			prop_tok[i] = (int)ntok++;
		}
	}
	if (rotate) {
		struct qr_text_out rotated[2];
		struct qr_text_vec vec[2];

		for (g = 0; g < plan->groups; g++) {
			for (j = 0; j < 3; j++) {
				int ti = prop_tok[plan->idx[g][j]];

				vec[g].tok[j] = toks[ti].p;
				vec[g].len[j] = toks[ti].len;
				vec[g].num[j] = nums[ti];
				if (!nums[ti].finite) {
					*status = qr_diag_set(&job->diag,
					    QR_ERR_PARSE, lines, "vertex %s "
					    "'%.*s' is not finite",
					    e->props[plan->idx[g][j]].name,
					    (int)toks[ti].len, toks[ti].p);
					return -1;
				}
			}
			if (ascii_group(e, plan, g, start, &vec[g], &rotated[g],
			    lines, job, status) < 0)
				return -1;
		}
		if (job->mesh != NULL) {
			double val[12] = { 0 };
			int idx[12];

			ply_mesh_slots(e, idx);
			/* A float property's value is its float. */
			for (j = 0; j < 12; j++)
				if (idx[j] >= 0)
					val[j] = e->props[idx[j]].type ==
					    T_FLOAT32 ? (double)
					    nums[prop_tok[idx[j]]].value_f32 :
					    nums[prop_tok[idx[j]]].value;
			ply_mesh_vertex(job->mesh, e, val);
		}
		if (job->rot != NULL) {
			ascii_write(e, plan, prop_tok, toks, rotated, start, p,
			    out);
			job->points += plan->kind[0] == QR_POINTS;
			job->directions += plan->groups == 2 ||
			    plan->kind[0] == QR_DIRECTIONS;
		}
	} else if (job->rot != NULL) {
		qr_writer_put(out, start, (size_t)(p - start));
	}
	*at = p;
	*line = lines;
	return 1;
}

qr_status
ply_ascii_element(struct qr_reader *in, struct qr_writer *out,
    struct qr_job *job, const struct ply_element *e,
    const struct vertex_plan *plan, uint64_t *line)
{
	uint64_t left = e->nprops == 0 ? 0 : e->count;
	uint64_t record_max = qr_limit_get(job->limits, QR_LIMIT_PLY_RECORD);
	struct qr_geometry_mark mark;
	struct qr_mesh_mark mesh_mark;
	qr_status st = QR_OK;

	/* An element without properties has empty records: nothing to read. */
	while (left > 0) {
		size_t have = qr_reader_fill(in, BLOCK, &st);
		const char *p = in->buf + in->start, *end = p + have;
		int r = 1;

		if (st != QR_OK)
			return qr_diag_set(&job->diag, st, 0, "read failed");
		/* A record read again from its start adds its face once. */
		if (job->geometry != NULL)
			qr_geometry_save(job->geometry, &mark);
		if (job->mesh != NULL)
			qr_mesh_save(job->mesh, &mesh_mark);
		while (left > 0 && (r = ascii_record(e, plan, &p, end, in->eof,
		    line, out, job, &st)) == 1) {
			left--;
			if (job->geometry != NULL)
				qr_geometry_save(job->geometry, &mark);
			if (job->mesh != NULL)
				qr_mesh_save(job->mesh, &mesh_mark);
		}
		if (r == 0 && job->geometry != NULL)
			qr_geometry_rewind(job->geometry, &mark);
		if (r == 0 && job->mesh != NULL)
			qr_mesh_rewind(job->mesh, &mesh_mark);
		if (r < 0)
			return st;
		if (r == 0 && p == in->buf + in->start) {
			/* One record fills the buffer: read more of it. */
			if (have >= record_max)
				return ply_record_too_long(job, in, *line,
				    record_max);
			qr_reader_fill(in, have * 2, &st);
			continue;
		}
		in->start = (size_t)(p - in->buf);
	}
	return QR_OK;
}
