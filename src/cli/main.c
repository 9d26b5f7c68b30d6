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

#define QUATROT_VERSION	"0.1.0"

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
	if (req->mode != NULL && strcmp(req->mode, "local") == 0)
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

int
main(int argc, char *argv[])
{
	struct qr_quat total = qr_quat_identity(), step;
	struct qr_rotation rot;
	struct request req;
	struct batch batch;
	const char *kernel_name = NULL, *env;
	char why[512], note[512], option[3] = "-?";
	struct qr_buf notes = { NULL, 0, 0, 0 };
	const char *single_rotate = NULL;
	int c, print = 0, rotations = 0, frames = 0;

	memset(&req, 0, sizeof(req));
	memset(&batch, 0, sizeof(batch));
	limits_from_environment(&req.limits);
	handle_signals();
	opterr = 0;
	while ((c = getopt_long(argc, argv, ":r:q:e:p:m:f:t:o:O:j:inhVv",
	    long_options, NULL)) != -1) {
		enum qr_rotspec kind;
		const char *name = option;

		switch (c) {
		case 'r':
			kind = QR_SPEC_ROTATE;
			break;
		case 'q':
			kind = QR_SPEC_QUAT;
			break;
		case 'e':
			kind = QR_SPEC_EULER;
			break;
		case OPT_QUAT_XYZW:
			kind = QR_SPEC_QUAT_XYZW;
			name = "--quat-xyzw";
			break;
		case OPT_ALIGN:
			kind = QR_SPEC_ALIGN;
			name = "--align";
			break;
		case OPT_MATRIX:
			kind = QR_SPEC_MATRIX;
			name = "--matrix";
			break;
		case OPT_PRINT:
			print = 1;
			continue;
		case OPT_KERNEL:
			kernel_name = optarg;
			continue;
		case 'p':
			parse_pivot(optarg, &req);
			continue;
		case 'm':
			if (strcmp(optarg, "bake") != 0 &&
			    strcmp(optarg, "root") != 0 &&
			    strcmp(optarg, "local") != 0)
				usage_error("option -m: unknown mode '%s' (use "
				    "bake, root or local)", optarg);
			req.mode = optarg;
			continue;
		case OPT_ALLOW_UNKNOWN:
			req.allow_unknown = 1;
			continue;
		case 'f':
			req.from = parse_format(optarg, "-f");
			continue;
		case 't':
			req.to = parse_format(optarg, "-t");
			continue;
		case 'o':
			req.output = strcmp(optarg, "-") == 0 ? NULL : optarg;
			continue;
		case 'i':
			req.in_place = 1;
			continue;
		case 'O':
			batch.dir = optarg;
			continue;
		case 'j':
			batch.jobs = parse_whole(optarg, "-j", 1, 1024);
			continue;
		case OPT_FAIL_FAST:
			batch.fail_fast = 1;
			continue;
		case OPT_KEEP_GOING:
			batch.fail_fast = 0;
			continue;
		case OPT_DIGITS:
			req.digits = parse_whole(optarg, "--digits", 1, 17);
			continue;
		case OPT_LIMIT:
			limit_option(&req.limits, optarg);
			continue;
		case OPT_FRAMES:
			frames = parse_whole(optarg, "--frames", 1, 100000);
			continue;
		case OPT_SPIN:
			req.spin = optarg;
			continue;
		case OPT_DURATION:
			req.duration = parse_seconds(optarg, "--duration");
			continue;
		case OPT_PREVIEW:
			req.preview = optarg;
			continue;
		case OPT_PREVIEW_SIZE:
			parse_preview_size(optarg, &req);
			continue;
		case 'n':
			req.dry_run = 1;
			continue;
		case 'v':
			req.verbose = 1;
			continue;
		case OPT_QUIET:
			req.quiet = 1;
			continue;
		case 'h':
			usage(stdout);
			close_stdout();
			return 0;
		case 'V':
			printf("quatrot %s\n", QUATROT_VERSION);
			close_stdout();
			return 0;
		case ':':
			usage_error("option %s needs an argument",
			    option_word(argv[optind - 1], optopt));
		default:
			if (strncmp(argv[optind - 1], "--", 2) == 0)
				bad_long_option(argv[optind - 1], optopt != 0);
			usage_error("unknown option %s",
			    option_word(argv[optind - 1], optopt));
		}
		option[1] = (char)c;
		if (qr_rotspec_parse_noting(kind, optarg, &step, why,
		    sizeof(why), note, sizeof(note)) != QR_OK)
			usage_error("option %s: %s", name, why);
		/* Warnings wait until --quiet can have been seen. */
		if (note[0] != '\0') {
			snprintf(why, sizeof(why), "%s: warning: option %s: ",
			    progname, name);
			qr_buf_put(&notes, why, strlen(why));
			qr_buf_put(&notes, note, strlen(note));
			qr_buf_put(&notes, "\n", 1);
		}
		/* The first rotation given is applied first: q = qn ... q1. */
		total = qr_quat_mul(step, total);
		single_rotate = rotations == 0 && c == 'r' ? optarg : NULL;
		rotations++;
	}

	if (!req.quiet && notes.len > 0)
		fwrite(notes.data, 1, notes.len, stderr);
	qr_buf_free(&notes);
	if ((env = getenv("QUATROT_KERNEL")) != NULL && *env != '\0' &&
	    kernel_name == NULL)
		select_kernel(env, "QUATROT_KERNEL");
	if (kernel_name != NULL)
		select_kernel(kernel_name, "option --kernel");

	if (qr_rotation_init(total, NULL, &rot) != QR_OK)
		usage_error("the composed rotation is degenerate");

	if (print) {
		if (optind < argc)
			usage_error("--print reads no input, but '%s' was "
			    "given", argv[optind]);
		print_rotation(&rot);
		close_stdout();
		return 0;
	}
	if (rotations == 0 && req.spin == NULL)
		usage_error("no rotation given (use -r, -q, --quat-xyzw, -e, "
		    "--align or --matrix)");
	if (req.output != NULL && batch.dir != NULL)
		usage_error("-O and -o cannot be used together");
	if (req.in_place && batch.dir != NULL)
		usage_error("-O and -i cannot be used together");
	if (req.in_place && req.output != NULL)
		usage_error("-i and -o cannot be used together");
	if (frames > 0 && req.spin != NULL)
		usage_error("--frames and --spin cannot be used together");
	if (req.duration > 0 && req.spin == NULL)
		usage_error("--duration is the length of a --spin, and none "
		    "was given");
	if (frames > 0 && (req.in_place || batch.dir != NULL))
		usage_error("--frames writes its own files: not with %s",
		    req.in_place ? "-i" : "-O");
	check_preview(&req, frames > 0 || req.in_place || batch.dir != NULL,
	    optind < argc ? argv[optind] : NULL);
	if (req.in_place || batch.dir != NULL)
		return run_batch(&batch, &req, total, argv + optind,
		    (size_t)(argc - optind));
	if (optind + 1 < argc)
		usage_error("more than one input given: '%s' and '%s' (use -i "
		    "to rewrite each in place, or -O DIR to write them into "
		    "DIR)", argv[optind], argv[optind + 1]);
	if (optind < argc && strcmp(argv[optind], "-") != 0)
		req.input = argv[optind];
	if (frames > 0) {
		if (req.output == NULL || !frames_pattern_check(req.output))
			usage_error("--frames needs -o naming each frame with "
			    "one %%d (such as -o turn-%%03d.obj)");
		if (req.input == NULL)
			usage_error("--frames reads its input once for each "
			    "frame: give a file, not standard input");
		return run_frames(&req, total, single_rotate,
		    (unsigned long)frames);
	}
	plan_output(&req);
	return rotate_asset(&req, total);
}
