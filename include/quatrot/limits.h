/*
 * The caps quatrot applies to what an input may make it read, allocate or
 * spend time on.  Each has a name (as --limit NAME=VALUE and the
 * environment variable QUATROT_MAX_NAME spell it, a hyphen becoming an
 * underscore), a default, and a check placed before the allocation or
 * the loop it guards.  Going over a limit is QR_ERR_UNSUPPORTED, with the
 * limit's id left in the diagnostic: the input may be valid, just larger
 * than this run allows.
 */
#ifndef QUATROT_LIMITS_H
#define QUATROT_LIMITS_H

#include <stddef.h>
#include <stdint.h>

#include "quatrot/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The limits; QR_LIMIT_NONE (0) marks a diagnostic that names none. */
enum qr_limit {
	QR_LIMIT_NONE = 0,
	QR_LIMIT_INPUT,		/* bytes of a .gltf or .glb, read whole */
	QR_LIMIT_JSON,		/* bytes of glTF JSON text */
	QR_LIMIT_JSON_DEPTH,	/* nesting of JSON arrays and objects */
	QR_LIMIT_NODE_DEPTH,	/* depth of a glTF node tree */
	QR_LIMIT_BUFFER,	/* bytes of one glTF buffer */
	QR_LIMIT_BUFFERS,	/* bytes of all of an asset's buffers */
	QR_LIMIT_DATA_URI,	/* bytes one data: URI decodes to */
	QR_LIMIT_ACCESSOR,	/* elements of one glTF accessor */
	QR_LIMIT_DRACO_RATIO,	/* values a Draco stream decodes to per byte */
	QR_LIMIT_DRACO_SYMBOLS,	/* symbols of one attribute Draco re-encodes */
	QR_LIMIT_MESHOPT_RATIO,	/* bytes a meshopt view decodes to per byte */
	QR_LIMIT_PLY_HEADER,	/* bytes of a PLY header */
	QR_LIMIT_PLY_RECORD,	/* bytes of one ascii or list PLY record */
	QR_LIMIT_OBJ_STATEMENT,	/* bytes of one OBJ v or vn statement */
	QR_LIMIT_COUNT		/* number of ids; not a limit */
};

/* Every limit's value, indexed by enum qr_limit (value[0] is unused). */
struct qr_limits {
	uint64_t	value[QR_LIMIT_COUNT];
};

/* What a limit is, for --help, the man page's LIMITS and messages. */
struct qr_limit_info {
	const char	*name;		/* "ply-header" */
	const char	*env;		/* "QUATROT_MAX_PLY_HEADER" */
	uint64_t	 def;		/* the default */
	uint64_t	 min, max;	/* the values accepted */
	const char	*unit;		/* "bytes", "levels", ... */
};

/* The description of id, or NULL for QR_LIMIT_NONE or one out of range. */
const struct qr_limit_info *qr_limit_describe(enum qr_limit id);

/* Sets every limit of out to its default. */
void		qr_limits_default(struct qr_limits *out);

/*
 * The value of limit id in l, its default when l is NULL.  id must be a
 * limit (not QR_LIMIT_NONE).
 */
uint64_t	qr_limit_get(const struct qr_limits *l, enum qr_limit id);

/*
 * Writes "WHAT: over the limit NAME=MAX" into buf[0, size), truncated to
 * fit and NUL-terminated (size > 0): how every message about a limit
 * reads.
 */
void		qr_limit_message(char *buf, size_t size, enum qr_limit id,
		    uint64_t max, const char *what);

/*
 * Finds the limit called name[0, len) (no NUL needed): QR_ERR_USAGE if
 * there is none.
 */
qr_status	qr_limit_find(const char *name, size_t len, enum qr_limit *out);

/*
 * Parses a limit's value: decimal digits with an optional binary suffix
 * k, M, G or T (KiB, MiB, GiB, TiB), from the limit's min to its max.
 * QR_ERR_USAGE for anything else, out untouched.
 */
qr_status	qr_limit_parse(enum qr_limit id, const char *text,
		    uint64_t *out);

#ifdef __cplusplus
}
#endif
#endif /* !QUATROT_LIMITS_H */
