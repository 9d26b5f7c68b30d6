/*
 * quatrot: --verify, the certificate line and its exit status.
 */
#include <errno.h>
#include <stdio.h>
#include <string.h>

#include <sys/stat.h>

#include "cli.h"
#include "quatrot/gltf_geometry.h"
#include "verify_stream.h"

int
verify_report(const struct request *req, const char *output,
    const struct qr_verify *v, const char *scope, const char *others)
{
	int passed = qr_verify_passed(v);

	/* One call, so that lines of files verified side by side never mix. */
	printf("verify %s: %llu values%s, %llu exact, worst %.3g ulp of |p|%s%s; "
	    "%s\n", output, (unsigned long long)v->values, scope,
	    (unsigned long long)v->exact, v->worst_ulp, passed ? "; " : "",
	    passed ? others : "", passed ? "passed" : "FAILED");
	if (passed)
		return 0;
	say("%s: %s: verify failed: %s (%llu value%s outside the bound, "
	    "%llu other difference%s); the output was written and is kept\n",
	    progname, output, v->problem, (unsigned long long)v->over,
	    plural(v->over), (unsigned long long)v->changed,
	    plural(v->changed));
	(void)req;
	return EXIT_INPUT;
}

int
verify_stream_output(const struct request *req, enum qr_format f,
    int input_fd, const char *output, const struct qr_rotation *rot)
{
	struct qr_verify v;
	struct qr_diag diag;
	char input[64];
	qr_status st;

	/* The input as it was read, also when -i has replaced its name. */
	snprintf(input, sizeof(input), "/proc/self/fd/%d", input_fd);
	qr_verify_init(&v, rot, req->pivot == PIVOT_ORIGIN ? NULL :
	    &req->pivot_point);
	memset(&diag, 0, sizeof(diag));
	st = qr_verify_stream(f, input, output, &req->limits, &v, &diag);
	if (st != QR_OK) {
		say("%s: %s: verify: cannot compare it with the input: %s; "
		    "the output was written and is kept\n", progname, output,
		    diag.msg);
		return EXIT_INPUT;
	}
	return verify_report(req, output, &v, "", "every other byte as in "
	    "the input");
}

/*
 * The glTF at path, loaded afresh (its buffers from out_dir) into *g,
 * which points into in: in is closed after g is freed.  tinygltf reads it
 * too, as a second opinion on what was written.
 */
static qr_status
load_written(const struct request *req, const char *path, const char *out_dir,
    struct qr_reader *in, struct qr_gltf **g, struct qr_diag *diag)
{
	struct stat st;
	qr_status s;
	size_t have;
	int err = 0;

	if (qr_reader_open(path, 1u << 16, in, &err) != QR_OK) {
		snprintf(diag->msg, sizeof(diag->msg), "%s", strerror(err));
		return QR_ERR_IO;
	}
	if (fstat(in->fd, &st) != 0 || st.st_size < 0) {
		snprintf(diag->msg, sizeof(diag->msg), "%s", strerror(errno));
		return QR_ERR_IO;
	}
	have = qr_reader_fill(in, (size_t)st.st_size + 1, &s);
	if (s != QR_OK) {
		snprintf(diag->msg, sizeof(diag->msg), "%s",
		    strerror(in->error));
		return s;
	}
	return qr_gltf_load_with(in->buf + in->start, have, out_dir,
	    &req->limits, QR_GLTF_CROSS_CHECK, g, diag);
}

qr_status
gltf_snapshot_take(const struct qr_gltf *g, struct gltf_snapshot *snap,
    struct qr_diag *diag)
{
	qr_status st;

	memset(snap, 0, sizeof(*snap));
	if ((st = qr_gltf_scene_points(g, &snap->points, diag)) == QR_OK)
		st = qr_gltf_data_digest(g, &snap->data, diag);
	if (st != QR_OK)
		gltf_snapshot_free(snap);
	return st;
}

void
gltf_snapshot_free(struct gltf_snapshot *snap)
{
	qr_gltf_points_free(snap->points);
	qr_gltf_digest_free(snap->data);
	memset(snap, 0, sizeof(*snap));
}

int
verify_gltf_output(const struct request *req,
    const struct gltf_snapshot *before, const char *output,
    const char *out_dir, const struct qr_rotation *rot)
{
	struct gltf_snapshot after;
	struct qr_gltf *g = NULL;
	struct qr_reader in;
	struct qr_diag diag;
	struct qr_verify v;
	char others[96];
	qr_status st;

	memset(&diag, 0, sizeof(diag));
	memset(&after, 0, sizeof(after));
	qr_verify_init(&v, rot, req->pivot == PIVOT_ORIGIN ? NULL :
	    &req->pivot_point);
	memset(&in, 0, sizeof(in));
	in.fd = -1;
	st = load_written(req, output, out_dir, &in, &g, &diag);
	if (st == QR_OK)
		st = gltf_snapshot_take(g, &after, &diag);
	qr_gltf_free(g);
	qr_reader_close(&in);
	if (st == QR_ERR_IO || st == QR_ERR_NOMEM) {
		say("%s: %s: verify: cannot read it back: %s; the output was "
		    "written and is kept\n", progname, output, diag.msg);
		return EXIT_INPUT;
	}
	if (st != QR_OK) {
		qr_verify_changed(&v, "the output cannot be read again: %s%s%s",
		    diag.pointer, diag.pointer[0] != '\0' ? ": " : "",
		    diag.msg);
	} else if (qr_gltf_points_compare(before->points, after.points, &v) !=
	    QR_OK || qr_gltf_digest_compare(before->data, after.data, &v) !=
	    QR_OK) {
		say("%s: %s: verify: out of memory; the output was written and "
		    "is kept\n", progname, output);
		gltf_snapshot_free(&after);
		return EXIT_INPUT;
	}
	gltf_snapshot_free(&after);
	if (qr_gltf_digest_count(before->data) == 0)
		snprintf(others, sizeof(others), "no other data to compare");
	else
		snprintf(others, sizeof(others), "%zu piece%s of other data "
		    "as in the input", qr_gltf_digest_count(before->data),
		    plural(qr_gltf_digest_count(before->data)));
	return verify_report(req, output, &v, " in world space (default "
	    "scene)", others);
}
