/*
 * A fault for the --verify tests, loaded with LD_PRELOAD: write(2) to a
 * temporary output of quatrot (a name holding ".quatrot-") changes the
 * byte at file offset QUATROT_CORRUPT_AT, a digit to the next digit and
 * any other byte by its lowest bit, so that the written file differs from
 * what quatrot meant to write in exactly one byte.
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

ssize_t
write(int fd, const void *buf, size_t len)
{
	static ssize_t (*real)(int, const void *, size_t);
	const char *at = getenv("QUATROT_CORRUPT_AT");
	char link[64], path[PATH_MAX];
	off_t start, target;
	ssize_t n;

	if (real == NULL)
		real = (ssize_t (*)(int, const void *, size_t))dlsym(RTLD_NEXT,
		    "write");
	snprintf(link, sizeof(link), "/proc/self/fd/%d", fd);
	n = readlink(link, path, sizeof(path) - 1);
	start = lseek(fd, 0, SEEK_CUR);
	if (at == NULL || n <= 0 || start < 0)
		return real(fd, buf, len);
	path[n] = '\0';
	target = (off_t)strtoll(at, NULL, 10);
	if (strstr(path, ".quatrot-") != NULL && target >= start &&
	    target < start + (off_t)len) {
		char *copy = malloc(len);
		size_t i = (size_t)(target - start);
		ssize_t done;

		if (copy == NULL)
			return real(fd, buf, len);
		memcpy(copy, buf, len);
		if (copy[i] >= '0' && copy[i] <= '8')
			copy[i]++;
		else if (copy[i] == '9')
			copy[i] = '0';
		else
			copy[i] ^= 1;
		done = real(fd, copy, len);
		free(copy);
		return done;
	}
	return real(fd, buf, len);
}
