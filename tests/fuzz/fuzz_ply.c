/*
 * libFuzzer harness for the PLY stream edit (qr_ply_process,
 * src/stream/ply*.c).
 *
 * The input is a PLY file; fuzz_stream.c runs it through every pass.
 * The padding gives the first element about 1 MiB (PLY is read in 1 MiB
 * blocks) of extra all-zero records in front of the input's own, raising
 * its count to match, so that the input's records straddle the end of a
 * block.  A zero record is valid for any element: 0 fits every type, and
 * a list count of 0 is an empty list.  Text records are written as "0"
 * tokens spread out by blanks, to keep the token count low.  Only
 * headers with LF line ends are padded; the padded file must give the
 * status the input gives alone.
 */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "fuzz_stream.h"

/* The block the PLY edit reads at a time (BLOCK, ply_internal.h). */
#define PLY_BLOCK	(1u << 20)
/*
 * Bytes per token of a padded text body: "0" and blanks.  Blanks are
 * skipped far faster than numbers are read, so this keeps the padding
 * of a text body to a few hundred tokens.
 */
#define TOKEN_SPAN	4096
#define WORDS_MAX	8

static int
is_blank(uint8_t c)
{
	return c == ' ' || c == '\t' || c == '\f' || c == '\v';
}

/* Splits a line into at most WORDS_MAX words; more gives WORDS_MAX + 1. */
static size_t
split(const uint8_t *p, size_t n, const uint8_t *w[], size_t wl[])
{
	size_t i = 0, k = 0;

	while (i < n) {
		while (i < n && is_blank(p[i]))
			i++;
		if (i == n)
			break;
		if (k == WORDS_MAX)
			return WORDS_MAX + 1;
		w[k] = p + i;
		while (i < n && !is_blank(p[i]))
			i++;
		wl[k] = (size_t)(p + i - w[k]);
		k++;
	}
	return k;
}

/* An element count as ply_header.c takes it: 1 to 10 digits, below 2^32. */
static int
count_of(const uint8_t *w, size_t n, uint64_t *out)
{
	uint64_t v = 0;
	size_t i;

	if (n == 0 || n > 10)
		return 0;
	for (i = 0; i < n; i++) {
		if (w[i] < '0' || w[i] > '9')
			return 0;
		v = v * 10 + (uint64_t)(w[i] - '0');
	}
	if (v > UINT32_MAX)
		return 0;
	*out = v;
	return 1;
}

/* What the padding needs to know of a header. */
struct head {
	int		 ascii;		/* else binary */
	const uint8_t	*count;		/* the first element's count word */
	size_t		 count_len;
	uint64_t	 records;	/* its value */
	size_t		 props;		/* the first element's properties */
	size_t		 zero_size;	/* of its all-zero binary record */
	size_t		 body;		/* offset of the body */
};

/* Reads the header as ply_header.c does; 0 if it is not fit for padding. */
static int
read_head(const uint8_t *data, size_t size, struct head *h)
{
	const uint8_t *w[WORDS_MAX];
	size_t at = 0, wl[WORDS_MAX], n, elements = 0;
	int have_format = 0;

	memset(h, 0, sizeof(*h));
	if (size < 4 || memcmp(data, "ply\n", 4) != 0)
		return 0;
	at = 4;
	for (;;) {
		const uint8_t *nl = memchr(data + at, '\n', size - at);
		size_t len;

		if (nl == NULL)
			return 0;
		len = (size_t)(nl - (data + at));
		if (memchr(data + at, '\r', len) != NULL)
			return 0;
		n = split(data + at, len, w, wl);
		if (n == 1 && fz_is_word(w[0], wl[0], "end_header")) {
			h->body = at + len + 1;
			break;
		}
		if (n == 3 && fz_is_word(w[0], wl[0], "format")) {
			h->ascii = fz_is_word(w[1], wl[1], "ascii");
			have_format = 1;
		} else if (n == 3 && fz_is_word(w[0], wl[0], "element")) {
			if (elements++ == 0) {
				if (!count_of(w[2], wl[2], &h->records))
					return 0;
				h->count = w[2];
				h->count_len = wl[2];
			}
		} else if (n >= 1 && fz_is_word(w[0], wl[0], "property") &&
		    elements == 1) {
			size_t s;

			if (n == 5 && fz_is_word(w[1], wl[1], "list"))
				s = fz_ply_type(w[2], wl[2], NULL);
			else if (n == 3)
				s = fz_ply_type(w[1], wl[1], NULL);
			else
				return 0;
			if (s == 0)
				return 0;
			h->props++;
			h->zero_size += s;
		}
		at += len + 1;
	}
	return have_format && elements > 0 && h->props > 0;
}

static int
ply_pad(const uint8_t *data, size_t size, uint32_t seed, struct fz_pad *pad)
{
	static uint8_t zeros[4096];
	static char token[TOKEN_SPAN];
	struct head h;
	size_t span, target, width, k, i, j;
	char count[32];

	if (!read_head(data, size, &h))
		return 0;
	span = size - h.body < 4096 ? size - h.body : 4096;
	target = PLY_BLOCK - seed % (span + 1);
	width = h.ascii ? h.props * TOKEN_SPAN : h.zero_size;
	if (width > sizeof(zeros) && !h.ascii)
		return 0;
	k = target / width;
	/* An empty vertex element is not checked at all: keep it empty. */
	if (k == 0 || h.records == 0 || h.records + k > UINT32_MAX)
		return 0;

	fz_bytes_put(&pad->file, data, (size_t)(h.count - data));
	snprintf(count, sizeof(count), "%llu",
	    (unsigned long long)(h.records + k));
	fz_bytes_put(&pad->file, count, strlen(count));
	fz_bytes_put(&pad->file, h.count + h.count_len,
	    h.body - (size_t)(h.count + h.count_len - data));
	if (h.ascii) {
		if (token[0] == '\0') {
			token[0] = '0';
			memset(token + 1, ' ', TOKEN_SPAN - 1);
		}
		for (i = 0; i < k; i++)
			for (j = 0; j < h.props; j++) {
				token[TOKEN_SPAN - 1] = j + 1 < h.props ? '\t' :
				    '\n';
				fz_bytes_put(&pad->file, token, TOKEN_SPAN);
			}
		/* Blanks up to the target, before the input's own records. */
		fz_bytes_fill(&pad->file, ' ', target - k * width);
	} else {
		for (i = 0; i < k; i++)
			fz_bytes_put(&pad->file, zeros, width);
	}
	fz_bytes_put(&pad->file, data + h.body, size - h.body);
	return 1;
}

static const struct fz_format ply_format = {
	"ply", qr_ply_process, ply_pad, 0
};

int	LLVMFuzzerInitialize(int *, char ***);
int	LLVMFuzzerTestOneInput(const uint8_t *, size_t);

int
LLVMFuzzerInitialize(int *argc, char ***argv)
{
	(void)argc;
	(void)argv;
	fz_stream_init();
	return 0;
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	fz_stream_one(&ply_format, data, size);
	return 0;
}
