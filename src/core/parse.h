/*
 * Strict parsing of the numbers and vectors written on the command line.
 *
 * A number is plain decimal: an optional sign, digits with an optional
 * fraction (at least one digit in all), and an optional exponent.  Hex
 * floats, "inf", "nan", spaces and anything else are refused, as is a
 * value whose magnitude overflows a double, and a number written with 512
 * characters or more.
 */
#ifndef QUATROT_PARSE_H
#define QUATROT_PARSE_H

#include <stddef.h>

#include "quatrot/status.h"

/*
 * Parses the number that starts at s and ends at the first character that
 * cannot continue it; *end is set to that character.  QR_ERR_USAGE if no
 * number starts at s, QR_ERR_DEGENERATE if it overflows.
 */
qr_status	qr_parse_number(const char *s, const char **end, double *out);

/*
 * Parses exactly n comma-separated numbers making up all of s into out[].
 * *got is the number of comma-separated fields seen.  QR_ERR_USAGE for a
 * wrong count or a field that is not a number (its index in *bad),
 * QR_ERR_DEGENERATE for an overflowing field (its index in *bad).
 */
qr_status	qr_parse_numbers(const char *s, double *out, size_t n,
		    size_t *got, size_t *bad);

#endif /* !QUATROT_PARSE_H */
