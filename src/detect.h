/*
 * Telling the asset format from a name or from the first bytes.
 */
#ifndef QUATROT_DETECT_H
#define QUATROT_DETECT_H

#include <stddef.h>

enum qr_format {
	QR_FORMAT_UNKNOWN,
	QR_FORMAT_OBJ,
	QR_FORMAT_PLY,
	QR_FORMAT_GLTF,
	QR_FORMAT_GLB
};

/* The format named by -f or -t ("obj", "ply", "gltf", "glb"), or UNKNOWN. */
enum qr_format	 qr_format_named(const char *name);
/* The format of a file name's extension, case-insensitive, or UNKNOWN. */
enum qr_format	 qr_format_of_path(const char *path);
/*
 * The format of content starting with head[0, len): "glTF" is GLB, a
 * first non-blank '{' is glTF, "ply" and a line end is PLY, else OBJ.
 */
enum qr_format	 qr_format_of_content(const char *head, size_t len);
const char	*qr_format_name(enum qr_format f);
/*
 * Whether PLY content starting with head declares a binary format in its
 * header's first lines (for refusing binary output to a terminal).
 */
int		 qr_ply_head_is_binary(const char *head, size_t len);

#endif /* !QUATROT_DETECT_H */
