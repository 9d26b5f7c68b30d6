/*
 * Wavefront OBJ as a stream edit.
 *
 * Only the x y z of "v" statements (points) and of "vn" statements
 * (directions) change; their bytes are replaced in place and every other
 * byte of the file, whitespace and line endings included, is copied as it
 * came.  A "v" statement's optional w and vertex colour stay as written.
 * The input is read in blocks, so memory stays flat however long the file:
 * only a line that does not fit in a block makes the buffer grow.
 */
#include <pthread.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "format.h"
#include "numtext.h"
#include "textrot.h"

#define BLOCK		(4u << 20)

enum statement {
	OTHER,
	VERTEX,		/* v */
	NORMAL,		/* vn */
	LIBRARY		/* mtllib */
};

/* What each byte is to the tokenizer. */
enum byte_class {
	TOKEN,		/* part of a number or a word */
	BLANK,		/* space, tab, CR, form feed, vertical tab */
	NEWLINE,
	BACKSLASH	/* a continuation if a line end follows */
};

static const unsigned char byte_class[256] = {
	['\t'] = BLANK, ['\v'] = BLANK, ['\f'] = BLANK, ['\r'] = BLANK,
	[' '] = BLANK, ['\n'] = NEWLINE, ['\\'] = BACKSLASH
};

static enum byte_class
class_of(char c)
{
	return (enum byte_class)byte_class[(unsigned char)c];
}

static int
is_blank(char c)
{
	return class_of(c) == BLANK;
}

/* Whether p (a backslash) starts a continuation: "\\\n" or "\\\r\n". */
static int
is_continuation(const char *p, const char *end)
{
	return p + 1 < end && (p[1] == '\n' || (p[1] == '\r' && p + 2 < end &&
	    p[2] == '\n'));
}

/*
 * Skips blanks and backslash-newline continuations from p; returns the
 * first byte of the next token, or end.  Each continuation counts a line.
 */
static const char *
skip_space(const char *p, const char *end, uint64_t *lines)
{
	for (;;) {
		while (p < end && class_of(*p) == BLANK)
			p++;
		if (p < end && *p == '\\' && is_continuation(p, end)) {
			p += p[1] == '\n' ? 2 : 3;
			(*lines)++;
			continue;
		}
		return p;
	}
}

/* The end of the token at p: a blank, a line end or a continuation. */
static const char *
token_end(const char *p, const char *end)
{
	for (;;) {
		while (p < end && class_of(*p) == TOKEN)
			p++;
		if (p < end && *p == '\\' && !is_continuation(p, end)) {
			p++;
			continue;
		}
		return p;
	}
}

/* The kind of statement that starts at line, which holds at least 3 bytes or ends. */
static enum statement
classify(const char *line, const char *end)
{
	uint64_t lines;
	/* A statement may start after blanks and continuations. */
	const char *p = skip_space(line, end, &lines);

	if (p < end && *p == 'v') {
		p++;
		if (p < end && *p == 'n')
			return p + 1 < end && (is_blank(p[1]) || p[1] == '\\') ?
			    NORMAL : OTHER;
		if (p < end && (is_blank(*p) || *p == '\\'))
			return VERTEX;
	}
	if (end - p > 6 && memcmp(p, "mtllib", 6) == 0 &&
	    (is_blank(p[6]) || p[6] == '\\'))
		return LIBRARY;
	return OTHER;
}

/*
 * Finds the end of the statement at p: past its newline, and past the
 * newlines of backslash continuations, which *lines counts.  Returns NULL
 * if the buffer ends first (and the input does not).
 */
static const char *
statement_end_counting(const char *p, const char *end, int at_eof,
    uint64_t *lines)
{
	*lines = 0;
	for (;;) {
		const char *nl = memchr(p, '\n', (size_t)(end - p));

		if (nl == NULL)
			return at_eof ? end : NULL;
		(*lines)++;
		if (!((nl > p && nl[-1] == '\\') ||
		    (nl - 1 > p && nl[-1] == '\r' && nl[-2] == '\\')))
			return nl + 1;
		p = nl + 1;
	}
}

/* The same, for callers that need no count. */
static const char *
statement_end(const char *p, const char *end, int at_eof)
{
	uint64_t lines;

	return statement_end_counting(p, end, at_eof, &lines);
}

/*
 * Hands the vector of a v or vn statement at line to the job's tap: double
 * where a token has more than 9 significant digits, else float32, as the
 * rotating pass takes it.
 */
static void
tap_statement(const char *line, enum statement kind,
    const struct qr_text_vec *vec, struct qr_job *job)
{
	int wide = vec->num[0].digits > 9 || vec->num[1].digits > 9 ||
	    vec->num[2].digits > 9, i;
	enum qr_tap_type type[3];
	double value[3];
	float f32[3];
	const void *at[3];

	for (i = 0; i < 3; i++) {
		type[i] = wide ? QR_TAP_F64 : QR_TAP_F32;
		value[i] = vec->num[i].value;
		f32[i] = vec->num[i].value_f32;
		at[i] = vec->tok[i];
	}
	qr_job_tap(job, line, kind == VERTEX ? QR_POINTS : QR_DIRECTIONS,
	    type, value, f32, at, vec->len);
}

/*
 * For a collecting pass with a mesh sink: hands the v or vn statement
 * whose three numbers are vec to the mesh, with a v statement's colour
 * (three more numbers from p on).  A fourth number alone is the weight w,
 * which no other format holds: it is counted.
 */
static qr_status
mesh_vector(const char *p, const char *end, enum statement kind,
    uint64_t line_no, const struct qr_text_vec *vec, struct qr_job *job)
{
	double v[3] = { vec->num[0].value, vec->num[1].value,
	    vec->num[2].value };
	float rgba[4] = { 0, 0, 0, 1 };
	struct qr_num extra;
	uint64_t lines = 0;
	const char *stop;
	int i, n = 0;

	/* A vector of long tokens is read in double (see vector_statement),
	 * any other as float32, but for a value beyond float's range: the
	 * mesh holds each exactly. */
	if (vec->num[0].has_double || vec->num[1].has_double ||
	    vec->num[2].has_double)
		qr_mesh_widen(job->mesh, 1);
	if (kind == NORMAL) {
		qr_mesh_normal(job->mesh, v);
		return QR_OK;
	}
	qr_mesh_position(job->mesh, v);
	for (;; n++) {
		p = skip_space(p, end, &lines);
		if ((stop = token_end(p, end)) == p || *p == '#')
			break;
		if (!qr_num_scan(p, stop, 0, &extra) ||
		    extra.length != (size_t)(stop - p) || !extra.finite)
			return qr_diag_set(&job->diag, QR_ERR_PARSE,
			    line_no + lines, "'%.*s' is not a number",
			    (int)(stop - p), p);
		if (n < 3)
			rgba[n] = extra.value_f32;
		p = stop;
	}
	if (n == 3) {
		for (i = 0; i < 3; i++)
			if (!(rgba[i] >= 0 && rgba[i] <= 1))
				return qr_diag_set(&job->diag, QR_ERR_PARSE,
				    line_no, "a vertex colour component %g is "
				    "outside [0, 1]", (double)rgba[i]);
		if (job->mesh->colors.count + 1 < job->mesh->positions.count)
			return qr_diag_set(&job->diag, QR_ERR_UNSUPPORTED,
			    line_no, "this vertex has a colour and an earlier "
			    "one has none");
		qr_mesh_color(job->mesh, rgba);
	} else if (job->mesh->colors.count > 0) {
		return qr_diag_set(&job->diag, QR_ERR_UNSUPPORTED, line_no,
		    "this vertex has no colour and an earlier one has");
	} else if (n > 0) {
		job->mesh->extra.weights++;
	}
	return QR_OK;
}

/*
 * Rotates (or, collecting, measures) the v or vn statement in
 * [line, end), writing it to out.  line_no is its first line.
 */
static qr_status
vector_statement(const char *line, const char *end, enum statement kind,
    uint64_t line_no, struct qr_buf *out, struct qr_job *job)
{
	static const char *const names[] = { "", "v", "vn" };
	struct qr_text_vec vec;
	struct qr_text_out rotated;
	const char *p = line, *stop;
	uint64_t lines = 0;
	int i, exact;

	p = skip_space(p, end, &lines);
	p += kind == VERTEX ? 1 : 2;
	for (i = 0; i < 3; i++) {
		p = skip_space(p, end, &lines);
		stop = token_end(p, end);
		if (stop == p)
			return qr_diag_set(&job->diag, QR_ERR_PARSE,
			    line_no + lines, "'%s' needs three coordinates, "
			    "found %d", names[kind], i);
		if (!qr_token_fits(p, (size_t)(stop - p)))
			return qr_diag_set(&job->diag, QR_ERR_PARSE,
			    line_no + lines, "a coordinate of %zu characters "
			    "is too long", (size_t)(stop - p));
		if (!qr_num_scan(p, stop, job->mesh == NULL && job->rot == NULL,
		    &vec.num[i]) ||
		    vec.num[i].length != (size_t)(stop - p))
			return qr_diag_set(&job->diag, QR_ERR_PARSE,
			    line_no + lines, "'%.*s' is not a number",
			    (int)(stop - p), p);
		if (!vec.num[i].finite)
			return qr_diag_set(&job->diag, QR_ERR_PARSE,
			    line_no + lines, "coordinate '%.*s' is not finite",
			    (int)(stop - p), p);
		vec.tok[i] = p;
		vec.len[i] = (size_t)(stop - p);
		p = stop;
	}
	/* A vertex with a long token is rotated in double: read all three so. */
	if (vec.num[0].digits > 9 || vec.num[1].digits > 9 ||
	    vec.num[2].digits > 9)
		for (i = 0; i < 3; i++)
			if (!vec.num[i].has_double)
				qr_num_scan(vec.tok[i], vec.tok[i] + vec.len[i], 1,
				    &vec.num[i]);
	if (job->rot == NULL) {
		/* A conversion turns its mesh, and measures nothing here. */
		if (kind == VERTEX && job->mesh == NULL) {
			double pos[3] = { vec.num[0].value, vec.num[1].value,
			    vec.num[2].value };

			qr_job_position(job, pos);
		}
		if (job->tap != NULL)
			tap_statement(line, kind, &vec, job);
		if (job->mesh != NULL)
			return mesh_vector(p, end, kind, line_no, &vec, job);
		return QR_OK;
	}
	exact = qr_text_rotate(job->rot, kind == VERTEX ? QR_POINTS :
	    QR_DIRECTIONS, QR_TEXT_BY_DIGITS, job->digits, &vec, &rotated);
	if (exact < 0)
		return qr_diag_set(&job->diag, QR_ERR_UNSUPPORTED, line_no,
		    "a rotated coordinate overflows a double");
	job->exact += (uint64_t)exact;
	if (kind == VERTEX)
		job->points++;
	else
		job->directions++;
	/* The statement as written, with the three numbers replaced. */
	{
		size_t most = (size_t)(end - line) + 3 * sizeof(rotated.buf[0]);
		char *w = qr_buf_reserve(out, most), *start = w;

		if (w == NULL)
			return qr_diag_set(&job->diag, QR_ERR_NOMEM, line_no,
			    "out of memory");
		p = line;
		for (i = 0; i < 3; i++) {
			memcpy(w, p, (size_t)(vec.tok[i] - p));
			w += vec.tok[i] - p;
			memcpy(w, rotated.ptr[i], rotated.len[i]);
			w += rotated.len[i];
			p = vec.tok[i] + vec.len[i];
		}
		memcpy(w, p, (size_t)(end - p));
		w += end - p;
		out->len += (size_t)(w - start);
	}
	return QR_OK;
}

/*
 * Adds the file names of the mtllib statement [p, end) to libs, each
 * ending in a NUL byte.
 */
static void
library_statement(const char *p, const char *end, struct qr_buf *libs)
{
	uint64_t lines = 0;
	const char *stop;

	p = skip_space(p, end, &lines) + 6;
	for (;;) {
		p = skip_space(p, end, &lines);
		if ((stop = token_end(p, end)) == p)
			return;
		qr_buf_put(libs, p, (size_t)(stop - p));
		qr_buf_put(libs, "", 1);
		p = stop;
	}
}

/*
 * The vertex index that the OBJ reference at [p, stop) names, 0-based:
 * the number before any '/', counted from 1, or back from the vertices
 * read so far when negative; -1 for a reference that names none.
 */
static int64_t
vertex_reference(const char *p, const char *stop, size_t vertices)
{
	int64_t v = 0;
	int negative = p < stop && *p == '-', digits = 0;

	if (negative || (p < stop && *p == '+'))
		p++;
	for (; p < stop && *p >= '0' && *p <= '9' && v < INT64_MAX / 16;
	    p++, digits++)
		v = v * 10 + (*p - '0');
	if (digits == 0 || v == 0 || (p < stop && *p != '/'))
		return -1;
	return negative ? (int64_t)vertices - v : v - 1;
}

/*
 * For a collecting pass with a geometry sink: adds the face (f), line (l)
 * or points (p) of the statement [p, end) to it; other statements, and
 * references that name no vertex, are left out.  Faces are fanned into
 * triangles, lines split into segments.
 */
static void
geometry_statement(const char *p, const char *end, struct qr_geometry *g)
{
	uint64_t lines = 0;
	const char *stop;
	char kind;
	int64_t prev = -1;
	size_t n = 0;

	p = skip_space(p, end, &lines);
	if (p + 1 >= end || (*p != 'f' && *p != 'l' && *p != 'p') ||
	    !(is_blank(p[1]) || p[1] == '\\'))
		return;
	kind = *p++;
	if (kind == 'f')
		qr_geometry_face_begin(g);
	for (;; n++) {
		int64_t v;

		p = skip_space(p, end, &lines);
		/* A comment may end the statement. */
		if ((stop = token_end(p, end)) == p || *p == '#')
			break;
		v = vertex_reference(p, stop, qr_geometry_vertices(g));
		if (kind == 'f')
			qr_geometry_face(g, v);
		else if (kind == 'p')
			qr_geometry_point(g, v);
		else if (n > 0)
			qr_geometry_line(g, prev, v);
		prev = v;
		p = stop;
	}
	if (kind == 'f')
		qr_geometry_face_end(g);
}

/*
 * One part of a face corner reference at *p (before stop): a 1-based
 * index, or a negative one counting back from count, made 0-based; -1 if
 * the part is empty.  Moves *p past the part and its '/'.  Returns 0 for
 * a part that is not a whole number.
 */
static int
corner_part(const char **p, const char *stop, size_t count, int64_t *out)
{
	const char *q = *p;
	int negative = q < stop && *q == '-', digits = 0;
	int64_t v = 0;

	if (negative || (q < stop && *q == '+'))
		q++;
	for (; q < stop && *q >= '0' && *q <= '9'; q++, digits++)
		if (v < INT64_MAX / 16)
			v = v * 10 + (*q - '0');
	if (q < stop && *q != '/')
		return 0;
	if (digits == 0) {
		if (q != *p)
			return 0;
		*out = -1;
	} else if (v == 0) {
		return 0;
	} else {
		/* Out of range stays out of range, for qr_mesh_finish(). */
		*out = negative ? (v <= (int64_t)count ?
		    (int64_t)count - v : INT64_MAX) : v - 1;
	}
	*p = q < stop ? q + 1 : q;
	return 1;
}

/*
 * For a collecting pass with a mesh sink: the statement [p, end) at
 * line_no other than v, vn and mtllib.  vt and f go to the mesh; groups,
 * materials, smoothing groups, lines, points and statements of other
 * kinds are counted for the loss report.
 */
static qr_status
mesh_statement(const char *p, const char *end, uint64_t line_no,
    struct qr_job *job)
{
	struct qr_mesh *m = job->mesh;
	uint64_t lines = 0;
	const char *stop, *word;
	size_t len;

	p = skip_space(p, end, &lines);
	word = p;
	stop = token_end(p, end);
	len = (size_t)(stop - word);
	if (len == 0 || *word == '#')
		return QR_OK;
	if (len == 2 && memcmp(word, "vt", 2) == 0) {
		double uv[2] = { 0, 0 };
		const char *tok[2] = { NULL, NULL }, *tok_end[2] = { NULL, NULL };
		struct qr_num num;
		int i, wide = 0;

		p = stop;
		for (i = 0; i < 3; i++) {
			p = skip_space(p, end, &lines);
			if ((stop = token_end(p, end)) == p || *p == '#')
				break;
			if (!qr_num_scan(p, stop, 0, &num) ||
			    num.length != (size_t)(stop - p) || !num.finite)
				return qr_diag_set(&job->diag, QR_ERR_PARSE,
				    line_no + lines, "'%.*s' is not a number",
				    (int)(stop - p), p);
			if (i < 2) {
				uv[i] = num.value;
				tok[i] = p;
				tok_end[i] = stop;
			}
			wide |= num.has_double;
			p = stop;
		}
		if (i == 0)
			return qr_diag_set(&job->diag, QR_ERR_PARSE,
			    line_no, "'vt' needs a texture coordinate");
		/* As a v: a long token makes the whole vector double (and a
		 * value beyond float's range is one). */
		for (i = 0; i < 2 && wide; i++)
			if (tok[i] != NULL &&
			    qr_num_scan(tok[i], tok_end[i], 1, &num))
				uv[i] = num.value;
		if (wide)
			qr_mesh_widen(m, 1);
		qr_mesh_texcoord(m, uv);
		return QR_OK;
	}
	if (len == 1 && *word == 'f') {
		p = stop;
		qr_mesh_face_begin(m);
		for (;;) {
			int64_t v, t = -1, n = -1;
			const char *q;

			p = skip_space(p, end, &lines);
			if ((stop = token_end(p, end)) == p || *p == '#')
				break;
			q = p;
			if (!corner_part(&q, stop, qr_mesh_vertices(m), &v) ||
			    v == -1 || (q < stop && !corner_part(&q, stop,
			    m->texcoords.count, &t)) || (q < stop &&
			    !corner_part(&q, stop, m->normals.count, &n)) ||
			    q != stop)
				return qr_diag_set(&job->diag, QR_ERR_PARSE,
				    line_no + lines, "'%.*s' is not a face "
				    "corner (v, v/vt, v//vn or v/vt/vn)",
				    (int)(stop - p), p);
			qr_mesh_face_corner(m, v, t, n);
			/* A '-' in a corner starts a negative index. */
			m->relative |= memchr(p, '-', (size_t)(stop - p)) !=
			    NULL;
			p = stop;
		}
		qr_mesh_face_end(m);
		return QR_OK;
	}
	if (len == 1 && (*word == 'o' || *word == 'g'))
		m->extra.groups++;
	else if (len == 6 && memcmp(word, "usemtl", 6) == 0)
		m->extra.materials++;
	else if (len == 1 && *word == 's')
		m->extra.smoothing++;
	else if (len == 1 && *word == 'l')
		m->extra.lines++;
	else if (len == 1 && *word == 'p')
		m->extra.point_statements++;
	else
		m->extra.other_statements++;
	return QR_OK;
}

/* Counts the newlines in [p, end). */
static uint64_t
count_lines(const char *p, const char *end)
{
	uint64_t n = 0;

	while ((p = memchr(p, '\n', (size_t)(end - p))) != NULL) {
		n++;
		p++;
	}
	return n;
}

/*
 * A run of whole statements, processed by one thread into its own output
 * buffer.  Line numbers in its diagnostic count from the run's start.
 */
struct run {
	const char	*p, *end;
	struct qr_job	 job;		/* a copy: its counters and bounds */
	struct qr_buf	 out;
	uint64_t	 lines;		/* newlines in the run */
	qr_status	 status;
};

/* Processes the complete statements of r (the last one ends at r->end). */
static void *
process_run(void *arg)
{
	struct run *r = arg;
	const char *p = r->p;

	r->status = QR_OK;
	r->lines = 0;
	while (p < r->end) {
		enum statement kind = classify(p, r->end);
		uint64_t lines;
		const char *next = statement_end_counting(p, r->end, 1, &lines);

		if (kind == OTHER) {
			/* Copy runs of other statements in one piece. */
			const char *q = next;

			r->lines += lines;
			/* A geometry or mesh sink sees each statement. */
			if (r->job.geometry != NULL)
				geometry_statement(p, next, r->job.geometry);
			if (r->job.mesh != NULL && (r->status =
			    mesh_statement(p, next, r->lines - lines + 1,
			    &r->job)) != QR_OK)
				return NULL;
			while (r->job.geometry == NULL &&
			    r->job.mesh == NULL && q < r->end &&
			    classify(q, r->end) == OTHER) {
				q = statement_end_counting(q, r->end, 1,
				    &lines);
				r->lines += lines;
			}
			if (r->job.rot != NULL)
				qr_buf_put(&r->out, p, (size_t)(q - p));
			p = q;
			continue;
		}
		if (kind == LIBRARY) {
			if (r->job.mesh != NULL)
				r->job.mesh->extra.materials++;
			if (r->job.rot != NULL) {
				library_statement(p, next, &r->job.libs);
				qr_buf_put(&r->out, p, (size_t)(next - p));
			}
			r->lines += lines;
			p = next;
			continue;
		}
		r->status = vector_statement(p, next, kind, r->lines + 1,
		    &r->out, &r->job);
		if (r->status != QR_OK)
			return NULL;
		r->lines += lines;
		p = next;
	}
	if (r->out.failed)
		r->status = qr_diag_set(&r->job.diag, QR_ERR_NOMEM, 0,
		    "out of memory");
	return NULL;
}

/*
 * The end of the last complete statement in [p, end), or NULL if none
 * ends there: a newline not continued by a backslash.
 */
static const char *
last_statement_end(const char *p, const char *end)
{
	const char *q = end;

	while (q > p) {
		const char *nl = memrchr(p, '\n', (size_t)(q - p));

		if (nl == NULL)
			return NULL;
		if (!((nl > p && nl[-1] == '\\') ||
		    (nl - 1 > p && nl[-1] == '\r' && nl[-2] == '\\')))
			return nl + 1;
		q = nl;
	}
	return NULL;
}

/* Below this a block is not worth a second thread (job->obj_split_min). */
#define SPLIT_MIN	(256u << 10)

/* What process_block() keeps from block to block. */
struct block_state {
	struct qr_buf	 bufs[2];	/* the runs' output buffers */
	struct qr_mesh	 part;		/* the second run's mesh */
};

/*
 * After two runs, the first into job's mesh: appends what the second read
 * into its part, or, where the part cannot follow (see qr_mesh_append())
 * or the second run failed on its own, reads the second run again, in
 * order, into job's mesh, so that what it reports is what one pass gives.
 */
static void
join_mesh(struct run *second, struct qr_job *job)
{
	struct qr_mesh *part = second->job.mesh;

	if (second->status != QR_OK || !qr_mesh_append(job->mesh, part)) {
		second->job.mesh = job->mesh;
		memset(&second->job.diag, 0, sizeof(second->job.diag));
		process_run(second);
	}
	qr_mesh_empty(part);
}

/*
 * Processes the whole statements [p, end) starting at line line_no,
 * split in two halves on two threads when large enough, and writes the
 * output in order.
 */
static qr_status
process_block(const char *p, const char *end, uint64_t *line_no,
    struct qr_writer *out, struct qr_job *job, struct block_state *keep)
{
	struct qr_buf *bufs = keep->bufs;
	struct run runs[2];
	pthread_t thread;
	const char *mid = NULL;
	int n = 1, i, threaded = 0;
	qr_status st = QR_OK;

	if ((size_t)(end - p) >= (job->obj_split_min > 0 ?
	    job->obj_split_min : SPLIT_MIN))
		mid = last_statement_end(p, p + (end - p) / 2);
	/* A geometry sink counts vertices in order, a tap sees them in
	 * order: one thread.  A mesh takes the second half as a part. */
	if (mid != NULL && mid > p && mid < end && job->geometry == NULL &&
	    job->tap == NULL)
		n = 2;
	for (i = 0; i < n; i++) {
		memset(&runs[i], 0, sizeof(runs[i]));
		runs[i].p = i == 0 ? p : mid;
		runs[i].end = n == 2 && i == 0 ? mid : end;
		runs[i].job = *job;
		runs[i].job.points = runs[i].job.directions = 0;
		runs[i].job.exact = 0;
		memset(&runs[i].job.libs, 0, sizeof(runs[i].job.libs));
		qr_bounds_init(&runs[i].job.bounds);
		/* The buffers are kept from block to block. */
		runs[i].out = bufs[i];
		runs[i].out.len = 0;
	}
	if (n == 2 && job->mesh != NULL)
		runs[1].job.mesh = &keep->part;
	if (n == 2) {
		sigset_t all, saved;

		/* The helper thread takes no signal, so that a handler runs
		 * on this thread, which changes the list of temporary files
		 * only with those signals blocked (io.c). */
		sigfillset(&all);
		pthread_sigmask(SIG_BLOCK, &all, &saved);
		threaded = pthread_create(&thread, NULL, process_run,
		    &runs[1]) == 0;
		pthread_sigmask(SIG_SETMASK, &saved, NULL);
	}
	process_run(&runs[0]);
	if (n == 2) {
		if (threaded)
			pthread_join(thread, NULL);
		else
			process_run(&runs[1]);
		if (job->mesh != NULL && runs[0].status == QR_OK)
			join_mesh(&runs[1], job);
	}
	for (i = 0; i < n; i++) {
		if (runs[i].status != QR_OK && st == QR_OK) {
			job->diag = runs[i].job.diag;
			if (job->diag.line > 0)
				job->diag.line += *line_no - 1;
			st = runs[i].status;
		}
		if (st == QR_OK) {
			if (job->rot != NULL)
				qr_writer_put(out, runs[i].out.data,
				    runs[i].out.len);
			job->points += runs[i].job.points;
			job->directions += runs[i].job.directions;
			job->exact += runs[i].job.exact;
			qr_bounds_merge(&job->bounds, &runs[i].job.bounds);
			qr_buf_put(&job->libs, runs[i].job.libs.data,
			    runs[i].job.libs.len);
			*line_no += runs[i].lines;
		}
		qr_buf_free(&runs[i].job.libs);
		bufs[i] = runs[i].out;
	}
	return st;
}

/*
 * Refuses a NUL byte in [p, end), which starts at input offset offset:
 * OBJ is text, and binary data must not pass for it.
 */
static qr_status
check_text(const char *p, const char *end, uint64_t offset, struct qr_job *job)
{
	const char *nul = memchr(p, '\0', (size_t)(end - p));

	if (nul == NULL)
		return QR_OK;
	return qr_diag_offset(&job->diag, QR_ERR_PARSE, offset +
	    (uint64_t)(nul - p), "a NUL byte: binary data is not OBJ text");
}

static qr_status obj_stream(struct qr_reader *, struct qr_writer *,
    struct qr_job *, struct block_state *);

qr_status
qr_obj_process(struct qr_reader *in, struct qr_writer *out,
    struct qr_job *job)
{
	struct block_state keep;
	qr_status st;

	memset(&keep, 0, sizeof(keep));
	qr_mesh_init(&keep.part, 0);
	st = obj_stream(in, out, job, &keep);
	qr_buf_free(&keep.bufs[0]);
	qr_buf_free(&keep.bufs[1]);
	qr_mesh_free(&keep.part);
	return st;
}

/* The body of qr_obj_process, with its buffers made. */
static qr_status
obj_stream(struct qr_reader *in, struct qr_writer *out, struct qr_job *job,
    struct block_state *keep)
{
	uint64_t line_no = 1;
	/* The longest v or vn statement held in memory (others stream). */
	uint64_t statement_max = qr_limit_get(job->limits,
	    QR_LIMIT_OBJ_STATEMENT);
	int copying = 0;	/* inside a long statement being copied */
	qr_status st;

	/* A UTF-8 byte order mark is kept, and is not part of a statement. */
	if (qr_reader_fill(in, 3, &st) >= 3 && in->offset + in->start == 0 &&
	    memcmp(in->buf + in->start, "\xef\xbb\xbf", 3) == 0) {
		if (job->rot != NULL)
			qr_writer_put(out, in->buf + in->start, 3);
		in->start += 3;
	}
	for (;;) {
		size_t have = qr_reader_fill(in, BLOCK, &st);
		const char *p = in->buf + in->start, *end = p + have, *stop;
		uint64_t offset = in->offset + in->start;

		if (st != QR_OK)
			return qr_diag_set(&job->diag, st, 0, "read failed");
		if (have == 0)
			return QR_OK;
		if (copying) {
			/*
			 * The rest of a long statement that is not v or vn.
			 * Its last two bytes stay in the buffer, so that a
			 * newline at the start of the next read still sees
			 * whether a backslash (and CR) continued it; but a
			 * newline among them, seen continued already, would
			 * lose what came before it: the next read starts
			 * after it instead, where nothing before matters.
			 */
			stop = statement_end(p, end, in->eof);
			if (stop == NULL) {
				const char *nl;

				stop = have > 2 ? end - 2 : p;
				nl = memrchr(stop, '\n', (size_t)(end - stop));
				if (nl != NULL)
					stop = nl + 1;
			} else {
				copying = 0;
			}
			if ((st = check_text(p, stop, offset, job)) != QR_OK)
				return st;
			if (job->rot != NULL)
				qr_writer_put(out, p, (size_t)(stop - p));
			line_no += count_lines(p, stop);
			in->start += (size_t)(stop - p);
			continue;
		}
		stop = in->eof ? end : last_statement_end(p, end);
		if (stop == NULL) {
			/* One statement fills the buffer. */
			/* A sink sees every statement whole: a long one
			 * is read whole, up to the limit. */
			if (classify(p, end) == OTHER && have >= 3 &&
			    job->geometry == NULL && job->mesh == NULL) {
				copying = 1;
				continue;
			}
			if (have >= statement_max)
				return qr_diag_limit(&job->diag, line_no,
				    QR_LIMIT_OBJ_STATEMENT, statement_max,
				    "a longer statement");
			qr_reader_fill(in, have * 2, &st);
			if (st != QR_OK)
				return qr_diag_set(&job->diag, st, 0,
				    "read failed");
			continue;
		}
		if ((st = check_text(p, stop, offset, job)) != QR_OK ||
		    (st = process_block(p, stop, &line_no, out, job, keep)) !=
		    QR_OK)
			return st;
		in->start += (size_t)(stop - p);
		if (in->eof && in->start == in->end)
			return QR_OK;
	}
}
