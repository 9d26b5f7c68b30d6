/*
 * quatrot: the option table, usage text, option arguments and limits.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "parse.h"

const struct option long_options[] = {
	{ "rotate",	required_argument,	NULL, 'r' },
	{ "quat",	required_argument,	NULL, 'q' },
	{ "quat-xyzw",	required_argument,	NULL, OPT_QUAT_XYZW },
	{ "euler",	required_argument,	NULL, 'e' },
	{ "align",	required_argument,	NULL, OPT_ALIGN },
	{ "matrix",	required_argument,	NULL, OPT_MATRIX },
	{ "print",	no_argument,		NULL, OPT_PRINT },
	{ "kernel",	required_argument,	NULL, OPT_KERNEL },
	{ "pivot",	required_argument,	NULL, 'p' },
	{ "mode",	required_argument,	NULL, 'm' },
	{ "allow-unknown", no_argument,		NULL, OPT_ALLOW_UNKNOWN },
	{ "from",	required_argument,	NULL, 'f' },
	{ "to",		required_argument,	NULL, 't' },
	{ "output",	required_argument,	NULL, 'o' },
	{ "in-place",	no_argument,		NULL, 'i' },
	{ "output-dir",	required_argument,	NULL, 'O' },
	{ "jobs",	required_argument,	NULL, 'j' },
	{ "fail-fast",	no_argument,		NULL, OPT_FAIL_FAST },
	{ "keep-going",	no_argument,		NULL, OPT_KEEP_GOING },
	{ "limit",	required_argument,	NULL, OPT_LIMIT },
	{ "frames",	required_argument,	NULL, OPT_FRAMES },
	{ "spin",	required_argument,	NULL, OPT_SPIN },
	{ "duration",	required_argument,	NULL, OPT_DURATION },
	{ "preview",	required_argument,	NULL, OPT_PREVIEW },
	{ "preview-size", required_argument,	NULL, OPT_PREVIEW_SIZE },
	{ "verify",	no_argument,		NULL, OPT_VERIFY },
	{ "strict",	no_argument,		NULL, OPT_STRICT },
	{ "ply-format",	required_argument,	NULL, OPT_PLY_FORMAT },
	{ "stl-format",	required_argument,	NULL, OPT_STL_FORMAT },
	{ "digits",	required_argument,	NULL, OPT_DIGITS },
	{ "dry-run",	no_argument,		NULL, 'n' },
	{ "verbose",	no_argument,		NULL, 'v' },
	{ "quiet",	no_argument,		NULL, OPT_QUIET },
	{ "help",	no_argument,		NULL, 'h' },
	{ "version",	no_argument,		NULL, 'V' },
	{ NULL,		0,			NULL, 0 }
};

void
usage(FILE *f)
{
	fprintf(f,
	    "usage: quatrot [-hnVv] [-f format] [-m mode] [-o output] [-p pivot]\n"
	    "               [-t format] [--allow-unknown] [--digits n]\n"
	    "               [--duration seconds] [--kernel name]\n"
	    "               [--limit name=value] [--quiet] [--spin axis:angle]\n"
	    "               [--preview file.png [--preview-size WxH]] [--verify]\n"
	    "               [--strict] [--ply-format encoding]\n"
	    "               [--stl-format encoding] rotation ... [input]\n"
	    "       quatrot -i [options] [-j n] [--fail-fast | --keep-going]\n"
	    "               rotation ... input ...\n"
	    "       quatrot -O dir [options] [-j n] [--fail-fast | --keep-going]\n"
	    "               rotation ... input ...\n"
	    "       quatrot --frames n -o pattern [options] rotation ... input\n"
	    "       quatrot --print rotation ...\n"
	    "rotations, applied in the order given:\n"
	    "  -r, --rotate AXIS:ANGLE   AXIS x, y, z, -x, -y, -z or X,Y,Z;"
	    " ANGLE in deg (default), rad or turn\n"
	    "  -q, --quat W,X,Y,Z        quaternion, scalar first\n"
	    "      --quat-xyzw X,Y,Z,W   quaternion, scalar last\n"
	    "  -e, --euler SEQ:A,B,C     Euler angles; xyz extrinsic, XYZ"
	    " intrinsic\n"
	    "      --align FROM:TO       shortest arc taking FROM onto TO\n"
	    "      --matrix R00,...,R22  3x3 rotation matrix, row-major\n"
	    "input and output (input - or none: standard input):\n"
	    "  -o, --output FILE         write FILE (default: standard output)\n"
	    "  -i, --in-place            rewrite each input file\n"
	    "  -O, --output-dir DIR      write each input into DIR under its"
	    " own name\n"
	    "  -j, --jobs N              rotate N files at a time (default:"
	    " the cores)\n"
	    "      --fail-fast           start no file after one failed\n"
	    "      --keep-going          rotate every file whatever fails"
	    " (default)\n"
	    "  -f, --from FORMAT         obj, ply, off, stl, gltf or glb"
	    " (default: from the name, then the content)\n"
	    "  -t, --to FORMAT           output format (default: from the -o"
	    " name, else the input's)\n"
	    "      --strict              a conversion that loses data exits 3"
	    "\n"
	    "      --ply-format ENC      ascii, binary or binary_big_endian\n"
	    "      --stl-format ENC      ascii or binary\n"
	    "  -p, --pivot PIVOT         origin (default), center, centroid or"
	    " X,Y,Z\n"
	    "  -m, --mode MODE           glTF: bake (default), root or local\n"
	    "      --spin AXIS:ANGLE     glTF: add an animation turning the"
	    " scene by ANGLE\n"
	    "      --duration SECONDS    how long the --spin takes (default:"
	    " 4)\n"
	    "      --allow-unknown       glTF: rotate despite unknown required"
	    " extensions\n"
	    "      --digits N            significant digits of rotated numbers"
	    " in text (default: shortest)\n"
	    "      --limit NAME=VALUE    raise or lower a limit (see the man"
	    " page's LIMITS)\n"
	    "      --frames N            N files turned 0/N to (N-1)/N of the"
	    " way (-o f-%%03d.obj)\n"
	    "      --preview FILE.png    draw the asset before and after (front,"
	    " side, top)\n"
	    "      --preview-size WxH    the picture's size (default:"
	    " 1200x800)\n"
	    "      --verify              read the output back and check every"
	    " value and byte\n"
	    "  -n, --dry-run             read, rotate and check; write"
	    " nothing but --preview\n"
	    "  -v, --verbose             report what was done on standard"
	    " error\n"
	    "      --quiet               report errors only\n"
	    "      --print               print the composed rotation and exit\n"
	    "      --kernel NAME         auto, scalar, sse2, avx2 or avx512\n"
	    "  -h, --help                show this help\n"
	    "  -V, --version             show the version\n");
}

/*
 * The option getopt_long stopped at, for a message: the long option as
 * typed up to any '=', else the short option letter.
 */
const char *
option_word(const char *arg, int letter)
{
	static char word[64];

	if (strncmp(arg, "--", 2) == 0) {
		snprintf(word, sizeof(word), "%.*s", (int)strcspn(arg, "="),
		    arg);
	} else {
		snprintf(word, sizeof(word), "-%c", letter);
	}
	return word;
}

/*
 * The number of edits (a byte inserted, deleted or replaced, or two
 * neighbours swapped) that turn a[0, n) into b[0, m); n and m are below 64.
 */
static size_t
edit_distance(const char *a, size_t n, const char *b, size_t m)
{
	size_t d[64][64], i, j, best;

	for (i = 0; i <= n; i++)
		d[i][0] = i;
	for (j = 0; j <= m; j++)
		d[0][j] = j;
	for (i = 1; i <= n; i++)
		for (j = 1; j <= m; j++) {
			best = d[i - 1][j - 1] + (a[i - 1] != b[j - 1]);
			if (d[i - 1][j] + 1 < best)
				best = d[i - 1][j] + 1;
			if (d[i][j - 1] + 1 < best)
				best = d[i][j - 1] + 1;
			if (i > 1 && j > 1 && a[i - 1] == b[j - 2] &&
			    a[i - 2] == b[j - 1] && d[i - 2][j - 2] + 1 < best)
				best = d[i - 2][j - 2] + 1;
			d[i][j] = best;
		}
	return d[n][m];
}

/*
 * The long option nearest to word (an unknown long option as typed, with
 * its dashes), for a hint, or NULL if none is near: the fewest edits among
 * the options within half their length in edits of it, or sharing their
 * first four letters with it.  Ties go to the option listed first.
 */
static const char *
nearest_option(const char *word)
{
	const struct option *o, *best = NULL;
	size_t n, m, d, best_d = SIZE_MAX;

	word += strspn(word, "-");
	n = strlen(word);
	if (n >= 64)
		return NULL;
	for (o = long_options; o->name != NULL; o++) {
		m = strlen(o->name);
		d = edit_distance(word, n, o->name, m);
		if ((2 * d <= m || (m >= 4 && n >= 4 &&
		    strncmp(word, o->name, 4) == 0)) && d < best_d) {
			best = o;
			best_d = d;
		}
	}
	return best != NULL ? best->name : NULL;
}

/*
 * Reports a long option that getopt_long did not take: one it does not
 * know (with the nearest one as a hint), an abbreviation of several, or
 * an argument given to an option that takes none.
 */
void
bad_long_option(const char *arg, int known)
{
	const char *word = option_word(arg, 0), *hint;
	const struct option *o;
	char list[256] = "";
	size_t n = strlen(word + 2), matches = 0;

	if (known)
		usage_error("option %s takes no argument", word);
	for (o = long_options; o->name != NULL; o++)
		if (strncmp(o->name, word + 2, n) == 0 && n > 0) {
			snprintf(list + strlen(list), sizeof(list) -
			    strlen(list), "%s--%s", matches > 0 ? ", " : "",
			    o->name);
			matches++;
		}
	if (matches > 1)
		usage_error("option %s is ambiguous: %s", word, list);
	if ((hint = nearest_option(word)) != NULL)
		usage_error("unknown option %s; did you mean --%s?", word,
		    hint);
	usage_error("unknown option %s", word);
}

void
select_kernel(const char *name, const char *source)
{
	enum qr_kernel k;

	if (qr_kernel_from_name(name, &k) != QR_OK)
		usage_error("%s: unknown kernel '%s' (use auto, scalar, sse2, "
		    "avx2 or avx512)", source, name);
	if (qr_kernel_select(k) != QR_OK)
		usage_error("%s: kernel '%s' is not available on this CPU or "
		    "in this build", source, name);
}

void
parse_pivot(const char *arg, struct request *req)
{
	double v[3];
	size_t got, bad;
	qr_status st;

	if (strcmp(arg, "origin") == 0) {
		req->pivot = PIVOT_ORIGIN;
		return;
	}
	if (strcmp(arg, "center") == 0 || strcmp(arg, "centre") == 0) {
		req->pivot = PIVOT_CENTER;
		return;
	}
	if (strcmp(arg, "centroid") == 0) {
		req->pivot = PIVOT_CENTROID;
		return;
	}
	st = qr_parse_numbers(arg, v, 3, &got, &bad);
	if (st != QR_OK)
		usage_error("option -p: '%s' is not origin, center, centroid "
		    "or three finite numbers X,Y,Z", arg);
	req->pivot = PIVOT_POINT;
	req->pivot_point.x = v[0];
	req->pivot_point.y = v[1];
	req->pivot_point.z = v[2];
}

enum qr_format
parse_format(const char *arg, const char *option)
{
	enum qr_format f = qr_format_named(arg);

	if (f == QR_FORMAT_UNKNOWN)
		usage_error("option %s: unknown format '%s' (use obj, ply, "
		    "off, stl, gltf or glb)", option, arg);
	return f;
}

int
parse_encoding(const char *arg, const char *option)
{
	if (strcmp(arg, "ascii") == 0)
		return 0;
	if (strcmp(arg, "binary") == 0 ||
	    strcmp(arg, "binary_little_endian") == 0)
		return 1;
	if (strcmp(arg, "binary_big_endian") == 0)
		return 2;
	usage_error("option %s: unknown encoding '%s' (use ascii, binary or "
	    "binary_big_endian)", option, arg);
	return -1;
}

/* The argument of option: a whole number from lo to hi. */
int
parse_whole(const char *arg, const char *option, int lo, int hi)
{
	const char *end;
	double v;

	if (qr_parse_number(arg, &end, &v) != QR_OK || *end != '\0' ||
	    v < lo || v > hi || v != (int)v)
		usage_error("option %s: '%s' is not a whole number from %d to "
		    "%d", option, arg, lo, hi);
	return (int)v;
}

double
parse_seconds(const char *arg, const char *option)
{
	const char *end;
	double v;

	if (qr_parse_number(arg, &end, &v) != QR_OK || *end != '\0' ||
	    !(v > 0) || v > 1e6)
		usage_error("option %s: '%s' is not a number of seconds "
		    "above 0 and at most 1000000", option, arg);
	return v;
}

/* Sets limit id from text, or exits: source names where text came from. */
static void
set_limit(struct qr_limits *limits, enum qr_limit id, const char *text,
    const char *source)
{
	const struct qr_limit_info *info = qr_limit_describe(id);

	if (qr_limit_parse(id, text, &limits->value[id]) != QR_OK)
		usage_error("%s: '%s' is not a whole number of %s from %llu "
		    "to %llu (with k, M, G or T: KiB, MiB, GiB or TiB)", source,
		    text, info->unit, (unsigned long long)info->min,
		    (unsigned long long)info->max);
}

/* The limits: their defaults, then those the environment sets. */
void
limits_from_environment(struct qr_limits *limits)
{
	const char *env;
	int id;

	qr_limits_default(limits);
	for (id = QR_LIMIT_NONE + 1; id < QR_LIMIT_COUNT; id++) {
		const struct qr_limit_info *info = qr_limit_describe(id);

		if ((env = getenv(info->env)) != NULL && *env != '\0')
			set_limit(limits, (enum qr_limit)id, env, info->env);
	}
}

/* --limit NAME=VALUE, or exits. */
void
limit_option(struct qr_limits *limits, const char *arg)
{
	const char *eq = strchr(arg, '=');
	enum qr_limit id;
	char source[64];
	int k;

	if (eq == NULL || qr_limit_find(arg, (size_t)(eq - arg), &id) !=
	    QR_OK) {
		char names[512];
		size_t used = 0;

		names[0] = '\0';
		for (k = QR_LIMIT_NONE + 1; k < QR_LIMIT_COUNT &&
		    used < sizeof(names); k++)
			used += (size_t)snprintf(names + used, sizeof(names) -
			    used, "%s%s", k > 1 ? ", " : "",
			    qr_limit_describe((enum qr_limit)k)->name);
		usage_error("option --limit: '%s' is not NAME=VALUE with NAME "
		    "one of %s", arg, names);
	}
	snprintf(source, sizeof(source), "option --limit %s",
	    qr_limit_describe(id)->name);
	set_limit(limits, id, eq + 1, source);
}

static const char *const mode_names[] = {
	[QR_GLTF_BAKE] = "bake",
	[QR_GLTF_ROOT] = "root",
	[QR_GLTF_LOCAL] = "local"
};

enum qr_gltf_mode
parse_mode(const char *arg)
{
	size_t i;

	for (i = 0; i < sizeof(mode_names) / sizeof(mode_names[0]); i++)
		if (strcmp(arg, mode_names[i]) == 0)
			return (enum qr_gltf_mode)i;
	usage_error("option -m: unknown mode '%s' (use bake, root or local)",
	    arg);
}

const char *
mode_name(enum qr_gltf_mode mode)
{
	return mode_names[mode];
}

/* --preview-size WxH: each a whole number from 64 to 4096, or exits. */
void
parse_preview_size(const char *arg, struct request *req)
{
	const char *p = arg;
	long v[2];
	int i;

	for (i = 0; i < 2; i++) {
		char *end;

		v[i] = *p >= '0' && *p <= '9' ? strtol(p, &end, 10) : 0;
		if (v[i] < 64 || v[i] > 4096 || *end != (i == 0 ? 'x' : '\0'))
			usage_error("option --preview-size: '%s' is not WxH, "
			    "a width and a height from 64 to 4096 pixels", arg);
		p = end + 1;
	}
	req->preview_w = (int)v[0];
	req->preview_h = (int)v[1];
}
