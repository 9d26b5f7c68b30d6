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

qr_status
meshopt_decode(const qr_gltf *g, size_t view, std::vector<unsigned char> *d,
    qr_diag *diag)
{
	const LView &v = qr_gltf_layout(g).views.at(view);
	const auto &m = v.compressed;
	std::string p = "/bufferViews/" + std::to_string(view) +
	    "/extensions/EXT_meshopt_compression";
	qr_gltf_buffer_info b;

	// The loader checked the extension's fields, its range in its
	// buffer, and count * byteStride = the view's byteLength.
	if (!v.meshopt || qr_gltf_buffer(g, m.buffer, &b) != QR_OK ||
	    b.data == nullptr)
		return QR_ERR_INTERNAL;

	// Refuse decompression bombs before allocating: a view may decode
	// to 1 MiB, and to meshopt-ratio bytes for each compressed byte
	// beyond that.
	uint64_t ratio = g->lim.meshopt_ratio;
	if (m.count * m.stride > ratio * m.length + ((uint64_t)1 << 20))
		return fail_limit(diag, QR_LIMIT_MESHOPT_RATIO, ratio,
		    p + "/count", "%llu bytes from %llu compressed ones, "
		    "too many for their size",
		    (unsigned long long)(m.count * m.stride),
		    (unsigned long long)m.length);
	size_t count = (size_t)m.count, stride = (size_t)m.stride;

	const unsigned char *z = b.data + m.offset;
	size_t zn = (size_t)m.length;
	int bad;

	d->resize(count * stride);
	bad = m.mode == "TRIANGLES" ? meshopt_decodeIndexBuffer(d->data(),
	    count, stride, z, zn) : m.mode == "INDICES" ?
	    meshopt_decodeIndexSequence(d->data(), count, stride, z, zn) :
	    meshopt_decodeVertexBuffer(d->data(), count, stride, z, zn);
	if (bad != 0)
		return fail_at(diag, QR_ERR_PARSE, p, "the compressed data "
		    "does not decode");
	if (m.filter == "OCTAHEDRAL" && (stride == 4 || stride == 8))
		meshopt_decodeFilterOct(d->data(), count, stride);
	else if (m.filter == "QUATERNION" && stride == 8)
		meshopt_decodeFilterQuat(d->data(), count, stride);
	else if (m.filter == "EXPONENTIAL")
		meshopt_decodeFilterExp(d->data(), count, stride);
	else if (m.filter != "NONE")
		return fail_at(diag, QR_ERR_PARSE, p + "/filter",
		    "filter \"%s\" does not fit byteStride %zu",
		    m.filter.c_str(), stride);
	return QR_OK;
}

qr_status
meshopt_decoded(Context *c, size_t view, const unsigned char **out)
{
	auto it = c->decoded.find(view);

	if (qr_gltf_layout(c->g).views.at(view).compressed.mode !=
	    "ATTRIBUTES")
		return fail_at(c->diag, QR_ERR_UNSUPPORTED, "/bufferViews/" +
		    std::to_string(view) + "/extensions/"
		    "EXT_meshopt_compression/mode", "only ATTRIBUTES data is "
		    "rotated");
	if (it == c->decoded.end()) {
		std::vector<unsigned char> d;
		qr_status st = meshopt_decode(c->g, view, &d, c->diag);

		if (st != QR_OK)
			return st;
		it = c->decoded.emplace(view, std::move(d)).first;
	}
	*out = it->second.data();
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
	uint32_t buffer = qr_gltf_layout(c->g).views.at(view).compressed.buffer;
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
