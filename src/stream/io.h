/*
 * File input and output for the stream edits: a buffered reader over a
 * file or standard input, and a buffered writer whose output appears only
 * when it is committed.
 *
 * A writer to a named file writes a temporary file in the same folder and
 * renames it over the target on commit, so a failure never leaves a
 * partial or clobbered file, also when the target is the input.  A writer
 * to standard output cannot be undone; if standard output is a regular
 * file, abort truncates it back to where quatrot started writing.
 * Errors are returned as QR_ERR_IO with errno kept in the object.
 */
#ifndef QUATROT_IO_H
#define QUATROT_IO_H

#include <stddef.h>
#include <stdint.h>
#include <sys/types.h>

#include "quatrot/status.h"

struct qr_reader {
	int		 fd;
	int		 owns_fd;
	char		*buf;
	size_t		 cap;
	size_t		 start;		/* first unconsumed byte */
	size_t		 end;		/* one past the last byte read */
	uint64_t	 offset;	/* input offset of buf[0] */
	int		 eof;
	int		 error;		/* errno of a failed read, or 0 */
};

/*
 * Opens path ("-" or NULL: standard input) for reading with a buffer of
 * at least cap bytes.  QR_ERR_IO with *err set on failure.
 */
qr_status	qr_reader_open(const char *path, size_t cap, struct qr_reader *r,
		    int *err);
/*
 * Makes at least want bytes available from r->start (fewer only at end of
 * input), moving unconsumed bytes to the front and growing the buffer if
 * want exceeds it.  Returns the bytes available; QR_ERR_IO in *status on
 * a read error.
 */
size_t		qr_reader_fill(struct qr_reader *r, size_t want,
		    qr_status *status);
/*
 * Grows r's buffer to hold n bytes at once, for a caller that will read
 * that much (a file of that size read whole); huge pages are asked for a
 * large one.  QR_ERR_NOMEM leaves r as it was.
 */
qr_status	qr_reader_expect(struct qr_reader *r, size_t n);
/*
 * Makes a second pass possible: input that cannot seek (a pipe) is copied
 * to a temporary file (in TMPDIR), read from then on, starting again at
 * its first byte.  It must be called before any byte was consumed beyond
 * the first buffer, so before the first pass; a file that can seek is
 * left as it is.
 */
qr_status	qr_reader_spool(struct qr_reader *r);
/*
 * Starts the input again from its first byte, for a second pass.  A pipe
 * is first spooled as above, which works only while its first buffer
 * holds everything read.
 */
qr_status	qr_reader_rewind(struct qr_reader *r);
void		qr_reader_close(struct qr_reader *r);

struct qr_writer {
	int		 fd;
	char		*buf;
	size_t		 cap;
	size_t		 len;
	int		 error;		/* errno of the first failure, or 0 */
	char		*tmp_path;	/* temporary file, NULL for stdout */
	char		*final_path;	/* renamed to on commit */
	off_t		 stdout_start;	/* -1 if stdout is not a regular file */
	uint64_t	 written;	/* bytes accepted so far */
	int		 discard;	/* a dry run: nothing is written */
	int		 owns_fd;	/* a device opened by name */
	struct qr_writer *next_live;	/* see qr_remove_temporaries() */
};

/*
 * Checks, before any input is read, that a writer to path could be
 * opened: the file is not a folder or read-only (see qr_writer_open), and
 * when it does not exist, its folder exists and is a folder.  QR_ERR_IO
 * with *err set (EISDIR, EACCES, ENOENT, ENOTDIR, ...) if not.
 */
qr_status	qr_output_check(const char *path, int *err);
/*
 * Opens a writer to path, or to standard output when path is NULL.
 * QR_ERR_IO with *err set if the temporary file cannot be created, or if
 * path is a read-only file (EACCES): one that this user may not write,
 * or, for the superuser, one with no write permission bit.  A file that
 * is replaced keeps its mode, and its owner and group when the superuser
 * replaces it; a hard link to it becomes a file of its own.
 */
qr_status	qr_writer_open(const char *path, struct qr_writer *w, int *err);
/* Opens a writer that accepts everything and writes nothing. */
qr_status	qr_writer_open_discard(struct qr_writer *w);
/* Appends len bytes; failures are kept and reported by commit. */
void		qr_writer_put(struct qr_writer *w, const void *data, size_t len);
/*
 * Flushes, closes and renames the output into place.  QR_ERR_IO with
 * w->error set on any failure, in which case the writer is aborted.
 */
qr_status	qr_writer_commit(struct qr_writer *w);
/* Discards the output: removes the temporary file, or truncates stdout. */
void		qr_writer_abort(struct qr_writer *w);
/*
 * Removes every temporary file of a writer not yet committed or aborted.
 * Async-signal-safe: for a handler of a signal that ends the process,
 * after which no writer opens or commits (they wait for the process to
 * end).  A writer's memory must stay where it is while its file exists
 * (the list of them is kept in the writers).  Writers may be used on
 * several threads at once, one writer per thread.
 */
void		qr_remove_temporaries(void);
/*
 * Reads what writers need of the process once (the umask, which reading
 * sets for a moment): call it before starting threads that open writers.
 */
void		qr_io_prepare(void);

/*
 * Copies the file src to dst atomically (a temporary file beside dst,
 * renamed), making dst's missing parent folders.  QR_ERR_IO with *err set
 * on failure, in which case dst is untouched.
 */
qr_status	qr_copy_file(const char *src, const char *dst, int *err);
/* Whether the files a and b can be read and hold the same bytes. */
int		qr_same_content(const char *a, const char *b);

/*
 * A growable block of output in memory, for work split across threads
 * and written in order afterwards.  On allocation failure the buffer
 * keeps failed set and drops what follows.
 */
struct qr_buf {
	char	*data;
	size_t	 len;
	size_t	 cap;
	int	 failed;
};

void	qr_buf_put(struct qr_buf *b, const void *data, size_t len);
/*
 * Makes room for n more bytes and returns where they go (NULL on failure);
 * the caller writes at most n and adds what it wrote to b->len.
 */
char	*qr_buf_reserve(struct qr_buf *b, size_t n);
void	qr_buf_free(struct qr_buf *b);

#endif /* !QUATROT_IO_H */
