/*
 * make bench, end to end: generates meshes of 1M and 5M vertices with
 * normals (and half as many triangles) as binary PLY, OBJ and GLB, and a
 * GLB of 40000 one-triangle parts, then times quatrot rotating each file
 * against cp(1) copying it, and reports wall time, throughput and peak
 * memory as "BENCH name value unit" lines.  The PLY and OBJ of 1M
 * vertices are also converted into GLB, beside trimesh, and so are an
 * OBJ and a PLY of a 1000 x 1000 grid (2M triangles).  With BENCH_FLOOR
 * (the bench_floor program), an OBJ rotation's CPU time is put beside the
 * floor of parsing and formatting the file's numbers.
 *
 * usage: bench_e2e QUATROT_BINARY SCRATCH_FOLDER [BENCH_FLOOR]
 *
 * Each command is run three times and the fastest run is reported; peak
 * memory is the child's maximum resident set size from wait4(2).
 */
#include <errno.h>
#include <malloc.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define RUNS	3

static uint64_t rng = 0x2545f4914f6cdd1du;

/* xorshift64*, uniform in [lo, hi). */
static double
uniform(double lo, double hi)
{
	rng ^= rng >> 12;
	rng ^= rng << 25;
	rng ^= rng >> 27;
	return lo + (hi - lo) * (double)((rng * 2685821657736338717u) >> 11) /
	    9007199254740992.0;
}

static void
random_vertex(float v[6])
{
	double n[3], len = 0;
	int i;

	for (i = 0; i < 3; i++) {
		v[i] = (float)uniform(-100, 100);
		n[i] = uniform(-1, 1);
		len += n[i] * n[i];
	}
	len = len > 0 ? 1 / __builtin_sqrt(len) : 1;
	for (i = 0; i < 3; i++)
		v[3 + i] = (float)(n[i] * len);
}

static FILE *
create(const char *path)
{
	FILE *f = fopen(path, "wb");

	if (f == NULL) {
		fprintf(stderr, "bench_e2e: %s: %s\n", path, strerror(errno));
		exit(1);
	}
	return f;
}

static void
finish(FILE *f, const char *path)
{
	if (ferror(f) || fclose(f) != 0) {
		fprintf(stderr, "bench_e2e: %s: write failed\n", path);
		exit(1);
	}
}

static void
write_ply(const char *path, size_t n)
{
	FILE *f = create(path);
	size_t i;

	fprintf(f, "ply\nformat binary_little_endian 1.0\n"
	    "comment quatrot benchmark mesh\nelement vertex %zu\n"
	    "property float x\nproperty float y\nproperty float z\n"
	    "property float nx\nproperty float ny\nproperty float nz\n"
	    "element face %zu\nproperty list uchar int vertex_indices\n"
	    "end_header\n", n, n / 2);
	for (i = 0; i < n; i++) {
		float v[6];

		random_vertex(v);
		fwrite(v, sizeof(v), 1, f);
	}
	for (i = 0; i < n / 2; i++) {
		unsigned char c = 3;
		int32_t idx[3] = { (int32_t)(i % n), (int32_t)((i + 1) % n),
		    (int32_t)((i + 2) % n) };

		fwrite(&c, 1, 1, f);
		fwrite(idx, sizeof(idx), 1, f);
	}
	finish(f, path);
}

/* The v and then the vn statements of n vertices with normals. */
static void
write_obj_vectors(FILE *f, float (*v)[6], size_t n)
{
	size_t i;

	for (i = 0; i < n; i++)
		fprintf(f, "v %.7g %.7g %.7g\n", (double)v[i][0],
		    (double)v[i][1], (double)v[i][2]);
	for (i = 0; i < n; i++)
		fprintf(f, "vn %.7g %.7g %.7g\n", (double)v[i][3],
		    (double)v[i][4], (double)v[i][5]);
}

static void
write_obj(const char *path, size_t n)
{
	FILE *f = create(path);
	float (*v)[6] = malloc(n * sizeof(*v));
	size_t i;

	if (v == NULL)
		exit(1);
	for (i = 0; i < n; i++)
		random_vertex(v[i]);
	fprintf(f, "# quatrot benchmark mesh\no mesh\n");
	write_obj_vectors(f, v, n);
	for (i = 0; i < n / 2; i++) {
		size_t a = i % n + 1, b = (i + 1) % n + 1, c = (i + 2) % n + 1;

		fprintf(f, "f %zu//%zu %zu//%zu %zu//%zu\n", a, a, b, b, c, c);
	}
	free(v);
	finish(f, path);
}

/*
 * A grid of side x side vertices, each in two triangles or more, with a
 * normal each (as a scan or a modeller's mesh is: every vertex in a
 * face): as an OBJ of v, vn and f v//vn, or as a binary PLY.
 */
static void
write_grid(const char *path, size_t side, int ply)
{
	FILE *f = create(path);
	size_t n = side * side, faces = 2 * (side - 1) * (side - 1), i, j;
	float (*v)[6] = malloc(n * sizeof(*v));

	if (v == NULL)
		exit(1);
	for (i = 0; i < n; i++) {
		random_vertex(v[i]);
		v[i][0] = (float)(i % side) / 10;
		v[i][1] = (float)(i / side) / 10;
	}
	if (ply) {
		fprintf(f, "ply\nformat binary_little_endian 1.0\n"
		    "element vertex %zu\nproperty float x\nproperty float y\n"
		    "property float z\nproperty float nx\nproperty float ny\n"
		    "property float nz\nelement face %zu\n"
		    "property list uchar int vertex_indices\nend_header\n",
		    n, faces);
		fwrite(v, sizeof(*v), n, f);
	} else {
		write_obj_vectors(f, v, n);
	}
	for (j = 0; j + 1 < side; j++)
		for (i = 0; i + 1 < side; i++) {
			size_t a = j * side + i, t[2][3] = {
			    { a, a + 1, a + side }, { a + 1, a + side + 1,
			    a + side } };
			int k;

			for (k = 0; k < 2; k++) {
				unsigned char c = 3;
				int32_t idx[3] = { (int32_t)t[k][0],
				    (int32_t)t[k][1], (int32_t)t[k][2] };

				if (ply) {
					fwrite(&c, 1, 1, f);
					fwrite(idx, sizeof(idx), 1, f);
				} else {
					fprintf(f, "f %d//%d %d//%d %d//%d\n",
					    idx[0] + 1, idx[0] + 1, idx[1] + 1,
					    idx[1] + 1, idx[2] + 1, idx[2] + 1);
				}
			}
		}
	free(v);
	finish(f, path);
}

static void
put_u32(FILE *f, uint32_t v)
{
	unsigned char b[4] = { v & 0xff, v >> 8 & 0xff, v >> 16 & 0xff,
	    v >> 24 };

	fwrite(b, 1, 4, f);
}

/*
 * A GLB: one mesh of n vertices (float POSITION and NORMAL in two views)
 * and n/2 triangles of uint32 indices, on one node.
 */
static void
write_glb(const char *path, size_t n)
{
	FILE *f = create(path);
	float (*v)[6] = malloc(n * sizeof(*v)), lo[3], hi[3];
	size_t i, tris = n / 2, pos = n * 12, idx = tris * 12;
	char json[2048];
	int len;

	if (v == NULL)
		exit(1);
	for (i = 0; i < n; i++)
		random_vertex(v[i]);
	for (i = 0; i < 3; i++)
		lo[i] = hi[i] = v[0][i];
	for (i = 0; i < n * 3; i++) {
		float x = v[i / 3][i % 3];

		lo[i % 3] = x < lo[i % 3] ? x : lo[i % 3];
		hi[i % 3] = x > hi[i % 3] ? x : hi[i % 3];
	}
	len = snprintf(json, sizeof(json),
	    "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,"
	    "\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":0}],"
	    "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0,"
	    "\"NORMAL\":1},\"indices\":2}]}],\"accessors\":["
	    "{\"bufferView\":0,\"componentType\":5126,\"count\":%zu,"
	    "\"type\":\"VEC3\",\"min\":[%.9g,%.9g,%.9g],"
	    "\"max\":[%.9g,%.9g,%.9g]},"
	    "{\"bufferView\":1,\"componentType\":5126,\"count\":%zu,"
	    "\"type\":\"VEC3\"},"
	    "{\"bufferView\":2,\"componentType\":5125,\"count\":%zu,"
	    "\"type\":\"SCALAR\"}],\"bufferViews\":["
	    "{\"buffer\":0,\"byteLength\":%zu,\"target\":34962},"
	    "{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":%zu,"
	    "\"target\":34962},"
	    "{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":%zu,"
	    "\"target\":34963}],\"buffers\":[{\"byteLength\":%zu}]}",
	    n, (double)lo[0], (double)lo[1], (double)lo[2], (double)hi[0],
	    (double)hi[1], (double)hi[2], n, tris * 3, pos, pos, pos, 2 * pos,
	    idx, 2 * pos + idx);
	while (len % 4 != 0)
		json[len++] = ' ';
	put_u32(f, 0x46546C67);
	put_u32(f, 2);
	put_u32(f, (uint32_t)(12 + 8 + len + 8 + 2 * pos + idx));
	put_u32(f, (uint32_t)len);
	put_u32(f, 0x4E4F534A);
	fwrite(json, 1, (size_t)len, f);
	put_u32(f, (uint32_t)(2 * pos + idx));
	put_u32(f, 0x004E4942);
	for (i = 0; i < n; i++)
		fwrite(v[i], 4, 3, f);
	for (i = 0; i < n; i++)
		fwrite(v[i] + 3, 4, 3, f);
	for (i = 0; i < tris * 3; i++) {
		uint32_t k = (uint32_t)((i / 3 + i % 3) % n);

		fwrite(&k, 4, 1, f);
	}
	free(v);
	finish(f, path);
}

/*
 * A GLB of many small parts: n nodes, each with a mesh of one triangle
 * whose POSITION has a bufferView of its own, as a scene exported object
 * by object looks.  Its time is the JSON and the per-accessor work.
 */
static void
write_glb_parts(const char *path, size_t n)
{
	static const float tri[9] = { 0, 0, 0, 1, 0, 0, 0, 1, 0 };
	FILE *f = create(path), *js = tmpfile();
	long len;
	size_t i;
	char *json;

	if (js == NULL)
		exit(1);
	fprintf(js, "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,"
	    "\"scenes\":[{\"nodes\":[");
	for (i = 0; i < n; i++)
		fprintf(js, "%s%zu", i > 0 ? "," : "", i);
	fprintf(js, "]}],\"nodes\":[");
	for (i = 0; i < n; i++)
		fprintf(js, "%s{\"mesh\":%zu,\"translation\":[%zu,0,0]}",
		    i > 0 ? "," : "", i, i % 100);
	fprintf(js, "],\"meshes\":[");
	for (i = 0; i < n; i++)
		fprintf(js, "%s{\"primitives\":[{\"attributes\":"
		    "{\"POSITION\":%zu}}]}", i > 0 ? "," : "", i);
	fprintf(js, "],\"accessors\":[");
	for (i = 0; i < n; i++)
		fprintf(js, "%s{\"bufferView\":%zu,\"componentType\":5126,"
		    "\"count\":3,\"type\":\"VEC3\",\"min\":[0,0,0],"
		    "\"max\":[1,1,0]}", i > 0 ? "," : "", i);
	fprintf(js, "],\"bufferViews\":[");
	for (i = 0; i < n; i++)
		fprintf(js, "%s{\"buffer\":0,\"byteOffset\":%zu,"
		    "\"byteLength\":36}", i > 0 ? "," : "", 36 * i);
	fprintf(js, "],\"buffers\":[{\"byteLength\":%zu}]}", 36 * n);
	while (ftell(js) % 4 != 0)
		fputc(' ', js);
	len = ftell(js);
	json = malloc((size_t)len);
	rewind(js);
	if (json == NULL || fread(json, 1, (size_t)len, js) != (size_t)len)
		exit(1);
	fclose(js);
	put_u32(f, 0x46546C67);
	put_u32(f, 2);
	put_u32(f, (uint32_t)(12 + 8 + len + 8 + 36 * n));
	put_u32(f, (uint32_t)len);
	put_u32(f, 0x4E4F534A);
	fwrite(json, 1, (size_t)len, f);
	put_u32(f, (uint32_t)(36 * n));
	put_u32(f, 0x004E4942);
	for (i = 0; i < n; i++)
		fwrite(tri, 4, 9, f);
	free(json);
	finish(f, path);
}

static double
now(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/*
 * Runs argv; returns the best wall time in seconds and the peak RSS in
 * KiB.  The output is removed before each run, so that neither tool pays
 * for replacing a file the last run wrote (ext4 flushes the data of a file
 * renamed over another).
 */
static double
run_cpu(char *const argv[], const char *out, long *peak_kib, double *cpu)
{
	double best = 1e30;
	int r;

	*peak_kib = 0;
	*cpu = 1e30;
	for (r = 0; r < RUNS; r++) {
		struct rusage ru;
		double t0, t;
		int status;
		pid_t pid;

		unlink(out);
		t0 = now();
		pid = fork();

		if (pid == 0) {
			execvp(argv[0], argv);
			_exit(127);
		}
		if (pid < 0 || wait4(pid, &status, 0, &ru) < 0 ||
		    !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
			fprintf(stderr, "bench_e2e: %s failed\n", argv[0]);
			exit(1);
		}
		t = now() - t0;
		if (t < best)
			best = t;
		t = (double)ru.ru_utime.tv_sec + (double)ru.ru_stime.tv_sec +
		    ((double)ru.ru_utime.tv_usec +
		    (double)ru.ru_stime.tv_usec) * 1e-6;
		if (t < *cpu)
			*cpu = t;
		if (ru.ru_maxrss > *peak_kib)
			*peak_kib = ru.ru_maxrss;
	}
	return best;
}

/* The same, the CPU time left out. */
static double
run(char *const argv[], const char *out, long *peak_kib)
{
	double cpu;

	return run_cpu(argv, out, peak_kib, &cpu);
}

/*
 * An OBJ rotation's CPU time (user and system, both threads) against the
 * floor bench_floor measures on the same file: its numbers parsed and
 * formatted, nothing else.
 */
static void
bench_obj_floor(char *quatrot, char *floor, char *in, char *out,
    const char *name)
{
	char opt_r[] = "-r", angle[] = "1,2,3:37", opt_o[] = "-o";
	char *rotate[] = { quatrot, opt_r, angle, opt_o, out, in, NULL };
	char cmd[8192];
	double cpu, floor_cpu;
	long kq;
	FILE *p;

	snprintf(cmd, sizeof(cmd), "'%s' '%s'", floor, in);
	if ((p = popen(cmd, "r")) == NULL || fscanf(p, "%lf", &floor_cpu) != 1 ||
	    pclose(p) != 0 || !(floor_cpu > 0)) {
		printf("BENCH %s_floor skipped (bench_floor failed)\n", name);
		return;
	}
	run_cpu(rotate, out, &kq, &cpu);
	printf("BENCH %s_quatrot_cpu %.3f s\n", name, cpu);
	printf("BENCH %s_floor_cpu %.3f s\n", name, floor_cpu);
	printf("BENCH %s_cpu_vs_floor %.2f ratio\n", name, cpu / floor_cpu);
	fflush(stdout);
}

static void
bench(char *quatrot, char *in, char *out, const char *name)
{
	char opt_r[] = "-r", angle[] = "1,2,3:37", opt_o[] = "-o", cp[] = "cp";
	char *rotate[] = { quatrot, opt_r, angle, opt_o, out, in, NULL };
	char *copy[] = { cp, in, out, NULL };
	struct stat st;
	double tq, tc, mb;
	long kq, kc;

	if (stat(in, &st) != 0)
		exit(1);
	/* A forked child's peak RSS counts the pages it shared with this
	 * process before exec: give the generator's memory back first. */
	malloc_trim(0);
	mb = (double)st.st_size / 1e6;
	tq = run(rotate, out, &kq);
	tc = run(copy, out, &kc);
	printf("BENCH %s_size %.1f MB\n", name, mb);
	printf("BENCH %s_quatrot_time %.3f s\n", name, tq);
	printf("BENCH %s_quatrot_throughput %.0f MB/s\n", name, mb / tq);
	printf("BENCH %s_quatrot_peak_rss %.1f MB\n", name, (double)kq / 1024);
	printf("BENCH %s_cp_time %.3f s\n", name, tc);
	printf("BENCH %s_vs_cp %.2f ratio\n", name, tq / tc);
	/* A GLB is read whole (the file's size plus 64 MB at most);
	 * OBJ and PLY stream, so their peak RSS above says it all. */
	if (strstr(name, "glb") != NULL)
		printf("BENCH %s_peak_rss_beyond_file %.1f MB\n", name,
		    (double)kq / 1024 - (double)st.st_size / (1024 * 1024));
	fflush(stdout);
}

/*
 * A conversion into GLB (issue 10's figures): quatrot against trimesh's
 * load, apply_transform and export of the same file, when python3 has
 * trimesh, each timed whole (trimesh's interpreter start included, as a
 * user runs it), with the peak RSS against the GLB's size.
 */
static void
bench_convert(char *quatrot, char *in, char *out, const char *name)
{
	char opt_r[] = "-r", angle[] = "x:-90", opt_o[] = "-o";
	char python[] = "python3", opt_c[] = "-c";
	char script[] = "import sys, numpy, trimesh\n"
	    "m = trimesh.load(sys.argv[1], process=False, force='mesh')\n"
	    "m.apply_transform(trimesh.transformations.rotation_matrix("
	    "-numpy.pi / 2, [1, 0, 0]))\n"
	    "m.export(sys.argv[2])\n";
	char probe[] = "import trimesh";
	char *rotate[] = { quatrot, opt_r, angle, opt_o, out, in, NULL };
	char *other[] = { python, opt_c, script, in, out, NULL };
	struct stat st;
	double tq, tt;
	long kq, kt;
	int status;
	pid_t pid;

	malloc_trim(0);
	tq = run(rotate, out, &kq);
	if (stat(out, &st) != 0)
		exit(1);
	printf("BENCH %s_quatrot_time %.3f s\n", name, tq);
	printf("BENCH %s_output_size %.1f MB\n", name,
	    (double)st.st_size / 1e6);
	printf("BENCH %s_quatrot_peak_rss %.1f MB\n", name,
	    (double)kq / 1024);
	printf("BENCH %s_peak_rss_vs_output %.2f ratio\n", name,
	    (double)kq * 1024 / (double)st.st_size);
	fflush(stdout);
	/* trimesh is the test setup's (make deps-python); without it, the
	 * comparison is left out and says so. */
	if ((pid = fork()) == 0) {
		char *argv[] = { python, opt_c, probe, NULL };

		execvp(argv[0], argv);
		_exit(127);
	}
	if (pid < 0 || waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) ||
	    WEXITSTATUS(status) != 0) {
		printf("BENCH %s_trimesh skipped (python3 without trimesh)\n",
		    name);
		return;
	}
	tt = run(other, out, &kt);
	printf("BENCH %s_trimesh_time %.3f s\n", name, tt);
	printf("BENCH %s_trimesh_peak_rss %.1f MB\n", name,
	    (double)kt / 1024);
	printf("BENCH %s_trimesh_vs_quatrot %.1f ratio\n", name, tt / tq);
	fflush(stdout);
}

int
main(int argc, char *argv[])
{
	static const size_t sizes[] = { 1000000, 5000000 };
	char in[4096], out[4096], name[64];
	size_t i;

	if (argc != 3 && argc != 4) {
		fprintf(stderr, "usage: bench_e2e QUATROT_BINARY SCRATCH "
		    "[BENCH_FLOOR]\n");
		return 2;
	}
	for (i = 0; i < sizeof(sizes) / sizeof(sizes[0]); i++) {
		size_t n = sizes[i];

		snprintf(in, sizeof(in), "%s/mesh%zum.ply", argv[2], n / 1000000);
		snprintf(out, sizeof(out), "%s/out.ply", argv[2]);
		snprintf(name, sizeof(name), "e2e_ply_%zum", n / 1000000);
		write_ply(in, n);
		bench(argv[1], in, out, name);
		if (n == 1000000) {
			snprintf(out, sizeof(out), "%s/out.glb", argv[2]);
			bench_convert(argv[1], in, out, "convert_ply_glb_1m");
			unlink(out);
		}
		unlink(in);
		snprintf(in, sizeof(in), "%s/mesh%zum.obj", argv[2], n / 1000000);
		snprintf(out, sizeof(out), "%s/out.obj", argv[2]);
		snprintf(name, sizeof(name), "e2e_obj_%zum", n / 1000000);
		write_obj(in, n);
		bench(argv[1], in, out, name);
		if (argc == 4)
			bench_obj_floor(argv[1], argv[3], in, out, name);
		if (n == 1000000) {
			unlink(out);
			snprintf(out, sizeof(out), "%s/out.glb", argv[2]);
			bench_convert(argv[1], in, out, "convert_obj_glb_1m");
		}
		unlink(in);
		unlink(out);
		snprintf(in, sizeof(in), "%s/mesh%zum.glb", argv[2], n / 1000000);
		snprintf(out, sizeof(out), "%s/out.glb", argv[2]);
		snprintf(name, sizeof(name), "e2e_glb_%zum", n / 1000000);
		write_glb(in, n);
		bench(argv[1], in, out, name);
		unlink(in);
		unlink(out);
	}
	/* Issue 10's figures on a mesh whose every vertex is in a face: the
	 * meshes above leave half of theirs out of every face, which a GLB
	 * then holds without normals. */
	for (i = 0; i < 2; i++) {
		snprintf(in, sizeof(in), "%s/grid.%s", argv[2], i ? "ply" :
		    "obj");
		snprintf(out, sizeof(out), "%s/out.glb", argv[2]);
		write_grid(in, 1000, (int)i);
		bench_convert(argv[1], in, out, i ? "convert_grid_ply_glb_1m" :
		    "convert_grid_obj_glb_1m");
		unlink(in);
		unlink(out);
	}
	snprintf(in, sizeof(in), "%s/parts.glb", argv[2]);
	snprintf(out, sizeof(out), "%s/out.glb", argv[2]);
	write_glb_parts(in, 40000);
	bench(argv[1], in, out, "e2e_glb_40k_parts");
	unlink(in);
	unlink(out);
	return 0;
}
