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
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "format.h"
#include "numtext.h"
#include "textrot.h"

#define BLOCK		(1u << 20)
#define NAME_MAX_LEN	64

enum ply_format {
	ASCII,
	BINARY_LE,
	BINARY_BE
};

enum ply_type {
	T_INT8, T_UINT8, T_INT16, T_UINT16, T_INT32, T_UINT32, T_FLOAT32,
	T_FLOAT64, T_NONE
};

static const struct {
	const char	*name;
	const char	*alias;
	size_t		 size;
} types[] = {
	{ "char", "int8", 1 }, { "uchar", "uint8", 1 },
	{ "short", "int16", 2 }, { "ushort", "uint16", 2 },
	{ "int", "int32", 4 }, { "uint", "uint32", 4 },
	{ "float", "float32", 4 }, { "double", "float64", 8 }
};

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

static int
is_space(char c)
{
	return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' ||
	    c == '\v';
}

static int
is_integer(enum ply_type t)
{
	return t != T_FLOAT32 && t != T_FLOAT64;
}

static enum ply_type
type_named(const char *s, size_t n)
{
	size_t i;

	for (i = 0; i < sizeof(types) / sizeof(types[0]); i++)
		if ((strlen(types[i].name) == n &&
		    memcmp(types[i].name, s, n) == 0) ||
		    (strlen(types[i].alias) == n &&
		    memcmp(types[i].alias, s, n) == 0))
			return (enum ply_type)i;
	return T_NONE;
}

static void
header_free(struct ply_header *h)
{
	size_t i;

	for (i = 0; i < h->nelems; i++)
		free(h->elems[i].props);
	free(h->elems);
	h->elems = NULL;
	h->nelems = 0;
}

/* Splits a header line into at most max words; returns the count. */
static size_t
words(const char *line, size_t len, const char *w[], size_t wl[], size_t max)
{
	size_t n = 0, i = 0;

	while (i < len) {
		while (i < len && is_space(line[i]))
			i++;
		if (i == len)
			break;
		if (n == max)
			return max + 1;
		w[n] = line + i;
		while (i < len && !is_space(line[i]))
			i++;
		wl[n] = (size_t)(line + i - w[n]);
		n++;
	}
	return n;
}

static int
word_is(const char *w, size_t n, const char *s)
{
	return strlen(s) == n && memcmp(w, s, n) == 0;
}

static qr_status
add_element(struct ply_header *h, const char *name, size_t n, uint64_t count)
{
	struct ply_element *grown, *e;

	grown = realloc(h->elems, (h->nelems + 1) * sizeof(*grown));
	if (grown == NULL)
		return QR_ERR_NOMEM;
	h->elems = grown;
	e = &h->elems[h->nelems++];
	memset(e, 0, sizeof(*e));
	memcpy(e->name, name, n);
	e->count = count;
	e->fixed = 1;
	e->pos[0] = e->pos[1] = e->pos[2] = -1;
	e->nrm[0] = e->nrm[1] = e->nrm[2] = -1;
	e->tex[0] = e->tex[1] = -1;
	e->col[0] = e->col[1] = e->col[2] = e->col[3] = -1;
	e->faces = -1;
	return QR_OK;
}

static qr_status
add_property(struct ply_element *e, const struct ply_property *p)
{
	struct ply_property *grown;

	grown = realloc(e->props, (e->nprops + 1) * sizeof(*grown));
	if (grown == NULL)
		return QR_ERR_NOMEM;
	e->props = grown;
	e->props[e->nprops++] = *p;
	return QR_OK;
}

/* Parses an element count: decimal digits only, at most 2^32 - 1. */
static int
parse_count(const char *w, size_t n, uint64_t *out)
{
	uint64_t v = 0;
	size_t i;

	if (n == 0 || n > 10)
		return 0;
	for (i = 0; i < n; i++) {
		if (w[i] < '0' || w[i] > '9')
			return 0;
		v = v * 10 + (uint64_t)(w[i] - '0');
	}
	if (v > UINT32_MAX)
		return 0;
	*out = v;
	return 1;
}

/*
 * Where the vertex property name at index i goes in a conversion's mesh:
 * a texture coordinate or a colour component (of the names exporters
 * use), or nowhere.
 */
static void
mesh_slot(struct ply_element *e, const char *name, int i)
{
	static const char *const tex[][2] = { { "u", "v" }, { "s", "t" },
	    { "texture_u", "texture_v" }, { "texture_s", "texture_t" } };
	static const char *const col[][4] = {
	    { "red", "green", "blue", "alpha" },
	    { "diffuse_red", "diffuse_green", "diffuse_blue",
	    "diffuse_alpha" }, { "r", "g", "b", "a" } };
	size_t k, j;

	for (k = 0; k < sizeof(tex) / sizeof(tex[0]); k++)
		for (j = 0; j < 2; j++)
			if (strcmp(name, tex[k][j]) == 0 && e->tex[j] < 0)
				e->tex[j] = i;
	for (k = 0; k < sizeof(col) / sizeof(col[0]); k++)
		for (j = 0; j < 4; j++)
			if (strcmp(name, col[k][j]) == 0 && e->col[j] < 0)
				e->col[j] = i;
}

/* Finds x y z and the normals in the vertex element, and its layout. */
static qr_status
layout(struct ply_element *e, struct qr_diag *d, uint64_t line)
{
	static const char *const pos[3] = { "x", "y", "z" };
	static const char *const nrm[3] = { "nx", "ny", "nz" };
	static const char *const nrm2[3] = { "normal_x", "normal_y",
	    "normal_z" };
	size_t i, j;

	e->record_size = 0;
	for (i = 0; i < e->nprops; i++) {
		struct ply_property *p = &e->props[i];

		if (p->is_list)
			e->fixed = 0;
		p->offset = e->record_size;
		e->record_size += types[p->type].size;
		if (p->is_list && strcmp(e->name, "face") == 0 &&
		    (strcmp(p->name, "vertex_indices") == 0 ||
		    strcmp(p->name, "vertex_index") == 0))
			e->faces = (int)i;
		if (strcmp(e->name, "vertex") != 0 || p->is_list)
			continue;
		/* Two properties of one name make the record ambiguous. */
		for (j = 0; j < i; j++)
			if (strcmp(e->props[j].name, p->name) == 0)
				return qr_diag_set(d, QR_ERR_PARSE, line,
				    "element '%s' has two properties named "
				    "'%s'", e->name, p->name);
		for (j = 0; j < 3; j++) {
			int *slot = NULL;

			if (strcmp(p->name, pos[j]) == 0)
				slot = &e->pos[j];
			if (strcmp(p->name, nrm[j]) == 0 ||
			    strcmp(p->name, nrm2[j]) == 0)
				slot = &e->nrm[j];
			if (slot != NULL)
				*slot = (int)i;
		}
		mesh_slot(e, p->name, (int)i);
	}
	return QR_OK;
}

/* An "element NAME COUNT" line (n words w, wl) of the header h. */
static qr_status
header_element(struct ply_header *h, const char **w, const size_t *wl,
    size_t n, int have_format, uint64_t line, struct qr_diag *d)
{
	uint64_t count;

	if (!have_format)
		return qr_diag_set(d, QR_ERR_PARSE, line,
		    "'element' before 'format'");
	if (n != 3)
		return qr_diag_set(d, QR_ERR_PARSE, line,
		    "expected 'element NAME COUNT'");
	if (!parse_count(w[2], wl[2], &count))
		return qr_diag_set(d, QR_ERR_PARSE, line,
		    "element count '%.*s' is not a whole "
		    "number below 2^32", (int)wl[2], w[2]);
	if (wl[1] >= NAME_MAX_LEN)
		return qr_diag_set(d, QR_ERR_PARSE, line,
		    "element name too long");
	if (add_element(h, w[1], wl[1], count) != QR_OK)
		return QR_ERR_NOMEM;
	return QR_OK;
}

/* A "property ..." line (n words w, wl) of the header h. */
static qr_status
header_property(struct ply_header *h, const char **w, const size_t *wl,
    size_t n, uint64_t line, struct qr_diag *d)
{
	struct ply_property prop;
	size_t name_word;

	memset(&prop, 0, sizeof(prop));
	if (h->nelems == 0)
		return qr_diag_set(d, QR_ERR_PARSE, line,
		    "'property' before any 'element'");
	if (n >= 2 && word_is(w[1], wl[1], "list")) {
		if (n != 5)
			return qr_diag_set(d, QR_ERR_PARSE,
			    line, "expected 'property list "
			    "COUNT_TYPE TYPE NAME'");
		prop.is_list = 1;
		prop.count_type = type_named(w[2], wl[2]);
		prop.type = type_named(w[3], wl[3]);
		if (prop.count_type == T_NONE ||
		    prop.type == T_NONE ||
		    !is_integer(prop.count_type))
			return qr_diag_set(d, QR_ERR_PARSE,
			    line, "bad list types '%.*s %.*s'",
			    (int)wl[2], w[2], (int)wl[3],
			    w[3]);
		name_word = 4;
	} else {
		if (n != 3)
			return qr_diag_set(d, QR_ERR_PARSE,
			    line, "expected 'property TYPE "
			    "NAME'");
		prop.type = type_named(w[1], wl[1]);
		if (prop.type == T_NONE)
			return qr_diag_set(d, QR_ERR_PARSE,
			    line, "unknown type '%.*s'",
			    (int)wl[1], w[1]);
		name_word = 2;
	}
	if (wl[name_word] >= NAME_MAX_LEN)
		return qr_diag_set(d, QR_ERR_PARSE, line,
		    "property name too long");
	memcpy(prop.name, w[name_word], wl[name_word]);
	if (add_property(&h->elems[h->nelems - 1], &prop) !=
	    QR_OK)
		return QR_ERR_NOMEM;
	return QR_OK;
}

/*
 * Reads and checks the header, which must end with "end_header" within
 * the limit ply-header.  Lines end with LF, CR LF or a lone CR.  A line whose
 * keyword quatrot does not know (some exporters write "Created by ...")
 * is kept, as the whole header is, with a warning in job.
 */
static qr_status
parse_header(struct qr_reader *in, struct ply_header *h, struct qr_job *job)
{
	struct qr_diag *d = &job->diag;
	const char *buf, *p, *end, *w[8];
	size_t have, wl[8], n;
	uint64_t line = 0, max = qr_limit_get(job->limits, QR_LIMIT_PLY_HEADER);
	int have_format = 0, whole;
	qr_status st;

	memset(h, 0, sizeof(*h));
	have = qr_reader_fill(in, (size_t)max, &st);
	if (st != QR_OK)
		return qr_diag_set(d, st, 0, "read failed");
	/* Only the first max bytes may hold the header. */
	whole = in->eof && have <= max;
	buf = in->buf + in->start;
	end = buf + (have < max ? have : (size_t)max);
	p = buf;
	for (;;) {
		const char *eol = p;
		size_t len;

		while (eol < end && *eol != '\n' && *eol != '\r')
			eol++;
		if (eol == end && !whole)
			return qr_diag_limit(d, line + 1, QR_LIMIT_PLY_HEADER,
			    max, "the header runs longer");
		if (eol == end && !(eol > p && line > 0 && words(p,
		    (size_t)(eol - p), w, wl, 7) == 1 && word_is(w[0], wl[0],
		    "end_header")))
			return qr_diag_set(d, QR_ERR_PARSE, line + 1,
			    "header has no end_header line");
		len = (size_t)(eol - p);
		line++;
		if (memchr(p, '\0', len) != NULL)
			return qr_diag_set(d, QR_ERR_PARSE, line,
			    "a NUL byte in the header");
		n = words(p, len, w, wl, 7);
		if (line == 1) {
			if (!(n == 1 && word_is(w[0], wl[0], "ply")) ||
			    p != buf || len != 3)
				return qr_diag_set(d, QR_ERR_PARSE, 1,
				    "not a PLY file (no 'ply' signature)");
		} else if (n == 0) {
			/* Blank lines are tolerated, as most readers do. */
		} else if (word_is(w[0], wl[0], "comment") ||
		    word_is(w[0], wl[0], "obj_info")) {
			/* Free text. */
		} else if (word_is(w[0], wl[0], "format")) {
			if (have_format || h->nelems > 0)
				return qr_diag_set(d, QR_ERR_PARSE, line,
				    "'format' must come once, right after "
				    "'ply'");
			if (n != 3 || !word_is(w[2], wl[2], "1.0"))
				return qr_diag_set(d, QR_ERR_PARSE, line,
				    "expected 'format TYPE 1.0'");
			if (word_is(w[1], wl[1], "ascii"))
				h->format = ASCII;
			else if (word_is(w[1], wl[1], "binary_little_endian"))
				h->format = BINARY_LE;
			else if (word_is(w[1], wl[1], "binary_big_endian"))
				h->format = BINARY_BE;
			else
				return qr_diag_set(d, QR_ERR_PARSE, line,
				    "unknown format '%.*s'", (int)wl[1], w[1]);
			have_format = 1;
		} else if (word_is(w[0], wl[0], "element")) {
			if ((st = header_element(h, w, wl, n, have_format, line,
			    d)) != QR_OK)
				return st;
		} else if (word_is(w[0], wl[0], "property")) {
			if ((st = header_property(h, w, wl, n, line, d)) !=
			    QR_OK)
				return st;
		} else if (word_is(w[0], wl[0], "end_header")) {
			if (n != 1)
				return qr_diag_set(d, QR_ERR_PARSE, line,
				    "expected 'end_header' alone");
			/*
			 * The body starts after this line's end: LF, CR LF or
			 * a lone CR.  Only a header whose lines all end in a
			 * lone CR (as its first line shows) keeps a binary
			 * body's first byte when that byte is an LF.
			 */
			if (eol < end && *eol == '\r') {
				eol++;
				if (eol < end && *eol == '\n' &&
				    !(buf[3] == '\r' && buf[4] != '\n'))
					eol++;
			} else if (eol < end && *eol == '\n') {
				eol++;
			}
			h->length = (size_t)(eol - buf);
			h->lines = line;
			break;
		} else {
			qr_job_warn(job, line, "unknown header keyword '%.*s', "
			    "line kept as it is", (int)wl[0], w[0]);
		}
		/* The next line starts after LF, CR LF or a lone CR. */
		if (eol < end && *eol == '\r')
			eol++;
		if (eol < end && *eol == '\n')
			eol++;
		p = eol;
	}
	if (!have_format)
		return qr_diag_set(d, QR_ERR_PARSE, line, "no 'format' line");
	for (n = 0; n < h->nelems; n++)
		if ((st = layout(&h->elems[n], d, h->lines)) != QR_OK)
			return st;
	return QR_OK;
}

/* --- Binary values. --- */

static void
swap_bytes(unsigned char *p, size_t n)
{
	size_t i;

	for (i = 0; i < n / 2; i++) {
		unsigned char t = p[i];

		p[i] = p[n - 1 - i];
		p[n - 1 - i] = t;
	}
}

static int
host_is_little(void)
{
	const uint16_t one = 1;

	return *(const unsigned char *)&one == 1;
}

/* Reads one binary value of type t at p as a double. */
static double
load(const unsigned char *p, enum ply_type t, int swap)
{
	unsigned char b[8];
	size_t n = types[t].size;

	memcpy(b, p, n);
	if (swap)
		swap_bytes(b, n);
	switch (t) {
	case T_INT8: { int8_t v; memcpy(&v, b, 1); return v; }
	case T_UINT8: { uint8_t v; memcpy(&v, b, 1); return v; }
	case T_INT16: { int16_t v; memcpy(&v, b, 2); return v; }
	case T_UINT16: { uint16_t v; memcpy(&v, b, 2); return v; }
	case T_INT32: { int32_t v; memcpy(&v, b, 4); return v; }
	case T_UINT32: { uint32_t v; memcpy(&v, b, 4); return v; }
	case T_FLOAT32: { float v; memcpy(&v, b, 4); return v; }
	case T_FLOAT64: { double v; memcpy(&v, b, 8); return v; }
	case T_NONE: break;
	}
	return 0;
}

/* The range of an integer type. */
static void
int_range(enum ply_type t, double *lo, double *hi)
{
	static const double ranges[][2] = {
		{ -128, 127 }, { 0, 255 }, { -32768, 32767 }, { 0, 65535 },
		{ -2147483648.0, 2147483647.0 }, { 0, 4294967295.0 }
	};

	*lo = ranges[t][0];
	*hi = ranges[t][1];
}

/*
 * Whether v can be stored as type t without loss beyond float's own
 * rounding: integers exactly, floats and doubles without overflowing.
 */
static int
fits(double v, enum ply_type t)
{
	double lo, hi;

	if (!isfinite(v))
		return 0;
	if (t == T_FLOAT64)
		return 1;
	/* Below FLT_MAX and half its ulp, v rounds to a finite float. */
	if (t == T_FLOAT32)
		return fabs(v) < 0x1.ffffffp127;
	int_range(t, &lo, &hi);
	return v == nearbyint(v) && v >= lo && v <= hi;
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

/* Stores v, known to fit, as type t at p. */
static void
store(unsigned char *p, enum ply_type t, double v, int swap)
{
	unsigned char b[8];
	size_t n = types[t].size;

	switch (t) {
	case T_INT8: { int8_t x = (int8_t)v; memcpy(b, &x, 1); break; }
	case T_UINT8: { uint8_t x = (uint8_t)v; memcpy(b, &x, 1); break; }
	case T_INT16: { int16_t x = (int16_t)v; memcpy(b, &x, 2); break; }
	case T_UINT16: { uint16_t x = (uint16_t)v; memcpy(b, &x, 2); break; }
	case T_INT32: { int32_t x = (int32_t)v; memcpy(b, &x, 4); break; }
	case T_UINT32: { uint32_t x = (uint32_t)v; memcpy(b, &x, 4); break; }
	case T_FLOAT32: { float x = (float)v; memcpy(b, &x, 4); break; }
	case T_FLOAT64: memcpy(b, &v, 8); break;
	case T_NONE: return;
	}
	if (swap)
		swap_bytes(b, n);
	memcpy(p, b, n);
}

/* --- What to rotate in the vertex element. --- */

struct vertex_plan {
	const struct ply_element *e;
	int		 groups;	/* 1 or 2: points, then directions */
	const int	*idx[2];	/* property indices of each triple */
	enum qr_vector_kind kind[2];
	int		 integer[2];	/* a component is integer-typed */
	enum ply_type	 widest[2];	/* float or double for computing */
};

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

			if (is_integer(t))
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

/*
 * Rotates one record's triple held as doubles in v[3], each component of
 * type t[j]: through the kernel in float or double, or exactly for
 * integers.  Returns 0 if a result does not fit its property's type.
 */
static int
rotate_values(const struct qr_rotation *rot, const struct vertex_plan *plan,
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
		if (!fits(v[j], t[j]))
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

/* --- Binary bodies. --- */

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

/* Copies count fixed-size records, or checks they are there. */
static qr_status
copy_fixed(struct qr_reader *in, struct qr_writer *out, struct qr_job *job,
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

/* The size of the record at p, which has lists; 0 if it runs past avail. */
static size_t
record_size(const struct ply_element *e, const unsigned char *p,
    size_t avail, int swap, int *bad_count)
{
	size_t at = 0, i;

	*bad_count = 0;
	/* The usual face, one list with a uchar count, without conversions:
	 * most of a mesh's records. */
	if (e->nprops == 1 && e->props[0].is_list &&
	    e->props[0].count_type == T_UINT8) {
		at = avail > 0 ? 1 + (size_t)p[0] *
		    types[e->props[0].type].size : 0;
		return at <= avail ? at : 0;
	}
	for (i = 0; i < e->nprops; i++) {
		const struct ply_property *q = &e->props[i];

		if (!q->is_list) {
			at += types[q->type].size;
			continue;
		}
		if (at + types[q->count_type].size > avail)
			return 0;
		{
			double c = load(p + at, q->count_type, swap);

			at += types[q->count_type].size;
			if (c < 0) {
				*bad_count = 1;
				return 0;
			}
			at += (size_t)c * types[q->type].size;
		}
		if (at > avail)
			return 0;
	}
	return at <= avail ? at : 0;
}

/*
 * The offset of property k in the binary record at p, whose lists before
 * k are known to lie within it (record_size() measured it).
 */
static size_t
property_offset(const struct ply_element *e, const unsigned char *p, size_t k,
    int swap)
{
	size_t at = 0, i;

	for (i = 0; i < k; i++) {
		const struct ply_property *q = &e->props[i];

		if (q->is_list)
			at += types[q->count_type].size + (size_t)load(p + at,
			    q->count_type, swap) * types[q->type].size;
		else
			at += types[q->type].size;
	}
	return at;
}

/* A vertex index read as a double: -1 unless a whole number >= 0. */
static int64_t
vertex_index(double v)
{
	return v >= 0 && v <= 0x1p62 && v == nearbyint(v) ? (int64_t)v : -1;
}

/*
 * A vertex index of a face stored as type t at p: -1 unless a whole
 * number >= 0.  The usual int indices in the host's order are read as
 * they are; any other type through load().
 */
static inline int64_t
face_index(const unsigned char *p, enum ply_type t, int swap)
{
	int32_t i32;

	if (swap || t != T_INT32)
		return vertex_index(load(p, t, swap));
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
	size_t at = property_offset(e, p, (size_t)e->faces, swap), n, k;
	size_t step = types[q->type].size;
	uint32_t *c;

	n = (size_t)load(p + at, q->count_type, swap);
	at += types[q->count_type].size;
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

/* --- The mesh a conversion builds (job->mesh). --- */

/* The property indices of the mesh's slots: x y z, nx ny nz, u v, r g b a. */
static void
mesh_slots(const struct ply_element *e, int idx[12])
{
	memcpy(idx, e->pos, 3 * sizeof(int));
	memcpy(idx + 3, e->nrm, 3 * sizeof(int));
	memcpy(idx + 6, e->tex, 2 * sizeof(int));
	memcpy(idx + 8, e->col, 4 * sizeof(int));
}

/*
 * A colour component stored as type t, as a fraction in [0, 1]: an
 * integer over its type's largest value, a float or double as it is,
 * either clamped to [0, 1] (NaN to 0).
 */
static float
color_fraction(double v, enum ply_type t)
{
	double lo, hi;

	if (is_integer(t)) {
		int_range(t, &lo, &hi);
		v /= hi;
	}
	return !(v > 0) ? 0 : v >= 1 ? 1 : (float)v;
}

/*
 * What the header says a conversion loses: vertex properties the mesh has
 * no slot for, face properties besides the vertex indices, and elements
 * other than vertex and face.  Whether a value needs double precision.
 */
static void
mesh_header(struct qr_mesh *m, const struct ply_header *h)
{
	size_t i, k;
	int idx[12], j;

	for (i = 0; i < h->nelems; i++) {
		const struct ply_element *e = &h->elems[i];

		if (strcmp(e->name, "vertex") != 0 &&
		    strcmp(e->name, "face") != 0) {
			m->extra.elements++;
			continue;
		}
		mesh_slots(e, idx);
		for (k = 0; k < e->nprops; k++) {
			/* The slot property k fills, 12 for none. */
			for (j = 0; j < 12 && (idx[j] != (int)k ||
			    strcmp(e->name, "vertex") != 0); j++)
				;
			if (j == 12 && (int)k != e->faces)
				m->extra.custom++;
			/* Colours are fractions: a float holds them. */
			if (j < 8 && e->props[k].type == T_FLOAT64)
				m->wide = 1;
		}
	}
}

/*
 * Hands a vertex's colour to the mesh, if the element has one: val[j] is
 * the value of its red, green, blue and alpha properties.
 */
static void
mesh_color(struct qr_mesh *m, const struct ply_element *e,
    const double val[4])
{
	float rgba[4] = { 0, 0, 0, 1 };
	int j;

	if (e->col[0] < 0 || e->col[1] < 0 || e->col[2] < 0)
		return;
	for (j = 0; j < 4; j++)
		if (e->col[j] >= 0)
			rgba[j] = color_fraction(val[j],
			    e->props[e->col[j]].type);
	m->has_alpha |= e->col[3] >= 0;
	qr_mesh_color(m, rgba);
}

/*
 * Hands one vertex to the mesh: val[j] is the value of slot j (see
 * mesh_slots()), where the element has that property.
 */
static void
mesh_vertex(struct qr_mesh *m, const struct ply_element *e,
    const double val[12])
{
	qr_mesh_position(m, val);
	if (e->nrm[0] >= 0 && e->nrm[1] >= 0 && e->nrm[2] >= 0)
		qr_mesh_normal(m, val + 3);
	if (e->tex[0] >= 0 && e->tex[1] >= 0)
		qr_mesh_texcoord(m, val + 6);
	mesh_color(m, e, val + 8);
}

/* Hands the binary vertex record at p to the mesh. */
static void
mesh_binary_vertex(struct qr_mesh *m, const struct ply_element *e,
    const unsigned char *p, int swap)
{
	double val[12] = { 0 };
	int idx[12], j;

	mesh_slots(e, idx);
	/* A fixed-size record has its offsets in the header's layout. */
	for (j = 0; j < 12; j++)
		if (idx[j] >= 0)
			val[j] = load(p + (e->fixed ? e->props[idx[j]].offset :
			    property_offset(e, p, (size_t)idx[j], swap)),
			    e->props[idx[j]].type, swap);
	mesh_vertex(m, e, val);
}

/* The bytes of a regular input file not read yet; 0 if not known. */
static uint64_t
bytes_left(const struct qr_reader *in)
{
	struct stat st;
	uint64_t at = in->offset + in->start;

	if (fstat(in->fd, &st) != 0 || !S_ISREG(st.st_mode) ||
	    (uint64_t)st.st_size < at)
		return 0;
	return (uint64_t)st.st_size - at;
}

/*
 * Makes room in the mesh for what the binary element e will hand it, when
 * the rest of the input is large enough to hold that many records: the
 * values of a fixed-size vertex element, or the faces of a face element
 * of triangles or more.  A count the file cannot hold reserves nothing.
 */
static void
mesh_reserve(struct qr_mesh *m, const struct ply_element *e,
    const struct qr_reader *in)
{
	uint64_t left = bytes_left(in), least;
	size_t n = (size_t)e->count;

	if (e->count > SIZE_MAX / 4)
		return;
	if (e->faces >= 0) {
		const struct ply_property *q = &e->props[e->faces];

		least = types[q->count_type].size + 3 * types[q->type].size;
		if (e->count <= left / least && qr_mesh_reserve(m, &m->faces,
		    n))
			(void)qr_mesh_reserve(m, &m->corners, 3 * n);
		return;
	}
	if (strcmp(e->name, "vertex") != 0 || !e->fixed ||
	    e->count > left / e->record_size ||
	    !qr_mesh_reserve(m, &m->positions, n))
		return;
	if (e->nrm[0] >= 0 && e->nrm[1] >= 0 && e->nrm[2] >= 0)
		(void)qr_mesh_reserve(m, &m->normals, n);
	if (e->tex[0] >= 0 && e->tex[1] >= 0)
		(void)qr_mesh_reserve(m, &m->texcoords, n);
	if (e->col[0] >= 0 && e->col[1] >= 0 && e->col[2] >= 0)
		(void)qr_mesh_reserve(m, &m->colors, n);
}

/*
 * Hands the n fixed-size binary vertex records at p (size bytes apart) to
 * the mesh, a slot group at a time: positions, normals and texture
 * coordinates as doubles (floats in the host's order read as they are),
 * colours record by record.
 */
static void
mesh_binary_vertices(struct qr_mesh *m, const struct ply_element *e,
    const unsigned char *p, size_t n, size_t size, int swap)
{
	struct qr_array *a[3] = { &m->positions, &m->normals, &m->texcoords };
	static const int first[3] = { 0, 3, 6 }, width[3] = { 3, 3, 2 };
	int idx[12], g, j;
	size_t i;

	mesh_slots(e, idx);
	for (g = 0; g < 3; g++) {
		size_t off[3] = { 0, 0, 0 };
		enum ply_type t[3] = { T_FLOAT32, T_FLOAT32, T_FLOAT32 };
		int w = width[g], present = 0, host_floats = !swap;
		double *d;

		for (j = 0; j < w; j++) {
			int k = idx[first[g] + j];

			if (k < 0)
				continue;
			present++;
			off[j] = e->props[k].offset;
			t[j] = e->props[k].type;
			host_floats &= t[j] == T_FLOAT32;
		}
		/* A position is added with what it has, as mesh_vertex()
		 * adds it; a normal or texture coordinate only whole. */
		if (g > 0 && present < w)
			continue;
		if ((d = qr_mesh_values(m, a[g], n)) == NULL)
			return;
		for (i = 0; i < n; i++, d += w) {
			const unsigned char *r = p + i * size;

			for (j = 0; j < w; j++) {
				float f;

				if (idx[first[g] + j] < 0) {
					d[j] = 0;
				} else if (host_floats) {
					memcpy(&f, r + off[j], sizeof(f));
					d[j] = f;
				} else {
					d[j] = load(r + off[j], t[j], swap);
				}
			}
		}
	}
	for (i = 0; i < n && e->col[0] >= 0; i++) {
		double val[4] = { 0, 0, 0, 0 };

		for (j = 0; j < 4; j++)
			if (e->col[j] >= 0)
				val[j] = load(p + i * size +
				    e->props[e->col[j]].offset,
				    e->props[e->col[j]].type, swap);
		mesh_color(m, e, val);
	}
}

/*
 * Hands one vertex group of the record at record to the job's tap, each
 * component as its property's type stores it.
 */
static void
tap_group(struct qr_job *job, const void *record, enum qr_vector_kind kind,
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
			v[j] = load(p + off[g][j], t[j], swap);
		}
		if (rot == NULL) {
			if (plan->kind[g] == QR_POINTS)
				qr_job_position(job, v);
			if (job->tap != NULL) {
				const void *at[3];
				size_t len[3];

				for (j = 0; j < 3; j++) {
					at[j] = p + off[g][j];
					len[j] = types[t[j]].size;
				}
				tap_group(job, p, plan->kind[g], t, v, NULL,
				    at, len);
			}
			continue;
		}
		if (!rotate_values(rot, plan, g, v, t))
			return 0;
		for (j = 0; j < 3; j++)
			store(p + off[g][j], t[j], v[j], swap);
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
			if (is_integer(q->type))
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
				if (large != NULL && fabs(load(v, t, swap)) >=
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
 * QR_ERR_UNSUPPORTED for a record of more than max bytes that starts on
 * line (ascii), or at the reader's position (binary, line 0).
 */
static qr_status
record_too_long(struct qr_job *job, const struct qr_reader *in, uint64_t line,
    uint64_t max)
{
	qr_diag_limit(&job->diag, line, QR_LIMIT_PLY_RECORD, max,
	    "a longer record");
	if (line == 0) {
		job->diag.offset = in->offset + in->start;
		job->diag.has_offset = 1;
	}
	return QR_ERR_UNSUPPORTED;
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
			mesh_binary_vertices(job->mesh, e, p, n, size, swap);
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

/*
 * The binary vertex element.  Fixed-size records go through the kernel a
 * block at a time when a triple is three consecutive floats or doubles;
 * other layouts, and records with lists, are rotated one by one.
 */
static qr_status
binary_vertices(struct qr_reader *in, struct qr_writer *out,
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
		    off[g][1] == off[g][0] + types[t0].size &&
		    off[g][2] == off[g][1] + types[t0].size;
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
			return record_too_long(job, in, 0, record_max);
		if (size == 0)
			return qr_diag_offset(&job->diag, QR_ERR_PARSE,
			    in->offset + in->start, bad ? "negative list "
			    "count in the vertex element" :
			    "file ends inside the vertex element");
		for (g = 0; g < plan->groups; g++)
			for (j = 0; j < 3; j++)
				o[g][j] = property_offset(e, p,
				    (size_t)plan->idx[g][j], swap);
		if ((st = check_finite(plan, p, 1, size, o, swap, in->offset +
		    in->start, job, NULL)) != QR_OK)
			return st;
		if (!rotate_record(job->rot, plan, p, o, swap, job))
			return qr_diag_offset(&job->diag, QR_ERR_UNSUPPORTED,
			    in->offset + in->start, "a rotated coordinate "
			    "does not fit its type");
		if (job->mesh != NULL)
			mesh_binary_vertex(job->mesh, e, p, swap);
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

/* Copies (or checks) an element of records with lists. */
static qr_status
copy_lists(struct qr_reader *in, struct qr_writer *out, struct qr_job *job,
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
			return record_too_long(job, in, 0, record_max);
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

/* --- ASCII bodies. --- */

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

	while (p < end && is_space(*p)) {
		if (*p == '\n' || (*p == '\r' && (p + 1 == end || p[1] != '\n')))
			(*lines)++;
		p++;
	}
	if (p == end)
		return at_eof ? -1 : 0;
	t->p = p;
	while (p < end && !is_space(*p))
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

/* Checks that an ascii token is a number fit for type t. */
static int
ascii_value(const struct ascii_token *t, enum ply_type type,
    struct qr_num *num)
{
	if (!qr_token_fits(t->p, t->len) ||
	    !qr_num_scan(t->p, t->p + t->len, type != T_FLOAT32, num) ||
	    num->length != t->len)
		return 0;
	if (is_integer(type)) {
		double lo, hi;

		int_range(type, &lo, &hi);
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
			    sizeof(quoted)), types[q->type].name);
			return -1;
		}
		if (faces != NULL)
			qr_geometry_face(faces, vertex_index(num.value));
		if (mesh != NULL)
			qr_mesh_face_corner(mesh, vertex_index(num.value), -1, -1);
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
			tap_group(job, record, plan->kind[g], t, v, f32, at,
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
		if (!rotate_values(job->rot, plan, g, v, t))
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
		if (!fits(rotated->value[j], t))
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
			    sizeof(quoted)), types[q->type].name);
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

			mesh_slots(e, idx);
			for (j = 0; j < 12; j++)
				if (idx[j] >= 0)
					val[j] = nums[prop_tok[idx[j]]].value;
			mesh_vertex(job->mesh, e, val);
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

/* The records of one ascii element. */
static qr_status
ascii_element(struct qr_reader *in, struct qr_writer *out, struct qr_job *job,
    const struct ply_element *e, const struct vertex_plan *plan,
    uint64_t *line)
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
				return record_too_long(job, in, *line,
				    record_max);
			qr_reader_fill(in, have * 2, &st);
			continue;
		}
		in->start = (size_t)(p - in->buf);
	}
	return QR_OK;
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
			mesh_reserve(job->mesh, e, in);
		if (h->format == ASCII)
			st = ascii_element(in, out, job, e,
			    is_vertex ? plan : NULL, &line);
		else if (is_vertex)
			st = binary_vertices(in, out, job, plan, swap);
		else if (e->fixed)
			st = copy_fixed(in, out, job, e);
		else
			st = copy_lists(in, out, job, e, swap);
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

	if ((st = parse_header(in, &h, job)) != QR_OK)
		goto done;
	if ((st = plan_vertices(&h, job->rot, &plan, &job->diag)) != QR_OK) {
		/*
		 * Exit status 3 is for valid input only: check the body in a
		 * collecting pass first, so a malformed file still gives 1.
		 */
		struct qr_job check = *job;

		if (st != QR_ERR_UNSUPPORTED)
			goto done;
		/* The vertex element is then checked as a plain element. */
		check.rot = NULL;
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
		mesh_header(job->mesh, &h);
	in->start += h.length;
	st = body(in, out, job, &h, &plan);
done:
	header_free(&h);
	return st;
}
