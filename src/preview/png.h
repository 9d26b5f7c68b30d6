/*
 * PNG encoding of a preview picture, with stb_image_write (png.c holds
 * its implementation, the only one in quatrot).
 */
#ifndef QUATROT_PNG_H
#define QUATROT_PNG_H

#include "io.h"
#include "render.h"

/*
 * Appends the PNG encoding of im (8-bit RGB) to out.  QR_ERR_NOMEM when
 * the encoder or out runs out of memory.
 */
qr_status	qr_png_encode(const struct qr_image *im, struct qr_buf *out);

#endif /* !QUATROT_PNG_H */
