/*
 * quatrot: the files a glTF output needs beside it, and the names a
 * batch claims.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <pthread.h>
#include <sys/stat.h>

#include "cli.h"

/* The folder of path (which must exist), resolved, or NULL. */
char *
folder_of(const char *path)
{
	char *real = realpath(path, NULL), *slash;

	if (real == NULL)
		return NULL;
	slash = strrchr(real, '/');
	if (slash != NULL && slash != real)
		*slash = '\0';
	else if (slash != NULL)
		slash[1] = '\0';
	return real;
}

/* The folder the output goes to (which must exist), resolved, or NULL. */
char *
output_folder(const char *target)
{
	char *copy = strdup(target), *slash, *dir;

	if (copy == NULL)
		return NULL;
	slash = strrchr(copy, '/');
	if (slash != NULL)
		*slash = '\0';
	dir = realpath(slash != NULL ? (*copy ? copy : "/") : ".", NULL);
	free(copy);
	return dir;
}

/* The output's file name without folder and extension, malloc'd. */
char *
output_stem(const char *target)
{
	const char *base = strrchr(target, '/');
	char *stem, *dot;

	stem = strdup(base != NULL ? base + 1 : target);
	if (stem != NULL && (dot = strrchr(stem, '.')) != NULL && dot != stem)
		*dot = '\0';
	return stem;
}

/* out_dir + "/" + rel, malloc'd, or NULL. */
char *
path_in(const char *out_dir, const char *rel)
{
	char *p = malloc(strlen(out_dir) + strlen(rel) + 2);

	if (p != NULL)
		sprintf(p, "%s/%s", out_dir, rel);
	return p;
}

/* Whether an output in out_dir goes to another folder than in_dir. */
int
other_folder(const char *in_dir, const char *out_dir)
{
	return out_dir != NULL && in_dir != NULL && strcmp(out_dir, in_dir) != 0;
}

/* Nonzero if buffer i is one of the files the rotation writes itself. */
static int
written_by_rotation(const struct qr_gltf_output *result, size_t i)
{
	size_t f;

	for (f = 1; f < result->file_count; f++)
		if (result->files[f].buffer == (int64_t)i)
			return 1;
	return 0;
}

/*
 * The files a batch into -O DIR writes besides its outputs (buffers,
 * copied images and materials), each with what it holds: the resolved
 * file copied there, or, for a rotated buffer, the output it belongs to.
 * An input that would put other content under a name already claimed
 * fails (or warns) instead of overwriting another input's file.
 */
static struct {
	pthread_mutex_t	 lock;
	int		 on;
	char		**names, **sources;
	size_t		 count, cap;
} claims = { PTHREAD_MUTEX_INITIALIZER, 0, NULL, NULL, 0, 0 };

/*
 * Claims the file path for source, a file copied there, or with copied
 * 0 the output whose buffer is written there; 0, or EEXIST if another
 * source has it, unless both are files with the same bytes (or ENOMEM).
 * Outside a batch every claim is granted.
 */
int
claim(const char *path, const char *source, int copied)
{
	size_t i;
	int err = 0;

	if (!claims.on)
		return 0;
	pthread_mutex_lock(&claims.lock);
	for (i = 0; i < claims.count; i++)
		if (strcmp(claims.names[i], path) == 0)
			break;
	if (i < claims.count) {
		const char *had = claims.sources[i];

		if ((*had == 'f') != copied || (strcmp(had + 1, source) != 0 &&
		    !(copied && qr_same_content(had + 1, source))))
			err = EEXIST;
	} else {
		if (claims.count == claims.cap) {
			size_t cap = claims.cap * 2 + 16;
			char **names = realloc(claims.names,
			    cap * sizeof(*names)), **sources = NULL;

			if (names != NULL) {
				claims.names = names;
				sources = realloc(claims.sources,
				    cap * sizeof(*sources));
			}
			if (sources != NULL) {
				claims.sources = sources;
				claims.cap = cap;
			} else {
				err = ENOMEM;
			}
		}
		if (err == 0 && (claims.names[i] = strdup(path)) != NULL &&
		    (claims.sources[i] = malloc(strlen(source) + 2)) != NULL) {
			claims.sources[i][0] = copied ? 'f' : 'o';
			strcpy(claims.sources[i] + 1, source);
			claims.count++;
		}
		else if (err == 0) {
			free(claims.names[i]);
			err = ENOMEM;
		}
	}
	pthread_mutex_unlock(&claims.lock);
	return err;
}

/* Forgets every claim (after a batch). */
void
drop_claims(void)
{
	size_t i;

	for (i = 0; i < claims.count; i++) {
		free(claims.names[i]);
		free(claims.sources[i]);
	}
	free(claims.names);
	free(claims.sources);
	claims.names = claims.sources = NULL;
	claims.count = claims.cap = 0;
	claims.on = 0;
}

void
claims_begin(int on)
{
	claims.on = on;
}

/* Held while copy_beside looks at a destination and copies to it. */
static pthread_mutex_t copy_lock = PTHREAD_MUTEX_INITIALIZER;

/*
 * Copies the file src to out_dir/rel (*dst, malloc'd, or NULL), making
 * its folders, atomically, unless a file with the same bytes is there
 * already.  A different file there is replaced, or kept when keep is set.
 * Returns 0 or an errno (EEXIST for a different file kept).
 */
int
copy_beside(const char *src, const char *out_dir, const char *rel, int keep,
    char **dst)
{
	struct stat st;
	int err = 0;

	if ((*dst = path_in(out_dir, rel)) == NULL)
		return ENOMEM;
	if ((err = claim(*dst, src, 1)) != 0)
		return err;
	/*
	 * Two files of a batch may take the same file along (two OBJ files
	 * naming one material library): the look at what is there and the
	 * copy go together, one thread at a time, or the second would find
	 * the first one's copy appearing between its two looks.
	 */
	pthread_mutex_lock(&copy_lock);
	if (stat(*dst, &st) == 0 && qr_same_content(src, *dst))
		err = 0;
	else if (keep && lstat(*dst, &st) == 0)
		err = EEXIST;
	else if (qr_copy_file(src, *dst, &err) == QR_OK)
		err = 0;
	else if (err == 0)
		err = EIO;
	pthread_mutex_unlock(&copy_lock);
	return err;
}

/*
 * Copies the external files of a .gltf (buffers and images) that the
 * rotation did not change next to its output under the same relative
 * paths, when the output goes to another folder.  Nothing is copied for
 * a GLB output: -t glb embedded them.
 */
int
copy_resources(const struct request *req, const struct qr_gltf *g,
    const struct qr_gltf_output *result, const char *in_dir,
    const char *out_dir)
{
	size_t i, n, k;
	int status = 0;

	if (!other_folder(in_dir, out_dir))
		return 0;
	for (k = 0; k < 2 && status == 0; k++) {
		n = qr_gltf_count(g, k == 0 ? QR_GLTF_BUFFERS : QR_GLTF_IMAGES);
		for (i = 0; i < n && status == 0; i++) {
			const char *path = NULL;
			char *dst;
			size_t base = strlen(in_dir);
			int err;

			if (k == 0) {
				struct qr_gltf_buffer_info b;

				if (qr_gltf_buffer(g, i, &b) == QR_OK &&
				    b.source == QR_GLTF_SOURCE_FILE &&
				    !written_by_rotation(result, i))
					path = b.path;
			} else {
				struct qr_gltf_image_info im;

				if (qr_gltf_image(g, i, &im) != QR_OK)
					continue;
				if (im.source == QR_GLTF_IMAGE_FILE)
					path = im.path;
				else if ((im.source == QR_GLTF_IMAGE_MISSING ||
				    im.source == QR_GLTF_IMAGE_REFUSED) &&
				    !req->quiet)
					say("%s: %s: warning: /images/%zu/uri: "
					    "%s not copied: %s\n", progname,
					    input_name(req), i, im.uri, im.why);
			}
			if (path == NULL || strncmp(path, in_dir, base) != 0 ||
			    path[base] != '/')
				continue;
			if ((err = copy_beside(path, out_dir, path + base + 1,
			    0, &dst)) != 0) {
				say("%s: %s: cannot copy to %s: %s\n",
				    progname, input_name(req), dst != NULL ?
				    dst : path + base + 1, strerror(err));
				status = EXIT_INPUT;
			}
			free(dst);
		}
	}
	return status;
}
