/*
 * The --preview renderer: orthographic, flat-shaded views of a geometry
 * (include/quatrot/geometry.h) with a z-buffer, into an RGB picture.
 *
 * Screen coordinates are pixels, x to the right and y down, pixel (i, j)
 * covering [i, i + 1) x [j, j + 1) and sampled at its centre.  A
 * triangle covers the pixels whose centre lies inside it; a centre on an
 * edge belongs to it only on a top or a left edge, so that triangles
 * sharing an edge never both draw a pixel of it.  Segments and points are
 * drawn as pixels.  Like the rest of the library nothing here prints.
 */
#ifndef QUATROT_RENDER_H
#define QUATROT_RENDER_H

#include <stddef.h>
#include <stdint.h>

#include "quatrot/geometry.h"
#include "quatrot/status.h"

/* A picture: 3 bytes (R, G, B) a pixel, rows from the top. */
struct qr_image {
	unsigned char	*rgb;
	int		 width, height;
};

/* A rectangle of pixels. */
struct qr_rect {
	int	x, y, w, h;
};

/*
 * The three views, each named by where the eye is, looking at the
 * opposite side: the screen's right and up in world axes.
 *	front	from -Z toward +Z, Y up: right is -X
 *	side	from +X toward -X, Y up: right is -Z
 *	top	from +Y toward -Y, +Z up: right is -X
 */
enum qr_view {
	QR_VIEW_FRONT,
	QR_VIEW_SIDE,
	QR_VIEW_TOP,
	QR_VIEW_COUNT
};

/* How world space lands on the screen: center (world) at pixel (x, y). */
struct qr_frame {
	double	center[3];
	double	scale;		/* pixels per world unit */
	double	x, y;
};

/*
 * A new picture of width x height pixels filled with colour rgb.
 * QR_ERR_NOMEM; QR_ERR_USAGE for a size below 1 or above 16384.
 */
qr_status	qr_image_init(struct qr_image *im, int width, int height,
		    const unsigned char rgb[3]);
void		qr_image_free(struct qr_image *im);

/* The world directions of view v's screen right, up and depth (away). */
void		qr_view_axes(enum qr_view v, double right[3], double up[3],
		    double away[3]);

/*
 * Draws g in view v, the vertices at positions (x y z floats, one triple
 * per vertex of g), placed by f, clipped to clip, with a z-buffer of its
 * own: triangles flat-shaded in colour rgb (lighter the more they face
 * the eye; one that covers no pixel centre, such as a face seen edge on,
 * as its three edges), segments and points in a darker rgb.  A geometry of vertices
 * but no primitives draws each vertex as a point.  mask, if not NULL,
 * has clip.w x clip.h bytes and gets 1 where something was drawn, else
 * 0.  QR_ERR_NOMEM.
 */
qr_status	qr_render_view(struct qr_image *im, struct qr_rect clip,
		    enum qr_view v, const struct qr_frame *f,
		    const struct qr_geometry *g, const float *positions,
		    const unsigned char rgb[3], unsigned char *mask);

/*
 * Writes text at pixel (x, y), its top left, each font pixel scale x
 * scale pixels, clipped to clip; the width it takes is
 * qr_text_width(text, scale).
 */
void		qr_draw_text(struct qr_image *im, struct qr_rect clip, int x,
		    int y, const char *text, int scale,
		    const unsigned char rgb[3]);
int		qr_text_width(const char *text, int scale);

/* What qr_preview_draw() draws. */
struct qr_preview {
	const struct qr_geometry *geometry;
	const float	*after;		/* the rotated positions, one x y z
					   per vertex of geometry */
	double		 pivot[3];
	const char	*caption;	/* the line at the top */
};

/*
 * Draws the preview into im (made by qr_image_init): the caption, then
 * two rows of the three views, before (the geometry's positions) and
 * after (p->after), all six at one scale and centre so that the turn
 * shows, each holding both poses (and the pivot, unless it is further
 * from them than their size).  Each view has its title, the world axes
 * from the origin (or, when the origin is out of view, from its lower
 * left corner), labelled X Y Z in red, green and blue, and the pivot
 * marked by a magenta cross; an empty geometry is drawn as the words "no
 * geometry" in each view.  QR_ERR_NOMEM.
 */
qr_status	qr_preview_draw(const struct qr_preview *p, struct qr_image *im);

/* The colours of the preview, for the tests. */
extern const unsigned char qr_axis_rgb[3][3];
extern const unsigned char qr_pivot_rgb[3];
extern const unsigned char qr_text_rgb[3];

#endif /* !QUATROT_RENDER_H */
