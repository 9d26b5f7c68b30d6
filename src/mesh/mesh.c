/*
 * A mesh held in memory for conversion (include/quatrot/mesh.h), and the
 * release of what its writers return (mesh_write.h).
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mesh_write.h"
#include "quatrot/mesh.h"

/* Makes room for one more item in a, or sets m->failed. */
static void *
grow(struct qr_mesh *m, struct qr_array *a, size_t size)
{
	return qr_array_grow(a, size, &m->failed);
}

void
qr_mesh_init(struct qr_mesh *m, int per_vertex)
{
	memset(m, 0, sizeof(*m));
	m->per_vertex = per_vertex;
}

void
qr_mesh_free(struct qr_mesh *m)
{
	free(m->positions.data);
	free(m->normals.data);
	free(m->texcoords.data);
	free(m->colors.data);
	free(m->corners.data);
	free(m->refs.data);
	free(m->faces.data);
	qr_mesh_init(m, 0);
}

void
qr_mesh_empty(struct qr_mesh *m)
{
	struct qr_mesh kept = *m;

	qr_mesh_init(m, kept.per_vertex);
	m->positions = kept.positions;
	m->normals = kept.normals;
	m->texcoords = kept.texcoords;
	m->colors = kept.colors;
	m->corners = kept.corners;
	m->refs = kept.refs;
	m->faces = kept.faces;
	m->positions.count = m->normals.count = m->texcoords.count = 0;
	m->colors.count = m->corners.count = m->refs.count = 0;
	m->faces.count = 0;
}

size_t
qr_mesh_vertices(const struct qr_mesh *m)
{
	return m->positions.count;
}

size_t
qr_mesh_faces(const struct qr_mesh *m)
{
	return m->faces.count;
}

void
qr_mesh_position(struct qr_mesh *m, const double p[3])
{
	double *d = grow(m, &m->positions, 3 * sizeof(double));

	if (d != NULL)
		memcpy(d, p, 3 * sizeof(double));
}

void
qr_mesh_normal(struct qr_mesh *m, const double n[3])
{
	double *d = grow(m, &m->normals, 3 * sizeof(double));

	if (d != NULL)
		memcpy(d, n, 3 * sizeof(double));
}

void
qr_mesh_texcoord(struct qr_mesh *m, const double uv[2])
{
	double *d = grow(m, &m->texcoords, 2 * sizeof(double));

	if (d != NULL)
		memcpy(d, uv, 2 * sizeof(double));
}

void
qr_mesh_color(struct qr_mesh *m, const float rgba[4])
{
	float *d = grow(m, &m->colors, 4 * sizeof(float));

	if (d != NULL)
		memcpy(d, rgba, 4 * sizeof(float));
}

/* The size of an item of m's array a. */
static size_t
item_size(const struct qr_mesh *m, const struct qr_array *a)
{
	if (a == &m->colors)
		return 4 * sizeof(float);
	if (a == &m->texcoords)
		return 2 * sizeof(double);
	if (a == &m->positions || a == &m->normals)
		return 3 * sizeof(double);
	return a == &m->refs ? sizeof(struct qr_mesh_ref) : sizeof(uint32_t);
}

void *
qr_mesh_values(struct qr_mesh *m, struct qr_array *a, size_t n)
{
	return qr_array_extend(a, item_size(m, a), n, &m->failed);
}

int
qr_mesh_reserve(struct qr_mesh *m, struct qr_array *a, size_t n)
{
	return qr_array_reserve(a, item_size(m, a), n, &m->failed);
}

uint32_t *
qr_mesh_face_vertices(struct qr_mesh *m, size_t n)
{
	uint32_t *count = grow(m, &m->faces, sizeof(uint32_t));

	if (count == NULL)
		return NULL;
	if (n > UINT32_MAX) {
		m->failed = 1;
		return NULL;
	}
	*count = (uint32_t)n;
	return qr_array_extend(&m->corners, sizeof(uint32_t), n, &m->failed);
}

void
qr_mesh_face_begin(struct qr_mesh *m)
{
	uint32_t *n = grow(m, &m->faces, sizeof(uint32_t));

	if (n != NULL)
		*n = 0;
}

/* An OBJ vt or vn index as stored: -1 for none, INT32_MAX for a bad one. */
static int32_t
ref_index(int64_t i)
{
	return i == -1 ? -1 : i >= 0 && i < INT32_MAX ? (int32_t)i : INT32_MAX;
}

void
qr_mesh_face_corner(struct qr_mesh *m, int64_t v, int64_t t, int64_t n)
{
	uint32_t *c;
	struct qr_mesh_ref *r;

	if (m->faces.count == 0 ||
	    (c = grow(m, &m->corners, sizeof(*c))) == NULL)
		return;
	*c = v >= 0 && v < QR_MESH_NO_VERTEX ? (uint32_t)v :
	    QR_MESH_NO_VERTEX;
	((uint32_t *)m->faces.data)[m->faces.count - 1]++;
	if (m->per_vertex || (t == -1 && n == -1 && m->refs.count == 0))
		return;
	/* The corners before the first with a vt or vn had none. */
	while (m->refs.count < m->corners.count && !m->failed)
		if ((r = grow(m, &m->refs, sizeof(*r))) != NULL)
			r->t = r->n = -1;
	if (m->failed)
		return;
	r = (struct qr_mesh_ref *)m->refs.data + m->refs.count - 1;
	r->t = ref_index(t);
	r->n = ref_index(n);
}

void
qr_mesh_face_end(struct qr_mesh *m)
{
	(void)m;
}

void
qr_mesh_save(const struct qr_mesh *m, struct qr_mesh_mark *k)
{
	k->positions = m->positions.count;
	k->normals = m->normals.count;
	k->texcoords = m->texcoords.count;
	k->colors = m->colors.count;
	k->corners = m->corners.count;
	k->refs = m->refs.count;
	k->faces = m->faces.count;
}

void
qr_mesh_rewind(struct qr_mesh *m, const struct qr_mesh_mark *k)
{
	m->positions.count = k->positions;
	m->normals.count = k->normals;
	m->texcoords.count = k->texcoords;
	m->colors.count = k->colors;
	m->corners.count = k->corners;
	m->refs.count = k->refs;
	m->faces.count = k->faces;
}

/* Appends the items of from to a (both of m's kind a), or sets m->failed. */
static void
append_items(struct qr_mesh *m, struct qr_array *a, const struct qr_array *from)
{
	void *d;

	if (from->count == 0)
		return;
	if ((d = qr_mesh_values(m, a, from->count)) != NULL)
		memcpy(d, from->data, from->count * item_size(m, a));
}

int
qr_mesh_append(struct qr_mesh *m, const struct qr_mesh *part)
{
	uint64_t *sum = (uint64_t *)&m->extra;
	const uint64_t *add = (const uint64_t *)&part->extra;
	struct qr_mesh_ref none = { -1, -1 }, *r;
	size_t i;

	_Static_assert(sizeof(struct qr_mesh_extra) % sizeof(uint64_t) == 0,
	    "struct qr_mesh_extra holds counters only");
	if (part->relative || (m->positions.count > 0 &&
	    part->positions.count > 0 && (m->colors.count > 0) !=
	    (part->colors.count > 0)))
		return 0;
	/*
	 * Once a corner had a vt or vn, every corner after it has refs (see
	 * qr_mesh_face_corner()): where m or the part has them, the corners
	 * of the other that have none get (-1, -1).
	 */
	if (m->refs.count > 0 || part->refs.count > 0) {
		while (m->refs.count < m->corners.count &&
		    (r = grow(m, &m->refs, sizeof(*r))) != NULL)
			*r = none;
		append_items(m, &m->refs, &part->refs);
		while (m->refs.count < m->corners.count +
		    part->corners.count && (r = grow(m, &m->refs,
		    sizeof(*r))) != NULL)
			*r = none;
	}
	append_items(m, &m->positions, &part->positions);
	append_items(m, &m->normals, &part->normals);
	append_items(m, &m->texcoords, &part->texcoords);
	append_items(m, &m->colors, &part->colors);
	append_items(m, &m->corners, &part->corners);
	append_items(m, &m->faces, &part->faces);
	for (i = 0; i < sizeof(m->extra) / sizeof(uint64_t); i++)
		sum[i] += add[i];
	m->has_alpha |= part->has_alpha;
	m->wide |= part->wide;
	m->failed |= part->failed;
	return 1;
}

/* Whether index i names one of count values, or none (-1) at all. */
static int
names_value(int32_t i, size_t count)
{
	return i == -1 || (i >= 0 && (uint64_t)i < count);
}

/*
 * Checks the corners of every face.  Returns the number of the first bad
 * face, or -1.
 */
static int64_t
check_corners(struct qr_mesh *m)
{
	const uint32_t *c = m->corners.data, *faces = m->faces.data;
	struct qr_mesh_ref *r = m->refs.data;
	size_t f, k, at = 0, nv = m->positions.count;

	/* Without refs, the corners alone; the face only for the message. */
	for (k = 0; m->refs.count == 0 && k < m->corners.count; k++)
		if (c[k] >= nv)
			break;
	if (m->refs.count == 0 && k == m->corners.count)
		return -1;
	for (f = 0; f < m->faces.count; f++) {
		for (k = 0; k < faces[f]; k++, at++) {
			if (c[at] >= nv)
				return (int64_t)f;
			if (at >= m->refs.count)
				continue;
			/* As viewers do, a reference to a vt or vn that does
			 * not exist is left out. */
			if (!names_value(r[at].t, m->texcoords.count)) {
				r[at].t = -1;
				m->extra.missing_refs++;
			}
			if (!names_value(r[at].n, m->normals.count)) {
				r[at].n = -1;
				m->extra.missing_refs++;
			}
		}
	}
	return -1;
}

/* A corner's (v, vt, vn). */
struct triple {
	uint32_t	v;
	int32_t		t, n;
};

/*
 * An open-addressed table from a corner triple to its output vertex,
 * grown as triples come: only corners that name a vertex with another vt
 * or vn than its first corner go in, none at all in most meshes.
 */
struct triple_table {
	struct triple	*keys;
	uint32_t	*vertex;	/* QR_MESH_NO_VERTEX: an empty slot */
	size_t		 count, mask;
};

static uint64_t
triple_hash(const struct triple *c)
{
	uint64_t h = (uint64_t)c->v * 0x9e3779b97f4a7c15u;

	h ^= ((uint64_t)(uint32_t)c->t + 1) * 0xc2b2ae3d27d4eb4fu;
	h ^= ((uint64_t)(uint32_t)c->n + 1) * 0x165667b19e3779f9u;
	return h ^ (h >> 29);
}

/*
 * The slot of triple c in t: where it is, or the empty one where it goes.
 */
static size_t
triple_slot(const struct triple_table *t, const struct triple *c)
{
	size_t i = (size_t)triple_hash(c) & t->mask;

	while (t->vertex[i] != QR_MESH_NO_VERTEX && (t->keys[i].v != c->v ||
	    t->keys[i].t != c->t || t->keys[i].n != c->n))
		i = (i + 1) & t->mask;
	return i;
}

/* Makes t twice as large (1024 slots at first), its triples kept. */
static int
triple_grow(struct triple_table *t)
{
	struct triple_table n;
	size_t cap = t->keys == NULL ? 1024 : 2 * (t->mask + 1), i;

	n.keys = malloc(cap * sizeof(*n.keys));
	n.vertex = malloc(cap * sizeof(*n.vertex));
	if (n.keys == NULL || n.vertex == NULL) {
		free(n.keys);
		free(n.vertex);
		return 0;
	}
	n.mask = cap - 1;
	n.count = t->count;
	for (i = 0; i < cap; i++)
		n.vertex[i] = QR_MESH_NO_VERTEX;
	for (i = 0; t->keys != NULL && i <= t->mask; i++) {
		size_t slot;

		if (t->vertex[i] == QR_MESH_NO_VERTEX)
			continue;
		slot = triple_slot(&n, &t->keys[i]);
		n.keys[slot] = t->keys[i];
		n.vertex[slot] = t->vertex[i];
	}
	free(t->keys);
	free(t->vertex);
	*t = n;
	return 1;
}

/* Copies item i of a (size bytes each) to the end of a. */
static int
repeat_item(struct qr_mesh *m, struct qr_array *a, size_t i, size_t size)
{
	void *d = grow(m, a, size);

	if (d == NULL)
		return 0;
	memcpy(d, (char *)a->data + i * size, size);
	return 1;
}

/*
 * Builds a per-vertex array of count values from pool, vertex i taking
 * the value first[i].t (which, 0) or first[i].n (1) names, zeros for -1.
 */
static int
gather(struct qr_mesh *m, struct qr_array *pool,
    const struct qr_mesh_ref *first, int which, size_t count, size_t size)
{
	unsigned char *named;
	char *out;
	size_t i;

	if (pool->count == 0)
		return 1;
	if (count > SIZE_MAX / size || (out = calloc(count ? count : 1,
	    size)) == NULL || (named = calloc(pool->count, 1)) == NULL) {
		if (count <= SIZE_MAX / size)
			free(out);
		m->failed = 1;
		return 0;
	}
	for (i = 0; i < count; i++) {
		int32_t key = which == 0 ? first[i].t : first[i].n;

		if (key < 0)
			continue;
		memcpy(out + i * size, (char *)pool->data + (size_t)key * size,
		    size);
		named[key] = 1;
	}
	/* Every named value is some vertex's: the rest no corner named. */
	for (i = 0; i < pool->count; i++)
		m->extra.unnamed_refs += !named[i];
	free(named);
	free(pool->data);
	pool->data = out;
	pool->count = pool->cap = count;
	return 1;
}

/*
 * Drops a pool (texture coordinates: which 0; normals: 1) that no vertex
 * names, counting its values: the mesh then has none, rather than zeros.
 */
static void
drop_unnamed(struct qr_mesh *m, struct qr_array *pool,
    const struct qr_mesh_ref *first, int which, size_t nv)
{
	size_t i;

	for (i = 0; i < nv; i++)
		if ((which == 0 ? first[i].t : first[i].n) >= 0)
			return;
	m->extra.unnamed_refs += pool->count;
	pool->count = 0;
}

/* Counts the vertices left without a normal or texture coordinate. */
static void
count_missing(struct qr_mesh *m, const struct qr_mesh_ref *first, size_t nv)
{
	size_t i;

	for (i = 0; i < nv; i++) {
		m->extra.no_texcoord += m->texcoords.count > 0 &&
		    first[i].t < 0;
		m->extra.no_normal += m->normals.count > 0 && first[i].n < 0;
	}
}

/* A vertex's first triple before any corner named it. */
#define UNNAMED	(-2)

/*
 * OBJ: gives each distinct (v, vt, vn) its own vertex.  A vertex keeps the
 * triple of the first corner that names it; another triple of the same
 * position gets a new vertex, a copy of the position (and colour).  The
 * corners' refs are then freed.
 */
static qr_status
split_corners(struct qr_mesh *m)
{
	uint32_t *c = m->corners.data;
	const struct qr_mesh_ref *r = m->refs.data;
	size_t nc = m->corners.count, nv = m->positions.count, i;
	/* Each vertex's first (vt, vn), growing as vertices are added. */
	struct qr_array firsts = { NULL, 0, 0 };
	struct qr_mesh_ref *first, unnamed = { UNNAMED, UNNAMED };
	struct triple_table t = { NULL, NULL, 0, 0 };
	int failed = 0;
	qr_status st = QR_ERR_NOMEM;

	if ((first = qr_array_extend(&firsts, sizeof(*first), nv,
	    &failed)) == NULL)
		goto out;
	for (i = 0; i < nv; i++)
		first[i] = unnamed;
	for (i = 0; i < nc; i++) {
		struct triple k = { c[i], i < m->refs.count ? r[i].t : -1,
		    i < m->refs.count ? r[i].n : -1 };
		size_t v = c[i], slot;
		struct qr_mesh_ref *f;

		first = firsts.data;
		if (first[v].t == UNNAMED) {
			first[v].t = k.t;
			first[v].n = k.n;
			continue;
		}
		if (first[v].t == k.t && first[v].n == k.n)
			continue;
		if (2 * (t.count + 1) > (t.keys == NULL ? 0 : t.mask + 1) &&
		    !triple_grow(&t))
			goto out;
		slot = triple_slot(&t, &k);
		if (t.vertex[slot] == QR_MESH_NO_VERTEX) {
			size_t nw = m->positions.count;

			if (nw >= QR_MESH_NO_VERTEX - 1 ||
			    !repeat_item(m, &m->positions, v,
			    3 * sizeof(double)) || (m->colors.count > 0 &&
			    !repeat_item(m, &m->colors, v, 4 * sizeof(float))) ||
			    (f = qr_array_grow(&firsts, sizeof(*f),
			    &failed)) == NULL)
				goto out;
			t.keys[slot] = k;
			t.vertex[slot] = (uint32_t)nw;
			t.count++;
			f->t = k.t;
			f->n = k.n;
			m->split++;
		}
		c[i] = t.vertex[slot];
	}
	/* The refs are done with: freed before the pools are gathered. */
	free(m->refs.data);
	memset(&m->refs, 0, sizeof(m->refs));
	nv = m->positions.count;
	first = firsts.data;
	for (i = 0; i < nv; i++)
		if (first[i].t == UNNAMED)
			first[i].t = first[i].n = -1;
	drop_unnamed(m, &m->texcoords, first, 0, nv);
	drop_unnamed(m, &m->normals, first, 1, nv);
	count_missing(m, first, nv);
	if (!gather(m, &m->texcoords, first, 0, nv, 2 * sizeof(double)) ||
	    !gather(m, &m->normals, first, 1, nv, 3 * sizeof(double)))
		goto out;
	st = QR_OK;
out:
	free(firsts.data);
	free(t.keys);
	free(t.vertex);
	return st;
}

/* Drops the faces of fewer than three corners, counting them. */
static void
drop_short_faces(struct qr_mesh *m)
{
	uint32_t *faces = m->faces.data, *c = m->corners.data;
	struct qr_mesh_ref *r = m->refs.data;
	size_t f, kept = 0, at = 0, to = 0, refs = 0;

	for (f = 0; f < m->faces.count; at += faces[f], f++) {
		if (faces[f] < 3) {
			m->extra.short_faces++;
			continue;
		}
		if (to == at && at + faces[f] > m->refs.count) {
			/* Nothing was dropped yet: the face is in place. */
			to += faces[f];
			faces[kept++] = faces[f];
			continue;
		}
		memmove(c + to, c + at, faces[f] * sizeof(*c));
		/* The refs stop where no corner had a vt or vn. */
		if (at < m->refs.count) {
			size_t n = m->refs.count - at < faces[f] ?
			    m->refs.count - at : faces[f];

			memmove(r + to, r + at, n * sizeof(*r));
			refs = to + n;
		}
		to += faces[f];
		faces[kept++] = faces[f];
	}
	m->faces.count = kept;
	m->corners.count = to;
	m->refs.count = refs;
}

qr_status
qr_mesh_finish(struct qr_mesh *m, uint64_t *bad_face)
{
	int64_t bad;
	qr_status st;

	if (m->failed)
		return QR_ERR_NOMEM;
	if (m->finished)
		return QR_OK;
	drop_short_faces(m);
	if ((bad = check_corners(m)) >= 0) {
		*bad_face = (uint64_t)bad;
		return QR_ERR_PARSE;
	}
	if (m->per_vertex) {
		if ((m->normals.count != 0 &&
		    m->normals.count != m->positions.count) ||
		    (m->texcoords.count != 0 &&
		    m->texcoords.count != m->positions.count))
			return QR_ERR_INTERNAL;
	} else if (m->refs.count == 0) {
		/* No corner names a vt or vn: nothing to split, and the
		 * vt and vn are nobody's. */
		m->extra.unnamed_refs += m->texcoords.count +
		    m->normals.count;
		m->texcoords.count = m->normals.count = 0;
	} else if ((st = split_corners(m)) != QR_OK) {
		return st;
	}
	if (m->colors.count != 0 && m->colors.count != m->positions.count)
		return QR_ERR_INTERNAL;
	m->finished = 1;
	return QR_OK;
}

void
qr_mesh_rotate(struct qr_mesh *m, const struct qr_rotation *rot)
{
	qr_rotate(rot, QR_POINTS, QR_F64, m->positions.data,
	    m->positions.count, 3 * sizeof(double));
	qr_rotate(rot, QR_DIRECTIONS, QR_F64, m->normals.data,
	    m->normals.count, 3 * sizeof(double));
}

int
qr_mesh_fits_float(const struct qr_mesh *m)
{
	const struct qr_array *a[3] = { &m->positions, &m->normals,
	    &m->texcoords };
	size_t i, k, n[3] = { 3, 3, 2 };

	double largest = 0;

	for (k = 0; k < 3; k++)
		for (i = 0; i < a[k]->count * n[k]; i++) {
			double v = fabs(((const double *)a[k]->data)[i]);

			largest = v > largest ? v : largest;
		}
	return largest <= (double)FLT_MAX;
}

qr_status
qr_mesh_triangulate(struct qr_mesh *m, uint64_t *split)
{
	const uint32_t *faces = m->faces.data, *c = m->corners.data;
	size_t f, k, at = 0, tris = 0;
	uint32_t *nc, *nf;

	*split = 0;
	for (f = 0; f < m->faces.count; f++) {
		tris += faces[f] - 2;
		*split += faces[f] > 3;
	}
	if (*split == 0)
		return QR_OK;
	nc = malloc(3 * tris * sizeof(*nc) + 1);
	nf = malloc(tris * sizeof(*nf) + 1);
	if (nc == NULL || nf == NULL) {
		free(nc);
		free(nf);
		return QR_ERR_NOMEM;
	}
	tris = 0;
	for (f = 0; f < m->faces.count; at += faces[f], f++)
		for (k = 1; k + 1 < faces[f]; k++, tris++) {
			nc[3 * tris] = c[at];
			nc[3 * tris + 1] = c[at + k];
			nc[3 * tris + 2] = c[at + k + 1];
			nf[tris] = 3;
		}
	free(m->corners.data);
	free(m->faces.data);
	m->corners.data = nc;
	m->corners.count = m->corners.cap = 3 * tris;
	m->faces.data = nf;
	m->faces.count = m->faces.cap = tris;
	return QR_OK;
}

void
qr_mesh_written_free(struct qr_mesh_written *w)
{
	free(w->data);
	memset(w, 0, sizeof(*w));
}
