/*
 * quatrot: rotate 3D assets by an axis-angle or a quaternion.
 *
 * This is the only file that prints or exits.  It parses the command line,
 * composes the rotation options in the order given, and maps every
 * qr_status to a message and an exit status:
 *	0 success, 1 bad input or failed output, 2 usage error,
 *	3 valid input that cannot be handled without losing data.
 */
#include <errno.h>
#include <inttypes.h>
#include <getopt.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "detect.h"
#include "quatrot/gltf.h"
#include "quatrot/gltf_rotate.h"
#include "format.h"
#include "io.h"
#include "parse.h"
#include "quatrot/kernel.h"
#include "quatrot/quat.h"
#include "rotspec.h"

#define QUATROT_VERSION	"0.1.0"

#define EXIT_INPUT	1
#define EXIT_USAGE	2
#define EXIT_LOSSY	3

static const char *progname = "quatrot";

enum long_only {
	OPT_QUAT_XYZW = 256,
	OPT_ALIGN,
	OPT_MATRIX,
	OPT_PRINT,
	OPT_KERNEL,
	OPT_ALLOW_UNKNOWN,
	OPT_DIGITS,
	OPT_QUIET,
	OPT_FAIL_FAST,
	OPT_KEEP_GOING,
	OPT_LIMIT
};

static const struct option long_options[] = {
	{ "rotate",	required_argument,	NULL, 'r' },
	{ "quat",	required_argument,	NULL, 'q' },
	{ "quat-xyzw",	required_argument,	NULL, OPT_QUAT_XYZW },
	{ "euler",	required_argument,	NULL, 'e' },
	{ "align",	required_argument,	NULL, OPT_ALIGN },
	{ "matrix",	required_argument,	NULL, OPT_MATRIX },
	{ "print",	no_argument,		NULL, OPT_PRINT },
	{ "kernel",	required_argument,	NULL, OPT_KERNEL },
	{ "pivot",	required_argument,	NULL, 'p' },
	{ "mode",	required_argument,	NULL, 'm' },
	{ "allow-unknown", no_argument,		NULL, OPT_ALLOW_UNKNOWN },
	{ "from",	required_argument,	NULL, 'f' },
	{ "to",		required_argument,	NULL, 't' },
	{ "output",	required_argument,	NULL, 'o' },
	{ "in-place",	no_argument,		NULL, 'i' },
	{ "output-dir",	required_argument,	NULL, 'O' },
	{ "jobs",	required_argument,	NULL, 'j' },
	{ "fail-fast",	no_argument,		NULL, OPT_FAIL_FAST },
	{ "keep-going",	no_argument,		NULL, OPT_KEEP_GOING },
	{ "limit",	required_argument,	NULL, OPT_LIMIT },
	{ "digits",	required_argument,	NULL, OPT_DIGITS },
	{ "dry-run",	no_argument,		NULL, 'n' },
	{ "verbose",	no_argument,		NULL, 'v' },
	{ "quiet",	no_argument,		NULL, OPT_QUIET },
	{ "help",	no_argument,		NULL, 'h' },
	{ "version",	no_argument,		NULL, 'V' },
	{ NULL,		0,			NULL, 0 }
};

static void
usage(FILE *f)
{
	fprintf(f,
	    "usage: quatrot [-hnVv] [-f format] [-m mode] [-o output] [-p pivot]\n"
	    "               [-t format] [--allow-unknown] [--digits n]\n"
	    "               [--kernel name] [--limit name=value] [--quiet]\n"
	    "               rotation ... [input]\n"
	    "       quatrot -i [options] [-j n] [--fail-fast | --keep-going]\n"
	    "               rotation ... input ...\n"
	    "       quatrot -O dir [options] [-j n] [--fail-fast | --keep-going]\n"
	    "               rotation ... input ...\n"
	    "       quatrot --print rotation ...\n"
	    "rotations, applied in the order given:\n"
	    "  -r, --rotate AXIS:ANGLE   AXIS x, y, z, -x, -y, -z or X,Y,Z;"
	    " ANGLE in deg (default), rad or turn\n"
	    "  -q, --quat W,X,Y,Z        quaternion, scalar first\n"
	    "      --quat-xyzw X,Y,Z,W   quaternion, scalar last\n"
	    "  -e, --euler SEQ:A,B,C     Euler angles; xyz extrinsic, XYZ"
	    " intrinsic\n"
	    "      --align FROM:TO       shortest arc taking FROM onto TO\n"
	    "      --matrix R00,...,R22  3x3 rotation matrix, row-major\n"
	    "input and output (input - or none: standard input):\n"
	    "  -o, --output FILE         write FILE (default: standard output)\n"
	    "  -i, --in-place            rewrite each input file\n"
	    "  -O, --output-dir DIR      write each input into DIR under its"
	    " own name\n"
	    "  -j, --jobs N              rotate N files at a time (default:"
	    " the cores)\n"
	    "      --fail-fast           start no file after one failed\n"
	    "      --keep-going          rotate every file whatever fails"
	    " (default)\n"
	    "  -f, --from FORMAT         obj, ply, gltf or glb (default: from"
	    " the name, then the content)\n"
	    "  -t, --to FORMAT           output format (default: from the -o"
	    " name, else the input's)\n"
	    "  -p, --pivot PIVOT         origin (default), center, centroid or"
	    " X,Y,Z\n"
	    "  -m, --mode MODE           glTF: bake (default), root or local\n"
	    "      --allow-unknown       glTF: rotate despite unknown required"
	    " extensions\n"
	    "      --digits N            significant digits of rotated numbers"
	    " in text (default: shortest)\n"
	    "      --limit NAME=VALUE    raise or lower a limit (see the man"
	    " page's LIMITS)\n"
	    "  -n, --dry-run             read, rotate and check; write"
	    " nothing\n"
	    "  -v, --verbose             report what was done on standard"
	    " error\n"
	    "      --quiet               report errors only\n"
	    "      --print               print the composed rotation and exit\n"
	    "      --kernel NAME         auto, scalar, sse2, avx2 or avx512\n"
	    "  -h, --help                show this help\n"
	    "  -V, --version             show the version\n");
}

/*
 * A message being built, written to stderr with one write(2) when it is
 * whole, so that the messages of files rotated side by side never mix
 * within a line.  What does not fit is cut.
 */
struct line {
	char	text[4096];
	size_t	len;
};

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

static void line_add(struct line *l, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

static void
line_add(struct line *l, const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	line_vadd(l, fmt, ap);
	va_end(ap);
}

/* Writes the message, ending it with a newline, and empties it. */
static void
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

static void say(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/* Prints a message of one or more whole lines on stderr. */
static void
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

static int usage_status(const char *fmt, ...)
    __attribute__((format(printf, 1, 2)));

/* A usage error found while one file of several is being rotated. */
static int
usage_status(const char *fmt, ...)
{
	va_list ap;
	int status;

	va_start(ap, fmt);
	status = usage_message(fmt, ap);
	va_end(ap);
	return status;
}

static void usage_error(const char *fmt, ...)
    __attribute__((format(printf, 1, 2), noreturn));

/* Reports a usage error and exits with status 2, before any work. */
static void
usage_error(const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	usage_message(fmt, ap);
	va_end(ap);
	exit(EXIT_USAGE);
}

/*
 * The option getopt_long stopped at, for a message: the long option as
 * typed up to any '=', else the short option letter.
 */
static const char *
option_word(const char *arg, int letter)
{
	static char word[64];

	if (strncmp(arg, "--", 2) == 0) {
		snprintf(word, sizeof(word), "%.*s", (int)strcspn(arg, "="),
		    arg);
	} else {
		snprintf(word, sizeof(word), "-%c", letter);
	}
	return word;
}

/*
 * The number of edits (a byte inserted, deleted or replaced, or two
 * neighbours swapped) that turn a[0, n) into b[0, m); n and m are below 64.
 */
static size_t
edit_distance(const char *a, size_t n, const char *b, size_t m)
{
	size_t d[64][64], i, j, best;

	for (i = 0; i <= n; i++)
		d[i][0] = i;
	for (j = 0; j <= m; j++)
		d[0][j] = j;
	for (i = 1; i <= n; i++)
		for (j = 1; j <= m; j++) {
			best = d[i - 1][j - 1] + (a[i - 1] != b[j - 1]);
			if (d[i - 1][j] + 1 < best)
				best = d[i - 1][j] + 1;
			if (d[i][j - 1] + 1 < best)
				best = d[i][j - 1] + 1;
			if (i > 1 && j > 1 && a[i - 1] == b[j - 2] &&
			    a[i - 2] == b[j - 1] && d[i - 2][j - 2] + 1 < best)
				best = d[i - 2][j - 2] + 1;
			d[i][j] = best;
		}
	return d[n][m];
}

/*
 * The long option nearest to word (an unknown long option as typed, with
 * its dashes), for a hint, or NULL if none is near: the fewest edits among
 * the options within half their length in edits of it, or sharing their
 * first four letters with it.  Ties go to the option listed first.
 */
static const char *
nearest_option(const char *word)
{
	const struct option *o, *best = NULL;
	size_t n, m, d, best_d = SIZE_MAX;

	word += strspn(word, "-");
	n = strlen(word);
	if (n >= 64)
		return NULL;
	for (o = long_options; o->name != NULL; o++) {
		m = strlen(o->name);
		d = edit_distance(word, n, o->name, m);
		if ((2 * d <= m || (m >= 4 && n >= 4 &&
		    strncmp(word, o->name, 4) == 0)) && d < best_d) {
			best = o;
			best_d = d;
		}
	}
	return best != NULL ? best->name : NULL;
}

/*
 * Reports a long option that getopt_long did not take: one it does not
 * know (with the nearest one as a hint), an abbreviation of several, or
 * an argument given to an option that takes none.
 */
static void
bad_long_option(const char *arg, int known)
{
	const char *word = option_word(arg, 0), *hint;
	const struct option *o;
	char list[256] = "";
	size_t n = strlen(word + 2), matches = 0;

	if (known)
		usage_error("option %s takes no argument", word);
	for (o = long_options; o->name != NULL; o++)
		if (strncmp(o->name, word + 2, n) == 0 && n > 0) {
			snprintf(list + strlen(list), sizeof(list) -
			    strlen(list), "%s--%s", matches > 0 ? ", " : "",
			    o->name);
			matches++;
		}
	if (matches > 1)
		usage_error("option %s is ambiguous: %s", word, list);
	if ((hint = nearest_option(word)) != NULL)
		usage_error("unknown option %s; did you mean --%s?", word,
		    hint);
	usage_error("unknown option %s", word);
}

/* Prints x with %.17g, and -0 as 0. */
static void
print_number(double x, const char *sep)
{
	printf("%.17g%s", x + 0.0, sep);
}

/*
 * The --print format: the quaternion normalized with w >= 0, the axis and
 * angle in degrees (axis 1,0,0 for the identity), the matrix row-major.
 * The angle is computed in long double so that quarter-turns print exact.
 */
static void
print_rotation(const struct qr_rotation *rot)
{
	const struct qr_quat *q = &rot->q;
	long double vx = q->x, vy = q->y, vz = q->z;
	long double n = sqrtl(vx * vx + vy * vy + vz * vz);
	long double degrees = 0;
	double axis[3] = { 1, 0, 0 };
	int i;

	printf("quaternion ");
	print_number(q->w, " ");
	print_number(q->x, " ");
	print_number(q->y, " ");
	print_number(q->z, "\n");
	if (n > 0) {
		axis[0] = (double)(vx / n);
		axis[1] = (double)(vy / n);
		axis[2] = (double)(vz / n);
		degrees = 2 * atan2l(n, (long double)q->w) * 180 /
		    3.141592653589793238462643383279502884L;
	}
	printf("axis-angle ");
	for (i = 0; i < 3; i++)
		print_number(axis[i], " ");
	print_number((double)degrees, "\n");
	printf("matrix");
	for (i = 0; i < 9; i++) {
		printf(" ");
		print_number(rot->r.m[i], "");
	}
	printf("\n");
}

static void
select_kernel(const char *name, const char *source)
{
	enum qr_kernel k;

	if (qr_kernel_from_name(name, &k) != QR_OK)
		usage_error("%s: unknown kernel '%s' (use auto, scalar, sse2, "
		    "avx2 or avx512)", source, name);
	if (qr_kernel_select(k) != QR_OK)
		usage_error("%s: kernel '%s' is not available on this CPU or "
		    "in this build", source, name);
}

/* Flushes and closes stdout, so that a failed write is an error. */
static void
close_stdout(void)
{
	if (fflush(stdout) != 0 || ferror(stdout) || fclose(stdout) != 0) {
		say("%s: stdout: %s\n", progname,
		    strerror(errno != 0 ? errno : EIO));
		exit(EXIT_INPUT);
	}
}

/* What the command line asked for, beyond the rotation. */
struct request {
	const char	*input;		/* path, or NULL for stdin */
	const char	*output;	/* path, or NULL for stdout */
	enum qr_format	 from, to;
	int		 in_place, dry_run, verbose, digits;
	int		 allow_unknown;
	enum { PIVOT_ORIGIN, PIVOT_POINT, PIVOT_CENTER, PIVOT_CENTROID } pivot;
	struct qr_vec3	 pivot_point;
	const char	*mode;
	int		 quiet;
	struct qr_limits limits;	/* defaults, QUATROT_MAX_*, --limit */
};

/* The name of the input in messages. */
static const char *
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
static void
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
static void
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
static int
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
static int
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
static void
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
static void
print_warning_lines(const struct request *req, const char *w, size_t len)
{
	if (!req->quiet)
		print_lines(req, "warning: ", w, len);
}

/* Prints the warnings of a format pass, unless --quiet. */
static void
print_warnings(const struct request *req, const struct qr_job *job)
{
	print_warning_lines(req, job->warnings, strlen(job->warnings));
	if (job->warnings_dropped > 0 && !req->quiet)
		say("%s: %s: warning: and %u more\n", progname,
		    input_name(req), job->warnings_dropped);
}

static qr_status
process(enum qr_format f, struct qr_reader *in, struct qr_writer *out,
    struct qr_job *job)
{
	return f == QR_FORMAT_OBJ ? qr_obj_process(in, out, job) :
	    qr_ply_process(in, out, job);
}

/* Measures the positions for a pivot at the centre or the centroid. */
static int
find_pivot(struct request *req, enum qr_format f, struct qr_reader *in)
{
	struct qr_job job;
	struct qr_bounds *b = &job.bounds;
	qr_status st;
	int i;

	memset(&job, 0, sizeof(job));
	job.limits = &req->limits;
	qr_bounds_init(b);
	/*
	 * A pipe is spooled before the first pass, which may move on from
	 * the bytes first read, whatever the format reads at a time.
	 */
	if ((st = qr_reader_spool(in)) == QR_OK) {
		st = process(f, in, NULL, &job);
		if (st != QR_OK) {
			/* The rotating pass, which would warn, is not run. */
			print_warnings(req, &job);
			return report(req, st, &job, in);
		}
		st = qr_reader_rewind(in);
	}
	if (st != QR_OK) {
		say("%s: %s: cannot read it twice: %s\n", progname,
		    input_name(req), strerror(in->error));
		return EXIT_INPUT;
	}
	for (i = 0; i < 3 && b->count > 0; i++) {
		double v = req->pivot == PIVOT_CENTER ?
		    b->min[i] / 2 + b->max[i] / 2 :
		    (double)(b->sum[i] / (long double)b->count);

		if (i == 0)
			req->pivot_point.x = v;
		else if (i == 1)
			req->pivot_point.y = v;
		else
			req->pivot_point.z = v;
	}
	return 0;
}

static double
seconds_now(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* Maps a glTF status to an exit status, after printing its diagnostic. */
static int
report_gltf(const struct request *req, qr_status st,
    const struct qr_gltf_diag *diag)
{
	const char *msg = diag->msg[0] != '\0' ? diag->msg : qr_strerror(st);

	limit_message(req, "", msg, diag->limit);
	return st == QR_ERR_UNSUPPORTED ? EXIT_LOSSY : EXIT_INPUT;
}

/* "s" unless n is 1. */
static const char *
plural(size_t n)
{
	return n == 1 ? "" : "s";
}

/* With -v: what the glTF rotation did, its notes first. */
static void
verbose_gltf(const struct request *req, enum qr_format from, const char *mode,
    const struct qr_gltf *g, const struct qr_gltf_output *result,
    double started)
{
	const struct qr_gltf_report *r = &result->report;
	size_t scenes = qr_gltf_count(g, QR_GLTF_SCENES);

	if (!req->verbose)
		return;
	if (result->notes != NULL)
		print_lines(req, "", result->notes, strlen(result->notes));
	say("%s: %s: %s, mode %s, %zu scene%s: %zu accessor%s "
	    "(%zu elements) transformed, %zu node%s changed and %zu added, "
	    "%zu animation sampler%s changed, %zu Draco stream%s and %zu "
	    "meshopt view%s encoded again, %zu accessor%s widened to float, "
	    "%zu warning%s, kernel %s, %.3f s%s\n", progname, input_name(req),
	    qr_format_name(from), mode, scenes, plural(scenes), r->accessors,
	    plural(r->accessors), r->elements, r->nodes_changed,
	    plural(r->nodes_changed), r->nodes_added, r->samplers,
	    plural(r->samplers), r->draco, plural(r->draco), r->meshopt,
	    plural(r->meshopt), r->widened, plural(r->widened), r->warnings,
	    plural(r->warnings), qr_kernel_name(qr_kernel_active()),
	    seconds_now() - started, req->dry_run ?
	    " (dry run, nothing written)" : "");
}

/* The folder of path (which must exist), resolved, or NULL. */
static char *
folder_of(const char *path)
{
	char *real = realpath(path, NULL), *slash;

	if (real == NULL)
		return NULL;
	slash = strrchr(real, '/');
	if (slash != NULL && slash != real)
		*slash = '\0';
	else if (slash != NULL)
		slash[1] = '\0';
	return real;
}

/* The folder the output goes to (which must exist), resolved, or NULL. */
static char *
output_folder(const char *target)
{
	char *copy = strdup(target), *slash, *dir;

	if (copy == NULL)
		return NULL;
	slash = strrchr(copy, '/');
	if (slash != NULL)
		*slash = '\0';
	dir = realpath(slash != NULL ? (*copy ? copy : "/") : ".", NULL);
	free(copy);
	return dir;
}

/* out_dir + "/" + rel, malloc'd, or NULL. */
static char *
path_in(const char *out_dir, const char *rel)
{
	char *p = malloc(strlen(out_dir) + strlen(rel) + 2);

	if (p != NULL)
		sprintf(p, "%s/%s", out_dir, rel);
	return p;
}

/* Whether an output in out_dir goes to another folder than in_dir. */
static int
other_folder(const char *in_dir, const char *out_dir)
{
	return out_dir != NULL && in_dir != NULL && strcmp(out_dir, in_dir) != 0;
}

/* Nonzero if buffer i is one of the files the rotation writes itself. */
static int
written_by_rotation(const struct qr_gltf_output *result, size_t i)
{
	size_t f;

	for (f = 1; f < result->file_count; f++)
		if (result->files[f].buffer == (int64_t)i)
			return 1;
	return 0;
}

/*
 * The files a batch into -O DIR writes besides its outputs (buffers,
 * copied images and materials), each with what it holds: the resolved
 * file copied there, or, for a rotated buffer, the output it belongs to.
 * An input that would put other content under a name already claimed
 * fails (or warns) instead of overwriting another input's file.
 */
static struct {
	pthread_mutex_t	 lock;
	int		 on;
	char		**names, **sources;
	size_t		 count, cap;
} claims = { PTHREAD_MUTEX_INITIALIZER, 0, NULL, NULL, 0, 0 };

/*
 * Claims the file path for source, a file copied there, or with copied
 * 0 the output whose buffer is written there; 0, or EEXIST if another
 * source has it, unless both are files with the same bytes (or ENOMEM).
 * Outside a batch every claim is granted.
 */
static int
claim(const char *path, const char *source, int copied)
{
	size_t i;
	int err = 0;

	if (!claims.on)
		return 0;
	pthread_mutex_lock(&claims.lock);
	for (i = 0; i < claims.count; i++)
		if (strcmp(claims.names[i], path) == 0)
			break;
	if (i < claims.count) {
		const char *had = claims.sources[i];

		if ((*had == 'f') != copied || (strcmp(had + 1, source) != 0 &&
		    !(copied && qr_same_content(had + 1, source))))
			err = EEXIST;
	} else {
		if (claims.count == claims.cap) {
			size_t cap = claims.cap * 2 + 16;
			char **names = realloc(claims.names,
			    cap * sizeof(*names)), **sources = NULL;

			if (names != NULL) {
				claims.names = names;
				sources = realloc(claims.sources,
				    cap * sizeof(*sources));
			}
			if (sources != NULL) {
				claims.sources = sources;
				claims.cap = cap;
			} else {
				err = ENOMEM;
			}
		}
		if (err == 0 && (claims.names[i] = strdup(path)) != NULL &&
		    (claims.sources[i] = malloc(strlen(source) + 2)) != NULL) {
			claims.sources[i][0] = copied ? 'f' : 'o';
			strcpy(claims.sources[i] + 1, source);
			claims.count++;
		}
		else if (err == 0) {
			free(claims.names[i]);
			err = ENOMEM;
		}
	}
	pthread_mutex_unlock(&claims.lock);
	return err;
}

/* Forgets every claim (after a batch). */
static void
drop_claims(void)
{
	size_t i;

	for (i = 0; i < claims.count; i++) {
		free(claims.names[i]);
		free(claims.sources[i]);
	}
	free(claims.names);
	free(claims.sources);
	claims.names = claims.sources = NULL;
	claims.count = claims.cap = 0;
	claims.on = 0;
}

/* Held while copy_beside looks at a destination and copies to it. */
static pthread_mutex_t copy_lock = PTHREAD_MUTEX_INITIALIZER;

/*
 * Copies the file src to out_dir/rel (*dst, malloc'd, or NULL), making
 * its folders, atomically, unless a file with the same bytes is there
 * already.  A different file there is replaced, or kept when keep is set.
 * Returns 0 or an errno (EEXIST for a different file kept).
 */
static int
copy_beside(const char *src, const char *out_dir, const char *rel, int keep,
    char **dst)
{
	struct stat st;
	int err = 0;

	if ((*dst = path_in(out_dir, rel)) == NULL)
		return ENOMEM;
	if ((err = claim(*dst, src, 1)) != 0)
		return err;
	/*
	 * Two files of a batch may take the same file along (two OBJ files
	 * naming one material library): the look at what is there and the
	 * copy go together, one thread at a time, or the second would find
	 * the first one's copy appearing between its two looks.
	 */
	pthread_mutex_lock(&copy_lock);
	if (stat(*dst, &st) == 0 && qr_same_content(src, *dst))
		err = 0;
	else if (keep && lstat(*dst, &st) == 0)
		err = EEXIST;
	else if (qr_copy_file(src, *dst, &err) == QR_OK)
		err = 0;
	else if (err == 0)
		err = EIO;
	pthread_mutex_unlock(&copy_lock);
	return err;
}

/*
 * Copies the external files of a .gltf (buffers and images) that the
 * rotation did not change next to its output under the same relative
 * paths, when the output goes to another folder.  Nothing is copied for
 * a GLB output: -t glb embedded them.
 */
static int
copy_resources(const struct request *req, const struct qr_gltf *g,
    const struct qr_gltf_output *result, const char *in_dir,
    const char *out_dir)
{
	size_t i, n, k;
	int status = 0;

	if (!other_folder(in_dir, out_dir))
		return 0;
	for (k = 0; k < 2 && status == 0; k++) {
		n = qr_gltf_count(g, k == 0 ? QR_GLTF_BUFFERS : QR_GLTF_IMAGES);
		for (i = 0; i < n && status == 0; i++) {
			const char *path = NULL;
			char *dst;
			size_t base = strlen(in_dir);
			int err;

			if (k == 0) {
				struct qr_gltf_buffer_info b;

				if (qr_gltf_buffer(g, i, &b) == QR_OK &&
				    b.source == QR_GLTF_SOURCE_FILE &&
				    !written_by_rotation(result, i))
					path = b.path;
			} else {
				struct qr_gltf_image_info im;

				if (qr_gltf_image(g, i, &im) != QR_OK)
					continue;
				if (im.source == QR_GLTF_IMAGE_FILE)
					path = im.path;
				else if ((im.source == QR_GLTF_IMAGE_MISSING ||
				    im.source == QR_GLTF_IMAGE_REFUSED) &&
				    !req->quiet)
					say("%s: %s: warning: /images/%zu/uri: "
					    "%s not copied: %s\n", progname,
					    input_name(req), i, im.uri, im.why);
			}
			if (path == NULL || strncmp(path, in_dir, base) != 0 ||
			    path[base] != '/')
				continue;
			if ((err = copy_beside(path, out_dir, path + base + 1,
			    0, &dst)) != 0) {
				say("%s: %s: cannot copy to %s: %s\n",
				    progname, input_name(req), dst != NULL ?
				    dst : path + base + 1, strerror(err));
				status = EXIT_INPUT;
			}
			free(dst);
		}
	}
	return status;
}

/* The options a texture statement of a material library may carry. */
static const struct {
	const char	*name;
	int		 args;		/* how many follow it (at most, if numeric) */
	int		 numeric;	/* 1 to 3 numbers: -o, -s, -t */
} texture_options[] = {
	{ "-blendu", 1, 0 }, { "-blendv", 1, 0 }, { "-bm", 1, 0 },
	{ "-boost", 1, 0 }, { "-cc", 1, 0 }, { "-clamp", 1, 0 },
	{ "-imfchan", 1, 0 }, { "-mm", 2, 0 }, { "-o", 3, 1 }, { "-s", 3, 1 },
	{ "-t", 3, 1 }, { "-texres", 1, 0 }, { "-type", 1, 0 }
};

/* The next word of [*p, end) (blanks around), or NULL at the end. */
static const char *
next_word(const char **p, const char *end, size_t *len)
{
	const char *w = *p;

	while (w < end && (*w == ' ' || *w == '\t' || *w == '\r'))
		w++;
	*p = w;
	while (*p < end && **p != ' ' && **p != '\t' && **p != '\r')
		(*p)++;
	*len = (size_t)(*p - w);
	return *len > 0 ? w : NULL;
}

/* Whether the word w[0, n) of a material library names a texture file. */
static int
is_texture_keyword(const char *w, size_t n)
{
	static const char *const names[] = { "bump", "disp", "decal", "refl",
	    "norm" };
	size_t i;

	if (n > 4 && strncasecmp(w, "map_", 4) == 0)
		return 1;
	for (i = 0; i < sizeof(names) / sizeof(names[0]); i++)
		if (n == strlen(names[i]) && strncasecmp(w, names[i], n) == 0)
			return 1;
	return 0;
}

/*
 * The file name of the texture statement [p, end) after its keyword and
 * options (it may hold blanks), or NULL if it has none; *len its length.
 */
static const char *
texture_file(const char *p, const char *end, size_t *len)
{
	const char *w;
	size_t n, i, k;

	for (;;) {
		if ((w = next_word(&p, end, &n)) == NULL)
			return NULL;
		if (*w != '-' || n < 2)
			break;
		for (i = 0; i < sizeof(texture_options) /
		    sizeof(texture_options[0]); i++)
			if (n == strlen(texture_options[i].name) &&
			    memcmp(w, texture_options[i].name, n) == 0)
				break;
		if (i == sizeof(texture_options) / sizeof(texture_options[0]))
			continue;
		for (k = 0; k < (size_t)texture_options[i].args; k++) {
			const char *q = p, *num;
			char text[64];
			double v;

			if ((num = next_word(&q, end, &n)) == NULL)
				return NULL;
			snprintf(text, sizeof(text), "%.*s", (int)n, num);
			if (texture_options[i].numeric && (k > 0 &&
			    (qr_parse_number(text, &num, &v) != QR_OK ||
			    *num != '\0')))
				break;
			p = q;
		}
	}
	/* The rest of the line, without its trailing blanks. */
	for (p = end; p > w && (p[-1] == ' ' || p[-1] == '\t' ||
	    p[-1] == '\r'); p--)
		;
	*len = (size_t)(p - w);
	return w;
}

/*
 * The file rel (as a material library or a texture names it, relative to
 * the input's folder in_dir), resolved, if it is a file inside in_dir:
 * not an absolute path, no '..', no symbolic link out.  NULL with *why
 * otherwise.
 */
static char *
confined_file(const char *in_dir, const char *rel, const char **why)
{
	size_t base = strlen(in_dir);
	char *joined, *real;
	const char *p;

	*why = "it is outside the input's folder";
	if (rel[0] == '/')
		return NULL;
	for (p = rel; (p = strstr(p, "..")) != NULL; p += 2)
		if ((p == rel || p[-1] == '/') && (p[2] == '/' || p[2] == '\0'))
			return NULL;
	if ((joined = path_in(in_dir, rel)) == NULL) {
		*why = strerror(ENOMEM);
		return NULL;
	}
	real = realpath(joined, NULL);
	free(joined);
	if (real == NULL) {
		*why = strerror(errno);
		return NULL;
	}
	if (strncmp(real, in_dir, base) != 0 || real[base] != '/') {
		free(real);
		return NULL;
	}
	return real;
}

/*
 * Copies the file rel of an OBJ (a material library, or a texture that
 * library lib names) from in_dir to out_dir under the same name, with a
 * warning if it cannot be.  Returns the resolved source, or NULL.
 */
static char *
copy_material_file(const struct request *req, const char *in_dir,
    const char *out_dir, const char *rel, const char *lib)
{
	char text[1024], *src, *dst = NULL;
	const char *why;
	int err = 0;

	if ((src = confined_file(in_dir, rel, &why)) != NULL &&
	    (err = copy_beside(src, out_dir, rel, 1, &dst)) != 0)
		why = err == EEXIST ? "a different file of that name is "
		    "there" : strerror(err);
	if (src == NULL || err != 0) {
		if (lib != NULL)
			snprintf(text, sizeof(text), "texture '%s' of '%s' not "
			    "copied: %s", rel, lib, why);
		else
			snprintf(text, sizeof(text), "material library '%s' "
			    "not copied: %s", rel, why);
		if (!req->quiet)
			input_message(req, "warning: ", text, strlen(text));
		free(src);
		src = NULL;
	}
	free(dst);
	return src;
}

/* The largest material library read for the textures it names. */
#define LIBRARY_MAX	(16u << 20)

/*
 * Copies the textures the material library rel (at path) names, each
 * relative to the library's own folder.
 */
static void
copy_textures(const struct request *req, const char *in_dir,
    const char *out_dir, const char *rel, const char *path)
{
	struct qr_reader in;
	const char *p, *end, *nl, *kw, *name;
	size_t have, n, dir = strrchr(rel, '/') != NULL ?
	    (size_t)(strrchr(rel, '/') - rel) + 1 : 0;
	qr_status st;
	int err;

	if (qr_reader_open(path, 65536, &in, &err) != QR_OK)
		return;
	do {
		have = qr_reader_fill(&in, in.end * 2 + 65536, &st);
	} while (st == QR_OK && !in.eof && have < LIBRARY_MAX);
	for (p = in.buf, end = p + (st == QR_OK ? have : 0); p < end;
	    p = nl + 1) {
		if ((nl = memchr(p, '\n', (size_t)(end - p))) == NULL)
			nl = end;
		if ((kw = next_word(&p, nl, &n)) == NULL ||
		    !is_texture_keyword(kw, n) ||
		    (name = texture_file(p, nl, &n)) == NULL)
			continue;
		{
			char *tex = malloc(dir + n + 1), *src;

			if (tex == NULL)
				break;
			memcpy(tex, rel, dir);
			memcpy(tex + dir, name, n);
			tex[dir + n] = '\0';
			src = copy_material_file(req, in_dir, out_dir, tex,
			    rel);
			free(src);
			free(tex);
		}
	}
	qr_reader_close(&in);
}

/*
 * Copies what an OBJ written into another folder refers to: the material
 * libraries its mtllib statements name (libs, each ending in NUL) and the
 * textures those name, under the same relative names.
 */
static void
copy_materials(const struct request *req, const struct qr_buf *libs,
    const char *in_dir, const char *out_dir)
{
	const char *rel, *seen, *end = libs->data + libs->len;
	char *path;

	if (!other_folder(in_dir, out_dir))
		return;
	for (rel = libs->data; rel != NULL && rel < end;
	    rel += strlen(rel) + 1) {
		/* A library named twice is copied once. */
		for (seen = libs->data; strcmp(seen, rel) != 0;
		    seen += strlen(seen) + 1)
			;
		if (seen == rel && (path = copy_material_file(req, in_dir,
		    out_dir, rel, NULL)) != NULL) {
			copy_textures(req, in_dir, out_dir, rel, path);
			free(path);
		}
	}
}

/*
 * Writes the files of a rotated glTF: every file goes to a temporary file
 * first, unchanged external files are copied (when copy is set), and only
 * then are they renamed into place, the changed buffers before the asset
 * itself (to target, NULL for stdout).
 */
static int
write_gltf(const struct request *req, const struct qr_gltf *g,
    const struct qr_gltf_output *result, const char *target,
    const char *in_dir, const char *out_dir, int copy)
{
	struct qr_writer *out;
	char **names;
	size_t f, k, n = result->file_count, opened = 0;
	int err = 0, status = 0;

	if (n > 1 && out_dir == NULL) {
		say("%s: %s: buffer %" PRId64 " changes and has "
		    "nowhere to go next to stdout (use -o, or -t glb); nothing "
		    "was written\n", progname, input_name(req),
		    result->files[1].buffer);
		return EXIT_LOSSY;
	}
	out = calloc(n, sizeof(*out));
	names = calloc(n, sizeof(*names));
	if (out == NULL || names == NULL) {
		free(out);
		free(names);
		say("%s: %s\n", progname, strerror(ENOMEM));
		return EXIT_INPUT;
	}
	/* files[0], the asset, goes last: out[f] writes files[(f + 1) % n]. */
	for (f = 0; f < n; f++, opened++) {
		const struct qr_gltf_file *file = &result->files[(f + 1) % n];
		int is_buffer = f + 1 < n;

		if (is_buffer && (names[f] = path_in(out_dir, file->path)) ==
		    NULL) {
			status = EXIT_INPUT;
			break;
		}
		if (is_buffer && (err = claim(names[f], target, 0)) != 0) {
			say("%s: %s: cannot write %s next to the output: %s\n",
			    progname, input_name(req), file->path, err ==
			    EEXIST ? "another input of the batch writes a file "
			    "of that name there; nothing was written" :
			    strerror(err));
			status = EXIT_INPUT;
			break;
		}
		if (qr_writer_open(is_buffer ? names[f] : target, &out[f],
		    &err) != QR_OK) {
			if (is_buffer)
				say("%s: %s: cannot write %s next to "
				    "the output: %s\n", progname,
				    input_name(req), file->path, strerror(err));
			else
				say("%s: %s: cannot write: %s\n",
				    progname, target != NULL ? target :
				    "stdout", strerror(err));
			status = EXIT_INPUT;
			break;
		}
		for (k = 0; k < file->piece_count; k++)
			qr_writer_put(&out[f], file->pieces[k].data,
			    file->pieces[k].len);
	}
	/* Unchanged external files are copied (each atomically) before
	 * anything is renamed into place. */
	if (status == 0 && copy)
		status = copy_resources(req, g, result, in_dir, out_dir);
	for (f = 0; f < opened && status != 0; f++)
		qr_writer_abort(&out[f]);
	for (f = 0; f < n && status == 0; f++)
		if (qr_writer_commit(&out[f]) != QR_OK) {
			say("%s: %s: %s\n", progname,
			    names[f] != NULL ? names[f] : target != NULL ?
			    target : "stdout", strerror(out[f].error));
			status = EXIT_INPUT;
			for (k = f + 1; k < n; k++)
				qr_writer_abort(&out[k]);
		}
	for (f = 0; f < n; f++)
		free(names[f]);
	free(names);
	free(out);
	return status;
}

/* The output's file name without folder and extension, malloc'd. */
static char *
output_stem(const char *target)
{
	const char *base = strrchr(target, '/');
	char *stem, *dot;

	stem = strdup(base != NULL ? base + 1 : target);
	if (stem != NULL && (dot = strrchr(stem, '.')) != NULL && dot != stem)
		*dot = '\0';
	return stem;
}

/*
 * Rotates a glTF or GLB asset: the whole file is read into memory,
 * loaded and checked, then edited in the mode asked for.
 */
static int
rotate_gltf(struct request *req, struct qr_quat total, enum qr_format from,
    struct qr_reader *in)
{
	struct qr_gltf_diag diag;
	struct qr_gltf *g = NULL;
	struct qr_gltf_output result;
	struct qr_gltf_request how;
	struct qr_rotation rot;
	const char *target = req->in_place ? req->input : req->output;
	const char *mode = req->mode != NULL ? req->mode : "bake";
	char *in_dir = NULL, *out_dir = NULL, *stem = NULL;
	const char *w;
	size_t have, index;
	uint64_t max;
	int status = 0, local = strcmp(mode, "local") == 0;
	double started = seconds_now();
	qr_status st;

	memset(&diag, 0, sizeof(diag));
	memset(&result, 0, sizeof(result));
	memset(&how, 0, sizeof(how));
	how.mode = strcmp(mode, "root") == 0 ? QR_GLTF_ROOT :
	    local ? QR_GLTF_LOCAL : QR_GLTF_BAKE;
	how.container = req->to == QR_FORMAT_GLB && from == QR_FORMAT_GLTF ?
	    QR_GLTF_TO_GLB : req->to == QR_FORMAT_GLTF &&
	    from == QR_FORMAT_GLB ? QR_GLTF_TO_GLTF : QR_GLTF_KEEP;
	if (req->to != QR_FORMAT_UNKNOWN && req->to != from &&
	    how.container == QR_GLTF_KEEP) {
		say("%s: %s: converting %s to %s is not supported "
		    "by this version; nothing was written\n", progname,
		    input_name(req), qr_format_name(from),
		    qr_format_name(req->to));
		qr_reader_close(in);
		return EXIT_LOSSY;
	}
	/*
	 * The whole asset, for the loader, but never more than one byte
	 * over the limit input.
	 */
	max = qr_limit_get(&req->limits, QR_LIMIT_INPUT);
	do {
		uint64_t want = (in->end - in->start) * 2 + 65536;

		have = qr_reader_fill(in, (size_t)(want < max ? want : max + 1),
		    &st);
	} while (st == QR_OK && !in->eof && have <= max);
	if (st == QR_OK && have > max) {
		memset(&diag, 0, sizeof(diag));
		qr_limit_message(diag.msg, sizeof(diag.msg), QR_LIMIT_INPUT, max,
		    "the file");
		diag.limit = QR_LIMIT_INPUT;
		qr_reader_close(in);
		return report_gltf(req, QR_ERR_UNSUPPORTED, &diag);
	}
	if (st != QR_OK) {
		say("%s: %s: %s\n", progname, input_name(req),
		    strerror(in->error != 0 ? in->error : ENOMEM));
		qr_reader_close(in);
		return EXIT_INPUT;
	}
	if (req->input != NULL)
		in_dir = folder_of(req->input);
	if (target != NULL) {
		out_dir = output_folder(target);
		stem = output_stem(target);
		how.bin_stem = stem;
		/* Changed buffers must not overwrite the input's. */
		how.rename_buffers = !req->in_place && out_dir != NULL &&
		    in_dir != NULL && strcmp(out_dir, in_dir) == 0;
	}
	st = qr_gltf_load(in->buf + in->start, have, in_dir, &req->limits, &g,
	    &diag);
	if (st != QR_OK) {
		status = report_gltf(req, st, &diag);
		goto done;
	}
	if ((w = qr_gltf_unknown_required(g, &index)) != NULL &&
	    !req->allow_unknown) {
		struct line l;

		l.len = 0;
		line_add(&l, "%s: %s: /extensionsRequired/%zu: requires the "
		    "unknown extension ", progname, input_name(req), index);
		line_escaped(&l, w, strlen(w));
		line_add(&l, " (--allow-unknown rotates anyway); nothing "
		    "was written");
		line_send(&l);
		status = EXIT_LOSSY;
		goto done;
	}
	if (local && (req->pivot == PIVOT_CENTER ||
	    req->pivot == PIVOT_CENTROID)) {
		/* Each mesh's own centre or centroid. */
		how.local_pivot = req->pivot == PIVOT_CENTER ? 1 : 2;
		req->pivot = PIVOT_ORIGIN;
	} else if (req->pivot == PIVOT_CENTER || req->pivot == PIVOT_CENTROID) {
		struct qr_vec3 center, centroid;

		if ((st = qr_gltf_scene_pivots(g, &center, &centroid,
		    &diag)) != QR_OK) {
			status = report_gltf(req, st, &diag);
			goto done;
		}
		req->pivot_point = req->pivot == PIVOT_CENTER ? center :
		    centroid;
	}
	if (qr_rotation_init(total, req->pivot == PIVOT_ORIGIN ? NULL :
	    &req->pivot_point, &rot) != QR_OK) {
		status = usage_status("the composed rotation is degenerate");
		goto done;
	}
	if ((st = qr_gltf_rotate(g, in->buf + in->start, have, &rot, &how,
	    &result, &diag)) != QR_OK) {
		status = report_gltf(req, st, &diag);
		goto done;
	}
	if (result.warnings != NULL)
		print_warning_lines(req, result.warnings,
		    strlen(result.warnings));
	if (req->dry_run) {
		verbose_gltf(req, from, mode, g, &result, started);
		goto done;
	}
	if (target == NULL && isatty(STDOUT_FILENO) &&
	    (from == QR_FORMAT_GLB ? how.container != QR_GLTF_TO_GLTF :
	    how.container == QR_GLTF_TO_GLB))
		usage_error("refusing to write GLB to a terminal; redirect it "
		    "or use -o");
	if ((status = write_gltf(req, g, &result, target, in_dir, out_dir,
	    how.container != QR_GLTF_TO_GLB)) != 0)
		goto done;
	verbose_gltf(req, from, mode, g, &result, started);
done:
	qr_gltf_output_free(&result);
	qr_gltf_free(g);
	free(in_dir);
	free(out_dir);
	free(stem);
	qr_reader_close(in);
	return status;
}

/*
 * The size of the input in bytes, for telling its format: known once it
 * was all read, or for a regular file.
 */
static uint64_t
input_size(const struct qr_reader *in)
{
	struct stat st;

	if (in->eof && in->offset == 0)
		return in->end;
	if (fstat(in->fd, &st) == 0 && S_ISREG(st.st_mode))
		return (uint64_t)st.st_size;
	return QR_SIZE_UNKNOWN;
}

/* Rotates one asset file as the request says; returns the exit status. */
static int
rotate_asset(struct request *req, struct qr_quat total)
{
	struct qr_reader in;
	struct qr_writer out;
	struct qr_rotation rot;
	struct qr_job job;
	const char *target;
	enum qr_format from;
	size_t have;
	double started = seconds_now();
	int err = 0, status;
	qr_status st;

	if (req->output != NULL && qr_packing_of_path(req->output) != NULL) {
		say("%s: %s: writing %s is not supported by this version; "
		    "nothing was written\n", progname, req->output,
		    qr_packing_of_path(req->output));
		return EXIT_LOSSY;
	}
	/* An output that cannot be written fails before the input is read. */
	target = req->in_place ? req->input : req->output;
	if (target != NULL && !req->dry_run &&
	    qr_output_check(target, &err) != QR_OK) {
		say("%s: %s: cannot write: %s\n", progname, target,
		    strerror(err));
		return EXIT_INPUT;
	}
	if (qr_reader_open(req->input, 1u << 20, &in, &err) != QR_OK) {
		say("%s: %s: %s\n", progname, input_name(req),
		    strerror(err));
		return EXIT_INPUT;
	}
	have = qr_reader_fill(&in, 4096, &st);
	if (st != QR_OK) {
		say("%s: %s: %s\n", progname, input_name(req),
		    strerror(in.error));
		qr_reader_close(&in);
		return EXIT_INPUT;
	}
	memset(&job, 0, sizeof(job));
	if ((st = qr_detect(req->input, req->from, in.buf + in.start, have,
	    input_size(&in), &from, &job.diag)) != QR_OK) {
		qr_reader_close(&in);
		return report_diag(req, st, &job.diag);
	}
	if (from == QR_FORMAT_GLTF || from == QR_FORMAT_GLB)
		return rotate_gltf(req, total, from, &in);
	if (req->to != QR_FORMAT_UNKNOWN && req->to != from) {
		say("%s: %s: converting %s to %s is not supported "
		    "by this version; nothing was written\n", progname,
		    input_name(req), qr_format_name(from),
		    qr_format_name(req->to));
		qr_reader_close(&in);
		return EXIT_LOSSY;
	}
	if (req->mode != NULL && strcmp(req->mode, "bake") != 0) {
		qr_reader_close(&in);
		return usage_status("option --mode %s is for glTF; '%s' is %s",
		    req->mode, input_name(req), qr_format_name(from));
	}
	if (target == NULL && !req->dry_run && isatty(STDOUT_FILENO) &&
	    from == QR_FORMAT_PLY &&
	    qr_ply_head_is_binary(in.buf + in.start, have))
		usage_error("refusing to write binary PLY to a terminal; "
		    "redirect it or use -o");

	if (req->pivot == PIVOT_CENTER || req->pivot == PIVOT_CENTROID)
		if ((status = find_pivot(req, from, &in)) != 0) {
			qr_reader_close(&in);
			return status;
		}
	if (qr_rotation_init(total, req->pivot == PIVOT_ORIGIN ? NULL :
	    &req->pivot_point, &rot) != QR_OK) {
		qr_reader_close(&in);
		return usage_status("the composed rotation is degenerate");
	}

	/* A dry run reads and rotates everything and discards the output. */
	st = req->dry_run ? qr_writer_open_discard(&out) :
	    qr_writer_open(target, &out, &err);
	if (st != QR_OK) {
		say("%s: %s: cannot write: %s\n", progname, target,
		    strerror(err));
		qr_reader_close(&in);
		return EXIT_INPUT;
	}

	memset(&job, 0, sizeof(job));
	job.rot = &rot;
	job.limits = &req->limits;
	job.digits = req->digits;
	st = process(from, &in, &out, &job);
	print_warnings(req, &job);
	if (st == QR_ERR_UNSUPPORTED && qr_reader_rewind(&in) == QR_OK) {
		/*
		 * Status 3 is for valid input only: if the rest of the file
		 * is malformed, that is the error to report.
		 */
		struct qr_job check;

		memset(&check, 0, sizeof(check));
		check.limits = &req->limits;
		qr_bounds_init(&check.bounds);
		if ((st = process(from, &in, NULL, &check)) != QR_OK &&
		    st != QR_ERR_UNSUPPORTED)
			job.diag = check.diag;
		else
			st = QR_ERR_UNSUPPORTED;
	}
	if (st != QR_OK) {
		qr_writer_abort(&out);
		qr_job_free(&job);
		status = report(req, st, &job, &in);
		qr_reader_close(&in);
		return status;
	}
	qr_reader_close(&in);
	if (!req->dry_run && from == QR_FORMAT_OBJ && target != NULL) {
		char *in_dir = folder_of(req->input);
		char *out_dir = output_folder(target);

		copy_materials(req, &job.libs, in_dir, out_dir);
		free(in_dir);
		free(out_dir);
	}
	qr_job_free(&job);
	if (req->dry_run) {
		qr_writer_abort(&out);
	} else if (qr_writer_commit(&out) != QR_OK) {
		say("%s: %s: %s\n", progname,
		    target != NULL ? target : "stdout", strerror(out.error));
		return EXIT_INPUT;
	}
	if (job.points + job.directions == 0 && !req->quiet)
		say("%s: %s: warning: no vertices: nothing was "
		    "rotated\n", progname, input_name(req));
	if (req->verbose)
		say("%s: %s: %s, %llu points, %llu normals, "
		    "%llu numbers moved exactly, kernel %s, %.3f s%s\n",
		    progname, input_name(req), qr_format_name(from),
		    (unsigned long long)job.points,
		    (unsigned long long)job.directions,
		    (unsigned long long)job.exact,
		    qr_kernel_name(qr_kernel_active()),
		    seconds_now() - started, req->dry_run ?
		    " (dry run, nothing written)" : "");
	return 0;
}

static void
parse_pivot(const char *arg, struct request *req)
{
	char why[512];
	double v[3];
	size_t got, bad;
	qr_status st;

	if (strcmp(arg, "origin") == 0) {
		req->pivot = PIVOT_ORIGIN;
		return;
	}
	if (strcmp(arg, "center") == 0 || strcmp(arg, "centre") == 0) {
		req->pivot = PIVOT_CENTER;
		return;
	}
	if (strcmp(arg, "centroid") == 0) {
		req->pivot = PIVOT_CENTROID;
		return;
	}
	st = qr_parse_numbers(arg, v, 3, &got, &bad);
	if (st != QR_OK) {
		snprintf(why, sizeof(why), "'%s' is not origin, center, "
		    "centroid or three finite numbers X,Y,Z", arg);
		usage_error("option -p: %s", why);
	}
	req->pivot = PIVOT_POINT;
	req->pivot_point.x = v[0];
	req->pivot_point.y = v[1];
	req->pivot_point.z = v[2];
}

static enum qr_format
parse_format(const char *arg, const char *option)
{
	enum qr_format f = qr_format_named(arg);

	if (f == QR_FORMAT_UNKNOWN)
		usage_error("option %s: unknown format '%s' (use obj, ply, "
		    "gltf or glb)", option, arg);
	return f;
}

/* The argument of option: a whole number from lo to hi. */
static int
parse_whole(const char *arg, const char *option, int lo, int hi)
{
	const char *end;
	double v;

	if (qr_parse_number(arg, &end, &v) != QR_OK || *end != '\0' ||
	    v < lo || v > hi || v != (int)v)
		usage_error("option %s: '%s' is not a whole number from %d to "
		    "%d", option, arg, lo, hi);
	return (int)v;
}

/* Sets limit id from text, or exits: source names where text came from. */
static void
set_limit(struct qr_limits *limits, enum qr_limit id, const char *text,
    const char *source)
{
	const struct qr_limit_info *info = qr_limit_describe(id);

	if (qr_limit_parse(id, text, &limits->value[id]) != QR_OK)
		usage_error("%s: '%s' is not a whole number of %s from %llu "
		    "to %llu (with k, M, G or T: KiB, MiB, GiB or TiB)", source,
		    text, info->unit, (unsigned long long)info->min,
		    (unsigned long long)info->max);
}

/* The limits: their defaults, then those the environment sets. */
static void
limits_from_environment(struct qr_limits *limits)
{
	const char *env;
	int id;

	qr_limits_default(limits);
	for (id = QR_LIMIT_NONE + 1; id < QR_LIMIT_COUNT; id++) {
		const struct qr_limit_info *info = qr_limit_describe(id);

		if ((env = getenv(info->env)) != NULL && *env != '\0')
			set_limit(limits, (enum qr_limit)id, env, info->env);
	}
}

/* --limit NAME=VALUE, or exits. */
static void
limit_option(struct qr_limits *limits, const char *arg)
{
	const char *eq = strchr(arg, '=');
	enum qr_limit id;
	char source[64];
	int k;

	if (eq == NULL || qr_limit_find(arg, (size_t)(eq - arg), &id) !=
	    QR_OK) {
		char names[512];
		size_t used = 0;

		names[0] = '\0';
		for (k = QR_LIMIT_NONE + 1; k < QR_LIMIT_COUNT &&
		    used < sizeof(names); k++)
			used += (size_t)snprintf(names + used, sizeof(names) -
			    used, "%s%s", k > 1 ? ", " : "",
			    qr_limit_describe((enum qr_limit)k)->name);
		usage_error("option --limit: '%s' is not NAME=VALUE with NAME "
		    "one of %s", arg, names);
	}
	snprintf(source, sizeof(source), "option --limit %s",
	    qr_limit_describe(id)->name);
	set_limit(limits, id, eq + 1, source);
}

/*
 * A signal that ends quatrot removes its temporary files first, then ends
 * it as the signal would have (the exit status shows the signal).
 */
static void
on_termination(int sig)
{
	qr_remove_temporaries();
	signal(sig, SIG_DFL);
	raise(sig);
}

/*
 * Catches the signals that end a process from outside, unless they were
 * ignored when quatrot started (nohup, a shell's background job).  A file
 * size limit (ulimit -f) makes write(2) fail with EFBIG, reported like any
 * other write error, instead of killing quatrot with SIGXFSZ.
 */
static void
handle_signals(void)
{
	static const int ending[] = { SIGHUP, SIGINT, SIGQUIT, SIGTERM };
	struct sigaction sa, old;
	size_t i;

	memset(&sa, 0, sizeof(sa));
	sa.sa_handler = on_termination;
	sigfillset(&sa.sa_mask);
	for (i = 0; i < sizeof(ending) / sizeof(ending[0]); i++)
		if (sigaction(ending[i], NULL, &old) == 0 &&
		    old.sa_handler != SIG_IGN)
			sigaction(ending[i], &sa, NULL);
	signal(SIGXFSZ, SIG_IGN);
	/* A closed pipe is a write error (EPIPE), reported as such. */
	signal(SIGPIPE, SIG_IGN);
}

/*
 * Settles the output format of one file from its output's name (-o, -O,
 * or with -i the input's), which names it without -t; a -t that
 * contradicts the name is a usage error.
 */
static void
plan_output(struct request *req)
{
	const char *name = req->in_place ? req->input : req->output;
	enum qr_format named;

	if (name == NULL ||
	    (named = qr_format_of_path(name)) == QR_FORMAT_UNKNOWN)
		return;
	if (req->to != QR_FORMAT_UNKNOWN && req->to != named)
		usage_error("-t %s contradicts the output name '%s'",
		    qr_format_name(req->to), name);
	req->to = named;
}

/* A batch: several inputs, rewritten in place (-i) or written into -O DIR. */
struct batch {
	const char	*dir;		/* -O, or NULL */
	int		 jobs;		/* -j, or 0 for the online cores */
	int		 fail_fast;
	struct qr_quat	 total;
	struct request	*files;		/* one request per input */
	char		**outputs;	/* the -O paths they write, malloc'd */
	int		*status;	/* each file's exit status, -1: not run */
	size_t		 count;
	atomic_size_t	 next;		/* the next file to start */
	atomic_int	 stop;		/* --fail-fast saw a failure */
};

/* The file name of path: what follows its last slash. */
static const char *
base_name(const char *path)
{
	const char *slash = strrchr(path, '/');

	return slash != NULL ? slash + 1 : path;
}

/*
 * The path of input's output in dir, malloc'd: its file name, with its
 * extension (or none) replaced by that of format to, unless to is UNKNOWN.
 */
static char *
batch_output(const char *dir, const char *input, enum qr_format to)
{
	const char *base = base_name(input), *dot = strrchr(base, '.');
	const char *ext = to != QR_FORMAT_UNKNOWN ? qr_format_name(to) : "";
	size_t n = strlen(base), d = strlen(dir);
	char *path;

	if (to != QR_FORMAT_UNKNOWN && dot != NULL && dot != base)
		n = (size_t)(dot - base);
	while (d > 1 && dir[d - 1] == '/')
		d--;
	if ((path = malloc(d + n + strlen(ext) + 3)) == NULL)
		return NULL;
	sprintf(path, "%.*s/%.*s%s%s", (int)d, dir, (int)n, base,
	    *ext != '\0' ? "." : "", ext);
	return path;
}

/* Orders file indexes by the name in keys[] they index, for qsort. */
static char **sort_keys;

static int
by_key(const void *a, const void *b)
{
	return strcmp(sort_keys[*(const size_t *)a],
	    sort_keys[*(const size_t *)b]);
}

/*
 * Refuses, before any work, two inputs that would write one file: the
 * same output name in -O DIR, or with -i the same file.
 */
static void
check_distinct(const struct batch *b)
{
	char **keys = calloc(b->count, sizeof(*keys));
	size_t *order = calloc(b->count, sizeof(*order)), i;
	const struct request *x, *y;

	if (keys == NULL || order == NULL) {
		say("%s: %s\n", progname, strerror(ENOMEM));
		exit(EXIT_INPUT);
	}
	for (i = 0; i < b->count; i++) {
		const struct request *f = &b->files[i];

		order[i] = i;
		keys[i] = f->in_place ? realpath(f->input, NULL) : NULL;
		if (keys[i] == NULL)
			keys[i] = strdup(f->in_place ? f->input : f->output);
		if (keys[i] == NULL) {
			say("%s: %s\n", progname, strerror(ENOMEM));
			exit(EXIT_INPUT);
		}
	}
	sort_keys = keys;
	qsort(order, b->count, sizeof(*order), by_key);
	for (i = 1; i < b->count; i++)
		if (strcmp(keys[order[i - 1]], keys[order[i]]) == 0)
			break;
	/* Freed before a usage error exits, which would leak them. */
	x = i < b->count ? &b->files[order[i - 1]] : NULL;
	y = i < b->count ? &b->files[order[i]] : NULL;
	for (i = 0; i < b->count; i++)
		free(keys[i]);
	free(keys);
	if (x != NULL && x->in_place) {
		free(order);
		usage_error("'%s' and '%s' are the same file", x->input,
		    y->input);
	}
	if (x != NULL) {
		free(order);
		usage_error("'%s' and '%s' would both be written to '%s'",
		    x->input, y->input, x->output);
	}
	free(order);
}

/* Rotates the files of a batch until none is left (or one failed). */
static void *
batch_worker(void *arg)
{
	struct batch *b = arg;
	size_t i;

	while (!atomic_load(&b->stop) &&
	    (i = atomic_fetch_add(&b->next, 1)) < b->count) {
		/* Each file has its own copy: its pivot is its own. */
		struct request req = b->files[i];

		b->status[i] = rotate_asset(&req, b->total);
		if (b->status[i] != 0 && b->fail_fast)
			atomic_store(&b->stop, 1);
	}
	return NULL;
}

/*
 * Rotates inputs[0, n) as a batch: each file on its own, atomically, on
 * up to -j threads.  Usage errors come before any file is read; a file
 * that fails is reported by name and the others go on (unless
 * --fail-fast).  Returns 0 if every file was rotated, else the exit
 * status the failed ones share, or 1 if they differ.
 */
static int
run_batch(struct batch *b, const struct request *req, struct qr_quat total,
    char **inputs, size_t n)
{
	pthread_t *threads;
	sigset_t all, saved;
	size_t i, started = 0, rotated = 0, failed = 0;
	double begun = seconds_now();
	long cores;
	int status = 0, workers;
	struct stat st;

	for (i = 0; i <= n; i++)
		if (i == n ? n == 0 : strcmp(inputs[i], "-") == 0)
			usage_error("%s", b->dir != NULL ? "-O needs input "
			    "files, not standard input" : "-i needs an input "
			    "file, not standard input");
	if (b->dir != NULL && (stat(b->dir, &st) != 0 ||
	    !S_ISDIR(st.st_mode))) {
		say("%s: %s: %s\n", progname, b->dir,
		    strerror(access(b->dir, F_OK) != 0 ? errno : ENOTDIR));
		return EXIT_INPUT;
	}
	b->total = total;
	b->count = n;
	b->files = calloc(n, sizeof(*b->files));
	b->status = calloc(n, sizeof(*b->status));
	b->outputs = calloc(n, sizeof(*b->outputs));
	if (b->files == NULL || b->status == NULL || b->outputs == NULL) {
		say("%s: %s\n", progname, strerror(ENOMEM));
		return EXIT_INPUT;
	}
	for (i = 0; i < n; i++) {
		struct request *f = &b->files[i];

		*f = *req;
		f->input = inputs[i];
		b->status[i] = -1;
		if (b->dir != NULL && (f->output = b->outputs[i] =
		    batch_output(b->dir, inputs[i], req->to)) == NULL) {
			say("%s: %s\n", progname, strerror(ENOMEM));
			return EXIT_INPUT;
		}
		plan_output(f);
	}
	check_distinct(b);
	claims.on = b->dir != NULL;

	/* What threads share is settled before they start. */
	(void)qr_kernel_active();
	qr_io_prepare();
	cores = sysconf(_SC_NPROCESSORS_ONLN);
	workers = b->jobs > 0 ? b->jobs : cores > 0 ? (int)cores : 1;
	if ((size_t)workers > n)
		workers = (int)n;
	atomic_init(&b->next, 0);
	atomic_init(&b->stop, 0);
	threads = workers > 1 ? calloc((size_t)workers, sizeof(*threads)) :
	    NULL;
	if (threads != NULL) {
		/* Signals are taken on this thread, which only waits (io.c). */
		sigfillset(&all);
		pthread_sigmask(SIG_BLOCK, &all, &saved);
		for (i = 0; i < (size_t)workers; i++)
			if (pthread_create(&threads[started], NULL,
			    batch_worker, b) == 0)
				started++;
		pthread_sigmask(SIG_SETMASK, &saved, NULL);
		for (i = 0; i < started; i++)
			pthread_join(threads[i], NULL);
		free(threads);
	}
	/* One worker, or none could start: this thread does the rest. */
	batch_worker(b);

	for (i = 0; i < n; i++) {
		if (b->status[i] == 0)
			rotated++;
		else if (b->status[i] > 0) {
			failed++;
			status = status == 0 || status == b->status[i] ?
			    b->status[i] : EXIT_INPUT;
		}
	}
	if (req->verbose && n > 1) {
		struct line l;

		l.len = 0;
		line_add(&l, "%s: %zu file%s rotated, %zu failed", progname,
		    rotated, rotated == 1 ? "" : "s", failed);
		if (rotated + failed < n)
			line_add(&l, ", %zu not started", n - rotated - failed);
		line_add(&l, ", %.3f s", seconds_now() - begun);
		line_send(&l);
	}
	drop_claims();
	for (i = 0; i < n; i++)
		free(b->outputs[i]);
	free(b->outputs);
	free(b->files);
	free(b->status);
	return status;
}

int
main(int argc, char *argv[])
{
	struct qr_quat total = qr_quat_identity(), step;
	struct qr_rotation rot;
	struct request req;
	struct batch batch;
	const char *kernel_name = NULL, *env;
	char why[512], note[512], option[3] = "-?";
	struct qr_buf notes = { NULL, 0, 0, 0 };
	int c, print = 0, rotations = 0;

	memset(&req, 0, sizeof(req));
	memset(&batch, 0, sizeof(batch));
	limits_from_environment(&req.limits);
	handle_signals();
	opterr = 0;
	while ((c = getopt_long(argc, argv, ":r:q:e:p:m:f:t:o:O:j:inhVv",
	    long_options, NULL)) != -1) {
		enum qr_rotspec kind;
		const char *name = option;

		switch (c) {
		case 'r':
			kind = QR_SPEC_ROTATE;
			break;
		case 'q':
			kind = QR_SPEC_QUAT;
			break;
		case 'e':
			kind = QR_SPEC_EULER;
			break;
		case OPT_QUAT_XYZW:
			kind = QR_SPEC_QUAT_XYZW;
			name = "--quat-xyzw";
			break;
		case OPT_ALIGN:
			kind = QR_SPEC_ALIGN;
			name = "--align";
			break;
		case OPT_MATRIX:
			kind = QR_SPEC_MATRIX;
			name = "--matrix";
			break;
		case OPT_PRINT:
			print = 1;
			continue;
		case OPT_KERNEL:
			kernel_name = optarg;
			continue;
		case 'p':
			parse_pivot(optarg, &req);
			continue;
		case 'm':
			if (strcmp(optarg, "bake") != 0 &&
			    strcmp(optarg, "root") != 0 &&
			    strcmp(optarg, "local") != 0)
				usage_error("option -m: unknown mode '%s' (use "
				    "bake, root or local)", optarg);
			req.mode = optarg;
			continue;
		case OPT_ALLOW_UNKNOWN:
			req.allow_unknown = 1;
			continue;
		case 'f':
			req.from = parse_format(optarg, "-f");
			continue;
		case 't':
			req.to = parse_format(optarg, "-t");
			continue;
		case 'o':
			req.output = strcmp(optarg, "-") == 0 ? NULL : optarg;
			continue;
		case 'i':
			req.in_place = 1;
			continue;
		case 'O':
			batch.dir = optarg;
			continue;
		case 'j':
			batch.jobs = parse_whole(optarg, "-j", 1, 1024);
			continue;
		case OPT_FAIL_FAST:
			batch.fail_fast = 1;
			continue;
		case OPT_KEEP_GOING:
			batch.fail_fast = 0;
			continue;
		case OPT_DIGITS:
			req.digits = parse_whole(optarg, "--digits", 1, 17);
			continue;
		case OPT_LIMIT:
			limit_option(&req.limits, optarg);
			continue;
		case 'n':
			req.dry_run = 1;
			continue;
		case 'v':
			req.verbose = 1;
			continue;
		case OPT_QUIET:
			req.quiet = 1;
			continue;
		case 'h':
			usage(stdout);
			close_stdout();
			return 0;
		case 'V':
			printf("quatrot %s\n", QUATROT_VERSION);
			close_stdout();
			return 0;
		case ':':
			usage_error("option %s needs an argument",
			    option_word(argv[optind - 1], optopt));
		default:
			if (strncmp(argv[optind - 1], "--", 2) == 0)
				bad_long_option(argv[optind - 1], optopt != 0);
			usage_error("unknown option %s",
			    option_word(argv[optind - 1], optopt));
		}
		option[1] = (char)c;
		if (qr_rotspec_parse_noting(kind, optarg, &step, why,
		    sizeof(why), note, sizeof(note)) != QR_OK)
			usage_error("option %s: %s", name, why);
		/* Warnings wait until --quiet can have been seen. */
		if (note[0] != '\0') {
			snprintf(why, sizeof(why), "%s: warning: option %s: ",
			    progname, name);
			qr_buf_put(&notes, why, strlen(why));
			qr_buf_put(&notes, note, strlen(note));
			qr_buf_put(&notes, "\n", 1);
		}
		/* The first rotation given is applied first: q = qn ... q1. */
		total = qr_quat_mul(step, total);
		rotations++;
	}

	if (!req.quiet && notes.len > 0)
		fwrite(notes.data, 1, notes.len, stderr);
	qr_buf_free(&notes);
	if ((env = getenv("QUATROT_KERNEL")) != NULL && *env != '\0' &&
	    kernel_name == NULL)
		select_kernel(env, "QUATROT_KERNEL");
	if (kernel_name != NULL)
		select_kernel(kernel_name, "option --kernel");

	if (qr_rotation_init(total, NULL, &rot) != QR_OK)
		usage_error("the composed rotation is degenerate");

	if (print) {
		if (optind < argc)
			usage_error("--print reads no input, but '%s' was "
			    "given", argv[optind]);
		print_rotation(&rot);
		close_stdout();
		return 0;
	}
	if (rotations == 0)
		usage_error("no rotation given (use -r, -q, --quat-xyzw, -e, "
		    "--align or --matrix)");
	if (req.output != NULL && batch.dir != NULL)
		usage_error("-O and -o cannot be used together");
	if (req.in_place && batch.dir != NULL)
		usage_error("-O and -i cannot be used together");
	if (req.in_place && req.output != NULL)
		usage_error("-i and -o cannot be used together");
	if (req.in_place || batch.dir != NULL)
		return run_batch(&batch, &req, total, argv + optind,
		    (size_t)(argc - optind));
	if (optind + 1 < argc)
		usage_error("more than one input given: '%s' and '%s' (use -i "
		    "to rewrite each in place, or -O DIR to write them into "
		    "DIR)", argv[optind], argv[optind + 1]);
	if (optind < argc && strcmp(argv[optind], "-") != 0)
		req.input = argv[optind];
	plan_output(&req);
	return rotate_asset(&req, total);
}
