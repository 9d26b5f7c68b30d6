/* The drawable geometry of an asset; see include/quatrot/geometry.h. */
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>

#include "quatrot/geometry.h"

void *
qr_array_grow(struct qr_array *a, size_t size, int *failed)
{
	if (*failed)
		return NULL;
	if (a->count == a->cap)
		return qr_array_extend(a, size, 1, failed);
	return (char *)a->data + a->count++ * size;
}

void *
qr_array_extend(struct qr_array *a, size_t size, size_t n, int *failed)
{
	void *at;

	if (*failed)
		return NULL;
	/* Even for no items the array gets memory: NULL means failure. */
	if (n > a->cap - a->count || a->data == NULL) {
		size_t cap = a->cap > 0 ? a->cap * 2 : 1024;
		void *data;

		if (n > SIZE_MAX - a->count)
			cap = 0;
		else if (cap < a->count + n)
			cap = a->count + n;
		if (cap == 0 || cap > SIZE_MAX / size ||
		    (data = realloc(a->data, cap * size)) == NULL) {
			*failed = 1;
			return NULL;
		}
		a->data = data;
		a->cap = cap;
	}
	at = (char *)a->data + a->count * size;
	a->count += n;
	return at;
}

int
qr_array_reserve(struct qr_array *a, size_t size, size_t n, int *failed)
{
	size_t cap, from;
	void *data;

	if (*failed)
		return 0;
	if (n <= a->cap - a->count)
		return 1;
	if (n > SIZE_MAX - a->count || (cap = a->count + n) > SIZE_MAX / size ||
	    (data = realloc(a->data, cap * size)) == NULL) {
		*failed = 1;
		return 0;
	}
	from = a->cap * size;
	a->data = data;
	a->cap = cap;
#ifdef MADV_POPULATE_WRITE
	/*
	 * Filling a large array takes a page fault per 4 KiB page; faulting
	 * its new pages in with one call was a tenth of the time of
	 * converting a mesh of a million vertices.  Only advice: a kernel
	 * without it leaves the pages to be faulted as they are touched.
	 */
	if (cap * size - from >= ((size_t)4 << 20)) {
		uintptr_t page = 4096, lo = ((uintptr_t)data + from + page - 1) &
		    ~(page - 1), hi = ((uintptr_t)data + cap * size) & ~(page - 1);

		if (hi > lo)
			(void)madvise((void *)lo, hi - lo, MADV_POPULATE_WRITE);
	}
#endif
	return 1;
}

/* Makes room for one more item in a, or sets g->failed. */
static void *
grow(struct qr_geometry *g, struct qr_array *a, size_t size)
{
	return qr_array_grow(a, size, &g->failed);
}

void
qr_geometry_init(struct qr_geometry *g)
{
	memset(g, 0, sizeof(*g));
}

void
qr_geometry_free(struct qr_geometry *g)
{
	free(g->positions.data);
	free(g->triangles.data);
	free(g->lines.data);
	free(g->points.data);
	qr_geometry_init(g);
}

size_t
qr_geometry_vertices(const struct qr_geometry *g)
{
	return g->positions.count;
}

const float *
qr_geometry_position(const struct qr_geometry *g, size_t i)
{
	return (const float *)g->positions.data + 3 * i;
}

void
qr_geometry_vertex(struct qr_geometry *g, const double p[3])
{
	float *v = grow(g, &g->positions, 3 * sizeof(float));

	if (v != NULL) {
		v[0] = (float)p[0];
		v[1] = (float)p[1];
		v[2] = (float)p[2];
	}
}

/* Adds the n indices of one primitive to a, or drops it. */
static void
primitive(struct qr_geometry *g, struct qr_array *a, const int64_t *idx,
    size_t n)
{
	uint32_t *v;
	size_t i;

	for (i = 0; i < n; i++)
		if (idx[i] < 0 || idx[i] > (int64_t)UINT32_MAX) {
			g->dropped++;
			return;
		}
	if ((v = grow(g, a, n * sizeof(uint32_t))) != NULL)
		for (i = 0; i < n; i++)
			v[i] = (uint32_t)idx[i];
}

void
qr_geometry_triangle(struct qr_geometry *g, int64_t a, int64_t b, int64_t c)
{
	int64_t idx[3] = { a, b, c };

	primitive(g, &g->triangles, idx, 3);
}

void
qr_geometry_line(struct qr_geometry *g, int64_t a, int64_t b)
{
	int64_t idx[2] = { a, b };

	primitive(g, &g->lines, idx, 2);
}

void
qr_geometry_point(struct qr_geometry *g, int64_t a)
{
	primitive(g, &g->points, &a, 1);
}

void
qr_geometry_face_begin(struct qr_geometry *g)
{
	g->face_size = 0;
}

void
qr_geometry_face(struct qr_geometry *g, int64_t index)
{
	if (g->face_size == 0)
		g->face_first = index;
	else if (g->face_size >= 2)
		qr_geometry_triangle(g, g->face_first, g->face_prev, index);
	g->face_prev = index;
	g->face_size++;
}

void
qr_geometry_face_end(struct qr_geometry *g)
{
	if (g->face_size == 2)
		qr_geometry_line(g, g->face_first, g->face_prev);
	else if (g->face_size == 1)
		qr_geometry_point(g, g->face_first);
	g->face_size = 0;
}

void
qr_geometry_save(const struct qr_geometry *g, struct qr_geometry_mark *m)
{
	m->positions = g->positions.count;
	m->triangles = g->triangles.count;
	m->lines = g->lines.count;
	m->points = g->points.count;
	m->dropped = g->dropped;
}

void
qr_geometry_rewind(struct qr_geometry *g, const struct qr_geometry_mark *m)
{
	g->positions.count = m->positions;
	g->triangles.count = m->triangles;
	g->lines.count = m->lines;
	g->points.count = m->points;
	g->dropped = m->dropped;
	g->face_size = 0;
}

/* Keeps the primitives of n indices in a whose indices are below max. */
static uint64_t
keep_valid(struct qr_array *a, size_t n, size_t max)
{
	uint32_t *v = a->data;
	size_t i, k, kept = 0;

	for (i = 0; i < a->count; i++) {
		for (k = 0; k < n && v[i * n + k] < max; k++)
			continue;
		if (k < n)
			continue;
		memmove(v + kept * n, v + i * n, n * sizeof(uint32_t));
		kept++;
	}
	k = a->count - kept;
	a->count = kept;
	return k;
}

qr_status
qr_geometry_finish(struct qr_geometry *g)
{
	size_t n = g->positions.count;

	if (g->failed)
		return QR_ERR_NOMEM;
	g->dropped += keep_valid(&g->triangles, 3, n) +
	    keep_valid(&g->lines, 2, n) + keep_valid(&g->points, 1, n);
	return QR_OK;
}
