// What the glTF adapter's translation units share; C++ only, never seen
// by the C core.  The C interface is include/quatrot/gltf.h.
//
// Loading goes, in this order (gltf_load.cpp):
//   gltf_container.cpp	GLB container, BOM, JSON nesting depth
//   gltf_json.cpp	JSON -> the qrj index (json_splice.hpp) that the
//			editor splices into, kept in qr_gltf; duplicate
//			keys refused
//   gltf_validate_{get,mesh,scene}.cpp
//			structure of everything quatrot follows, read
//			through JValue (gltf_jvalue.hpp) -> Layout
//			(gltf_validate.hpp declares what they share)
//   gltf_uri.cpp		buffers: data: URIs, files confined to base_dir
//   gltf_tinygltf.cpp	asked for (QR_GLTF_CROSS_CHECK): tinygltf builds
//			its own Model, compared with the Layout
//   gltf_validate_data.cpp
//			data that must be valid before any byte is rotated
//
// The Layout, holding the exact (64-bit) values quatrot checked, is the
// one model of the asset that editing reads; why tinygltf's Model is
// not is said in gltf_tinygltf.cpp.
#ifndef QUATROT_GLTF_INTERNAL_HPP
#define QUATROT_GLTF_INTERNAL_HPP

#include <cstdarg>
#include <cstdint>
#include <exception>
#include <new>
#include <string>
#include <utility>
#include <vector>

#include "gltf_jvalue.hpp"
#include "gltf_tinygltf.hpp"
#include "json_splice.hpp"
#include "quatrot/gltf.h"
#include "quatrot/status.h"

namespace qrg {

using json = nlohmann::ordered_json;

constexpr uint32_t GL_BYTE = 5120;
constexpr uint32_t GL_UNSIGNED_BYTE = 5121;
constexpr uint32_t GL_SHORT = 5122;
constexpr uint32_t GL_UNSIGNED_SHORT = 5123;
constexpr uint32_t GL_UNSIGNED_INT = 5125;
constexpr uint32_t GL_FLOAT = 5126;
constexpr uint32_t GL_ARRAY_BUFFER = 34962;
constexpr uint32_t GL_ELEMENT_ARRAY_BUFFER = 34963;

// The limits of include/quatrot/limits.h that the adapter applies.
struct Limits {
	uint64_t	input;
	uint64_t	json;
	uint64_t	buffer;
	uint64_t	total;
	uint64_t	data_uri;
	uint64_t	accessor;
	uint64_t	draco_ratio;
	uint64_t	draco_symbols;
	uint64_t	meshopt_ratio;
	uint32_t	depth;
	uint32_t	node_depth;
};

Limits		limits_from(const qr_limits *l);

// The depth to scan JSON at once it has passed the loader's json-depth
// check (the input, its parts, and texts built from them): that limit's
// largest value, so that a raised limit never makes a later scan fail.
constexpr size_t RESCAN_DEPTH = 1024;

// Diagnostics: each returns s, having filled d (which may be NULL).
qr_status	fail_at(qr_diag *d, qr_status s, const std::string &ptr,
		    const char *fmt, ...) __attribute__((format(printf, 4, 5)));
qr_status	fail_off(qr_diag *d, qr_status s, uint64_t off,
		    const char *fmt, ...) __attribute__((format(printf, 4, 5)));
// QR_ERR_UNSUPPORTED for going over limit id of value max at ptr: the
// message is "PTR: TEXT: over the limit NAME=MAX", and d->limit is id.
qr_status	fail_limit(qr_diag *d, qr_limit id, uint64_t max,
		    const std::string &ptr, const char *fmt, ...)
		    __attribute__((format(printf, 5, 6)));

// Runs f, a C entry point's body returning a qr_status, where no
// exception may cross into C: std::bad_alloc is QR_ERR_NOMEM, any other
// QR_ERR_INTERNAL with its what() in d.
template <typename F>
qr_status
at_boundary(qr_diag *d, F f)
{
	try {
		return f();
	} catch (const std::bad_alloc &) {
		return QR_ERR_NOMEM;
	} catch (const std::exception &e) {
		return fail_at(d, QR_ERR_INTERNAL, "", "%s", e.what());
	} catch (...) {
		return fail_at(d, QR_ERR_INTERNAL, "", "unexpected exception");
	}
}

// One component of type ctype (5120 ... 5126) at p, as stored: integers
// are not normalized.
double		load_value(uint32_t ctype, const unsigned char *p);

// JSON pointer of member key (escaped as RFC 6901 says) or element i.
std::string	ptr_key(const std::string &base, const std::string &key);
std::string	ptr_idx(const std::string &base, uint64_t i);

// ---- gltf_container.cpp

struct GlbParts {
	const unsigned char	*json = nullptr;
	size_t			 json_len = 0;
	const unsigned char	*bin = nullptr;	// NULL: no BIN chunk
	size_t			 bin_len = 0;
	size_t			 bin_offset = 0;	// of the chunk data
};

// Checks the GLB container in p[0, n) and finds its chunks.
qr_status	glb_split(const unsigned char *p, size_t n, GlbParts *out,
		    qr_diag *d);

// Refuses a UTF-8 byte order mark and JSON nested deeper than
// max_depth, in text p[0, n) that starts at byte base of the input.
qr_status	json_prescan(const unsigned char *p, size_t n, uint64_t base,
		    uint32_t max_depth, qr_diag *d);

// ---- gltf_json.cpp

// Indexes JSON text p[0, n) (already prescanned) into *out, which the
// validator reads through JValue and the editor splices into: strict
// RFC 8259, UTF-8 strings, nested at most max_depth deep, duplicate keys
// refused in the root object and below the top-level members quatrot
// follows, but not below extras.  Offsets in messages count from base.
qr_status	json_read(const unsigned char *p, size_t n, uint64_t base,
		    uint32_t max_depth, qrj::Document *out, qr_diag *d);

// Parses JSON text that json_read() accepted into *out, for tinygltf's
// cross-check: a repeated key keeps its last value; a number beyond
// double range becomes a binary value holding its text.
qr_status	json_parse(const unsigned char *p, size_t n, uint64_t base,
		    uint32_t max_depth, json *out, qr_diag *d);

// Whether JSON number token p[0, n) is beyond double range (strtod, which
// nlohmann uses, overflows).
bool		number_overflows(const unsigned char *p, size_t n);

// ---- gltf_uri.cpp

// What a URI names, once parsed.
struct UriRef {
	enum Kind { DATA, RELATIVE } kind = RELATIVE;
	std::string	mime;		// DATA: media type as written
	bool		base64 = false;	// DATA: ";base64" given
	size_t		payload = 0;	// DATA: offset of the data in the URI
	std::string	path;		// RELATIVE: decoded, normalized, never
					// empty, no "..", no leading "/"
};

// Parses uri (as it is after JSON unescaping).  false with *why set for
// a URI quatrot will not follow.
bool		uri_parse(const std::string &uri, UriRef *out,
		    std::string *why);

// Strict base64 (RFC 4648 alphabet, padding required, no whitespace,
// zero pad bits): the decoded length of s[0, n), or false with *why.
bool		base64_length(const char *s, size_t n, uint64_t *len,
		    std::string *why);
// Decodes s[0, n), which base64_length() accepted, appending to *out.
void		base64_decode(const char *s, size_t n,
		    std::vector<unsigned char> *out);

// Files inside one folder.
class Resolver {
public:
	Resolver() = default;
	~Resolver();
	Resolver(const Resolver &) = delete;
	Resolver &operator=(const Resolver &) = delete;

	// dir NULL: no folder, every lookup is refused.  false if dir does
	// not exist or is not a folder (*why says so).
	bool	open(const char *dir, std::string *why);

	// Where relative path rel leads: QR_OK with *real; QR_ERR_PARSE
	// when refused or missing (*missing then says which), QR_ERR_IO
	// when it cannot be looked up; *why says why.
	qr_status locate(const std::string &rel, std::string *real,
		    std::string *why, bool *missing = nullptr) const;

	// Reads the regular file rel, which must hold at least min_size and
	// at most max_size bytes, into *out.  A larger file is
	// QR_ERR_UNSUPPORTED, read no further, *why being "N bytes".
	qr_status read(const std::string &rel, uint64_t min_size,
		    uint64_t max_size, std::vector<unsigned char> *out,
		    std::string *real, std::string *why) const;

private:
	int		dirfd_ = -1;
	std::string	root_;		// realpath of the folder
	std::string	no_dir_;	// why open() failed
};

// ---- the validator (gltf_validate_*.cpp): what quatrot checked, exactly

enum class Usage : uint8_t { NONE, VERTEX, INDEX, OTHER };
enum class AccUsage : uint8_t {
	NONE, ATTRIBUTE, INDICES, ANIM_INPUT, ANIM_OUTPUT, IBM, INSTANCING
};

struct LBuffer {
	uint64_t		byte_length = 0;
	qr_gltf_source		source = QR_GLTF_SOURCE_NONE;
	bool			has_uri = false;
	std::string		uri;		// as written
	UriRef			ref;		// parsed uri
	const unsigned char	*data = nullptr; // set once loaded
	uint64_t		data_size = 0;
	std::string		path;		// file read
};

struct LView {
	uint32_t		buffer = 0;
	uint64_t		offset = 0, length = 0;
	uint32_t		stride = 0;	// 0: not given
	uint32_t		target = 0;	// 0: not given
	bool			meshopt = false;
	// EXT_meshopt_compression, when meshopt: the compressed range and
	// what it decodes to, as the loader checked them.
	struct {
		uint32_t	buffer = 0;
		uint64_t	offset = 0, length = 0, stride = 0, count = 0;
		std::string	mode, filter;
	} compressed;
	Usage			usage = Usage::NONE;
	const unsigned char	*data = nullptr;
};

struct LAccessor {
	int64_t		view = -1;
	uint64_t	offset = 0, count = 0;
	uint32_t	ctype = 0, csize = 0, ncomp = 0;
	uint32_t	elem_size = 0, stride = 0;
	std::string	type;
	bool		normalized = false;
	bool		has_bounds = false;
	AccUsage	usage = AccUsage::NONE;
	uint64_t	scount = 0;		// sparse; 0 = none
	uint32_t	sidx_type = 0;
	int64_t		sidx_view = -1, sval_view = -1;
	uint64_t	sidx_offset = 0, sval_offset = 0;
	const unsigned char *data = nullptr;	// set once loaded
	const unsigned char *sidx = nullptr, *sval = nullptr;
};

using AttrList = std::vector<std::pair<std::string, uint32_t>>;

struct LPrimitive {
	uint32_t	mode = 4;
	int64_t		indices = -1;
	int64_t		material = -1;
	AttrList	attributes;
	std::vector<AttrList> targets;
	int64_t		draco_view = -1;
	std::vector<std::pair<std::string, int64_t>> draco_attributes;
	uint32_t	joints_sets = 0;	// JOINTS_n / WEIGHTS_n pairs
};

struct LMesh {
	std::vector<LPrimitive> primitives;
	size_t		weights = 0;
	bool		has_weights = false;
	std::vector<double> weight_values;	// default morph weights
};

struct LNode {
	int64_t		parent = -1, mesh = -1, skin = -1, camera = -1;
	std::vector<uint32_t> children;
	bool		has_matrix = false;
	double		matrix[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0,
			    0, 0, 0, 1};
	bool		has_t = false, has_r = false, has_s = false;
	double		t[3] = {0, 0, 0}, r[4] = {0, 0, 0, 1}, s[3] = {1, 1, 1};
	bool		has_weights = false;
	size_t		weights = 0;
	std::vector<double> weight_values;	// its mesh's weights, if given
};

struct LSkin {
	std::vector<uint32_t> joints;
	int64_t		skeleton = -1, ibm = -1;
};

struct LSampler {
	uint32_t	input = 0, output = 0;
	std::string	interpolation = "LINEAR";
};

struct LChannel {
	uint32_t	sampler = 0;
	int64_t		node = -1;
	std::string	path;
};

struct LAnimation {
	std::vector<LSampler> samplers;
	std::vector<LChannel> channels;
};

struct LImage {
	bool		has_uri = false;
	std::string	uri;
	int64_t		view = -1;
	qr_gltf_image_source source = QR_GLTF_IMAGE_MISSING;
	std::string	path, why;
};

struct Layout {
	bool		glb = false;
	std::vector<LBuffer> buffers;
	std::vector<LView> views;
	std::vector<LAccessor> accessors;
	std::vector<LMesh> meshes;
	std::vector<LNode> nodes;
	std::vector<std::vector<uint32_t>> scenes;
	std::vector<LSkin> skins;
	std::vector<LAnimation> animations;
	std::vector<LImage> images;
	size_t		cameras = 0, materials = 0;
	int64_t		scene = -1;
	std::vector<std::string> used, required;
	bool		quantized = false;	// KHR_mesh_quantization used
};

// Checks everything quatrot follows in root, refers to nothing outside
// it but the GLB BIN chunk length (bin NULL: no chunk), and fills *out.
qr_status	validate_structure(JValue root, bool glb,
		    const GlbParts *glb_parts, const Limits &lim, Layout *out,
		    qr_diag *d);

// Once the buffers are loaded (data pointers set): their real lengths,
// then every value that must be valid before anything is rotated.
qr_status	validate_data(Layout &lay, qr_diag *d);

// Known extensions (those extensionsRequired may name).
bool		extension_known(const std::string &name);

// ---- gltf_tinygltf.cpp

// Lets tinygltf 2.7.0, a reader independent of quatrot's, build its own
// model of root and the loaded buffers, and compares it field by field
// with lay: QR_ERR_UNSUPPORTED where tinygltf refuses the asset or reads
// anything quatrot follows differently.  Nothing is kept.
qr_status	tinygltf_cross_check(const json &root, const Layout &lay,
		    const std::vector<std::vector<unsigned char>> &buffers,
		    qr_diag *d);

} // namespace qrg

// The loaded asset (opaque to C): the index of its JSON text, read once
// and shared with the editor; what validation found in it; and the bytes
// of the buffers that are not the GLB BIN chunk (files and data: URIs,
// read through the confined resolver).
struct qr_gltf {
	qrj::Document				doc;
	qrg::Layout				lay;
	qrg::Limits				lim;
	std::vector<std::vector<unsigned char>>	buffer_bytes;
};

const qrg::Layout		&qr_gltf_layout(const struct qr_gltf *g);

namespace qrg {

// Channel c of animation a, and the sampler it names.
struct ChannelRef {
	const LChannel	&channel;
	const LSampler	&sampler;
};

inline ChannelRef
channel_ref(const Layout &lay, size_t a, size_t c)
{
	const LAnimation &an = lay.animations.at(a);
	const LChannel &ch = an.channels.at(c);
	return ChannelRef{ch, an.samplers.at(ch.sampler)};
}

} // namespace qrg

// The index of g's JSON where text is the very text g was loaded from
// (so that an edit can start from it instead of scanning again), else
// NULL.
const qrj::Document	*qr_gltf_document(const struct qr_gltf *g,
			    std::string_view text);

#endif // !QUATROT_GLTF_INTERNAL_HPP
