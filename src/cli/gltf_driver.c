/*
 * quatrot: one glTF asset: loaded, rotated, checked and written.
 */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <signal.h>

#include "cli.h"
#include "quatrot/gltf_geometry.h"
#include "rotspec.h"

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

/* The keys of --spin: the identity, then one per step of at most 90. */
struct spin {
	struct qr_quat	*keys;
	size_t		 count;
};

/*
 * The keys of "--spin arg": its angle as written split into the fewest
 * steps of at most 90 degrees, each key on the same side as the one
 * before (so that interpolation never goes the other way round).
 * Returns an exit status; out->keys is malloc'd on success.
 */
static int
spin_keys(const char *arg, struct spin *out)
{
	double degrees;
	unsigned long steps, k;
	struct qr_diag why;

	if (qr_rotspec_rotate_degrees(arg, &degrees, &why) != QR_OK)
		return usage_status("option --spin: %s", why.msg);
	if (!(fabs(degrees) > 0) || fabs(degrees) > 360 * 1e4)
		return usage_status("option --spin: the angle must be nonzero "
		    "and at most 10000 turns");
	steps = (unsigned long)ceil(fabs(degrees) / 90 - 1e-9);
	if (steps == 0)
		steps = 1;
	out->count = steps + 1;
	if ((out->keys = malloc(out->count * sizeof(*out->keys))) == NULL)
		return usage_status("out of memory");
	for (k = 0; k <= steps; k++) {
		struct qr_quat *q = &out->keys[k];

		if (qr_rotspec_rotate_part(arg, k, steps, q, &why) != QR_OK) {
			free(out->keys);
			return usage_status("option --spin: %s", why.msg);
		}
		if (k > 0 && qr_quat_dot(*q, out->keys[k - 1]) < 0)
			*q = qr_quat_scale(*q, -1);
	}
	return 0;
}

/*
 * Rotates a glTF or GLB asset: the whole file is read into memory,
 * loaded and checked, then edited in the mode asked for.
 */
/* Never more than one byte over the limit input is read. */
int
read_whole(const struct request *req, struct qr_reader *in, size_t *have)
{
	struct qr_diag diag;
	uint64_t max = qr_limit_get(&req->limits, QR_LIMIT_INPUT);
	qr_status st;

	struct stat sb;
	uint64_t first = 0;

	/* A file of known size, within the limit, is read first into a
	 * buffer of its size (one more byte finds its end); one that grows
	 * meanwhile, or a pipe, into one that doubles. */
	if (fstat(in->fd, &sb) == 0 && S_ISREG(sb.st_mode) &&
	    (uint64_t)sb.st_size <= max &&
	    qr_reader_expect(in, (size_t)sb.st_size + 1) == QR_OK)
		first = (uint64_t)sb.st_size + 1;
	do {
		uint64_t want = first > 0 ? first : (in->end - in->start) * 2 +
		    65536;

		first = 0;

		*have = qr_reader_fill(in, (size_t)(want < max ? want :
		    max + 1), &st);
	} while (st == QR_OK && !in->eof && *have <= max);
	if (st == QR_OK && *have > max) {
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
	return 0;
}

/*
 * Exit status 3 for an asset that requires an extension quatrot does not
 * know, unless --allow-unknown; else 0.
 */
static int
refuse_unknown(const struct request *req, const struct qr_gltf *g)
{
	const char *w;
	size_t index;
	struct line l;

	if ((w = qr_gltf_unknown_required(g, &index)) == NULL ||
	    req->allow_unknown)
		return 0;
	l.len = 0;
	line_add(&l, "%s: %s: /extensionsRequired/%zu: requires the "
	    "unknown extension ", progname, input_name(req), index);
	line_escaped(&l, w, strlen(w));
	line_add(&l, " (--allow-unknown rotates anyway); nothing "
	    "was written");
	line_send(&l);
	return EXIT_LOSSY;
}

/*
 * The pivot of req: in local mode, centre and centroid are each mesh's
 * own (how says so, and the rotation is about the origin); otherwise
 * those of the default scene.  Returns an exit status, 0 on success.
 */
static int
resolve_pivot(struct request *req, const struct qr_gltf *g, int local,
    struct qr_gltf_request *how, struct qr_diag *diag)
{
	qr_status st;

	if (local && (req->pivot == PIVOT_CENTER ||
	    req->pivot == PIVOT_CENTROID)) {
		/* Each mesh's own centre or centroid. */
		how->local_pivot = req->pivot == PIVOT_CENTER ? 1 : 2;
		req->pivot = PIVOT_ORIGIN;
	} else if (req->pivot == PIVOT_CENTER || req->pivot == PIVOT_CENTROID) {
		struct qr_vec3 center, centroid;

		if ((st = qr_gltf_scene_pivots(g, &center, &centroid,
		    diag)) != QR_OK)
			return report_gltf(req, st, diag);
		req->pivot_point = req->pivot == PIVOT_CENTER ? center :
		    centroid;
	}
	return 0;
}

/*
 * The mode and container of how, from req: exit status 3 for a
 * conversion between glTF and another format, else 0.
 */
static int
plan_request(const struct request *req, enum qr_format from,
    struct qr_gltf_request *how)
{
	how->mode = req->mode;
	how->container = req->to == QR_FORMAT_GLB && from == QR_FORMAT_GLTF ?
	    QR_GLTF_TO_GLB : req->to == QR_FORMAT_GLTF &&
	    from == QR_FORMAT_GLB ? QR_GLTF_TO_GLTF : QR_GLTF_KEEP;
	if (req->to != QR_FORMAT_UNKNOWN && req->to != from &&
	    how->container == QR_GLTF_KEEP) {
		say("%s: %s: converting %s to %s is not supported "
		    "by this version; nothing was written\n", progname,
		    input_name(req), qr_format_name(from),
		    qr_format_name(req->to));
		return EXIT_LOSSY;
	}
	return 0;
}

/*
 * --spin into how: its keys (in *spin, to be freed), duration and pivot.
 * Returns an exit status, 0 on success.
 */
static int
spin_request(const struct request *req, struct spin *spin,
    struct qr_gltf_request *how)
{
	int status;

	if ((status = spin_keys(req->spin, spin)) != 0)
		return status;
	how->spin_keys = spin->keys;
	how->spin_count = spin->count;
	how->spin_duration = req->duration > 0 ? req->duration : 4;
	if (req->pivot != PIVOT_ORIGIN)
		how->spin_pivot = req->pivot_point;
	return 0;
}

/*
 * The folders of the input and of the output (target, NULL for standard
 * output) and the output's stem, into *in_dir, *out_dir and *stem (each
 * to be freed), and where how writes changed buffers.
 */
static void
place_outputs(const struct request *req, const char *target,
    struct qr_gltf_request *how, char **in_dir, char **out_dir, char **stem)
{
	if (req->input != NULL)
		*in_dir = folder_of(req->input);
	if (target == NULL)
		return;
	*out_dir = output_folder(target);
	*stem = output_stem(target);
	how->bin_stem = *stem;
	/* Changed buffers must not overwrite the input's, nor another
	 * frame's. */
	how->rename_buffers = (!req->in_place && *out_dir != NULL &&
	    *in_dir != NULL && strcmp(*out_dir, *in_dir) == 0) ||
	    req->own_buffers;
}

/*
 * What --verify and --preview read of g before the rotation, which edits
 * the buffers in place: the snapshot into *before, the scene's geometry
 * into *geo.  Returns an exit status.
 */
static int
read_before_rotation(struct request *req, const struct qr_gltf *g,
    struct gltf_snapshot *before, struct qr_geometry *geo)
{
	struct qr_diag diag;
	qr_status st;

	memset(&diag, 0, sizeof(diag));
	if (req->verify && (st = gltf_snapshot_take(g, before, &diag)) !=
	    QR_OK)
		return report_gltf(req, st, &diag);
	if (req->preview != NULL && ((st = qr_gltf_scene_geometry(g, geo,
	    &diag)) != QR_OK || (st = qr_geometry_finish(geo)) != QR_OK)) {
		snprintf(diag.msg + strlen(diag.msg), sizeof(diag.msg) -
		    strlen(diag.msg), "; nothing was written");
		return report_gltf(req, st, &diag);
	}
	return 0;
}

int
rotate_gltf(struct request *req, struct qr_quat total, enum qr_format from,
    struct qr_reader *in)
{
	struct qr_diag diag;
	struct qr_gltf *g = NULL;
	struct qr_gltf_output result;
	struct qr_gltf_request how;
	struct qr_rotation rot;
	struct spin spin = { NULL, 0 };
	struct qr_geometry geo;
	struct qr_writer png;
	struct gltf_snapshot before;
	const char *target = req->in_place ? req->input : req->output;
	const char *mode = mode_name(req->mode);
	char *in_dir = NULL, *out_dir = NULL, *stem = NULL;
	size_t have;
	int status = 0, local = req->mode == QR_GLTF_LOCAL, drawn = 0;
	double started = seconds_now();
	qr_status st;

	/* Into a mesh format: flattened, then converted. */
	if (req->to == QR_FORMAT_OBJ || req->to == QR_FORMAT_PLY ||
	    req->to == QR_FORMAT_OFF || req->to == QR_FORMAT_STL ||
	    req->to == QR_FORMAT_DRC)
		return convert_asset(req, total, from, in);
	memset(&diag, 0, sizeof(diag));
	memset(&before, 0, sizeof(before));
	memset(&result, 0, sizeof(result));
	memset(&how, 0, sizeof(how));
	qr_geometry_init(&geo);
	if ((status = plan_request(req, from, &how)) != 0) {
		qr_reader_close(in);
		return status;
	}
	if ((status = read_whole(req, in, &have)) != 0)
		return status;
	place_outputs(req, target, &how, &in_dir, &out_dir, &stem);
	st = qr_gltf_load(in->buf + in->start, have, in_dir, &req->limits, &g,
	    &diag);
	if (st != QR_OK) {
		status = report_gltf(req, st, &diag);
		goto done;
	}
	if ((status = refuse_unknown(req, g)) != 0)
		goto done;
	if ((status = resolve_pivot(req, g, local, &how, &diag)) != 0)
		goto done;
	if (qr_rotation_init(total, req->pivot == PIVOT_ORIGIN ? NULL :
	    &req->pivot_point, &rot) != QR_OK) {
		status = usage_status("the composed rotation is degenerate");
		goto done;
	}
	if (req->spin != NULL && (status = spin_request(req, &spin,
	    &how)) != 0)
		goto done;
	if ((status = read_before_rotation(req, g, &before, &geo)) != 0)
		goto done;
	if ((st = qr_gltf_rotate(g, in->buf + in->start, have, &rot, &how,
	    &result, &diag)) != QR_OK) {
		status = report_gltf(req, st, &diag);
		goto done;
	}
	if (result.warnings != NULL)
		print_warning_lines(req, result.warnings,
		    strlen(result.warnings));
	if (!req->dry_run && target == NULL && isatty(STDOUT_FILENO) &&
	    (from == QR_FORMAT_GLB ? how.container != QR_GLTF_TO_GLTF :
	    how.container == QR_GLTF_TO_GLB))
		usage_error("refusing to write GLB to a terminal; redirect it "
		    "or use -o");
	/* The picture is made before the asset is written, and kept only
	 * if the asset is. */
	if (req->preview != NULL &&
	    (status = preview_open(req, &geo, &rot, &png)) != 0)
		goto done;
	drawn = req->preview != NULL;
	if (req->dry_run) {
		verbose_gltf(req, from, mode, g, &result, started);
		goto done;
	}
	if ((status = write_gltf(req, g, &result, target, in_dir, out_dir,
	    how.container != QR_GLTF_TO_GLB)) != 0)
		goto done;
	verbose_gltf(req, from, mode, g, &result, started);
	if (req->verify)
		status = verify_gltf_output(req, &before, target, out_dir,
		    &rot);
done:
	if (drawn && status == 0)
		status = preview_commit(req, &geo, &png);
	else if (drawn)
		qr_writer_abort(&png);
	qr_geometry_free(&geo);
	qr_gltf_output_free(&result);
	qr_gltf_free(g);
	gltf_snapshot_free(&before);
	free(spin.keys);
	free(in_dir);
	free(out_dir);
	free(stem);
	qr_reader_close(in);
	return status;
}
