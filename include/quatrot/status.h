/*
 * Status codes returned by every fallible quatrot function.
 *
 * The library never prints and never exits: it returns one of these and,
 * where a function has a result, writes it through its last parameter.
 * Only the program (src/cli) turns a status into a message and an exit status.
 */
#ifndef QUATROT_STATUS_H
#define QUATROT_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum qr_status {
	QR_OK = 0,
	QR_ERR_USAGE,		/* bad argument to a function or an option */
	QR_ERR_DEGENERATE,	/* zero axis or quaternion, non-finite number */
	QR_ERR_IO,		/* a read, write or rename failed; see errno */
	QR_ERR_NOMEM,		/* an allocation failed */
	QR_ERR_FORMAT,		/* the file format is unknown or not given */
	QR_ERR_PARSE,		/* the input is malformed */
	QR_ERR_UNSUPPORTED,	/* valid input that cannot be handled losslessly */
	QR_ERR_INTERNAL,	/* a broken invariant or a caught exception */
	QR_STATUS_MAX		/* number of codes; not a status */
} qr_status;

/* Returns a static, never NULL, description of s. */
const char	*qr_strerror(qr_status s);

#ifdef __cplusplus
}
#endif
#endif /* !QUATROT_STATUS_H */
