/*
 * The mesh a conversion builds from a PLY file (job->mesh): what the
 * header says it loses, room reserved for a binary element, and each
 * vertex's position, normal, texture coordinate and colour handed to it,
 * from ascii values or from binary records one at a time or a block at
 * a time.
 */
#include <stdint.h>
#include <string.h>
#include <sys/stat.h>

#include "ply_internal.h"

void
ply_mesh_slots(const struct ply_element *e, int idx[12])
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

	if (ply_is_integer(t)) {
		ply_int_range(t, &lo, &hi);
		v /= hi;
	}
	return !(v > 0) ? 0 : v >= 1 ? 1 : (float)v;
}

void
ply_mesh_header(struct qr_mesh *m, const struct ply_header *h)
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
		ply_mesh_slots(e, idx);
		for (k = 0; k < e->nprops; k++) {
			/* The slot property k fills, 12 for none. */
			for (j = 0; j < 12 && (idx[j] != (int)k ||
			    strcmp(e->name, "vertex") != 0); j++)
				;
			if (j == 12 && (int)k != e->faces)
				m->extra.custom++;
			/* Colours are fractions: a float holds them.  A
			 * double is kept as one; so is a 32-bit integer,
			 * which a float cannot hold exactly, though the
			 * format stores it as no fraction. */
			if (j < 8 && e->props[k].type == T_FLOAT64)
				qr_mesh_widen(m, 1);
			else if (j < 8 && ply_types[e->props[k].type].size ==
			    4 && e->props[k].type != T_FLOAT32)
				qr_mesh_widen(m, 0);
		}
	}
}

qr_status
ply_mesh_placeable(const struct ply_header *h, struct qr_diag *d)
{
	size_t i;

	for (i = 0; i < h->nelems; i++) {
		const struct ply_element *e = &h->elems[i];

		if (strcmp(e->name, "vertex") == 0 && e->count > 0 &&
		    (e->pos[0] < 0 || e->pos[1] < 0 || e->pos[2] < 0))
			return qr_diag_set(d, QR_ERR_UNSUPPORTED, h->lines,
			    "the vertex element has no x, y and z: its %llu "
			    "vertices have no position to convert",
			    (unsigned long long)e->count);
	}
	return QR_OK;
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

void
ply_mesh_vertex(struct qr_mesh *m, const struct ply_element *e,
    const double val[12])
{
	qr_mesh_position(m, val);
	if (e->nrm[0] >= 0 && e->nrm[1] >= 0 && e->nrm[2] >= 0)
		qr_mesh_normal(m, val + 3);
	if (e->tex[0] >= 0 && e->tex[1] >= 0)
		qr_mesh_texcoord(m, val + 6);
	mesh_color(m, e, val + 8);
}

void
ply_mesh_binary_vertex(struct qr_mesh *m, const struct ply_element *e,
    const unsigned char *p, int swap)
{
	double val[12] = { 0 };
	int idx[12], j;

	ply_mesh_slots(e, idx);
	/* A fixed-size record has its offsets in the header's layout. */
	for (j = 0; j < 12; j++)
		if (idx[j] >= 0)
			val[j] = ply_load(p + (e->fixed ?
			    e->props[idx[j]].offset : ply_property_offset(e, p,
			    (size_t)idx[j], swap)), e->props[idx[j]].type,
			    swap);
	ply_mesh_vertex(m, e, val);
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

void
ply_mesh_reserve(struct qr_mesh *m, const struct ply_element *e,
    const struct qr_reader *in)
{
	uint64_t left = bytes_left(in), least;
	size_t n = (size_t)e->count;

	if (e->count > SIZE_MAX / 4)
		return;
	if (e->faces >= 0) {
		const struct ply_property *q = &e->props[e->faces];

		least = ply_types[q->count_type].size +
		    3 * ply_types[q->type].size;
		if (e->count <= left / least && qr_mesh_reserve(m, &m->faces,
		    n))
			(void)qr_mesh_reserve(m, &m->corners, 3 * n);
		return;
	}
	if (strcmp(e->name, "vertex") != 0 || !e->fixed ||
	    e->record_size == 0 || e->count > left / e->record_size ||
	    !qr_mesh_reserve(m, &m->positions, n))
		return;
	if (e->nrm[0] >= 0 && e->nrm[1] >= 0 && e->nrm[2] >= 0)
		(void)qr_mesh_reserve(m, &m->normals, n);
	if (e->tex[0] >= 0 && e->tex[1] >= 0)
		(void)qr_mesh_reserve(m, &m->texcoords, n);
	if (e->col[0] >= 0 && e->col[1] >= 0 && e->col[2] >= 0)
		(void)qr_mesh_reserve(m, &m->colors, n);
}

void
ply_mesh_binary_vertices(struct qr_mesh *m, const struct ply_element *e,
    const unsigned char *p, size_t n, size_t size, int swap)
{
	struct qr_array *a[3] = { &m->positions, &m->normals, &m->texcoords };
	static const int first[3] = { 0, 3, 6 }, width[3] = { 3, 3, 2 };
	int idx[12], g, j;
	size_t i;

	ply_mesh_slots(e, idx);
	for (g = 0; g < 3; g++) {
		size_t off[3] = { 0, 0, 0 };
		enum ply_type t[3] = { T_FLOAT32, T_FLOAT32, T_FLOAT32 };
		int w = width[g], present = 0, host_floats = !swap;
		double *d = NULL;
		float *f32 = NULL;
		void *to;

		for (j = 0; j < w; j++) {
			int k = idx[first[g] + j];

			if (k < 0)
				continue;
			present++;
			off[j] = e->props[k].offset;
			t[j] = e->props[k].type;
			host_floats &= t[j] == T_FLOAT32;
		}
		/* A position is added with what it has, as ply_mesh_vertex()
		 * adds it; a normal or texture coordinate only whole. */
		if (g > 0 && present < w)
			continue;
		if ((to = qr_mesh_values(m, a[g], n)) == NULL)
			return;
		if (m->doubles)
			d = to;
		else
			f32 = to;
		for (i = 0; i < n; i++) {
			const unsigned char *r = p + i * size;

			for (j = 0; j < w; j++) {
				int has = idx[first[g] + j] >= 0;
				float f = 0;
				double v = 0;

				if (has && host_floats)
					memcpy(&f, r + off[j], sizeof(f));
				else if (has)
					f = (float)(v = ply_load(r + off[j],
					    t[j], swap));
				/* A float is stored as read; a mesh of
				 * doubles holds every type exactly. */
				if (f32 != NULL)
					f32[w * i + j] = f;
				else
					d[w * i + j] = host_floats ? (double)f : v;
			}
		}
	}
	for (i = 0; i < n && e->col[0] >= 0; i++) {
		double val[4] = { 0, 0, 0, 0 };

		for (j = 0; j < 4; j++)
			if (e->col[j] >= 0)
				val[j] = ply_load(p + i * size +
				    e->props[e->col[j]].offset,
				    e->props[e->col[j]].type, swap);
		mesh_color(m, e, val);
	}
}
