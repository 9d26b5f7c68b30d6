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
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "format.h"
#include "numtext.h"
#include "textrot.h"

#define BLOCK		(1u << 20)

/* The longest v or vn statement quatrot holds in memory. */
#define STATEMENT_MAX	(64u << 20)

enum statement {
	OTHER,
	VERTEX,		/* v */
	NORMAL		/* vn */
};

static int
is_blank(char c)
{
	return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

/*
 * Skips blanks and backslash-newline continuations from p; returns the
 * first byte of the next token, or end.  Each continuation counts a line.
 */
static const char *
skip_space(const char *p, const char *end, uint64_t *lines)
{
	for (;;) {
		while (p < end && is_blank(*p))
			p++;
		if (p + 1 < end && p[0] == '\\' &&
		    (p[1] == '\n' || (p[1] == '\r' && p + 2 < end &&
		    p[2] == '\n'))) {
			p += p[1] == '\n' ? 2 : 3;
			(*lines)++;
			continue;
		}
		return p;
	}
}

static const char *
token_end(const char *p, const char *end)
{
	while (p < end && !is_blank(*p) && *p != '\n' &&
	    !(*p == '\\' && p + 1 < end && (p[1] == '\n' || p[1] == '\r')))
		p++;
	return p;
}

/* The kind of statement that starts at line, which holds at least 3 bytes or ends. */
static enum statement
classify(const char *line, const char *end)
{
	const char *p = line;

	while (p < end && (*p == ' ' || *p == '\t'))
		p++;
	if (p < end && *p == 'v') {
		p++;
		if (p < end && *p == 'n')
			return p + 1 < end && (is_blank(p[1]) || p[1] == '\\') ?
			    NORMAL : OTHER;
		if (p < end && (is_blank(*p) || *p == '\\'))
			return VERTEX;
	}
	return OTHER;
}

/*
 * Finds the end of the statement at p: past its newline, and past the
 * newlines of backslash continuations.  Returns NULL if the buffer ends
 * first (and the input does not).
 */
static const char *
statement_end(const char *p, const char *end, int at_eof)
{
	for (;;) {
		const char *nl = memchr(p, '\n', (size_t)(end - p));

		if (nl == NULL)
			return at_eof ? end : NULL;
		if (!((nl > p && nl[-1] == '\\') ||
		    (nl - 1 > p && nl[-1] == '\r' && nl[-2] == '\\')))
			return nl + 1;
		p = nl + 1;
	}
}

/*
 * Rotates (or, collecting, measures) the v or vn statement in
 * [line, end), writing it to out.  line_no is its first line.
 */
static qr_status
vector_statement(const char *line, const char *end, enum statement kind,
    uint64_t line_no, struct qr_writer *out, struct qr_job *job)
{
	static const char *const names[] = { "", "v", "vn" };
	struct qr_text_vec vec;
	struct qr_text_out rotated;
	const char *p = line, *stop;
	uint64_t lines = 0;
	int i;

	while (*p == ' ' || *p == '\t')
		p++;
	p += kind == VERTEX ? 1 : 2;
	for (i = 0; i < 3; i++) {
		p = skip_space(p, end, &lines);
		stop = token_end(p, end);
		if (stop == p)
			return qr_diag_set(&job->diag, QR_ERR_PARSE,
			    line_no + lines, "'%s' needs three coordinates, "
			    "found %d", names[kind], i);
		if ((size_t)(stop - p) > QR_TOKEN_MAX)
			return qr_diag_set(&job->diag, QR_ERR_PARSE,
			    line_no + lines, "a coordinate of %zu characters "
			    "is too long", (size_t)(stop - p));
		if (!qr_num_scan(p, stop, &vec.num[i]) ||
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
	if (job->rot == NULL) {
		if (kind == VERTEX) {
			double pos[3] = { vec.num[0].value, vec.num[1].value,
			    vec.num[2].value };

			qr_bounds_add(&job->bounds, pos);
		}
		return QR_OK;
	}
	job->exact += (uint64_t)qr_text_rotate(job->rot,
	    kind == VERTEX ? QR_POINTS : QR_DIRECTIONS, QR_TEXT_BY_DIGITS,
	    job->digits, &vec, &rotated);
	if (kind == VERTEX)
		job->points++;
	else
		job->directions++;
	p = line;
	for (i = 0; i < 3; i++) {
		qr_writer_put(out, p, (size_t)(vec.tok[i] - p));
		qr_writer_put(out, rotated.ptr[i], rotated.len[i]);
		p = vec.tok[i] + vec.len[i];
	}
	qr_writer_put(out, p, (size_t)(end - p));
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

qr_status
qr_obj_process(struct qr_reader *in, struct qr_writer *out,
    struct qr_job *job)
{
	uint64_t line_no = 1;
	int copying = 0;	/* inside a long statement being copied */
	qr_status st;

	for (;;) {
		size_t have = qr_reader_fill(in, BLOCK, &st);
		const char *p = in->buf + in->start, *end = p + have;

		if (st != QR_OK)
			return qr_diag_set(&job->diag, st, 0, "read failed");
		if (have == 0)
			return QR_OK;
		while (p < end) {
			const char *next;
			enum statement kind;

			if (copying) {
				/* The rest of a long OTHER statement. */
				next = statement_end(p, end, in->eof);
				if (next == NULL)
					next = end;
				else
					copying = 0;
				if (job->rot != NULL)
					qr_writer_put(out, p,
					    (size_t)(next - p));
				line_no += count_lines(p, next);
				p = next;
				continue;
			}
			/* Make sure the keyword is in view before judging. */
			if (end - p < 3 && !in->eof)
				break;
			kind = classify(p, end);
			next = statement_end(p, end, in->eof);
			if (next == NULL) {
				if (kind == OTHER) {
					copying = 1;
					continue;
				}
				/* A vector statement longer than the buffer. */
				if (p == in->buf + in->start &&
				    have >= STATEMENT_MAX)
					return qr_diag_set(&job->diag,
					    QR_ERR_PARSE, line_no, "statement "
					    "longer than %u bytes",
					    STATEMENT_MAX);
				if (p == in->buf + in->start) {
					in->start = (size_t)(p - in->buf);
					qr_reader_fill(in, have * 2, &st);
					if (st != QR_OK)
						return qr_diag_set(&job->diag,
						    st, 0, "read failed");
					p = in->buf + in->start;
					end = in->buf + in->end;
					have = (size_t)(end - p);
					continue;
				}
				break;
			}
			if (kind == OTHER) {
				if (job->rot != NULL)
					qr_writer_put(out, p,
					    (size_t)(next - p));
			} else {
				st = vector_statement(p, next, kind, line_no,
				    out, job);
				if (st != QR_OK)
					return st;
			}
			line_no += count_lines(p, next);
			p = next;
		}
		in->start = (size_t)(p - in->buf);
		if (in->eof && in->start == in->end)
			return QR_OK;
	}
}
