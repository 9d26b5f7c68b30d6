/* Descriptions of qr_status codes. */
#include "quatrot/status.h"

const char *
qr_strerror(qr_status s)
{
	switch (s) {
	case QR_OK:
		return "success";
	case QR_ERR_USAGE:
		return "invalid argument";
	case QR_ERR_DEGENERATE:
		return "degenerate input (zero length or not finite)";
	case QR_ERR_IO:
		return "input/output error";
	case QR_ERR_NOMEM:
		return "out of memory";
	case QR_ERR_FORMAT:
		return "unknown file format";
	case QR_ERR_PARSE:
		return "malformed input";
	case QR_ERR_UNSUPPORTED:
		return "cannot be handled without losing data";
	case QR_ERR_INTERNAL:
		return "internal error";
	case QR_STATUS_MAX:
		break;
	}
	return "unknown status";
}
