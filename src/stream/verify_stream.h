/*
 * --verify for OBJ and PLY: a written output read back and compared with
 * its input.
 *
 * Both files are read by the collecting pass of their format, the input
 * on a second thread, and their vectors paired in order: every value is
 * judged by qr_verify_vector() (include/quatrot/verify.h), and every byte
 * outside the values, between them and around them, must be the same in
 * both files.  An output that cannot be read again, or holds other
 * vectors than the input, fails the check too.
 */
#ifndef QUATROT_VERIFY_STREAM_H
#define QUATROT_VERIFY_STREAM_H

#include "detect.h"
#include "format.h"
#include "quatrot/verify.h"

/*
 * Compares output with input, both of format f (OBJ or PLY), into v,
 * started by qr_verify_init().  QR_OK when the comparison was made,
 * whatever it found; QR_ERR_IO, QR_ERR_NOMEM, or the input's own error,
 * with diag set, when it could not be.
 */
qr_status	qr_verify_stream(enum qr_format f, const char *input,
		    const char *output, const struct qr_limits *limits,
		    struct qr_verify *v, struct qr_diag *diag);

#endif /* !QUATROT_VERIFY_STREAM_H */
