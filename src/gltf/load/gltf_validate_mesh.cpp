// The structural pass over the bytes and the geometry read from them:
// buffers, bufferViews (with EXT_meshopt_compression), accessors (with
// their sparse parts) and meshes (attribute semantics and formats, morph
// targets, KHR_draco_mesh_compression).  Class Structure, whose sections
// these are, is declared in gltf_validate.hpp.
#include <cstring>
#include <map>
#include <set>

#include "gltf_validate.hpp"

namespace qrg {

namespace validation {

namespace {

uint32_t
component_size(uint32_t ctype)
{
	switch (ctype) {
	case GL_BYTE:
	case GL_UNSIGNED_BYTE:
		return 1;
	case GL_SHORT:
	case GL_UNSIGNED_SHORT:
		return 2;
	case GL_UNSIGNED_INT:
	case GL_FLOAT:
		return 4;
	default:
		return 0;
	}
}

uint32_t
type_components(const std::string &type)
{
	static const std::pair<const char *, uint32_t> types[] = {
		{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4},
		{"MAT2", 4}, {"MAT3", 9}, {"MAT4", 16},
	};
	for (const auto &t : types)
		if (type == t.first)
			return t.second;
	return 0;
}

// Element size and tightly packed stride (glTF 2.0 section 3.6.2.4:
// matrix columns start on 4-byte boundaries).
void
element_layout(const std::string &type, uint32_t csize, uint32_t ncomp,
    uint32_t *elem, uint32_t *packed)
{
	if (csize == 1 && type == "MAT2") {
		*elem = 6;
		*packed = 8;
	} else if (csize == 1 && type == "MAT3") {
		*elem = 11;
		*packed = 12;
	} else if (csize == 2 && type == "MAT3") {
		*elem = 22;
		*packed = 24;
	} else {
		*elem = csize * ncomp;
		*packed = *elem;
	}
}

// Parses the n of a "BASE_n" semantic: decimal, no leading zero.
bool
semantic_index(const std::string &s, size_t from, uint32_t *out)
{
	if (from >= s.size() || s.size() - from > 9)
		return false;
	if (s[from] == '0' && s.size() - from > 1)
		return false;
	uint32_t v = 0;
	for (size_t i = from; i < s.size(); i++) {
		if (s[i] < '0' || s[i] > '9')
			return false;
		v = v * 10 + (uint32_t)(s[i] - '0');
	}
	*out = v;
	return true;
}

// A semantic split into base ("POSITION", "TEXCOORD", ... or "_" for
// application-specific) and set index.
struct Semantic {
	std::string	base;
	uint32_t	set = 0;
};

bool
parse_semantic(const std::string &s, bool morph, Semantic *out)
{
	if (!s.empty() && s[0] == '_') {
		out->base = "_";
		return true;
	}
	if (s == "POSITION" || s == "NORMAL" || s == "TANGENT") {
		out->base = s;
		return true;
	}
	static const char *const sets[] = {
		"TEXCOORD", "COLOR", "JOINTS", "WEIGHTS",
	};
	for (const char *b : sets) {
		size_t n = std::strlen(b);
		if (s.size() > n + 1 && s.compare(0, n, b) == 0 &&
		    s[n] == '_' && semantic_index(s, n + 1, &out->set)) {
			if (morph && (std::strcmp(b, "JOINTS") == 0 ||
			    std::strcmp(b, "WEIGHTS") == 0))
				return false;
			out->base = b;
			return true;
		}
	}
	return false;
}

struct Fmt {
	uint32_t	ncomp;		// 0: any of VEC3, VEC4 (COLOR)
	uint32_t	ctype;
	bool		normalized;
};

bool
format_in(const LAccessor &a, const std::vector<Fmt> &ok)
{
	for (const Fmt &f : ok) {
		bool n = f.ncomp == 0 ? (a.ncomp == 3 || a.ncomp == 4) &&
		    a.type != "MAT2" : a.ncomp == f.ncomp && a.type != "MAT2";
		if (n && a.ctype == f.ctype && a.normalized == f.normalized)
			return true;
	}
	return false;
}

// Allowed formats for a vertex attribute (glTF 2.0 section 3.7.2.1,
// morph targets 3.7.2.2, KHR_mesh_quantization).  NULL: any format
// but UNSIGNED_INT (application-specific semantics).
const std::vector<Fmt> *
attribute_formats(const std::string &base, bool morph, bool quant)
{
	static const std::vector<Fmt> position = {{3, GL_FLOAT, false}};
	static const std::vector<Fmt> position_q = {{3, GL_FLOAT, false},
	    {3, GL_BYTE, false}, {3, GL_BYTE, true},
	    {3, GL_UNSIGNED_BYTE, false}, {3, GL_UNSIGNED_BYTE, true},
	    {3, GL_SHORT, false}, {3, GL_SHORT, true},
	    {3, GL_UNSIGNED_SHORT, false}, {3, GL_UNSIGNED_SHORT, true}};
	static const std::vector<Fmt> mposition_q = {{3, GL_FLOAT, false},
	    {3, GL_BYTE, false}, {3, GL_BYTE, true},
	    {3, GL_SHORT, false}, {3, GL_SHORT, true}};
	static const std::vector<Fmt> normal = {{3, GL_FLOAT, false}};
	static const std::vector<Fmt> normal_q = {{3, GL_FLOAT, false},
	    {3, GL_BYTE, true}, {3, GL_SHORT, true}};
	static const std::vector<Fmt> tangent = {{4, GL_FLOAT, false}};
	static const std::vector<Fmt> tangent_q = {{4, GL_FLOAT, false},
	    {4, GL_BYTE, true}, {4, GL_SHORT, true}};
	static const std::vector<Fmt> texcoord = {{2, GL_FLOAT, false},
	    {2, GL_UNSIGNED_BYTE, true}, {2, GL_UNSIGNED_SHORT, true}};
	static const std::vector<Fmt> texcoord_q = {{2, GL_FLOAT, false},
	    {2, GL_UNSIGNED_BYTE, true}, {2, GL_UNSIGNED_SHORT, true},
	    {2, GL_BYTE, false}, {2, GL_BYTE, true},
	    {2, GL_UNSIGNED_BYTE, false}, {2, GL_SHORT, false},
	    {2, GL_SHORT, true}, {2, GL_UNSIGNED_SHORT, false}};
	static const std::vector<Fmt> mtexcoord = {{2, GL_FLOAT, false},
	    {2, GL_BYTE, true}, {2, GL_UNSIGNED_BYTE, true},
	    {2, GL_SHORT, true}, {2, GL_UNSIGNED_SHORT, true}};
	static const std::vector<Fmt> mtexcoord_q = {{2, GL_FLOAT, false},
	    {2, GL_BYTE, true}, {2, GL_UNSIGNED_BYTE, true},
	    {2, GL_SHORT, true}, {2, GL_UNSIGNED_SHORT, true},
	    {2, GL_BYTE, false}, {2, GL_UNSIGNED_BYTE, false},
	    {2, GL_SHORT, false}, {2, GL_UNSIGNED_SHORT, false}};
	static const std::vector<Fmt> color = {{0, GL_FLOAT, false},
	    {0, GL_UNSIGNED_BYTE, true}, {0, GL_UNSIGNED_SHORT, true}};
	static const std::vector<Fmt> mcolor = {{0, GL_FLOAT, false},
	    {0, GL_BYTE, true}, {0, GL_UNSIGNED_BYTE, true},
	    {0, GL_SHORT, true}, {0, GL_UNSIGNED_SHORT, true}};
	static const std::vector<Fmt> joints = {{4, GL_UNSIGNED_BYTE, false},
	    {4, GL_UNSIGNED_SHORT, false}};
	static const std::vector<Fmt> weights = {{4, GL_FLOAT, false},
	    {4, GL_UNSIGNED_BYTE, true}, {4, GL_UNSIGNED_SHORT, true}};
	static const std::vector<Fmt> mtangent = {{3, GL_FLOAT, false}};
	static const std::vector<Fmt> mtangent_q = {{3, GL_FLOAT, false},
	    {3, GL_BYTE, true}, {3, GL_SHORT, true}};

	if (base == "POSITION")
		return morph ? (quant ? &mposition_q : &position) :
		    (quant ? &position_q : &position);
	if (base == "NORMAL")
		return quant ? &normal_q : &normal;
	if (base == "TANGENT")
		return morph ? (quant ? &mtangent_q : &mtangent) :
		    (quant ? &tangent_q : &tangent);
	if (base == "TEXCOORD")
		return morph ? (quant ? &mtexcoord_q : &mtexcoord) :
		    (quant ? &texcoord_q : &texcoord);
	if (base == "COLOR")
		return morph ? &mcolor : &color;
	if (base == "JOINTS")
		return &joints;
	if (base == "WEIGHTS")
		return &weights;
	return nullptr;
}

} // namespace

// ------------------------------------------------------------------ buffers

bool
Structure::buffers()
{
	if (!top_array("buffers", &j_buffers_, true))
		return false;
	if (j_buffers_ == nullptr)
		return true;
	lay_.buffers.resize(j_buffers_->size());
	for (size_t i = 0; i < j_buffers_->size(); i++) {
		JValue o = (*j_buffers_)[i];
		std::string ptr = ptr_idx("/buffers", i);
		LBuffer &b = lay_.buffers[i];

		if (!common(o, ptr))
			return false;
		if (!get_uint(o, ptr, "byteLength", true, 1, UINT64_MAX,
		    &b.byte_length, nullptr))
			return false;
		bool has_uri = false;
		if (!get_string(o, ptr, "uri", false, &b.uri, &has_uri))
			return false;
		b.has_uri = has_uri;
		bool fallback = false;
		JValue ext = member(o, "extensions");
		if (ext != nullptr) {
			JValue m = member(*ext, "EXT_meshopt_compression");
			if (m != nullptr && m->is_object()) {
				JValue f = member(*m, "fallback");
				fallback = f != nullptr && f->is_boolean() &&
				    f->get<bool>();
			}
		}
		// Limits are checked where the bytes are known: here for data:
		// URIs and data-less buffers (decompressing one would allocate
		// byteLength bytes), when read for files.
		std::string p_len = ptr_key(ptr, "byteLength");
		if (!has_uri) {
			if (lay_.glb && i == 0 && parts_ != nullptr &&
			    parts_->bin != nullptr) {
				if (b.byte_length > parts_->bin_len)
					return err(p_len, "%llu bytes, but the "
					    "GLB BIN chunk holds only %zu",
					    (unsigned long long)b.byte_length,
					    parts_->bin_len);
				b.source = QR_GLTF_SOURCE_GLB;
			} else if (fallback) {
				if (b.byte_length > lim_.buffer)
					return err_limit(QR_LIMIT_BUFFER,
					    lim_.buffer, p_len, "%llu bytes",
					    (unsigned long long)b.byte_length);
				b.source = QR_GLTF_SOURCE_NONE;
			} else if (lay_.glb && i == 0) {
				return err(ptr, "no uri and no GLB BIN chunk "
				    "to hold the buffer");
			} else {
				return err(ptr_key(ptr, "uri"), "missing: %s",
				    lay_.glb ? "only buffer 0 can be stored "
				    "in the GLB BIN chunk" : "a .gltf buffer "
				    "needs a uri");
			}
			continue;
		}

		std::string p_uri = ptr_key(ptr, "uri");
		std::string why;
		if (!uri_parse(b.uri, &b.ref, &why))
			return err(p_uri, "%s", why.c_str());
		if (b.ref.kind == UriRef::RELATIVE) {
			b.source = QR_GLTF_SOURCE_FILE;
			continue;
		}
		b.source = QR_GLTF_SOURCE_DATA;
		if (b.ref.mime != "application/octet-stream" &&
		    b.ref.mime != "application/gltf-buffer")
			return err(p_uri, "data: URI of type \"%s\": a buffer "
			    "must be application/octet-stream or "
			    "application/gltf-buffer", b.ref.mime.c_str());
		if (!b.ref.base64)
			return err(p_uri, "data: URI without ;base64");
		uint64_t n = 0;
		if (!base64_length(b.uri.data() + b.ref.payload,
		    b.uri.size() - b.ref.payload, &n, &why))
			return err(p_uri, "%s", why.c_str());
		if (n < b.byte_length)
			return err(p_uri, "data: URI holds %llu bytes, fewer "
			    "than byteLength (%llu)", (unsigned long long)n,
			    (unsigned long long)b.byte_length);
		if (n > lim_.data_uri)
			return err_limit(QR_LIMIT_DATA_URI, lim_.data_uri, p_uri,
			    "data: URI of %llu bytes", (unsigned long long)n);
		if (n > lim_.buffer)
			return err_limit(QR_LIMIT_BUFFER, lim_.buffer, p_uri,
			    "data: URI of %llu bytes", (unsigned long long)n);
		b.data_size = n;
	}
	return true;
}

// -------------------------------------------------------------- bufferViews

bool
Structure::meshopt_view(JValue ext, const std::string &ptr, LView &v)
{
	if (!ext.is_object())
		return err(ptr, "must be an object");
	int64_t buffer;
	uint64_t offset = 0, length = 0, stride = 0, count = 0;
	std::string mode, filter = "NONE";
	bool has_filter = false;
	if (!get_index(ext, ptr, "buffer", true, lay_.buffers.size(),
	    "buffer", &buffer) ||
	    !get_uint(ext, ptr, "byteOffset", false, 0, UINT64_MAX, &offset,
	    nullptr) ||
	    !get_uint(ext, ptr, "byteLength", true, 1, UINT64_MAX, &length,
	    nullptr) ||
	    !get_uint(ext, ptr, "byteStride", true, 1, 256, &stride,
	    nullptr) ||
	    !get_uint(ext, ptr, "count", true, 1, UINT64_MAX, &count,
	    nullptr) ||
	    !get_string(ext, ptr, "mode", true, &mode, nullptr) ||
	    !get_string(ext, ptr, "filter", false, &filter, &has_filter))
		return false;
	if (mode != "ATTRIBUTES" && mode != "TRIANGLES" && mode != "INDICES")
		return err(ptr_key(ptr, "mode"), "unknown mode \"%s\"",
		    mode.c_str());
	if (filter != "NONE" && filter != "OCTAHEDRAL" &&
	    filter != "QUATERNION" && filter != "EXPONENTIAL")
		return err(ptr_key(ptr, "filter"), "unknown filter \"%s\"",
		    filter.c_str());
	if (mode == "ATTRIBUTES" ? stride % 4 != 0 :
	    stride != 2 && stride != 4)
		return err(ptr_key(ptr, "byteStride"), "%llu is not valid for "
		    "mode %s", (unsigned long long)stride, mode.c_str());
	const LBuffer &b = lay_.buffers[(size_t)buffer];
	if (b.source == QR_GLTF_SOURCE_NONE)
		return err(ptr_key(ptr, "buffer"), "buffer %lld has no data "
		    "(it is a fallback buffer)", (long long)buffer);
	uint64_t end;
	if (__builtin_add_overflow(offset, length, &end) ||
	    end > b.byte_length)
		return err(ptr_key(ptr, "byteLength"), "compressed data "
		    "(%llu + %llu bytes) runs past the end of buffer %lld "
		    "(%llu bytes)", (unsigned long long)offset,
		    (unsigned long long)length, (long long)buffer,
		    (unsigned long long)b.byte_length);
	uint64_t total;
	if (__builtin_mul_overflow(count, stride, &total) ||
	    total != v.length)
		return err(ptr_key(ptr, "count"), "count * byteStride must "
		    "equal the bufferView's byteLength (%llu)",
		    (unsigned long long)v.length);
	v.meshopt = true;
	v.compressed.buffer = (uint32_t)buffer;
	v.compressed.offset = offset;
	v.compressed.length = length;
	v.compressed.stride = stride;
	v.compressed.count = count;
	v.compressed.mode = mode;
	v.compressed.filter = filter;
	return true;
}

bool
Structure::buffer_views()
{
	if (!top_array("bufferViews", &j_views_, true))
		return false;
	if (j_views_ == nullptr)
		return true;
	lay_.views.resize(j_views_->size());
	for (size_t i = 0; i < j_views_->size(); i++) {
		JValue o = (*j_views_)[i];
		std::string ptr = ptr_idx("/bufferViews", i);
		LView &v = lay_.views[i];
		int64_t buffer;
		uint64_t stride = 0, target = 0;
		bool has_stride = false, has_target = false;

		if (!common(o, ptr) ||
		    !get_index(o, ptr, "buffer", true, lay_.buffers.size(),
		    "buffer", &buffer) ||
		    !get_uint(o, ptr, "byteOffset", false, 0, UINT64_MAX,
		    &v.offset, nullptr) ||
		    !get_uint(o, ptr, "byteLength", true, 1, UINT64_MAX,
		    &v.length, nullptr) ||
		    !get_uint(o, ptr, "byteStride", false, 4, 252, &stride,
		    &has_stride) ||
		    !get_uint(o, ptr, "target", false, 0, UINT32_MAX, &target,
		    &has_target))
			return false;
		v.buffer = (uint32_t)buffer;
		if (has_stride) {
			if (stride % 4 != 0)
				return err(ptr_key(ptr, "byteStride"),
				    "%llu is not a multiple of 4",
				    (unsigned long long)stride);
			if (stride > v.length)
				return err(ptr_key(ptr, "byteStride"),
				    "%llu is larger than byteLength (%llu)",
				    (unsigned long long)stride,
				    (unsigned long long)v.length);
			v.stride = (uint32_t)stride;
		}
		if (has_target) {
			if (target != GL_ARRAY_BUFFER &&
			    target != GL_ELEMENT_ARRAY_BUFFER)
				return err(ptr_key(ptr, "target"), "%llu is "
				    "neither 34962 (ARRAY_BUFFER) nor 34963 "
				    "(ELEMENT_ARRAY_BUFFER)",
				    (unsigned long long)target);
			if (target == GL_ELEMENT_ARRAY_BUFFER && has_stride)
				return err(ptr_key(ptr, "byteStride"),
				    "index data (target 34963) cannot have a "
				    "byteStride");
			v.target = (uint32_t)target;
			v.usage = target == GL_ARRAY_BUFFER ? Usage::VERTEX :
			    Usage::INDEX;
		}
		const LBuffer &b = lay_.buffers[v.buffer];
		uint64_t end;
		if (v.offset >= b.byte_length)
			return err(ptr_key(ptr, "byteOffset"), "%llu is past "
			    "the end of buffer %u (%llu bytes)",
			    (unsigned long long)v.offset, v.buffer,
			    (unsigned long long)b.byte_length);
		if (__builtin_add_overflow(v.offset, v.length, &end) ||
		    end > b.byte_length)
			return err(ptr_key(ptr, "byteLength"), "%llu + %llu "
			    "bytes run past the end of buffer %u (%llu bytes)",
			    (unsigned long long)v.offset,
			    (unsigned long long)v.length, v.buffer,
			    (unsigned long long)b.byte_length);
		JValue ext = member(o, "extensions");
		JValue m = ext != nullptr ?
		    member(*ext, "EXT_meshopt_compression") : nullptr;
		if (m != nullptr && !meshopt_view(*m, ptr_key(ptr_key(ptr,
		    "extensions"), "EXT_meshopt_compression"), v))
			return false;
		if (!v.meshopt && b.source == QR_GLTF_SOURCE_NONE)
			return err(ptr_key(ptr, "buffer"), "buffer %u has no "
			    "data (an EXT_meshopt_compression fallback buffer) "
			    "and this view is not compressed", v.buffer);
	}
	return true;
}

// --------------------------------------------------------------- accessors

// length bytes at offset in view: alignment and fit.
bool
Structure::accessor_range(const std::string &ptr, uint64_t offset,
    uint32_t csize, uint64_t length, int64_t view)
{
	const LView &v = lay_.views[(size_t)view];
	std::string p_off = ptr_key(ptr, "byteOffset");
	if (offset % csize != 0)
		return err(p_off, "%llu is not a multiple of the component "
		    "size (%u)", (unsigned long long)offset, csize);
	uint64_t total;
	if (__builtin_add_overflow(v.offset, offset, &total) ||
	    total % csize != 0)
		return err(p_off, "bufferView %lld byteOffset + byteOffset "
		    "(%llu) is not a multiple of the component size (%u)",
		    (long long)view, (unsigned long long)total, csize);
	uint64_t end;
	if (__builtin_add_overflow(offset, length, &end) || end > v.length)
		return err(ptr, "data (byteOffset %llu + %llu bytes) runs past "
		    "the end of bufferView %lld (%llu bytes)",
		    (unsigned long long)offset, (unsigned long long)length,
		    (long long)view, (unsigned long long)v.length);
	return true;
}

bool
Structure::accessors()
{
	if (!top_array("accessors", &j_accessors_, true))
		return false;
	if (j_accessors_ == nullptr)
		return true;
	lay_.accessors.resize(j_accessors_->size());
	for (size_t i = 0; i < j_accessors_->size(); i++) {
		JValue o = (*j_accessors_)[i];
		std::string ptr = ptr_idx("/accessors", i);
		LAccessor &a = lay_.accessors[i];
		uint64_t ctype = 0;
		bool has_offset = false;

		if (!common(o, ptr) ||
		    !get_index(o, ptr, "bufferView", false, lay_.views.size(),
		    "bufferView", &a.view) ||
		    !get_uint(o, ptr, "byteOffset", false, 0, UINT64_MAX,
		    &a.offset, &has_offset) ||
		    !get_uint(o, ptr, "componentType", true, 0, UINT32_MAX,
		    &ctype, nullptr) ||
		    !get_uint(o, ptr, "count", true, 1, UINT64_MAX, &a.count,
		    nullptr) ||
		    !get_string(o, ptr, "type", true, &a.type, nullptr) ||
		    !get_bool(o, ptr, "normalized", &a.normalized))
			return false;
		// Before anything loops over the elements: an accessor with
		// no bufferView is all zeros (with its sparse values), so a
		// tiny file could claim any number of them.
		if (a.count > lim_.accessor)
			return err_limit(QR_LIMIT_ACCESSOR, lim_.accessor,
			    ptr_key(ptr, "count"), "%llu elements",
			    (unsigned long long)a.count);
		if (has_offset && a.view < 0)
			return err(ptr_key(ptr, "byteOffset"), "given without "
			    "a bufferView");
		a.ctype = (uint32_t)ctype;
		a.csize = component_size(a.ctype);
		if (a.csize == 0)
			return err(ptr_key(ptr, "componentType"), "%llu is not "
			    "a glTF component type", (unsigned long long)ctype);
		a.ncomp = type_components(a.type);
		if (a.ncomp == 0)
			return err(ptr_key(ptr, "type"), "\"%s\" is not an "
			    "accessor type", a.type.c_str());
		if (a.normalized && (a.ctype == GL_FLOAT ||
		    a.ctype == GL_UNSIGNED_INT))
			return err(ptr_key(ptr, "normalized"), "only BYTE, "
			    "UNSIGNED_BYTE, SHORT and UNSIGNED_SHORT can be "
			    "normalized");
		if (a.type.compare(0, 3, "MAT") == 0 && a.offset % 4 != 0)
			return err(ptr_key(ptr, "byteOffset"), "matrix data "
			    "must start on a 4-byte boundary");
		std::vector<double> bound;
		bool has_min = false, has_max = false;
		if (!get_numbers(o, ptr, "min", a.ncomp, &bound, &has_min) ||
		    !get_numbers(o, ptr, "max", a.ncomp, &bound, &has_max))
			return false;
		a.has_bounds = has_min && has_max;

		uint32_t packed;
		element_layout(a.type, a.csize, a.ncomp, &a.elem_size, &packed);
		a.stride = packed;
		if (a.view >= 0) {
			const LView &v = lay_.views[(size_t)a.view];
			if (v.stride != 0) {
				if (v.stride < a.elem_size)
					return err(ptr, "bufferView %lld "
					    "byteStride (%u) is smaller than "
					    "one element (%u bytes)",
					    (long long)a.view, v.stride,
					    a.elem_size);
				a.stride = v.stride;
			}
			uint64_t len;
			if (__builtin_mul_overflow(a.count - 1,
			    (uint64_t)a.stride, &len) ||
			    __builtin_add_overflow(len, (uint64_t)a.elem_size,
			    &len))
				return err(ptr_key(ptr, "count"), "%llu "
				    "elements overflow 64 bits of bytes",
				    (unsigned long long)a.count);
			if (!accessor_range(ptr, a.offset, a.csize, len,
			    a.view))
				return false;
		}

		if (!sparse(o, ptr, a))
			return false;
	}
	return true;
}

// The sparse part of accessor a (at ptr), if any: its counts, types and
// ranges.
bool
Structure::sparse(JValue o, const std::string &ptr, LAccessor &a)
{
	JValue sp;
	if (!get_object(o, ptr, "sparse", false, &sp))
		return false;
	if (sp == nullptr)
		return true;
	std::string sptr = ptr_key(ptr, "sparse");
	JValue ji, jv;
	uint64_t itype = 0;
	if (!common(*sp, sptr) ||
	    !get_uint(*sp, sptr, "count", true, 1, UINT64_MAX,
	    &a.scount, nullptr) ||
	    !get_object(*sp, sptr, "indices", true, &ji) ||
	    !get_object(*sp, sptr, "values", true, &jv))
		return false;
	if (a.scount > a.count)
		return err(ptr_key(sptr, "count"), "%llu sparse "
		    "elements, more than the accessor's count (%llu)",
		    (unsigned long long)a.scount,
		    (unsigned long long)a.count);
	std::string iptr = ptr_key(sptr, "indices");
	std::string vptr = ptr_key(sptr, "values");
	if (!common(*ji, iptr) || !common(*jv, vptr) ||
	    !get_index(*ji, iptr, "bufferView", true,
	    lay_.views.size(), "bufferView", &a.sidx_view) ||
	    !get_uint(*ji, iptr, "byteOffset", false, 0, UINT64_MAX,
	    &a.sidx_offset, nullptr) ||
	    !get_uint(*ji, iptr, "componentType", true, 0, UINT32_MAX,
	    &itype, nullptr) ||
	    !get_index(*jv, vptr, "bufferView", true,
	    lay_.views.size(), "bufferView", &a.sval_view) ||
	    !get_uint(*jv, vptr, "byteOffset", false, 0, UINT64_MAX,
	    &a.sval_offset, nullptr))
		return false;
	if (itype != GL_UNSIGNED_BYTE && itype != GL_UNSIGNED_SHORT &&
	    itype != GL_UNSIGNED_INT)
		return err(ptr_key(iptr, "componentType"), "%llu: "
		    "sparse indices must be UNSIGNED_BYTE, "
		    "UNSIGNED_SHORT or UNSIGNED_INT",
		    (unsigned long long)itype);
	a.sidx_type = (uint32_t)itype;
	if (!view_without_stride(a.sidx_view, ptr_key(iptr,
	    "bufferView"), "sparse indices") ||
	    !view_without_stride(a.sval_view, ptr_key(vptr,
	    "bufferView"), "sparse values") ||
	    !set_view_usage(a.sidx_view, Usage::OTHER, ptr_key(iptr,
	    "bufferView")) ||
	    !set_view_usage(a.sval_view, Usage::OTHER, ptr_key(vptr,
	    "bufferView")))
		return false;
	uint64_t ilen, vlen;
	if (__builtin_mul_overflow(a.scount,
	    (uint64_t)component_size(a.sidx_type), &ilen) ||
	    __builtin_mul_overflow(a.scount,
	    (uint64_t)a.csize * a.ncomp, &vlen))
		return err(ptr_key(sptr, "count"), "overflows 64 bits "
		    "of bytes");
	if (!accessor_range(iptr, a.sidx_offset,
	    component_size(a.sidx_type), ilen, a.sidx_view) ||
	    !accessor_range(vptr, a.sval_offset, a.csize, vlen,
	    a.sval_view))
		return false;
	return true;
}

// ------------------------------------------------------------------ meshes

bool
Structure::attribute_map(JValue o, const std::string &ptr, bool morph,
    AttrList *out)
{
	if (!o.is_object())
		return err(ptr, "must be an object");
	if (o.empty())
		return err(ptr, "empty object: at least one attribute is "
		    "required");
	for (auto it = o.begin(); it != o.end(); ++it) {
		std::string p = ptr_key(ptr, it.key());
		Semantic s;
		if (!parse_semantic(it.key(), morph, &s))
			return err(p, "\"%s\" is not a valid %sattribute "
			    "semantic", it.key().c_str(),
			    morph ? "morph target " : "");
		uint32_t acc;
		if (!index_value(it.value(), p, lay_.accessors.size(),
		    "accessor", &acc))
			return false;
		out->emplace_back(it.key(), acc);
	}
	return true;
}

bool
Structure::check_attribute(const std::string &ptr, const std::string &sem,
    uint32_t acc, bool morph)
{
	LAccessor &a = lay_.accessors[acc];
	Semantic s;
	parse_semantic(sem, morph, &s);
	const std::vector<Fmt> *ok = attribute_formats(s.base, morph,
	    lay_.quantized);
	if (ok != nullptr && !format_in(a, *ok))
		return err(ptr, "accessor %u has format %s, not valid for %s%s",
		    acc, format_text(a).c_str(), sem.c_str(),
		    morph ? " in a morph target" : "");
	if (ok == nullptr && a.ctype == GL_UNSIGNED_INT)
		return err(ptr, "accessor %u: vertex attributes cannot be "
		    "UNSIGNED_INT", acc);
	if (a.offset % 4 != 0 || (a.view >= 0 && a.elem_size % 4 != 0 &&
	    lay_.views[(size_t)a.view].stride == 0))
		return err(ptr, "accessor %u: vertex attribute data must be "
		    "aligned to 4 bytes (give the bufferView a byteStride "
		    "that is a multiple of 4)", acc);
	if (!set_acc_usage(acc, AccUsage::ATTRIBUTE, ptr) ||
	    !set_view_usage(a.view, Usage::VERTEX, ptr))
		return false;
	if (a.view >= 0 && lay_.views[(size_t)a.view].stride == 0) {
		auto &users = packed_users_[(uint32_t)a.view];
		users.insert(acc);
		if (users.size() > 1)
			return err(ptr, "bufferView %lld is used by several "
			    "vertex accessors and so must have a byteStride",
			    (long long)a.view);
	}
	return true;
}

bool
Structure::primitive(JValue o, const std::string &ptr, LPrimitive &p)
{
	uint64_t mode = 4;
	JValue jattr;
	if (!common(o, ptr) ||
	    !get_uint(o, ptr, "mode", false, 0, 6, &mode, nullptr) ||
	    !get_index(o, ptr, "indices", false, lay_.accessors.size(),
	    "accessor", &p.indices) ||
	    !get_object(o, ptr, "attributes", true, &jattr))
		return false;
	p.mode = (uint32_t)mode;
	JValue jm = member(o, "material");
	if (jm != nullptr && jm->is_number_unsigned())
		p.material = (int64_t)std::min<uint64_t>(jm->get<uint64_t>(),
		    INT64_MAX);
	std::string aptr = ptr_key(ptr, "attributes");
	if (!attribute_map(*jattr, aptr, false, &p.attributes))
		return false;

	if (!attribute_sets(aptr, p))
		return false;

	if (p.indices >= 0) {
		std::string ip = ptr_key(ptr, "indices");
		LAccessor &a = lay_.accessors[(size_t)p.indices];
		if (a.type != "SCALAR" || a.normalized ||
		    (a.ctype != GL_UNSIGNED_BYTE &&
		    a.ctype != GL_UNSIGNED_SHORT &&
		    a.ctype != GL_UNSIGNED_INT))
			return err(ip, "accessor %lld has format %s; indices "
			    "must be SCALAR UNSIGNED_BYTE, UNSIGNED_SHORT or "
			    "UNSIGNED_INT", (long long)p.indices,
			    format_text(a).c_str());
		if (!view_without_stride(a.view, ip, "indices") ||
		    !set_acc_usage((uint32_t)p.indices, AccUsage::INDICES,
		    ip) ||
		    !set_view_usage(a.view, Usage::INDEX, ip))
			return false;
	}

	JValue jt = member(o, "targets");
	if (jt != nullptr) {
		std::string tptr = ptr_key(ptr, "targets");
		if (!jt->is_array())
			return err(tptr, "must be an array");
		if (jt->empty())
			return err(tptr, "empty array (omit it instead)");
		for (size_t t = 0; t < jt->size(); t++) {
			std::string tp = ptr_idx(tptr, t);
			AttrList target;
			if (!attribute_map((*jt)[t], tp, true, &target))
				return false;
			for (const auto &kv : target) {
				std::string ap = ptr_key(tp, kv.first);
				bool base = false;
				for (const auto &b : p.attributes)
					if (b.first == kv.first) {
						base = true;
						if (lay_.accessors[b.second].count !=
						    lay_.accessors[kv.second].count)
							return err(ap, "accessor %u "
							    "has a count unlike the "
							    "base attribute's",
							    kv.second);
					}
				if (!base)
					return err(ap, "morph target attribute "
					    "%s has no base attribute",
					    kv.first.c_str());
				if (!check_attribute(ap, kv.first, kv.second,
				    true))
					return false;
			}
			p.targets.push_back(std::move(target));
		}
	}

	return draco_primitive(o, ptr, p);
}

// Primitive p's attributes (at aptr): one element count, sets numbered
// from 0 without gaps, JOINTS_n and WEIGHTS_n in pairs.
bool
Structure::attribute_sets(const std::string &aptr, LPrimitive &p)
{
	std::map<std::string, std::set<uint32_t>> sets;
	uint64_t count = 0;
	for (const auto &kv : p.attributes) {
		Semantic s;
		parse_semantic(kv.first, false, &s);
		if (s.base == "TEXCOORD" || s.base == "COLOR" ||
		    s.base == "JOINTS" || s.base == "WEIGHTS")
			sets[s.base].insert(s.set);
		std::string ap = ptr_key(aptr, kv.first);
		if (!check_attribute(ap, kv.first, kv.second, false))
			return false;
		uint64_t c = lay_.accessors[kv.second].count;
		if (count != 0 && c != count)
			return err(ap, "accessor %u has %llu elements, the "
			    "primitive's other attributes %llu", kv.second,
			    (unsigned long long)c, (unsigned long long)count);
		count = c;
	}
	for (const auto &kv : sets) {
		uint32_t expect = 0;
		for (uint32_t n : kv.second)
			if (n != expect++)
				return err(aptr, "%s_%u without %s_%u: sets "
				    "must be numbered from 0 without gaps",
				    kv.first.c_str(), n, kv.first.c_str(),
				    expect - 1);
	}
	size_t nj = sets.count("JOINTS") ? sets["JOINTS"].size() : 0;
	size_t nw = sets.count("WEIGHTS") ? sets["WEIGHTS"].size() : 0;
	if (nj != nw)
		return err(aptr, "%zu JOINTS_n but %zu WEIGHTS_n attributes",
		    nj, nw);
	p.joints_sets = (uint32_t)nj;
	return true;
}

// The KHR_draco_mesh_compression extension of primitive o (at ptr), if
// any: its bufferView and attribute ids, each naming an attribute of p.
bool
Structure::draco_primitive(JValue o, const std::string &ptr,
    LPrimitive &p)
{
	JValue ext = member(o, "extensions");
	JValue dr = ext != nullptr ?
	    member(*ext, "KHR_draco_mesh_compression") : nullptr;
	if (dr != nullptr) {
		std::string dp = ptr_key(ptr_key(ptr, "extensions"),
		    "KHR_draco_mesh_compression");
		JValue da;
		if (!dr->is_object())
			return err(dp, "must be an object");
		if (!get_index(*dr, dp, "bufferView", true, lay_.views.size(),
		    "bufferView", &p.draco_view) ||
		    !get_object(*dr, dp, "attributes", true, &da))
			return false;
		if (lay_.views[(size_t)p.draco_view].meshopt)
			return err(ptr_key(dp, "bufferView"), "a Draco "
			    "stream in a meshopt-compressed bufferView");
		if (!set_view_usage(p.draco_view, Usage::OTHER,
		    ptr_key(dp, "bufferView")))
			return false;
		for (auto it = da->begin(); it != da->end(); ++it) {
			std::string ap = ptr_key(ptr_key(dp, "attributes"),
			    it.key());
			if (!it.value().is_number_unsigned() ||
			    it.value().get<uint64_t>() > INT32_MAX)
				return err(ap, "must be a Draco attribute id");
			bool base = false;
			for (const auto &b : p.attributes)
				base = base || b.first == it.key();
			if (!base)
				return err(ap, "%s is not an attribute of the "
				    "primitive", it.key().c_str());
			p.draco_attributes.emplace_back(it.key(),
			    (int64_t)it.value().get<uint64_t>());
		}
	}
	return true;
}

bool
Structure::meshes()
{
	if (!top_array("meshes", &j_meshes_, true))
		return false;
	if (j_meshes_ == nullptr)
		return true;
	lay_.meshes.resize(j_meshes_->size());
	for (size_t i = 0; i < j_meshes_->size(); i++) {
		JValue o = (*j_meshes_)[i];
		std::string ptr = ptr_idx("/meshes", i);
		LMesh &m = lay_.meshes[i];
		std::vector<double> weights;
		if (!common(o, ptr) ||
		    !get_numbers(o, ptr, "weights", 0, &weights,
		    &m.has_weights))
			return false;
		m.weights = weights.size();
		m.weight_values = std::move(weights);
		JValue jp = member(o, "primitives");
		std::string pptr = ptr_key(ptr, "primitives");
		if (jp == nullptr)
			return err(pptr, "missing (required)");
		if (!jp->is_array())
			return err(pptr, "must be an array");
		if (jp->empty())
			return err(pptr, "empty array: a mesh needs a "
			    "primitive");
		m.primitives.resize(jp->size());
		for (size_t k = 0; k < jp->size(); k++) {
			if (!(*jp)[k].is_object())
				return err(ptr_idx(pptr, k), "must be an "
				    "object");
			if (!primitive((*jp)[k], ptr_idx(pptr, k),
			    m.primitives[k]))
				return false;
			if (m.primitives[k].targets.size() !=
			    m.primitives[0].targets.size())
				return err(ptr_idx(pptr, k), "%zu morph "
				    "targets, primitive 0 has %zu: all "
				    "primitives need the same number",
				    m.primitives[k].targets.size(),
				    m.primitives[0].targets.size());
		}
		if (m.has_weights && m.weights !=
		    m.primitives[0].targets.size())
			return err(ptr_key(ptr, "weights"), "%zu weights for "
			    "%zu morph targets", m.weights,
			    m.primitives[0].targets.size());
	}
	return true;
}

} // namespace validation

} // namespace qrg
