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

/* One attribute or the indices: a view of the BIN chunk and its accessor. */
struct section {
	const char	*attribute;	/* NULL for the indices */
	const char	*type;		/* "VEC3", "SCALAR", ... */
	int		 component;	/* FLOAT, ... */
	size_t		 count, offset, length;
	float		 min[3], max[3];	/* POSITION only */
};

/* Appends the byte with to b until its length is a multiple of 4. */
static void
pad(struct qr_buf *b, char with)
{
	while (b->len % 4 != 0)
		qr_buf_put(b, &with, 1);
}

/* Appends count vectors of n floats, converted from doubles, to bin. */
static void
put_floats(struct qr_buf *bin, const double *v, size_t count, int n)
{
	size_t i;

	for (i = 0; i < count * (size_t)n; i++) {
		float f = (float)v[i];

		qr_buf_put(bin, &f, sizeof(f));
	}
}

/*
 * Appends the normals, each made unit length, to bin; returns 0 (nothing
 * appended) if one is zero, which glTF cannot hold.
 */
static int
put_normals(struct qr_buf *bin, const struct qr_mesh *m,
    struct qr_mesh_written *out)
{
	const double *n = m->normals.data;
	size_t i;
	int j;

	for (i = 0; i < m->normals.count; i++)
		if (!(n[3 * i] != 0 || n[3 * i + 1] != 0 || n[3 * i + 2] != 0)) {
			out->zero_normals++;
		}
	if (out->zero_normals > 0)
		return 0;
	for (i = 0; i < m->normals.count; i++) {
		double len = sqrt(n[3 * i] * n[3 * i] + n[3 * i + 1] *
		    n[3 * i + 1] + n[3 * i + 2] * n[3 * i + 2]);
		float f[3];

		for (j = 0; j < 3; j++)
			f[j] = (float)(n[3 * i + j] / len);
		if (fabs(len - 1) > 1e-6)
			out->normalized++;
		qr_buf_put(bin, f, sizeof(f));
	}
	return 1;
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
	const double *p = m->positions.data;
	size_t i;
	int j;

	for (i = 0; i < m->positions.count; i++)
		for (j = 0; j < 3; j++) {
			float f = (float)p[3 * i + j];

			if (i == 0 || f < s->min[j])
				s->min[j] = f;
			if (i == 0 || f > s->max[j])
				s->max[j] = f;
		}
}

/* Appends the sections' data to bin, recording each in s[]; returns how many. */
static size_t
put_sections(struct qr_buf *bin, const struct qr_mesh *m, struct section *s,
    struct qr_mesh_written *out)
{
	size_t n = 0, i, nv = m->positions.count;
	const float *c = m->colors.data;
	const struct qr_mesh_corner *corners = m->corners.data;

	s[n] = (struct section){ "POSITION", "VEC3", FLOAT, nv, 0, 0,
	    { 0, 0, 0 }, { 0, 0, 0 } };
	position_bounds(m, &s[n]);
	put_floats(bin, m->positions.data, nv, 3);
	s[n].length = bin->len - s[n].offset;
	n++;
	if (m->normals.count > 0) {
		s[n] = (struct section){ "NORMAL", "VEC3", FLOAT, nv, bin->len,
		    0, { 0, 0, 0 }, { 0, 0, 0 } };
		if (put_normals(bin, m, out)) {
			s[n].length = bin->len - s[n].offset;
			n++;
		}
	}
	if (m->texcoords.count > 0) {
		const double *t = m->texcoords.data;

		s[n] = (struct section){ "TEXCOORD_0", "VEC2", FLOAT, nv,
		    bin->len, 0, { 0, 0, 0 }, { 0, 0, 0 } };
		/* glTF's texture origin is the top left, OBJ's and PLY's the
		 * bottom left. */
		for (i = 0; i < nv; i++) {
			float uv[2] = { (float)t[2 * i],
			    (float)(1 - t[2 * i + 1]) };

			qr_buf_put(bin, uv, sizeof(uv));
		}
		s[n].length = bin->len - s[n].offset;
		n++;
	}
	if (m->colors.count > 0) {
		int k = m->has_alpha ? 4 : 3;

		s[n] = (struct section){ "COLOR_0", k == 4 ? "VEC4" : "VEC3",
		    FLOAT, nv, bin->len, 0, { 0, 0, 0 }, { 0, 0, 0 } };
		for (i = 0; i < nv; i++)
			qr_buf_put(bin, c + 4 * i, (size_t)k * sizeof(float));
		s[n].length = bin->len - s[n].offset;
		n++;
	}
	if (m->faces.count > 0) {
		int wide = nv > 65535;

		s[n] = (struct section){ NULL, "SCALAR", wide ? UNSIGNED_INT :
		    UNSIGNED_SHORT, m->corners.count, bin->len, 0,
		    { 0, 0, 0 }, { 0, 0, 0 } };
		for (i = 0; i < m->corners.count; i++) {
			uint32_t v32 = (uint32_t)corners[i].v;
			uint16_t v16 = (uint16_t)corners[i].v;

			if (wide)
				qr_buf_put(bin, &v32, sizeof(v32));
			else
				qr_buf_put(bin, &v16, sizeof(v16));
		}
		s[n].length = bin->len - s[n].offset;
		pad(bin, 0);
		n++;
	}
	return n;
}

/* Appends the string t to b. */
static void
put_text(struct qr_buf *b, const char *t)
{
	qr_buf_put(b, t, strlen(t));
}

/* Appends the 32-bit little-endian value v to b. */
static void
put_u32(struct qr_buf *b, uint32_t v)
{
	unsigned char le[4] = { (unsigned char)v, (unsigned char)(v >> 8),
	    (unsigned char)(v >> 16), (unsigned char)(v >> 24) };

	qr_buf_put(b, le, 4);
}

/* Appends the base64 of data[0, n) to b. */
static void
put_base64(struct qr_buf *b, const unsigned char *data, size_t n)
{
	static const char digit[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZ"
	    "abcdefghijklmnopqrstuvwxyz0123456789+/";
	size_t i;

	for (i = 0; i < n; i += 3) {
		uint32_t v = (uint32_t)data[i] << 16 | (i + 1 < n ?
		    (uint32_t)data[i + 1] << 8 : 0) | (i + 2 < n ?
		    data[i + 2] : 0);
		char q[4] = { digit[v >> 18], digit[(v >> 12) & 63],
		    i + 1 < n ? digit[(v >> 6) & 63] : '=',
		    i + 2 < n ? digit[v & 63] : '=' };

		qr_buf_put(b, q, 4);
	}
}

/*
 * The JSON of m's document into json and its buffer into bin.  The buffer
 * is the GLB's BIN chunk (uri NULL), the file uri names, or a data: URI
 * (uri "").
 */
static void
document(const struct qr_mesh *m, const char *generator, const char *uri,
    struct qr_buf *json, struct qr_buf *bin, struct qr_mesh_written *out)
{
	struct qr_buf acc = { NULL, 0, 0, 0 }, views = { NULL, 0, 0, 0 };
	struct section s[5];
	size_t n = 0, k, attrs = 0;
	char text[256];
	int len;

	/* An empty mesh is a scene without nodes (an empty list is not
	 * valid). */
	len = snprintf(text, sizeof(text), "{\"asset\":{\"version\":\"2.0\","
	    "\"generator\":\"%s\"},\"scene\":0,\"scenes\":[{%s}]",
	    generator, m->positions.count > 0 ? "\"nodes\":[0]" : "");
	qr_buf_put(json, text, (size_t)len);
	if (m->positions.count > 0) {
		n = put_sections(bin, m, s, out);
		for (k = 0; k < n; k++)
			describe(&acc, &views, &s[k], k);
		put_text(json, ",\"nodes\":[{\"mesh\":0}],\"meshes\":[{"
		    "\"primitives\":[{\"attributes\":{");
		for (k = 0; k < n; k++) {
			if (s[k].attribute == NULL)
				continue;
			len = snprintf(text, sizeof(text), "%s\"%s\":%zu",
			    attrs++ > 0 ? "," : "", s[k].attribute, k);
			qr_buf_put(json, text, (size_t)len);
		}
		len = m->faces.count > 0 ? snprintf(text, sizeof(text),
		    "},\"indices\":%zu,\"mode\":4}]}]", n - 1) :
		    snprintf(text, sizeof(text), "},\"mode\":0}]}]");
		qr_buf_put(json, text, (size_t)len);
		put_text(json, ",\"accessors\":[");
		qr_buf_put(json, acc.data, acc.len);
		put_text(json, "],\"bufferViews\":[");
		qr_buf_put(json, views.data, views.len);
		len = snprintf(text, sizeof(text), "],\"buffers\":[{"
		    "\"byteLength\":%zu", bin->len);
		qr_buf_put(json, text, (size_t)len);
		if (uri != NULL && uri[0] != '\0') {
			/* The name is the output's, made of plain
			 * characters by the caller. */
			put_text(json, ",\"uri\":\"");
			put_text(json, uri);
			put_text(json, "\"");
		} else if (uri != NULL) {
			put_text(json, ",\"uri\":\"data:application/"
			    "octet-stream;base64,");
			put_base64(json, (const unsigned char *)bin->data,
			    bin->len);
			put_text(json, "\"");
		}
		put_text(json, "}]");
	}
	qr_buf_put(json, "}", 1);
	json->failed |= acc.failed || views.failed;
	qr_buf_free(&acc);
	qr_buf_free(&views);
}

qr_status
qr_mesh_write_glb(const struct qr_mesh *m, const char *generator,
    struct qr_mesh_written *out)
{
	struct qr_buf bin = { NULL, 0, 0, 0 }, json = { NULL, 0, 0, 0 };
	struct qr_buf glb = { NULL, 0, 0, 0 };
	qr_status st = QR_ERR_NOMEM;

	memset(out, 0, sizeof(*out));
	if (!qr_mesh_fits_float(m))
		return QR_ERR_UNSUPPORTED;
	document(m, generator, NULL, &json, &bin, out);
	pad(&json, ' ');
	pad(&bin, 0);
	qr_buf_put(&glb, "glTF", 4);
	put_u32(&glb, 2);
	put_u32(&glb, (uint32_t)(12 + 8 + json.len + (bin.len > 0 ?
	    8 + bin.len : 0)));
	put_u32(&glb, (uint32_t)json.len);
	qr_buf_put(&glb, "JSON", 4);
	qr_buf_put(&glb, json.data, json.len);
	if (bin.len > 0) {
		put_u32(&glb, (uint32_t)bin.len);
		qr_buf_put(&glb, "BIN\0", 4);
		qr_buf_put(&glb, bin.data, bin.len);
	}
	if (!(glb.failed || json.failed || bin.failed) &&
	    bin.len < UINT32_MAX / 2) {
		out->data = (unsigned char *)glb.data;
		out->len = glb.len;
		glb.data = NULL;
		st = QR_OK;
	}
	qr_buf_free(&glb);
	qr_buf_free(&json);
	qr_buf_free(&bin);
	return st;
}

qr_status
qr_mesh_write_gltf(const struct qr_mesh *m, const char *generator,
    const char *bin_uri, struct qr_mesh_written *out,
    struct qr_mesh_written *bin_out)
{
	struct qr_buf bin = { NULL, 0, 0, 0 }, json = { NULL, 0, 0, 0 };

	memset(out, 0, sizeof(*out));
	memset(bin_out, 0, sizeof(*bin_out));
	if (!qr_mesh_fits_float(m))
		return QR_ERR_UNSUPPORTED;
	document(m, generator, bin_uri != NULL ? bin_uri : "", &json, &bin,
	    out);
	qr_buf_put(&json, "\n", 1);
	if (json.failed || bin.failed) {
		qr_buf_free(&json);
		qr_buf_free(&bin);
		return QR_ERR_NOMEM;
	}
	out->data = (unsigned char *)json.data;
	out->len = json.len;
	if (bin_uri != NULL) {
		bin_out->data = (unsigned char *)bin.data;
		bin_out->len = bin.len;
	} else {
		qr_buf_free(&bin);
	}
	return QR_OK;
}
