/*
 * Telling the asset format from a name or from the first bytes, and
 * refusing what quatrot does not read: formats it knows but does not
 * support, compressed data, text in UTF-16 or UTF-32, and binary data of
 * no known format, which must never pass for OBJ.
 */
#ifndef QUATROT_DETECT_H
#define QUATROT_DETECT_H

#include <stddef.h>
#include <stdint.h>

#include "format.h"

enum qr_format {
	QR_FORMAT_UNKNOWN,
	QR_FORMAT_OBJ,
	QR_FORMAT_PLY,
	QR_FORMAT_GLTF,
	QR_FORMAT_GLB,
	/* Known by name or content, not read or written by this version. */
	QR_FORMAT_OFF,
	QR_FORMAT_STL,
	QR_FORMAT_DRC
};

/* The size to give qr_detect() when the input's is not known (a pipe). */
#define QR_SIZE_UNKNOWN	UINT64_MAX

/*
 * The format named by -f or -t ("obj", "ply", "gltf", "glb", and "off",
 * "stl", and "drc", which this version names but does not read), or UNKNOWN.
 */
enum qr_format	 qr_format_named(const char *name);
/*
 * The format of a file name's extension, case-insensitive, or UNKNOWN:
 * the four above, and "off", "stl" and "drc".
 */
enum qr_format	 qr_format_of_path(const char *path);
/*
 * What a file name's extension says is compressed ("gzip-compressed
 * data" for .gz, and .zst, .xz, .bz2, .zip), for a message, or NULL.
 */
const char	*qr_packing_of_path(const char *path);
const char	*qr_format_name(enum qr_format f);

/*
 * Tells the format of the input named path (NULL for standard input),
 * whose first bytes are head[0, len) of size bytes in all (or
 * QR_SIZE_UNKNOWN): forced (from -f) unless UNKNOWN, else the name's
 * extension, else the content.  Compressed data and a UTF-16 or UTF-32
 * byte order mark are refused whatever the format.  Returns QR_OK with *f
 * set to OBJ, PLY, GLTF, GLB, OFF or STL; QR_ERR_UNSUPPORTED with d's message naming
 * what the input is (exit status 3); or QR_ERR_FORMAT for binary data of
 * no known format, with d naming the first byte that is not text and its
 * offset.  Text of no other format is OBJ, whatever else it holds.
 */
qr_status	 qr_detect(const char *path, enum qr_format forced,
		    const char *head, size_t len, uint64_t size,
		    enum qr_format *f, struct qr_diag *d);
/*
 * Whether PLY content starting with head declares a binary format in its
 * header's first lines (for refusing binary output to a terminal).
 */
int		 qr_ply_head_is_binary(const char *head, size_t len);
/* Whether it says binary_big_endian. */
int		 qr_ply_head_is_big_endian(const char *head, size_t len);

#endif /* !QUATROT_DETECT_H */
