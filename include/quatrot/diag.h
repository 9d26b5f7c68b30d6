/*
 * Where and why a function failed: the one diagnostic that every quatrot
 * module fills, in C and in C++, beside the status it returns.  The
 * message says what is wrong; the program (src/cli), which alone prints,
 * adds the file and what happens next.
 */
#ifndef QUATROT_DIAG_H
#define QUATROT_DIAG_H

#include <stdint.h>

#include "quatrot/limits.h"
#include "quatrot/status.h"

#ifdef __cplusplus
extern "C" {
#endif

struct qr_diag {
	char		msg[512];	/* one sentence, no newline; "" if none */
	char		pointer[256];	/* glTF: the JSON pointer of the place */
	uint64_t	line;		/* text: the 1-based line, or 0 */
	uint64_t	offset;		/* the byte offset, if has_offset */
	int		has_offset;
	enum qr_limit	limit;		/* the limit gone over, or none */
};

/*
 * Sets the diagnostic (the place a line, a byte offset, or none) and
 * returns status; fmt is printf-like.
 */
qr_status	qr_diag_set(struct qr_diag *d, qr_status status, uint64_t line,
		    const char *fmt, ...) __attribute__((format(printf, 4, 5)));
qr_status	qr_diag_offset(struct qr_diag *d, qr_status status,
		    uint64_t offset, const char *fmt, ...)
		    __attribute__((format(printf, 4, 5)));
/*
 * QR_ERR_UNSUPPORTED for going over limit id of value max at line (0:
 * none): the message is "WHAT: over the limit NAME=MAX".
 */
qr_status	qr_diag_limit(struct qr_diag *d, uint64_t line, enum qr_limit id,
		    uint64_t max, const char *what);

#ifdef __cplusplus
}
#endif
#endif /* !QUATROT_DIAG_H */
