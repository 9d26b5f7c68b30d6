/* Format detection; see detect.h. */
#include <math.h>
#include <string.h>
#include <strings.h>

#include "detect.h"

#define NELEM(a)	(sizeof(a) / sizeof((a)[0]))

static const char *const names[] = { "unknown", "obj", "ply", "gltf", "glb",
    "off", "stl", "drc" };

/*
 * Magic numbers of compressed data, and the extension each goes with.
 * bzip2's "BZh", which text may start with, is followed by a block size
 * digit and the block magic.
 */
static const struct {
	const char	*magic;
	size_t		 len;
	const char	*block;		/* at offset len + 1, or NULL */
	const char	*ext;
	const char	*what;
} packings[] = {
	{ "\x1f\x8b", 2, NULL, "gz", "gzip-compressed data" },
	{ "\x28\xb5\x2f\xfd", 4, NULL, "zst", "zstd-compressed data" },
	{ "\xfd" "7zXZ\0", 6, NULL, "xz", "xz-compressed data" },
	{ "BZh", 3, "1AY&SY", "bz2", "bzip2-compressed data" },
	{ "PK\x03\x04", 4, NULL, "zip", "a zip archive" }
};

/* Byte order marks of text that is not UTF-8; UTF-32 first, as it is longer. */
static const struct {
	const char	*mark;
	size_t		 len;
	const char	*what;
} encodings[] = {
	{ "\xff\xfe\0\0", 4, "UTF-32LE text" },
	{ "\0\0\xfe\xff", 4, "UTF-32BE text" },
	{ "\xff\xfe", 2, "UTF-16LE text" },
	{ "\xfe\xff", 2, "UTF-16BE text" }
};

enum qr_format
qr_format_named(const char *name)
{
	size_t i;

	for (i = 1; i < NELEM(names); i++)
		if (strcmp(name, names[i]) == 0)
			return (enum qr_format)i;
	return QR_FORMAT_UNKNOWN;
}

/* The extension of path's last component, without its dot, or NULL. */
static const char *
extension(const char *path)
{
	const char *slash = strrchr(path, '/');
	const char *dot = strrchr(slash != NULL ? slash : path, '.');

	return dot != NULL ? dot + 1 : NULL;
}

enum qr_format
qr_format_of_path(const char *path)
{
	const char *ext = extension(path);
	size_t i;

	for (i = 1; ext != NULL && i < NELEM(names); i++)
		if (strcasecmp(ext, names[i]) == 0)
			return (enum qr_format)i;
	return QR_FORMAT_UNKNOWN;
}

const char *
qr_packing_of_path(const char *path)
{
	const char *ext = extension(path);
	size_t i;

	for (i = 0; ext != NULL && i < NELEM(packings); i++)
		if (strcasecmp(ext, packings[i].ext) == 0)
			return packings[i].what;
	return NULL;
}

const char *
qr_format_name(enum qr_format f)
{
	return names[f];
}

static int
is_space(char c)
{
	return c == ' ' || (c >= '\t' && c <= '\r');
}

/* Whether head[0, len) starts with the n bytes of s. */
static int
starts(const char *head, size_t len, const char *s, size_t n)
{
	return len >= n && memcmp(head, s, n) == 0;
}

/* What compressed data or non-UTF-8 text head starts with, or NULL. */
static const char *
packing_of_content(const char *head, size_t len)
{
	size_t i;

	for (i = 0; i < NELEM(packings); i++) {
		size_t n = packings[i].len;
		const char *block = packings[i].block;

		if (starts(head, len, packings[i].magic, n) && (block == NULL ||
		    (len > n && starts(head + n + 1, len - n - 1, block,
		    strlen(block)))))
			return packings[i].what;
	}
	for (i = 0; i < NELEM(encodings); i++)
		if (starts(head, len, encodings[i].mark, encodings[i].len))
			return encodings[i].what;
	return NULL;
}

/*
 * The offset of the first byte in head[0, len) that text does not hold
 * (a control character other than tab, line ends, form feed, vertical
 * tab and the DOS end-of-file mark), or len if there is none.  Bytes from
 * 0x80 up are text: OBJ files carry Latin-1 names.
 */
static size_t
first_binary(const char *head, size_t len)
{
	size_t i;

	for (i = 0; i < len; i++) {
		unsigned char c = (unsigned char)head[i];

		if (c < 0x20 && !(c >= '\t' && c <= '\r') && c != 0x1a)
			break;
	}
	return i;
}

static uint32_t
le32(const char *p)
{
	const unsigned char *u = (const unsigned char *)p;

	return (uint32_t)u[0] | (uint32_t)u[1] << 8 | (uint32_t)u[2] << 16 |
	    (uint32_t)u[3] << 24;
}

/*
 * Whether head is a binary STL: an 80-byte header and a triangle count
 * that the size matches.  Of a pipe only the first bytes are known: they
 * must not be text, and every float of the triangles among them must be 0
 * or of a magnitude a model has.
 */
static int
is_binary_stl(const char *head, size_t len, uint64_t size)
{
	uint64_t count;
	size_t i, j;

	if (len < 84)
		return 0;
	count = le32(head + 80);
	if (size != QR_SIZE_UNKNOWN)
		return size == 84 + 50 * count;
	if (count == 0 || len < 84 + 50 || first_binary(head, len) == len)
		return 0;
	for (i = 84; i + 50 <= len && i < 84 + 50 * count; i += 50)
		for (j = 0; j < 12; j++) {
			uint32_t bits = le32(head + i + 4 * j);
			float v;

			memcpy(&v, &bits, sizeof(v));
			if (v != 0 && !(fabsf(v) > 1e-20f && fabsf(v) < 1e20f))
				return 0;
		}
	return 1;
}

/* The first word of the first line that is not blank or a '#' comment. */
static const char *
first_word(const char *head, size_t len, size_t *n)
{
	const char *p = head, *end = head + len;

	for (;;) {
		while (p < end && is_space(*p))
			p++;
		if (p < end && *p == '#') {
			while (p < end && *p != '\n')
				p++;
			continue;
		}
		break;
	}
	for (*n = 0; p + *n < end && !is_space(p[*n]) && p[*n] != '\0';
	    (*n)++)
		;
	return p;
}

/* Whether word[0, n) is an OFF keyword: [ST][C][N][4][n]OFF. */
static int
is_off_keyword(const char *word, size_t n)
{
	static const char *const prefixes[] = { "ST", "C", "N", "4", "n" };
	size_t i, k;

	for (i = 0; i < NELEM(prefixes); i++) {
		k = strlen(prefixes[i]);
		if (n >= k + 3 && memcmp(word, prefixes[i], k) == 0) {
			word += k;
			n -= k;
		}
	}
	return n == 3 && memcmp(word, "OFF", 3) == 0;
}

/* Whether the text head[0, len) holds word, in any case. */
static int
holds_word(const char *head, size_t len, const char *word)
{
	size_t i, n = strlen(word);

	for (i = 0; i + n <= len; i++)
		if (strncasecmp(head + i, word, n) == 0)
			return 1;
	return 0;
}

/*
 * The format of content: magic numbers, then keywords, then text (OBJ)
 * or binary data (QR_FORMAT_UNKNOWN).  *what names an STL's kind.
 */
static enum qr_format
format_of_content(const char *head, size_t len, uint64_t size,
    const char **what)
{
	const char *word;
	size_t i = 0, n;

	*what = NULL;
	if (starts(head, len, "glTF", 4))
		return QR_FORMAT_GLB;
	if (len >= 4 && memcmp(head, "ply", 3) == 0 &&
	    (head[3] == '\n' || head[3] == '\r'))
		return QR_FORMAT_PLY;
	if (starts(head, len, "DRACO", 5))
		return QR_FORMAT_DRC;
	/* A UTF-8 byte order mark may come before the JSON. */
	if (starts(head, len, "\xef\xbb\xbf", 3))
		i = 3;
	while (i < len && is_space(head[i]))
		i++;
	if (i < len && head[i] == '{')
		return QR_FORMAT_GLTF;
	/* A binary STL's header may start with "solid" too. */
	if (is_binary_stl(head, len, size)) {
		*what = "binary STL";
		return QR_FORMAT_STL;
	}
	word = first_word(head, len, &n);
	if (is_off_keyword(word, n))
		return QR_FORMAT_OFF;
	if (n == 5 && strncasecmp(word, "solid", 5) == 0 &&
	    first_binary(head, len) == len && (holds_word(head, len,
	    "facet") || holds_word(head, len, "endsolid"))) {
		*what = "ASCII STL";
		return QR_FORMAT_STL;
	}
	return first_binary(head, len) < len ? QR_FORMAT_UNKNOWN :
	    QR_FORMAT_OBJ;
}

qr_status
qr_detect(const char *path, enum qr_format forced, const char *head,
    size_t len, uint64_t size, enum qr_format *f, struct qr_diag *d)
{
	const char *what = packing_of_content(head, len);
	size_t at;

	*f = forced;
	if (what == NULL && path != NULL)
		what = qr_packing_of_path(path);
	if (what == NULL && *f == QR_FORMAT_UNKNOWN && path != NULL)
		*f = qr_format_of_path(path);
	if (what == NULL && *f == QR_FORMAT_UNKNOWN) {
		*f = format_of_content(head, len, size, &what);
		/* OFF and STL are read (for a conversion); what was only
		 * an STL's kind. */
		if (*f == QR_FORMAT_STL || *f == QR_FORMAT_DRC)
			what = NULL;
		if (*f == QR_FORMAT_UNKNOWN) {
			at = first_binary(head, len);
			if (head[at] == '\0')
				return qr_diag_offset(d, QR_ERR_FORMAT, at,
				    "a NUL byte: binary data of no format "
				    "quatrot reads");
			return qr_diag_offset(d, QR_ERR_FORMAT, at,
			    "a control byte (\\x%02x): binary data of no "
			    "format quatrot reads", (unsigned char)head[at]);
		}
	}
	if (what != NULL)
		return qr_diag_set(d, QR_ERR_UNSUPPORTED, 0, "%s is not "
		    "supported by this version", what);
	return QR_OK;
}

/* Whether the PLY header in head[0, len) holds line before end_header. */
static int
head_holds(const char *head, size_t len, const char *line)
{
	size_t i, n = strlen(line);

	for (i = 0; i + n <= len; i++) {
		if (memcmp(head + i, line, n) == 0)
			return 1;
		if (i + 10 <= len && memcmp(head + i, "end_header", 10) == 0)
			break;
	}
	return 0;
}

int
qr_ply_head_is_big_endian(const char *head, size_t len)
{
	return head_holds(head, len, "format binary_big_endian");
}

int
qr_ply_head_is_binary(const char *head, size_t len)
{
	return head_holds(head, len, "format binary");
}
