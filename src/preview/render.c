/* The --preview renderer; see render.h. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "font.h"
#include "render.h"

const unsigned char qr_axis_rgb[3][3] = {
	{ 220, 30, 30 }, { 30, 150, 30 }, { 30, 70, 220 }
};
const unsigned char qr_pivot_rgb[3] = { 200, 0, 200 };
const unsigned char qr_text_rgb[3] = { 20, 20, 20 };
static const unsigned char background_rgb[3] = { 250, 250, 250 };
static const unsigned char rule_rgb[3] = { 190, 190, 190 };
static const unsigned char pose_rgb[2][3] = {
	{ 90, 140, 200 }, { 230, 140, 60 }	/* before, after */
};

#define IMAGE_MAX	16384

qr_status
qr_image_init(struct qr_image *im, int width, int height,
    const unsigned char rgb[3])
{
	size_t i, n;

	im->rgb = NULL;
	im->width = im->height = 0;
	if (width < 1 || height < 1 || width > IMAGE_MAX ||
	    height > IMAGE_MAX)
		return QR_ERR_USAGE;
	n = (size_t)width * (size_t)height;
	if ((im->rgb = malloc(3 * n)) == NULL)
		return QR_ERR_NOMEM;
	for (i = 0; i < n; i++)
		memcpy(im->rgb + 3 * i, rgb, 3);
	im->width = width;
	im->height = height;
	return QR_OK;
}

void
qr_image_free(struct qr_image *im)
{
	free(im->rgb);
	im->rgb = NULL;
	im->width = im->height = 0;
}

void
qr_view_axes(enum qr_view v, double right[3], double up[3], double away[3])
{
	static const double axes[QR_VIEW_COUNT][3][3] = {
		{ { -1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } },	/* front */
		{ { 0, 0, -1 }, { 0, 1, 0 }, { -1, 0, 0 } },	/* side */
		{ { -1, 0, 0 }, { 0, 0, 1 }, { 0, -1, 0 } }	/* top */
	};

	memcpy(right, axes[v][0], sizeof(axes[v][0]));
	memcpy(up, axes[v][1], sizeof(axes[v][1]));
	memcpy(away, axes[v][2], sizeof(axes[v][2]));
}

/*
 * Where one view draws: its picture and clip rectangle, and, for
 * geometry, its projection and z-buffer (z NULL: drawn over everything).
 */
struct canvas {
	struct qr_image		*im;
	struct qr_rect		 clip;
	const struct qr_frame	*f;
	double			 right[3], up[3], away[3];
	float			*z;		/* clip.w x clip.h depths */
	unsigned char		*mask;		/* clip.w x clip.h, or NULL */
};

static double
dot(const double a[3], const double b[3])
{
	return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* Screen x, y and depth of the world point p. */
static void
project(const struct canvas *c, const double p[3], double s[3])
{
	const struct qr_frame *f = c->f;
	double d[3] = { p[0] - f->center[0], p[1] - f->center[1],
	    p[2] - f->center[2] };

	s[0] = f->x + dot(d, c->right) * f->scale;
	s[1] = f->y - dot(d, c->up) * f->scale;
	s[2] = dot(d, c->away);
}

/* The same for vertex i of positions. */
static void
project_vertex(const struct canvas *c, const float *positions, size_t i,
    double s[3])
{
	double p[3] = { positions[3 * i], positions[3 * i + 1],
	    positions[3 * i + 2] };

	project(c, p, s);
}

/* Colours pixel (x, y) if it is in the clip and nearer than what is there. */
static void
plot(struct canvas *c, int x, int y, double depth, const unsigned char rgb[3])
{
	const struct qr_rect *r = &c->clip;
	size_t k;

	if (x < r->x || y < r->y || x >= r->x + r->w || y >= r->y + r->h ||
	    x < 0 || y < 0 || x >= c->im->width || y >= c->im->height)
		return;
	k = (size_t)(y - r->y) * (size_t)r->w + (size_t)(x - r->x);
	if (c->z != NULL) {
		if (!(depth < (double)c->z[k]))
			return;
		c->z[k] = (float)depth;
	}
	if (c->mask != NULL)
		c->mask[k] = 1;
	memcpy(c->im->rgb + 3 * ((size_t)y * (size_t)c->im->width +
	    (size_t)x), rgb, 3);
}

/* v clamped to [lo, hi], as an int; NaN gives lo. */
static int
clamp(double v, int lo, int hi)
{
	return v >= hi ? hi : v > lo ? (int)v : lo;
}

/* Twice the signed area of a, b, p: positive when p is left of a -> b. */
static double
edge(const double a[2], const double b[2], const double p[2])
{
	return (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
}

/*
 * Whether a pixel centre of edge value w is inside the edge from a to b:
 * on the edge only for a top edge (horizontal, the inside below it) or a
 * left one.
 */
static int
covers(double w, const double a[2], const double b[2])
{
	double dx = b[0] - a[0], dy = b[1] - a[1];

	return w > 0 || (w == 0 && (dy < 0 || (dy == 0 && dx > 0)));
}

/*
 * Fills the triangle of screen points a, b, d (x, y, depth); returns how
 * many pixel centres it covers (in the clip, hidden or not).
 */
static long
fill_triangle(struct canvas *c, const double *a, const double *b,
    const double *d, const unsigned char rgb[3])
{
	const struct qr_rect *r = &c->clip;
	double area = edge(a, b, d);
	int x0, x1, y0, y1, x, y;
	long covered = 0;

	if (area < 0) {
		const double *t = b;

		b = d;
		d = t;
		area = -area;
	}
	if (!(area > 0) || !isfinite(area))
		return 0;
	x0 = clamp(floor(fmin(a[0], fmin(b[0], d[0]))), r->x, r->x + r->w);
	x1 = clamp(ceil(fmax(a[0], fmax(b[0], d[0]))), r->x, r->x + r->w);
	y0 = clamp(floor(fmin(a[1], fmin(b[1], d[1]))), r->y, r->y + r->h);
	y1 = clamp(ceil(fmax(a[1], fmax(b[1], d[1]))), r->y, r->y + r->h);
	for (y = y0; y < y1; y++)
		for (x = x0; x < x1; x++) {
			double p[2] = { x + 0.5, y + 0.5 };
			double wa = edge(b, d, p), wb = edge(d, a, p);
			double wd = edge(a, b, p);

			if (covers(wa, b, d) && covers(wb, d, a) &&
			    covers(wd, a, b)) {
				plot(c, x, y, (wa * a[2] + wb * b[2] +
				    wd * d[2]) / area, rgb);
				covered++;
			}
		}
	return covered;
}

/*
 * Clips the segment a -> b (screen x, y, depth) to the clip rectangle
 * (Liang-Barsky); 0 if nothing of it is left.
 */
static int
clip_segment(const struct qr_rect *r, double a[3], double b[3])
{
	double t0 = 0, t1 = 1, d[3], p[4], q[4];
	int i;

	for (i = 0; i < 3; i++)
		d[i] = b[i] - a[i];
	p[0] = -d[0], q[0] = a[0] - r->x;
	p[1] = d[0], q[1] = r->x + r->w - a[0];
	p[2] = -d[1], q[2] = a[1] - r->y;
	p[3] = d[1], q[3] = r->y + r->h - a[1];
	for (i = 0; i < 4; i++) {
		if (p[i] == 0) {
			if (q[i] < 0)
				return 0;
			continue;
		}
		if (p[i] < 0)
			t0 = fmax(t0, q[i] / p[i]);
		else
			t1 = fmin(t1, q[i] / p[i]);
	}
	if (!(t0 <= t1))
		return 0;
	for (i = 0; i < 3; i++) {
		b[i] = a[i] + t1 * d[i];
		a[i] += t0 * d[i];
	}
	return 1;
}

/* Draws the segment a -> b (screen x, y, depth), width pixels wide. */
static void
segment(struct canvas *c, const double *a, const double *b, int width,
    const unsigned char rgb[3])
{
	double p[3], q[3], n;
	long i, steps;
	int k, steep;

	memcpy(p, a, sizeof(p));
	memcpy(q, b, sizeof(q));
	if (!clip_segment(&c->clip, p, q))
		return;
	n = fmax(fabs(q[0] - p[0]), fabs(q[1] - p[1]));
	steep = fabs(q[1] - p[1]) > fabs(q[0] - p[0]);
	steps = (long)ceil(n);
	for (i = 0; i <= steps; i++) {
		double t = steps > 0 ? (double)i / (double)steps : 0;
		double x = p[0] + t * (q[0] - p[0]), y = p[1] + t * (q[1] - p[1]);

		/* A wide line grows across its direction. */
		for (k = 0; k < width; k++)
			plot(c, (int)floor(x) + (steep ? k - width / 2 : 0),
			    (int)floor(y) + (steep ? 0 : k - width / 2),
			    p[2] + t * (q[2] - p[2]), rgb);
	}
}

/* rgb made k times as bright. */
static void
shade(const unsigned char rgb[3], double k, unsigned char out[3])
{
	int i;

	for (i = 0; i < 3; i++)
		out[i] = (unsigned char)lrint(rgb[i] * k);
}

qr_status
qr_render_view(struct qr_image *im, struct qr_rect clip, enum qr_view v,
    const struct qr_frame *f, const struct qr_geometry *g,
    const float *positions, const unsigned char rgb[3], unsigned char *mask)
{
	struct canvas c;
	const uint32_t *idx;
	size_t n, i;
	unsigned char dark[3];
	double s[3][3];

	if (clip.w <= 0 || clip.h <= 0)
		return QR_OK;
	n = (size_t)clip.w * (size_t)clip.h;
	memset(&c, 0, sizeof(c));
	c.im = im;
	c.clip = clip;
	c.f = f;
	c.mask = mask;
	qr_view_axes(v, c.right, c.up, c.away);
	if ((c.z = malloc(n * sizeof(float))) == NULL)
		return QR_ERR_NOMEM;
	for (i = 0; i < n; i++)
		c.z[i] = INFINITY;
	if (mask != NULL)
		memset(mask, 0, n);
	shade(rgb, 0.6, dark);
	idx = g->triangles.data;
	for (i = 0; i < g->triangles.count; i++) {
		const float *pa = positions + 3 * idx[3 * i];
		const float *pb = positions + 3 * idx[3 * i + 1];
		const float *pc = positions + 3 * idx[3 * i + 2];
		double e1[3], e2[3], nrm[3], len;
		unsigned char lit[3];
		int k;

		for (k = 0; k < 3; k++) {
			e1[k] = (double)pb[k] - (double)pa[k];
			e2[k] = (double)pc[k] - (double)pa[k];
			project_vertex(&c, positions, idx[3 * i + k], s[k]);
		}
		nrm[0] = e1[1] * e2[2] - e1[2] * e2[1];
		nrm[1] = e1[2] * e2[0] - e1[0] * e2[2];
		nrm[2] = e1[0] * e2[1] - e1[1] * e2[0];
		len = sqrt(dot(nrm, nrm));
		/* Two-sided: lit by a light at the eye. */
		shade(rgb, 0.35 + 0.65 * (len > 0 ? fabs(dot(nrm, c.away)) /
		    len : 0), lit);
		/*
		 * A triangle that covers no pixel centre, seen edge on (a
		 * flat sheet, a plane) or smaller than a pixel, shows as
		 * its edges.
		 */
		if (fill_triangle(&c, s[0], s[1], s[2], lit) == 0)
			for (k = 0; k < 3; k++)
				segment(&c, s[k], s[(k + 1) % 3], 1, lit);
	}
	idx = g->lines.data;
	for (i = 0; i < g->lines.count; i++) {
		project_vertex(&c, positions, idx[2 * i], s[0]);
		project_vertex(&c, positions, idx[2 * i + 1], s[1]);
		segment(&c, s[0], s[1], 1, dark);
	}
	idx = g->points.data;
	for (i = 0; i < g->points.count; i++) {
		project_vertex(&c, positions, idx[i], s[0]);
		segment(&c, s[0], s[0], 1, dark);
	}
	/* A point cloud: vertices and nothing that names them. */
	if (g->triangles.count + g->lines.count + g->points.count == 0)
		for (i = 0; i < qr_geometry_vertices(g); i++) {
			project_vertex(&c, positions, i, s[0]);
			segment(&c, s[0], s[0], 1, dark);
		}
	free(c.z);
	return QR_OK;
}

int
qr_text_width(const char *text, int scale)
{
	size_t n = strlen(text);

	return n == 0 ? 0 : (int)n * (QR_GLYPH_W + 1) * scale - scale;
}

void
qr_draw_text(struct qr_image *im, struct qr_rect clip, int x, int y,
    const char *text, int scale, const unsigned char rgb[3])
{
	struct canvas c;
	int gx, gy, i, j;

	memset(&c, 0, sizeof(c));
	c.im = im;
	c.clip = clip;
	for (; *text != '\0'; text++, x += (QR_GLYPH_W + 1) * scale)
		for (gy = 0; gy < QR_GLYPH_H; gy++)
			for (gx = 0; gx < QR_GLYPH_W; gx++)
				for (i = 0; i < scale; i++)
					for (j = 0; j < scale &&
					    qr_font_ink(*text, gx, gy); j++)
						plot(&c, x + gx * scale + j,
						    y + gy * scale + i, 0, rgb);
}

/* --- The whole picture. --- */

/* The size of text in a picture of w x h pixels: 1 up to 1200 x 800. */
static int
text_scale(int w, int h)
{
	int s = w / 600 < h / 400 ? w / 600 : h / 400;

	return s > 1 ? s : 1;
}

/* Adds the n vertices at positions to the box lo, hi. */
static void
box_add(const float *positions, size_t n, double lo[3], double hi[3])
{
	size_t i;
	int k;

	for (i = 0; i < n; i++)
		for (k = 0; k < 3; k++) {
			double v = positions[3 * i + k];

			if (isfinite(v)) {
				lo[k] = fmin(lo[k], v);
				hi[k] = fmax(hi[k], v);
			}
		}
}

/*
 * The world centre and radius that every view shows: the box of both
 * poses, with the pivot when it is no further from the box's centre than
 * the box's diagonal; the origin and 1 when there is nothing.
 */
static double
framing(const struct qr_preview *p, double center[3])
{
	size_t n = qr_geometry_vertices(p->geometry);
	double lo[3] = { INFINITY, INFINITY, INFINITY };
	double hi[3] = { -INFINITY, -INFINITY, -INFINITY };
	double d[3], r = 0;
	int k, pass;

	box_add(qr_geometry_position(p->geometry, 0), n, lo, hi);
	box_add(p->after, n, lo, hi);
	for (pass = 0; pass < 2; pass++) {
		for (k = 0; k < 3; k++) {
			center[k] = lo[k] <= hi[k] ? lo[k] / 2 + hi[k] / 2 : 0;
			d[k] = lo[k] <= hi[k] ? hi[k] - lo[k] : 0;
		}
		r = sqrt(dot(d, d)) / 2;
		for (k = 0; k < 3; k++)
			d[k] = p->pivot[k] - center[k];
		if (pass > 0 || !(sqrt(dot(d, d)) <= 2 * r))
			break;
		for (k = 0; k < 3; k++) {
			lo[k] = fmin(lo[k], p->pivot[k]);
			hi[k] = fmax(hi[k], p->pivot[k]);
		}
	}
	return r > 0 && isfinite(r) ? r : 1;
}

/* A ring of radius rad around (x, y), with a dot in it or a cross. */
static void
ring(struct canvas *c, double x, double y, double rad, int cross,
    const unsigned char rgb[3])
{
	int i, steps = 8 + (int)(rad * 6);

	for (i = 0; i < steps; i++) {
		double t0 = 2 * M_PI * i / steps, t1 = 2 * M_PI * (i + 1) / steps;
		double a[3] = { x + rad * cos(t0), y + rad * sin(t0), 0 };
		double b[3] = { x + rad * cos(t1), y + rad * sin(t1), 0 };

		segment(c, a, b, 1, rgb);
	}
	if (cross) {
		double h = rad * 0.7;
		double a[3] = { x - h, y - h, 0 }, b[3] = { x + h, y + h, 0 };
		double e[3] = { x - h, y + h, 0 }, f[3] = { x + h, y - h, 0 };

		segment(c, a, b, 1, rgb);
		segment(c, e, f, 1, rgb);
	} else {
		double a[3] = { x, y, 0 };

		segment(c, a, a, 2, rgb);
	}
}

/*
 * The world axes of one view from the screen point o, len pixels long:
 * lines (labels is 0) or their labels X Y Z (labels is 1) beyond the
 * tips.  An axis along the line of sight is a ring, with a dot when it
 * points at the eye and a cross when away.
 */
static void
axes(struct canvas *c, const double o[2], double len, int ts, int labels)
{
	static const char *const names[3] = { "X", "Y", "Z" };
	int k;

	for (k = 0; k < 3; k++) {
		double dx = c->right[k], dy = -c->up[k];
		double a[3] = { o[0], o[1], 0 }, b[3];

		if (dx == 0 && dy == 0) {
			if (labels)
				qr_draw_text(c->im, c->clip, (int)o[0] + 3 * ts,
				    (int)o[1] + 3 * ts, names[k], ts,
				    qr_axis_rgb[k]);
			else
				ring(c, o[0], o[1], 3 * ts, c->away[k] > 0,
				    qr_axis_rgb[k]);
			continue;
		}
		b[0] = o[0] + dx * len;
		b[1] = o[1] + dy * len;
		b[2] = 0;
		if (!labels) {
			segment(c, a, b, ts, qr_axis_rgb[k]);
			continue;
		}
		qr_draw_text(c->im, c->clip, (int)(b[0] + dx * 5 * ts -
		    QR_GLYPH_W * ts / 2.0), (int)(b[1] + dy * 5 * ts -
		    QR_GLYPH_H * ts / 2.0), names[k], ts, qr_axis_rgb[k]);
	}
}

/* Whether screen point p lies in r shrunk by m on every side. */
static int
within(const double p[2], const struct qr_rect *r, double m)
{
	return p[0] >= r->x + m && p[0] <= r->x + r->w - m &&
	    p[1] >= r->y + m && p[1] <= r->y + r->h - m;
}

/* One of the six views: row 0 before, row 1 after. */
static qr_status
draw_panel(const struct qr_preview *p, struct qr_image *im,
    struct qr_rect r, int row, enum qr_view v, const struct qr_frame *f,
    int ts)
{
	static const char *const rows[2] = { "before", "after" };
	static const char *const views[QR_VIEW_COUNT] = {
		"front (from -Z)", "side (from +X)", "top (from +Y)"
	};
	const char *empty = "no geometry";
	int margin = 2 * ts, title = QR_GLYPH_H * ts + 2 * margin;
	struct qr_rect area = { r.x, r.y + title, r.w, r.h - title };
	struct canvas c;
	double zero[3] = { 0, 0, 0 }, o[3], pv[3], len;
	char text[64];
	qr_status st;

	memset(&c, 0, sizeof(c));
	c.im = im;
	c.clip = area;
	c.f = f;
	qr_view_axes(v, c.right, c.up, c.away);
	len = 0.2 * (area.w < area.h ? area.w : area.h);
	project(&c, zero, o);
	if (!within(o, &area, len * 0.5)) {
		/* The origin is out of view: the axes go in a corner. */
		len *= 0.5;
		o[0] = area.x + margin + len + 8 * ts;
		o[1] = area.y + area.h - margin - len - 8 * ts;
	}
	if (qr_geometry_vertices(p->geometry) > 0) {
		if ((st = qr_render_view(im, area, v, f, p->geometry, row == 0 ?
		    qr_geometry_position(p->geometry, 0) : p->after,
		    pose_rgb[row], NULL)) != QR_OK)
			return st;
	} else {
		/* Below the axes, which go left and up from the centre. */
		qr_draw_text(im, area, area.x + (area.w -
		    qr_text_width(empty, ts)) / 2, area.y + (3 * area.h) / 4 -
		    QR_GLYPH_H * ts / 2, empty, ts, qr_text_rgb);
	}
	/* The axes go over the geometry, and their labels over them. */
	axes(&c, o, len, ts, 0);
	axes(&c, o, len, ts, 1);
	project(&c, p->pivot, pv);
	if (within(pv, &area, 0)) {
		double h = 4 * ts;
		double a[3] = { pv[0] - h, pv[1], 0 }, b[3] = { pv[0] + h,
		    pv[1], 0 };
		double e[3] = { pv[0], pv[1] - h, 0 }, g[3] = { pv[0],
		    pv[1] + h, 0 };

		segment(&c, a, b, ts, qr_pivot_rgb);
		segment(&c, e, g, ts, qr_pivot_rgb);
	}
	/* The title, without the eye's place if that does not fit. */
	snprintf(text, sizeof(text), "%s: %s", rows[row], views[v]);
	if (qr_text_width(text, ts) > r.w - 2 * margin)
		snprintf(text, sizeof(text), "%s: %.*s", rows[row],
		    (int)strcspn(views[v], " "), views[v]);
	qr_draw_text(im, r, r.x + margin, r.y + margin, text, ts,
	    qr_text_rgb);
	return QR_OK;
}

/* A rule of the grid: the pixels of r. */
static void
fill(struct qr_image *im, struct qr_rect r, const unsigned char rgb[3])
{
	struct canvas c;
	int x, y;

	memset(&c, 0, sizeof(c));
	c.im = im;
	c.clip = r;
	for (y = r.y; y < r.y + r.h; y++)
		for (x = r.x; x < r.x + r.w; x++)
			plot(&c, x, y, 0, rgb);
}

qr_status
qr_preview_draw(const struct qr_preview *p, struct qr_image *im)
{
	struct qr_rect all = { 0, 0, im->width, im->height };
	int ts = text_scale(im->width, im->height), margin = 2 * ts;
	int top = QR_GLYPH_H * ts + 2 * margin, title = top;
	int pw = im->width / 3, ph = (im->height - top) / 2, row, col;
	struct qr_frame f;
	double radius, side;
	qr_status st;

	fill(im, all, background_rgb);
	qr_draw_text(im, all, margin, margin, p->caption, ts, qr_text_rgb);
	radius = framing(p, f.center);
	/* Every view is as large as the first, less its title. */
	side = fmin(pw, ph - title) - 2 * margin;
	f.scale = side > 0 ? side / (2 * radius) : 1;
	for (row = 0; row < 2; row++)
		for (col = 0; col < QR_VIEW_COUNT; col++) {
			struct qr_rect r = { col * pw, top + row * ph,
			    col == 2 ? im->width - 2 * pw : pw,
			    row == 1 ? im->height - top - ph : ph };

			f.x = r.x + r.w / 2;
			f.y = r.y + title + (r.h - title) / 2;
			if ((st = draw_panel(p, im, r, row, (enum qr_view)col,
			    &f, ts)) != QR_OK)
				return st;
		}
	/* The grid: under the caption, between the rows and the columns. */
	fill(im, (struct qr_rect){ 0, top - 1, im->width, 1 }, rule_rgb);
	fill(im, (struct qr_rect){ 0, top + ph - 1, im->width, 1 }, rule_rgb);
	fill(im, (struct qr_rect){ pw - 1, top, 1, im->height - top },
	    rule_rgb);
	fill(im, (struct qr_rect){ 2 * pw - 1, top, 1, im->height - top },
	    rule_rgb);
	return QR_OK;
}
