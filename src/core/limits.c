/*
 * The table of limits: names, defaults and the values accepted.
 * The defaults are far above any asset seen in practice and far below
 * what would exhaust a machine; the maxima keep a raised limit inside
 * what the code guarded by it can handle (sizes that fit the types it
 * uses, recursion that fits the stack), and the minima those of the
 * blocks a format module reads at a time: a statement or record shorter
 * than a block is never measured on its own.
 */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "quatrot/limits.h"

#define KiB	((uint64_t)1 << 10)
#define MiB	((uint64_t)1 << 20)
#define GiB	((uint64_t)1 << 30)
#define TiB	((uint64_t)1 << 40)

static const struct qr_limit_info table[QR_LIMIT_COUNT] = {
	[QR_LIMIT_INPUT]	 = { "input", "QUATROT_MAX_INPUT",
				     2 * GiB, 1, TiB, "bytes" },
	/* The JSON index holds 32-bit offsets. */
	[QR_LIMIT_JSON]		 = { "json", "QUATROT_MAX_JSON",
				     512 * MiB, 1, 4 * GiB - 1, "bytes" },
	[QR_LIMIT_JSON_DEPTH]	 = { "json-depth", "QUATROT_MAX_JSON_DEPTH",
				     64, 1, 1024, "levels" },
	[QR_LIMIT_NODE_DEPTH]	 = { "node-depth", "QUATROT_MAX_NODE_DEPTH",
				     1024, 1, 4096, "levels" },
	[QR_LIMIT_BUFFER]	 = { "buffer", "QUATROT_MAX_BUFFER",
				     2 * GiB, 1, TiB, "bytes" },
	[QR_LIMIT_BUFFERS]	 = { "buffers", "QUATROT_MAX_BUFFERS",
				     4 * GiB, 1, TiB, "bytes" },
	[QR_LIMIT_DATA_URI]	 = { "data-uri", "QUATROT_MAX_DATA_URI",
				     256 * MiB, 1, 64 * GiB, "bytes" },
	[QR_LIMIT_ACCESSOR]	 = { "accessor", "QUATROT_MAX_ACCESSOR",
				     (uint64_t)1 << 28, 1, (uint64_t)1 << 40,
				     "elements" },
	[QR_LIMIT_DRACO_RATIO]	 = { "draco-ratio", "QUATROT_MAX_DRACO_RATIO",
				     1024, 1, 1 << 20, "values per byte" },
	[QR_LIMIT_DRACO_SYMBOLS] = { "draco-symbols",
				     "QUATROT_MAX_DRACO_SYMBOLS",
				     (uint64_t)1 << 24, 1 << 10,
				     (uint64_t)1 << 31, "symbols" },
	[QR_LIMIT_MESHOPT_RATIO] = { "meshopt-ratio",
				     "QUATROT_MAX_MESHOPT_RATIO",
				     256, 1, 1 << 20, "bytes per byte" },
	[QR_LIMIT_PLY_HEADER]	 = { "ply-header", "QUATROT_MAX_PLY_HEADER",
				     MiB, 64, GiB, "bytes" },
	[QR_LIMIT_PLY_RECORD]	 = { "ply-record", "QUATROT_MAX_PLY_RECORD",
				     16 * MiB, MiB, GiB, "bytes" },
	[QR_LIMIT_OBJ_STATEMENT] = { "obj-statement",
				     "QUATROT_MAX_OBJ_STATEMENT",
				     64 * MiB, 4 * MiB, GiB, "bytes" },
};

const struct qr_limit_info *
qr_limit_describe(enum qr_limit id)
{
	if (id <= QR_LIMIT_NONE || id >= QR_LIMIT_COUNT)
		return NULL;
	return &table[id];
}

void
qr_limits_default(struct qr_limits *out)
{
	int id;

	out->value[QR_LIMIT_NONE] = 0;
	for (id = QR_LIMIT_NONE + 1; id < QR_LIMIT_COUNT; id++)
		out->value[id] = table[id].def;
}

uint64_t
qr_limit_get(const struct qr_limits *l, enum qr_limit id)
{
	return l != NULL ? l->value[id] : table[id].def;
}

void
qr_limit_message(char *buf, size_t size, enum qr_limit id, uint64_t max,
    const char *what)
{
	snprintf(buf, size, "%s: over the limit %s=%llu", what, table[id].name,
	    (unsigned long long)max);
}

qr_status
qr_limit_find(const char *name, size_t len, enum qr_limit *out)
{
	int id;

	for (id = QR_LIMIT_NONE + 1; id < QR_LIMIT_COUNT; id++)
		if (strlen(table[id].name) == len &&
		    memcmp(table[id].name, name, len) == 0) {
			*out = (enum qr_limit)id;
			return QR_OK;
		}
	return QR_ERR_USAGE;
}

qr_status
qr_limit_parse(enum qr_limit id, const char *text, uint64_t *out)
{
	const struct qr_limit_info *info = qr_limit_describe(id);
	uint64_t v = 0, scale = 1;
	const char *p = text;

	if (info == NULL || *p < '0' || *p > '9')
		return QR_ERR_USAGE;
	for (; *p >= '0' && *p <= '9'; p++) {
		if (v > (UINT64_MAX - 9) / 10)
			return QR_ERR_USAGE;
		v = v * 10 + (uint64_t)(*p - '0');
	}
	switch (*p) {
	case '\0':
		break;
	case 'k':
		scale = KiB;
		break;
	case 'M':
		scale = MiB;
		break;
	case 'G':
		scale = GiB;
		break;
	case 'T':
		scale = TiB;
		break;
	default:
		return QR_ERR_USAGE;
	}
	if (*p != '\0' && p[1] != '\0')
		return QR_ERR_USAGE;
	if (v > info->max / scale)
		return QR_ERR_USAGE;
	v *= scale;
	if (v < info->min || v > info->max)
		return QR_ERR_USAGE;
	*out = v;
	return QR_OK;
}
