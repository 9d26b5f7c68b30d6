// Unit tests of glTF loading (include/quatrot/gltf.h, src/gltf/),
// through the C interface only:
//  - every asset of ../shared/corpus/gltf loads (quirks included) and
//    every one of ../shared/corpus/bad/gltf is refused with a message
//    naming a JSON pointer or byte offset (skipped, saying so, when the
//    corpus is absent; $QUATROT_CORPUS overrides the path); the bad
//    files whose buffers have no data are also tried with data added,
//    to see them refused for the reason they were written for;
//  - hostile inputs built here: every truncation of a small valid GLB,
//    GLB chunk layouts, a JSON depth bomb, path escapes through "..",
//    "%2e%2e", absolute paths, schemes and symbolic links (in a
//    temporary folder), data: URIs over the limit or malformed, an
//    accessor count of 4e9, byteStride 256, node cycles, sparse errors;
//  - Draco: Box_Draco.glb and Box.glb in one process with libdraco
//    linked; the KHR_draco_mesh_compression bufferViews are decoded with
//    draco::Decoder and the point counts checked against POSITION.  If
//    libdraco's own tinygltf were bound in place of ours, loading would
//    fail ("FS callback not set") or crash;
//  - and, through the adapter's C++ interface (gltf_edit.hpp), the
//    internal checks run before an output is written: strict JSON with
//    finite numbers, meshopt streams that decode to what was encoded.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <fstream>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <draco/compression/decode.h>
#include <meshoptimizer.h>
#include <nlohmann/json.hpp>

extern "C" {
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
}

#include "gltf_edit.hpp"
#include "gltf_internal.hpp"
#include "quatrot/gltf.h"

namespace fs = std::filesystem;

namespace {

using Bytes = std::vector<unsigned char>;

// ------------------------------------------------------------- helpers

// An asset and the bytes it was loaded from (which must outlive it).
struct Loaded {
	qr_status	 status = QR_ERR_INTERNAL;
	qr_gltf		*g = nullptr;
	qr_diag	 diag;
	Bytes		 bytes;

	Loaded() { std::memset(&diag, 0, sizeof(diag)); }
	~Loaded() { qr_gltf_free(g); }
	Loaded(const Loaded &) = delete;
	Loaded &operator=(const Loaded &) = delete;
};

void
load(Loaded *r, const void *p, size_t n, const char *dir,
    const qr_limits *lim = nullptr)
{
	qr_gltf_free(r->g);
	r->g = nullptr;
	const unsigned char *c = static_cast<const unsigned char *>(p);
	r->bytes.assign(c, c + n);
	std::memset(&r->diag, 0, sizeof(r->diag));
	r->status = qr_gltf_load(r->bytes.data(), n, dir, lim, &r->g,
	    &r->diag);
	if (r->status == QR_OK)
		assert_non_null(r->g);
	else
		assert_null(r->g);
}

void
load_text(Loaded *r, const std::string &s, const char *dir = nullptr,
    const qr_limits *lim = nullptr)
{
	load(r, s.data(), s.size(), dir, lim);
}

bool
read_file(const fs::path &p, Bytes *out)
{
	std::ifstream f(p, std::ios::binary);
	if (!f)
		return false;
	out->assign(std::istreambuf_iterator<char>(f),
	    std::istreambuf_iterator<char>());
	return true;
}

void
write_file(const fs::path &p, const std::string &s)
{
	std::ofstream f(p, std::ios::binary);
	f << s;
	assert_true(f.good());
}

// A refusal names its place: the message starts with a JSON pointer
// ("/...") or "byte N", and the structured fields agree.
void
assert_placed(const Loaded &r)
{
	const qr_diag &d = r.diag;
	if (d.has_offset) {
		assert_int_equal(std::strncmp(d.msg, "byte ", 5), 0);
	} else {
		assert_true(d.pointer[0] == '/');
		assert_int_equal(std::strncmp(d.msg, d.pointer,
		    std::strlen(d.pointer)), 0);
	}
}

void
assert_refused(const Loaded &r)
{
	if (r.status != QR_ERR_PARSE && r.status != QR_ERR_UNSUPPORTED)
		fail_msg("expected a refusal, got %s: %s",
		    qr_strerror(r.status), r.diag.msg);
	assert_placed(r);
}

// Refused, with the pointer starting with ptr.
void
assert_refused_at(const Loaded &r, const char *ptr)
{
	assert_refused(r);
	if (std::strncmp(r.diag.msg, ptr, std::strlen(ptr)) != 0)
		fail_msg("expected a refusal at %s, got: %s", ptr,
		    r.diag.msg);
}

void
assert_loads(const Loaded &r)
{
	if (r.status != QR_OK)
		fail_msg("expected success, got %s: %s",
		    qr_strerror(r.status), r.diag.msg);
}

std::string
base64(const Bytes &b)
{
	static const char *abc =
	    "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
	std::string s;
	for (size_t i = 0; i < b.size(); i += 3) {
		uint32_t w = (uint32_t)b[i] << 16;
		if (i + 1 < b.size())
			w |= (uint32_t)b[i + 1] << 8;
		if (i + 2 < b.size())
			w |= b[i + 2];
		s += abc[(w >> 18) & 63];
		s += abc[(w >> 12) & 63];
		s += i + 1 < b.size() ? abc[(w >> 6) & 63] : '=';
		s += i + 2 < b.size() ? abc[w & 63] : '=';
	}
	return s;
}

std::string
data_uri(const Bytes &b)
{
	return "data:application/octet-stream;base64," + base64(b);
}

void
put32(Bytes *b, uint32_t v)
{
	for (int i = 0; i < 4; i++)
		b->push_back((unsigned char)(v >> (8 * i)));
}

// A GLB: header, JSON chunk (padded with spaces), then the given chunks
// (type, data; padded with zeros).
Bytes
make_glb(std::string json,
    const std::vector<std::pair<uint32_t, Bytes>> &chunks)
{
	while (json.size() % 4 != 0)
		json += ' ';
	Bytes out;
	put32(&out, 0x46546C67);	// "glTF"
	put32(&out, 2);
	put32(&out, 0);			// length, set below
	put32(&out, (uint32_t)json.size());
	put32(&out, 0x4E4F534A);	// "JSON"
	out.insert(out.end(), json.begin(), json.end());
	for (const auto &c : chunks) {
		Bytes data = c.second;
		while (data.size() % 4 != 0)
			data.push_back(0);
		put32(&out, (uint32_t)data.size());
		put32(&out, c.first);
		out.insert(out.end(), data.begin(), data.end());
	}
	uint32_t n = (uint32_t)out.size();
	std::memcpy(&out[8], &n, 4);
	return out;
}

constexpr uint32_t CHUNK_BIN = 0x004E4942;

// One triangle: 3 float positions (36 bytes) and 3 ushort indices.
Bytes
triangle_bin()
{
	const float pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
	const uint16_t idx[3] = {0, 1, 2};
	Bytes b(sizeof(pos) + sizeof(idx));
	std::memcpy(b.data(), pos, sizeof(pos));
	std::memcpy(b.data() + sizeof(pos), idx, sizeof(idx));
	return b;
}

// The triangle's JSON; buffer is what goes in "buffers"[0] besides
// byteLength (e.g. "\"uri\":\"a.bin\",").
std::string
triangle_json(const std::string &buffer = "", const std::string &extra = "")
{
	return "{\"asset\":{\"version\":\"2.0\"},"
	    "\"buffers\":[{" + buffer + "\"byteLength\":42}],"
	    "\"bufferViews\":["
	    "{\"buffer\":0,\"byteLength\":36,\"target\":34962},"
	    "{\"buffer\":0,\"byteOffset\":36,\"byteLength\":6,"
	    "\"target\":34963}],"
	    "\"accessors\":["
	    "{\"bufferView\":0,\"componentType\":5126,\"count\":3,"
	    "\"type\":\"VEC3\",\"min\":[0,0,0],\"max\":[1,1,0]},"
	    "{\"bufferView\":1,\"componentType\":5123,\"count\":3,"
	    "\"type\":\"SCALAR\"}],"
	    "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},"
	    "\"indices\":1}]}],"
	    "\"nodes\":[{\"mesh\":0}],\"scenes\":[{\"nodes\":[0]}],"
	    "\"scene\":0" + extra + "}";
}

// The triangle as .gltf with its buffer in a data: URI.
std::string
triangle_gltf(const std::string &extra = "")
{
	return triangle_json("\"uri\":\"" + data_uri(triangle_bin()) + "\",",
	    extra);
}

// Replaces the first occurrence of from in s.
std::string
patch(std::string s, const std::string &from, const std::string &to)
{
	size_t at = s.find(from);
	assert_true(at != std::string::npos);
	return s.replace(at, from.size(), to);
}

fs::path
corpus()
{
	const char *env = std::getenv("QUATROT_CORPUS");
	return env != nullptr ? fs::path(env) : fs::path("../shared/corpus");
}

std::vector<fs::path>
assets(const fs::path &dir)
{
	std::vector<fs::path> out;
	for (const auto &e : fs::recursive_directory_iterator(dir)) {
		std::string ext = e.path().extension().string();
		if (e.is_regular_file() && (ext == ".gltf" || ext == ".glb"))
			out.push_back(e.path());
	}
	std::sort(out.begin(), out.end());
	return out;
}

// True when the corpus holds the folder REL; else says so and returns
// false.  The caller then calls skip(), which leaves the test by longjmp:
// no C++ object may be alive in the test at that point, or its destructor
// never runs (LeakSanitizer reports it), so the path is built only here.
bool
corpus_has(const char *rel)
{
	fs::path dir = corpus() / rel;
	if (fs::is_directory(dir))
		return true;
	std::printf("corpus not found at %s: skipped (set QUATROT_CORPUS)\n",
	    dir.c_str());
	return false;
}

void
load_file(Loaded *r, const fs::path &p)
{
	Bytes b;
	assert_true(read_file(p, &b));
	load(r, b.data(), b.size(), p.parent_path().c_str());
}

// ------------------------------------------------------------ corpus

void
test_corpus_valid_loads(void **)
{
	if (!corpus_has("gltf"))
		skip();
	fs::path dir = corpus() / "gltf";
	size_t n = 0;
	for (const fs::path &p : assets(dir)) {
		Loaded r;
		load_file(&r, p);
		if (r.status != QR_OK)
			fail_msg("%s: %s", p.c_str(), r.diag.msg);
		n++;
	}
	std::printf("%zu assets of %s load\n", n, dir.c_str());
	assert_true(n > 0);
}

void
test_corpus_bad_refused(void **)
{
	if (!corpus_has("bad/gltf"))
		skip();
	fs::path dir = corpus() / "bad" / "gltf";
	size_t n = 0;
	for (const fs::path &p : assets(dir)) {
		Loaded r;
		load_file(&r, p);
		if (r.status != QR_ERR_PARSE && r.status != QR_ERR_UNSUPPORTED)
			fail_msg("%s: not refused (%s)", p.c_str(),
			    qr_strerror(r.status));
		assert_placed(r);
		n++;
	}
	std::printf("%zu assets of %s are refused\n", n, dir.c_str());
	assert_true(n > 0);
}

// Bad files whose buffers have neither uri nor data are refused for
// that first; with zeros as data they must be refused for what they
// were written to show.
void
test_corpus_bad_intended_reasons(void **)
{
	if (!corpus_has("bad/gltf/gltf-validator"))
		skip();
	fs::path dir = corpus() / "bad" / "gltf" / "gltf-validator";
	static const char *const cases[][2] = {
		{"accessor/alignment.gltf", "/accessors/0/byteOffset"},
		{"accessor/invalid_sparse_count_and_stride.gltf",
		    "/accessors/0/sparse/count"},
		{"accessor/matrix_alignment.gltf", "/accessors/0/byteOffset"},
		{"accessor/small_stride.gltf", "/accessors/0"},
		{"buffer_view/zero_bytelength.gltf", "/bufferViews/0/byteLength"},
		{"mesh/accessor_unaligned.gltf",
		    "/meshes/0/primitives/0/attributes/COLOR_0"},
		{"mesh/accessor_without_bytestride.gltf",
		    "/meshes/0/primitives/0/attributes/COLOR_0"},
		{"mesh/bufferview_target_override.gltf",
		    "/meshes/0/primitives/0/indices"},
		{"mesh/indices_bytestride.gltf",
		    "/meshes/0/primitives/0/indices"},
		{"mesh/morph_bufferview_target_override.gltf",
		    "/meshes/0/primitives/0/targets/0/POSITION"},
	};
	for (const auto &c : cases) {
		Bytes b;
		assert_true(read_file(dir / c[0], &b));
		nlohmann::ordered_json j = nlohmann::ordered_json::parse(b.begin(),
		    b.end());
		for (auto &buf : j["buffers"])
			if (!buf.contains("uri"))
				buf["uri"] = data_uri(Bytes(
				    buf["byteLength"].get<size_t>(), 0));
		std::string s = j.dump();
		Loaded r;
		load_text(&r, s);
		if (std::strncmp(r.diag.msg, c[1], std::strlen(c[1])) != 0)
			fail_msg("%s: expected a refusal at %s, got: %s", c[0],
			    c[1], r.diag.msg);
		assert_refused(r);
	}
}

// ----------------------------------------------------------------- GLB

void
test_glb_valid_and_api(void **)
{
	Bytes glb = make_glb(triangle_json(), {{CHUNK_BIN, triangle_bin()}});
	Loaded r;
	load(&r, glb.data(), glb.size(), nullptr);
	assert_loads(r);
	assert_int_equal(qr_gltf_is_glb(r.g), 1);
	assert_int_equal(qr_gltf_count(r.g, QR_GLTF_ACCESSORS), 2);
	assert_int_equal(qr_gltf_layout(r.g).scene, 0);
	// tinygltf's reading agrees, for a GLB and for a data: URI.
	for (const std::string &text : { std::string(glb.begin(), glb.end()),
	    triangle_gltf() }) {
		qr_gltf *x = nullptr;
		qr_diag d{};
		assert_int_equal(qr_gltf_load_with(text.data(), text.size(),
		    nullptr, nullptr, QR_GLTF_CROSS_CHECK, &x, &d), QR_OK);
		qr_gltf_free(x);
	}

	qr_gltf_buffer_info b;
	assert_int_equal(qr_gltf_buffer(r.g, 0, &b), QR_OK);
	assert_int_equal(b.source, QR_GLTF_SOURCE_GLB);
	assert_int_equal(b.byte_length, 42);
	assert_true(b.data_size >= 42);
	assert_int_equal(qr_gltf_buffer(r.g, 1, &b), QR_ERR_USAGE);

	qr_gltf_accessor_info a;
	assert_int_equal(qr_gltf_accessor(r.g, 0, &a), QR_OK);
	assert_int_equal(a.count, 3);
	assert_int_equal(a.components, 3);
	assert_int_equal(a.stride, 12);
	assert_non_null(a.data);
	float x;
	std::memcpy(&x, a.data + 12, 4);	// element 1, x
	assert_true(x == 1.0f);

	qr_gltf_primitive_info p;
	assert_int_equal(qr_gltf_primitive(r.g, 0, 0, &p), QR_OK);
	assert_int_equal(p.indices, 1);
	assert_int_equal(p.draco_buffer_view, -1);
	assert_int_equal(qr_gltf_find_attribute(r.g, 0, 0, -1, "POSITION"), 0);
	assert_int_equal(qr_gltf_find_attribute(r.g, 0, 0, -1, "NORMAL"), -1);

	const std::vector<uint32_t> &roots = qr_gltf_layout(r.g).scenes.at(0);
	assert_int_equal(roots.size(), 1);
	assert_int_equal(roots[0], 0);
	const qrg::LNode &n = qr_gltf_layout(r.g).nodes.at(0);
	assert_int_equal(n.parent, -1);
	assert_int_equal(n.mesh, 0);
	assert_true(n.r[3] == 1.0 && n.s[0] == 1.0);
}

void
test_glb_every_truncation(void **)
{
	Bytes glb = make_glb(triangle_json(), {{CHUNK_BIN, triangle_bin()}});
	for (size_t n = 0; n < glb.size(); n++) {
		// As cut, and with the header's length made to agree, so that
		// the chunk checks are reached too.
		for (int fix = 0; fix < 2; fix++) {
			Bytes cut(glb.begin(), glb.begin() + (long)n);
			if (fix && n >= 12) {
				uint32_t len = (uint32_t)n;
				std::memcpy(&cut[8], &len, 4);
			}
			Loaded r;
			load(&r, cut.data(), cut.size(), nullptr);
			if (r.status == QR_OK)
				fail_msg("truncated to %zu bytes: loaded", n);
			assert_refused(r);
		}
	}
}

void
test_glb_chunks(void **)
{
	std::string js = triangle_json();
	Bytes bin = triangle_bin();
	Loaded r;

	// An unknown chunk after BIN is skipped, as the spec says.
	Bytes g = make_glb(js, {{CHUNK_BIN, bin}, {0x4b4e5558, Bytes(8, 7)}});
	load(&r, g.data(), g.size(), nullptr);
	assert_loads(r);

	// BIN after an unknown chunk: refused.
	g = make_glb(js, {{0x4b4e5558, Bytes(8, 7)}, {CHUNK_BIN, bin}});
	load(&r, g.data(), g.size(), nullptr);
	assert_refused(r);
	assert_true(r.diag.has_offset);

	// Two BIN chunks.
	g = make_glb(js, {{CHUNK_BIN, bin}, {CHUNK_BIN, bin}});
	load(&r, g.data(), g.size(), nullptr);
	assert_refused(r);

	// No BIN chunk for buffer 0.
	g = make_glb(js, {});
	load(&r, g.data(), g.size(), nullptr);
	assert_refused_at(r, "/buffers/0");

	// BIN chunk shorter than byteLength.
	g = make_glb(js, {{CHUNK_BIN, Bytes(bin.begin(), bin.begin() + 36)}});
	load(&r, g.data(), g.size(), nullptr);
	assert_refused_at(r, "/buffers/0/byteLength");

	// Version 1, version 3, trailing garbage, huge chunk length.
	g = make_glb(js, {{CHUNK_BIN, bin}});
	Bytes v = g;
	v[4] = 1;
	load(&r, v.data(), v.size(), nullptr);
	assert_int_equal(r.status, QR_ERR_UNSUPPORTED);
	assert_true(r.diag.has_offset && r.diag.offset == 4);
	v[4] = 3;
	load(&r, v.data(), v.size(), nullptr);
	assert_int_equal(r.status, QR_ERR_PARSE);
	v = g;
	v.push_back(0);
	load(&r, v.data(), v.size(), nullptr);
	assert_refused(r);
	v = g;
	uint32_t huge = 0xfffffff0u;
	std::memcpy(&v[12], &huge, 4);
	load(&r, v.data(), v.size(), nullptr);
	assert_refused(r);
	assert_true(r.diag.has_offset && r.diag.offset == 12);

	// A BOM in the JSON chunk.
	g = make_glb("\xef\xbb\xbf" + js, {{CHUNK_BIN, bin}});
	load(&r, g.data(), g.size(), nullptr);
	assert_refused(r);
	assert_true(r.diag.offset == 20);
}

// ---------------------------------------------------------------- JSON

void
test_json_depth_and_bom(void **)
{
	Loaded r;
	load_text(&r, triangle_gltf());
	assert_loads(r);
	assert_int_equal(qr_gltf_is_glb(r.g), 0);

	// 100000 nested arrays: refused before any parser recurses.
	std::string bomb = patch(triangle_gltf(), "\"asset\":{",
	    "\"extras\":" + std::string(100000, '[') +
	    std::string(100000, ']') + ",\"asset\":{");
	load_text(&r, bomb);
	assert_int_equal(r.status, QR_ERR_UNSUPPORTED);
	assert_true(r.diag.has_offset);

	// Unbalanced, inside and outside strings.
	load_text(&r, patch(triangle_gltf(), "\"asset\":{",
	    "\"extras\":\"" + std::string(1000, '[') + "\",\"asset\":{"));
	assert_loads(r);
	load_text(&r, std::string(100000, '['));
	assert_int_equal(r.status, QR_ERR_UNSUPPORTED);

	// Depth 64 is allowed, 65 is not (the root object counts).
	std::string d63 = patch(triangle_gltf(), "\"asset\":{",
	    "\"extras\":" + std::string(63, '[') + std::string(63, ']') +
	    ",\"asset\":{");
	load_text(&r, d63);
	assert_loads(r);
	qr_limits lim;
	qr_limits_default(&lim);
	lim.value[QR_LIMIT_JSON_DEPTH] = 63;
	load_text(&r, d63, nullptr, &lim);
	assert_int_equal(r.status, QR_ERR_UNSUPPORTED);
	assert_int_equal(r.diag.limit, QR_LIMIT_JSON_DEPTH);
	assert_non_null(std::strstr(r.diag.msg, "json-depth=63"));

	load_text(&r, "\xef\xbb\xbf" + triangle_gltf());
	assert_refused(r);
	assert_true(r.diag.has_offset && r.diag.offset == 0);

	// Duplicate keys where quatrot walks; allowed in extras.
	load_text(&r, patch(triangle_gltf(), "{\"POSITION\":0}",
	    "{\"POSITION\":0,\"POSITION\":0}"));
	assert_refused_at(r, "/meshes/0/primitives/0/attributes/POSITION");
	load_text(&r, patch(triangle_gltf(), "\"asset\":{",
	    "\"extras\":{\"a\":1,\"a\":2},\"asset\":{"));
	assert_loads(r);
	// Keys are compared decoded; the root's own keys are all checked,
	// what lies below members quatrot does not follow is not.
	load_text(&r, patch(triangle_gltf(), "{\"POSITION\":0}",
	    "{\"POSITION\":0,\"POSIT\\u0049ON\":0}"));
	assert_refused_at(r, "/meshes/0/primitives/0/attributes/POSIT"
	    "ION");
	load_text(&r, patch(triangle_gltf(), "\"asset\":{",
	    "\"materials\":[],\"materials\":[],\"asset\":{"));
	assert_refused_at(r, "/materials");
	load_text(&r, patch(triangle_gltf(), "\"asset\":{",
	    "\"materials\":[{\"name\":\"a\",\"name\":\"b\"}],"
	    "\"asset\":{"));
	assert_loads(r);
	// Where a repeated key is allowed, its last value is the one read.
	load_text(&r, patch(triangle_gltf(), "\"asset\":{",
	    "\"images\":[{\"uri\":\"a b.png\",\"uri\":\"data:image/png;"
	    "base64,AA==\"}],\"asset\":{"));
	assert_loads(r);
	qr_gltf_image_info image;
	assert_int_equal(qr_gltf_image(r.g, 0, &image), QR_OK);
	assert_int_equal(image.source, QR_GLTF_IMAGE_DATA);

	// Strings are UTF-8, their escapes whole characters.
	load_text(&r, patch(triangle_gltf(), "\"asset\":{",
	    "\"extras\":\"\xc3\xa9\\ud83d\\ude00\",\"asset\":{"));
	assert_loads(r);
	load_text(&r, patch(triangle_gltf(), "\"asset\":{",
	    "\"extras\":\"\xc3\",\"asset\":{"));
	assert_refused(r);
	assert_non_null(std::strstr(r.diag.msg, "UTF-8"));
	load_text(&r, patch(triangle_gltf(), "\"asset\":{",
	    "\"extras\":\"\\udc00\",\"asset\":{"));
	assert_refused(r);
	assert_non_null(std::strstr(r.diag.msg, "surrogate"));
	load_text(&r, "{\"asset\":{\"version\":\"2.0\"},\x89}");
	assert_refused(r);
	assert_true(r.diag.has_offset && r.diag.offset == 27);
	assert_non_null(std::strstr(r.diag.msg, "found byte 0x89"));

	// Numbers are read as nlohmann reads them: an index is an integer
	// written without fraction or exponent, and not negative.
	static const char *const positions[][2] = {
		{ "0.0", "must be an integer index" },
		{ "-0", "must not be negative" },
		{ "18446744073709551616", "must be an integer index" },
	};
	for (const auto &p : positions) {
		load_text(&r, patch(triangle_gltf(), "{\"POSITION\":0}",
		    std::string("{\"POSITION\":") + p[0] + "}"));
		assert_refused_at(r,
		    "/meshes/0/primitives/0/attributes/POSITION");
		assert_non_null(std::strstr(r.diag.msg, p[1]));
	}
	load_text(&r, patch(triangle_gltf(), "{\"mesh\":0}",
	    "{\"mesh\":0,\"translation\":[1,-2.5e-3,3E2]}"));
	assert_loads(r);
	const qrg::LNode &node = qr_gltf_layout(r.g).nodes.at(0);
	assert_true(node.t[0] == 1 && node.t[1] == -2.5e-3 && node.t[2] == 300);

	load_text(&r, "{\"asset\":{\"version\":\"2.0\"}");
	assert_refused(r);
	load_text(&r, "[]");
	assert_refused(r);
	load_text(&r, "");
	assert_refused(r);
	// Non-finite numbers cannot be written in JSON; 1e309 overflows.
	load_text(&r, patch(triangle_gltf(), "{\"mesh\":0}",
	    "{\"mesh\":0,\"translation\":[1e309,0,0]}"));
	assert_refused_at(r, "/nodes/0/translation/0");
	assert_non_null(std::strstr(r.diag.msg, "1e309 is beyond the range"));
	load_text(&r, patch(triangle_gltf(), "{\"mesh\":0}",
	    "{\"mesh\":0,\"translation\":[NaN,0,0]}"));
	assert_refused(r);
}

// ---------------------------------------------------------------- URIs

struct TempDir {
	fs::path root;	// holds secret.bin and asset/
	fs::path asset;

	TempDir()
	{
		char tmpl[] = "/tmp/quatrot-gltf-test.XXXXXX";
		assert_non_null(mkdtemp(tmpl));
		root = tmpl;
		asset = root / "asset";
		fs::create_directories(asset / "sub");
		Bytes b = triangle_bin();
		std::string bin(b.begin(), b.end());
		write_file(root / "secret.bin", bin);
		write_file(asset / "a.bin", bin);
		write_file(asset / "a b.bin", bin);
		write_file(asset / "a+b.bin", bin);
		write_file(asset / "sub" / "c.bin", bin);
		fs::create_symlink("../secret.bin", asset / "out.bin");
		fs::create_symlink((root / "secret.bin").string(),
		    asset / "abs.bin");
		fs::create_symlink("a.bin", asset / "in.bin");
		fs::create_symlink(asset / "sub", asset / "subdir");
		fs::create_symlink(root, asset / "up");
		assert_int_equal(mkfifo((asset / "fifo.bin").c_str(), 0600), 0);
	}
	~TempDir() { fs::remove_all(root); }
};

// Loads the triangle with buffer uri in t; ok says whether it must
// load.  A refused URI must not make the message tell anything about
// the file it names (here: its size, 42).
void
expect_uri(const TempDir &t, const std::string &uri, bool ok,
    bool quiet = true)
{
	Loaded r;
	std::string json = triangle_json("\"uri\":\"" + uri + "\",");
	load_text(&r, json, t.asset.c_str());
	if (ok) {
		if (r.status != QR_OK)
			fail_msg("uri %s: %s", uri.c_str(), r.diag.msg);
		qr_gltf_buffer_info b;
		assert_int_equal(qr_gltf_buffer(r.g, 0, &b), QR_OK);
		assert_int_equal(b.source, QR_GLTF_SOURCE_FILE);
		assert_non_null(b.path);
		// The file read, by its real path, inside the folder.
		std::string real = fs::canonical(t.asset).string() + "/";
		if (std::strncmp(b.path, real.c_str(), real.size()) != 0)
			fail_msg("uri %s read %s", uri.c_str(), b.path);
		return;
	}
	if (r.status == QR_OK)
		fail_msg("uri %s: loaded", uri.c_str());
	assert_refused_at(r, "/buffers/0/uri");
	if (quiet && std::strstr(r.diag.msg, "42") != nullptr)
		fail_msg("uri %s: %s", uri.c_str(), r.diag.msg);
}

void
test_uri_confinement(void **)
{
	TempDir t;
	expect_uri(t, "a.bin", true);
	expect_uri(t, "./a.bin", true);
	expect_uri(t, "sub/../a.bin", true);
	expect_uri(t, "sub/c.bin", true);
	expect_uri(t, "sub/%2e%2e/a.bin", true);
	expect_uri(t, "a%20b.bin", true);
	expect_uri(t, "a+b.bin", true);		// '+' is not a space
	expect_uri(t, "in.bin", true);		// link inside the folder
	expect_uri(t, "subdir/c.bin", true);

	expect_uri(t, "../secret.bin", false);
	expect_uri(t, "%2e%2e/secret.bin", false);
	expect_uri(t, "%2E%2E/secret.bin", false);
	expect_uri(t, ".%2e/secret.bin", false);
	expect_uri(t, "sub/../../secret.bin", false);
	expect_uri(t, "sub/%2e%2e/%2e%2e/secret.bin", false);
	expect_uri(t, "..%2Fsecret.bin", false);
	expect_uri(t, "..%5Csecret.bin", false);
	expect_uri(t, "..\\\\secret.bin", false);
	expect_uri(t, (t.root / "secret.bin").string(), false);
	expect_uri(t, "//host/secret.bin", false);
	expect_uri(t, "file://" + (t.root / "secret.bin").string(), false);
	expect_uri(t, "http://example.com/a.bin", false);
	expect_uri(t, "C:/a.bin", false);
	expect_uri(t, ":", false);
	expect_uri(t, "out.bin", false);	// link leading outside
	expect_uri(t, "abs.bin", false);	// absolute link outside
	expect_uri(t, "up/secret.bin", false);	// link to the parent
	expect_uri(t, "a%00.bin", false);
	expect_uri(t, "a%zz.bin", false);
	expect_uri(t, "a%2", false);
	expect_uri(t, "a.bin?x", false);
	expect_uri(t, "a.bin#x", false);
	expect_uri(t, "sub", false);		// a folder
	expect_uri(t, ".", false);
	expect_uri(t, "", false);
	expect_uri(t, "fifo.bin", false);	// refused without blocking
	expect_uri(t, "missing.bin", false);

	// No folder (standard input): no external file at all.
	Loaded r;
	load_text(&r, triangle_json("\"uri\":\"a.bin\","), nullptr);
	assert_refused_at(r, "/buffers/0/uri");

	// A file shorter than byteLength; longer is fine (padding).
	write_file(t.asset / "short.bin", std::string(41, '\0'));
	expect_uri(t, "short.bin", false, false);
	write_file(t.asset / "long.bin", std::string(44, '\0'));
	expect_uri(t, "long.bin", true);

	// byteLength 2^40 on a 42-byte file: refused, nothing allocated; a
	// file over the limit: unsupported.
	load_text(&r, patch(triangle_json("\"uri\":\"a.bin\","),
	    "\"byteLength\":42}", "\"byteLength\":1099511627776}"),
	    t.asset.c_str());
	assert_int_equal(r.status, QR_ERR_PARSE);
	assert_refused_at(r, "/buffers/0/uri");
	qr_limits lim;
	qr_limits_default(&lim);
	lim.value[QR_LIMIT_BUFFER] = 16;
	load_text(&r, triangle_json("\"uri\":\"a.bin\","), t.asset.c_str(),
	    &lim);
	assert_int_equal(r.status, QR_ERR_UNSUPPORTED);
	assert_int_equal(r.diag.limit, QR_LIMIT_BUFFER);
	assert_refused_at(r, "/buffers/0/uri");

	// Images are never refused for their URIs, only classified.
	std::string img = patch(triangle_json("\"uri\":\"a.bin\","),
	    "\"scene\":0", "\"scene\":0,\"images\":[{\"uri\":\"../secret.bin\"},"
	    "{\"uri\":\"a.bin\"},{\"uri\":\"nothere.png\"},"
	    "{\"uri\":\"http://example.com/x.png\"}]");
	load_text(&r, img, t.asset.c_str());
	assert_loads(r);
	qr_gltf_image_info im;
	assert_int_equal(qr_gltf_image(r.g, 0, &im), QR_OK);
	assert_int_equal(im.source, QR_GLTF_IMAGE_REFUSED);
	assert_int_equal(qr_gltf_image(r.g, 1, &im), QR_OK);
	assert_int_equal(im.source, QR_GLTF_IMAGE_FILE);
	assert_int_equal(qr_gltf_image(r.g, 2, &im), QR_OK);
	assert_int_equal(im.source, QR_GLTF_IMAGE_MISSING);
	assert_int_equal(qr_gltf_image(r.g, 3, &im), QR_OK);
	assert_int_equal(im.source, QR_GLTF_IMAGE_REFUSED);
}

void
test_data_uris(void **)
{
	Loaded r;
	Bytes bin = triangle_bin();
	auto with_uri = [](const std::string &uri, uint64_t len = 42) {
		return patch(triangle_json("\"uri\":\"" + uri + "\","),
		    "\"byteLength\":42}", "\"byteLength\":" +
		    std::to_string(len) + "}");
	};
	std::string b64 = base64(bin);

	load_text(&r, with_uri("data:application/octet-stream;base64," + b64));
	assert_loads(r);
	load_text(&r, with_uri("data:application/gltf-buffer;base64," + b64));
	assert_loads(r);
	qr_gltf_buffer_info b;
	assert_int_equal(qr_gltf_buffer(r.g, 0, &b), QR_OK);
	assert_int_equal(b.source, QR_GLTF_SOURCE_DATA);
	assert_memory_equal(b.data, bin.data(), bin.size());

	// Other types, no base64, broken base64.
	const char *bad[] = {
		"data:text/plain;base64,",
		"data:image/png;base64,",
		"data:application/octet-stream,",
		"data:APPLICATION/octet-stream;base64,",
		"data:application/octet-stream;charset=x;base64,",
	};
	for (const char *h : bad) {
		load_text(&r, with_uri(h + b64));
		assert_refused_at(r, "/buffers/0/uri");
	}
	std::string broken[] = {
		b64.substr(0, b64.size() - 1),		// length not x4
		b64.substr(0, 8) + "!" + b64.substr(9),	// bad character
		b64.substr(0, 8) + "=" + b64.substr(9),	// '=' inside
		b64.substr(0, 8) + " " + b64.substr(9),	// whitespace
	};
	for (const std::string &s : broken) {
		load_text(&r, with_uri("data:application/octet-stream;base64," +
		    s));
		assert_refused_at(r, "/buffers/0/uri");
	}

	// Non-zero padding bits: "AB==" and "AAB=" would decode as "AA=="
	// and "AAA=" do.
	load_text(&r, with_uri("data:application/octet-stream;base64,AB==",
	    1));
	assert_refused_at(r, "/buffers/0/uri");
	load_text(&r, with_uri("data:application/octet-stream;base64,AAB=",
	    2));
	assert_refused_at(r, "/buffers/0/uri");

	// Fewer bytes than byteLength; a byteLength of 2^40 on 42 bytes is
	// refused before anything is allocated.
	load_text(&r, with_uri("data:application/octet-stream;base64," + b64,
	    43));
	assert_refused(r);
	load_text(&r, with_uri("data:application/octet-stream;base64," + b64,
	    (uint64_t)1 << 40));
	assert_int_equal(r.status, QR_ERR_PARSE);
	assert_refused_at(r, "/buffers/0/uri");

	// Over the limits: per buffer and in all.
	qr_limits lim;
	qr_limits_default(&lim);
	lim.value[QR_LIMIT_BUFFER] = 1024;
	Bytes big(4096, 1);
	std::memcpy(big.data(), bin.data(), bin.size());
	load_text(&r, with_uri(data_uri(big)), nullptr, &lim);
	assert_int_equal(r.status, QR_ERR_UNSUPPORTED);
	assert_int_equal(r.diag.limit, QR_LIMIT_BUFFER);
	assert_placed(r);
	qr_limits_default(&lim);
	lim.value[QR_LIMIT_DATA_URI] = 1024;
	load_text(&r, with_uri(data_uri(big)), nullptr, &lim);
	assert_int_equal(r.status, QR_ERR_UNSUPPORTED);
	assert_int_equal(r.diag.limit, QR_LIMIT_DATA_URI);
	assert_placed(r);
	qr_limits_default(&lim);
	lim.value[QR_LIMIT_BUFFERS] = 1024;
	load_text(&r, with_uri(data_uri(big)), nullptr, &lim);
	assert_int_equal(r.status, QR_ERR_UNSUPPORTED);
	assert_int_equal(r.diag.limit, QR_LIMIT_BUFFERS);
	assert_placed(r);
	qr_limits_default(&lim);
	lim.value[QR_LIMIT_INPUT] = 100;
	load_text(&r, triangle_gltf(), nullptr, &lim);
	assert_int_equal(r.status, QR_ERR_UNSUPPORTED);
	assert_int_equal(r.diag.limit, QR_LIMIT_INPUT);
	qr_limits_default(&lim);
	lim.value[QR_LIMIT_JSON] = 100;
	load_text(&r, triangle_gltf(), nullptr, &lim);
	assert_int_equal(r.status, QR_ERR_UNSUPPORTED);
	assert_int_equal(r.diag.limit, QR_LIMIT_JSON);
	// Each limit raised to the asset's need lets it through.
	lim.value[QR_LIMIT_JSON] = triangle_gltf().size();
	lim.value[QR_LIMIT_ACCESSOR] = 3;
	load_text(&r, triangle_gltf(), nullptr, &lim);
	assert_loads(r);
	lim.value[QR_LIMIT_ACCESSOR] = 2;
	load_text(&r, triangle_gltf(), nullptr, &lim);
	assert_int_equal(r.status, QR_ERR_UNSUPPORTED);
	assert_int_equal(r.diag.limit, QR_LIMIT_ACCESSOR);
}

void
test_extensions_and_images(void **)
{
	Loaded r;
	std::string g = triangle_gltf(",\"extensionsUsed\":[\"EXT_x\","
	    "\"KHR_mesh_quantization\"],\"extensionsRequired\":[\"EXT_x\"]");
	load_text(&r, g);
	assert_loads(r);
	size_t at = 9;
	assert_string_equal(qr_gltf_unknown_required(r.g, &at), "EXT_x");
	assert_int_equal(at, 0);
	const std::vector<std::string> &used = qr_gltf_layout(r.g).used;
	assert_true(std::count(used.begin(), used.end(),
	    "KHR_mesh_quantization") == 1);
	assert_true(std::count(used.begin(), used.end(), "EXT_y") == 0);

	// Broken and requiring an unknown extension: unsupported, naming it.
	load_text(&r, patch(g, "{\"mesh\":0}", "{\"mesh\":3}"));
	assert_int_equal(r.status, QR_ERR_UNSUPPORTED);
	assert_refused_at(r, "/extensionsRequired/0");
	assert_non_null(std::strstr(r.diag.msg, "EXT_x"));
	assert_non_null(std::strstr(r.diag.msg, "/nodes/0/mesh"));

	// Images: data: (well formed or not), bufferView, both, neither --
	// none of it is quatrot's business.
	Bytes png = {0x89, 'P', 'N', 'G', 13, 10, 26, 10, 0, 0, 0, 0};
	// A buffer of 12 bytes: a bufferView (0) for images, no mesh.
	std::string gi = "{\"asset\":{\"version\":\"2.0\"},"
	    "\"buffers\":[{\"uri\":\"" + data_uri(png) + "\","
	    "\"byteLength\":12}],"
	    "\"bufferViews\":[{\"buffer\":0,\"byteLength\":12}],"
	    "\"images\":[{\"uri\":\"data:image/png;base64," + base64(png) +
	    "\"},{\"uri\":\"data:image/png;base64,@@@\"},"
	    "{\"bufferView\":0,\"mimeType\":\"image/png\"},"
	    "{\"bufferView\":0,\"uri\":\"x.png\"},{},{\"bufferView\":99}]}";
	load_text(&r, gi);
	assert_loads(r);
	qr_gltf_image_info im;
	assert_int_equal(qr_gltf_image(r.g, 0, &im), QR_OK);
	assert_int_equal(im.source, QR_GLTF_IMAGE_DATA);
	assert_int_equal(qr_gltf_image(r.g, 2, &im), QR_OK);
	assert_int_equal(im.source, QR_GLTF_IMAGE_VIEW);
	assert_int_equal(im.buffer_view, 0);
	assert_int_equal(qr_gltf_image(r.g, 1, &im), QR_OK);
	assert_int_equal(im.source, QR_GLTF_IMAGE_DATA);
	assert_int_equal(qr_gltf_image(r.g, 5, &im), QR_OK);
	assert_int_equal(im.source, QR_GLTF_IMAGE_REFUSED);
	assert_int_equal(qr_gltf_image(r.g, 6, &im), QR_ERR_USAGE);

	// ... but an image's bytes may not be vertex data as well.
	load_text(&r, triangle_gltf(",\"images\":[{\"bufferView\":0,"
	    "\"mimeType\":\"image/png\"}]"));
	assert_refused_at(r, "/images/0/bufferView");
}

// ----------------------------------------------------- ranges, graph

void
test_ranges(void **)
{
	Loaded r;
	std::string g = triangle_gltf();

	// count 4e9: as an integer the data overflows its view; as a
	// float it is not an integer at all.
	load_text(&r, patch(g, "\"count\":3,\"type\":\"VEC3\"",
	    "\"count\":4000000000,\"type\":\"VEC3\""));
	assert_refused_at(r, "/accessors/0");
	load_text(&r, patch(g, "\"count\":3,\"type\":\"VEC3\"",
	    "\"count\":4e9,\"type\":\"VEC3\""));
	assert_refused_at(r, "/accessors/0/count");
	load_text(&r, patch(g, "\"count\":3,\"type\":\"VEC3\"",
	    "\"count\":18446744073709551615,\"type\":\"VEC3\""));
	assert_refused_at(r, "/accessors/0");
	load_text(&r, patch(g, "\"count\":3,\"type\":\"VEC3\"",
	    "\"count\":0,\"type\":\"VEC3\""));
	assert_refused_at(r, "/accessors/0/count");

	// byteStride 252 + 4, 252 (ok where it fits), 2, -4, 0.
	std::string stride = patch(g, "{\"buffer\":0,\"byteLength\":36,",
	    "{\"buffer\":0,\"byteLength\":36,\"byteStride\":256,");
	load_text(&r, stride);
	assert_refused_at(r, "/bufferViews/0/byteStride");
	load_text(&r, patch(stride, "256", "-4"));
	assert_refused_at(r, "/bufferViews/0/byteStride");
	load_text(&r, patch(stride, "256", "0"));
	assert_refused_at(r, "/bufferViews/0/byteStride");
	load_text(&r, patch(stride, "256", "12"));
	assert_loads(r);
	load_text(&r, patch(stride, "256", "16"));
	assert_refused_at(r, "/accessors/0");	// 16 * 2 + 12 > 36

	// Offsets past the buffer, with and without 64-bit wrap.
	load_text(&r, patch(g, "\"byteOffset\":36,", "\"byteOffset\":40,"));
	assert_refused_at(r, "/bufferViews/1/byteLength");
	load_text(&r, patch(g, "\"byteOffset\":36,",
	    "\"byteOffset\":18446744073709551612,"));
	assert_refused_at(r, "/bufferViews/1/byteOffset");
	load_text(&r, patch(g, "{\"bufferView\":1,",
	    "{\"bufferView\":1,\"byteOffset\":18446744073709551614,"));
	assert_refused_at(r, "/accessors/1");

	// Indices past the vertices, and references out of range.
	load_text(&r, patch(g, "\"count\":3,\"type\":\"VEC3\"",
	    "\"count\":2,\"type\":\"VEC3\""));
	assert_refused_at(r, "/meshes/0/primitives/0/indices");
	load_text(&r, patch(g, "{\"POSITION\":0}", "{\"POSITION\":7}"));
	assert_refused_at(r, "/meshes/0/primitives/0/attributes/POSITION");
	load_text(&r, patch(g, "{\"mesh\":0}", "{\"mesh\":1}"));
	assert_refused_at(r, "/nodes/0/mesh");
	load_text(&r, patch(g, "{\"buffer\":0,\"byteLength\":36",
	    "{\"buffer\":4294967296,\"byteLength\":36"));
	assert_refused_at(r, "/bufferViews/0/buffer");
	load_text(&r, patch(g, "\"scene\":0", "\"scene\":-1"));
	assert_refused_at(r, "/scene");
	load_text(&r, patch(g, "\"componentType\":5126",
	    "\"componentType\":5124"));
	assert_refused_at(r, "/accessors/0/componentType");

	// A NaN in float data.
	Bytes nan = triangle_bin();
	float q = std::nanf("");
	std::memcpy(nan.data() + 16, &q, 4);
	load_text(&r, triangle_json("\"uri\":\"" + data_uri(nan) + "\","));
	assert_refused_at(r, "/accessors/0");
}

// A mesh large enough that the loader's data scans go block by block
// (4096 values a block): n vertices of float positions, packed or
// interleaved with normals (stride 24), and 3n indices of the given
// component type.  bad_float is the float value index (element * 3 +
// component) to make NaN, or -1; bad_index the index to make n, or -1.
Bytes
large_glb(uint32_t n, bool interleaved, uint32_t index_type,
    long bad_float, long bad_index)
{
	uint32_t isize = index_type == 5121 ? 1 : index_type == 5123 ? 2 : 4;
	uint32_t stride = interleaved ? 24 : 12;
	uint64_t vbytes = (uint64_t)n * stride, ibytes = 3ull * n * isize;
	Bytes bin(vbytes + ibytes + 3, 0);
	for (uint32_t e = 0; e < n; e++)
		for (uint32_t c = 0; c < 3; c++) {
			float v = (float)((e * 7 + c) % 101) - 50.0f;
			if (bad_float == (long)(3 * e + c))
				v = std::nanf("");
			std::memcpy(&bin[e * stride + 4 * c], &v, 4);
		}
	for (uint64_t k = 0; k < 3ull * n; k++) {
		uint32_t v = bad_index == (long)k ? n : (uint32_t)(k % n);
		std::memcpy(&bin[vbytes + k * isize], &v, isize);
	}
	bin.resize((vbytes + ibytes + 3) / 4 * 4);
	std::string view0 = "{\"buffer\":0,\"byteLength\":" +
	    std::to_string(vbytes) + (interleaved ? ",\"byteStride\":24" :
	    "") + "}";
	std::string js = "{\"asset\":{\"version\":\"2.0\"},"
	    "\"buffers\":[{\"byteLength\":" + std::to_string(bin.size()) +
	    "}],\"bufferViews\":[" + view0 + ",{\"buffer\":0,\"byteOffset\":" +
	    std::to_string(vbytes) + ",\"byteLength\":" +
	    std::to_string(ibytes) + "}],\"accessors\":["
	    "{\"bufferView\":0,\"componentType\":5126,\"count\":" +
	    std::to_string(n) + ",\"type\":\"VEC3\",\"min\":[-50,-50,-50],"
	    "\"max\":[50,50,50]},{\"bufferView\":1,\"componentType\":" +
	    std::to_string(index_type) + ",\"count\":" +
	    std::to_string(3ull * n) + ",\"type\":\"SCALAR\"}],"
	    "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},"
	    "\"indices\":1}]}],\"nodes\":[{\"mesh\":0}],"
	    "\"scenes\":[{\"nodes\":[0]}]}";
	return make_glb(js, {{CHUNK_BIN, bin}});
}

// The loader's scans for non-finite floats and indices out of range
// find the first bad value wherever it is: in the first or last value,
// on both sides of a block boundary, in the tail after the last whole
// block, and with the data packed or interleaved.
void
test_large_data_scans(void **)
{
	Loaded r;
	const uint32_t n = 5000;	// 15000 floats and indices: 3 blocks + tail
	const long floats[] = {0, 1, 4095, 4096, 4097, 8191, 12288, 14999};
	for (int interleaved = 0; interleaved < 2; interleaved++) {
		Bytes glb = large_glb(n, interleaved, 5125, -1, -1);
		load(&r, glb.data(), glb.size(), nullptr);
		assert_loads(r);
		for (long f : floats) {
			glb = large_glb(n, interleaved, 5125, f, -1);
			load(&r, glb.data(), glb.size(), nullptr);
			std::string want = "/accessors/0: element " +
			    std::to_string(f / 3) + ", component " +
			    std::to_string(f % 3) + " is not a finite number";
			if (r.status != QR_ERR_PARSE || want != r.diag.msg)
				fail_msg("NaN at %ld (interleaved %d): %s", f,
				    interleaved, r.diag.msg);
		}
	}
	// Index types of one, two and four bytes (one byte: 255 vertices,
	// 765 indices, a tail only; two bytes: 5000 vertices).
	const uint32_t types[] = {5121, 5123, 5125};
	const long indices[] = {0, 4095, 4096, 8192, 12287, 14999};
	for (uint32_t t : types) {
		uint32_t nv = t == 5121 ? 255 : n;
		for (long k : indices) {
			if (k >= 3l * nv)
				continue;
			Bytes glb = large_glb(nv, false, t, -1, k);
			load(&r, glb.data(), glb.size(), nullptr);
			std::string want = "/meshes/0/primitives/0/indices: "
			    "index " + std::to_string(k) + " of accessor 1 is " +
			    std::to_string(nv) + ", " + (t == 5121 ?
			    "the primitive restart value" : "past the " +
			    std::to_string(nv) + " vertices");
			if (r.status != QR_ERR_PARSE || want != r.diag.msg)
				fail_msg("index %ld (type %u): %s", k, t,
				    r.diag.msg);
		}
	}
}

void
test_sparse(void **)
{
	Loaded r;
	// Sparse values replace positions 1 and 2 of an all-zero accessor:
	// indices (ushort) at view 1, values (2 VEC3 floats) at view 0.
	auto sparse = [](const Bytes &bin, const std::string &count) {
		return "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"uri\":\"" +
		    data_uri(bin) + "\",\"byteLength\":28}],"
		    "\"bufferViews\":[{\"buffer\":0,\"byteLength\":24},"
		    "{\"buffer\":0,\"byteOffset\":24,\"byteLength\":4}],"
		    "\"accessors\":[{\"componentType\":5126,\"count\":3,"
		    "\"type\":\"VEC3\",\"sparse\":{\"count\":" + count + ","
		    "\"indices\":{\"bufferView\":1,\"componentType\":5123},"
		    "\"values\":{\"bufferView\":0}}}],"
		    "\"meshes\":[{\"primitives\":[{\"attributes\":"
		    "{\"POSITION\":0}}]}]}";
	};
	auto bytes = [](uint16_t i0, uint16_t i1) {
		Bytes b(28, 0);
		const float v[6] = {1, 2, 3, 4, 5, 6};
		std::memcpy(b.data(), v, 24);
		std::memcpy(b.data() + 24, &i0, 2);
		std::memcpy(b.data() + 26, &i1, 2);
		return b;
	};
	load_text(&r, sparse(bytes(1, 2), "2"));
	assert_loads(r);
	qr_gltf_accessor_info a;
	assert_int_equal(qr_gltf_accessor(r.g, 0, &a), QR_OK);
	assert_int_equal(a.sparse_count, 2);
	assert_null(a.data);
	assert_non_null(a.sparse_values);

	load_text(&r, sparse(bytes(2, 1), "2"));	// not increasing
	assert_refused_at(r, "/accessors/0/sparse/indices");
	load_text(&r, sparse(bytes(1, 1), "2"));	// repeated
	assert_refused_at(r, "/accessors/0/sparse/indices");
	load_text(&r, sparse(bytes(1, 3), "2"));	// >= count
	assert_refused_at(r, "/accessors/0/sparse/indices");
	load_text(&r, sparse(bytes(1, 2), "4"));	// > count
	assert_refused_at(r, "/accessors/0/sparse/count");
	load_text(&r, sparse(bytes(1, 2), "3"));	// values too long
	assert_refused_at(r, "/accessors/0/sparse");
}

void
test_node_graph(void **)
{
	Loaded r;
	std::string g = triangle_gltf();
	auto nodes = [&](const std::string &n, const std::string &scenes) {
		return patch(patch(g, "\"nodes\":[{\"mesh\":0}]",
		    "\"nodes\":" + n), "\"scenes\":[{\"nodes\":[0]}]",
		    "\"scenes\":" + scenes);
	};
	load_text(&r, nodes("[{\"mesh\":0,\"children\":[1]},{\"children\":[2]},"
	    "{}]", "[{\"nodes\":[0]}]"));
	assert_loads(r);
	assert_int_equal(qr_gltf_layout(r.g).nodes.at(2).parent, 1);

	// A cycle without roots, a cycle below a root, a self-child, two
	// parents, a child as a scene root, a repeated child.
	load_text(&r, nodes("[{\"children\":[1]},{\"children\":[0]}]",
	    "[{}]"));
	assert_refused_at(r, "/nodes/");
	load_text(&r, nodes("[{\"children\":[1]},{\"children\":[2]},"
	    "{\"children\":[1]}]", "[{\"nodes\":[0]}]"));
	assert_refused_at(r, "/nodes/");
	load_text(&r, nodes("[{\"children\":[0]}]", "[{}]"));
	assert_refused_at(r, "/nodes/0/children/0");
	load_text(&r, nodes("[{\"children\":[2]},{\"children\":[2]},{}]",
	    "[{}]"));
	assert_refused_at(r, "/nodes/1/children/0");
	load_text(&r, nodes("[{\"children\":[1]},{}]", "[{\"nodes\":[1]}]"));
	assert_refused_at(r, "/scenes/0/nodes/0");
	load_text(&r, nodes("[{\"children\":[1,1]},{}]", "[{}]"));
	assert_refused_at(r, "/nodes/0/children/1");

	// A chain deeper than the node depth limit.
	std::string chain = "[";
	for (int i = 0; i < 2000; i++)
		chain += (i ? "," : "") + std::string("{\"children\":[") +
		    std::to_string(i + 1) + "]}";
	chain += ",{}]";
	load_text(&r, nodes(chain, "[{\"nodes\":[0]}]"));
	assert_int_equal(r.status, QR_ERR_UNSUPPORTED);
	assert_placed(r);

	// Matrix + TRS, a sheared matrix, rotation out of range.
	load_text(&r, nodes("[{\"matrix\":[1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1],"
	    "\"scale\":[1,1,1]}]", "[{}]"));
	assert_refused_at(r, "/nodes/0/matrix");
	load_text(&r, nodes("[{\"matrix\":[1,0,0,0,1,1,0,0,0,0,1,0,0,0,0,1]}]",
	    "[{}]"));
	assert_refused_at(r, "/nodes/0/matrix");
	load_text(&r, nodes("[{\"matrix\":[2,0,0,0,0,0,3,0,0,-1,0,0,5,6,7,1]}]",
	    "[{}]"));
	assert_loads(r);
	load_text(&r, nodes("[{\"rotation\":[0,0,2,0]}]", "[{}]"));
	assert_refused_at(r, "/nodes/0/rotation/2");
}

// A skinned, animated triangle, each piece of data in a buffer and a
// bufferView of its own (buffer, view and accessor k hold piece k):
//   0 POSITION, 1 indices, 2 JOINTS_0, 3 WEIGHTS_0, 4 two inverse bind
//   matrices, 5 animation input (2 keys), 6 translation output,
//   7 rotation output.
// Nodes by default: 0 root of 1 (joint) and 2 (the skinned mesh); 3 a
// joint below 1.
struct Rig {
	std::string nodes = "[{\"children\":[1,2]},{\"children\":[3]},"
	    "{\"mesh\":0,\"skin\":0},{}]";
	std::string skins = "[{\"joints\":[1,3],\"inverseBindMatrices\":4,"
	    "\"skeleton\":1}]";
	std::string samplers = "[{\"input\":5,\"output\":6},"
	    "{\"input\":5,\"output\":7}]";
	std::string channels = "[{\"sampler\":0,\"target\":{\"node\":1,"
	    "\"path\":\"translation\"}},{\"sampler\":1,\"target\":"
	    "{\"node\":3,\"path\":\"rotation\"}}]";
	std::string extra;	// more root members, with a leading comma
	std::vector<std::string> types = {"VEC3", "SCALAR", "VEC4", "VEC4",
	    "MAT4", "SCALAR", "VEC3", "VEC4"};
	std::vector<int> ctypes = {5126, 5123, 5121, 5126, 5126, 5126, 5126,
	    5126};
	std::vector<int> counts = {3, 3, 3, 3, 2, 2, 2, 2};
	std::vector<Bytes> data;

	Rig()
	{
		auto floats = [](std::vector<float> v) {
			Bytes b(v.size() * 4);
			std::memcpy(b.data(), v.data(), b.size());
			return b;
		};
		Bytes tri = triangle_bin();
		data.push_back(Bytes(tri.begin(), tri.begin() + 36));
		data.push_back(Bytes(tri.begin() + 36, tri.end()));
		data.push_back(Bytes(12, 0));
		data.push_back(floats({1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}));
		std::vector<float> id = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0,
		    0, 0, 0, 1};
		std::vector<float> two = id;
		two.insert(two.end(), id.begin(), id.end());
		data.push_back(floats(two));
		data.push_back(floats({0, 1}));
		data.push_back(floats({0, 0, 0, 1, 2, 3}));
		data.push_back(floats({0, 0, 0, 1, 0, 0, 0, 1}));
	}

	std::string json() const
	{
		std::string buffers, views, accessors;
		for (size_t k = 0; k < data.size(); k++) {
			std::string c = k ? "," : "";
			buffers += c + "{\"uri\":\"" + data_uri(data[k]) +
			    "\",\"byteLength\":" + std::to_string(data[k].size()) +
			    "}";
			views += c + "{\"buffer\":" + std::to_string(k) +
			    ",\"byteLength\":" + std::to_string(data[k].size()) +
			    "}";
			accessors += c + "{\"bufferView\":" + std::to_string(k) +
			    ",\"componentType\":" + std::to_string(ctypes[k]) +
			    ",\"count\":" + std::to_string(counts[k]) +
			    ",\"type\":\"" + types[k] + "\"}";
		}
		return "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[" +
		    buffers + "],\"bufferViews\":[" + views + "],"
		    "\"accessors\":[" + accessors + "],\"meshes\":[{"
		    "\"primitives\":[{\"attributes\":{\"POSITION\":0,"
		    "\"JOINTS_0\":2,\"WEIGHTS_0\":3},\"indices\":1}]}],"
		    "\"nodes\":" + nodes + ",\"skins\":" + skins + ","
		    "\"animations\":[{\"samplers\":" + samplers + ","
		    "\"channels\":" + channels + "}],"
		    "\"scenes\":[{\"nodes\":[0]}]" + extra + "}";
	}
};

void
expect_rig(const Rig &rig, const char *refused_at)
{
	Loaded r;
	load_text(&r, rig.json());
	if (refused_at == nullptr)
		assert_loads(r);
	else
		assert_refused_at(r, refused_at);
}

void
test_skins_and_animations(void **)
{
	Rig base;
	expect_rig(base, nullptr);
	{
		Loaded r;
		load_text(&r, base.json());
		assert_int_equal(qr_gltf_layout(r.g).skins.at(0).joints.size(),
		    2);
		const qrg::Layout &lay = qr_gltf_layout(r.g);
		assert_int_equal(lay.animations.at(0).channels.size(), 2);
		qrg::ChannelRef ch = qrg::channel_ref(lay, 0, 1);
		assert_string_equal(ch.channel.path.c_str(), "rotation");
		assert_int_equal(ch.sampler.output, 7);
	}

	Rig g = base;	// joints without a common root
	g.nodes = "[{\"children\":[2]},{},{\"mesh\":0,\"skin\":0},{}]";
	expect_rig(g, "/skins/0/joints");
	g = base;	// skeleton that is not a common root
	g.skins = "[{\"joints\":[1,3],\"skeleton\":3}]";
	expect_rig(g, "/skins/0/skeleton");
	g = base;	// common root above the joints: fine
	g.skins = "[{\"joints\":[1,3],\"skeleton\":0}]";
	expect_rig(g, nullptr);
	g = base;	// repeated joint
	g.skins = "[{\"joints\":[1,1]}]";
	expect_rig(g, "/skins/0/joints/1");
	g = base;	// too few inverse bind matrices
	g.skins = "[{\"joints\":[0,1,3],\"inverseBindMatrices\":4}]";
	expect_rig(g, "/skins/0/inverseBindMatrices");
	g = base;	// not MAT4
	g.skins = "[{\"joints\":[1,3],\"inverseBindMatrices\":7}]";
	expect_rig(g, "/skins/0/inverseBindMatrices");
	g = base;	// not affine: m[3] (last row, first column) = 1
	const float one = 1;
	std::memcpy(g.data[4].data() + 12, &one, 4);
	expect_rig(g, "/skins/0/inverseBindMatrices");
	g = base;	// a joint index beyond the skin's two joints
	g.data[2][5] = 2;
	expect_rig(g, "/meshes/0/primitives/0/attributes/JOINTS_0");

	g = base;	// output count unlike the input's
	g.counts[6] = 3;
	g.data[6].resize(36);
	expect_rig(g, "/animations/0/channels/0/sampler");
	g = base;	// translation output of the wrong type
	g.channels = "[{\"sampler\":1,\"target\":{\"node\":1,"
	    "\"path\":\"translation\"}}]";
	expect_rig(g, "/animations/0/channels/0/sampler");
	g = base;	// the same target twice
	g.channels = "[{\"sampler\":0,\"target\":{\"node\":1,"
	    "\"path\":\"translation\"}},{\"sampler\":0,\"target\":"
	    "{\"node\":1,\"path\":\"translation\"}}]";
	expect_rig(g, "/animations/0/channels/1/target");
	g = base;	// a node with a matrix, animated by TRS
	g.nodes = "[{\"children\":[1,2]},{\"children\":[3],\"matrix\":"
	    "[1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1]},{\"mesh\":0,\"skin\":0},{}]";
	expect_rig(g, "/animations/0/channels/0/target/node");
	g = base;	// weights of a mesh without morph targets
	g.types[6] = "SCALAR";
	g.channels = "[{\"sampler\":0,\"target\":{\"node\":2,"
	    "\"path\":\"weights\"}}]";
	expect_rig(g, "/animations/0/channels/0/target/node");
	g = base;	// CUBICSPLINE needs two keys (and 3 outputs each)
	g.samplers = "[{\"input\":5,\"output\":6,\"interpolation\":"
	    "\"CUBICSPLINE\"},{\"input\":5,\"output\":7}]";
	expect_rig(g, "/animations/0/channels/0/sampler");
	g = base;	// unknown interpolation, path; input not FLOAT
	g.samplers = "[{\"input\":5,\"output\":6,\"interpolation\":"
	    "\"SMOOTH\"},{\"input\":5,\"output\":7}]";
	expect_rig(g, "/animations/0/samplers/0/interpolation");
	g = base;
	g.channels = "[{\"sampler\":0,\"target\":{\"node\":1,"
	    "\"path\":\"skew\"}}]";
	expect_rig(g, "/animations/0/channels/0/target/path");
	g = base;
	g.samplers = "[{\"input\":1,\"output\":6},"
	    "{\"input\":5,\"output\":7}]";
	expect_rig(g, "/animations/0/samplers/0/input");
	g = base;	// an accessor both animation input and vertex data
	g.samplers = "[{\"input\":5,\"output\":6},"
	    "{\"input\":5,\"output\":0}]";
	g.channels = "[{\"sampler\":1,\"target\":{\"node\":1,"
	    "\"path\":\"translation\"}}]";
	expect_rig(g, "/animations/0/samplers/1/output");
	g = base;	// channels without target.node (KHR_animation_pointer):
			// accepted, though tinygltf 2.7.0 drops them
	g.channels = "[{\"sampler\":0,\"target\":{\"path\":\"pointer\","
	    "\"extensions\":{\"KHR_animation_pointer\":{\"pointer\":"
	    "\"/nodes/1/translation\"}}}},{\"sampler\":1,\"target\":"
	    "{\"node\":3,\"path\":\"rotation\"}}]";
	expect_rig(g, nullptr);

	g = base;	// instancing: formats, counts, references
	g.nodes = "[{\"children\":[1,2]},{\"children\":[3]},"
	    "{\"mesh\":0,\"skin\":0},{\"extensions\":{"
	    "\"EXT_mesh_gpu_instancing\":{\"attributes\":{"
	    "\"TRANSLATION\":6,\"ROTATION\":7}}}}]";
	// 6 is also an animation output
	expect_rig(g, "/animations/0/samplers/0/output");
	Rig inst = base;
	inst.samplers = "[{\"input\":5,\"output\":7}]";
	inst.nodes = patch(g.nodes, "\"ROTATION\":7", "\"SCALE\":6");
	inst.channels = "[{\"sampler\":0,\"target\":{\"node\":3,"
	    "\"path\":\"rotation\"}}]";
	expect_rig(inst, nullptr);
	inst.nodes = patch(inst.nodes, "\"SCALE\":6", "\"SCALE\":9");
	expect_rig(inst, "/nodes/3/extensions/EXT_mesh_gpu_instancing/"
	    "attributes/SCALE");
	inst.nodes = patch(inst.nodes, "\"SCALE\":9", "\"SCALE\":5");
	expect_rig(inst, "/nodes/3/extensions/EXT_mesh_gpu_instancing/"
	    "attributes/SCALE");

	g = base;	// lights: a node's light must exist
	g.nodes = "[{\"children\":[1,2]},{\"children\":[3]},"
	    "{\"mesh\":0,\"skin\":0},{\"extensions\":{"
	    "\"KHR_lights_punctual\":{\"light\":0}}}]";
	expect_rig(g, "/nodes/3/extensions/KHR_lights_punctual/light");
	g.extra = ",\"extensions\":{\"KHR_lights_punctual\":{\"lights\":"
	    "[{\"type\":\"point\"}]}}";
	expect_rig(g, nullptr);

	g = base;	// a skinned node in a scene without its joints
	g.nodes = "[{\"children\":[3]},{},{\"mesh\":0,\"skin\":0},{}]";
	g.skins = "[{\"joints\":[0,3]}]";
	g.channels = "[{\"sampler\":0,\"target\":{\"node\":1,"
	    "\"path\":\"translation\"}}]";
	g.samplers = "[{\"input\":5,\"output\":6}]";
	g.extra = "";
	{
		std::string j = patch(g.json(), "\"scenes\":[{\"nodes\":[0]}]",
		    "\"scenes\":[{\"nodes\":[0]},{\"nodes\":[2]}]");
		Loaded r;
		load_text(&r, j);
		assert_refused_at(r, "/nodes/2/skin");
	}
}

void
test_compression_structure(void **)
{
	Loaded r;
	// Draco: the extension's bufferView and attribute ids; the accessors
	// have no bufferView (zeros until decoded).
	std::string draco = "{\"asset\":{\"version\":\"2.0\"},"
	    "\"buffers\":[{\"uri\":\"" + data_uri(Bytes(16, 0)) +
	    "\",\"byteLength\":16}],\"bufferViews\":[{\"buffer\":0,"
	    "\"byteLength\":16}],\"accessors\":[{\"componentType\":5126,"
	    "\"count\":3,\"type\":\"VEC3\"},{\"componentType\":5123,"
	    "\"count\":3,\"type\":\"SCALAR\"}],\"meshes\":[{"
	    "\"primitives\":[{\"attributes\":{\"POSITION\":0},\"indices\":1,"
	    "\"extensions\":{\"KHR_draco_mesh_compression\":{\"bufferView\":0,"
	    "\"attributes\":{\"POSITION\":0}}}}]}]}";
	load_text(&r, draco);
	assert_loads(r);
	qr_gltf_primitive_info p;
	assert_int_equal(qr_gltf_primitive(r.g, 0, 0, &p), QR_OK);
	assert_int_equal(p.draco_buffer_view, 0);
	assert_int_equal(p.indices, 1);	// hidden from tinygltf, kept here
	assert_int_equal(qr_gltf_draco_attribute(r.g, 0, 0, "POSITION"), 0);
	load_text(&r, patch(draco, "\"bufferView\":0,\"attributes\"",
	    "\"bufferView\":1,\"attributes\""));
	assert_refused_at(r, "/meshes/0/primitives/0/extensions/"
	    "KHR_draco_mesh_compression/bufferView");
	load_text(&r, patch(draco, "\"attributes\":{\"POSITION\":0}}}",
	    "\"attributes\":{\"NORMAL\":1}}}"));
	assert_refused_at(r, "/meshes/0/primitives/0/extensions/"
	    "KHR_draco_mesh_compression/attributes/NORMAL");

	// meshopt: the compressed range, count * byteStride, the fallback.
	std::string meshopt = "{\"asset\":{\"version\":\"2.0\"},"
	    "\"buffers\":[{\"uri\":\"" + data_uri(Bytes(16, 0)) +
	    "\",\"byteLength\":16},{\"byteLength\":36,\"extensions\":{"
	    "\"EXT_meshopt_compression\":{\"fallback\":true}}}],"
	    "\"bufferViews\":[{\"buffer\":1,\"byteLength\":36,"
	    "\"byteStride\":12,\"extensions\":{\"EXT_meshopt_compression\":{"
	    "\"buffer\":0,\"byteLength\":16,\"byteStride\":12,"
	    "\"count\":3,\"mode\":\"ATTRIBUTES\"}}}],"
	    "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,"
	    "\"count\":3,\"type\":\"VEC3\"}],\"meshes\":[{\"primitives\":"
	    "[{\"attributes\":{\"POSITION\":0}}]}]}";
	load_text(&r, meshopt);
	assert_loads(r);
	qr_gltf_buffer_info b;
	assert_int_equal(qr_gltf_buffer(r.g, 1, &b), QR_OK);
	assert_int_equal(b.source, QR_GLTF_SOURCE_NONE);
	assert_null(b.data);
	qr_gltf_accessor_info a;
	assert_int_equal(qr_gltf_accessor(r.g, 0, &a), QR_OK);
	assert_null(a.data);	// compressed: not readable as it is
	load_text(&r, patch(meshopt, "\"count\":3,\"mode\"",
	    "\"count\":4,\"mode\""));
	assert_refused_at(r, "/bufferViews/0/extensions/"
	    "EXT_meshopt_compression/count");
	load_text(&r, patch(meshopt, "\"buffer\":0,\"byteLength\":16,",
	    "\"buffer\":0,\"byteLength\":17,"));
	assert_refused_at(r, "/bufferViews/0/extensions/"
	    "EXT_meshopt_compression/byteLength");
	load_text(&r, patch(meshopt, "\"mode\":\"ATTRIBUTES\"",
	    "\"mode\":\"FANCY\""));
	assert_refused_at(r, "/bufferViews/0/extensions/"
	    "EXT_meshopt_compression/mode");
	// An uncompressed view of the data-less fallback buffer.
	load_text(&r, patch(meshopt, ",\"extensions\":{\"EXT_meshopt_"
	    "compression\":{\"buffer\":0,\"byteLength\":16,\"byteStride\":"
	    "12,\"count\":3,\"mode\":\"ATTRIBUTES\"}}", ""));
	assert_refused_at(r, "/bufferViews/0/buffer");
}

// --------------------------------------------------------------- Draco

// Decodes every KHR_draco_mesh_compression primitive of g and checks
// its point count against its POSITION accessor; returns how many.
size_t
decode_draco(const qr_gltf *g)
{
	size_t decoded = 0;
	for (size_t m = 0; m < qr_gltf_count(g, QR_GLTF_MESHES); m++)
		for (size_t p = 0; p < qr_gltf_primitive_count(g, m); p++) {
			qr_gltf_primitive_info prim;
			assert_int_equal(qr_gltf_primitive(g, m, p, &prim),
			    QR_OK);
			if (prim.draco_buffer_view < 0)
				continue;
			qr_gltf_buffer_view_info v;
			assert_int_equal(qr_gltf_buffer_view(g,
			    (size_t)prim.draco_buffer_view, &v), QR_OK);
			assert_non_null(v.data);
			draco::DecoderBuffer db;
			db.Init(reinterpret_cast<const char *>(v.data),
			    (size_t)v.byte_length);
			draco::Decoder dec;
			auto so = dec.DecodeMeshFromBuffer(&db);
			if (!so.ok())
				fail_msg("mesh %zu primitive %zu: %s", m, p,
				    so.status().error_msg());
			std::unique_ptr<draco::Mesh> mesh =
			    std::move(so).value();
			int64_t pos = qr_gltf_find_attribute(g, m, p, -1,
			    "POSITION");
			assert_true(pos >= 0);
			qr_gltf_accessor_info a;
			assert_int_equal(qr_gltf_accessor(g, (size_t)pos, &a),
			    QR_OK);
			assert_int_equal(mesh->num_points(), a.count);
			int64_t id = qr_gltf_draco_attribute(g, m, p,
			    "POSITION");
			assert_true(id >= 0);
			assert_non_null(mesh->GetAttributeByUniqueId(
			    (uint32_t)id));
			if (prim.indices >= 0) {
				qr_gltf_accessor_info ia;
				assert_int_equal(qr_gltf_accessor(g,
				    (size_t)prim.indices, &ia), QR_OK);
				assert_int_equal((uint64_t)mesh->num_faces() * 3,
				    ia.count);
			}
			decoded++;
		}
	return decoded;
}

void
test_draco_and_plain_glb_in_one_process(void **)
{
	if (!corpus_has("gltf/box/glTF-Binary"))
		skip();
	fs::path box = corpus() / "gltf" / "box" / "glTF-Binary";
	Loaded plain, draco_glb, engine;
	load_file(&plain, box / "Box.glb");
	assert_loads(plain);
	load_file(&draco_glb, box / "Box_Draco.glb");
	assert_loads(draco_glb);
	assert_int_equal(decode_draco(draco_glb.g), 1);
	assert_int_equal(decode_draco(plain.g), 0);

	// The plain one's data is there too, in the same process.
	int64_t pos = qr_gltf_find_attribute(plain.g, 0, 0, -1, "POSITION");
	assert_true(pos >= 0);
	qr_gltf_accessor_info a;
	assert_int_equal(qr_gltf_accessor(plain.g, (size_t)pos, &a), QR_OK);
	assert_int_equal(a.count, 24);
	assert_non_null(a.data);

	fs::path eng = corpus() / "gltf" / "2cylinder-engine-draco" /
	    "2CylinderEngine.gltf";
	load_file(&engine, eng);
	assert_loads(engine);
	assert_true(decode_draco(engine.g) > 1);
	// The synthetic GLB after all that.
	Bytes glb = make_glb(triangle_json(), {{CHUNK_BIN, triangle_bin()}});
	Loaded r;
	load(&r, glb.data(), glb.size(), nullptr);
	assert_loads(r);
}

// The output JSON check: refused (QR_ERR_INTERNAL, "internal check")
// for text that is not strict JSON, or holds more numbers beyond double
// range than the input.
qr_status
json_check(const char *out, const char *in, qr_diag *d)
{
	qrj::Document input;
	std::string error;
	size_t offset;

	assert_true(input.scan(in, 64, &error, &offset));
	*d = qr_diag{};
	qr_status st = qrg::check_output_json(out, input, d);
	if (st != QR_OK)
		assert_non_null(std::strstr(d->msg, "internal check"));
	return st;
}

void
test_internal_checks(void **)
{
	qr_diag d;

	assert_int_equal(json_check("{\"a\":[1,2.5e-3,-0]}", "{}", &d), QR_OK);
	assert_int_equal(json_check("{\"max\":[inf,-inf,0]}", "{}", &d),
	    QR_ERR_INTERNAL);
	assert_int_equal(json_check("{\"a\":NaN}", "{}", &d), QR_ERR_INTERNAL);
	assert_int_equal(json_check("{\"a\":[1,2", "{}", &d), QR_ERR_INTERNAL);
	assert_int_equal(json_check("{\"a\":1} x", "{}", &d), QR_ERR_INTERNAL);
	assert_int_equal(json_check("{\"a\":1e999}", "{}", &d),
	    QR_ERR_INTERNAL);
	// The input's own huge numbers pass through.
	assert_int_equal(json_check("{\"a\":1e999,\"b\":1}", "{\"a\":1e999}",
	    &d), QR_OK);

	// A meshopt stream must decode to the data it was made from.
	std::vector<unsigned char> data(12 * 40);
	for (size_t i = 0; i < data.size(); i++)
		data[i] = (unsigned char)(i * 37 % 251);
	std::vector<unsigned char> enc(meshopt_encodeVertexBufferBound(40, 12));
	size_t n = meshopt_encodeVertexBuffer(enc.data(), enc.size(),
	    data.data(), 40, 12);
	assert_true(n > 0);
	assert_true(qrg::meshopt_round_trip(enc.data(), n, data.data(), 40, 12));
	data[100] ^= 1;
	assert_false(qrg::meshopt_round_trip(enc.data(), n, data.data(), 40,
	    12));
	data[100] ^= 1;
	assert_false(qrg::meshopt_round_trip(enc.data(), n - 1, data.data(),
	    40, 12));
}

} // namespace

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_corpus_valid_loads),
		cmocka_unit_test(test_corpus_bad_refused),
		cmocka_unit_test(test_corpus_bad_intended_reasons),
		cmocka_unit_test(test_glb_valid_and_api),
		cmocka_unit_test(test_glb_every_truncation),
		cmocka_unit_test(test_glb_chunks),
		cmocka_unit_test(test_json_depth_and_bom),
		cmocka_unit_test(test_uri_confinement),
		cmocka_unit_test(test_data_uris),
		cmocka_unit_test(test_extensions_and_images),
		cmocka_unit_test(test_ranges),
		cmocka_unit_test(test_large_data_scans),
		cmocka_unit_test(test_sparse),
		cmocka_unit_test(test_node_graph),
		cmocka_unit_test(test_skins_and_animations),
		cmocka_unit_test(test_compression_structure),
		cmocka_unit_test(test_draco_and_plain_glb_in_one_process),
		cmocka_unit_test(test_internal_checks),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
