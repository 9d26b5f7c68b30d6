// validate_data(), the validator's second pass, once the buffers are
// loaded: each buffer's real length, then sparse indices, non-finite
// floats, index values, joint indices and inverse bind matrices; and
// load_value(), which reads one stored component.
#include <cstring>
#include <set>

#include "gltf_internal.hpp"

namespace qrg {

namespace {

// Byte offsets of the components of one element: matrix columns of 1-
// and 2-byte components start on 4-byte boundaries (glTF 2.0 section
// 3.6.2.4); packed: as sparse values are stored, without that padding.
void
component_offsets(const LAccessor &a, bool packed, uint32_t off[16])
{
	uint32_t rows = 0;
	if (!packed && a.csize == 1 && a.type == "MAT2")
		rows = 2;
	else if (!packed && a.csize <= 2 && a.type == "MAT3")
		rows = 3;
	for (uint32_t c = 0; c < a.ncomp; c++)
		off[c] = rows == 0 ? c * a.csize :
		    (c / rows) * 4 + (c % rows) * a.csize;
}


uint64_t
read_index(uint32_t type, const unsigned char *p, uint64_t i)
{
	switch (type) {
	case GL_UNSIGNED_BYTE:
		return p[i];
	case GL_UNSIGNED_SHORT: {
		uint16_t v;
		std::memcpy(&v, p + 2 * i, 2);
		return v;
	}
	default: {
		uint32_t v;
		std::memcpy(&v, p + 4 * i, 4);
		return v;
	}
	}
}

// Calls f(element, component, value) for every value of accessor a
// that has data, sparse values included (base values replaced by sparse
// ones are visited too: they are bytes of the file all the same), until
// f returns false.  Bytes quatrot cannot see (meshopt) are skipped.
template <typename F>
void
for_each_value(const LAccessor &a, F f)
{
	uint32_t off[16];
	if (a.data != nullptr) {
		component_offsets(a, false, off);
		const unsigned char *p = a.data;
		for (uint64_t e = 0; e < a.count; e++, p += a.stride)
			for (uint32_t c = 0; c < a.ncomp; c++)
				if (!f(e, c, load_value(a.ctype, p + off[c])))
					return;
	}
	if (a.scount > 0 && a.sval != nullptr && a.sidx != nullptr) {
		component_offsets(a, true, off);
		const unsigned char *p = a.sval;
		uint32_t size = a.csize * a.ncomp;
		for (uint64_t k = 0; k < a.scount; k++, p += size)
			for (uint32_t c = 0; c < a.ncomp; c++)
				if (!f(read_index(a.sidx_type, a.sidx, k), c,
				    load_value(a.ctype, p + off[c])))
					return;
	}
}

// The first of n values of type T packed at p for which bad(v) is
// nonzero, or n if none.  Whole blocks are scanned with no early exit and
// a fixed trip count, a loop the compiler vectorizes even at -O2 (3.5
// times the speed of a loop that stops at the first bad value, measured);
// only a block that has a bad value, and the tail, are searched value by
// value.  Most of an asset's bytes pass through here.
template <typename T, typename Bad>
uint64_t
first_bad_value(const unsigned char *p, uint64_t n, Bad bad)
{
	const uint64_t block = 4096;
	uint64_t start = 0;
	for (; start + block <= n; start += block) {
		const unsigned char *q = p + sizeof(T) * start;
		uint32_t any = 0;
		for (uint64_t k = 0; k < block; k++) {
			T v;
			std::memcpy(&v, q + sizeof(T) * k, sizeof(T));
			any |= bad(v);
		}
		if (any != 0)
			break;
	}
	for (uint64_t k = start; k < n; k++) {
		T v;
		std::memcpy(&v, p + sizeof(T) * k, sizeof(T));
		if (bad(v))
			return k;
	}
	return n;
}

// The first non-finite float of accessor a (FLOAT): false if none.  The
// common case, so a loop of its own: exponent bits all ones.
bool
first_nonfinite(const LAccessor &a, uint64_t *elem, uint32_t *comp)
{
	auto bad = [](uint32_t u) -> uint32_t {
		return (u & 0x7f800000u) == 0x7f800000u;
	};
	if (a.data != nullptr && a.stride == 4 * (uint64_t)a.ncomp) {
		// Packed: one run of count * components floats.
		uint64_t n = a.count * a.ncomp;
		uint64_t k = first_bad_value<uint32_t>(a.data, n, bad);
		if (k < n) {
			*elem = k / a.ncomp;
			*comp = (uint32_t)(k % a.ncomp);
			return true;
		}
	} else if (a.data != nullptr) {
		// Interleaved: the components of each element, a block of
		// elements at a time.
		const uint64_t block = 1024;
		for (uint64_t start = 0; start < a.count; start += block) {
			uint64_t end = std::min(a.count, start + block);
			uint32_t any = 0;
			for (uint64_t e = start; e < end; e++)
				for (uint32_t c = 0; c < a.ncomp; c++) {
					uint32_t u;
					std::memcpy(&u, a.data + e * a.stride +
					    4 * c, 4);
					any |= bad(u);
				}
			for (uint64_t e = start; any != 0 && e < end; e++)
				for (uint32_t c = 0; c < a.ncomp; c++) {
					uint32_t u;
					std::memcpy(&u, a.data + e * a.stride +
					    4 * c, 4);
					if (bad(u)) {
						*elem = e;
						*comp = c;
						return true;
					}
				}
		}
	}
	if (a.scount > 0 && a.sval != nullptr && a.sidx != nullptr) {
		uint64_t n = a.scount * a.ncomp;
		uint64_t k = first_bad_value<uint32_t>(a.sval, n, bad);
		if (k < n) {
			*elem = read_index(a.sidx_type, a.sidx, k / a.ncomp);
			*comp = (uint32_t)(k % a.ncomp);
			return true;
		}
	}
	return false;
}

// The first value of index accessor a that is >= vertices or the
// primitive restart value (all bits set): false if none.  Index views
// have no byteStride (checked), so the base data and the sparse values
// are both packed.
bool
check_indices(const LAccessor &a, uint64_t vertices, uint64_t *elem,
    uint64_t *value)
{
	uint64_t restart = a.ctype == GL_UNSIGNED_BYTE ? 0xff :
	    a.ctype == GL_UNSIGNED_SHORT ? 0xffff : 0xffffffff;
	// Bad: v >= limit, a limit that fits the index type (at most the
	// restart value), so that the comparison is as narrow as the data.
	uint64_t limit = std::min(vertices, restart);
	auto first_bad = [&](const unsigned char *p, uint64_t n) {
		switch (a.ctype) {
		case GL_UNSIGNED_BYTE: {
			uint8_t l = (uint8_t)limit;
			return first_bad_value<uint8_t>(p, n,
			    [l](uint8_t v) -> uint32_t { return v >= l; });
		}
		case GL_UNSIGNED_SHORT: {
			uint16_t l = (uint16_t)limit;
			return first_bad_value<uint16_t>(p, n,
			    [l](uint16_t v) -> uint32_t { return v >= l; });
		}
		default: {
			uint32_t l = (uint32_t)limit;
			return first_bad_value<uint32_t>(p, n,
			    [l](uint32_t v) -> uint32_t { return v >= l; });
		}
		}
	};
	if (a.data != nullptr) {
		uint64_t e = first_bad(a.data, a.count);
		if (e < a.count) {
			*elem = e;
			*value = read_index(a.ctype, a.data, e);
			return true;
		}
	}
	if (a.scount > 0 && a.sval != nullptr && a.sidx != nullptr) {
		uint64_t k = first_bad(a.sval, a.scount);
		if (k < a.scount) {
			*elem = read_index(a.sidx_type, a.sidx, k);
			*value = read_index(a.ctype, a.sval, k);
			return true;
		}
	}
	return false;
}

} // namespace

// One raw component of an accessor element, as a double.
double
load_value(uint32_t ctype, const unsigned char *p)
{
	switch (ctype) {
	case GL_BYTE:
		return (double)(int8_t)p[0];
	case GL_UNSIGNED_BYTE:
		return p[0];
	case GL_SHORT: {
		int16_t v;
		std::memcpy(&v, p, 2);
		return v;
	}
	case GL_UNSIGNED_SHORT: {
		uint16_t v;
		std::memcpy(&v, p, 2);
		return v;
	}
	case GL_UNSIGNED_INT: {
		uint32_t v;
		std::memcpy(&v, p, 4);
		return v;
	}
	default: {
		float v;
		std::memcpy(&v, p, 4);
		return (double)v;
	}
	}
}

namespace {

// Each buffer with data holds at least its byteLength.
qr_status
check_buffer_sizes(const Layout &lay, qr_diag *d)
{
	for (size_t i = 0; i < lay.buffers.size(); i++) {
		const LBuffer &b = lay.buffers[i];
		if (b.source != QR_GLTF_SOURCE_NONE && (b.data == nullptr ||
		    b.data_size < b.byte_length))
			return fail_at(d, QR_ERR_PARSE, ptr_key(ptr_idx(
			    "/buffers", i), "byteLength"), "%llu bytes "
			    "declared, %llu present",
			    (unsigned long long)b.byte_length,
			    (unsigned long long)b.data_size);
	}
	return QR_OK;
}

// Where each view's and accessor's data is (sparse parts too).
void
bind_data(Layout &lay)
{
	for (LView &v : lay.views)
		v.data = v.meshopt ? nullptr : lay.buffers[v.buffer].data ==
		    nullptr ? nullptr : lay.buffers[v.buffer].data + v.offset;
	for (LAccessor &a : lay.accessors) {
		a.data = a.view >= 0 && lay.views[(size_t)a.view].data ?
		    lay.views[(size_t)a.view].data + a.offset : nullptr;
		if (a.scount > 0) {
			const LView &iv = lay.views[(size_t)a.sidx_view];
			const LView &vv = lay.views[(size_t)a.sval_view];
			a.sidx = iv.data ? iv.data + a.sidx_offset : nullptr;
			a.sval = vv.data ? vv.data + a.sval_offset : nullptr;
		}
	}
}

// Sparse indices: strictly increasing, below count.
qr_status
check_sparse_indices(const Layout &lay, qr_diag *d)
{
	for (size_t i = 0; i < lay.accessors.size(); i++) {
		const LAccessor &a = lay.accessors[i];
		if (a.scount == 0 || a.sidx == nullptr)
			continue;
		std::string ptr = ptr_key(ptr_idx("/accessors", i),
		    "sparse");
		uint64_t prev = 0;
		for (uint64_t k = 0; k < a.scount; k++) {
			uint64_t x = read_index(a.sidx_type, a.sidx, k);
			if (x >= a.count)
				return fail_at(d, QR_ERR_PARSE, ptr_key(ptr,
				    "indices"), "sparse index %llu is %llu, "
				    "past the accessor's %llu elements",
				    (unsigned long long)k,
				    (unsigned long long)x,
				    (unsigned long long)a.count);
			if (k > 0 && x <= prev)
				return fail_at(d, QR_ERR_PARSE, ptr_key(ptr,
				    "indices"), "sparse index %llu is %llu, "
				    "not above the previous one (%llu)",
				    (unsigned long long)k,
				    (unsigned long long)x,
				    (unsigned long long)prev);
			prev = x;
		}
	}
	return QR_OK;
}

// Floats: finite, in every float accessor.
qr_status
check_floats(const Layout &lay, qr_diag *d)
{
	for (size_t i = 0; i < lay.accessors.size(); i++) {
		const LAccessor &a = lay.accessors[i];
		if (a.ctype != GL_FLOAT)
			continue;
		uint64_t bad_e = 0;
		uint32_t bad_c = 0;
		if (first_nonfinite(a, &bad_e, &bad_c))
			return fail_at(d, QR_ERR_PARSE, ptr_idx("/accessors", i),
			    "element %llu, component %u is not a finite "
			    "number", (unsigned long long)bad_e, bad_c);
	}
	return QR_OK;
}

// Indices: below the vertex count, never the restart value; each
// accessor once per vertex count.
qr_status
check_index_values(const Layout &lay, qr_diag *d)
{
	std::set<std::pair<size_t, uint64_t>> checked;
	for (size_t m = 0; m < lay.meshes.size(); m++)
		for (size_t k = 0; k < lay.meshes[m].primitives.size(); k++) {
			const LPrimitive &p = lay.meshes[m].primitives[k];
			if (p.indices < 0 || p.attributes.empty())
				continue;
			const LAccessor &a = lay.accessors[(size_t)p.indices];
			uint64_t vertices =
			    lay.accessors[p.attributes[0].second].count;
			if (!checked.insert({(size_t)p.indices, vertices}).second)
				continue;
			uint64_t bad_e = 0, bad_v = 0;
			if (!check_indices(a, vertices, &bad_e, &bad_v))
				continue;
			uint64_t restart = a.ctype == GL_UNSIGNED_BYTE ? 0xff :
			    a.ctype == GL_UNSIGNED_SHORT ? 0xffff : 0xffffffff;
			return fail_at(d, QR_ERR_PARSE, ptr_key(ptr_idx(ptr_key(
			    ptr_idx("/meshes", m), "primitives"), k), "indices"),
			    "index %llu of accessor %lld is %llu, %s",
			    (unsigned long long)bad_e, (long long)p.indices,
			    (unsigned long long)bad_v, bad_v == restart ?
			    "the primitive restart value" : ("past the " +
			    std::to_string(vertices) + " vertices").c_str());
		}
	return QR_OK;
}

// Joints: below the joint count of every skin the mesh is used with.
qr_status
check_joint_values(const Layout &lay, qr_diag *d)
{
	for (size_t n = 0; n < lay.nodes.size(); n++) {
		const LNode &node = lay.nodes[n];
		if (node.skin < 0 || node.mesh < 0)
			continue;
		uint64_t joints = lay.skins[(size_t)node.skin].joints.size();
		const LMesh &mesh = lay.meshes[(size_t)node.mesh];
		for (size_t k = 0; k < mesh.primitives.size(); k++)
			for (const auto &kv : mesh.primitives[k].attributes) {
				if (kv.first.compare(0, 7, "JOINTS_") != 0)
					continue;
				const LAccessor &a = lay.accessors[kv.second];
				uint64_t bad_e = 0;
				double bad_v = 0;
				bool bad = false;
				for_each_value(a, [&](uint64_t e, uint32_t,
				    double v) {
					if (v < (double)joints)
						return true;
					bad = true;
					bad_e = e;
					bad_v = v;
					return false;
				});
				if (bad)
					return fail_at(d, QR_ERR_PARSE,
					    ptr_key(ptr_key(ptr_idx(ptr_key(
					    ptr_idx("/meshes", (size_t)node.mesh),
					    "primitives"), k), "attributes"),
					    kv.first), "element %llu of "
					    "accessor %u names joint %.0f, but "
					    "skin %lld (of node %zu) has %llu",
					    (unsigned long long)bad_e, kv.second,
					    bad_v, (long long)node.skin, n,
					    (unsigned long long)joints);
			}
	}
	return QR_OK;
}

// Inverse bind matrices: affine (last row 0, 0, 0, 1).
qr_status
check_bind_matrices(const Layout &lay, qr_diag *d)
{
	for (size_t s = 0; s < lay.skins.size(); s++) {
		if (lay.skins[s].ibm < 0)
			continue;
		const LAccessor &a = lay.accessors[(size_t)lay.skins[s].ibm];
		uint64_t bad_e = 0;
		bool bad = false;
		for_each_value(a, [&](uint64_t e, uint32_t c, double v) {
			if (c % 4 != 3 || v == (c == 15 ? 1.0 : 0.0))
				return true;
			bad = true;
			bad_e = e;
			return false;
		});
		if (bad)
			return fail_at(d, QR_ERR_PARSE, ptr_key(ptr_idx(
			    "/skins", s), "inverseBindMatrices"), "matrix "
			    "%llu of accessor %lld is not affine (last row "
			    "must be 0, 0, 0, 1)", (unsigned long long)bad_e,
			    (long long)lay.skins[s].ibm);
	}
	return QR_OK;
}

} // namespace

qr_status
validate_data(Layout &lay, qr_diag *d)
{
	qr_status st;

	if ((st = check_buffer_sizes(lay, d)) != QR_OK)
		return st;
	bind_data(lay);
	if ((st = check_sparse_indices(lay, d)) != QR_OK ||
	    (st = check_floats(lay, d)) != QR_OK ||
	    (st = check_index_values(lay, d)) != QR_OK ||
	    (st = check_joint_values(lay, d)) != QR_OK)
		return st;
	return check_bind_matrices(lay, d);
}

} // namespace qrg
