/*
 * quatrot: OBJ material libraries and the textures they name, copied
 * beside the output.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "parse.h"

/* The options a texture statement of a material library may carry. */
static const struct {
	const char	*name;
	int		 args;		/* how many follow it (at most, if numeric) */
	int		 numeric;	/* 1 to 3 numbers: -o, -s, -t */
} texture_options[] = {
	{ "-blendu", 1, 0 }, { "-blendv", 1, 0 }, { "-bm", 1, 0 },
	{ "-boost", 1, 0 }, { "-cc", 1, 0 }, { "-clamp", 1, 0 },
	{ "-imfchan", 1, 0 }, { "-mm", 2, 0 }, { "-o", 3, 1 }, { "-s", 3, 1 },
	{ "-t", 3, 1 }, { "-texres", 1, 0 }, { "-type", 1, 0 }
};

/* The next word of [*p, end) (blanks around), or NULL at the end. */
static const char *
next_word(const char **p, const char *end, size_t *len)
{
	const char *w = *p;

	while (w < end && (*w == ' ' || *w == '\t' || *w == '\r'))
		w++;
	*p = w;
	while (*p < end && **p != ' ' && **p != '\t' && **p != '\r')
		(*p)++;
	*len = (size_t)(*p - w);
	return *len > 0 ? w : NULL;
}

/* Whether the word w[0, n) of a material library names a texture file. */
static int
is_texture_keyword(const char *w, size_t n)
{
	static const char *const names[] = { "bump", "disp", "decal", "refl",
	    "norm" };
	size_t i;

	if (n > 4 && strncasecmp(w, "map_", 4) == 0)
		return 1;
	for (i = 0; i < sizeof(names) / sizeof(names[0]); i++)
		if (n == strlen(names[i]) && strncasecmp(w, names[i], n) == 0)
			return 1;
	return 0;
}

/*
 * The file name of the texture statement [p, end) after its keyword and
 * options (it may hold blanks), or NULL if it has none; *len its length.
 */
static const char *
texture_file(const char *p, const char *end, size_t *len)
{
	const char *w;
	size_t n, i, k;

	for (;;) {
		if ((w = next_word(&p, end, &n)) == NULL)
			return NULL;
		if (*w != '-' || n < 2)
			break;
		for (i = 0; i < sizeof(texture_options) /
		    sizeof(texture_options[0]); i++)
			if (n == strlen(texture_options[i].name) &&
			    memcmp(w, texture_options[i].name, n) == 0)
				break;
		if (i == sizeof(texture_options) / sizeof(texture_options[0]))
			continue;
		for (k = 0; k < (size_t)texture_options[i].args; k++) {
			const char *q = p, *num;
			char text[64];
			double v;

			if ((num = next_word(&q, end, &n)) == NULL)
				return NULL;
			snprintf(text, sizeof(text), "%.*s", (int)n, num);
			if (texture_options[i].numeric && (k > 0 &&
			    (qr_parse_number(text, &num, &v) != QR_OK ||
			    *num != '\0')))
				break;
			p = q;
		}
	}
	/* The rest of the line, without its trailing blanks. */
	for (p = end; p > w && (p[-1] == ' ' || p[-1] == '\t' ||
	    p[-1] == '\r'); p--)
		;
	*len = (size_t)(p - w);
	return w;
}

/*
 * The file rel (as a material library or a texture names it, relative to
 * the input's folder in_dir), resolved, if it is a file inside in_dir:
 * not an absolute path, no '..', no symbolic link out.  NULL with *why
 * otherwise.
 */
static char *
confined_file(const char *in_dir, const char *rel, const char **why)
{
	size_t base = strlen(in_dir);
	char *joined, *real;
	const char *p;

	*why = "it is outside the input's folder";
	if (rel[0] == '/')
		return NULL;
	for (p = rel; (p = strstr(p, "..")) != NULL; p += 2)
		if ((p == rel || p[-1] == '/') && (p[2] == '/' || p[2] == '\0'))
			return NULL;
	if ((joined = path_in(in_dir, rel)) == NULL) {
		*why = strerror(ENOMEM);
		return NULL;
	}
	real = realpath(joined, NULL);
	free(joined);
	if (real == NULL) {
		*why = strerror(errno);
		return NULL;
	}
	if (strncmp(real, in_dir, base) != 0 || real[base] != '/') {
		free(real);
		return NULL;
	}
	return real;
}

/*
 * Copies the file rel of an OBJ (a material library, or a texture that
 * library lib names) from in_dir to out_dir under the same name, with a
 * warning if it cannot be.  Returns the resolved source, or NULL.
 */
static char *
copy_material_file(const struct request *req, const char *in_dir,
    const char *out_dir, const char *rel, const char *lib)
{
	char text[1024], *src, *dst = NULL;
	const char *why;
	int err = 0;

	if ((src = confined_file(in_dir, rel, &why)) != NULL &&
	    (err = copy_beside(src, out_dir, rel, 1, &dst)) != 0)
		why = err == EEXIST ? "a different file of that name is "
		    "there" : strerror(err);
	if (src == NULL || err != 0) {
		if (lib != NULL)
			snprintf(text, sizeof(text), "texture '%s' of '%s' not "
			    "copied: %s", rel, lib, why);
		else
			snprintf(text, sizeof(text), "material library '%s' "
			    "not copied: %s", rel, why);
		if (!req->quiet)
			input_message(req, "warning: ", text, strlen(text));
		free(src);
		src = NULL;
	}
	free(dst);
	return src;
}

/* The largest material library read for the textures it names. */
#define LIBRARY_MAX	(16u << 20)

/*
 * Copies the textures the material library rel (at path) names, each
 * relative to the library's own folder.
 */
static void
copy_textures(const struct request *req, const char *in_dir,
    const char *out_dir, const char *rel, const char *path)
{
	struct qr_reader in;
	const char *p, *end, *nl, *kw, *name;
	size_t have, n, dir = strrchr(rel, '/') != NULL ?
	    (size_t)(strrchr(rel, '/') - rel) + 1 : 0;
	qr_status st;
	int err;

	if (qr_reader_open(path, 65536, &in, &err) != QR_OK)
		return;
	do {
		have = qr_reader_fill(&in, in.end * 2 + 65536, &st);
	} while (st == QR_OK && !in.eof && have < LIBRARY_MAX);
	for (p = in.buf, end = p + (st == QR_OK ? have : 0); p < end;
	    p = nl + 1) {
		if ((nl = memchr(p, '\n', (size_t)(end - p))) == NULL)
			nl = end;
		if ((kw = next_word(&p, nl, &n)) == NULL ||
		    !is_texture_keyword(kw, n) ||
		    (name = texture_file(p, nl, &n)) == NULL)
			continue;
		{
			char *tex = malloc(dir + n + 1), *src;

			if (tex == NULL)
				break;
			memcpy(tex, rel, dir);
			memcpy(tex + dir, name, n);
			tex[dir + n] = '\0';
			src = copy_material_file(req, in_dir, out_dir, tex,
			    rel);
			free(src);
			free(tex);
		}
	}
	qr_reader_close(&in);
}

/*
 * Copies what an OBJ written into another folder refers to: the material
 * libraries its mtllib statements name (libs, each ending in NUL) and the
 * textures those name, under the same relative names.
 */
void
copy_materials(const struct request *req, const struct qr_buf *libs,
    const char *in_dir, const char *out_dir)
{
	const char *rel, *seen, *end = libs->data + libs->len;
	char *path;

	if (!other_folder(in_dir, out_dir))
		return;
	for (rel = libs->data; rel != NULL && rel < end;
	    rel += strlen(rel) + 1) {
		/* A library named twice is copied once. */
		for (seen = libs->data; strcmp(seen, rel) != 0;
		    seen += strlen(seen) + 1)
			;
		if (seen == rel && (path = copy_material_file(req, in_dir,
		    out_dir, rel, NULL)) != NULL) {
			copy_textures(req, in_dir, out_dir, rel, path);
			free(path);
		}
	}
}
