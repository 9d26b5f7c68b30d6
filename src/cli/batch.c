/*
 * quatrot: several inputs (-i, -O) rotated on several threads.
 */
#include <errno.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <pthread.h>
#include <signal.h>
#include <sys/stat.h>

#include "cli.h"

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
int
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
	claims_begin(b->dir != NULL);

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
