/* PNG encoding with stb_image_write; see png.h. */
#include <stddef.h>

#include "png.h"

/*
 * The encoder, compiled here and nowhere else, without its stdio
 * functions, and exempt from the warnings this project asks of its own
 * code.
 */
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBI_WRITE_NO_STDIO
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wdouble-promotion"
#pragma GCC diagnostic ignored "-Wfloat-conversion"
#pragma GCC diagnostic ignored "-Wcast-qual"
#pragma GCC diagnostic ignored "-Wmissing-prototypes"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wswitch-enum"
#pragma GCC diagnostic ignored "-Wconversion"
#include <stb/stb_image_write.h>
#pragma GCC diagnostic pop

/* stb's callback: the bytes go to the qr_buf of context. */
static void
put(void *context, void *data, int size)
{
	qr_buf_put(context, data, (size_t)size);
}

qr_status
qr_png_encode(const struct qr_image *im, struct qr_buf *out)
{
	if (!stbi_write_png_to_func(put, out, im->width, im->height, 3,
	    im->rgb, im->width * 3) || out->failed)
		return QR_ERR_NOMEM;
	return QR_OK;
}
