/*
 * A main() for replaying fuzz inputs without libFuzzer: each argument, a
 * file or a folder of files, is read whole and given once to
 * LLVMFuzzerTestOneInput.  Linked with a harness and built by any C
 * compiler (gcc with -fsanitize=address,undefined in the replay-gcc
 * target), so the corpus and every crash reproducer can be checked where
 * clang is not installed.
 */
#include <dirent.h>
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int	LLVMFuzzerInitialize(int *, char ***);
int	LLVMFuzzerTestOneInput(const uint8_t *, size_t);

/* Reads path whole into a buffer of exactly its size; NULL on failure. */
static uint8_t *
slurp(const char *path, size_t *size)
{
	FILE *f = fopen(path, "rb");
	uint8_t *buf = NULL, *grown;
	size_t len = 0, cap = 0, n;

	if (f == NULL)
		return NULL;
	for (;;) {
		if (len == cap) {
			cap = cap == 0 ? 65536 : cap * 2;
			if ((grown = realloc(buf, cap)) == NULL)
				break;
			buf = grown;
		}
		n = fread(buf + len, 1, cap - len, f);
		len += n;
		if (n == 0)
			break;
	}
	if (ferror(f) || len == cap) {
		free(buf);
		fclose(f);
		return NULL;
	}
	fclose(f);
	/* Exactly len bytes, so that ASan sees a read past the input. */
	if ((grown = malloc(len > 0 ? len : 1)) == NULL) {
		free(buf);
		return NULL;
	}
	memcpy(grown, buf, len);
	free(buf);
	*size = len;
	return grown;
}

static int
replay_file(const char *path)
{
	uint8_t *data;
	size_t size;

	if ((data = slurp(path, &size)) == NULL) {
		fprintf(stderr, "replay: %s: %s\n", path, strerror(errno));
		return 1;
	}
	fprintf(stderr, "replay: %s (%zu bytes)\n", path, size);
	LLVMFuzzerTestOneInput(data, size);
	free(data);
	return 0;
}

/* A file, or every regular file of a folder (not recursively). */
static int
replay(const char *path)
{
	struct dirent *d;
	struct stat st;
	DIR *dir;
	int bad = 0;

	if (stat(path, &st) != 0) {
		fprintf(stderr, "replay: %s: %s\n", path, strerror(errno));
		return 1;
	}
	if (!S_ISDIR(st.st_mode))
		return replay_file(path);
	if ((dir = opendir(path)) == NULL) {
		fprintf(stderr, "replay: %s: %s\n", path, strerror(errno));
		return 1;
	}
	while ((d = readdir(dir)) != NULL) {
		char *full;

		if (d->d_name[0] == '.')
			continue;
		if ((full = malloc(strlen(path) + strlen(d->d_name) + 2)) ==
		    NULL)
			return 1;
		sprintf(full, "%s/%s", path, d->d_name);
		if (stat(full, &st) == 0 && S_ISREG(st.st_mode))
			bad |= replay_file(full);
		free(full);
	}
	closedir(dir);
	return bad;
}

int
main(int argc, char *argv[])
{
	int i, bad = 0;

	LLVMFuzzerInitialize(&argc, &argv);
	for (i = 1; i < argc; i++)
		bad |= replay(argv[i]);
	return bad;
}
