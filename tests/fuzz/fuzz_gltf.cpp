/*
 * libFuzzer harness for the glTF and GLB path: qr_gltf_load (the GLB
 * container, the JSON checks, the data checks; once more with tinygltf's
 * cross-check) and
 * qr_gltf_rotate in bake, root and local mode (src/gltf/).
 *
 * The input is a .gltf or .glb file, loaded with no base folder, so that
 * every external URI is refused and only data: URIs and the BIN chunk
 * are read.  If it loads, it is rotated by a quarter turn about z (an
 * exact permutation) and by 37 degrees about (1, 2, 3) with the pivot
 * (0.5, -1, 2), in each of the three modes; then once more in bake mode
 * with the container converted (GLB to .gltf with a .bin and with a
 * data: URI, .gltf to GLB), and in local mode with the pivots "center"
 * (local_pivot 1) and "centroid" (local_pivot 2), there about the
 * origin as src/cli does.  The scene pivots are measured once, as src/cli
 * does for those pivots in the other modes.
 *
 * The rotation edits the input's bytes and the loaded buffers in place,
 * so each rotation works on a fresh copy of the input, loaded again.
 * Every byte of every output file is read, so that ASan sees a piece
 * that points outside its memory.  Checked besides the sanitizers: the
 * same bytes load every time, a diagnostic message is a terminated
 * string inside its array, files[0] is the output itself (path ""), and
 * a GLB output starts with a GLB header whose length is the output's.
 */
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "quatrot/gltf.h"
#include "quatrot/gltf_rotate.h"
#include "quatrot/kernel.h"
#include "quatrot/quat.h"

extern "C" {
#include "fuzz_stream.h"	/* fz_fail, fz_make_rotation */
}

namespace {

/*
 * The rotations, prepared once: the general one also without its pivot,
 * as src/cli passes it with the per-mesh pivots of local mode.
 */
struct qr_rotation rot_quarter;
struct qr_rotation rot_general;
struct qr_rotation rot_general_origin;

/* The byte sum of everything read, kept so that no read is optimized out. */
volatile uint64_t touched;

/* The message of a failed call must end inside its array. */
void
check_diag(const struct qr_diag *diag, const char *what)
{
	if (memchr(diag->msg, '\0', sizeof(diag->msg)) == NULL ||
	    memchr(diag->pointer, '\0', sizeof(diag->pointer)) == NULL)
		fz_fail("%s: the diagnostic is not a terminated string", what);
}

/*
 * A writable copy of the input in a buffer of exactly its size, so that
 * ASan sees a read or a write past its end.
 */
unsigned char *
copy_of(const uint8_t *data, size_t size)
{
	unsigned char *buf = (unsigned char *)malloc(size > 0 ? size : 1);

	if (buf == NULL)
		fz_fail("out of memory for a copy of %zu bytes", size);
	memcpy(buf, data, size);
	return buf;
}

/* Reads every byte of the buffers the loader says it holds. */
void
touch_buffers(const struct qr_gltf *g)
{
	size_t i, n = qr_gltf_count(g, QR_GLTF_BUFFERS);
	uint64_t sum = 0;

	for (i = 0; i < n; i++) {
		struct qr_gltf_buffer_info b;
		uint64_t k;

		if (qr_gltf_buffer(g, i, &b) != QR_OK)
			fz_fail("buffer %zu of %zu cannot be described", i, n);
		if (b.data == NULL)
			continue;
		if (b.data_size < b.byte_length)
			fz_fail("buffer %zu holds %llu bytes for a byteLength of "
			    "%llu", i, (unsigned long long)b.data_size,
			    (unsigned long long)b.byte_length);
		for (k = 0; k < b.data_size; k++)
			sum += b.data[k];
	}
	touched = touched + sum;
}

/*
 * Reads every byte of every output file and checks the shape of the
 * output; glb says whether files[0] must be a GLB.
 */
void
touch_output(const struct qr_gltf_output *out, int glb)
{
	uint64_t sum = 0;
	size_t f, p, k, total = 0;
	unsigned char head[12];
	size_t head_len = 0;

	if (out->file_count < 1 || out->files == NULL)
		fz_fail("a rotation succeeded with no output file");
	if (out->files[0].path == NULL || out->files[0].path[0] != '\0')
		fz_fail("files[0] is not the output itself");
	if (out->warnings != NULL)
		sum += strlen(out->warnings);
	for (f = 0; f < out->file_count; f++) {
		const struct qr_gltf_file *file = &out->files[f];

		if (file->path == NULL)
			fz_fail("output file %zu has no path", f);
		sum += strlen(file->path);
		if (file->piece_count > 0 && file->pieces == NULL)
			fz_fail("output file %zu has %zu pieces at NULL", f,
			    file->piece_count);
		for (p = 0; p < file->piece_count; p++) {
			const struct qr_gltf_piece *piece = &file->pieces[p];

			if (piece->len > 0 && piece->data == NULL)
				fz_fail("piece %zu of file %zu: %zu bytes at NULL",
				    p, f, piece->len);
			for (k = 0; k < piece->len; k++) {
				sum += piece->data[k];
				if (f == 0 && head_len < sizeof(head))
					head[head_len++] = piece->data[k];
			}
			if (f == 0)
				total += piece->len;
		}
	}
	touched = touched + sum;
	if (!glb)
		return;
	if (head_len < sizeof(head) || memcmp(head, "glTF", 4) != 0)
		fz_fail("a GLB output does not start with a GLB header");
	if (((size_t)head[8] | (size_t)head[9] << 8 | (size_t)head[10] << 16 |
	    (size_t)head[11] << 24) != total)
		fz_fail("a GLB output of %zu bytes says it has %u", total,
		    (unsigned)head[8] | (unsigned)head[9] << 8 |
		    (unsigned)head[10] << 16 | (unsigned)head[11] << 24);
}

/*
 * Loads a fresh copy of the input and rotates it as asked.  The input
 * loaded once already, so it must load again.
 */
void
rotate_once(const uint8_t *data, size_t size, const struct qr_rotation *rot,
    enum qr_gltf_mode mode, enum qr_gltf_container container,
    const char *bin_stem, int local_pivot)
{
	struct qr_gltf_request req;
	struct qr_gltf_output out;
	struct qr_diag diag;
	struct qr_gltf *g = NULL;
	unsigned char *buf = copy_of(data, size);
	int glb;
	qr_status st;

	memset(&diag, 0, sizeof(diag));
	if ((st = qr_gltf_load(buf, size, NULL, NULL, &g, &diag)) != QR_OK)
		fz_fail("the input loaded once, then not (status %d): %.512s",
		    (int)st, diag.msg);
	glb = container == QR_GLTF_TO_GLB ||
	    (container == QR_GLTF_KEEP && qr_gltf_is_glb(g));
	memset(&req, 0, sizeof(req));
	req.mode = mode;
	req.container = container;
	req.bin_stem = bin_stem;
	req.rename_buffers = 0;
	req.local_pivot = local_pivot;
	memset(&out, 0, sizeof(out));
	st = qr_gltf_rotate(g, buf, size, rot, &req, &out, &diag);
	if (st == QR_OK)
		touch_output(&out, glb);
	else
		check_diag(&diag, "qr_gltf_rotate");
	qr_gltf_output_free(&out);
	qr_gltf_free(g);
	free(buf);
}

} // namespace

/*
 * The asset loaded once more with tinygltf's reading compared (what
 * --verify does to an output): it may refuse, but only with a message.
 */
static void
cross_check(const uint8_t *data, size_t size)
{
	struct qr_diag diag;
	struct qr_gltf *g = NULL;
	unsigned char *buf = copy_of(data, size);

	memset(&diag, 0, sizeof(diag));
	if (qr_gltf_load_with(buf, size, NULL, NULL, QR_GLTF_CROSS_CHECK, &g,
	    &diag) != QR_OK)
		check_diag(&diag, "qr_gltf_load_with");
	qr_gltf_free(g);
	free(buf);
}

extern "C" int	LLVMFuzzerInitialize(int *, char ***);
extern "C" int	LLVMFuzzerTestOneInput(const uint8_t *, size_t);

extern "C" int
LLVMFuzzerInitialize(int *argc, char ***argv)
{
	static const struct qr_vec3 general_pivot = { 0.5, -1, 2 };

	(void)argc;
	(void)argv;
	fz_make_rotation(0, 0, 1, 90, NULL, &rot_quarter);
	fz_make_rotation(1, 2, 3, 37, &general_pivot, &rot_general);
	fz_make_rotation(1, 2, 3, 37, NULL, &rot_general_origin);
	if (!rot_quarter.is_permutation || rot_general.is_permutation ||
	    rot_general_origin.is_permutation)
		fz_fail("the fixed rotations are not what the harness expects");
	return 0;
}

extern "C" int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static const enum qr_gltf_mode modes[] = {
		QR_GLTF_BAKE, QR_GLTF_ROOT, QR_GLTF_LOCAL
	};
	const struct qr_rotation *rots[] = { &rot_quarter, &rot_general };
	struct qr_diag diag;
	struct qr_gltf *g = NULL;
	struct qr_vec3 center, centroid;
	unsigned char *buf = copy_of(data, size);
	size_t m, r;
	int glb;

	memset(&diag, 0, sizeof(diag));
	if (qr_gltf_load(buf, size, NULL, NULL, &g, &diag) != QR_OK) {
		check_diag(&diag, "qr_gltf_load");
		free(buf);
		return 0;
	}
	cross_check(data, size);
	glb = qr_gltf_is_glb(g);
	touch_buffers(g);
	if (qr_gltf_scene_pivots(g, &center, &centroid, &diag) != QR_OK)
		check_diag(&diag, "qr_gltf_scene_pivots");
	qr_gltf_free(g);
	free(buf);

	for (m = 0; m < sizeof(modes) / sizeof(modes[0]); m++)
		for (r = 0; r < sizeof(rots) / sizeof(rots[0]); r++)
			rotate_once(data, size, rots[r], modes[m],
			    QR_GLTF_KEEP, "out", 0);
	if (glb) {
		rotate_once(data, size, &rot_general, QR_GLTF_BAKE,
		    QR_GLTF_TO_GLTF, "out", 0);
		rotate_once(data, size, &rot_general, QR_GLTF_BAKE,
		    QR_GLTF_TO_GLTF, NULL, 0);
	} else {
		rotate_once(data, size, &rot_general, QR_GLTF_BAKE,
		    QR_GLTF_TO_GLB, "out", 0);
	}
	/* src/cli rotates about the origin when the pivot is per mesh. */
	rotate_once(data, size, &rot_general_origin, QR_GLTF_LOCAL,
	    QR_GLTF_KEEP, "out", 1);
	rotate_once(data, size, &rot_quarter, QR_GLTF_LOCAL, QR_GLTF_KEEP,
	    "out", 2);
	return 0;
}
