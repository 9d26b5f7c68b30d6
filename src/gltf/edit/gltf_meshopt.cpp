// EXT_meshopt_compression: bufferViews decoded with Debian's
// libmeshoptimizer (its vertex codec is lossless and bit-exact), and
// rotated data encoded again into new compressed views.  See
// gltf_edit.hpp.
#include <cstring>
#include <string>

#include <meshoptimizer.h>

#include "gltf_edit.hpp"
#include "gltf_internal.hpp"

namespace qrg {

namespace {

// The text of a member of the view's extension object, or "".
std::string
ext_text(const Context *c, size_t view, const char *key)
{
	const qrj::Value *v = c->doc.at("/bufferViews/" + std::to_string(view) +
	    "/extensions/EXT_meshopt_compression/" + key);

	return v != nullptr ? std::string(c->doc.text(*v)) : "";
}

uint64_t
ext_uint(const Context *c, size_t view, const char *key)
{
	std::string t = ext_text(c, view, key);

	return t.empty() ? 0 : std::stoull(t);
}

} // namespace

qr_status
meshopt_decoded(Context *c, size_t view, const unsigned char **out)
{
	auto it = c->decoded.find(view);

	if (it != c->decoded.end()) {
		*out = it->second.data();
		return QR_OK;
	}
	std::string p = "/bufferViews/" + std::to_string(view) +
	    "/extensions/EXT_meshopt_compression";
	std::string mode = ext_text(c, view, "mode");
	std::string filter = ext_text(c, view, "filter");
	uint64_t buffer = ext_uint(c, view, "buffer");
	uint64_t offset = ext_uint(c, view, "byteOffset");
	uint64_t length = ext_uint(c, view, "byteLength");
	uint64_t stride = ext_uint(c, view, "byteStride");
	uint64_t count = ext_uint(c, view, "count");
	qr_gltf_buffer_info b;

	// The loader checked the extension's fields, its range in its
	// buffer, and count * byteStride = the view's byteLength.
	if (qr_gltf_buffer(c->g, (size_t)buffer, &b) != QR_OK ||
	    b.data == nullptr)
		return QR_ERR_INTERNAL;
	if (mode != "\"ATTRIBUTES\"")
		return fail_at(c->diag, QR_ERR_UNSUPPORTED, p + "/mode",
		    "only ATTRIBUTES data is rotated; nothing was written");
	// Refuse decompression bombs before allocating: a view may decode
	// to 1 MiB, and to meshopt-ratio bytes for each compressed byte
	// beyond that.
	uint64_t ratio = c->g->lim.meshopt_ratio;
	if (count * stride > ratio * length + ((uint64_t)1 << 20))
		return fail_limit(c->diag, QR_LIMIT_MESHOPT_RATIO, ratio,
		    p + "/count", "%llu bytes from %llu compressed ones, "
		    "too many for their size",
		    (unsigned long long)(count * stride),
		    (unsigned long long)length);
	std::vector<unsigned char> &d = c->decoded[view];

	d.resize((size_t)(count * stride));
	if (meshopt_decodeVertexBuffer(d.data(), (size_t)count, (size_t)stride,
	    b.data + offset, (size_t)length) != 0) {
		c->decoded.erase(view);
		return fail_at(c->diag, QR_ERR_PARSE, p, "the compressed data "
		    "does not decode");
	}
	if (filter == "\"OCTAHEDRAL\"" && (stride == 4 || stride == 8))
		meshopt_decodeFilterOct(d.data(), (size_t)count, (size_t)stride);
	else if (filter == "\"QUATERNION\"" && stride == 8)
		meshopt_decodeFilterQuat(d.data(), (size_t)count, (size_t)stride);
	else if (filter == "\"EXPONENTIAL\"")
		meshopt_decodeFilterExp(d.data(), (size_t)count, (size_t)stride);
	else if (!filter.empty() && filter != "\"NONE\"")
		return fail_at(c->diag, QR_ERR_PARSE, p + "/filter",
		    "filter %s does not fit byteStride %llu", filter.c_str(),
		    (unsigned long long)stride);
	*out = d.data();
	return QR_OK;
}

bool
meshopt_round_trip(const unsigned char *stream, size_t n,
    const unsigned char *data, size_t count, size_t stride)
{
	std::vector<unsigned char> back(count * stride);

	return meshopt_decodeVertexBuffer(back.data(), count, stride, stream,
	    n) == 0 && (count == 0 || std::memcmp(back.data(), data,
	    back.size()) == 0);
}

qr_status
meshopt_encoded(Context *c, size_t view, const unsigned char *data,
    size_t count, size_t stride, bool in_place, std::string *ext)
{
	uint32_t buffer = (uint32_t)ext_uint(c, view, "buffer");
	std::vector<unsigned char> out(meshopt_encodeVertexBufferBound(count,
	    stride));
	size_t n = meshopt_encodeVertexBuffer(out.data(), out.size(), data,
	    count, stride);

	// The codec is lossless: the stream must decode to data itself.
	if (n == 0 || !meshopt_round_trip(out.data(), n, data, count, stride))
		return fail_at(c->diag, QR_ERR_INTERNAL, "/bufferViews/" +
		    std::to_string(view), "internal check: the compressed "
		    "rotated data does not decode to itself; nothing was "
		    "written");
	size_t at = c->buffers[buffer].append(out.data(), n);

	c->buffers[buffer].recoded = true;
	if (!in_place) {
		*ext = "{\"buffer\":" + std::to_string(buffer) +
		    ",\"byteOffset\":" + std::to_string(at) +
		    ",\"byteLength\":" + std::to_string(n) +
		    ",\"byteStride\":" + std::to_string(stride) +
		    ",\"count\":" + std::to_string(count) +
		    ",\"mode\":\"ATTRIBUTES\"}";
		return QR_OK;
	}
	// The view keeps its extension object, key order and all: the
	// stream's place and shape change, and the filter, undone when it
	// was decoded, goes.
	const qrj::Value *e = c->doc.at("/bufferViews/" + std::to_string(view) +
	    "/extensions/EXT_meshopt_compression");

	if (e == nullptr)
		return QR_ERR_INTERNAL;
	set_member(&c->doc, *e, "byteOffset", std::to_string(at));
	set_member(&c->doc, *e, "byteLength", std::to_string(n));
	set_member(&c->doc, *e, "byteStride", std::to_string(stride));
	set_member(&c->doc, *e, "count", std::to_string(count));
	c->doc.remove_member(*e, "filter");
	ext->clear();
	return QR_OK;
}

} // namespace qrg
