/*
 * GLB output of a finished mesh; see mesh_write.h.  The document is
 * small and fixed in shape, so quatrot writes it itself rather than
 * building a tinygltf model only to serialize it.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io.h"
#include "mesh_write.h"

enum { ARRAY_BUFFER = 34962, ELEMENT_ARRAY_BUFFER = 34963 };
enum { FLOAT = 5126, UNSIGNED_SHORT = 5123, UNSIGNED_INT = 5125 };

/* One attribute or the indices: a view of the buffer and its accessor. */
struct section {
	const char	*attribute;	/* NULL for the indices */
	const char	*type;		/* "VEC3", "SCALAR", ... */
	int		 component;	/* FLOAT, ... */
	int		 values;	/* per element */
	size_t		 count, offset, length;
	float		 min[3], max[3];	/* POSITION only */
};

/* What a document holds: its sections and the buffer's length. */
struct plan {
	struct section	 s[5];
	size_t		 n, length;
};

/* Values are converted and handed over this many at a time. */
#define CHUNK	4096

/* Appends the string t to b. */
static void
put_text(struct qr_buf *b, const char *t)
{
	qr_buf_put(b, t, strlen(t));
}

/* Appends the JSON of the accessor and view of s (number k) to json. */
static void
describe(struct qr_buf *accessors, struct qr_buf *views,
    const struct section *s, size_t k)
{
	char text[512];
	int n;

	n = snprintf(text, sizeof(text), "%s{\"buffer\":0,\"byteOffset\":%zu,"
	    "\"byteLength\":%zu,\"target\":%d}", k > 0 ? "," : "",
	    s->offset, s->length, s->attribute != NULL ? ARRAY_BUFFER :
	    ELEMENT_ARRAY_BUFFER);
	qr_buf_put(views, text, (size_t)n);
	n = snprintf(text, sizeof(text), "%s{\"bufferView\":%zu,"
	    "\"componentType\":%d,\"count\":%zu,\"type\":\"%s\"",
	    k > 0 ? "," : "", k, s->component, s->count, s->type);
	qr_buf_put(accessors, text, (size_t)n);
	if (s->attribute != NULL && strcmp(s->attribute, "POSITION") == 0) {
		n = snprintf(text, sizeof(text), ",\"min\":[%.9g,%.9g,%.9g],"
		    "\"max\":[%.9g,%.9g,%.9g]", (double)s->min[0],
		    (double)s->min[1], (double)s->min[2], (double)s->max[0],
		    (double)s->max[1], (double)s->max[2]);
		qr_buf_put(accessors, text, (size_t)n);
	}
	qr_buf_put(accessors, "}", 1);
}

/* The bounds of the positions as the floats written. */
static void
position_bounds(const struct qr_mesh *m, struct section *s)
{
	const struct qr_array *p = &m->positions;
	size_t i;
	int j;

	for (j = 0; j < 3 && p->count > 0; j++)
		s->min[j] = s->max[j] = (float)qr_mesh_number(m, p,
		    (size_t)j);
	for (i = 1; i < p->count; i++)
		for (j = 0; j < 3; j++) {
			float f = (float)qr_mesh_number(m, p, 3 * i +
			    (size_t)j);

			s->min[j] = f < s->min[j] ? f : s->min[j];
			s->max[j] = f > s->max[j] ? f : s->max[j];
		}
}

/*
 * Whether m's normals can be written: none is zero, which glTF cannot
 * hold (each counted in out), and how many are not of unit length.
 */
static int
normals_fit(const struct qr_mesh *m, struct qr_mesh_written *out)
{
	size_t i;

	for (i = 0; i < m->normals.count; i++) {
		double n[3], len;

		qr_mesh_get(m, &m->normals, i, n);
		len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);

		out->zero_normals += len == 0;
		out->normalized += len != 0 && fabs(len - 1) > 1e-6;
	}
	return m->normals.count > 0 && out->zero_normals == 0;
}

/* Adds a section of count elements of values components of size bytes. */
static void
add_section(struct plan *pl, const char *attribute, const char *type,
    int component, int values, size_t size, size_t count)
{
	struct section *s = &pl->s[pl->n++];

	memset(s, 0, sizeof(*s));
	s->attribute = attribute;
	s->type = type;
	s->component = component;
	s->values = values;
	s->count = count;
	s->offset = pl->length;
	s->length = count * (size_t)values * size;
	pl->length += (s->length + 3) & ~(size_t)3;
}

/* What m's document holds, counted in out. */
static void
plan_sections(const struct qr_mesh *m, struct plan *pl,
    struct qr_mesh_written *out)
{
	size_t nv = m->positions.count;

	pl->n = pl->length = 0;
	add_section(pl, "POSITION", "VEC3", FLOAT, 3, 4, nv);
	position_bounds(m, &pl->s[0]);
	if (normals_fit(m, out))
		add_section(pl, "NORMAL", "VEC3", FLOAT, 3, 4, nv);
	if (m->texcoords.count > 0)
		add_section(pl, "TEXCOORD_0", "VEC2", FLOAT, 2, 4, nv);
	if (m->colors.count > 0)
		add_section(pl, "COLOR_0", m->has_alpha ? "VEC4" : "VEC3",
		    FLOAT, m->has_alpha ? 4 : 3, 4, nv);
	if (m->faces.count > 0)
		add_section(pl, NULL, "SCALAR", nv > 65535 ? UNSIGNED_INT :
		    UNSIGNED_SHORT, 1, nv > 65535 ? 4 : 2, m->corners.count);
}

/*
 * Elements [i, i + n) of attribute section s as floats into out
 * (n * s->values of them).
 */
static void
attribute_values(const struct qr_mesh *m, const struct section *s, size_t i,
    size_t n, float *out)
{
	const float *c;
	size_t k;
	int j;

	switch (s->attribute[0]) {
	case 'P':
		if (!m->doubles) {
			memcpy(out, (const float *)m->positions.data + 3 * i,
			    3 * n * sizeof(float));
			break;
		}
		for (k = 0; k < 3 * n; k++)
			out[k] = (float)qr_mesh_number(m, &m->positions,
			    3 * i + k);
		break;
	case 'N':
		for (k = 0; k < n; k++) {
			double p[3], len;

			qr_mesh_get(m, &m->normals, i + k, p);
			len = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
			for (j = 0; j < 3; j++)
				out[3 * k + j] = (float)(p[j] / len);
		}
		break;
	case 'T':
		/* glTF's texture origin is the top left, OBJ's and PLY's
		 * the bottom left. */
		for (k = 0; k < n; k++) {
			double p[2];

			qr_mesh_get(m, &m->texcoords, i + k, p);
			out[2 * k] = (float)p[0];
			out[2 * k + 1] = (float)(1 - p[1]);
		}
		break;
	default:
		c = (const float *)m->colors.data + 4 * i;
		for (k = 0; k < n; k++, c += 4)
			memcpy(out + k * (size_t)s->values, c,
			    (size_t)s->values * sizeof(float));
		break;
	}
}

/* Hands section s's bytes, padded to 4, to put a chunk at a time. */
static void
emit(const struct qr_mesh *m, const struct section *s, qr_mesh_put put,
    void *ctx)
{
	union {
		float		f[CHUNK];
		uint32_t	u32[CHUNK];
		uint16_t	u16[CHUNK];
	} chunk;
	const uint32_t *c = m->corners.data;
	size_t i, k, n, per = CHUNK / (size_t)s->values;
	static const unsigned char zero[4] = { 0, 0, 0, 0 };

	for (i = 0; i < s->count; i += n) {
		n = s->count - i < per ? s->count - i : per;
		if (s->attribute != NULL) {
			attribute_values(m, s, i, n, chunk.f);
			put(ctx, chunk.f, n * (size_t)s->values * 4);
		} else if (s->component == UNSIGNED_SHORT) {
			for (k = 0; k < n; k++)
				chunk.u16[k] = (uint16_t)c[i + k];
			put(ctx, chunk.u16, n * 2);
		} else {
			put(ctx, c + i, n * 4);
		}
	}
	if (s->length % 4 != 0)
		put(ctx, zero, 4 - s->length % 4);
}

/* Appends base64 of what is put to a qr_buf, three bytes at a time. */
struct base64 {
	struct qr_buf	*out;
	unsigned char	 held[3];
	size_t		 n;
};

static void
base64_flush(struct base64 *b)
{
	static const char digit[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZ"
	    "abcdefghijklmnopqrstuvwxyz0123456789+/";
	uint32_t v;
	char q[4];

	if (b->n == 0)
		return;
	v = (uint32_t)b->held[0] << 16 | (b->n > 1 ?
	    (uint32_t)b->held[1] << 8 : 0) | (b->n > 2 ? b->held[2] : 0);
	q[0] = digit[v >> 18];
	q[1] = digit[(v >> 12) & 63];
	q[2] = b->n > 1 ? digit[(v >> 6) & 63] : '=';
	q[3] = b->n > 2 ? digit[v & 63] : '=';
	qr_buf_put(b->out, q, 4);
	b->n = 0;
}

static void
base64_put(void *ctx, const void *data, size_t len)
{
	struct base64 *b = ctx;
	const unsigned char *p = data;
	size_t i;

	for (i = 0; i < len; i++) {
		b->held[b->n++] = p[i];
		if (b->n == 3)
			base64_flush(b);
	}
}

/*
 * The JSON of m's document (planned as pl) into json.  The buffer is the
 * GLB's BIN chunk (uri NULL), the file uri names, or a data: URI (uri "")
 * of the sections themselves.
 */
static void
document(const struct qr_mesh *m, const struct plan *pl,
    const char *generator, const char *uri, struct qr_buf *json)
{
	struct qr_buf acc = { NULL, 0, 0, 0 }, views = { NULL, 0, 0, 0 };
	size_t k, attrs = 0;
	char text[256];
	int len;

	/* An empty mesh is a scene without nodes (an empty list is not
	 * valid). */
	len = snprintf(text, sizeof(text), "{\"asset\":{\"version\":\"2.0\","
	    "\"generator\":\"%s\"},\"scene\":0,\"scenes\":[{%s}]",
	    generator, m->positions.count > 0 ? "\"nodes\":[0]" : "");
	qr_buf_put(json, text, (size_t)len);
	if (m->positions.count > 0) {
		for (k = 0; k < pl->n; k++)
			describe(&acc, &views, &pl->s[k], k);
		put_text(json, ",\"nodes\":[{\"mesh\":0}],\"meshes\":[{"
		    "\"primitives\":[{\"attributes\":{");
		for (k = 0; k < pl->n; k++) {
			if (pl->s[k].attribute == NULL)
				continue;
			len = snprintf(text, sizeof(text), "%s\"%s\":%zu",
			    attrs++ > 0 ? "," : "", pl->s[k].attribute, k);
			qr_buf_put(json, text, (size_t)len);
		}
		len = m->faces.count > 0 ? snprintf(text, sizeof(text),
		    "},\"indices\":%zu,\"mode\":4}]}]", pl->n - 1) :
		    snprintf(text, sizeof(text), "},\"mode\":0}]}]");
		qr_buf_put(json, text, (size_t)len);
		put_text(json, ",\"accessors\":[");
		qr_buf_put(json, acc.data, acc.len);
		put_text(json, "],\"bufferViews\":[");
		qr_buf_put(json, views.data, views.len);
		len = snprintf(text, sizeof(text), "],\"buffers\":[{"
		    "\"byteLength\":%zu", pl->length);
		qr_buf_put(json, text, (size_t)len);
		if (uri != NULL && uri[0] != '\0') {
			/* The name is the output's, made of plain
			 * characters by the caller. */
			put_text(json, ",\"uri\":\"");
			put_text(json, uri);
			put_text(json, "\"");
		} else if (uri != NULL) {
			struct base64 b = { json, { 0, 0, 0 }, 0 };

			put_text(json, ",\"uri\":\"data:application/"
			    "octet-stream;base64,");
			for (k = 0; k < pl->n; k++)
				emit(m, &pl->s[k], base64_put, &b);
			base64_flush(&b);
			put_text(json, "\"");
		}
		put_text(json, "}]");
	}
	qr_buf_put(json, "}", 1);
	json->failed |= acc.failed || views.failed;
	qr_buf_free(&acc);
	qr_buf_free(&views);
}

/* The 32-bit little-endian value v, handed to put. */
static void
put_u32(qr_mesh_put put, void *ctx, uint32_t v)
{
	unsigned char le[4] = { (unsigned char)v, (unsigned char)(v >> 8),
	    (unsigned char)(v >> 16), (unsigned char)(v >> 24) };

	put(ctx, le, 4);
}

qr_status
qr_mesh_write_glb(const struct qr_mesh *m, const char *generator,
    qr_mesh_put put, void *ctx, struct qr_mesh_written *out)
{
	struct qr_buf json = { NULL, 0, 0, 0 };
	struct plan pl = { .n = 0, .length = 0 };
	size_t k, bin;

	memset(out, 0, sizeof(*out));
	if (!qr_mesh_fits_float(m))
		return QR_ERR_UNSUPPORTED;
	if (m->positions.count > 0)
		plan_sections(m, &pl, out);
	document(m, &pl, generator, NULL, &json);
	while (json.len % 4 != 0)
		qr_buf_put(&json, " ", 1);
	bin = pl.length;
	if (json.failed || 28 + json.len + bin > UINT32_MAX) {
		qr_buf_free(&json);
		return json.failed ? QR_ERR_NOMEM : QR_ERR_UNSUPPORTED;
	}
	put(ctx, "glTF", 4);
	put_u32(put, ctx, 2);
	put_u32(put, ctx, (uint32_t)(12 + 8 + json.len + (bin > 0 ?
	    8 + bin : 0)));
	put_u32(put, ctx, (uint32_t)json.len);
	put(ctx, "JSON", 4);
	put(ctx, json.data, json.len);
	if (bin > 0) {
		put_u32(put, ctx, (uint32_t)bin);
		put(ctx, "BIN\0", 4);
		for (k = 0; k < pl.n; k++)
			emit(m, &pl.s[k], put, ctx);
	}
	out->len = 20 + json.len + (bin > 0 ? 8 + bin : 0);
	qr_buf_free(&json);
	return QR_OK;
}

qr_status
qr_mesh_write_gltf(const struct qr_mesh *m, const char *generator,
    const char *bin_uri, qr_mesh_put put_bin, void *ctx,
    struct qr_mesh_written *out)
{
	struct qr_buf json = { NULL, 0, 0, 0 };
	struct plan pl = { .n = 0, .length = 0 };
	size_t k;

	memset(out, 0, sizeof(*out));
	if (!qr_mesh_fits_float(m))
		return QR_ERR_UNSUPPORTED;
	if (m->positions.count > 0)
		plan_sections(m, &pl, out);
	document(m, &pl, generator, bin_uri != NULL ? bin_uri : "", &json);
	qr_buf_put(&json, "\n", 1);
	if (json.failed) {
		qr_buf_free(&json);
		return QR_ERR_NOMEM;
	}
	for (k = 0; k < pl.n && bin_uri != NULL; k++)
		emit(m, &pl.s[k], put_bin, ctx);
	out->data = (unsigned char *)json.data;
	out->len = json.len;
	return QR_OK;
}
