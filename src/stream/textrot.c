/* Rotating a vector written as three decimal tokens; see textrot.h. */
#include <math.h>
#include <string.h>

#include "textrot.h"

/* The token, negated as text: a sign dropped or added, zero unchanged. */
static void
negate_token(const char *tok, size_t len, int is_zero, char *buf,
    const char **ptr, size_t *outlen)
{
	if (is_zero) {
		*ptr = tok;
		*outlen = len;
	} else if (tok[0] == '-') {
		*ptr = tok + 1;
		*outlen = len - 1;
	} else {
		size_t skip = tok[0] == '+';

		buf[0] = '-';
		memcpy(buf + 1, tok + skip, len - skip);
		*ptr = buf;
		*outlen = len - skip + 1;
	}
}

int
qr_text_rotate(const struct qr_rotation *rot, enum qr_vector_kind kind,
    enum qr_text_precision precision, int digits,
    const struct qr_text_vec *in, struct qr_text_out *out)
{
	int i, exact = 0, computed = 0, wide;
	float f[3];
	double d[3];

	out->computed[0] = out->computed[1] = out->computed[2] = 0;

	for (i = 0; i < 3; i++) {
		/* The pivot shifts points; directions are never shifted. */
		int shifted = kind == QR_POINTS && rot->t[i] != 0;

		if (rot->is_permutation && !shifted) {
			int from = rot->perm[i];

			if (rot->sign[i] > 0) {
				out->ptr[i] = in->tok[from];
				out->len[i] = in->len[from];
			} else {
				negate_token(in->tok[from], in->len[from],
				    in->num[from].digits == 0, out->buf[i],
				    &out->ptr[i], &out->len[i]);
			}
			exact++;
		} else {
			computed = 1;
		}
	}
	if (!computed)
		return exact;

	wide = precision == QR_TEXT_F64;
	if (precision == QR_TEXT_BY_DIGITS)
		for (i = 0; i < 3; i++)
			wide |= in->num[i].digits > 9;
	for (i = 0; i < 3 && !wide; i++)
		f[i] = in->num[i].value_f32;
	/* A value beyond float's range is kept in double. */
	for (i = 0; i < 3 && !wide; i++)
		wide = f[i] - f[i] != 0;
	if (!wide) {
		qr_rotate(rot, kind, QR_F32, f, 1, sizeof(f));
		/*
		 * Near float's limit a rotated value can overflow: where the
		 * precision follows the tokens, widen; where it is a float
		 * property's, there is nothing to write.
		 */
		for (i = 0; i < 3; i++)
			wide |= f[i] - f[i] != 0;
		if (wide && precision == QR_TEXT_F32)
			return -1;
	}
	if (wide) {
		for (i = 0; i < 3; i++) {
			struct qr_num n = in->num[i];

			/* Widened: read the token again, as a double. */
			if (!n.has_double)
				qr_num_scan(in->tok[i], in->tok[i] + in->len[i],
				    1, &n);
			d[i] = n.value;
		}
		qr_rotate(rot, kind, QR_F64, d, 1, sizeof(d));
	}
	for (i = 0; i < 3; i++) {
		int shifted = kind == QR_POINTS && rot->t[i] != 0;

		if (rot->is_permutation && !shifted)
			continue;
		out->computed[i] = 1;
		out->value[i] = wide ? d[i] : (double)f[i];
		/* Even double can overflow: nothing finite to write. */
		if (!isfinite(out->value[i]))
			return -1;
		out->ptr[i] = out->buf[i];
		out->len[i] = wide ? qr_num_format_f64(d[i], digits,
		    out->buf[i]) : qr_num_format_f32(f[i], digits, out->buf[i]);
	}
	return exact;
}
