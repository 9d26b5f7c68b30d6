/*
 * What the files of the command-line program share.  Only these files
 * print or exit: the library under them returns a status and a
 * diagnostic, and they turn it into a message and an exit status.
 */
#ifndef QUATROT_CLI_H
#define QUATROT_CLI_H

#include <getopt.h>
#include <stdarg.h>
#include <stdatomic.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "detect.h"
#include "format.h"
#include "quatrot/geometry.h"
#include "io.h"
#include "quatrot/gltf.h"
#include "quatrot/gltf_rotate.h"
#include "quatrot/limits.h"
#include "quatrot/quat.h"
#include "quatrot/verify.h"
#include "quatrot/gltf_geometry.h"

#define EXIT_INPUT	1
#define EXIT_USAGE	2
#define EXIT_LOSSY	3

/*
 * A message being built, written to stderr with one write(2) when it is
 * whole, so that the messages of files rotated side by side never mix
 * within a line.  What does not fit is cut.
 */
struct line {
	char	text[4096];
	size_t	len;
};

/* What the command line asked for, beyond the rotation. */
struct request {
	const char	*input;		/* path, or NULL for stdin */
	const char	*output;	/* path, or NULL for stdout */
	enum qr_format	 from, to;
	int		 in_place, dry_run, verbose, digits;
	int		 allow_unknown;
	enum { PIVOT_ORIGIN, PIVOT_POINT, PIVOT_CENTER, PIVOT_CENTROID } pivot;
	struct qr_vec3	 pivot_point;
	enum qr_gltf_mode mode;		/* -m; bake (0) when not given */
	int		 quiet;
	int		 own_buffers;	/* changed buffers named after -o */
	const char	*spin;		/* --spin AXIS:ANGLE, or NULL */
	double		 duration;	/* --duration, or 0 for 4 s */
	struct qr_limits limits;	/* defaults, QUATROT_MAX_*, --limit */
	const char	*preview;	/* --preview FILE.png, or NULL */
	int		 preview_w, preview_h;	/* --preview-size */
	int		 verify;	/* --verify */
	int		 strict;	/* --strict: a conversion's loss is exit 3 */
	int		 ply_format;	/* --ply-format: 0 ascii, 1 binary, 2
					   big-endian, -1 not given */
	int		 stl_format;	/* --stl-format: 0 ascii, 1 binary, -1 */
};

/* The version that -V prints and that written files name. */
#define QUATROT_VERSION	"0.1.0"

/* The program's name in messages. */
extern const char *progname;

enum long_only {
	OPT_QUAT_XYZW = 256,
	OPT_ALIGN,
	OPT_MATRIX,
	OPT_PRINT,
	OPT_KERNEL,
	OPT_ALLOW_UNKNOWN,
	OPT_DIGITS,
	OPT_QUIET,
	OPT_FAIL_FAST,
	OPT_KEEP_GOING,
	OPT_LIMIT,
	OPT_FRAMES,
	OPT_SPIN,
	OPT_DURATION,
	OPT_PREVIEW,
	OPT_PREVIEW_SIZE,
	OPT_VERIFY,
	OPT_STRICT,
	OPT_PLY_FORMAT,
	OPT_STL_FORMAT
};

/* The long options, for getopt_long and for suggestions. */
extern const struct option long_options[];

/* A batch: several inputs, rewritten in place (-i) or written into -O DIR. */
struct batch {
	const char	*dir;		/* -O, or NULL */
	int		 jobs;		/* -j, or 0 for the online cores */
	int		 fail_fast;
	struct qr_quat	 total;
	struct request	*files;		/* one request per input */
	char		**outputs;	/* the -O paths they write, malloc'd */
	int		*status;	/* each file's exit status, -1: not run */
	size_t		 count;
	atomic_size_t	 next;		/* the next file to start */
	atomic_int	 stop;		/* --fail-fast saw a failure */
};

/* main.c */
void		plan_output(struct request *req);

/* options.c */
void		usage(FILE *f);
const char *	option_word(const char *arg, int letter);
void		bad_long_option(const char *arg, int known);
void		select_kernel(const char *name, const char *source);
void		parse_pivot(const char *arg, struct request *req);
enum qr_format	parse_format(const char *arg, const char *option);
/* ascii 0, binary (little-endian) 1, binary_big_endian 2, or exits. */
int		parse_encoding(const char *arg, const char *option);
int		parse_whole(const char *arg, const char *option, int lo,
		    int hi);
/* -m's argument as a mode, or exits; and a mode's name. */
enum qr_gltf_mode parse_mode(const char *arg);
const char *	mode_name(enum qr_gltf_mode mode);
/* The argument of option: seconds, above 0 and at most 10^6, or exits. */
double		parse_seconds(const char *arg, const char *option);
void		limits_from_environment(struct qr_limits *limits);
void		limit_option(struct qr_limits *limits, const char *arg);
void		parse_preview_size(const char *arg, struct request *req);

/* messages.c */
void		line_add(struct line *l, const char *fmt, ...)
		    __attribute__((format(printf, 2, 3)));
void		line_send(struct line *l);
void		say(const char *fmt, ...)
		    __attribute__((format(printf, 1, 2)));
int		usage_status(const char *fmt, ...)
		    __attribute__((format(printf, 1, 2)));
void		usage_error(const char *fmt, ...)
		    __attribute__((format(printf, 1, 2), noreturn));
const char *	input_name(const struct request *req);
void		line_escaped(struct line *l, const char *text, size_t n);
void		input_message(const struct request *req, const char *where,
		    const char *text, size_t n);
int		report_diag(const struct request *req, qr_status st,
		    const struct qr_diag *d);
int		report(const struct request *req, qr_status st,
		    const struct qr_job *job, const struct qr_reader *in);
void		print_lines(const struct request *req, const char *prefix,
		    const char *w, size_t len);
void		print_warning_lines(const struct request *req, const char *w,
		    size_t len);
void		print_warnings(const struct request *req,
		    const struct qr_job *job);
double		seconds_now(void);
int		report_gltf(const struct request *req, qr_status st,
		    const struct qr_diag *diag);
const char *	plural(size_t n);

/* print.c */
void		print_rotation(const struct qr_rotation *rot);
/* The first line --print writes, "quaternion W X Y Z", without newline. */
void		quaternion_line(const struct qr_rotation *rot, char *buf,
		    size_t size);

/* stream_driver.c */
qr_status	process(enum qr_format f, struct qr_reader *in,
		    struct qr_writer *out, struct qr_job *job);
int		rotate_asset(struct request *req, struct qr_quat total);
/*
 * The pivot at the centre or the centroid of bounds b, into req (nothing
 * for another pivot, or without positions).
 */
void		pivot_from_bounds(struct request *req,
		    const struct qr_bounds *b);
/*
 * Converts the input open as in, of format from, to req->to while
 * rotating it; closes in.  Returns the exit status.
 */
int		convert_asset(struct request *req, struct qr_quat total,
		    enum qr_format from, struct qr_reader *in);
/*
 * Reads the whole input into in (*have bytes), within the limit input.
 * Returns an exit status (the reader then closed), or 0.
 */
int		read_whole(const struct request *req, struct qr_reader *in,
		    size_t *have);

/* gltf_driver.c */
int		rotate_gltf(struct request *req, struct qr_quat total,
		    enum qr_format from, struct qr_reader *in);

/* resources.c */
char *		folder_of(const char *path);
char *		output_folder(const char *target);
char *		path_in(const char *out_dir, const char *rel);
/* The output's file name without folder and extension, malloc'd. */
char *		output_stem(const char *target);
int		other_folder(const char *in_dir, const char *out_dir);
int		claim(const char *path, const char *source, int copied);
void		drop_claims(void);
int		copy_beside(const char *src, const char *out_dir,
		    const char *rel, int keep, char **dst);
int		copy_resources(const struct request *req,
		    const struct qr_gltf *g,
		    const struct qr_gltf_output *result, const char *in_dir,
		    const char *out_dir);
void		claims_begin(int on);

/* materials.c */
void		copy_materials(const struct request *req,
		    const struct qr_buf *libs, const char *in_dir,
		    const char *out_dir);

/* frames.c */
/*
 * Whether pattern holds exactly one %d (with an optional 0 flag and
 * width, such as %03d) and no other conversion but %%.
 */
int		frames_pattern_check(const char *pattern);
/*
 * Writes frames k = 0 ... n-1 of the rotation, each named by the pattern
 * req->output; single_rotate is the argument of the only rotation given
 * when it was -r (its angle then split as written), else NULL (the
 * shortest way, total^(k/n)).  Stops at the first frame that fails and
 * returns its exit status.
 */
int		run_frames(const struct request *req, struct qr_quat total,
		    const char *single_rotate, unsigned long n);

/* preview.c */
/*
 * Draws geo before and after rot as req->preview asks and writes the PNG
 * into *png, opened for it and left for preview_commit() (or
 * qr_writer_abort()); returns 0, or the exit status of a failure, png
 * then closed.
 */
int		preview_open(const struct request *req,
		    const struct qr_geometry *geo, const struct qr_rotation *rot,
		    struct qr_writer *png);
/* Renames the preview into place; returns the exit status. */
int		preview_commit(const struct request *req,
		    const struct qr_geometry *geo, struct qr_writer *png);

/* batch.c */
/* verify.c */
/*
 * The output of an OBJ or PLY input of format f, at output, read back and
 * compared with the input, open as input_fd: prints the certificate line
 * and returns the exit status (1 if the check failed; the output stays).
 */
int		verify_stream_output(const struct request *req,
		    enum qr_format f, int input_fd, const char *output,
		    const struct qr_rotation *rot);
/* What --verify keeps of a glTF input before it is rotated in place. */
struct gltf_snapshot {
	struct qr_gltf_points	*points;	/* the placed vertices */
	struct qr_gltf_digest	*data;		/* what no rotation changes */
};
qr_status	gltf_snapshot_take(const struct qr_gltf *g,
		    struct gltf_snapshot *snap, struct qr_diag *diag);
void		gltf_snapshot_free(struct gltf_snapshot *snap);
/*
 * The glTF written to output (its buffers in out_dir) loaded afresh, and
 * compared with before, the input's: its default scene in world space,
 * each vertex turned by rot, and the data no rotation changes.  Prints
 * the line and returns the exit status.
 */
int		verify_gltf_output(const struct request *req,
		    const struct gltf_snapshot *before, const char *output,
		    const char *out_dir, const struct qr_rotation *rot);
/*
 * Prints what v found for output (scope saying over what, others what
 * else was found the same) and returns the exit status.
 */
int		verify_report(const struct request *req, const char *output,
		    const struct qr_verify *v, const char *scope,
		    const char *others);

/* batch.c */
int		run_batch(struct batch *b, const struct request *req,
		    struct qr_quat total, char **inputs, size_t n);

#endif /* !QUATROT_CLI_H */
