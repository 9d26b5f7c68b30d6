/*
 * quatrot: messages on stderr, one whole line at a time, and statuses
 * mapped to exit codes.
 */
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <pthread.h>
#include <signal.h>

#include "cli.h"

static void line_vadd(struct line *l, const char *fmt, va_list ap)
    __attribute__((format(printf, 2, 0)));

static void
line_vadd(struct line *l, const char *fmt, va_list ap)
{
	size_t room = sizeof(l->text) - 1 - l->len;
	int n = vsnprintf(l->text + l->len, room + 1, fmt, ap);

	if (n > 0)
		l->len += (size_t)n < room ? (size_t)n : room;
}

void
line_add(struct line *l, const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	line_vadd(l, fmt, ap);
	va_end(ap);
}

/* Writes the message, ending it with a newline, and empties it. */
void
line_send(struct line *l)
{
	const char *p = l->text;
	size_t n;

	if (l->len == 0 || l->text[l->len - 1] != '\n')
		l->text[l->len++] = '\n';
	for (n = l->len; n > 0;) {
		ssize_t w = write(STDERR_FILENO, p, n);

		if (w < 0 && errno == EINTR)
			continue;
		if (w <= 0)
			break;
		p += w;
		n -= (size_t)w;
	}
	l->len = 0;
}

/* Prints a message of one or more whole lines on stderr. */
void
say(const char *fmt, ...)
{
	struct line l;
	va_list ap;

	l.len = 0;
	va_start(ap, fmt);
	line_vadd(&l, fmt, ap);
	va_end(ap);
	line_send(&l);
}

static int usage_message(const char *fmt, va_list ap)
    __attribute__((format(printf, 1, 0)));

/* Prints a usage error on stderr; returns exit status 2. */
static int
usage_message(const char *fmt, va_list ap)
{
	struct line l;

	l.len = 0;
	line_add(&l, "%s: ", progname);
	line_vadd(&l, fmt, ap);
	line_add(&l, "\nTry 'quatrot --help' for more information.\n");
	line_send(&l);
	return EXIT_USAGE;
}

/* A usage error found while one file of several is being rotated. */
int
usage_status(const char *fmt, ...)
{
	va_list ap;
	int status;

	va_start(ap, fmt);
	status = usage_message(fmt, ap);
	va_end(ap);
	return status;
}

/* Reports a usage error and exits with status 2, before any work. */
void
usage_error(const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	usage_message(fmt, ap);
	va_end(ap);
	exit(EXIT_USAGE);
}

/* The name of the input in messages. */
const char *
input_name(const struct request *req)
{
	return req->input != NULL ? req->input : "stdin";
}

/*
 * The length of the well-formed UTF-8 sequence of two bytes or more at p
 * (which is NUL-terminated), or 0 if there is none there or it encodes a
 * C1 control character.
 */
static size_t
utf8_length(const unsigned char *p)
{
	unsigned char lo = 0x80, hi = 0xbf;
	size_t n, i;

	if (p[0] >= 0xc2 && p[0] <= 0xdf)
		n = 2;
	else if (p[0] >= 0xe0 && p[0] <= 0xef)
		n = 3;
	else if (p[0] >= 0xf0 && p[0] <= 0xf4)
		n = 4;
	else
		return 0;
	if (p[0] == 0xc2)
		lo = 0xa0;
	else if (p[0] == 0xe0)
		lo = 0xa0;
	else if (p[0] == 0xed)
		hi = 0x9f;
	else if (p[0] == 0xf0)
		lo = 0x90;
	else if (p[0] == 0xf4)
		hi = 0x8f;
	for (i = 1; i < n; i++, lo = 0x80, hi = 0xbf)
		if (p[i] < lo || p[i] > hi)
			return 0;
	return n;
}

/*
 * Adds text[0, n) to a message with every byte that is neither printable
 * ASCII nor part of well-formed UTF-8 written as \xNN, so that the bytes
 * of a binary input quoted in a message never reach a terminal raw.
 */
void
line_escaped(struct line *l, const char *text, size_t n)
{
	const unsigned char *p = (const unsigned char *)text;
	size_t i, k;

	for (i = 0; i < n && p[i] != '\0'; i += k) {
		k = utf8_length(p + i);
		if (k > 0 && i + k <= n) {
			line_add(l, "%.*s", (int)k, (const char *)p + i);
			continue;
		}
		k = 1;
		if (p[i] >= 0x20 && p[i] < 0x7f)
			line_add(l, "%c", p[i]);
		else
			line_add(l, "\\x%02x", p[i]);
	}
}

/*
 * Prints the message "quatrot: NAME: WHERE" and text[0, n) (escaped) on
 * stderr: a message about the input, quoting its bytes.
 */
void
input_message(const struct request *req, const char *where,
    const char *text, size_t n)
{
	struct line l;

	l.len = 0;
	line_add(&l, "%s: %s: %s", progname, input_name(req), where);
	line_escaped(&l, text, n);
	line_send(&l);
}

/*
 * input_message() for msg after where, saying how to raise the limit the
 * input went over, if any.
 */
static void
limit_message(const struct request *req, const char *where, const char *msg,
    enum qr_limit id)
{
	const struct qr_limit_info *info = qr_limit_describe(id);
	struct line l;

	l.len = 0;
	line_add(&l, "%s: %s: %s", progname, input_name(req), where);
	line_escaped(&l, msg, strlen(msg));
	if (info != NULL)
		line_add(&l, " %s; raise it with --limit %s=N or %s",
		    info->unit, info->name, info->env);
	line_send(&l);
}

/*
 * Reports a diagnostic: the message, at its line or byte offset, and the
 * exit status it maps to.
 */
int
report_diag(const struct request *req, qr_status st, const struct qr_diag *d)
{
	const char *msg = d->msg[0] != '\0' ? d->msg : qr_strerror(st);
	char where[64] = "";

	if (d->line > 0)
		snprintf(where, sizeof(where), "line %llu: ",
		    (unsigned long long)d->line);
	else if (d->has_offset)
		snprintf(where, sizeof(where), "byte %llu: ",
		    (unsigned long long)d->offset);
	limit_message(req, where, msg, d->limit);
	return st == QR_ERR_UNSUPPORTED ? EXIT_LOSSY : EXIT_INPUT;
}

/*
 * Reports a failed format pass: an input error, or the diagnostic, and
 * the exit status it maps to.
 */
int
report(const struct request *req, qr_status st, const struct qr_job *job,
    const struct qr_reader *in)
{
	if (st == QR_ERR_IO && in->error != 0) {
		say("%s: %s: %s\n", progname, input_name(req),
		    strerror(in->error));
		return EXIT_INPUT;
	}
	return report_diag(req, st, &job->diag);
}

/* Prints each line of w[0, len) on stderr after prefix, escaped. */
void
print_lines(const struct request *req, const char *prefix, const char *w,
    size_t len)
{
	const char *end = w + len, *stop;

	for (; w < end; w = stop + 1) {
		if ((stop = memchr(w, '\n', (size_t)(end - w))) == NULL)
			stop = end;
		input_message(req, prefix, w, (size_t)(stop - w));
	}
}

/* Prints each line of w[0, len) as a warning, unless --quiet. */
void
print_warning_lines(const struct request *req, const char *w, size_t len)
{
	if (!req->quiet)
		print_lines(req, "warning: ", w, len);
}

/* Prints the warnings of a format pass, unless --quiet. */
void
print_warnings(const struct request *req, const struct qr_job *job)
{
	print_warning_lines(req, job->warnings, strlen(job->warnings));
	if (job->warnings_dropped > 0 && !req->quiet)
		say("%s: %s: warning: and %u more\n", progname,
		    input_name(req), job->warnings_dropped);
}

double
seconds_now(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* Maps a glTF status to an exit status, after printing its diagnostic. */
int
report_gltf(const struct request *req, qr_status st,
    const struct qr_diag *diag)
{
	const char *msg = diag->msg[0] != '\0' ? diag->msg : qr_strerror(st);

	limit_message(req, "", msg, diag->limit);
	return st == QR_ERR_UNSUPPORTED ? EXIT_LOSSY : EXIT_INPUT;
}

/* "s" unless n is 1. */
const char *
plural(size_t n)
{
	return n == 1 ? "" : "s";
}
