// Draco streams: their header's counts, decoding, quantization; see
// draco_stream.hpp.
#include <cstring>
#include <memory>
#include <string>

#include <draco/attributes/attribute_octahedron_transform.h>
#include <draco/attributes/attribute_quantization_transform.h>
#include <draco/compression/decode.h>

#include "draco_stream.hpp"

#include <cmath>
#include <vector>

namespace qrd {

namespace {

// A little-endian reader of the stream's leading fields that fails,
// rather than reads, past the end.
class StreamReader {
public:
	StreamReader(const unsigned char *p, size_t n) : p_(p), n_(n) {}
	bool byte(uint64_t *v) { return fixed(1, v); }
	bool fixed(size_t size, uint64_t *v)
	{
		if (n_ - at_ < size)
			return false;
		*v = 0;
		for (size_t i = 0; i < size; i++)
			*v |= (uint64_t)p_[at_ + i] << (8 * i);
		at_ += size;
		return true;
	}
	// An unsigned LEB128 varint of at most 32 bits, as Draco writes.
	bool varint(uint64_t *v)
	{
		*v = 0;
		for (int shift = 0; shift < 35; shift += 7) {
			uint64_t b;
			if (!byte(&b))
				return false;
			*v |= (b & 0x7f) << shift;
			if ((b & 0x80) == 0)
				return *v <= 0xffffffffu;
		}
		return false;
	}
	bool skip(uint64_t size)
	{
		if (n_ - at_ < size)
			return false;
		at_ += size;
		return true;
	}
private:
	const unsigned char *p_;
	size_t n_, at_ = 0;
};

// Skips one metadata element and all of its sub-metadata.  Every
// element below the first is its name then an element of the same form,
// so a count of those still to read is enough (no recursion on input):
// the element's entries (a name, a varint size and that many bytes) and
// a varint count of sub-elements.  Each costs at least two bytes, so a
// stream that lies about its counts runs out of bytes.
bool
skip_metadata_element(StreamReader *r)
{
	uint64_t pending = 1, size;
	for (bool first = true; pending > 0; first = false) {
		uint64_t entries, subs;
		pending--;
		if ((!first && (!r->byte(&size) || !r->skip(size))) ||
		    !r->varint(&entries))
			return false;
		for (uint64_t e = 0; e < entries; e++)
			if (!r->byte(&size) || !r->skip(size) ||
			    !r->varint(&size) || !r->skip(size))
				return false;
		if (!r->varint(&subs))
			return false;
		pending += subs;
	}
	return true;
}

// Sets d's message to what (a parse error) and returns false.
bool
fail(qr_diag *d, const char *what)
{
	qr_diag_set(d, QR_ERR_PARSE, 0, "%s", what);
	return false;
}

} // namespace

std::unique_ptr<draco::PointCloud>
decode(const unsigned char *p, size_t n, bool raw, qr_diag *d)
{
	draco::DecoderBuffer db;
	draco::Decoder decoder;

	db.Init((const char *)p, n);
	if (raw)
		for (int t = 0; t < draco::GeometryAttribute::NAMED_ATTRIBUTES_COUNT;
		    t++)
			decoder.SetSkipAttributeTransform(
			    (draco::GeometryAttribute::Type)t);
	auto so = decoder.DecodePointCloudFromBuffer(&db);

	if (!so.ok()) {
		qr_diag_set(d, QR_ERR_PARSE, 0, "Draco cannot decode the "
		    "stream: %s", so.status().error_msg_string().c_str());
		return nullptr;
	}
	return std::move(so).value();
}

bool
read_counts(const unsigned char *p, size_t n, DracoCounts *out, qr_diag *d)
{
	StreamReader r(p, n);
	uint64_t major, minor, type, method, flags = 0, v;

	if (n < 5 || std::memcmp(p, "DRACO", 5) != 0 || !r.skip(5) ||
	    !r.byte(&major) || !r.byte(&minor) || !r.byte(&type) ||
	    !r.byte(&method)) {
		return fail(d, "no Draco header");
	}
	// Meshes are at 2.2 (the version KHR_draco_mesh_compression names),
	// point clouds at 2.3 since Draco 1.4; Draco reads older streams.
	unsigned version = (unsigned)(major * 256 + minor);
	if (major < 1 || major > 2 || (major == 2 && minor > 3)) {
		qr_diag_set(d, QR_ERR_PARSE, 0, "Draco bitstream version "
		    "%u.%u is not known", (unsigned)major, (unsigned)minor);
		return false;
	}
	if (version >= 0x0103 && !r.fixed(2, &flags)) {
		return fail(d, "the Draco header is cut short");
	}
	if (flags & 0x8000) {
		uint64_t attributes;
		bool ok = r.varint(&attributes);
		for (uint64_t a = 0; ok && a < attributes; a++)
			ok = r.varint(&v) && skip_metadata_element(&r);
		if (!ok || !skip_metadata_element(&r)) {
			return fail(d, "the Draco metadata is malformed");
		}
	}
	// Counts: 32-bit fields before version 2.0, varints since (2.2 for
	// the sequential method).
	auto count = [&](bool varint, uint64_t *c) {
		return varint ? r.varint(c) : r.fixed(4, c);
	};
	bool ok;
	out->mesh = type == 1;
	out->sequential = method == 0;
	if (type == 0) {			// point cloud: int32 points
		ok = r.fixed(4, &out->points);
		out->points_exact = true;
	} else if (type == 1 && method == 0) {	// sequential
		ok = count(version >= 0x0202, &out->faces) &&
		    count(version >= 0x0202, &out->points);
		out->points_exact = true;
	} else if (type == 1 && method == 1) {	// edgebreaker
		// The traversal type, then (before 2.2) a count of new
		// vertices, then the encoded vertices and the faces.
		ok = r.byte(&v) && (version >= 0x0202 ||
		    count(version >= 0x0200, &v)) &&
		    count(version >= 0x0200, &out->points) &&
		    count(version >= 0x0200, &out->faces);
	} else {
		return fail(d, "unknown Draco encoder type or method");
	}
	if (!ok) {
		return fail(d, "the Draco connectivity header is cut short");
	}
	return true;
}

bool
all_finite(const draco::PointCloud &pc, qr_diag *d)
{
	for (int a = 0; a < pc.num_attributes(); a++) {
		const draco::PointAttribute &att = *pc.attribute(a);
		int n = att.num_components();
		std::vector<double> v((size_t)n);

		if (att.data_type() != draco::DT_FLOAT32 &&
		    att.data_type() != draco::DT_FLOAT64)
			continue;
		for (draco::AttributeValueIndex i(0);
		    i < (uint32_t)att.size(); i++) {
			att.ConvertValue<double>(i, (int8_t)n, v.data());
			for (int k = 0; k < n; k++) {
				if (std::isfinite(v[(size_t)k]))
					continue;
				qr_diag_set(d, QR_ERR_PARSE, 0, "Draco "
				    "attribute %d (%s) decodes value %u to one "
				    "that is not a finite number",
				    att.unique_id(),
				    draco::GeometryAttribute::TypeToString(
				    att.attribute_type()).c_str(), i.value());
				return false;
			}
		}
	}
	return true;
}

int
bits_of(const draco::PointAttribute &att)
{
	draco::AttributeQuantizationTransform q;
	draco::AttributeOctahedronTransform o;

	if (q.InitFromAttribute(att))
		return q.quantization_bits();
	if (o.InitFromAttribute(att))
		return o.quantization_bits();
	return -1;
}


} // namespace qrd
