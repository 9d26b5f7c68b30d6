/*
 * The rotation options of the command line, each turned into a quaternion.
 *
 * Every parser takes the option's argument as typed and either writes the
 * rotation through out and returns QR_OK, or returns QR_ERR_USAGE or
 * QR_ERR_DEGENERATE and fills diag (its msg) with a sentence fragment
 * saying what is wrong, fit to follow "option -r: ".
 * Nothing is printed.
 */
#ifndef QUATROT_ROTSPEC_H
#define QUATROT_ROTSPEC_H

#include <stddef.h>

#include "quatrot/diag.h"
#include "quatrot/quat.h"
#include "quatrot/status.h"

enum qr_rotspec {
	QR_SPEC_ROTATE,		/* -r AXIS:ANGLE */
	QR_SPEC_QUAT,		/* -q W,X,Y,Z */
	QR_SPEC_QUAT_XYZW,	/* --quat-xyzw X,Y,Z,W */
	QR_SPEC_EULER,		/* -e SEQ:A,B,C */
	QR_SPEC_ALIGN,		/* --align FROM:TO */
	QR_SPEC_MATRIX		/* --matrix R00,R01,...,R22 */
};

/* How far from orthonormal with determinant 1 --matrix may be. */
#define QR_MATRIX_TOLERANCE	1e-6

qr_status	qr_rotspec_parse(enum qr_rotspec kind, const char *arg,
		    struct qr_quat *out, struct qr_diag *diag);
/*
 * The same, and for a rotation that parsed but was likely meant otherwise
 * writes a note into note (notelen bytes; empty if none) for a warning,
 * fit to follow "option -r: ": angles written without a unit, none beyond
 * 2 pi and some not whole, were read as degrees where radians look meant.
 */
qr_status	qr_rotspec_parse_noting(enum qr_rotspec kind, const char *arg,
		    struct qr_quat *out, struct qr_diag *diag, char *note,
		    size_t notelen);

/*
 * The rotation "-r arg" names, its angle as written times k / n (n > 0):
 * 360 degrees in four steps turns a quarter-turn each, exactly, and 720
 * degrees is two turns, not the identity its quaternion is.  The product
 * k * ANGLE is divided by n once, in double.  Errors as qr_rotspec_parse.
 */
qr_status	qr_rotspec_rotate_part(const char *arg, unsigned long k,
		    unsigned long n, struct qr_quat *out, struct qr_diag *diag);

/*
 * The angle of "-r arg" as written, in degrees (radians and turns
 * converted), for splitting it into steps.  Errors as qr_rotspec_parse.
 */
qr_status	qr_rotspec_rotate_degrees(const char *arg, double *out,
		    struct qr_diag *diag);

/*
 * Parses a direction: "x", "y", "z", "-x", "-y", "-z" or "X,Y,Z".  Its
 * length is not checked.  QR_ERR_USAGE or QR_ERR_DEGENERATE with diag as
 * above.
 */
qr_status	qr_rotspec_vector(const char *arg, struct qr_vec3 *out,
		    struct qr_diag *diag);

#endif /* !QUATROT_ROTSPEC_H */
