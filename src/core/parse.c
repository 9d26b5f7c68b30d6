/* Strict number parsing; see parse.h. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "parse.h"

static int
is_digit(char c)
{
	return c >= '0' && c <= '9';
}

/* Returns the length of the decimal number at s, or 0 if none starts there. */
static size_t
number_length(const char *s)
{
	size_t i = 0, digits = 0;

	if (s[i] == '+' || s[i] == '-')
		i++;
	while (is_digit(s[i])) {
		i++;
		digits++;
	}
	if (s[i] == '.') {
		i++;
		while (is_digit(s[i])) {
			i++;
			digits++;
		}
	}
	if (digits == 0)
		return 0;
	if (s[i] == 'e' || s[i] == 'E') {
		size_t j = i + 1;

		if (s[j] == '+' || s[j] == '-')
			j++;
		if (is_digit(s[j])) {
			while (is_digit(s[j]))
				j++;
			i = j;
		}
	}
	return i;
}

qr_status
qr_parse_number(const char *s, const char **end, double *out)
{
	size_t len = number_length(s);
	char buf[512], *stop;
	double v;

	if (len == 0)
		return QR_ERR_USAGE;
	if (len >= sizeof(buf))
		return QR_ERR_USAGE;
	memcpy(buf, s, len);
	buf[len] = '\0';
	errno = 0;
	v = strtod(buf, &stop);
	if (stop != buf + len)
		return QR_ERR_USAGE;
	if (isinf(v))
		return QR_ERR_DEGENERATE;
	*out = v;
	*end = s + len;
	return QR_OK;
}

qr_status
qr_parse_numbers(const char *s, double *out, size_t n, size_t *got,
    size_t *bad)
{
	qr_status st;
	const char *p = s, *end;
	size_t fields = 1, i;
	double v;

	for (i = 0; s[i] != '\0'; i++)
		fields += s[i] == ',';
	*got = fields;
	if (fields != n)
		return QR_ERR_USAGE;
	for (i = 0; i < n; i++) {
		st = qr_parse_number(p, &end, &v);
		if (st == QR_OK && *end != (i + 1 < n ? ',' : '\0'))
			st = QR_ERR_USAGE;
		if (st != QR_OK) {
			*bad = i;
			return st;
		}
		out[i] = v;
		p = end + 1;
	}
	return QR_OK;
}
