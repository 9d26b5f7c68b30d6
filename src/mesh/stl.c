/* The STL reader of a conversion; see mesh_read.h. */
#include <ctype.h>
#include <stdlib.h>
#include <string.h>

#include "mesh_read.h"
#include "numtext.h"

/*
 * Corners of equal position become one vertex: an open-addressed table
 * from the position's bits to its vertex, grown as vertices come.
 */
struct weld {
	double		*keys;
	int64_t		*vertex;
	size_t		 cap, used;
};

static uint64_t
weld_hash(const double p[3])
{
	uint64_t h = 0, b;
	int j;

	for (j = 0; j < 3; j++) {
		memcpy(&b, &p[j], sizeof(b));
		h = (h ^ b) * 0x9e3779b97f4a7c15u;
		h ^= h >> 31;
	}
	return h;
}

/* Doubles the table; returns 0 when memory runs out. */
static int
weld_grow(struct weld *w)
{
	size_t cap = w->cap ? w->cap * 2 : 4096, i, k;
	double *keys = malloc(cap * 3 * sizeof(double));
	int64_t *vertex = malloc(cap * sizeof(int64_t));

	if (keys == NULL || vertex == NULL) {
		free(keys);
		free(vertex);
		return 0;
	}
	for (i = 0; i < cap; i++)
		vertex[i] = -1;
	for (i = 0; i < w->cap; i++) {
		if (w->vertex[i] < 0)
			continue;
		k = (size_t)weld_hash(w->keys + 3 * i) & (cap - 1);
		while (vertex[k] >= 0)
			k = (k + 1) & (cap - 1);
		memcpy(keys + 3 * k, w->keys + 3 * i, 3 * sizeof(double));
		vertex[k] = w->vertex[i];
	}
	free(w->keys);
	free(w->vertex);
	w->keys = keys;
	w->vertex = vertex;
	w->cap = cap;
	return 1;
}

/* The vertex at position p, added to m if new; -1 when memory runs out. */
static int64_t
weld_vertex(struct weld *w, struct qr_mesh *m, const double p[3])
{
	size_t k;

	if (2 * (w->used + 1) > w->cap && !weld_grow(w))
		return -1;
	k = (size_t)weld_hash(p) & (w->cap - 1);
	while (w->vertex[k] >= 0) {
		if (memcmp(w->keys + 3 * k, p, 3 * sizeof(double)) == 0)
			return w->vertex[k];
		k = (k + 1) & (w->cap - 1);
	}
	memcpy(w->keys + 3 * k, p, 3 * sizeof(double));
	w->vertex[k] = (int64_t)qr_mesh_vertices(m);
	w->used++;
	qr_mesh_position(m, p);
	return w->vertex[k];
}

static void
weld_free(struct weld *w)
{
	free(w->keys);
	free(w->vertex);
}

/* The little-endian 32-bit value at p. */
static uint32_t
le32(const unsigned char *p)
{
	return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 |
	    (uint32_t)p[3] << 24;
}

/* The little-endian float at p. */
static float
le_float(const unsigned char *p)
{
	uint32_t b = le32(p);
	float f;

	memcpy(&f, &b, sizeof(f));
	return f;
}

int
qr_stl_is_binary(const char *data, size_t len)
{
	return len >= 84 && (uint64_t)le32((const unsigned char *)data +
	    80) * 50 + 84 == len;
}

static qr_status
binary(const unsigned char *p, size_t len, struct qr_mesh *m,
    struct weld *w, struct qr_diag *d)
{
	uint32_t n = le32(p + 80), i;
	int j, k;

	for (i = 0; i < n; i++) {
		const unsigned char *f = p + 84 + (size_t)i * 50;
		int64_t v[3];

		for (k = 0; k < 3; k++) {
			double q[3];

			for (j = 0; j < 3; j++) {
				q[j] = le_float(f + 12 + 12 * k + 4 * j);
				if (q[j] - q[j] != 0)
					return qr_diag_offset(d, QR_ERR_PARSE,
					    (uint64_t)(f - p) + 12 + 12 * k +
					    4 * j, "a coordinate is not "
					    "finite");
			}
			if ((v[k] = weld_vertex(w, m, q)) < 0)
				return qr_diag_set(d, QR_ERR_NOMEM, 0,
				    "out of memory");
		}
		qr_mesh_face_begin(m);
		for (k = 0; k < 3; k++)
			qr_mesh_face_corner(m, v[k], -1, -1);
		qr_mesh_face_end(m);
		m->extra.face_normals++;
	}
	(void)len;
	return QR_OK;
}

/* A cursor over ascii STL's words. */
struct words {
	const char	*p, *end;
	uint64_t	 line;
};

/* The next word; its length, 0 at the end. */
static size_t
word(struct words *c, const char **w)
{
	const char *q;

	while (c->p < c->end && isspace((unsigned char)*c->p))
		c->line += *c->p++ == '\n';
	*w = c->p;
	for (q = c->p; q < c->end && !isspace((unsigned char)*q); q++)
		;
	c->p = q;
	return (size_t)(q - *w);
}

/* Reads the word that must come next. */
static int
expect(struct words *c, const char *want, struct qr_diag *d, qr_status *st)
{
	const char *w;
	size_t n = word(c, &w);

	if (n == strlen(want) && memcmp(w, want, n) == 0)
		return 1;
	*st = qr_diag_set(d, QR_ERR_PARSE, c->line, "expected '%s', found "
	    "'%.*s'", want, n > 40 ? 40 : (int)n, w);
	return 0;
}

/*
 * Reads three numbers, in float or double as their tokens say
 * (qr_num_vector()); a vector in double makes m store doubles.
 */
static int
triple(struct words *c, double v[3], struct qr_mesh *m, struct qr_diag *d,
    qr_status *st)
{
	struct qr_num num[3];
	const char *w;
	size_t n;
	int j;

	for (j = 0; j < 3; j++) {
		n = word(c, &w);
		if (!qr_num_scan(w, w + n, 1, &num[j]) ||
		    num[j].length != n || n == 0 || !num[j].finite)
			return (*st = qr_diag_set(d, QR_ERR_PARSE, c->line,
			    "'%.*s' is not a finite number", n > 40 ? 40 :
			    (int)n, w)), 0;
	}
	if (qr_num_vector(num, 3, v))
		qr_mesh_widen(m, 1);
	return 1;
}

static qr_status
ascii(const char *data, size_t len, struct qr_mesh *m, struct weld *w,
    struct qr_diag *d)
{
	struct words c = { data, data + len, 1 };
	const char *t;
	size_t n;
	qr_status st = QR_OK;
	double v[3];

	if (!expect(&c, "solid", d, &st))
		return st;
	/* The name is the rest of the line. */
	while (c.p < c.end && *c.p != '\n')
		c.p++;
	for (;;) {
		int64_t k;

		n = word(&c, &t);
		if (n == 8 && memcmp(t, "endsolid", 8) == 0)
			break;
		if (n != 5 || memcmp(t, "facet", 5) != 0)
			return qr_diag_set(d, QR_ERR_PARSE, c.line, "expected "
			    "'facet' or 'endsolid', found '%.*s'", n > 40 ? 40 :
			    (int)n, t);
		if (!expect(&c, "normal", d, &st) ||
		    !triple(&c, v, m, d, &st) ||
		    !expect(&c, "outer", d, &st) || !expect(&c, "loop", d, &st))
			return st;
		qr_mesh_face_begin(m);
		for (;;) {
			n = word(&c, &t);
			if (n == 7 && memcmp(t, "endloop", 7) == 0)
				break;
			if (n != 6 || memcmp(t, "vertex", 6) != 0)
				return qr_diag_set(d, QR_ERR_PARSE, c.line,
				    "expected 'vertex' or 'endloop', found "
				    "'%.*s'", n > 40 ? 40 : (int)n, t);
			if (!triple(&c, v, m, d, &st))
				return st;
			if ((k = weld_vertex(w, m, v)) < 0)
				return qr_diag_set(d, QR_ERR_NOMEM, 0,
				    "out of memory");
			qr_mesh_face_corner(m, k, -1, -1);
		}
		qr_mesh_face_end(m);
		m->extra.face_normals++;
		if (!expect(&c, "endfacet", d, &st))
			return st;
	}
	/* The solid's name may follow endsolid on its line. */
	while (c.p < c.end && *c.p != '\n')
		c.p++;
	if (word(&c, &t) != 0)
		return qr_diag_set(d, QR_ERR_PARSE, c.line, "data after "
		    "'endsolid'");
	return QR_OK;
}

qr_status
qr_stl_read(const char *data, size_t len, struct qr_mesh *m,
    struct qr_diag *d)
{
	struct weld w = { NULL, NULL, 0, 0 };
	qr_status st;

	if (qr_stl_is_binary(data, len))
		st = binary((const unsigned char *)data, len, m, &w, d);
	else if (len >= 84 && !(len >= 5 && memcmp(data, "solid", 5) == 0))
		st = qr_diag_set(d, QR_ERR_PARSE, 0, "a binary STL of %llu "
		    "triangles takes %llu bytes, this file %llu",
		    (unsigned long long)le32((const unsigned char *)data + 80),
		    (unsigned long long)le32((const unsigned char *)data +
		    80) * 50 + 84, (unsigned long long)len);
	else
		st = ascii(data, len, m, &w, d);
	weld_free(&w);
	if (st == QR_OK && m->failed)
		st = qr_diag_set(d, QR_ERR_NOMEM, 0, "out of memory");
	return st;
}
