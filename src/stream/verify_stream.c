/*
 * --verify for OBJ and PLY; see verify_stream.h.
 */
#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <sys/mman.h>
#include <sys/stat.h>

#include "verify_stream.h"

/*
 * Vectors of the input waiting for the output's: batches in a ring, so
 * that the two threads meet once a batch, not once a vector.
 */
#define BATCH		512
#define BATCHES		8

struct batch {
	size_t		 n;
	struct qr_tapped v[BATCH];
};

/*
 * BATCHES + 2 batches change hands by pointer: the one the input's
 * thread fills, those waiting in the ring, the one the output's thread
 * drains, and the free ones.
 */
struct queue {
	pthread_mutex_t	 lock;
	pthread_cond_t	 changed;
	struct batch	 pool[BATCHES + 2];
	struct batch	*ring[BATCHES];
	size_t		 head, count;
	struct batch	*free[BATCHES + 2];
	size_t		 nfree;
	int		 input_done;	/* no more will come */
	int		 output_done;	/* no more are wanted */
	struct batch	*fill;		/* the input's thread's own */
	struct batch	*drain;		/* the output's thread's own, or NULL */
	size_t		 at;		/* the next of drain */
};

/* A file's bytes, mapped. */
struct mapped {
	const unsigned char *p;
	void		*map;
	size_t		 size;
};

/* The up to two vectors of one record, in each file. */
#define RECORD_MAX	2

struct pairing {
	struct queue	*q;
	struct qr_verify *v;
	struct mapped	 in, out;
	/* The record being gathered: its vectors in both files. */
	struct qr_tapped rec_in[RECORD_MAX], rec_out[RECORD_MAX];
	int		 rec_count;
	/* Where the bytes not yet compared start, in both files. */
	uint64_t	 in_at, out_at;
	int		 missing;	/* the output has more vectors */
};

/* The input's collecting pass, on its own thread. */
struct producer {
	struct queue	*q;
	enum qr_format	 f;
	const char	*path;
	const struct qr_limits *limits;
	qr_status	 status;
	struct qr_diag	 diag;
};

static qr_status
collect(enum qr_format f, const char *path, const struct qr_limits *limits,
    const struct qr_tap *tap_template, struct qr_diag *diag)
{
	struct qr_reader in;
	struct qr_tap tap = *tap_template;
	struct qr_job job;
	qr_status st;
	int err = 0;

	memset(&job, 0, sizeof(job));
	if ((st = qr_reader_open(path, 1u << 20, &in, &err)) != QR_OK)
		return qr_diag_set(diag, st, 0, "%s", strerror(err));
	tap.in = &in;
	job.limits = limits;
	job.tap = &tap;
	qr_bounds_init(&job.bounds);
	st = f == QR_FORMAT_OBJ ? qr_obj_process(&in, NULL, &job) :
	    qr_ply_process(&in, NULL, &job);
	if (st != QR_OK)
		*diag = job.diag;
	qr_job_free(&job);
	qr_reader_close(&in);
	return st;
}

/* Makes the batches free, one of them the input's to fill. */
static void
queue_init(struct queue *q)
{
	size_t i;

	for (i = 0; i < BATCHES + 2; i++)
		q->free[i] = &q->pool[i];
	q->nfree = BATCHES + 1;
	q->fill = &q->pool[BATCHES + 1];
	q->fill->n = 0;
}

/* Hands the filled batch over (dropped once no more are wanted). */
static void
send(struct queue *q)
{
	pthread_mutex_lock(&q->lock);
	while ((q->count == BATCHES || q->nfree == 0) && !q->output_done)
		pthread_cond_wait(&q->changed, &q->lock);
	if (!q->output_done) {
		q->ring[(q->head + q->count) % BATCHES] = q->fill;
		q->count++;
		q->fill = q->free[--q->nfree];
		pthread_cond_broadcast(&q->changed);
	}
	pthread_mutex_unlock(&q->lock);
	q->fill->n = 0;
}

static void
push(void *ctx, const struct qr_tapped *t)
{
	struct queue *q = ctx;

	q->fill->v[q->fill->n++] = *t;
	if (q->fill->n == BATCH)
		send(q);
}

/* The next vector of the input; NULL when there is none. */
static const struct qr_tapped *
pop(struct queue *q)
{
	while (q->drain == NULL || q->at == q->drain->n) {
		pthread_mutex_lock(&q->lock);
		if (q->drain != NULL) {
			q->free[q->nfree++] = q->drain;
			q->drain = NULL;
			pthread_cond_broadcast(&q->changed);
		}
		while (q->count == 0 && !q->input_done)
			pthread_cond_wait(&q->changed, &q->lock);
		if (q->count > 0) {
			q->drain = q->ring[q->head];
			q->head = (q->head + 1) % BATCHES;
			q->count--;
		}
		pthread_mutex_unlock(&q->lock);
		q->at = 0;
		if (q->drain == NULL)
			return NULL;
	}
	return &q->drain->v[q->at++];
}

static void *
produce(void *arg)
{
	struct producer *pr = arg;
	struct qr_tap tap = { push, pr->q, NULL };

	pr->status = collect(pr->f, pr->path, pr->limits, &tap, &pr->diag);
	if (pr->q->fill->n > 0)
		send(pr->q);
	pthread_mutex_lock(&pr->q->lock);
	pr->q->input_done = 1;
	pthread_cond_broadcast(&pr->q->changed);
	pthread_mutex_unlock(&pr->q->lock);
	return NULL;
}

/*
 * Compares the bytes from *at up to offset in file a with those from *bt
 * up to b_offset in file b, then moves both past their values.
 */
static int
same_gap(const struct mapped *a, uint64_t *at, uint64_t offset,
    uint32_t length, const struct mapped *b, uint64_t *bt, uint64_t b_offset,
    uint32_t b_length)
{
	int same = offset >= *at && b_offset >= *bt &&
	    offset - *at == b_offset - *bt && offset + length <= a->size &&
	    b_offset + b_length <= b->size &&
	    memcmp(a->p + *at, b->p + *bt, (size_t)(offset - *at)) == 0;

	*at = offset + length;
	*bt = b_offset + b_length;
	return same;
}

/* The components of the record's vectors in file order. */
static size_t
spans(const struct qr_tapped *rec, int count, uint64_t off[], uint32_t len[])
{
	size_t n = 0, i, j;

	for (i = 0; i < (size_t)count; i++)
		for (j = 0; j < 3; j++, n++) {
			size_t k = n;

			/* Insertion by offset: six at most. */
			while (k > 0 && off[k - 1] > rec[i].offset[j]) {
				off[k] = off[k - 1];
				len[k] = len[k - 1];
				k--;
			}
			off[k] = rec[i].offset[j];
			len[k] = rec[i].length[j];
		}
	return n;
}

/* Compares the bytes around the gathered record's values, and ends it. */
static void
flush_record(struct pairing *pa)
{
	uint64_t in_off[3 * RECORD_MAX], out_off[3 * RECORD_MAX];
	uint32_t in_len[3 * RECORD_MAX], out_len[3 * RECORD_MAX];
	size_t n, k;

	if (pa->rec_count == 0)
		return;
	n = spans(pa->rec_in, pa->rec_count, in_off, in_len);
	spans(pa->rec_out, pa->rec_count, out_off, out_len);
	for (k = 0; k < n; k++) {
		uint64_t was = pa->out_at;

		if (!same_gap(&pa->in, &pa->in_at, in_off[k], in_len[k],
		    &pa->out, &pa->out_at, out_off[k], out_len[k]))
			qr_verify_changed(pa->v, "output bytes %llu to %llu "
			    "differ from the input's", (unsigned long long)was,
			    (unsigned long long)out_off[k]);
	}
	pa->rec_count = 0;
}

static enum qr_storage
storage(enum qr_tap_type t)
{
	return t == QR_TAP_F32 ? QR_STORE_F32 : t == QR_TAP_F64 ?
	    QR_STORE_F64 : QR_STORE_INTEGER;
}

/* The output's tap: pairs each vector with the input's. */
static void
pair(void *ctx, const struct qr_tapped *out)
{
	struct pairing *pa = ctx;
	const struct qr_tapped *next;
	struct qr_tapped in;
	enum qr_storage type[3];
	double a[3], b[3];
	int i;

	if (pa->missing || (next = pop(pa->q)) == NULL) {
		if (!pa->missing)
			qr_verify_changed(pa->v, "output byte %llu: a vector "
			    "the input does not have",
			    (unsigned long long)out->offset[0]);
		pa->missing = 1;
		return;
	}
	in = *next;
	if (pa->rec_count > 0 && (in.record != pa->rec_in[0].record) !=
	    (out->record != pa->rec_out[0].record))
		qr_verify_changed(pa->v, "output byte %llu: the vectors are "
		    "grouped otherwise than in the input",
		    (unsigned long long)out->offset[0]);
	if (pa->rec_count == RECORD_MAX ||
	    (pa->rec_count > 0 && in.record != pa->rec_in[0].record))
		flush_record(pa);
	pa->rec_in[pa->rec_count] = in;
	pa->rec_out[pa->rec_count++] = *out;
	if (in.kind != out->kind) {
		qr_verify_changed(pa->v, "output byte %llu: a %s where the "
		    "input has a %s", (unsigned long long)out->offset[0],
		    out->kind == QR_POINTS ? "position" : "normal",
		    in.kind == QR_POINTS ? "position" : "normal");
		return;
	}
	for (i = 0; i < 3; i++) {
		type[i] = storage(in.type[i]);
		if (in.type[i] != out->type[i] && in.type[i] != QR_TAP_F64)
			qr_verify_changed(pa->v, "output byte %llu: %c is "
			    "stored otherwise than in the input",
			    (unsigned long long)out->offset[0], "xyz"[i]);
		a[i] = type[i] == QR_STORE_F32 ? (double)in.value_f32[i] :
		    in.value[i];
		b[i] = type[i] == QR_STORE_F32 ? (double)out->value_f32[i] :
		    out->value[i];
	}
	qr_verify_vector(pa->v, in.kind, type, a, b, "output byte",
	    out->offset[0]);
}

static int
map_file(const char *path, struct mapped *m, int *err)
{
	struct stat st;
	int fd = open(path, O_RDONLY | O_CLOEXEC);
	void *p;

	m->p = NULL;
	m->map = NULL;
	m->size = 0;
	if (fd < 0 || fstat(fd, &st) != 0) {
		*err = errno;
		if (fd >= 0)
			close(fd);
		return 0;
	}
	m->size = (size_t)st.st_size;
	if (m->size > 0) {
		p = mmap(NULL, m->size, PROT_READ, MAP_PRIVATE, fd, 0);
		if (p == MAP_FAILED) {
			*err = errno;
			close(fd);
			return 0;
		}
		m->map = p;
		m->p = p;
	}
	close(fd);
	return 1;
}

static void
unmap_file(struct mapped *m)
{
	if (m->map != NULL)
		munmap(m->map, m->size);
}

/* Runs the two passes, the input's on a thread, and pairs them. */
static qr_status
compare(struct pairing *pa, struct producer *pr, const char *output,
    struct qr_diag *diag)
{
	struct qr_tap tap = { pair, pa, NULL };
	const struct qr_tapped *extra;
	struct qr_diag out_diag;
	sigset_t all, saved;
	pthread_t thread;
	qr_status st;
	int started;

	/* The helper thread takes no signal (as in obj.c). */
	sigfillset(&all);
	pthread_sigmask(SIG_BLOCK, &all, &saved);
	started = pthread_create(&thread, NULL, produce, pr) == 0;
	pthread_sigmask(SIG_SETMASK, &saved, NULL);
	if (!started)
		return qr_diag_set(diag, QR_ERR_NOMEM, 0, "no thread for the "
		    "input");
	memset(&out_diag, 0, sizeof(out_diag));
	st = collect(pr->f, output, pr->limits, &tap, &out_diag);
	/* What the output lacks: the input's remaining vectors. */
	if (st == QR_OK && !pa->missing && (extra = pop(pa->q)) != NULL)
		qr_verify_changed(pa->v, "the output ends before the input's "
		    "vector at byte %llu", (unsigned long long)
		    extra->offset[0]);
	pthread_mutex_lock(&pa->q->lock);
	pa->q->output_done = 1;
	pthread_cond_broadcast(&pa->q->changed);
	pthread_mutex_unlock(&pa->q->lock);
	pthread_join(thread, NULL);
	if (pr->status != QR_OK) {
		*diag = pr->diag;
		return pr->status;
	}
	if (st == QR_ERR_IO || st == QR_ERR_NOMEM) {
		*diag = out_diag;
		return st;
	}
	if (st != QR_OK) {
		qr_verify_changed(pa->v, "the output cannot be read again: "
		    "%s", out_diag.msg);
		return QR_OK;
	}
	flush_record(pa);
	if (!pa->missing && (pa->in.size - pa->in_at != pa->out.size -
	    pa->out_at || memcmp(pa->in.p + pa->in_at, pa->out.p + pa->out_at,
	    (size_t)(pa->in.size - pa->in_at)) != 0))
		qr_verify_changed(pa->v, "output bytes from %llu on differ "
		    "from the input's", (unsigned long long)pa->out_at);
	return QR_OK;
}

qr_status
qr_verify_stream(enum qr_format f, const char *input, const char *output,
    const struct qr_limits *limits, struct qr_verify *v,
    struct qr_diag *diag)
{
	struct queue *q = calloc(1, sizeof(*q));
	struct pairing pa;
	struct producer pr;
	qr_status st;
	int err = 0;

	if (q == NULL)
		return qr_diag_set(diag, QR_ERR_NOMEM, 0, "out of memory");
	memset(&pa, 0, sizeof(pa));
	if (!map_file(input, &pa.in, &err) ||
	    !map_file(output, &pa.out, &err)) {
		unmap_file(&pa.in);
		free(q);
		return qr_diag_set(diag, QR_ERR_IO, 0, "%s", strerror(err));
	}
	pthread_mutex_init(&q->lock, NULL);
	pthread_cond_init(&q->changed, NULL);
	queue_init(q);
	pa.q = q;
	pa.v = v;
	memset(&pr, 0, sizeof(pr));
	pr.q = q;
	pr.f = f;
	pr.path = input;
	pr.limits = limits;
	st = compare(&pa, &pr, output, diag);
	pthread_cond_destroy(&q->changed);
	pthread_mutex_destroy(&q->lock);
	unmap_file(&pa.in);
	unmap_file(&pa.out);
	free(q);
	return st;
}
