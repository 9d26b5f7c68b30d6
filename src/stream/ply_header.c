/*
 * The PLY header: its lines split into words, the format, each element
 * and its properties checked as they come, and then each element's
 * layout (record offsets, and where the vertex element keeps its
 * positions, normals, texture coordinates and colours).  The header
 * itself is copied byte for byte by ply.c.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "ply_internal.h"

static enum ply_type
type_named(const char *s, size_t n)
{
	size_t i;

	for (i = 0; i < sizeof(ply_types) / sizeof(ply_types[0]); i++)
		if ((strlen(ply_types[i].name) == n &&
		    memcmp(ply_types[i].name, s, n) == 0) ||
		    (strlen(ply_types[i].alias) == n &&
		    memcmp(ply_types[i].alias, s, n) == 0))
			return (enum ply_type)i;
	return T_NONE;
}

void
ply_header_free(struct ply_header *h)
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
		while (i < len && ply_is_space(line[i]))
			i++;
		if (i == len)
			break;
		if (n == max)
			return max + 1;
		w[n] = line + i;
		while (i < len && !ply_is_space(line[i]))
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
		e->record_size += ply_types[p->type].size;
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
		    !ply_is_integer(prop.count_type))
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

qr_status
ply_parse_header(struct qr_reader *in, struct ply_header *h, struct qr_job *job)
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
