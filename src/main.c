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

#include <signal.h>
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
	OPT_QUIET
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
	    "usage: quatrot [-hinVv] [-f format] [-m mode] [-o output] [-p pivot]\n"
	    "               [-t format] [--allow-unknown] [--digits n]\n"
	    "               [--kernel name] [--quiet] rotation ... [input]\n"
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
	    "  -i, --in-place            rewrite the input file\n"
	    "  -f, --from FORMAT         obj, ply, gltf or glb (default: from"
	    " the name, then the content)\n"
	    "  -t, --to FORMAT           output format (default: the input's)\n"
	    "  -p, --pivot PIVOT         origin (default), center, centroid or"
	    " X,Y,Z\n"
	    "  -m, --mode MODE           glTF: bake (default), root or local\n"
	    "      --allow-unknown       glTF: rotate despite unknown required"
	    " extensions\n"
	    "      --digits N            significant digits of rotated numbers"
	    " in text (default: shortest)\n"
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

static void usage_error(const char *fmt, ...)
    __attribute__((format(printf, 1, 2), noreturn));

/* Reports a usage error on stderr and exits with status 2. */
static void
usage_error(const char *fmt, ...)
{
	va_list ap;

	fprintf(stderr, "%s: ", progname);
	va_start(ap, fmt);
	vfprintf(stderr, fmt, ap);
	va_end(ap);
	fprintf(stderr, "\nTry 'quatrot --help' for more information.\n");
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
		fprintf(stderr, "%s: stdout: %s\n", progname,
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
};

/* The name of the input in messages. */
static const char *
input_name(const struct request *req)
{
	return req->input != NULL ? req->input : "stdin";
}

/*
 * Reports a failed format pass: the message, at its line or byte offset,
 * and the exit status it maps to.
 */
static int
report(const struct request *req, qr_status st, const struct qr_job *job,
    const struct qr_reader *in)
{
	const char *name = input_name(req);

	if (st == QR_ERR_IO && in->error != 0)
		fprintf(stderr, "%s: %s: %s\n", progname, name,
		    strerror(in->error));
	else if (job->diag.line > 0)
		fprintf(stderr, "%s: %s: line %llu: %s\n", progname, name,
		    (unsigned long long)job->diag.line, job->diag.msg);
	else if (job->diag.has_offset)
		fprintf(stderr, "%s: %s: byte %llu: %s\n", progname, name,
		    (unsigned long long)job->diag.offset, job->diag.msg);
	else
		fprintf(stderr, "%s: %s: %s\n", progname, name,
		    job->diag.msg[0] != '\0' ? job->diag.msg :
		    qr_strerror(st));
	return st == QR_ERR_UNSUPPORTED ? EXIT_LOSSY : EXIT_INPUT;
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
	qr_bounds_init(b);
	st = process(f, in, NULL, &job);
	if (st != QR_OK)
		return report(req, st, &job, in);
	if ((st = qr_reader_rewind(in)) != QR_OK) {
		fprintf(stderr, "%s: %s: cannot read it twice: %s\n", progname,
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
	fprintf(stderr, "%s: %s: %s\n", progname, input_name(req),
	    diag->msg[0] != '\0' ? diag->msg : qr_strerror(st));
	return st == QR_ERR_UNSUPPORTED ? EXIT_LOSSY : EXIT_INPUT;
}

/* Each line of text (NULL or lines ending in newlines) on stderr. */
static void
print_gltf_lines(const struct request *req, const char *prefix,
    const char *text)
{
	const char *w;

	for (w = text; w != NULL && *w != '\0';) {
		const char *end = strchr(w, '\n');
		int n = end != NULL ? (int)(end - w) : (int)strlen(w);

		fprintf(stderr, "%s: %s: %s%.*s\n", progname, input_name(req),
		    prefix, n, w);
		w += n + (end != NULL);
	}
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
	print_gltf_lines(req, "", result->notes);
	fprintf(stderr, "%s: %s: %s, mode %s, %zu scene%s: %zu accessor%s "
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

	if (out_dir == NULL || in_dir == NULL || strcmp(out_dir, in_dir) == 0)
		return 0;
	for (k = 0; k < 2 && status == 0; k++) {
		n = qr_gltf_count(g, k == 0 ? QR_GLTF_BUFFERS : QR_GLTF_IMAGES);
		for (i = 0; i < n && status == 0; i++) {
			const char *path = NULL;
			char *dst;
			size_t base = strlen(in_dir);
			int err = 0;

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
					fprintf(stderr, "%s: %s: warning: "
					    "/images/%zu/uri: %s not copied: "
					    "%s\n", progname, input_name(req),
					    i, im.uri, im.why);
			}
			if (path == NULL || strncmp(path, in_dir, base) != 0 ||
			    path[base] != '/')
				continue;
			if ((dst = path_in(out_dir, path + base + 1)) == NULL)
				return EXIT_INPUT;
			if (qr_copy_file(path, dst, &err) != QR_OK) {
				fprintf(stderr, "%s: %s: cannot copy to %s: %s\n",
				    progname, input_name(req), dst,
				    strerror(err));
				status = EXIT_INPUT;
			}
			free(dst);
		}
	}
	return status;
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
		fprintf(stderr, "%s: %s: buffer %" PRId64 " changes and has "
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
		fprintf(stderr, "%s: %s\n", progname, strerror(ENOMEM));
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
		if (qr_writer_open(is_buffer ? names[f] : target, &out[f],
		    &err) != QR_OK) {
			if (is_buffer)
				fprintf(stderr, "%s: %s: cannot write %s next to "
				    "the output: %s\n", progname,
				    input_name(req), file->path, strerror(err));
			else
				fprintf(stderr, "%s: %s: cannot write: %s\n",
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
			fprintf(stderr, "%s: %s: %s\n", progname,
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
	size_t have, index;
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
		fprintf(stderr, "%s: %s: converting %s to %s is not supported "
		    "by this version; nothing was written\n", progname,
		    input_name(req), qr_format_name(from),
		    qr_format_name(req->to));
		qr_reader_close(in);
		return EXIT_LOSSY;
	}
	/* The whole asset, for the loader. */
	do {
		have = qr_reader_fill(in, (in->end - in->start) * 2 + 65536,
		    &st);
	} while (st == QR_OK && !in->eof);
	if (st != QR_OK) {
		fprintf(stderr, "%s: %s: %s\n", progname, input_name(req),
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
	st = qr_gltf_load(in->buf + in->start, have, in_dir, NULL, &g, &diag);
	if (st != QR_OK) {
		status = report_gltf(req, st, &diag);
		goto done;
	}
	if (qr_gltf_unknown_required(g, &index) != NULL && !req->allow_unknown) {
		fprintf(stderr, "%s: %s: /extensionsRequired/%zu: requires the "
		    "unknown extension %s (--allow-unknown rotates anyway); "
		    "nothing was written\n", progname, input_name(req), index,
		    qr_gltf_unknown_required(g, &index));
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
	    &req->pivot_point, &rot) != QR_OK)
		usage_error("the composed rotation is degenerate");
	if ((st = qr_gltf_rotate(g, in->buf + in->start, have, &rot, &how,
	    &result, &diag)) != QR_OK) {
		status = report_gltf(req, st, &diag);
		goto done;
	}
	if (!req->quiet)
		print_gltf_lines(req, "warning: ", result.warnings);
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

	if (qr_reader_open(req->input, 1u << 20, &in, &err) != QR_OK) {
		fprintf(stderr, "%s: %s: %s\n", progname, input_name(req),
		    strerror(err));
		return EXIT_INPUT;
	}
	have = qr_reader_fill(&in, 4096, &st);
	if (st != QR_OK) {
		fprintf(stderr, "%s: %s: %s\n", progname, input_name(req),
		    strerror(in.error));
		qr_reader_close(&in);
		return EXIT_INPUT;
	}
	from = req->from;
	if (from == QR_FORMAT_UNKNOWN && req->input != NULL)
		from = qr_format_of_path(req->input);
	if (from == QR_FORMAT_UNKNOWN)
		from = qr_format_of_content(in.buf + in.start, have);
	if (from == QR_FORMAT_GLTF || from == QR_FORMAT_GLB)
		return rotate_gltf(req, total, from, &in);
	if (req->to != QR_FORMAT_UNKNOWN && req->to != from) {
		fprintf(stderr, "%s: %s: converting %s to %s is not supported "
		    "by this version; nothing was written\n", progname,
		    input_name(req), qr_format_name(from),
		    qr_format_name(req->to));
		qr_reader_close(&in);
		return EXIT_LOSSY;
	}
	if (req->mode != NULL && strcmp(req->mode, "bake") != 0)
		usage_error("option --mode %s is for glTF; '%s' is %s",
		    req->mode, input_name(req), qr_format_name(from));
	if (req->output == NULL && !req->dry_run && isatty(STDOUT_FILENO) &&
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
	    &req->pivot_point, &rot) != QR_OK)
		usage_error("the composed rotation is degenerate");

	target = req->in_place ? req->input : req->output;
	/* A dry run reads and rotates everything and discards the output. */
	st = req->dry_run ? qr_writer_open_discard(&out) :
	    qr_writer_open(target, &out, &err);
	if (st != QR_OK) {
		fprintf(stderr, "%s: %s: cannot write: %s\n", progname, target,
		    strerror(err));
		qr_reader_close(&in);
		return EXIT_INPUT;
	}

	memset(&job, 0, sizeof(job));
	job.rot = &rot;
	job.digits = req->digits;
	st = process(from, &in, &out, &job);
	if (st == QR_ERR_UNSUPPORTED && qr_reader_rewind(&in) == QR_OK) {
		/*
		 * Status 3 is for valid input only: if the rest of the file
		 * is malformed, that is the error to report.
		 */
		struct qr_job check;

		memset(&check, 0, sizeof(check));
		qr_bounds_init(&check.bounds);
		if ((st = process(from, &in, NULL, &check)) != QR_OK &&
		    st != QR_ERR_UNSUPPORTED)
			job = check;
		else
			st = QR_ERR_UNSUPPORTED;
	}
	if (st != QR_OK) {
		qr_writer_abort(&out);
		status = report(req, st, &job, &in);
		qr_reader_close(&in);
		return status;
	}
	qr_reader_close(&in);
	if (req->dry_run) {
		qr_writer_abort(&out);
	} else if (qr_writer_commit(&out) != QR_OK) {
		fprintf(stderr, "%s: %s: %s\n", progname,
		    target != NULL ? target : "stdout", strerror(out.error));
		return EXIT_INPUT;
	}
	if (req->verbose)
		fprintf(stderr, "%s: %s: %s, %llu points, %llu normals, "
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

static int
parse_digits(const char *arg)
{
	const char *end;
	double v;

	if (qr_parse_number(arg, &end, &v) != QR_OK || *end != '\0' ||
	    v < 1 || v > 17 || v != (int)v)
		usage_error("option --digits: '%s' is not a whole number from "
		    "1 to 17", arg);
	return (int)v;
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

int
main(int argc, char *argv[])
{
	struct qr_quat total = qr_quat_identity(), step;
	struct qr_rotation rot;
	struct request req;
	const char *kernel_name = NULL, *env;
	char why[512], option[3] = "-?";
	int c, print = 0, rotations = 0;

	memset(&req, 0, sizeof(req));
	handle_signals();
	opterr = 0;
	while ((c = getopt_long(argc, argv, ":r:q:e:p:m:f:t:o:inhVv",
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
		case OPT_DIGITS:
			req.digits = parse_digits(optarg);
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
			usage_error("unknown option %s",
			    option_word(argv[optind - 1], optopt));
		}
		option[1] = (char)c;
		if (qr_rotspec_parse(kind, optarg, &step, why,
		    sizeof(why)) != QR_OK)
			usage_error("option %s: %s", name, why);
		/* The first rotation given is applied first: q = qn ... q1. */
		total = qr_quat_mul(step, total);
		rotations++;
	}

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
	if (optind + 1 < argc)
		usage_error("more than one input given: '%s' and '%s'",
		    argv[optind], argv[optind + 1]);
	if (optind < argc && strcmp(argv[optind], "-") != 0)
		req.input = argv[optind];
	if (req.in_place && req.input == NULL)
		usage_error("-i needs an input file, not standard input");
	if (req.in_place && req.output != NULL)
		usage_error("-i and -o cannot be used together");
	return rotate_asset(&req, total);
}
