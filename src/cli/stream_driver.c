/*
 * quatrot: one input file: its format, and the OBJ and PLY passes.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <signal.h>
#include <sys/stat.h>

#include "cli.h"

qr_status
process(enum qr_format f, struct qr_reader *in, struct qr_writer *out,
    struct qr_job *job)
{
	return f == QR_FORMAT_OBJ ? qr_obj_process(in, out, job) :
	    qr_ply_process(in, out, job);
}

/*
 * The collecting pass: measures the positions for a pivot at the centre
 * or the centroid, and gathers what --preview draws into geo (if not
 * NULL).
 */
static int
find_pivot(struct request *req, enum qr_format f, struct qr_reader *in,
    struct qr_geometry *geo)
{
	struct qr_job job;
	struct qr_bounds *b = &job.bounds;
	qr_status st;

	memset(&job, 0, sizeof(job));
	job.limits = &req->limits;
	job.geometry = geo;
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
	if (st == QR_OK && geo != NULL && qr_geometry_finish(geo) != QR_OK) {
		say("%s: %s: preview: out of memory\n", progname,
		    input_name(req));
		return EXIT_INPUT;
	}
	if (st != QR_OK) {
		say("%s: %s: cannot read it twice: %s\n", progname,
		    input_name(req), strerror(in->error));
		return EXIT_INPUT;
	}
	pivot_from_bounds(req, b);
	return 0;
}

void
pivot_from_bounds(struct request *req, const struct qr_bounds *b)
{
	int i;

	for (i = 0; i < 3 && b->count > 0 && (req->pivot == PIVOT_CENTER ||
	    req->pivot == PIVOT_CENTROID); i++) {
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
/*
 * Checks that the outputs can be written, then opens the input and reads
 * its first bytes into in (*have of them).  Returns an exit status, 0
 * when the input is open.
 */
static int
open_stream(const struct request *req, struct qr_reader *in, size_t *have)
{
	const char *target, *written[2];
	int err = 0, i;
	qr_status st;

	if (req->output != NULL && qr_packing_of_path(req->output) != NULL) {
		say("%s: %s: writing %s is not supported by this version; "
		    "nothing was written\n", progname, req->output,
		    qr_packing_of_path(req->output));
		return EXIT_LOSSY;
	}
	/* An output that cannot be written fails before the input is read. */
	target = req->in_place ? req->input : req->output;
	written[0] = req->dry_run ? NULL : target;
	written[1] = req->preview;
	for (i = 0; i < 2; i++)
		if (written[i] != NULL &&
		    qr_output_check(written[i], &err) != QR_OK) {
			say("%s: %s: cannot write: %s\n", progname,
			    written[i], strerror(err));
			return EXIT_INPUT;
		}
	if (qr_reader_open(req->input, 1u << 20, in, &err) != QR_OK) {
		say("%s: %s: %s\n", progname, input_name(req),
		    strerror(err));
		return EXIT_INPUT;
	}
	*have = qr_reader_fill(in, 4096, &st);
	if (st != QR_OK) {
		say("%s: %s: %s\n", progname, input_name(req),
		    strerror(in->error));
		qr_reader_close(in);
		return EXIT_INPUT;
	}
	return 0;
}

/*
 * Whether the request converts the input (of format from, its first
 * bytes in in): to another format, from OFF or STL (which have no stream
 * pass), or between PLY encodings.
 */
static int
converting(const struct request *req, enum qr_format from,
    const struct qr_reader *in, size_t have)
{
	const char *head = in->buf + in->start;
	int encoding;

	if (req->to != QR_FORMAT_UNKNOWN && req->to != from)
		return 1;
	if (from != QR_FORMAT_OBJ && from != QR_FORMAT_PLY)
		return 1;
	if (from != QR_FORMAT_PLY || req->ply_format < 0)
		return 0;
	encoding = !qr_ply_head_is_binary(head, have) ? 0 :
	    qr_ply_head_is_big_endian(head, have) ? 2 : 1;
	return encoding != req->ply_format;
}

/*
 * What an OBJ or PLY input cannot be asked for: another format, a glTF
 * mode, --spin, binary PLY to a terminal.  Returns an exit status (the
 * reader closed), or 0.
 */
static int
refuse_stream(const struct request *req, enum qr_format from,
    struct qr_reader *in, size_t have, const char *target)
{
	if (req->to != QR_FORMAT_UNKNOWN && req->to != from) {
		say("%s: %s: converting %s to %s is not supported "
		    "by this version; nothing was written\n", progname,
		    input_name(req), qr_format_name(from),
		    qr_format_name(req->to));
		qr_reader_close(in);
		return EXIT_LOSSY;
	}
	if (req->mode != QR_GLTF_BAKE) {
		qr_reader_close(in);
		return usage_status("option --mode %s is for glTF; '%s' is %s",
		    mode_name(req->mode), input_name(req),
		    qr_format_name(from));
	}
	if (req->spin != NULL) {
		qr_reader_close(in);
		return usage_status("option --spin adds a glTF animation; '%s' "
		    "is %s (--frames writes turntable frames of any format)",
		    input_name(req), qr_format_name(from));
	}
	if (target == NULL && !req->dry_run && isatty(STDOUT_FILENO) &&
	    from == QR_FORMAT_PLY &&
	    qr_ply_head_is_binary(in->buf + in->start, have))
		usage_error("refusing to write binary PLY to a terminal; "
		    "redirect it or use -o");
	return 0;
}

/*
 * The rotating pass of job over in into out.  Status 3 is for valid input
 * only: if the rest of the file is malformed, that is the error reported.
 */
static qr_status
rotate_stream(const struct request *req, enum qr_format from,
    struct qr_reader *in, struct qr_writer *out, struct qr_job *job)
{
	qr_status st;

	st = process(from, in, out, job);
	print_warnings(req, job);
	if (st == QR_ERR_UNSUPPORTED && qr_reader_rewind(in) == QR_OK) {
		struct qr_job check;

		memset(&check, 0, sizeof(check));
		check.limits = &req->limits;
		qr_bounds_init(&check.bounds);
		if ((st = process(from, in, NULL, &check)) != QR_OK &&
		    st != QR_ERR_UNSUPPORTED)
			job->diag = check.diag;
		else
			st = QR_ERR_UNSUPPORTED;
	}
	return st;
}

/* After a pass: no vertices is a warning; with -v, what was done. */
static void
report_stream(const struct request *req, enum qr_format from,
    const struct qr_job *job, double started)
{
	if (job->points + job->directions == 0 && !req->quiet)
		say("%s: %s: warning: no vertices: nothing was "
		    "rotated\n", progname, input_name(req));
	if (req->verbose)
		say("%s: %s: %s, %llu points, %llu normals, "
		    "%llu numbers moved exactly, kernel %s, %.3f s%s\n",
		    progname, input_name(req), qr_format_name(from),
		    (unsigned long long)job->points,
		    (unsigned long long)job->directions,
		    (unsigned long long)job->exact,
		    qr_kernel_name(qr_kernel_active()),
		    seconds_now() - started, req->dry_run ?
		    " (dry run, nothing written)" : "");
}

/*
 * Finishes a rotating pass into out: the picture of --preview is made
 * first and kept only if the asset is; then the asset is committed (or,
 * with -n, dropped), reported, and with --verify compared with the input
 * open as kept.  geo is freed.  Returns the exit status.
 */
static int
commit_stream(const struct request *req, enum qr_format from,
    const struct qr_job *job, struct qr_writer *out, struct qr_geometry *geo,
    const struct qr_rotation *rot, int kept, double started)
{
	const char *target = req->in_place ? req->input : req->output;
	struct qr_writer png;
	int status;

	if (req->preview != NULL &&
	    (status = preview_open(req, geo, rot, &png)) != 0) {
		qr_geometry_free(geo);
		qr_writer_abort(out);
		return status;
	}
	if (req->dry_run) {
		qr_writer_abort(out);
	} else if (qr_writer_commit(out) != QR_OK) {
		say("%s: %s: %s\n", progname,
		    target != NULL ? target : "stdout", strerror(out->error));
		if (req->preview != NULL)
			qr_writer_abort(&png);
		qr_geometry_free(geo);
		return EXIT_INPUT;
	}
	status = req->preview != NULL ? preview_commit(req, geo, &png) : 0;
	qr_geometry_free(geo);
	if (status == 0)
		report_stream(req, from, job, started);
	if (status == 0 && kept >= 0)
		status = verify_stream_output(req, from, kept, target, rot);
	return status;
}

int
rotate_asset(struct request *req, struct qr_quat total)
{
	struct qr_reader in;
	struct qr_writer out;
	struct qr_rotation rot;
	struct qr_job job;
	struct qr_geometry geo;
	const char *target;
	enum qr_format from;
	size_t have;
	double started = seconds_now();
	int err = 0, status, kept = -1;
	qr_status st;

	if ((status = open_stream(req, &in, &have)) != 0)
		return status;
	target = req->in_place ? req->input : req->output;
	memset(&job, 0, sizeof(job));
	if ((st = qr_detect(req->input, req->from, in.buf + in.start, have,
	    input_size(&in), &from, &job.diag)) != QR_OK) {
		qr_reader_close(&in);
		return report_diag(req, st, &job.diag);
	}
	if (from == QR_FORMAT_GLTF || from == QR_FORMAT_GLB)
		return rotate_gltf(req, total, from, &in);
	if (converting(req, from, &in, have))
		return convert_asset(req, total, from, &in);
	if ((status = refuse_stream(req, from, &in, have, target)) != 0)
		return status;

	/* --verify reads the input again: a pipe is kept in a file. */
	if (req->verify && qr_reader_spool(&in) != QR_OK) {
		say("%s: %s: cannot keep it for --verify: %s\n", progname,
		    input_name(req), strerror(in.error));
		qr_reader_close(&in);
		return EXIT_INPUT;
	}
	qr_geometry_init(&geo);
	if (req->pivot == PIVOT_CENTER || req->pivot == PIVOT_CENTROID ||
	    req->preview != NULL)
		if ((status = find_pivot(req, from, &in, req->preview != NULL ?
		    &geo : NULL)) != 0) {
			qr_geometry_free(&geo);
			qr_reader_close(&in);
			return status;
		}
	if (qr_rotation_init(total, req->pivot == PIVOT_ORIGIN ? NULL :
	    &req->pivot_point, &rot) != QR_OK) {
		qr_geometry_free(&geo);
		qr_reader_close(&in);
		return usage_status("the composed rotation is degenerate");
	}

	/* A dry run reads and rotates everything and discards the output. */
	st = req->dry_run ? qr_writer_open_discard(&out) :
	    qr_writer_open(target, &out, &err);
	if (st != QR_OK) {
		say("%s: %s: cannot write: %s\n", progname, target,
		    strerror(err));
		qr_geometry_free(&geo);
		qr_reader_close(&in);
		return EXIT_INPUT;
	}

	memset(&job, 0, sizeof(job));
	job.rot = &rot;
	job.limits = &req->limits;
	job.digits = req->digits;
	st = rotate_stream(req, from, &in, &out, &job);
	if (st != QR_OK) {
		qr_writer_abort(&out);
		qr_job_free(&job);
		status = report(req, st, &job, &in);
		qr_geometry_free(&geo);
		qr_reader_close(&in);
		return status;
	}
	/* The input stays open for --verify, also when -i replaces it. */
	if (req->verify && (kept = dup(in.fd)) < 0) {
		say("%s: %s: cannot keep it for --verify: %s\n", progname,
		    input_name(req), strerror(errno));
		qr_writer_abort(&out);
		qr_job_free(&job);
		qr_geometry_free(&geo);
		qr_reader_close(&in);
		return EXIT_INPUT;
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
	status = commit_stream(req, from, &job, &out, &geo, &rot, kept,
	    started);
	if (kept >= 0)
		close(kept);
	return status;
}
