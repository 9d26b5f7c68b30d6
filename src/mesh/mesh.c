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
	free(m->ref_t.data);
	free(m->ref_n.data);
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
	m->ref_t = kept.ref_t;
	m->ref_n = kept.ref_n;
	m->faces = kept.faces;
	m->positions.count = m->normals.count = m->texcoords.count = 0;
	m->colors.count = m->corners.count = 0;
	m->ref_t.count = m->ref_n.count = m->faces.count = 0;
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

/* Adds a vector of n numbers to a, as m stores vectors. */
static void
add_vector(struct qr_mesh *m, struct qr_array *a, const double *v, int n)
{
	void *d = grow(m, a, (size_t)n * (m->doubles ? sizeof(double) :
	    sizeof(float)));
	int i;

	if (d == NULL)
		return;
	if (m->doubles)
		memcpy(d, v, (size_t)n * sizeof(double));
	else
		for (i = 0; i < n; i++)
			((float *)d)[i] = (float)v[i];
}

void
qr_mesh_position(struct qr_mesh *m, const double p[3])
{
	add_vector(m, &m->positions, p, 3);
}

void
qr_mesh_normal(struct qr_mesh *m, const double n[3])
{
	add_vector(m, &m->normals, n, 3);
}

void
qr_mesh_texcoord(struct qr_mesh *m, const double uv[2])
{
	add_vector(m, &m->texcoords, uv, 2);
}

void
qr_mesh_color(struct qr_mesh *m, const float rgba[4])
{
	float *d = grow(m, &m->colors, 4 * sizeof(float));

	if (d != NULL)
		memcpy(d, rgba, 4 * sizeof(float));
}

/* The numbers in a vector of m's array a: 0 if a holds no vectors. */
static size_t
vector_width(const struct qr_mesh *m, const struct qr_array *a)
{
	if (a == &m->texcoords)
		return 2;
	return a == &m->positions || a == &m->normals ? 3 : 0;
}

/* The size of an item of m's array a. */
static size_t
item_size(const struct qr_mesh *m, const struct qr_array *a)
{
	size_t w = vector_width(m, a);

	if (a == &m->colors)
		return 4 * sizeof(float);
	if (w > 0)
		return w * (m->doubles ? sizeof(double) : sizeof(float));
	/* corners, faces, ref_t, ref_n */
	return sizeof(uint32_t);
}

/*
 * Replaces the floats of a (n to an item) with the same values as
 * doubles.  Memory running out empties a, so that nothing of float size
 * is taken for doubles (m->failed drops the rest anyway).
 */
static void
widen_array(struct qr_mesh *m, struct qr_array *a, size_t n)
{
	const float *f = a->data;
	double *d;
	size_t i, count = a->count * n;

	if (a->data == NULL)
		return;
	if (a->count > SIZE_MAX / n / sizeof(double) ||
	    (d = malloc(count ? count * sizeof(double) : 1)) == NULL) {
		free(a->data);
		memset(a, 0, sizeof(*a));
		m->failed = 1;
		return;
	}
	for (i = 0; i < count; i++)
		d[i] = f[i];
	free(a->data);
	a->data = d;
	a->cap = a->count;
}

void
qr_mesh_widen(struct qr_mesh *m, int wide)
{
	m->wide |= wide;
	if (m->doubles)
		return;
	widen_array(m, &m->positions, 3);
	widen_array(m, &m->normals, 3);
	widen_array(m, &m->texcoords, 2);
	m->doubles = 1;
}

void
qr_mesh_get(const struct qr_mesh *m, const struct qr_array *a, size_t i,
    double *out)
{
	size_t w = vector_width(m, a), k;

	for (k = 0; k < w; k++)
		out[k] = qr_mesh_number(m, a, w * i + k);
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

/*
 * Pads refs (ref_t or ref_n) with -1 up to corners corners: the corners
 * before the first that named a vt (or vn) named none.
 */
static void
pad_refs(struct qr_mesh *m, struct qr_array *refs, size_t corners)
{
	int32_t *r;
	size_t k, gap = corners - refs->count;

	if (gap == 0 || (r = qr_array_extend(refs, sizeof(*r), gap,
	    &m->failed)) == NULL)
		return;
	for (k = 0; k < gap; k++)
		r[k] = -1;
}

/* Gives the last corner the vt or vn index i in refs, if it needs one. */
static void
corner_ref(struct qr_mesh *m, struct qr_array *refs, int64_t i)
{
	if (i == -1 && refs->count == 0)
		return;
	pad_refs(m, refs, m->corners.count);
	if (!m->failed)
		((int32_t *)refs->data)[refs->count - 1] = ref_index(i);
}

void
qr_mesh_face_corner(struct qr_mesh *m, int64_t v, int64_t t, int64_t n)
{
	uint32_t *c;

	if (m->faces.count == 0 ||
	    (c = grow(m, &m->corners, sizeof(*c))) == NULL)
		return;
	*c = v >= 0 && v < QR_MESH_NO_VERTEX ? (uint32_t)v :
	    QR_MESH_NO_VERTEX;
	((uint32_t *)m->faces.data)[m->faces.count - 1]++;
	if (m->per_vertex)
		return;
	corner_ref(m, &m->ref_t, t);
	corner_ref(m, &m->ref_n, n);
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
	k->ref_t = m->ref_t.count;
	k->ref_n = m->ref_n.count;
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
	m->ref_t.count = k->ref_t;
	m->ref_n.count = k->ref_n;
	m->faces.count = k->faces;
}

/*
 * Appends the items of from, an array of part, to a (both of m's kind a),
 * vectors widened where part stores floats and m doubles; or sets
 * m->failed.
 */
static void
append_items(struct qr_mesh *m, struct qr_array *a,
    const struct qr_mesh *part, const struct qr_array *from)
{
	size_t i, w = vector_width(m, a);
	void *d;

	if (from->count == 0 || (d = qr_mesh_values(m, a, from->count)) ==
	    NULL)
		return;
	if (w > 0 && m->doubles && !part->doubles)
		for (i = 0; i < w * from->count; i++)
			((double *)d)[i] = ((const float *)from->data)[i];
	else
		memcpy(d, from->data, from->count * item_size(m, a));
}

/*
 * Appends part's refs (ref_t or ref_n) to m's: where either has them, the
 * corners of the other that have none get -1.
 */
static void
append_refs(struct qr_mesh *m, struct qr_array *refs,
    const struct qr_mesh *part, const struct qr_array *from)
{
	if (refs->count == 0 && from->count == 0)
		return;
	pad_refs(m, refs, m->corners.count);
	append_items(m, refs, part, from);
	pad_refs(m, refs, m->corners.count + part->corners.count);
}

int
qr_mesh_append(struct qr_mesh *m, const struct qr_mesh *part)
{
	uint64_t *sum = (uint64_t *)&m->extra;
	const uint64_t *add = (const uint64_t *)&part->extra;
	size_t i;

	_Static_assert(sizeof(struct qr_mesh_extra) % sizeof(uint64_t) == 0,
	    "struct qr_mesh_extra holds counters only");
	if (part->relative || (m->positions.count > 0 &&
	    part->positions.count > 0 && (m->colors.count > 0) !=
	    (part->colors.count > 0)))
		return 0;
	if (part->doubles)
		qr_mesh_widen(m, 0);
	/* Once a corner had a vt or vn, every corner after it has refs (see
	 * qr_mesh_face_corner()). */
	append_refs(m, &m->ref_t, part, &part->ref_t);
	append_refs(m, &m->ref_n, part, &part->ref_n);
	append_items(m, &m->positions, part, &part->positions);
	append_items(m, &m->normals, part, &part->normals);
	append_items(m, &m->texcoords, part, &part->texcoords);
	append_items(m, &m->colors, part, &part->colors);
	append_items(m, &m->corners, part, &part->corners);
	append_items(m, &m->faces, part, &part->faces);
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
 * As viewers do, leaves out a corner's reference (in refs) to a vt or vn
 * that does not exist among count, counting each.
 */
static void
drop_missing_refs(struct qr_mesh *m, struct qr_array *refs, size_t count)
{
	int32_t *r = refs->data;
	size_t k;

	for (k = 0; k < refs->count; k++)
		if (!names_value(r[k], count)) {
			r[k] = -1;
			m->extra.missing_refs++;
		}
}

/*
 * Checks the corners of every face.  Returns the number of the first bad
 * face, or -1.
 */
static int64_t
check_corners(struct qr_mesh *m)
{
	const uint32_t *c = m->corners.data, *faces = m->faces.data;
	size_t f, k, at = 0, nv = m->positions.count;

	/* The corners alone; the face is looked for only for the message. */
	for (k = 0; k < m->corners.count; k++)
		if (c[k] >= nv)
			break;
	if (k == m->corners.count) {
		drop_missing_refs(m, &m->ref_t, m->texcoords.count);
		drop_missing_refs(m, &m->ref_n, m->normals.count);
		return -1;
	}
	for (f = 0; f < m->faces.count; f++)
		for (k = 0; k < faces[f]; k++, at++)
			if (c[at] >= nv)
				return (int64_t)f;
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
 * the value first[i] names, zeros for -1.
 */
static int
gather(struct qr_mesh *m, struct qr_array *pool, const int32_t *first,
    size_t count, size_t size)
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
		if (first[i] < 0)
			continue;
		memcpy(out + i * size, (char *)pool->data +
		    (size_t)first[i] * size, size);
		named[first[i]] = 1;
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
 * Makes a pool (texture coordinates or normals) per vertex, vertex i
 * taking the value first[i] names (first NULL: no corner names one).  A
 * pool that no vertex names is dropped, its values counted: the mesh then
 * has none, rather than zeros.  Vertices left without one where the mesh
 * has them are counted in *missing.
 */
static int
settle_pool(struct qr_mesh *m, struct qr_array *pool, const int32_t *first,
    size_t nv, uint64_t *missing)
{
	size_t i, named = 0;

	for (i = 0; first != NULL && i < nv; i++)
		named += first[i] >= 0;
	if (named == 0) {
		m->extra.unnamed_refs += pool->count;
		pool->count = 0;
		return 1;
	}
	if (pool->count > 0)
		*missing += nv - named;
	return gather(m, pool, first, nv, item_size(m, pool));
}

/* A vertex's first vt or vn before any corner named it. */
#define UNNAMED	(-2)

/*
 * Each vertex's first vt (or vn) as a corner names it, in an array f of
 * int32_t growing as vertices are added: made only where the mesh has
 * such refs (f->data NULL otherwise).
 */

/* Starts f for nv vertices, all UNNAMED, if refs has any. */
static int
firsts_init(struct qr_array *f, const struct qr_array *refs, size_t nv)
{
	int failed = 0;
	int32_t *at;
	size_t i;

	memset(f, 0, sizeof(*f));
	if (refs->count == 0)
		return 1;
	if ((at = qr_array_extend(f, sizeof(int32_t), nv, &failed)) == NULL)
		return 0;
	for (i = 0; i < nv; i++)
		at[i] = UNNAMED;
	return 1;
}

/* Adds a vertex whose first is r to f. */
static int
firsts_add(struct qr_array *f, int32_t r)
{
	int failed = 0;
	int32_t *d;

	if (f->data == NULL)
		return 1;
	if ((d = qr_array_grow(f, sizeof(int32_t), &failed)) == NULL)
		return 0;
	*d = r;
	return 1;
}

/* The vertices no corner named get -1. */
static void
firsts_settle(struct qr_array *f)
{
	int32_t *at = f->data;
	size_t i;

	for (i = 0; i < f->count; i++)
		if (at[i] == UNNAMED)
			at[i] = -1;
}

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
	const int32_t *rt = m->ref_t.data, *rn = m->ref_n.data;
	size_t nc = m->corners.count, nv = m->positions.count, i;
	size_t vsize = item_size(m, &m->positions);
	struct qr_array ft = { NULL, 0, 0 }, fn = { NULL, 0, 0 };
	struct triple_table t = { NULL, NULL, 0, 0 };
	qr_status st = QR_ERR_NOMEM;

	if (!firsts_init(&ft, &m->ref_t, nv) || !firsts_init(&fn, &m->ref_n,
	    nv))
		goto out;
	for (i = 0; i < nc; i++) {
		struct triple k = { c[i], i < m->ref_t.count ? rt[i] : -1,
		    i < m->ref_n.count ? rn[i] : -1 };
		size_t v = c[i], slot;
		int32_t *at_t = ft.data, *at_n = fn.data;
		int32_t first_t = at_t != NULL ? at_t[v] : -1;
		int32_t first_n = at_n != NULL ? at_n[v] : -1;

		if ((at_t != NULL ? first_t : first_n) == UNNAMED) {
			if (at_t != NULL)
				at_t[v] = k.t;
			if (at_n != NULL)
				at_n[v] = k.n;
			continue;
		}
		if (first_t == k.t && first_n == k.n)
			continue;
		if (2 * (t.count + 1) > (t.keys == NULL ? 0 : t.mask + 1) &&
		    !triple_grow(&t))
			goto out;
		slot = triple_slot(&t, &k);
		if (t.vertex[slot] == QR_MESH_NO_VERTEX) {
			size_t nw = m->positions.count;

			if (nw >= QR_MESH_NO_VERTEX - 1 ||
			    !repeat_item(m, &m->positions, v, vsize) ||
			    (m->colors.count > 0 &&
			    !repeat_item(m, &m->colors, v, 4 * sizeof(float))) ||
			    !firsts_add(&ft, k.t) || !firsts_add(&fn, k.n))
				goto out;
			t.keys[slot] = k;
			t.vertex[slot] = (uint32_t)nw;
			t.count++;
			m->split++;
		}
		c[i] = t.vertex[slot];
	}
	/* The refs are done with: freed before the pools are gathered. */
	free(m->ref_t.data);
	free(m->ref_n.data);
	memset(&m->ref_t, 0, sizeof(m->ref_t));
	memset(&m->ref_n, 0, sizeof(m->ref_n));
	nv = m->positions.count;
	firsts_settle(&ft);
	firsts_settle(&fn);
	if (!settle_pool(m, &m->texcoords, ft.data, nv,
	    &m->extra.no_texcoord) ||
	    !settle_pool(m, &m->normals, fn.data, nv, &m->extra.no_normal))
		goto out;
	st = QR_OK;
out:
	free(ft.data);
	free(fn.data);
	free(t.keys);
	free(t.vertex);
	return st;
}

/*
 * Moves the n items of a (4 bytes each) at at to to, as far as a has
 * them (refs stop where no corner had a vt or vn); *end is where they
 * then end.
 */
static void
move_corner_items(struct qr_array *a, size_t to, size_t at, size_t n,
    size_t *end)
{
	if (at >= a->count)
		return;
	if (n > a->count - at)
		n = a->count - at;
	if (to != at)
		memmove((uint32_t *)a->data + to, (uint32_t *)a->data + at,
	    n * sizeof(uint32_t));
	*end = to + n;
}

/* Drops the faces of fewer than three corners, counting them. */
static void
drop_short_faces(struct qr_mesh *m)
{
	uint32_t *faces = m->faces.data;
	size_t f, kept = 0, at = 0, to = 0, nc = 0, nt = 0, nn = 0;

	for (f = 0; f < m->faces.count; at += faces[f], f++) {
		if (faces[f] < 3) {
			m->extra.short_faces++;
			continue;
		}
		move_corner_items(&m->corners, to, at, faces[f], &nc);
		move_corner_items(&m->ref_t, to, at, faces[f], &nt);
		move_corner_items(&m->ref_n, to, at, faces[f], &nn);
		to += faces[f];
		faces[kept++] = faces[f];
	}
	m->faces.count = kept;
	m->corners.count = nc;
	m->ref_t.count = nt;
	m->ref_n.count = nn;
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
	} else if (m->ref_t.count == 0 && m->ref_n.count == 0) {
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

/*
 * Whether turning m's floats by rot could leave float's range: a turned
 * point's component is at most sqrt(3) times its largest one plus the
 * translation's, so an eighth of FLT_MAX for each keeps it well inside.
 */
static int
near_float_limit(const struct qr_mesh *m, const struct qr_rotation *rot)
{
	const struct qr_array *a[2] = { &m->positions, &m->normals };
	float largest = 0;
	size_t i, k;

	for (k = 0; k < 3; k++)
		if (fabs(rot->t[k]) > (double)(FLT_MAX / 8))
			return 1;
	for (k = 0; k < 2; k++)
		for (i = 0; i < 3 * a[k]->count; i++) {
			float v = fabsf(((const float *)a[k]->data)[i]);

			largest = v > largest ? v : largest;
		}
	return largest > FLT_MAX / 8;
}

qr_status
qr_mesh_rotate(struct qr_mesh *m, const struct qr_rotation *rot)
{
	enum qr_scalar type;
	size_t size;

	/* Values so large are turned in double, as a wide mesh's are: the
	 * range check and the writers then see what they would. */
	if (!m->doubles && near_float_limit(m, rot))
		qr_mesh_widen(m, 0);
	if (m->failed)
		return QR_ERR_NOMEM;
	type = m->doubles ? QR_F64 : QR_F32;
	size = item_size(m, &m->positions);

	qr_rotate(rot, QR_POINTS, type, m->positions.data,
	    m->positions.count, size);
	qr_rotate(rot, QR_DIRECTIONS, type, m->normals.data,
	    m->normals.count, size);
	return QR_OK;
}

int
qr_mesh_fits_float(const struct qr_mesh *m)
{
	const struct qr_array *a[3] = { &m->positions, &m->normals,
	    &m->texcoords };
	size_t i, k, n[3] = { 3, 3, 2 };

	double largest = 0;

	if (!m->doubles)
		return 1;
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
