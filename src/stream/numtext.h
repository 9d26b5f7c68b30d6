/*
 * Decimal text to and from float and double, behind a C interface.
 *
 * Implemented in numtext.cpp with C++17 std::from_chars and std::to_chars,
 * which libstdc++ 12 provides at fast_float speed and which write the
 * shortest decimal that reads back as the same value (printf cannot).
 */
#ifndef QUATROT_NUMTEXT_H
#define QUATROT_NUMTEXT_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Room for any number these functions write, with its terminating NUL. */
#define QR_NUM_MAX	40

/* What qr_num_scan found at the start of a token. */
struct qr_num {
	double	value;		/* nearest double to the decimal */
	float	value_f32;	/* nearest float */
	size_t	length;		/* bytes of the number, sign included */
	int	digits;		/* significant digits written, counted
				   exactly above 9; 0 if and only if the
				   token is zero, else at least 1 */
	int	finite;		/* 0 for inf, nan and overflow */
	int	has_double;	/* value is the nearest double, not a float */
};

/*
 * Reads the decimal number that starts at s (an optional '+' or '-',
 * digits, fraction, exponent; also "inf" and "nan" in any case, reported
 * as not finite) and stops before end.  Returns 0 if no number starts at
 * s, else 1 with *out filled.  The caller checks what follows the number.
 * The nearest float is always found; the nearest double only when
 * want_double is set, the token has more than 9 significant digits or the
 * float is out of range (has_double says which): otherwise value is the
 * float, widened, which is half the work for the common case.  A zero
 * token is one with no significant digit.  want_double QR_NUM_DOUBLE_ONLY
 * finds the nearest double alone, for a reader that keeps doubles (a
 * mesh being converted): value_f32 is then that double rounded, which
 * can miss the nearest float.
 */
#define QR_NUM_DOUBLE_ONLY	2

/*
 * The values of a text vector of n numbers, each scanned with want_double
 * set, into out: the nearest doubles where a token has more than 9
 * significant digits or a value is beyond float's range, else the nearest
 * floats (widened), as a rotation takes a vector of text that declares
 * no type.  Returns 1 where they are the doubles.
 */
int	qr_num_vector(const struct qr_num *num, int n, double *out);

int	qr_num_scan(const char *s, const char *end, int want_double,
	    struct qr_num *out);

/*
 * Write v to buf (at least QR_NUM_MAX bytes) and return the length,
 * without a NUL.  digits 0 means the shortest form that reads back as v;
 * otherwise that many significant digits (1 to 17).  -0 is written as 0.
 */
size_t	qr_num_format_f32(float v, int digits, char *buf);
size_t	qr_num_format_f64(double v, int digits, char *buf);

#ifdef __cplusplus
}
#endif
#endif /* !QUATROT_NUMTEXT_H */
