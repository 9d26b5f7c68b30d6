/*
 * libFuzzer harness for the OBJ stream edit (qr_obj_process, src/stream/obj.c).
 *
 * The input is an OBJ file; fuzz_stream.c runs it through every pass.
 * The padding puts about 4 MiB (obj.c reads 4 MiB blocks) of comment
 * lines in front of the input, so that its statements straddle the end
 * of the first block and the block is split between two threads, in one
 * of three ways chosen by the seed (which also chooses where in the
 * input the block ends):
 *
 *	0	whole comment lines: the input means what it meant alone;
 *	1	the last comment line ends in a backslash continuation,
 *	2	or one comment line fills the whole block, without a newline:
 *		either way the input's first statement joins the comment,
 *		so the padded file means what the input after its first
 *		statement means alone (or the whole input, when that
 *		statement holds a NUL byte, refused even in a comment).
 */
#include <stdint.h>
#include <string.h>

#include "fuzz_stream.h"

/* The block obj.c reads at a time. */
#define OBJ_BLOCK	(4u << 20)
/* The comment lines of the padding. */
#define LINE_LEN	1024

/*
 * The input after its first statement: past the first newline that no
 * backslash (or backslash and CR) continues, as obj.c ends statements.
 */
static size_t
after_first_statement(const uint8_t *data, size_t size)
{
	size_t i;

	for (i = 0; i < size; i++) {
		if (data[i] != '\n')
			continue;
		if (i >= 1 && data[i - 1] == '\\')
			continue;
		if (i >= 2 && data[i - 1] == '\r' && data[i - 2] == '\\')
			continue;
		return i + 1;
	}
	return size;
}

static int
obj_pad(const uint8_t *data, size_t size, uint32_t seed, struct fz_pad *pad)
{
	static uint8_t line[LINE_LEN];
	size_t span, at, filler, full, last, i;
	int variant = (int)((seed >> 13) % (fz_skip("long-line") ? 2 : 3));

	/*
	 * A UTF-8 byte order mark is one only at the start of the file
	 * (obj.c keeps it and reads its block after it): it goes first,
	 * and the filler stands in front of the rest of the input.
	 */
	if (size >= 3 && memcmp(data, "\xef\xbb\xbf", 3) == 0) {
		fz_bytes_put(&pad->file, data, 3);
		data += 3;
		size -= 3;
	}
	span = size < 4096 ? size : 4096;

	/*
	 * The block ends at byte at of the input: anywhere in its first 4
	 * KiB, or (half the time, where there is one) just before or after
	 * a backslash, CR or LF, where statements end or continue.
	 */
	at = seed % (span + 1);
	if (seed & (1u << 20)) {
		size_t special = 0, pick;

		for (i = 0; i < span; i++)
			special += data[i] == '\\' || data[i] == '\r' ||
			    data[i] == '\n';
		if (special > 0) {
			pick = (seed >> 21) % special;
			for (i = 0; i < span; i++)
				if ((data[i] == '\\' || data[i] == '\r' ||
				    data[i] == '\n') && pick-- == 0)
					break;
			at = i + ((seed >> 30) & 1);
		}
	}
	filler = OBJ_BLOCK - at;

	pad->same = data;
	pad->same_len = size;
	pad->same_points = 1;
	if (variant != 0) {
		size_t skip = after_first_statement(data, size);

		/*
		 * A NUL byte is refused wherever it is, in a comment too:
		 * then the padded file means what the whole input means.
		 */
		if (memchr(data, '\0', skip) == NULL) {
			pad->same = data + skip;
			pad->same_len = size - skip;
		}
	}
	if (variant == 2) {
		fz_bytes_put(&pad->file, "#", 1);
		fz_bytes_fill(&pad->file, 'x', filler - 1);
	} else {
		if (line[0] == '\0') {
			line[0] = '#';
			memset(line + 1, 'x', LINE_LEN - 2);
			line[LINE_LEN - 1] = '\n';
		}
		/* Whole lines, then one of 64 to 64 + LINE_LEN bytes. */
		full = (filler - 64) / LINE_LEN;
		last = filler - full * LINE_LEN;
		for (i = 0; i < full; i++)
			fz_bytes_put(&pad->file, line, LINE_LEN);
		fz_bytes_put(&pad->file, "#", 1);
		if (variant == 0) {
			fz_bytes_fill(&pad->file, 'x', last - 2);
			fz_bytes_put(&pad->file, "\n", 1);
		} else {
			fz_bytes_fill(&pad->file, 'x', last - 3);
			fz_bytes_put(&pad->file, "\\\n", 2);
		}
	}
	fz_bytes_put(&pad->file, data, size);
	return 1;
}

static const struct fz_format obj_format = {
	"obj", qr_obj_process, obj_pad, 1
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
	fz_stream_one(&obj_format, data, size);
	return 0;
}
