/* Format detection; see detect.h. */
#include <string.h>
#include <strings.h>

#include "detect.h"

static const char *const names[] = { "unknown", "obj", "ply", "gltf", "glb" };

enum qr_format
qr_format_named(const char *name)
{
	size_t i;

	for (i = 1; i < sizeof(names) / sizeof(names[0]); i++)
		if (strcmp(name, names[i]) == 0)
			return (enum qr_format)i;
	return QR_FORMAT_UNKNOWN;
}

enum qr_format
qr_format_of_path(const char *path)
{
	const char *slash = strrchr(path, '/');
	const char *dot = strrchr(slash != NULL ? slash : path, '.');
	size_t i;

	if (dot == NULL)
		return QR_FORMAT_UNKNOWN;
	for (i = 1; i < sizeof(names) / sizeof(names[0]); i++)
		if (strcasecmp(dot + 1, names[i]) == 0)
			return (enum qr_format)i;
	return QR_FORMAT_UNKNOWN;
}

enum qr_format
qr_format_of_content(const char *head, size_t len)
{
	size_t i = 0;

	if (len >= 4 && memcmp(head, "glTF", 4) == 0)
		return QR_FORMAT_GLB;
	if (len >= 4 && memcmp(head, "ply", 3) == 0 &&
	    (head[3] == '\n' || head[3] == '\r'))
		return QR_FORMAT_PLY;
	/* A UTF-8 byte order mark may come before the JSON. */
	if (len >= 3 && memcmp(head, "\xef\xbb\xbf", 3) == 0)
		i = 3;
	while (i < len && (head[i] == ' ' || head[i] == '\t' ||
	    head[i] == '\r' || head[i] == '\n'))
		i++;
	if (i < len && head[i] == '{')
		return QR_FORMAT_GLTF;
	return QR_FORMAT_OBJ;
}

const char *
qr_format_name(enum qr_format f)
{
	return names[f];
}

int
qr_ply_head_is_binary(const char *head, size_t len)
{
	size_t i;

	for (i = 0; i + 13 <= len; i++) {
		if (memcmp(head + i, "format binary", 13) == 0)
			return 1;
		if (memcmp(head + i, "end_header", 10) == 0)
			break;
	}
	return 0;
}
