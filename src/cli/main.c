/*
 * quatrot: rotate 3D assets by an axis-angle or a quaternion.
 *
 * The entry point: parses the command line, composes the rotation options
 * in the order given, and hands each input to a driver (stream_driver.c,
 * gltf_driver.c, batch.c).  The files of src/cli are the only ones that
 * print or exit; every qr_status ends as a message and an exit status:
 *	0 success, 1 bad input or failed output, 2 usage error,
 *	3 valid input that cannot be handled without losing data.
 */
#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <signal.h>

#include "cli.h"
#include "rotspec.h"


const char *progname = "quatrot";

/* Flushes and closes stdout, so that a failed write is an error. */
static void
close_stdout(void)
{
	if (fflush(stdout) != 0 || ferror(stdout) || fclose(stdout) != 0) {
		say("%s: stdout: %s\n", progname,
		    strerror(errno != 0 ? errno : EIO));
		exit(EXIT_INPUT);
	}
}

/*
 * A signal that ends quatrot removes its temporary files first, then ends
 * it as the signal would have (the exit status shows the signal).
 */
static void
on_termination(int sig)
{
	qr_remove_temporaries();
	signal(sig, SIG_DFL);
	raise(sig);
}

/*
 * Catches the signals that end a process from outside, unless they were
 * ignored when quatrot started (nohup, a shell's background job).  A file
 * size limit (ulimit -f) makes write(2) fail with EFBIG, reported like any
 * other write error, instead of killing quatrot with SIGXFSZ.
 */
static void
handle_signals(void)
{
	static const int ending[] = { SIGHUP, SIGINT, SIGQUIT, SIGTERM };
	struct sigaction sa, old;
	size_t i;

	memset(&sa, 0, sizeof(sa));
	sa.sa_handler = on_termination;
	sigfillset(&sa.sa_mask);
	for (i = 0; i < sizeof(ending) / sizeof(ending[0]); i++)
		if (sigaction(ending[i], NULL, &old) == 0 &&
		    old.sa_handler != SIG_IGN)
			sigaction(ending[i], &sa, NULL);
	signal(SIGXFSZ, SIG_IGN);
	/* A closed pipe is a write error (EPIPE), reported as such. */
	signal(SIGPIPE, SIG_IGN);
}

/*
 * Settles the output format of one file from its output's name (-o, -O,
 * or with -i the input's), which names it without -t; a -t that
 * contradicts the name is a usage error.
 */
void
plan_output(struct request *req)
{
	const char *name = req->in_place ? req->input : req->output;
	enum qr_format named;

	if (name == NULL ||
	    (named = qr_format_of_path(name)) == QR_FORMAT_UNKNOWN)
		return;
	if (req->to != QR_FORMAT_UNKNOWN && req->to != named)
		usage_error("-t %s contradicts the output name '%s'",
		    qr_format_name(req->to), name);
	req->to = named;
}

/*
 * The usage errors of --preview and --preview-size: one picture of one
 * output (so not with several, as -i, -O and --frames write), of the
 * asset turned as a whole (not --mode local), and not over the input or
 * the output.
 */
static void
check_preview(struct request *req, int several, const char *input)
{
	if (req->preview == NULL) {
		if (req->preview_w > 0)
			usage_error("--preview-size sizes the picture of "
			    "--preview, which was not given");
		return;
	}
	if (several)
		usage_error("--preview draws one file: not with -i, -O or "
		    "--frames");
	if (req->mode == QR_GLTF_LOCAL)
		usage_error("--preview draws the asset turned as a whole: not "
		    "with --mode local");
	if ((input != NULL && strcmp(req->preview, input) == 0) ||
	    (req->output != NULL && strcmp(req->preview, req->output) == 0))
		usage_error("--preview %s would overwrite the %s", req->preview,
		    req->output != NULL && strcmp(req->preview,
		    req->output) == 0 ? "output" : "input");
	if (req->preview_w == 0) {
		req->preview_w = 1200;
		req->preview_h = 800;
	}
}

/* What the command line says, as parse_options() reads it. */
struct command {
	struct request	 req;
	struct batch	 batch;
	struct qr_quat	 total;		/* the rotations composed */
	const char	*single_rotate;	/* the only rotation, if it is -r */
	const char	*kernel_name;	/* --kernel */
	int		 print, rotations, frames;
	struct qr_buf	 notes;		/* warnings held until --quiet is
					   known */
};

/*
 * The usage errors of --verify: it reads back a written file (not with
 * -n or standard output) whose numbers are the shortest (not --digits).
 */
static void
check_verify(const struct command *cmd)
{
	const struct request *req = &cmd->req;

	if (!req->verify)
		return;
	if (req->dry_run)
		usage_error("--verify reads the output back, and -n writes "
		    "none");
	if (req->digits > 0)
		usage_error("--verify checks the bounds of shortest numbers: "
		    "not with --digits");
	if (req->output == NULL && !req->in_place && cmd->batch.dir == NULL)
		usage_error("--verify reads the output back: name it with -o, "
		    "-i or -O, not standard output");
	if (req->mode == QR_GLTF_LOCAL)
		usage_error("--verify checks the scene turned as a whole: not "
		    "with --mode local");
}

/*
 * Reads the options into cmd, composing the rotations in the order given
 * (q = qn ... q1), or exits with a usage error; optind is then the first
 * input.
 */
/* Applies option c (not a rotation) to cmd, or exits. */
static void
setting_option(int c, struct command *cmd, char *argv[])
{
	switch (c) {
	case OPT_PRINT:
		cmd->print = 1;
		return;
	case OPT_KERNEL:
		cmd->kernel_name = optarg;
		return;
	case 'p':
		parse_pivot(optarg, &cmd->req);
		return;
	case 'm':
		cmd->req.mode = parse_mode(optarg);
		return;
	case OPT_ALLOW_UNKNOWN:
		cmd->req.allow_unknown = 1;
		return;
	case 'f':
		cmd->req.from = parse_format(optarg, "-f");
		return;
	case 't':
		cmd->req.to = parse_format(optarg, "-t");
		return;
	case 'o':
		cmd->req.output = strcmp(optarg, "-") == 0 ? NULL : optarg;
		return;
	case 'i':
		cmd->req.in_place = 1;
		return;
	case 'O':
		cmd->batch.dir = optarg;
		return;
	case 'j':
		cmd->batch.jobs = parse_whole(optarg, "-j", 1, 1024);
		return;
	case OPT_FAIL_FAST:
		cmd->batch.fail_fast = 1;
		return;
	case OPT_KEEP_GOING:
		cmd->batch.fail_fast = 0;
		return;
	case OPT_DIGITS:
		cmd->req.digits = parse_whole(optarg, "--digits", 1, 17);
		return;
	case OPT_LIMIT:
		limit_option(&cmd->req.limits, optarg);
		return;
	case OPT_FRAMES:
		cmd->frames = parse_whole(optarg, "--frames", 1, 100000);
		return;
	case OPT_SPIN:
		cmd->req.spin = optarg;
		return;
	case OPT_DURATION:
		cmd->req.duration = parse_seconds(optarg, "--duration");
		return;
	case OPT_PREVIEW:
		cmd->req.preview = optarg;
		return;
	case OPT_PREVIEW_SIZE:
		parse_preview_size(optarg, &cmd->req);
		return;
	case OPT_VERIFY:
		cmd->req.verify = 1;
		return;
	case OPT_STRICT:
		cmd->req.strict = 1;
		return;
	case OPT_PLY_FORMAT:
		cmd->req.ply_format = parse_encoding(optarg, "--ply-format");
		return;
	case OPT_STL_FORMAT:
		cmd->req.stl_format = parse_encoding(optarg, "--stl-format");
		if (cmd->req.stl_format == 2)
			usage_error("--stl-format: STL is little-endian; use "
			    "ascii or binary");
		return;
	case 'n':
		cmd->req.dry_run = 1;
		return;
	case 'v':
		cmd->req.verbose = 1;
		return;
	case OPT_QUIET:
		cmd->req.quiet = 1;
		return;
	case 'h':
		usage(stdout);
		close_stdout();
		exit(0);
	case 'V':
		printf("quatrot %s\n", QUATROT_VERSION);
		close_stdout();
		exit(0);
	case ':':
		usage_error("option %s needs an argument",
		    option_word(argv[optind - 1], optopt));
	default:
		if (strncmp(argv[optind - 1], "--", 2) == 0)
			bad_long_option(argv[optind - 1], optopt != 0);
		usage_error("unknown option %s",
		    option_word(argv[optind - 1], optopt));
	}
}

/*
 * Whether option c is a rotation; if so *kind says which, and *name is
 * its name for messages when it is a long option only.
 */
static int
rotation_option(int c, enum qr_rotspec *kind, const char **name)
{
	switch (c) {
	case 'r':
		*kind = QR_SPEC_ROTATE;
		return 1;
	case 'q':
		*kind = QR_SPEC_QUAT;
		return 1;
	case 'e':
		*kind = QR_SPEC_EULER;
		return 1;
	case OPT_QUAT_XYZW:
		*kind = QR_SPEC_QUAT_XYZW;
		*name = "--quat-xyzw";
		return 1;
	case OPT_ALIGN:
		*kind = QR_SPEC_ALIGN;
		*name = "--align";
		return 1;
	case OPT_MATRIX:
		*kind = QR_SPEC_MATRIX;
		*name = "--matrix";
		return 1;
	default:
		return 0;
	}
}

static void
parse_options(int argc, char *argv[], struct command *cmd)
{
	struct qr_quat step;
	struct qr_diag why;
	char prefix[512], note[512], option[3] = "-?";
	int c;

	opterr = 0;
	while ((c = getopt_long(argc, argv, ":r:q:e:p:m:f:t:o:O:j:inhVv",
	    long_options, NULL)) != -1) {
		enum qr_rotspec kind;
		const char *name = option;

		if (!rotation_option(c, &kind, &name)) {
			setting_option(c, cmd, argv);
			continue;
		}
		option[1] = (char)c;
		if (qr_rotspec_parse_noting(kind, optarg, &step, &why, note,
		    sizeof(note)) != QR_OK)
			usage_error("option %s: %s", name, why.msg);
		/* Warnings wait until --quiet can have been seen. */
		if (note[0] != '\0') {
			snprintf(prefix, sizeof(prefix), "%s: warning: option "
			    "%s: ", progname, name);
			qr_buf_put(&cmd->notes, prefix, strlen(prefix));
			qr_buf_put(&cmd->notes, note, strlen(note));
			qr_buf_put(&cmd->notes, "\n", 1);
		}
		/* The first rotation given is applied first: q = qn ... q1. */
		cmd->total = qr_quat_mul(step, cmd->total);
		cmd->single_rotate = cmd->rotations == 0 && c == 'r' ? optarg :
		    NULL;
		cmd->rotations++;
	}
}

/* The usage errors of options that cannot go together, or exits. */
static void
check_combinations(struct command *cmd, int argc, char *argv[])
{
	if (cmd->rotations == 0 && cmd->req.spin == NULL)
		usage_error("no rotation given (use -r, -q, --quat-xyzw, -e, "
		    "--align or --matrix)");
	if (cmd->req.output != NULL && cmd->batch.dir != NULL)
		usage_error("-O and -o cannot be used together");
	if (cmd->req.in_place && cmd->batch.dir != NULL)
		usage_error("-O and -i cannot be used together");
	if (cmd->req.in_place && cmd->req.output != NULL)
		usage_error("-i and -o cannot be used together");
	if (cmd->frames > 0 && cmd->req.spin != NULL)
		usage_error("--frames and --spin cannot be used together");
	if (cmd->req.duration > 0 && cmd->req.spin == NULL)
		usage_error("--duration is the length of a --spin, and none "
		    "was given");
	if (cmd->frames > 0 && (cmd->req.in_place || cmd->batch.dir != NULL))
		usage_error("--frames writes its own files: not with %s",
		    cmd->req.in_place ? "-i" : "-O");
	check_preview(&cmd->req, cmd->frames > 0 || cmd->req.in_place ||
	    cmd->batch.dir != NULL,
	    optind < argc ? argv[optind] : NULL);
	check_verify(cmd);
}

int
main(int argc, char *argv[])
{
	struct command cmd;
	struct qr_rotation rot;
	const char *env;

	memset(&cmd, 0, sizeof(cmd));
	cmd.total = qr_quat_identity();
	limits_from_environment(&cmd.req.limits);
	cmd.req.ply_format = cmd.req.stl_format = -1;
	handle_signals();
	parse_options(argc, argv, &cmd);
	if (!cmd.req.quiet && cmd.notes.len > 0)
		fwrite(cmd.notes.data, 1, cmd.notes.len, stderr);
	qr_buf_free(&cmd.notes);
	if ((env = getenv("QUATROT_KERNEL")) != NULL && *env != '\0' &&
	    cmd.kernel_name == NULL)
		select_kernel(env, "QUATROT_KERNEL");
	if (cmd.kernel_name != NULL)
		select_kernel(cmd.kernel_name, "option --kernel");

	if (qr_rotation_init(cmd.total, NULL, &rot) != QR_OK)
		usage_error("the composed rotation is degenerate");
	if (cmd.print) {
		if (optind < argc)
			usage_error("--print reads no input, but '%s' was "
			    "given", argv[optind]);
		print_rotation(&rot);
		close_stdout();
		return 0;
	}
	check_combinations(&cmd, argc, argv);
	if (cmd.req.in_place || cmd.batch.dir != NULL)
		return run_batch(&cmd.batch, &cmd.req, cmd.total, argv + optind,
		    (size_t)(argc - optind));
	if (optind + 1 < argc)
		usage_error("more than one input given: '%s' and '%s' (use -i "
		    "to rewrite each in place, or -O DIR to write them into "
		    "DIR)", argv[optind], argv[optind + 1]);
	if (optind < argc && strcmp(argv[optind], "-") != 0)
		cmd.req.input = argv[optind];
	if (cmd.frames > 0) {
		if (cmd.req.output == NULL ||
		    !frames_pattern_check(cmd.req.output))
			usage_error("--frames needs -o naming each frame with "
			    "one %%d (such as -o turn-%%03d.obj)");
		if (cmd.req.input == NULL)
			usage_error("--frames reads its input once for each "
			    "frame: give a file, not standard input");
		return run_frames(&cmd.req, cmd.total, cmd.single_rotate,
		    (unsigned long)cmd.frames);
	}
	plan_output(&cmd.req);
	return rotate_asset(&cmd.req, cmd.total);
}
