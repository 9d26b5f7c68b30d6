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

bool
starts_with_word(const char *s, const char *end, const char *word)
{
	size_t n = std::strlen(word);

	if ((size_t)(end - s) < n)
		return false;
	for (size_t i = 0; i < n; i++) {
		char c = s[i];
		if (c >= 'A' && c <= 'Z')
			c = (char)(c - 'A' + 'a');
		if (c != word[i])
			return false;
	}
	return true;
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

} // namespace

extern "C" int
qr_num_scan(const char *s, const char *end, struct qr_num *out)
{
	const char *p = s;
	bool negative = false;

	if (p < end && (*p == '+' || *p == '-')) {
		negative = *p == '-';
		p++;
	}
	if (starts_with_word(p, end, "inf") || starts_with_word(p, end, "nan")) {
		size_t n = 3;

		if (starts_with_word(p, end, "infinity"))
			n = 8;
		out->value = 0;
		out->value_f32 = 0;
		out->length = (size_t)(p - s) + n;
		out->digits = 0;
		out->finite = 0;
		return 1;
	}
	// from_chars takes no '+' and no hex here (chars_format::general).
	double v = 0;
	std::from_chars_result r = std::from_chars(p, end, v,
	    std::chars_format::general);
	if (r.ptr == p)
		return 0;
	out->length = (size_t)(r.ptr - s);
	out->digits = significant_digits(p, (size_t)(r.ptr - p));
	out->finite = r.ec == std::errc() && std::isfinite(v);
	// Out of range is overflow, or underflow to a tiny or zero value,
	// which strtod rounds correctly (from_chars leaves v unset).
	if (r.ec == std::errc::result_out_of_range) {
		char text[512];
		size_t n = (size_t)(r.ptr - p);

		if (n >= sizeof(text))
			n = sizeof(text) - 1;
		std::memcpy(text, p, n);
		text[n] = '\0';
		v = std::strtod(text, nullptr);
		out->finite = std::isfinite(v);
	}
	out->value = negative ? -v : v;
	out->value_f32 = 0;
	if (out->finite && out->digits <= 9) {
		// Read the float directly: float(double(decimal)) can round
		// twice and miss the nearest float.
		float f = 0;
		std::from_chars_result rf = std::from_chars(p, r.ptr, f,
		    std::chars_format::general);
		if (rf.ec == std::errc::result_out_of_range)
			f = (float)v;
		out->value_f32 = negative ? -f : f;
	}
	return 1;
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
