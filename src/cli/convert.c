/*
 * quatrot: converting while rotating.  The input is read into a mesh in
 * memory (OBJ and PLY by their collecting pass, OFF and STL by their
 * readers), turned once in double, and written in the target format;
 * what the target cannot hold is reported, one warning line each.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "quatrot/gltf_geometry.h"
#include "mesh_read.h"
#include "mesh_write.h"

/* One kind of data the target format cannot hold, counted. */
struct loss {
	uint64_t	 count;
	const char	*what;		/* plural noun phrase */
	const char	*fate;		/* what became of them */
};

/* Whether the target format keeps colours, normals, texture coordinates. */
static int
keeps(enum qr_format to, char what)
{
	switch (what) {
	case 'c':
		return to == QR_FORMAT_OBJ || to == QR_FORMAT_PLY ||
		    to == QR_FORMAT_OFF || to == QR_FORMAT_GLB ||
		    to == QR_FORMAT_GLTF;
	case 'n':
	case 't':
		return to != QR_FORMAT_STL;
	default:
		return 0;
	}
}

/* The vertices of m that no face names. */
static uint64_t
unused_vertices(const struct qr_mesh *m)
{
	const uint32_t *c = m->corners.data;
	unsigned char *used = calloc(m->positions.count + 1, 1);
	uint64_t n = 0;
	size_t i;

	if (used == NULL)
		return 0;
	for (i = 0; i < m->corners.count; i++)
		used[c[i]] = 1;
	for (i = 0; i < m->positions.count; i++)
		n += !used[i];
	free(used);
	return n;
}

/*
 * Lists what converting m (flattened from a glTF asset if flat is not
 * NULL) into to loses in l; returns how many.
 */
static size_t
losses(const struct qr_mesh *m, enum qr_format to,
    const struct qr_mesh_written *w, const struct qr_gltf_flat *flat,
    int from_drc, struct loss l[32])
{
	const struct qr_mesh_extra *x = &m->extra;
	size_t n = 0;

#define FATE(c, text, end) do { if ((c) > 0) { l[n].count = (c); \
	l[n].what = (text); l[n].fate = (end); n++; } } while (0)
#define LOSS(c, text) FATE(c, text, "dropped")
	LOSS(x->groups, "OBJ groups and objects (o, g)");
	LOSS(x->materials, "OBJ material statements (mtllib, usemtl)");
	LOSS(x->smoothing, "OBJ smoothing groups (s)");
	LOSS(x->lines, "OBJ lines (l)");
	LOSS(x->point_statements, "OBJ point statements (p)");
	LOSS(x->weights, "OBJ vertex weights (the fourth value of v)");
	LOSS(x->other_statements, "OBJ statements of other kinds");
	LOSS(x->custom, "PLY properties besides position, normal, texture "
	    "coordinate, colour and vertex indices");
	LOSS(x->elements, "PLY elements besides vertex and face");
	LOSS(x->face_normals, "STL facet normals");
	LOSS(x->face_colors, "face colours");
	FATE(x->missing_refs, "corner references to texture coordinates or "
	    "normals that do not exist", "left out");
	LOSS(x->short_faces, "faces of fewer than three corners");
	LOSS(x->unnamed_refs, "OBJ texture coordinates and normals that no "
	    "face corner names");
	if (keeps(to, 'n'))
		FATE(x->no_normal, "vertices with no normal", "written as zero");
	if (keeps(to, 't'))
		FATE(x->no_texcoord, "vertices with no texture coordinate",
		    "written as zero");
	if (to == QR_FORMAT_STL)
		LOSS(unused_vertices(m), "vertices in no face");
	if (!keeps(to, 'n'))
		LOSS(m->normals.count, "vertex normals");
	if (!keeps(to, 't'))
		LOSS(m->texcoords.count, "texture coordinates");
	if (!keeps(to, 'c'))
		LOSS(m->colors.count, "vertex colours");
	if (to != QR_FORMAT_OBJ && to != QR_FORMAT_DRC)
		FATE((uint64_t)m->wide * m->positions.count,
		    "vertices of double precision", "rounded to float");
	/* Draco stores codes of so many bits; a .drc input's stay as they
	 * were. */
	if (to == QR_FORMAT_DRC && w->quantized[0] > 0 && !from_drc)
		FATE(m->positions.count, "positions of full precision",
		    "quantized to 14 bits");
	LOSS(w->dropped, "faces naming one vertex twice");
	if (flat != NULL) {
		LOSS(flat->animations, "glTF animations");
		FATE(flat->skins, "glTF skins", "applied at rest");
		LOSS(flat->cameras, "glTF cameras");
		LOSS(flat->materials, "glTF materials");
		LOSS(flat->scenes, "glTF scenes besides the default one");
		LOSS(flat->non_triangles, "glTF primitives of points or lines");
		if (keeps(to, 'n'))
			FATE(flat->no_normal, "vertices with no normal",
			    "written as zero");
		if (keeps(to, 't'))
			FATE(flat->no_texcoord, "vertices with no texture "
			    "coordinate", "written as zero");
	}
	FATE(w->zero_normals, "zero normals", to == QR_FORMAT_DRC ?
	    "written as a unit normal by Draco" : "NORMAL left out");
#undef LOSS
#undef FATE
	return n;
}

/*
 * Reads the input into m: OBJ and PLY by their collecting pass, OFF and
 * STL read whole, a Draco file whole and decoded (how it was encoded in
 * *drc).  Returns an exit status, 0 when m holds the mesh.
 */
static int
read_mesh(struct request *req, enum qr_format from, struct qr_reader *in,
    struct qr_mesh *m, int *encoding, struct qr_drc_info *drc)
{
	struct qr_job job;
	qr_status st;
	size_t have;
	int status;

	memset(&job, 0, sizeof(job));
	if (from == QR_FORMAT_PLY)
		*encoding = !qr_ply_head_is_binary(in->buf + in->start,
		    in->end - in->start) ? 0 : qr_ply_head_is_big_endian(
		    in->buf + in->start, in->end - in->start) ? 2 : 1;
	if (from == QR_FORMAT_OBJ || from == QR_FORMAT_PLY) {
		job.limits = &req->limits;
		job.mesh = m;
		qr_bounds_init(&job.bounds);
		st = process(from, in, NULL, &job);
		print_warnings(req, &job);
		qr_job_free(&job);
		if (st != QR_OK)
			return report(req, st, &job, in);
		return 0;
	}
	/* read_whole() closes the reader (fd -1) when it fails. */
	if ((status = read_whole(req, in, &have)) != 0)
		return status;
	if (from == QR_FORMAT_DRC) {
		st = qr_drc_read(in->buf + in->start, have, &req->limits, m,
		    drc, &job.diag);
		if (st == QR_OK)
			return 0;
		say("%s: %s: %s%s\n", progname, input_name(req), job.diag.msg,
		    drc->over_limit ? "; raise it with --limit draco-ratio=N "
		    "or QUATROT_MAX_DRACO_RATIO" : "");
		return st == QR_ERR_UNSUPPORTED ? EXIT_LOSSY : EXIT_INPUT;
	}
	*encoding = qr_stl_is_binary(in->buf + in->start, have);
	st = from == QR_FORMAT_OFF ? qr_off_read(in->buf + in->start, have,
	    m, &job.diag) : qr_stl_read(in->buf + in->start, have, m,
	    &job.diag);
	if (st != QR_OK)
		return report_diag(req, st, &job.diag);
	return 0;
}

/* The pivot of the request for the mesh's positions, into req. */
static void
mesh_pivot(struct request *req, const struct qr_mesh *m)
{
	struct qr_bounds b;
	double p[3];
	size_t i;

	if (req->pivot != PIVOT_CENTER && req->pivot != PIVOT_CENTROID)
		return;
	qr_bounds_init(&b);
	for (i = 0; i < m->positions.count; i++) {
		qr_mesh_get(m, &m->positions, i, p);
		qr_bounds_add(&b, p);
	}
	pivot_from_bounds(req, &b);
}

/*
 * The PLY or STL encoding to write (0 ascii, 1 binary little-endian, 2
 * big-endian): as asked, else the input's (input_encoding) where it is of
 * the same format, else binary little-endian.
 */
static int
target_encoding(const struct request *req, enum qr_format from,
    enum qr_format to, int input_encoding)
{
	if (to == QR_FORMAT_PLY && req->ply_format >= 0)
		return req->ply_format;
	if (to == QR_FORMAT_STL && req->stl_format >= 0)
		return req->stl_format;
	return to == from ? input_encoding : 1;
}

/*
 * The .bin beside a .gltf output: its name (the output's stem) as a URI,
 * every byte but letters, digits and "-._~" percent-encoded, malloc'd.
 */
static char *
bin_uri(const char *target)
{
	static const char hex[] = "0123456789ABCDEF";
	char *stem = output_stem(target), *uri, *w;
	const unsigned char *p;

	if (stem == NULL || (uri = malloc(3 * strlen(stem) + 5)) == NULL) {
		free(stem);
		return NULL;
	}
	for (w = uri, p = (const unsigned char *)stem; *p != '\0'; p++) {
		if ((*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') ||
		    (*p >= '0' && *p <= '9') || strchr("-._~", *p) != NULL) {
			*w++ = (char)*p;
			continue;
		}
		*w++ = '%';
		*w++ = hex[*p >> 4];
		*w++ = hex[*p & 15];
	}
	strcpy(w, ".bin");
	free(stem);
	return uri;
}

/* The outputs of a conversion: the file, and a .gltf's .bin beside it. */
struct outputs {
	struct qr_writer out, bin;
	int		 has_bin;
	char		*bin_path;
};

/* Hands bytes to a qr_writer (a qr_mesh_put). */
static void
writer_put(void *ctx, const void *data, size_t len)
{
	qr_writer_put(ctx, data, len);
}

/*
 * Opens the output (discarded with -n) and, for a .gltf written to a file,
 * the .bin beside it, both as temporaries until committed.  Returns an
 * exit status.
 */
static int
open_outputs(const struct request *req, enum qr_format to, struct outputs *o)
{
	const char *target = req->output;
	int err = 0;
	qr_status st;

	memset(o, 0, sizeof(*o));
	if (to == QR_FORMAT_GLTF && target != NULL) {
		char *dir = output_folder(target), *stem = output_stem(target);
		char *name = NULL;

		if (stem != NULL && (name = malloc(strlen(stem) + 5)) != NULL)
			sprintf(name, "%s.bin", stem);
		if (dir != NULL && name != NULL)
			o->bin_path = path_in(dir, name);
		free(dir);
		free(stem);
		free(name);
		if (o->bin_path == NULL) {
			say("%s: %s: out of memory\n", progname, target);
			return EXIT_INPUT;
		}
		st = req->dry_run ? qr_writer_open_discard(&o->bin) :
		    qr_writer_open(o->bin_path, &o->bin, &err);
		if (st != QR_OK) {
			say("%s: %s: cannot write: %s\n", progname,
			    o->bin_path, strerror(err));
			free(o->bin_path);
			return EXIT_INPUT;
		}
		o->has_bin = 1;
	}
	st = req->dry_run ? qr_writer_open_discard(&o->out) :
	    qr_writer_open(target, &o->out, &err);
	if (st != QR_OK) {
		say("%s: %s: cannot write: %s\n", progname,
		    target != NULL ? target : "stdout", strerror(err));
		if (o->has_bin)
			qr_writer_abort(&o->bin);
		free(o->bin_path);
		return EXIT_INPUT;
	}
	return 0;
}

/* Drops the outputs: nothing is left of them. */
static void
abort_outputs(struct outputs *o)
{
	if (o->has_bin)
		qr_writer_abort(&o->bin);
	qr_writer_abort(&o->out);
	free(o->bin_path);
}

/*
 * Renames the outputs into place, the .bin first (or, with -n, drops
 * them).  Returns an exit status.
 */
static int
commit_outputs(const struct request *req, struct outputs *o)
{
	const char *target = req->output != NULL ? req->output : "stdout";

	if (req->dry_run) {
		abort_outputs(o);
		return 0;
	}
	if (o->has_bin && qr_writer_commit(&o->bin) != QR_OK) {
		say("%s: %s: %s\n", progname, o->bin_path,
		    strerror(o->bin.error));
		qr_writer_abort(&o->out);
		free(o->bin_path);
		return EXIT_INPUT;
	}
	free(o->bin_path);
	if (qr_writer_commit(&o->out) != QR_OK) {
		say("%s: %s: %s\n", progname, target, strerror(o->out.error));
		return EXIT_INPUT;
	}
	return 0;
}

/*
 * Writes m in format to into the outputs: GLB and a .gltf's .bin handed
 * over as they are made, the others made whole in *w first.  Returns a
 * status, with diag set where OpenMesh or Draco says what failed.
 */
static qr_status
write_mesh(const struct request *req, struct qr_mesh *m, enum qr_format to,
    int encoding, const struct qr_drc_info *drc, struct outputs *o,
    struct qr_mesh_written *w, struct qr_diag *diag)
{
	static const char generator[] = "quatrot " QUATROT_VERSION;
	char *uri = NULL;
	qr_status st;

	if (to == QR_FORMAT_GLB)
		return qr_mesh_write_glb(m, generator, writer_put, &o->out, w);
	if (to == QR_FORMAT_OBJ) {
		st = qr_mesh_write_obj(m, req->digits, generator, w);
	} else if (to == QR_FORMAT_DRC) {
		st = qr_drc_write(m, drc, &req->limits, w, diag);
	} else if (to == QR_FORMAT_GLTF) {
		if (o->has_bin && (uri = bin_uri(req->output)) == NULL)
			return QR_ERR_NOMEM;
		st = qr_mesh_write_gltf(m, generator, uri, writer_put, &o->bin,
		    w);
		free(uri);
	} else {
		st = qr_mesh_write_openmesh(m, to == QR_FORMAT_PLY ?
		    QR_MESH_PLY : to == QR_FORMAT_OFF ? QR_MESH_OFF :
		    QR_MESH_STL, to == QR_FORMAT_OFF ? 0 : encoding, w, diag);
	}
	if (st == QR_OK)
		qr_writer_put(&o->out, w->data, w->len);
	return st;
}

/* Reports the losses of w in l; with --strict, exit 3. */
static int
report_losses(const struct request *req, const struct loss *l, size_t n,
    enum qr_format to)
{
	size_t i;

	for (i = 0; i < n && !(req->quiet && !req->strict); i++)
		say("%s: %s: %s%s cannot hold %llu %s%s%s\n", progname,
		    input_name(req), req->strict ? "" : "warning: ",
		    qr_format_name(to), (unsigned long long)l[i].count,
		    l[i].what, req->strict ? "" : ": ",
		    req->strict ? "" : l[i].fate);
	if (n > 0 && req->strict) {
		say("%s: %s: --strict: nothing was written\n", progname,
		    input_name(req));
		return EXIT_LOSSY;
	}
	return 0;
}

/*
 * Turns the mesh m (read from from) by total about the request's pivot,
 * shaped for to, and writes it.  Returns an exit status.
 */
static int
turn_and_write(struct request *req, struct qr_quat total, enum qr_format from,
    enum qr_format to, int encoding, struct qr_mesh *m,
    const struct qr_gltf_flat *flat, const struct qr_drc_info *drc,
    double started)
{
	struct qr_mesh_written w;
	struct outputs o;
	struct qr_rotation rot;
	struct loss l[32];
	uint64_t bad = 0, split = 0;
	struct qr_diag diag;
	size_t n;
	int status;
	qr_status st;

	/* The pivot is the input's positions', before any is split. */
	mesh_pivot(req, m);
	if ((st = qr_mesh_finish(m, &bad)) != QR_OK) {
		if (st == QR_ERR_PARSE)
			say("%s: %s: face %llu names a vertex that does not "
			    "exist\n", progname,
			    input_name(req), (unsigned long long)bad + 1);
		else
			say("%s: %s: %s\n", progname, input_name(req),
			    qr_strerror(st));
		return EXIT_INPUT;
	}
	if (qr_rotation_init(total, req->pivot == PIVOT_ORIGIN ? NULL :
	    &req->pivot_point, &rot) != QR_OK)
		return usage_status("the composed rotation is degenerate");
	if (qr_mesh_rotate(m, &rot) != QR_OK) {
		say("%s: %s: out of memory\n", progname, input_name(req));
		return EXIT_INPUT;
	}
	if (to != QR_FORMAT_OBJ && to != QR_FORMAT_OFF && !qr_mesh_fits_float(m)) {
		say("%s: %s: a turned value is beyond the range of float, which "
		    "%s stores; nothing was written\n", progname,
		    input_name(req), qr_format_name(to));
		return EXIT_LOSSY;
	}
	if ((to == QR_FORMAT_STL || to == QR_FORMAT_GLB ||
	    to == QR_FORMAT_GLTF || to == QR_FORMAT_DRC) &&
	    qr_mesh_triangulate(m, &split) != QR_OK) {
		say("%s: %s: out of memory\n", progname, input_name(req));
		return EXIT_INPUT;
	}
	if ((status = open_outputs(req, to, &o)) != 0)
		return status;
	memset(&diag, 0, sizeof(diag));
	if ((st = write_mesh(req, m, to, encoding, drc, &o, &w, &diag)) !=
	    QR_OK) {
		say("%s: %s: %s\n", progname, input_name(req),
		    diag.msg[0] != '\0' ? diag.msg : qr_strerror(st));
		abort_outputs(&o);
		qr_mesh_written_free(&w);
		return st == QR_ERR_UNSUPPORTED ? EXIT_LOSSY : EXIT_INPUT;
	}
	n = losses(m, to, &w, flat, drc != NULL, l);
	if ((status = report_losses(req, l, n, to)) != 0)
		abort_outputs(&o);
	else
		status = commit_outputs(req, &o);
	if (status == 0 && m->positions.count == 0 && !req->quiet)
		say("%s: %s: warning: no vertices: nothing was rotated\n",
		    progname, input_name(req));
	if (status == 0 && req->verbose)
		say("%s: %s: %s to %s, %zu vertices (%llu added for corners "
		    "of their own), %zu faces (%llu split into triangles, "
		    "%llu with vertices of their own), kernel %s, %.3f s%s\n",
		    progname, input_name(req), qr_format_name(from),
		    qr_format_name(to), qr_mesh_vertices(m),
		    (unsigned long long)m->split, qr_mesh_faces(m),
		    (unsigned long long)split,
		    (unsigned long long)w.duplicated,
		    qr_kernel_name(qr_kernel_active()),
		    seconds_now() - started, req->dry_run ?
		    " (dry run, nothing written)" : "");
	qr_mesh_written_free(&w);
	return status;
}

/*
 * What a conversion cannot be asked for (yet): a glTF mode or --spin,
 * --verify, --preview.  Returns an exit status (the reader closed), or 0.
 */
static int
refuse_conversion(const struct request *req, struct qr_reader *in)
{
	const char *what = req->mode != QR_GLTF_BAKE ? "--mode" :
	    req->spin != NULL ? "--spin" : req->verify ? "--verify" :
	    req->preview != NULL ? "--preview" : NULL;

	if (what == NULL)
		return 0;
	qr_reader_close(in);
	return usage_status("option %s does not go with a conversion ('%s' "
	    "to another format)", what, input_name(req));
}

/*
 * A glTF asset into a mesh format: its default scene flattened at rest
 * into one mesh in world space, then turned and written.
 */
static int
convert_gltf(struct request *req, struct qr_quat total, enum qr_format from,
    enum qr_format to, struct qr_reader *in)
{
	struct qr_diag diag;
	struct qr_gltf *g = NULL;
	struct qr_gltf_flat flat;
	struct qr_mesh m;
	char *in_dir = NULL;
	size_t have;
	double started = seconds_now();
	int status;
	qr_status st;

	if ((status = read_whole(req, in, &have)) != 0)
		return status;
	memset(&diag, 0, sizeof(diag));
	if (req->input != NULL)
		in_dir = folder_of(req->input);
	qr_mesh_init(&m, 1);
	st = qr_gltf_load(in->buf + in->start, have, in_dir, &req->limits, &g,
	    &diag);
	if (st == QR_OK)
		st = qr_gltf_scene_mesh(g, &m, &flat, &diag);
	status = st != QR_OK ? report_gltf(req, st, &diag) :
	    turn_and_write(req, total, from, to, target_encoding(req, from,
	    to, 1), &m, &flat, NULL, started);
	qr_gltf_free(g);
	qr_mesh_free(&m);
	free(in_dir);
	qr_reader_close(in);
	return status;
}

int
convert_asset(struct request *req, struct qr_quat total, enum qr_format from,
    struct qr_reader *in)
{
	enum qr_format to = req->to != QR_FORMAT_UNKNOWN ? req->to : from;
	struct qr_mesh m;
	struct qr_drc_info drc;
	double started = seconds_now();
	int status, encoding = 1;

	if ((status = refuse_conversion(req, in)) != 0)
		return status;
	if (from == QR_FORMAT_GLTF || from == QR_FORMAT_GLB)
		return convert_gltf(req, total, from, to, in);
	qr_mesh_init(&m, from != QR_FORMAT_OBJ);
	memset(&drc, 0, sizeof(drc));
	status = read_mesh(req, from, in, &m, &encoding, &drc);
	if (in->fd < 0) {
		qr_mesh_free(&m);
		return status;
	}
	if (status == 0)
		status = turn_and_write(req, total, from, to,
		    target_encoding(req, from, to, encoding), &m, NULL,
		    from == QR_FORMAT_DRC ? &drc : NULL, started);
	qr_mesh_free(&m);
	qr_reader_close(in);
	return status;
}
