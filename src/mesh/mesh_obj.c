/*
 * OBJ output of a finished mesh; see mesh_write.h.  quatrot writes OBJ
 * itself: OpenMesh's OBJ writer prints fixed-point numbers (1.5e-12
 * becomes 0.000000), fails on vertex colours and writes texture
 * coordinates of garbage for faces that have none.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io.h"
#include "mesh_write.h"
#include "numtext.h"

/*
 * Appends the statement word, the count numbers of vector i of m's array
 * a (each the shortest text of its float or double, as m stores them)
 * and the floats of tail (a colour, NULL for none) to b.
 */
static void
statement(struct qr_buf *b, const char *word, const struct qr_mesh *m,
    const struct qr_array *a, size_t i, int count, const float *tail,
    int digits)
{
	int float_digits = digits > 9 ? 9 : digits;
	char *w = qr_buf_reserve(b, 8 + (size_t)(count + 3) *
	    (QR_NUM_MAX + 1));
	size_t n = strlen(word), k;

	if (w == NULL)
		return;
	memcpy(w, word, n);
	for (k = 0; k < (size_t)count; k++) {
		const size_t at = (size_t)count * i + k;

		w[n++] = ' ';
		n += m->doubles ?
		    qr_num_format_f64(((const double *)a->data)[at], digits,
		    w + n) : qr_num_format_f32(((const float *)a->data)[at],
		    float_digits, w + n);
	}
	for (k = 0; k < 3 && tail != NULL; k++) {
		w[n++] = ' ';
		n += qr_num_format_f32(tail[k], float_digits, w + n);
	}
	w[n++] = '\n';
	b->len += n;
}

/* Appends face corner v (0-based) in the form the mesh's arrays need. */
static void
corner(struct qr_buf *b, const struct qr_mesh *m, uint32_t v)
{
	char num[32];
	int n;
	unsigned long long i = (unsigned long long)v + 1;

	if (m->texcoords.count > 0 && m->normals.count > 0)
		n = snprintf(num, sizeof(num), " %llu/%llu/%llu", i, i, i);
	else if (m->texcoords.count > 0)
		n = snprintf(num, sizeof(num), " %llu/%llu", i, i);
	else if (m->normals.count > 0)
		n = snprintf(num, sizeof(num), " %llu//%llu", i, i);
	else
		n = snprintf(num, sizeof(num), " %llu", i);
	qr_buf_put(b, num, (size_t)n);
}

qr_status
qr_mesh_write_obj(const struct qr_mesh *m, int digits,
    const char *generator, struct qr_mesh_written *out)
{
	const float *col = m->colors.data;
	const uint32_t *faces = m->faces.data;
	const uint32_t *c = m->corners.data;
	struct qr_buf b = { NULL, 0, 0, 0 };
	size_t i, f, k, at = 0;
	char line[160];
	int n;

	memset(out, 0, sizeof(*out));
	n = snprintf(line, sizeof(line), "# written by %s\n", generator);
	qr_buf_put(&b, line, (size_t)n);
	for (i = 0; i < m->positions.count; i++)
		statement(&b, "v", m, &m->positions, i, 3, m->colors.count > 0 ?
		    col + 4 * i : NULL, digits);
	for (i = 0; i < m->texcoords.count; i++)
		statement(&b, "vt", m, &m->texcoords, i, 2, NULL, digits);
	for (i = 0; i < m->normals.count; i++)
		statement(&b, "vn", m, &m->normals, i, 3, NULL, digits);
	for (f = 0; f < m->faces.count; at += faces[f], f++) {
		qr_buf_put(&b, "f", 1);
		for (k = 0; k < faces[f]; k++)
			corner(&b, m, c[at + k]);
		qr_buf_put(&b, "\n", 1);
	}
	if (b.failed) {
		qr_buf_free(&b);
		return QR_ERR_NOMEM;
	}
	out->data = (unsigned char *)b.data;
	out->len = b.len;
	return QR_OK;
}
