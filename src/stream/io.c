/* Buffered input and atomic output; see io.h. */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/mman.h>
#include <unistd.h>

#include "io.h"

/* The writer's buffer: large writes amortize the system calls. */
#define WRITE_BUFFER	(1u << 20)

qr_status
qr_reader_open(const char *path, size_t cap, struct qr_reader *r, int *err)
{
	memset(r, 0, sizeof(*r));
	if (path == NULL || strcmp(path, "-") == 0) {
		r->fd = STDIN_FILENO;
	} else {
		r->fd = open(path, O_RDONLY | O_CLOEXEC);
		if (r->fd < 0) {
			*err = errno;
			return QR_ERR_IO;
		}
		r->owns_fd = 1;
	}
	r->buf = malloc(cap);
	if (r->buf == NULL) {
		qr_reader_close(r);
		*err = ENOMEM;
		return QR_ERR_NOMEM;
	}
	r->cap = cap;
	return QR_OK;
}

/*
 * Asks for transparent huge pages for the whole 2 MiB pages of a large
 * buffer: a file read whole (a GLB) otherwise takes a page fault every
 * 4 KiB (36862 of them for 150 MB, against 762).  Only advice: a kernel
 * that does not follow it faults as before.  A buffer grown by doubling
 * is not advised: moved by realloc, its huge pages faulted more than
 * small ones.
 */
static void
advise_huge(void *p, size_t n)
{
#ifdef MADV_HUGEPAGE
	const uintptr_t huge = (uintptr_t)2 << 20;
	uintptr_t lo = ((uintptr_t)p + huge - 1) & ~(huge - 1);
	uintptr_t hi = ((uintptr_t)p + n) & ~(huge - 1);

	if (n >= ((size_t)8 << 20) && hi > lo)
		(void)madvise((void *)lo, hi - lo, MADV_HUGEPAGE);
#else
	(void)p;
	(void)n;
#endif
}

qr_status
qr_reader_expect(struct qr_reader *r, size_t n)
{
	char *grown;

	if (n <= r->cap)
		return QR_OK;
	if ((grown = realloc(r->buf, n)) == NULL)
		return QR_ERR_NOMEM;
	r->buf = grown;
	r->cap = n;
	advise_huge(r->buf, r->cap);
	return QR_OK;
}

size_t
qr_reader_fill(struct qr_reader *r, size_t want, qr_status *status)
{
	*status = QR_OK;
	if (r->end - r->start >= want || r->eof)
		return r->end - r->start;
	if (r->start > 0) {
		memmove(r->buf, r->buf + r->start, r->end - r->start);
		r->offset += r->start;
		r->end -= r->start;
		r->start = 0;
	}
	if (want > r->cap) {
		size_t cap = r->cap;
		char *grown;

		while (cap < want)
			cap *= 2;
		grown = realloc(r->buf, cap);
		if (grown == NULL) {
			*status = QR_ERR_NOMEM;
			return r->end - r->start;
		}
		r->buf = grown;
		r->cap = cap;
	}
	while (r->end < want && !r->eof) {
		ssize_t n = read(r->fd, r->buf + r->end, r->cap - r->end);

		if (n < 0) {
			if (errno == EINTR)
				continue;
			r->error = errno;
			*status = QR_ERR_IO;
			break;
		}
		if (n == 0)
			r->eof = 1;
		r->end += (size_t)n;
	}
	return r->end - r->start;
}

/* Copies the rest of a pipe, and what was buffered of it, to a file. */
static qr_status
spool(struct qr_reader *r)
{
	const char *dir = getenv("TMPDIR");
	char *path;
	int fd;
	qr_status st;

	if (dir == NULL || *dir == '\0')
		dir = "/tmp";
	path = malloc(strlen(dir) + sizeof("/quatrot-stdin.XXXXXX"));
	if (path == NULL)
		return QR_ERR_NOMEM;
	strcpy(path, dir);
	strcat(path, "/quatrot-stdin.XXXXXX");
	fd = mkstemp(path);
	if (fd < 0) {
		r->error = errno;
		free(path);
		return QR_ERR_IO;
	}
	/* Nameless from the start: nothing is left behind, whatever ends
	 * the process. */
	unlink(path);
	free(path);
	for (;;) {
		size_t have = r->end - r->start;
		const char *p = r->buf + r->start;

		while (have > 0) {
			ssize_t n = write(fd, p, have);

			if (n < 0 && errno == EINTR)
				continue;
			if (n < 0) {
				r->error = errno;
				close(fd);
				return QR_ERR_IO;
			}
			p += n;
			have -= (size_t)n;
		}
		r->start = r->end;
		if (r->eof)
			break;
		qr_reader_fill(r, r->cap, &st);
		if (st != QR_OK) {
			close(fd);
			return st;
		}
	}
	if (r->owns_fd)
		close(r->fd);
	r->fd = fd;
	r->owns_fd = 1;
	return QR_OK;
}

qr_status
qr_reader_spool(struct qr_reader *r)
{
	qr_status st;

	if (lseek(r->fd, 0, SEEK_CUR) >= 0)
		return QR_OK;
	if (errno != ESPIPE) {
		r->error = errno;
		return QR_ERR_IO;
	}
	/* What was read must all be still in the buffer. */
	if (r->offset != 0) {
		r->error = ESPIPE;
		return QR_ERR_IO;
	}
	r->start = 0;
	if ((st = spool(r)) != QR_OK)
		return st;
	return qr_reader_rewind(r);
}

qr_status
qr_reader_rewind(struct qr_reader *r)
{
	if (lseek(r->fd, 0, SEEK_SET) < 0) {
		if (errno != ESPIPE) {
			r->error = errno;
			return QR_ERR_IO;
		}
		return qr_reader_spool(r);
	}
	r->start = r->end = 0;
	r->offset = 0;
	r->eof = 0;
	return QR_OK;
}

void
qr_reader_close(struct qr_reader *r)
{
	if (r->owns_fd && r->fd >= 0)
		close(r->fd);
	free(r->buf);
	memset(r, 0, sizeof(*r));
	r->fd = -1;
}

/*
 * The temporary files that exist now, for qr_remove_temporaries() to
 * find from a signal handler.  Threads of a batch change it, so it is
 * guarded by a spin lock that a thread takes only with every signal
 * blocked: a handler that takes it runs on a thread that does not hold
 * it, and waits only for another thread's few instructions.  The handler
 * keeps it, so no temporary file is made or renamed after it looked.
 */
static struct qr_writer *live_temporaries;
static atomic_flag list_lock = ATOMIC_FLAG_INIT;

static void
lock_list(sigset_t *saved)
{
	sigset_t all;

	sigfillset(&all);
	pthread_sigmask(SIG_BLOCK, &all, saved);
	while (atomic_flag_test_and_set_explicit(&list_lock,
	    memory_order_acquire))
		;
}

static void
unlock_list(const sigset_t *saved)
{
	atomic_flag_clear_explicit(&list_lock, memory_order_release);
	pthread_sigmask(SIG_SETMASK, saved, NULL);
}

static void
forget_temporary(struct qr_writer *w)
{
	struct qr_writer **p;
	sigset_t saved;

	lock_list(&saved);
	for (p = &live_temporaries; *p != NULL; p = &(*p)->next_live)
		if (*p == w) {
			*p = w->next_live;
			break;
		}
	unlock_list(&saved);
}

void
qr_remove_temporaries(void)
{
	struct qr_writer *w;

	while (atomic_flag_test_and_set_explicit(&list_lock,
	    memory_order_acquire))
		;
	for (w = live_temporaries; w != NULL; w = w->next_live)
		unlink(w->tmp_path);
}

/*
 * The process's file mode creation mask, read once: umask(2) can only be
 * read by setting it, which must not happen while other threads create
 * files.
 */
static pthread_once_t mask_once = PTHREAD_ONCE_INIT;
static mode_t creation_mask;

static void
read_mask(void)
{
	creation_mask = umask(0);
	umask(creation_mask);
}

void
qr_io_prepare(void)
{
	pthread_once(&mask_once, read_mask);
}

/*
 * Whether the existing regular file path, of status st, may be replaced:
 * 0, or the errno that refuses it.  A file is read-only, as for cp(1),
 * when access(2) says this user may not write it, and for the superuser,
 * whom permissions do not stop, when no one has a write permission bit.
 */
static int
replaceable(const char *path, const struct stat *st)
{
	if (faccessat(AT_FDCWD, path, W_OK, AT_EACCESS) != 0)
		return errno;
	if (geteuid() == 0 && (st->st_mode & (S_IWUSR | S_IWGRP | S_IWOTH)) ==
	    0)
		return EACCES;
	return 0;
}

qr_status
qr_output_check(const char *path, int *err)
{
	const char *slash = strrchr(path, '/');
	struct stat st;
	char *folder;
	int e = 0;

	if (stat(path, &st) == 0) {
		if (S_ISDIR(st.st_mode))
			e = EISDIR;
		else if (S_ISREG(st.st_mode))
			e = replaceable(path, &st);
	} else if (errno != ENOENT) {
		e = errno;
	} else if (slash != NULL) {
		/* A missing file: its folder must exist, and be one. */
		if ((folder = strdup(path)) == NULL) {
			*err = ENOMEM;
			return QR_ERR_NOMEM;
		}
		folder[slash == path ? 1 : slash - path] = '\0';
		if (stat(folder, &st) != 0)
			e = errno;
		else if (!S_ISDIR(st.st_mode))
			e = ENOTDIR;
		free(folder);
	}
	if (e != 0) {
		*err = e;
		return QR_ERR_IO;
	}
	return QR_OK;
}

/*
 * Creates the temporary file beside path: ".NAME.quatrot-XXXXXX" in the
 * same folder, so that rename(2) replaces the target atomically.  It takes
 * the mode of the file it will replace, and its owner and group when
 * quatrot runs as the superuser (else the group if it can), or it gets
 * 0666 less the umask.  A read-only file is refused (EACCES).
 */
static qr_status
open_temporary(struct qr_writer *w, const char *path, int *err)
{
	const char *slash = strrchr(path, '/');
	size_t dirlen = slash == NULL ? 0 : (size_t)(slash - path) + 1;
	struct stat st;
	mode_t mode;
	sigset_t saved;
	char *real;
	int replacing = 0;

	/* Writing through a symbolic link replaces what it points to. */
	real = realpath(path, NULL);
	if (real != NULL) {
		path = real;
		slash = strrchr(path, '/');
		dirlen = slash == NULL ? 0 : (size_t)(slash - path) + 1;
	}
	w->final_path = strdup(path);
	w->tmp_path = malloc(strlen(path) + sizeof("/..quatrot-XXXXXX"));
	if (w->final_path == NULL || w->tmp_path == NULL) {
		free(real);
		*err = ENOMEM;
		return QR_ERR_NOMEM;
	}
	memcpy(w->tmp_path, path, dirlen);
	sprintf(w->tmp_path + dirlen, ".%s.quatrot-XXXXXX", path + dirlen);
	free(real);
	if (stat(w->final_path, &st) == 0) {
		if (S_ISDIR(st.st_mode)) {
			*err = EISDIR;
			return QR_ERR_IO;
		}
		if ((*err = replaceable(w->final_path, &st)) != 0)
			return QR_ERR_IO;
		mode = st.st_mode & 07777;
		replacing = 1;
	} else {
		qr_io_prepare();
		mode = 0666 & ~creation_mask;
	}
	lock_list(&saved);
	w->fd = mkstemp(w->tmp_path);
	if (w->fd >= 0) {
		w->next_live = live_temporaries;
		live_temporaries = w;
	}
	unlock_list(&saved);
	if (w->fd < 0) {
		*err = errno;
		free(w->tmp_path);
		w->tmp_path = NULL;
		return QR_ERR_IO;
	}
	/* The owner first: chown(2) may clear the set-ID bits of the mode. */
	if (replacing && fchown(w->fd, geteuid() == 0 ? st.st_uid : (uid_t)-1,
	    st.st_gid) != 0 && geteuid() == 0) {
		*err = errno;
		return QR_ERR_IO;
	}
	if (fchmod(w->fd, mode) != 0) {
		*err = errno;
		return QR_ERR_IO;
	}
	return QR_OK;
}

qr_status
qr_writer_open(const char *path, struct qr_writer *w, int *err)
{
	struct stat st;
	qr_status status;

	memset(w, 0, sizeof(*w));
	w->fd = -1;
	w->stdout_start = -1;
	w->buf = malloc(WRITE_BUFFER);
	if (w->buf == NULL) {
		*err = ENOMEM;
		return QR_ERR_NOMEM;
	}
	w->cap = WRITE_BUFFER;
	if (path == NULL) {
		w->fd = STDOUT_FILENO;
		/* Appending (>>) writes at the end, whatever the offset. */
		if (fstat(w->fd, &st) == 0 && S_ISREG(st.st_mode))
			w->stdout_start = fcntl(w->fd, F_GETFL) & O_APPEND ?
			    st.st_size : lseek(w->fd, 0, SEEK_CUR);
		return QR_OK;
	}
	/*
	 * A device or a pipe (/dev/null, /dev/stdout) is written as it is:
	 * renaming a file over it would replace the device.
	 */
	if (stat(path, &st) == 0 && !S_ISREG(st.st_mode) &&
	    !S_ISDIR(st.st_mode)) {
		w->fd = open(path, O_WRONLY | O_CLOEXEC);
		if (w->fd < 0) {
			*err = errno;
			qr_writer_abort(w);
			return QR_ERR_IO;
		}
		w->owns_fd = 1;
		return QR_OK;
	}
	status = open_temporary(w, path, err);
	if (status != QR_OK)
		qr_writer_abort(w);
	return status;
}

qr_status
qr_writer_open_discard(struct qr_writer *w)
{
	int err;
	qr_status st = qr_writer_open(NULL, w, &err);

	w->fd = -1;
	w->stdout_start = -1;
	w->discard = 1;
	return st;
}

/* Writes all of p[0, len) unless an error is already kept or happens. */
static void
write_all(struct qr_writer *w, const char *p, size_t len)
{
	if (w->discard)
		return;
	while (len > 0 && w->error == 0) {
		ssize_t n = write(w->fd, p, len);

		if (n < 0) {
			if (errno != EINTR)
				w->error = errno;
			continue;
		}
		p += n;
		len -= (size_t)n;
	}
}

static void
flush(struct qr_writer *w)
{
	write_all(w, w->buf, w->len);
	w->len = 0;
}

void
qr_writer_put(struct qr_writer *w, const void *data, size_t len)
{
	w->written += len;
	if (w->len + len > w->cap) {
		flush(w);
		/* Large blocks go out directly, without a copy. */
		if (len >= w->cap) {
			write_all(w, data, len);
			return;
		}
	}
	memcpy(w->buf + w->len, data, len);
	w->len += len;
}

qr_status
qr_writer_commit(struct qr_writer *w)
{
	flush(w);
	if (w->owns_fd) {
		if (close(w->fd) != 0 && w->error == 0)
			w->error = errno;
		w->fd = -1;
	}
	if (w->tmp_path != NULL) {
		if (w->error == 0 && close(w->fd) != 0)
			w->error = errno;
		else if (w->error != 0)
			close(w->fd);
		w->fd = -1;
		if (w->error == 0 && rename(w->tmp_path, w->final_path) != 0)
			w->error = errno;
		if (w->error == 0) {
			forget_temporary(w);
			free(w->tmp_path);
			w->tmp_path = NULL;
		}
	}
	if (w->error != 0) {
		int saved = w->error;

		qr_writer_abort(w);
		w->error = saved;
		return QR_ERR_IO;
	}
	free(w->buf);
	free(w->final_path);
	w->buf = NULL;
	w->final_path = NULL;
	return QR_OK;
}

void
qr_writer_abort(struct qr_writer *w)
{
	if (w->tmp_path != NULL) {
		if (w->fd >= 0)
			close(w->fd);
		unlink(w->tmp_path);
		forget_temporary(w);
		free(w->tmp_path);
		w->tmp_path = NULL;
	} else if (w->owns_fd && w->fd >= 0) {
		close(w->fd);
	} else if (w->fd == STDOUT_FILENO && w->stdout_start >= 0) {
		/* Leave no partial output in a file the shell opened. */
		if (ftruncate(w->fd, w->stdout_start) != 0)
			w->error = w->error != 0 ? w->error : errno;
	}
	w->fd = -1;
	free(w->buf);
	free(w->final_path);
	w->buf = NULL;
	w->final_path = NULL;
}

char *
qr_buf_reserve(struct qr_buf *b, size_t n)
{
	if (b->failed)
		return NULL;
	if (b->len + n > b->cap) {
		size_t cap = b->cap < 4096 ? 4096 : b->cap;
		char *grown;

		while (cap < b->len + n)
			cap *= 2;
		grown = realloc(b->data, cap);
		if (grown == NULL) {
			b->failed = 1;
			return NULL;
		}
		b->data = grown;
		b->cap = cap;
	}
	return b->data + b->len;
}

void
qr_buf_put(struct qr_buf *b, const void *data, size_t len)
{
	char *p;

	if (len == 0)	/* data may then be NULL, which memcpy forbids */
		return;
	if ((p = qr_buf_reserve(b, len)) != NULL) {
		memcpy(p, data, len);
		b->len += len;
	}
}

void
qr_buf_free(struct qr_buf *b)
{
	free(b->data);
	memset(b, 0, sizeof(*b));
}

/* Makes the folders above path that do not exist yet. */
static int
make_parents(const char *path)
{
	char *copy = strdup(path), *p;

	if (copy == NULL)
		return ENOMEM;
	for (p = copy + 1; (p = strchr(p, '/')) != NULL; p++) {
		*p = '\0';
		if (mkdir(copy, 0777) != 0 && errno != EEXIST) {
			int e = errno;

			free(copy);
			return e;
		}
		*p = '/';
	}
	free(copy);
	return 0;
}

qr_status
qr_copy_file(const char *src, const char *dst, int *err)
{
	struct qr_reader in;
	struct qr_writer out;
	qr_status st;
	size_t have;

	if ((*err = make_parents(dst)) != 0)
		return QR_ERR_IO;
	if ((st = qr_reader_open(src, 1u << 20, &in, err)) != QR_OK)
		return st;
	if ((st = qr_writer_open(dst, &out, err)) != QR_OK) {
		qr_reader_close(&in);
		return st;
	}
	while ((have = qr_reader_fill(&in, 1u << 20, &st)) > 0 && st == QR_OK) {
		qr_writer_put(&out, in.buf + in.start, have);
		in.start += have;
	}
	if (st != QR_OK) {
		*err = in.error;
		qr_writer_abort(&out);
		qr_reader_close(&in);
		return QR_ERR_IO;
	}
	qr_reader_close(&in);
	if ((st = qr_writer_commit(&out)) != QR_OK)
		*err = out.error;
	return st;
}

int
qr_same_content(const char *a, const char *b)
{
	struct qr_reader x, y;
	size_t nx, ny;
	qr_status sx, sy;
	int err, same = 0;

	if (qr_reader_open(a, 1u << 16, &x, &err) != QR_OK)
		return 0;
	if (qr_reader_open(b, 1u << 16, &y, &err) != QR_OK) {
		qr_reader_close(&x);
		return 0;
	}
	for (;;) {
		nx = qr_reader_fill(&x, 1u << 16, &sx);
		ny = qr_reader_fill(&y, 1u << 16, &sy);
		if (sx != QR_OK || sy != QR_OK || nx != ny ||
		    memcmp(x.buf + x.start, y.buf + y.start, nx) != 0)
			break;
		if (nx == 0) {
			same = 1;
			break;
		}
		x.start += nx;
		y.start += ny;
	}
	qr_reader_close(&x);
	qr_reader_close(&y);
	return same;
}
