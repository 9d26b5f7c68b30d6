/* Filling a struct qr_diag; see include/quatrot/diag.h. */
#include <stdarg.h>
#include <stdio.h>

#include "quatrot/diag.h"

static qr_status
diag_vset(struct qr_diag *d, qr_status status, uint64_t line,
    uint64_t offset, int has_offset, const char *fmt, va_list ap)
{
	vsnprintf(d->msg, sizeof(d->msg), fmt, ap);
	d->line = line;
	d->offset = offset;
	d->has_offset = has_offset;
	d->limit = QR_LIMIT_NONE;
	d->pointer[0] = '\0';
	return status;
}

qr_status
qr_diag_set(struct qr_diag *d, qr_status status, uint64_t line,
    const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	status = diag_vset(d, status, line, 0, 0, fmt, ap);
	va_end(ap);
	return status;
}

qr_status
qr_diag_offset(struct qr_diag *d, qr_status status, uint64_t offset,
    const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	status = diag_vset(d, status, 0, offset, 1, fmt, ap);
	va_end(ap);
	return status;
}

qr_status
qr_diag_limit(struct qr_diag *d, uint64_t line, enum qr_limit id,
    uint64_t max, const char *what)
{
	qr_limit_message(d->msg, sizeof(d->msg), id, max, what);
	d->line = line;
	d->offset = 0;
	d->has_offset = 0;
	d->limit = id;
	d->pointer[0] = '\0';
	return QR_ERR_UNSUPPORTED;
}

