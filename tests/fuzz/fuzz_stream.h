/*
 * The shared driver of the OBJ and PLY fuzz harnesses (and the passes
 * of the round-trip harness).
 *
 * Each input is written to a memory file (memfd_create) and read back
 * through qr_reader_open on /proc/self/fd/N, as quatrot reads any named
 * file; the output goes to a discarding writer whose buffer, which holds
 * the whole output of a small input, is captured before it is dropped.
 * Every input goes through several passes (a collecting pass, the
 * identity, quarter turns with and without a pivot, a general rotation
 * with a pivot on every available kernel, a round trip) and the driver
 * checks what the passes must agree on; a broken invariant aborts, so
 * libFuzzer keeps the input.
 *
 * The format modules ask for 1 MiB (PLY) or 4 MiB (OBJ) of input at a
 * time, so a small input never reaches their refill paths whatever the
 * reader's initial buffer size.  For one input in eight the driver
 * therefore also builds a padded file, the input behind about one block
 * of filler that changes nothing, so that the input's own bytes straddle
 * the end of the first block; the module must then give the same status
 * as for the input alone.  QR_FUZZ_PAD in the environment pads every
 * input (to replay one through the padding whatever its hash).
 */
#ifndef QUATROT_FUZZ_STREAM_H
#define QUATROT_FUZZ_STREAM_H

#include <stddef.h>
#include <stdint.h>

#include "format.h"
#include "io.h"

/* Inputs above this size are skipped: per-input work stays bounded. */
#define FZ_MAX_INPUT	65536

/* A growable byte buffer owned by the harness. */
struct fz_bytes {
	uint8_t	*p;
	size_t	 len;
	size_t	 cap;
};

void	fz_bytes_reset(struct fz_bytes *b);
void	fz_bytes_put(struct fz_bytes *b, const void *data, size_t len);
void	fz_bytes_fill(struct fz_bytes *b, int c, size_t len);

/* A padded copy of an input, made by a format's pad function. */
struct fz_pad {
	struct fz_bytes	 file;		/* the padded input */
	const uint8_t	*same;		/* an input that must behave alike */
	size_t		 same_len;
	int		 same_points;	/* its rotated points count too */
};

struct fz_format {
	const char	*name;
	qr_status	(*process)(struct qr_reader *, struct qr_writer *,
			    struct qr_job *);
	/*
	 * Fills pad for this input and seed and returns 1, or returns 0
	 * when the input has no place for filler.
	 */
	int		(*pad)(const uint8_t *data, size_t size, uint32_t seed,
			    struct fz_pad *pad);
	/*
	 * 1 for OBJ: the passes give one status (but where a rotated value
	 * overflows) and keep the line structure.  0 for PLY: some
	 * rotations of integer coordinates are unsupported, and binary
	 * bodies keep their length instead of their lines.
	 */
	int		 text_only;
};

/* Called once from LLVMFuzzerInitialize. */
void	fz_stream_init(void);
/*
 * One pass of f over data[0, size), for a harness with passes of its
 * own: rot NULL collects; digits as job.digits.  The output of a
 * successful pass is copied to out, and *whole says whether all of it
 * was still in the writer's buffer.  data may be a previous output.
 */
qr_status	fz_stream_pass(const struct fz_format *f, const char *pass,
		    const uint8_t *data, size_t size,
		    const struct qr_rotation *rot, int digits,
		    struct qr_job *job, struct fz_bytes *out, int *whole);
/* The rotation by degrees about (x, y, z) about pivot (NULL: origin). */
void	fz_make_rotation(double x, double y, double z, double degrees,
	    const struct qr_vec3 *pivot, struct qr_rotation *out);
/* Runs every pass over one input; aborts on a broken invariant. */
void	fz_stream_one(const struct fz_format *f, const uint8_t *data,
	    size_t size);

/*
 * Whether the check named is left out: QR_FUZZ_SKIP in the environment
 * lists checks, comma-separated, to keep fuzzing past a bug that is
 * known and not yet fixed.  The names:
 *
 *	collect-status	a collecting pass refuses what the identity finds
 *			malformed
 *	roundtrip	+90 then -90 degrees equals 180 degrees twice
 *	reread		the general rotation's output reads back
 *	long-line	(OBJ) padding by one comment line without a newline
 */
int	fz_skip(const char *check);

/* Prints the broken invariant and aborts, for libFuzzer to keep the input. */
void	fz_fail(const char *fmt, ...)
	    __attribute__((format(printf, 1, 2), noreturn));

/* Whether a[0, alen) and b[0, blen) are the same bytes (NULL if empty). */
int	fz_same_bytes(const uint8_t *a, size_t alen, const uint8_t *b,
	    size_t blen);
/* The first offset where a and b differ, for messages. */
size_t	fz_first_difference(const uint8_t *a, size_t alen, const uint8_t *b,
	    size_t blen);
/* Whether the word w[0, n) is s. */
int	fz_is_word(const uint8_t *w, size_t n, const char *s);
/*
 * The size of the PLY type named w[0, n) (its name or its alias), or 0;
 * *real (if not NULL) is 0 for integers, 1 for float, 2 for double.
 */
size_t	fz_ply_type(const uint8_t *w, size_t n, int *real);

/* A well-mixed 32-bit hash of the input (FNV-1a, then a finalizer). */
uint32_t	fz_hash(const uint8_t *data, size_t size);

#endif /* !QUATROT_FUZZ_STREAM_H */
