// The floor of an OBJ rotation's CPU time, for make bench: the numbers of
// every v and vn statement of one file parsed with std::from_chars and
// formatted again with std::to_chars (shortest round trip), nothing else:
// no rotation, no reading or writing beyond one read of the whole file.
// Prints the CPU seconds of the best of three passes over the text.
//
// usage: bench_floor FILE.obj
#include <charconv>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <vector>

namespace {

// Parses and formats the numbers of the v and vn lines of text[0, n) into
// out; returns how many numbers (so that the work cannot be left out).
size_t
floor_pass(const char *text, size_t n, std::vector<char> *out)
{
	const char *p = text, *end = text + n;
	char *w = out->data();
	size_t count = 0;

	while (p < end) {
		const char *nl = static_cast<const char *>(
		    std::memchr(p, '\n', (size_t)(end - p)));
		const char *stop = nl != nullptr ? nl : end;
		bool vector = stop - p > 2 && p[0] == 'v' && (p[1] == ' ' ||
		    (p[1] == 'n' && p[2] == ' '));

		for (const char *q = p + 2; vector && q < stop;) {
			float f;

			while (q < stop && *q == ' ')
				q++;
			std::from_chars_result r = std::from_chars(q, stop, f);
			if (r.ptr == q)
				break;
			w = std::to_chars(w, out->data() + out->size(), f).ptr;
			*w++ = ' ';
			count++;
			q = r.ptr;
		}
		p = stop + 1;
		if (w > out->data() + out->size() / 2)
			w = out->data();
	}
	return count;
}

double
cpu_seconds()
{
	struct timespec ts;

	clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
	return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

} // namespace

int
main(int argc, char *argv[])
{
	std::vector<char> text, out((size_t)1 << 20);
	double best = 1e30;
	size_t count = 0;
	FILE *f;

	if (argc != 2 || (f = std::fopen(argv[1], "rb")) == nullptr) {
		std::fprintf(stderr, "usage: bench_floor FILE.obj\n");
		return 2;
	}
	char buf[1 << 16];
	size_t got;

	while ((got = std::fread(buf, 1, sizeof(buf), f)) > 0)
		text.insert(text.end(), buf, buf + got);
	std::fclose(f);
	for (int pass = 0; pass < 3; pass++) {
		double t0 = cpu_seconds();

		count = floor_pass(text.data(), text.size(), &out);
		double t = cpu_seconds() - t0;
		if (t < best)
			best = t;
	}
	std::printf("%.3f %zu\n", best, count);
	return 0;
}
