/* The OFF reader of a conversion; see mesh_read.h. */
#include <ctype.h>
#include <math.h>
#include <string.h>

#include "mesh_read.h"
#include "numtext.h"

/* A cursor over the file's tokens, comments skipped, lines counted. */
struct cursor {
	const char	*p, *end;
	uint64_t	 line;
};

/* Skips blanks and comments, but not the end of a line. */
static void
skip_blanks(struct cursor *c)
{
	while (c->p < c->end) {
		if (*c->p == '#') {
			while (c->p < c->end && *c->p != '\n')
				c->p++;
		} else if (*c->p != '\n' && isspace((unsigned char)*c->p)) {
			/* What ends a token is skipped, else a loop over
			 * tokens would not move. */
			c->p++;
		} else {
			return;
		}
	}
}

/* Moves to the next token, across lines; returns its length, 0 at the end. */
static size_t
next_token(struct cursor *c, const char **tok)
{
	const char *q;

	for (;;) {
		skip_blanks(c);
		if (c->p < c->end && *c->p == '\n') {
			c->p++;
			c->line++;
			continue;
		}
		break;
	}
	*tok = c->p;
	for (q = c->p; q < c->end && !isspace((unsigned char)*q) && *q != '#';
	    q++)
		;
	c->p = q;
	return (size_t)(q - *tok);
}

/* Whether the rest of the line holds another token. */
static int
more_on_line(struct cursor *c)
{
	skip_blanks(c);
	return c->p < c->end && *c->p != '\n';
}

/*
 * Reads a number token into *num (its double and its float); returns 0
 * (d set) if there is none.
 */
static int
scan(struct cursor *c, struct qr_num *num, struct qr_diag *d, qr_status *st,
    const char *what)
{
	const char *tok;
	size_t n = next_token(c, &tok);

	if (n == 0) {
		*st = qr_diag_set(d, QR_ERR_PARSE, c->line, "the file ends "
		    "before %s", what);
		return 0;
	}
	if (!qr_num_scan(tok, tok + n, 1, num) || num->length != n ||
	    !num->finite) {
		*st = qr_diag_set(d, QR_ERR_PARSE, c->line, "'%.*s' is not a "
		    "finite number (%s)", n > 40 ? 40 : (int)n, tok, what);
		return 0;
	}
	return 1;
}

/* Reads a number token into *v, as a double. */
static int
number(struct cursor *c, double *v, struct qr_diag *d, qr_status *st,
    const char *what)
{
	struct qr_num num;

	if (!scan(c, &num, d, st, what))
		return 0;
	*v = num.value;
	return 1;
}

/*
 * Reads a vector of n numbers into v, in float or double as its tokens
 * say (qr_num_vector()); one in double makes m store doubles.
 */
static int
vector(struct cursor *c, struct qr_mesh *m, int n, double *v,
    struct qr_diag *d, qr_status *st, const char *what)
{
	struct qr_num num[3];
	int j;

	for (j = 0; j < n; j++)
		if (!scan(c, &num[j], d, st, what))
			return 0;
	if (qr_num_vector(num, n, v))
		qr_mesh_widen(m, 1);
	return 1;
}

/* Reads a count: a whole number of at most max. */
static int
count(struct cursor *c, uint64_t max, uint64_t *out, struct qr_diag *d,
    qr_status *st, const char *what)
{
	double v;

	if (!number(c, &v, d, st, what))
		return 0;
	/* Compared as a double first: a cast of one out of range is
	 * undefined. */
	if (!(v >= 0 && v <= (double)max) || v != floor(v) ||
	    (uint64_t)v > max) {
		*st = qr_diag_set(d, QR_ERR_PARSE, c->line, "%s %.17g: a "
		    "file of this size cannot hold that many", what, v);
		return 0;
	}
	*out = (uint64_t)v;
	return 1;
}

/* The prefix letters of an OFF keyword, or -1 if word is none. */
static int
keyword(const char *w, size_t n, int *st, int *col, int *nrm, int *dim)
{
	size_t i = 0;

	*st = *col = *nrm = *dim = 0;
	if (n >= 2 && w[0] == 'S' && w[1] == 'T')
		*st = 1, i = 2;
	if (i < n && w[i] == 'C')
		*col = 1, i++;
	if (i < n && w[i] == 'N')
		*nrm = 1, i++;
	if (i < n && w[i] == '4')
		*dim = 4, i++;
	if (i < n && w[i] == 'n')
		*dim = -1, i++;
	return n - i == 3 && memcmp(w + i, "OFF", 3) == 0 ? 1 : -1;
}

/* Reads one vertex with its normal, colour and texture coordinate. */
static int
vertex(struct cursor *c, struct qr_mesh *m, int has_nrm, int has_col,
    int has_st, struct qr_diag *d, qr_status *st)
{
	double p[3], n[3], rgba[4] = { 0, 0, 0, 1 }, uv[2];
	float col[4];
	int j, k = 0;

	if (!vector(c, m, 3, p, d, st, "a vertex") ||
	    (has_nrm && !vector(c, m, 3, n, d, st, "a normal")))
		return 0;
	if (has_col) {
		int integers = 1;

		for (k = 0; k < 4 && more_on_line(c) && (k < 3 ||
		    has_st == 0); k++) {
			const char *at = c->p;

			if (!number(c, &rgba[k], d, st, "a colour"))
				return 0;
			integers &= memchr(at, '.', (size_t)(c->p - at)) ==
			    NULL;
		}
		if (k < 3)
			return (*st = qr_diag_set(d, QR_ERR_PARSE, c->line,
			    "a colour needs three components")), 0;
		for (j = 0; j < 4; j++) {
			col[j] = (float)(j < k && integers ? rgba[j] / 255 :
			    rgba[j]);
			if (!(col[j] >= 0 && col[j] <= 1))
				return (*st = qr_diag_set(d, QR_ERR_PARSE,
				    c->line, "a colour component is outside "
				    "its range")), 0;
		}
		m->has_alpha |= k == 4;
	}
	if (has_st && !vector(c, m, 2, uv, d, st, "a texture coordinate"))
		return 0;
	qr_mesh_position(m, p);
	if (has_nrm)
		qr_mesh_normal(m, n);
	if (has_col)
		qr_mesh_color(m, col);
	if (has_st)
		qr_mesh_texcoord(m, uv);
	return 1;
}

/* Reads one face: its corner count, its corners, and any colour. */
static int
face(struct cursor *c, struct qr_mesh *m, uint64_t vertices, size_t len,
    struct qr_diag *d, qr_status *st)
{
	uint64_t n, k, v;

	if (!count(c, len / 2, &n, d, st, "a face's corner count"))
		return 0;
	qr_mesh_face_begin(m);
	for (k = 0; k < n; k++) {
		if (!count(c, UINT32_MAX, &v, d, st, "a face's vertex"))
			return 0;
		if (v >= vertices)
			return (*st = qr_diag_set(d, QR_ERR_PARSE, c->line,
			    "a face names vertex %llu of %llu",
			    (unsigned long long)v,
			    (unsigned long long)vertices)), 0;
		qr_mesh_face_corner(m, (int64_t)v, -1, -1);
	}
	qr_mesh_face_end(m);
	if (more_on_line(c)) {
		const char *tok;

		m->extra.face_colors++;
		while (more_on_line(c))
			next_token(c, &tok);
	}
	return 1;
}

qr_status
qr_off_read(const char *data, size_t len, struct qr_mesh *m,
    struct qr_diag *d)
{
	struct cursor c = { data, data + len, 1 };
	const char *tok;
	size_t n = next_token(&c, &tok);
	int has_st, has_col, has_nrm, dim;
	uint64_t nv, nf, ne, i;
	qr_status st = QR_OK;

	if (keyword(tok, n, &has_st, &has_col, &has_nrm, &dim) < 0)
		return qr_diag_set(d, QR_ERR_PARSE, c.line, "an OFF file "
		    "starts with OFF (or STOFF, COFF, NOFF, ...)");
	if (dim == -1) {
		uint64_t k;

		if (!count(&c, 16, &k, d, &st, "the dimension"))
			return st;
		if (k != 3)
			return qr_diag_set(d, QR_ERR_UNSUPPORTED, c.line,
			    "OFF of %llu dimensions: quatrot turns 3",
			    (unsigned long long)k);
	} else if (dim == 4) {
		return qr_diag_set(d, QR_ERR_UNSUPPORTED, c.line,
		    "4OFF (homogeneous coordinates) is not supported");
	}
	/* A vertex takes at least 6 bytes ("0 0 0\n"), a face 2 per number. */
	if (!count(&c, len / 6, &nv, d, &st, "the vertex count") ||
	    !count(&c, len / 4, &nf, d, &st, "the face count") ||
	    !count(&c, UINT64_MAX / 2, &ne, d, &st, "the edge count"))
		return st;
	for (i = 0; i < nv; i++)
		if (!vertex(&c, m, has_nrm, has_col, has_st, d, &st))
			return st;
	for (i = 0; i < nf; i++)
		if (!face(&c, m, nv, len, d, &st))
			return st;
	if (next_token(&c, &tok) != 0)
		return qr_diag_set(d, QR_ERR_PARSE, c.line, "data after the "
		    "last face");
	return m->failed ? qr_diag_set(d, QR_ERR_NOMEM, 0, "out of memory") :
	    QR_OK;
}
