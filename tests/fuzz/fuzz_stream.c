/*
 * The shared driver of the OBJ and PLY fuzz harnesses; see fuzz_stream.h.
 *
 * The passes over each input, and what is checked:
 *
 *	collect		job.rot = NULL, no writer (as src/cli measures a
 *			pivot); the bounds are sane.
 *	identity	gives the status collect gives, rotates as many
 *			points as collect counted, and gives the input back
 *			byte for byte (DESIGN.md section 4).
 *	quarter		90 degrees about z, then the output rotated back by
 *			-90 degrees must equal the input turned twice by 180
 *			degrees (the same values in the same slots, with -0
 *			made +0 alike); a permutation moves values exactly.
 *	pivot		90 degrees about z about (1, 2, 3), an integer shift.
 *	general		37 degrees about (1, 2, 3) about (0.5, -1.25, 3) on
 *			every kernel the CPU runs (for PLY; text goes through
 *			the scalar code on any kernel): the same bits from
 *			each (DESIGN.md section 4), and the output reads back.
 *
 * Rotating outputs keep the input's lines (text) or its length (binary
 * PLY).  OBJ refuses only malformed input, and rotated values that
 * overflow a double, so its passes share one status but for that; PLY
 * may also refuse integer coordinates and values that do not fit their
 * type, but never accepts what the collecting pass found malformed.  No
 * pass may leak a descriptor.
 */
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "fuzz_stream.h"
#include "quatrot/kernel.h"
#include "quatrot/quat.h"

/* The reader's initial buffer: tiny, and what src/cli uses. */
#define CAP_SMALL	64
#define CAP_LARGE	(1u << 20)

/* Two memory files: the input, and outputs read back. */
static int	 memfd[2] = { -1, -1 };
static char	 memfd_path[2][64];

static struct qr_rotation rot_identity, rot_quarter, rot_back, rot_half;
static struct qr_rotation rot_pivot, rot_general;

static enum qr_kernel kernels[QR_KERNEL_COUNT];
static int	 nkernels;

/* QR_FUZZ_PAD set in the environment pads every input, not one in 8. */
static int	 pad_always;
/* QR_FUZZ_SKIP: the checks to leave out, comma-separated. */
static const char *skip_list;

void
fz_fail(const char *fmt, ...)
{
	va_list ap;

	fputs("fuzz invariant broken: ", stderr);
	va_start(ap, fmt);
	vfprintf(stderr, fmt, ap);
	va_end(ap);
	fputc('\n', stderr);
	abort();
}

void
fz_bytes_reset(struct fz_bytes *b)
{
	b->len = 0;
}

/* Makes room for len more bytes; allocation failure ends the run. */
static void
fz_bytes_grow(struct fz_bytes *b, size_t len)
{
	size_t cap;
	uint8_t *p;

	if (b->len + len <= b->cap)
		return;
	cap = b->cap < 4096 ? 4096 : b->cap;
	while (cap < b->len + len)
		cap *= 2;
	if ((p = realloc(b->p, cap)) == NULL)
		fz_fail("out of memory in the harness");
	b->p = p;
	b->cap = cap;
}

void
fz_bytes_put(struct fz_bytes *b, const void *data, size_t len)
{
	if (len == 0)
		return;
	fz_bytes_grow(b, len);
	memcpy(b->p + b->len, data, len);
	b->len += len;
}

void
fz_bytes_fill(struct fz_bytes *b, int c, size_t len)
{
	if (len == 0)
		return;
	fz_bytes_grow(b, len);
	memset(b->p + b->len, c, len);
	b->len += len;
}

uint32_t
fz_hash(const uint8_t *data, size_t size)
{
	uint32_t h = 2166136261u;
	size_t i;

	for (i = 0; i < size; i++) {
		h ^= data[i];
		h *= 16777619u;
	}
	h ^= h >> 16;
	h *= 0x7feb352du;
	h ^= h >> 15;
	h *= 0x846ca68bu;
	h ^= h >> 16;
	return h;
}

static int
lowest_free_fd(void)
{
	int fd = dup(STDERR_FILENO);

	if (fd >= 0)
		close(fd);
	return fd;
}

int
fz_is_word(const uint8_t *w, size_t n, const char *s)
{
	return strlen(s) == n && memcmp(w, s, n) == 0;
}

size_t
fz_ply_type(const uint8_t *w, size_t n, int *real)
{
	static const struct {
		const char	*name, *alias;
		size_t		 size;
	} types[] = {
		{ "char", "int8", 1 }, { "uchar", "uint8", 1 },
		{ "short", "int16", 2 }, { "ushort", "uint16", 2 },
		{ "int", "int32", 4 }, { "uint", "uint32", 4 },
		{ "float", "float32", 4 }, { "double", "float64", 8 }
	};
	size_t i;

	for (i = 0; i < sizeof(types) / sizeof(types[0]); i++)
		if (fz_is_word(w, n, types[i].name) || fz_is_word(w, n,
		    types[i].alias)) {
			if (real != NULL)
				*real = i < 6 ? 0 : (int)i - 5;
			return types[i].size;
		}
	return 0;
}

void
fz_make_rotation(double x, double y, double z, double degrees,
    const struct qr_vec3 *pivot, struct qr_rotation *out)
{
	struct qr_vec3 axis = { x, y, z };
	struct qr_quat q;

	if (qr_quat_from_axis_angle_units(axis, degrees, QR_DEGREES, &q) !=
	    QR_OK || qr_rotation_init(q, pivot, out) != QR_OK)
		fz_fail("cannot set up a rotation of %g degrees", degrees);
}

void
fz_stream_init(void)
{
	static const struct qr_vec3 integer_pivot = { 1, 2, 3 };
	static const struct qr_vec3 general_pivot = { 0.5, -1.25, 3 };
	int i, k;

	for (i = 0; i < 2; i++) {
		memfd[i] = memfd_create("quatrot-fuzz", MFD_CLOEXEC);
		if (memfd[i] < 0)
			fz_fail("memfd_create: %s", strerror(errno));
		snprintf(memfd_path[i], sizeof(memfd_path[i]),
		    "/proc/self/fd/%d", memfd[i]);
	}
	fz_make_rotation(0, 0, 1, 0, NULL, &rot_identity);
	fz_make_rotation(0, 0, 1, 90, NULL, &rot_quarter);
	fz_make_rotation(0, 0, 1, -90, NULL, &rot_back);
	fz_make_rotation(0, 0, 1, 180, NULL, &rot_half);
	fz_make_rotation(0, 0, 1, 90, &integer_pivot, &rot_pivot);
	fz_make_rotation(1, 2, 3, 37, &general_pivot, &rot_general);
	if (!rot_identity.is_identity || !rot_quarter.is_permutation ||
	    !rot_back.is_permutation || !rot_half.is_permutation ||
	    !rot_pivot.is_permutation || rot_general.is_permutation)
		fz_fail("the fixed rotations are not what the harness expects");
	for (k = QR_KERNEL_SCALAR; k < QR_KERNEL_COUNT; k++)
		if (qr_kernel_available((enum qr_kernel)k))
			kernels[nkernels++] = (enum qr_kernel)k;
	/* Selected here, before any module rotates on two threads. */
	if (qr_kernel_select(QR_KERNEL_AUTO) != QR_OK)
		fz_fail("no kernel");
	pad_always = getenv("QR_FUZZ_PAD") != NULL;
	skip_list = getenv("QR_FUZZ_SKIP");
}

int
fz_skip(const char *check)
{
	const char *p = skip_list;
	size_t n = strlen(check);

	while (p != NULL && *p != '\0') {
		size_t len = strcspn(p, ",");

		if (len == n && strncmp(p, check, n) == 0)
			return 1;
		p += len;
		p += *p == ',';
	}
	return 0;
}

/* Makes memory file which hold exactly data[0, size). */
static void
write_file(int which, const uint8_t *data, size_t size)
{
	size_t done = 0;

	if (ftruncate(memfd[which], 0) != 0)
		fz_fail("ftruncate: %s", strerror(errno));
	while (done < size) {
		ssize_t n = pwrite(memfd[which], data + done, size - done,
		    (off_t)done);

		if (n < 0 && errno == EINTR)
			continue;
		if (n <= 0)
			fz_fail("pwrite: %s", strerror(errno));
		done += (size_t)n;
	}
}

/* The statuses a format module may return for some input. */
static void
check_status(const struct fz_format *f, const char *pass, qr_status st,
    const struct qr_job *job)
{
	if (st != QR_OK && st != QR_ERR_PARSE && st != QR_ERR_UNSUPPORTED &&
	    st != QR_ERR_NOMEM)
		fz_fail("%s %s pass: unexpected status %d (%s): %.256s",
		    f->name, pass, (int)st, qr_strerror(st), job->diag.msg);
	if (memchr(job->diag.msg, '\0', sizeof(job->diag.msg)) == NULL)
		fz_fail("%s %s pass: unterminated diagnostic", f->name, pass);
	/* Nothing is lost in measuring or in the identity. */
	if (st == QR_ERR_UNSUPPORTED && f->text_only &&
	    (job->rot == NULL || job->rot->is_identity))
		fz_fail("%s %s pass: unsupported: %s", f->name, pass,
		    job->diag.msg);
}

/*
 * Runs one pass over memory file which, with a reader buffer of cap
 * bytes.  rot NULL is a collecting pass.  If capture is given, the output
 * of a successful pass is copied there and *whole says whether all of it
 * was still in the writer's buffer.
 */
static qr_status
run(const struct fz_format *f, const char *pass, int which, size_t cap,
    const struct qr_rotation *rot, int digits, struct qr_job *job,
    struct fz_bytes *capture, int *whole)
{
	struct qr_reader in;
	struct qr_writer out;
	int err = 0;
	qr_status st;

	memset(job, 0, sizeof(*job));
	job->rot = rot;
	job->digits = digits;
	if (rot == NULL)
		qr_bounds_init(&job->bounds);
	if (qr_reader_open(memfd_path[which], cap, &in, &err) != QR_OK)
		fz_fail("qr_reader_open: %s", strerror(err));
	if (rot == NULL) {
		st = f->process(&in, NULL, job);
		qr_job_free(job);
		qr_reader_close(&in);
		check_status(f, pass, st, job);
		return st;
	}
	if (qr_writer_open_discard(&out) != QR_OK)
		fz_fail("qr_writer_open_discard failed");
	st = f->process(&in, &out, job);
	qr_job_free(job);
	qr_reader_close(&in);
	check_status(f, pass, st, job);
	if (capture != NULL) {
		fz_bytes_reset(capture);
		*whole = st == QR_OK && out.len == out.written;
		if (*whole)
			fz_bytes_put(capture, out.buf, out.len);
	}
	if (st == QR_OK) {
		if (qr_writer_commit(&out) != QR_OK)
			fz_fail("%s %s pass: commit of a discarding writer "
			    "failed", f->name, pass);
	} else {
		qr_writer_abort(&out);
	}
	return st;
}

qr_status
fz_stream_pass(const struct fz_format *f, const char *pass,
    const uint8_t *data, size_t size, const struct qr_rotation *rot,
    int digits, struct qr_job *job, struct fz_bytes *out, int *whole)
{
	write_file(1, data, size);
	return run(f, pass, 1, CAP_SMALL, rot, digits, job, out, whole);
}

/* Bounds of finite positions: empty, or min <= max and all finite. */
static void
check_bounds(const struct fz_format *f, const struct qr_job *job)
{
	int i;

	if (job->bounds.count == 0)
		return;
	for (i = 0; i < 3; i++)
		if (!(job->bounds.min[i] <= job->bounds.max[i]) ||
		    job->bounds.min[i] - job->bounds.min[i] != 0 ||
		    job->bounds.max[i] - job->bounds.max[i] != 0)
			fz_fail("%s collect pass: bounds [%g, %g] on axis %d",
			    f->name, job->bounds.min[i], job->bounds.max[i],
			    i);
}

static size_t
count_newlines(const uint8_t *p, size_t n)
{
	size_t lines = 0, i;

	for (i = 0; i < n; i++)
		lines += p[i] == '\n';
	return lines;
}

/*
 * A rotated output keeps the input's line structure, as every byte but
 * the rotated numbers is copied; a binary PLY body keeps its length.
 */
static void
check_shape(const struct fz_format *f, const char *pass, const uint8_t *in,
    size_t inlen, const struct fz_bytes *out)
{
	if (count_newlines(in, inlen) == count_newlines(out->p, out->len))
		return;
	if (!f->text_only && inlen == out->len)
		return;
	fz_fail("%s %s pass: %zu bytes and %zu lines became %zu bytes and "
	    "%zu lines", f->name, pass, inlen, count_newlines(in, inlen),
	    out->len, count_newlines(out->p, out->len));
}

/* Whether a and b are equal once every '+' is dropped from both. */
static int
equal_but_plus(const struct fz_bytes *a, const struct fz_bytes *b)
{
	size_t i = 0, j = 0;

	for (;;) {
		while (i < a->len && a->p[i] == '+')
			i++;
		while (j < b->len && b->p[j] == '+')
			j++;
		if (i == a->len || j == b->len)
			return i == a->len && j == b->len;
		if (a->p[i++] != b->p[j++])
			return 0;
	}
}

int
fz_same_bytes(const uint8_t *a, size_t alen, const uint8_t *b, size_t blen)
{
	return alen == blen && (alen == 0 || memcmp(a, b, alen) == 0);
}

size_t
fz_first_difference(const uint8_t *a, size_t alen, const uint8_t *b,
    size_t blen)
{
	size_t i;

	for (i = 0; i < alen && i < blen && a[i] == b[i]; i++)
		continue;
	return i;
}

/*
 * The round trip: z +90 then -90 against z 180 twice.  Both end where
 * they started, each value in its own slot; only -0 becomes +0 (alike in
 * both) and a '+' sign is dropped from negated text (ignored here).
 */
static void
round_trip(const struct fz_format *f, const struct fz_bytes *quarter)
{
	static struct fz_bytes half, back, twice;
	struct qr_job job;
	qr_status st;
	int whole;

	st = run(f, "half", 0, CAP_SMALL, &rot_half, 0, &job, &half, &whole);
	if (st != QR_OK || !whole)
		return;
	write_file(1, quarter->p, quarter->len);
	st = run(f, "back", 1, CAP_LARGE, &rot_back, 0, &job, &back, &whole);
	if (st != QR_OK)
		fz_fail("%s: the output of +90 degrees about z cannot be "
		    "turned back: status %d: %s", f->name, (int)st,
		    job.diag.msg);
	if (!whole)
		return;
	write_file(1, half.p, half.len);
	st = run(f, "twice", 1, CAP_SMALL, &rot_half, 0, &job, &twice,
	    &whole);
	if (st != QR_OK)
		fz_fail("%s: the output of 180 degrees about z cannot be "
		    "turned again: status %d: %s", f->name, (int)st,
		    job.diag.msg);
	if (whole && !equal_but_plus(&back, &twice) && !fz_skip("roundtrip"))
		fz_fail("%s: +90 then -90 degrees about z gives %zu bytes, "
		    "180 degrees twice %zu bytes, first difference at byte "
		    "%zu", f->name, back.len, twice.len,
		    fz_first_difference(back.p, back.len, twice.p, twice.len));
}

/*
 * The general rotation on every kernel: one status, the same bytes, and
 * an output that reads back with as many points.
 */
static qr_status
general(const struct fz_format *f, const uint8_t *data, size_t size,
    uint32_t seed, struct qr_job *first)
{
	static struct fz_bytes out[QR_KERNEL_COUNT];
	int whole[QR_KERNEL_COUNT], k, digits;
	struct qr_job job, check;
	qr_status st = QR_OK, st0 = QR_OK;

	/* Shortest (most often), else 1 to 17 significant digits. */
	digits = (seed & 3) != 0 ? 0 : (int)((seed >> 2) % 17) + 1;
	for (k = 0; k < nkernels; k++) {
		/*
		 * Text rotates one vector at a time, which every kernel
		 * leaves to the scalar code: one kernel is enough for OBJ,
		 * and for PLY with nothing to rotate.
		 */
		if (k > 0 && (f->text_only || st0 != QR_OK ||
		    first->points + first->directions == 0))
			break;
		if (qr_kernel_select(kernels[k]) != QR_OK)
			fz_fail("cannot select kernel %s",
			    qr_kernel_name(kernels[k]));
		st = run(f, "general", 0, (k & 1) ? CAP_LARGE : CAP_SMALL,
		    &rot_general, digits, k == 0 ? first : &job, &out[k],
		    &whole[k]);
		if (k == 0) {
			st0 = st;
			continue;
		}
		if (st != st0)
			fz_fail("%s general pass: status %d with kernel %s, "
			    "%d with %s", f->name, (int)st,
			    qr_kernel_name(kernels[k]), (int)st0,
			    qr_kernel_name(kernels[0]));
		if (st == QR_OK && whole[0] && whole[k] &&
		    !fz_same_bytes(out[k].p, out[k].len, out[0].p, out[0].len))
			fz_fail("%s general pass: kernel %s differs from %s "
			    "at byte %zu", f->name, qr_kernel_name(kernels[k]),
			    qr_kernel_name(kernels[0]),
			    fz_first_difference(out[k].p, out[k].len, out[0].p,
			    out[0].len));
	}
	(void)qr_kernel_select(QR_KERNEL_AUTO);
	if (st0 != QR_OK || !whole[0])
		return st0;
	check_shape(f, "general", data, size, &out[0]);
	write_file(1, out[0].p, out[0].len);
	st = run(f, "reread", 1, CAP_SMALL, NULL, 0, &check, NULL, NULL);
	if (fz_skip("reread"))
		return st0;
	if (st != QR_OK)
		fz_fail("%s: the output of the general rotation does not read "
		    "back: status %d: %s", f->name, (int)st, check.diag.msg);
	if (check.bounds.count != first->points)
		fz_fail("%s: the general rotation wrote %llu points, %llu "
		    "read back", f->name, (unsigned long long)first->points,
		    (unsigned long long)check.bounds.count);
	return st0;
}

/*
 * The input padded to straddle the first block: the same status as the
 * input it stands for, through one of the rotations chosen by the seed.
 */
static void
padded(const struct fz_format *f, const uint8_t *data, size_t size,
    uint32_t seed)
{
	static struct fz_pad pad;
	const struct qr_rotation *rots[4] = { NULL, &rot_quarter,
	    &rot_general, &rot_pivot };
	const struct qr_rotation *rot = rots[seed & 3];
	size_t cap = (seed & 4) ? CAP_LARGE : CAP_SMALL;
	struct qr_job big, alone;
	qr_status sb, sa;
	int i;

	fz_bytes_reset(&pad.file);
	pad.same = data;
	pad.same_len = size;
	pad.same_points = 0;
	/* A fresh 32-bit seed for the format's choices. */
	if (!f->pad(data, size, fz_hash((const uint8_t *)&seed, sizeof(seed)),
	    &pad))
		return;
	write_file(1, pad.file.p, pad.file.len);
	sb = run(f, "padded", 1, cap, rot, 0, &big, NULL, NULL);
	write_file(0, pad.same, pad.same_len);
	sa = run(f, "unpadded", 0, cap, rot, 0, &alone, NULL, NULL);
	/*
	 * Where blocks end decides which of a value that cannot be stored
	 * (unsupported) and a malformed record a rotating pass meets first;
	 * src/cli tells them apart with a collecting pass.
	 */
	if (sb != sa && (rot == NULL || sa == QR_OK || sb == QR_OK ||
	    (sa != QR_ERR_UNSUPPORTED && sb != QR_ERR_UNSUPPORTED)))
		fz_fail("%s %s pass: status %d padded to %zu bytes, %d alone "
		    "(%s)", f->name, rot == NULL ? "collect" : "rotating",
		    (int)sb, pad.file.len, (int)sa, sb != QR_OK ?
		    big.diag.msg : alone.diag.msg);
	if (sb != QR_OK || !pad.same_points)
		return;
	if (rot != NULL && big.points != alone.points)
		fz_fail("%s: %llu points padded, %llu alone", f->name,
		    (unsigned long long)big.points,
		    (unsigned long long)alone.points);
	if (rot != NULL)
		return;
	if (big.bounds.count != alone.bounds.count)
		fz_fail("%s: %llu positions measured padded, %llu alone",
		    f->name, (unsigned long long)big.bounds.count,
		    (unsigned long long)alone.bounds.count);
	for (i = 0; i < 3 && big.bounds.count > 0; i++)
		if (big.bounds.min[i] != alone.bounds.min[i] ||
		    big.bounds.max[i] != alone.bounds.max[i])
			fz_fail("%s: bounds on axis %d differ padded", f->name,
			    i);
}

void
fz_stream_one(const struct fz_format *f, const uint8_t *data, size_t size)
{
	static struct fz_bytes identity, quarter;
	struct qr_job collect, same, turned, shifted, moved;
	qr_status sc, si, sq, sp, sg;
	uint32_t seed;
	int whole_i, whole_q, fd_before, fd;

	if (size > FZ_MAX_INPUT)
		return;
	/* The lowest free descriptor now: a leak would take it. */
	fd_before = lowest_free_fd();
	seed = fz_hash(data, size);
	write_file(0, data, size);

	sc = run(f, "collect", 0, CAP_SMALL, NULL, 0, &collect, NULL, NULL);
	if (sc == QR_OK)
		check_bounds(f, &collect);

	si = run(f, "identity", 0, CAP_LARGE, &rot_identity, 0, &same,
	    &identity, &whole_i);
	/*
	 * A collecting pass judges the input as the identity does; it is
	 * the final word where src/cli measures a pivot, so it refuses
	 * malformed input as malformed.  (A rotating pass may stop at a
	 * value it cannot store before it sees the input is malformed:
	 * src/cli then runs a collecting pass to tell.)
	 */
	if ((si == QR_OK) != (sc == QR_OK) || (si == QR_ERR_PARSE &&
	    sc != QR_ERR_PARSE && !fz_skip("collect-status")))
		fz_fail("%s: status %d for the identity, %d collecting (%s)",
		    f->name, (int)si, (int)sc, si != QR_OK ? same.diag.msg :
		    collect.diag.msg);
	if (si == QR_OK && collect.bounds.count != same.points)
		fz_fail("%s: %llu positions measured, %llu rotated", f->name,
		    (unsigned long long)collect.bounds.count,
		    (unsigned long long)same.points);
	if (si == QR_OK && whole_i && !fz_same_bytes(identity.p, identity.len,
	    data, size))
		fz_fail("%s: the identity changed the input (%zu bytes to "
		    "%zu, first difference at byte %zu)", f->name, size,
		    identity.len, fz_first_difference(data, size, identity.p,
		    identity.len));

	sq = run(f, "quarter", 0, CAP_SMALL, &rot_quarter, 0, &turned,
	    &quarter, &whole_q);
	sp = run(f, "pivot", 0, CAP_LARGE, &rot_pivot, 0, &shifted, NULL,
	    NULL);
	sg = general(f, data, size, seed >> 8, &moved);

	/*
	 * OBJ refuses only malformed input and (status 3) rotated values
	 * that overflow a double, which a quarter turn without a pivot
	 * cannot make: so the quarter turn gives collect's status, and the
	 * others collect's or status 3 (src/cli then tells by collecting).
	 */
	if (f->text_only && (sq != sc ||
	    (sp != sc && sp != QR_ERR_UNSUPPORTED) ||
	    (sg != sc && sg != QR_ERR_UNSUPPORTED)))
		fz_fail("%s: statuses differ: collect %d, quarter %d, pivot "
		    "%d, general %d", f->name, (int)sc, (int)sq, (int)sp,
		    (int)sg);
	if (sc == QR_ERR_PARSE && (sq == QR_OK || sp == QR_OK ||
	    sg == QR_OK))
		fz_fail("%s: a rotation accepted what collecting refused (%s)",
		    f->name, collect.diag.msg);
	if (sq == QR_OK && turned.points != collect.bounds.count)
		fz_fail("%s: %llu points turned, %llu measured", f->name,
		    (unsigned long long)turned.points,
		    (unsigned long long)collect.bounds.count);
	if (sq == QR_OK && whole_q) {
		check_shape(f, "quarter", data, size, &quarter);
		if (turned.points + turned.directions > 0)
			round_trip(f, &quarter);
	}
	if ((seed & 7) == 0 || pad_always)
		padded(f, data, size, seed >> 3);

	if ((fd = lowest_free_fd()) != fd_before)
		fz_fail("%s: descriptor %d is free, %d was before: a leak",
		    f->name, fd, fd_before);
}
