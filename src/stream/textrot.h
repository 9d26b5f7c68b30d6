/*
 * Rotating one vector written as three decimal tokens, for the text
 * formats (OBJ, ASCII PLY).
 *
 * Exact rotations (signed axis permutations) move and negate the tokens
 * as written; a zero token is never given a sign, and a component the
 * pivot shifts is computed instead.  Other rotations parse the tokens,
 * rotate through the kernel (qr_rotate, count 1) and write the shortest
 * decimal that reads back as the result, or the given number of digits.
 */
#ifndef QUATROT_TEXTROT_H
#define QUATROT_TEXTROT_H

#include <stddef.h>

#include "numtext.h"
#include "quatrot/kernel.h"

/*
 * The longest number token quatrot rewrites, its sign not counted: a
 * negation adds or removes a sign, so the output of any rotation can be
 * read again.
 */
#define QR_TOKEN_MAX	256

/* Whether the len bytes at p, a leading sign not counted, are few enough. */
static inline int
qr_token_fits(const char *p, size_t len)
{
	if (len > 0 && (*p == '-' || *p == '+'))
		len--;
	return len <= QR_TOKEN_MAX;
}

enum qr_text_precision {
	QR_TEXT_BY_DIGITS,	/* double if a token has > 9 digits, else float */
	QR_TEXT_F32,
	QR_TEXT_F64
};

struct qr_text_vec {
	const char	*tok[3];	/* the three tokens, as written */
	size_t		 len[3];	/* each fits qr_token_fits */
	struct qr_num	 num[3];	/* each finite; has_double set for
					   QR_TEXT_F64 and for any token of
					   more than 9 digits */
};

struct qr_text_out {
	const char	*ptr[3];	/* into the input tokens or buf */
	size_t		 len[3];
	int		 computed[3];	/* 0: a token moved as text */
	double		 value[3];	/* the result, where computed */
	char		 buf[3][QR_TOKEN_MAX + QR_NUM_MAX];
};

/*
 * Writes the rotation of in to out and returns how many components were
 * moved exactly as text, or -1 if a result overflows: past double, or
 * past float with QR_TEXT_F32 (QR_TEXT_BY_DIGITS widens to double).
 */
int	qr_text_rotate(const struct qr_rotation *rot, enum qr_vector_kind kind,
	    enum qr_text_precision precision, int digits,
	    const struct qr_text_vec *in, struct qr_text_out *out);

#endif /* !QUATROT_TEXTROT_H */
