// Decimal conversion through std::from_chars and std::to_chars; see
// numtext.h.  Nothing here throws, and nothing crosses the C boundary
// but plain values.
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <system_error>

#include "numtext.h"

namespace {

bool
is_digit(char c)
{
	return c >= '0' && c <= '9';
}

// Counts significant digits in the mantissa of s[0, len): leading zeros
// (before or after the point) do not count; trailing zeros do, since the
// writer chose to give them.
int
significant_digits(const char *s, size_t len)
{
	int digits = 0;
	bool leading = true;

	for (size_t i = 0; i < len; i++) {
		char c = s[i];
		if (c == 'e' || c == 'E')
			break;
		if (!is_digit(c))
			continue;
		if (leading && c == '0')
			continue;
		leading = false;
		digits++;
	}
	return digits;
}

template <typename T>
size_t
format(T v, int digits, char *buf)
{
	std::to_chars_result r;

	if (v == 0)
		v = 0;	// -0 is written as 0
	if (digits > 0)
		r = std::to_chars(buf, buf + QR_NUM_MAX - 1, v,
		    std::chars_format::general, digits);
	else
		r = std::to_chars(buf, buf + QR_NUM_MAX - 1, v);
	if (r.ec != std::errc())
		return 0;
	*r.ptr = '\0';
	return (size_t)(r.ptr - buf);
}


// The nearest double to the decimal p[0, n), also for results that
// from_chars reports out of range (overflow to inf, underflow to a tiny
// or zero value, which strtod rounds correctly).
double
parse_double(const char *p, const char *end)
{
	double v = 0;
	std::from_chars_result r = std::from_chars(p, end, v,
	    std::chars_format::general);

	if (r.ec == std::errc::result_out_of_range) {
		char text[512];
		size_t n = (size_t)(end - p);

		if (n >= sizeof(text))
			n = sizeof(text) - 1;
		std::memcpy(text, p, n);
		text[n] = '\0';
		v = std::strtod(text, nullptr);
	}
	return v;
}

} // namespace

extern "C" int
qr_num_scan(const char *s, const char *end, int want_double,
    struct qr_num *out)
{
	const char *p = s;
	bool negative = false;

	if (p < end && (*p == '+' || *p == '-')) {
		negative = *p == '-';
		p++;
		// One sign only: from_chars would take a second '-'.
		if (p < end && (*p == '+' || *p == '-'))
			return 0;
	}
	// The first parse also finds the number's extent; from_chars takes
	// no '+' and no hex here (chars_format::general).
	float f = 0;
	double d = 0;
	bool only_double = want_double == QR_NUM_DOUBLE_ONLY;
	std::from_chars_result r = only_double ?
	    std::from_chars(p, end, d, std::chars_format::general) :
	    std::from_chars(p, end, f, std::chars_format::general);
	if (r.ptr == p)
		return 0;
	if (r.ec == std::errc() && !std::isfinite(only_double ? d : f)) {
		// from_chars reads "inf", "infinity" and "nan" too.
		out->value = only_double ? d : f;
		out->value_f32 = (float)out->value;
		out->length = (size_t)(r.ptr - s);
		out->digits = 0;
		out->finite = 0;
		out->has_double = 1;
		return 1;
	}
	out->length = (size_t)(r.ptr - s);
	// Nine characters hold at most nine digits: then only "is it zero"
	// matters, and the value parsed answers it.
	if (r.ptr - p <= 9 && r.ec == std::errc())
		out->digits = only_double ? d != 0 : f != 0;
	else
		out->digits = significant_digits(p, (size_t)(r.ptr - p));
	if (only_double) {
		if (r.ec != std::errc())
			d = parse_double(p, r.ptr);
		out->value = negative ? -d : d;
		out->value_f32 = (float)out->value;
		out->finite = std::isfinite(d);
		out->has_double = 1;
		return 1;
	}
	// Read the float directly: float(double(decimal)) can round twice
	// and miss the nearest float.  The double is read when asked for, for
	// long tokens, and when the value is beyond float's range.
	if (want_double || out->digits > 9 || r.ec != std::errc()) {
		double v = parse_double(p, r.ptr);

		out->value = negative ? -v : v;
		out->finite = std::isfinite(v);
		out->has_double = 1;
		if (r.ec != std::errc())
			f = (float)v;
	} else {
		out->value = negative ? -(double)f : (double)f;
		out->finite = 1;
		out->has_double = 0;
	}
	out->value_f32 = negative ? -f : f;
	return 1;
}

extern "C" int
qr_num_vector(const struct qr_num *num, int n, double *out)
{
	bool wide = false;

	for (int i = 0; i < n; i++)
		wide = wide || num[i].digits > 9 ||
		    !std::isfinite(num[i].value_f32);
	for (int i = 0; i < n; i++)
		out[i] = wide ? num[i].value : (double)num[i].value_f32;
	return wide;
}

extern "C" size_t
qr_num_format_f32(float v, int digits, char *buf)
{
	return format(v, digits, buf);
}

extern "C" size_t
qr_num_format_f64(double v, int digits, char *buf)
{
	return format(v, digits, buf);
}
