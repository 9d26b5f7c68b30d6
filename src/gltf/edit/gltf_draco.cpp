// KHR_draco_mesh_compression primitives: decoded with Draco's core
// decoder, POSITION / NORMAL / TANGENT values rotated, re-encoded with the
// original method and quantization bits, checked by decoding the result
// again.  The new stream is appended to the buffer of the old one; the
// old view is pointed at it when nothing else names that view (finish()
// then drops the old bytes), else a new view is added and the extension
// pointed at it.  Draco's glTF readers are never used (Debian's libdraco
// carries its own tinygltf, whose symbols clash with libtinygltf's in one
// binary); Draco 1.5.5 lacks the security fixes
// of 1.5.6, so the stream is only decoded after the loader checked its
// view, and the decoded counts are compared with the accessors'.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <draco/attributes/attribute_octahedron_transform.h>
#include <draco/attributes/attribute_quantization_transform.h>
#include <draco/compression/decode.h>
#include <draco/compression/expert_encode.h>
#include <draco/mesh/mesh.h>

#include "draco_stream.hpp"
#include "gltf_edit.hpp"
#include "gltf_internal.hpp"

namespace qrg {

// A Draco primitive's stream, checked and decoded twice: as Draco gives
// it, and raw (without dequantization, for the quantization).
struct DracoCache::Stream {
	qr_gltf_primitive_info	pi;
	qr_gltf_buffer_view_info v;
	qrd::DracoCounts	header;
	std::string		ext;	// the extension's JSON pointer
	std::unique_ptr<draco::PointCloud> mesh, raw;
};

DracoCache::DracoCache() = default;
DracoCache::~DracoCache() = default;

namespace {

using qrd::DracoCounts;
using qrd::bits_of;
using qrd::decode;
using qrd::read_counts;

// The xyz values of attribute att at every point of pc, one column per
// component, sorted (for comparing as multisets: edgebreaker reorders
// points).  Integer codes are divided by scale (normalized data, at least
// -1) and, when rot is not NULL, the values rotated (points moved by t
// unless NULL), in double: what a stream must decode to.
struct Columns {
	std::vector<double> c[3];
	double		 range = 0;	// the largest extent of a column
	double		 scale = 1;	// the stream's codes per unit
};

Columns
sorted_columns(const draco::PointCloud &pc, const draco::PointAttribute &att,
    double scale, const qr_rotation *rot, const double *t)
{
	Columns out;

	for (int k = 0; k < 3; k++)
		out.c[k].reserve(pc.num_points());
	for (draco::PointIndex p(0); p < pc.num_points(); p++) {
		double v[4] = { 0, 0, 0, 0 }, w[3];

		att.ConvertValue<double>(att.mapped_index(p),
		    (int8_t)att.num_components(), v);
		for (int k = 0; k < 3 && scale != 1; k++)
			v[k] = std::fmax(v[k] / scale, -1);
		for (int r = 0; r < 3; r++)
			w[r] = rot == nullptr ? v[r] : rot->r.m[r * 3] * v[0] +
			    rot->r.m[r * 3 + 1] * v[1] + rot->r.m[r * 3 + 2] *
			    v[2] + (t != nullptr ? t[r] : 0);
		for (int k = 0; k < 3; k++)
			out.c[k].push_back(w[k]);
	}
	for (int k = 0; k < 3; k++) {
		std::sort(out.c[k].begin(), out.c[k].end());
		if (!out.c[k].empty())
			out.range = std::fmax(out.range, out.c[k].back() -
			    out.c[k].front());
	}
	return out;
}

// How far a value may move when encoded as raw (the attribute as decoded
// without its transform) says, over the range of want: a quantization
// step, for octahedral unit vectors 4 / (2^bits - 1), else float
// rounding; plus half a code of integer data (codes step apart).
double
draco_tolerance(const draco::PointAttribute *raw, const Columns &want,
    double step)
{
	draco::AttributeQuantizationTransform q;
	draco::AttributeOctahedronTransform o;
	double big = 0;

	for (int k = 0; k < 3; k++)
		if (!want.c[k].empty())
			big = std::fmax(big, std::fmax(std::fabs(want.c[k].front()),
			    std::fabs(want.c[k].back())));
	double slack = 4 * 1.1920929e-7 * (big + 1) + step / 2;

	if (raw != nullptr && q.InitFromAttribute(*raw))
		return want.range / (double)((1 << q.quantization_bits()) - 1) +
		    slack;
	if (raw != nullptr && o.InitFromAttribute(*raw))
		return 4.0 / (double)((1 << o.quantization_bits()) - 1) + slack;
	return slack;
}

// Whether got holds want's values within tol, column by column.
bool
same_columns(const Columns &want, const Columns &got, double tol)
{
	for (int k = 0; k < 3; k++) {
		if (want.c[k].size() != got.c[k].size())
			return false;
		for (size_t i = 0; i < want.c[k].size(); i++)
			if (!(std::fabs(want.c[k][i] - got.c[k][i]) <= tol))
				return false;
	}
	return true;
}

// Whether Draco attribute att holds data of the accessor's componentType.
bool
draco_type_fits(const draco::PointAttribute &att,
    const qr_gltf_accessor_info &ai)
{
	switch (ai.component_type) {
	case GL_BYTE: return att.data_type() == draco::DT_INT8;
	case GL_UNSIGNED_BYTE: return att.data_type() == draco::DT_UINT8;
	case GL_SHORT: return att.data_type() == draco::DT_INT16;
	case GL_UNSIGNED_SHORT: return att.data_type() == draco::DT_UINT16;
	case GL_FLOAT: return att.data_type() == draco::DT_FLOAT32;
	default: return false;
	}
}

// Rotates the xyz of every value of attribute id of pc (points also moved
// by t unless NULL), a 4th component kept.  The values are what accessor
// ai says (integer codes normalized or not); integer results are rounded
// to the nearest code.  When a code would leave its type, the attribute
// becomes float32 data holding the rotated values, and *widened is set.
// false if a value cannot be converted.
bool
rotate_values(const qr_rotation *rot, draco::PointCloud *pc, int id,
    const qr_gltf_accessor_info &ai, const double *t, bool *widened)
{
	draco::PointAttribute *att = pc->attribute(id);
	const int n = att->num_components();
	const bool integer = ai.component_type != GL_FLOAT;
	const double scale = integer && ai.normalized ?
	    norm_scale(ai.component_type) : 1;
	const size_t size = att->size();
	std::vector<double> v(size * (size_t)n);
	bool fits = true;

	for (draco::AttributeValueIndex i(0); i < (uint32_t)size; i++) {
		double in[4] = { 0, 0, 0, 0 };
		double *o = &v[i.value() * (size_t)n];

		if (!att->ConvertValue<double>(i, (int8_t)n, in))
			return false;
		// The values glTF means: normalized codes c / scale, at
		// least -1.
		for (int k = 0; k < n; k++)
			in[k] = scale == 1 ? in[k] : std::fmax(in[k] / scale, -1);
		for (int r = 0; r < 3; r++)
			o[r] = rot->r.m[r * 3] * in[0] + rot->r.m[r * 3 + 1] *
			    in[1] + rot->r.m[r * 3 + 2] * in[2] +
			    (t != nullptr ? t[r] : 0);
		for (int k = 3; k < n; k++)
			o[k] = in[k];
		for (int k = 0; k < n && integer; k++) {
			double code = std::nearbyint(o[k] * scale);

			fits = fits && code >= type_min(ai.component_type) &&
			    code <= type_max(ai.component_type);
		}
	}
	if (!fits) {
		// Float data under the same point-to-value mapping.
		std::vector<draco::AttributeValueIndex> map;

		if (!att->is_mapping_identity())
			for (draco::PointIndex p(0); p < pc->num_points(); p++)
				map.push_back(att->mapped_index(p));
		att->Init(att->attribute_type(), (int8_t)n, draco::DT_FLOAT32,
		    false, size);
		if (!map.empty()) {
			att->SetExplicitMapping(map.size());
			for (draco::PointIndex p(0); p < pc->num_points(); p++)
				att->SetPointMapEntry(p, map[p.value()]);
		}
		*widened = true;
	}
	for (draco::AttributeValueIndex i(0); i < (uint32_t)size; i++) {
		const double *o = &v[i.value() * (size_t)n];
		float f[4];

		if (integer && fits) {
			unsigned char bytes[16];

			for (int k = 0; k < n; k++)
				store_value(ai.component_type, std::nearbyint(o[k] *
				    scale), bytes + k * ai.component_size);
			att->SetAttributeValue(i, bytes);
			continue;
		}
		for (int k = 0; k < n; k++)
			f[k] = (float)o[k];
		att->SetAttributeValue(i, f);
	}
	return true;
}

// Values a Draco stream may decode to per byte of it come from the limit
// draco-ratio (default 1024).  A regular grid of a million vertices, the
// best case for Draco's predictors, measured 134 (Draco 1.5.5, 11-bit
// positions, compression level 10); a stream that claims more is a
// decompression bomb, refused before Draco allocates.  A stream may
// always decode to this many values, whatever its size:
const uint64_t DRACO_VALUES_FREE = (uint64_t)1 << 20;

// The stream's own counts, read before decoding, against the stream's size
// and the primitive's accessors: Draco 1.5.5 allocates what the header
// claims.  The decoded mesh is compared with the accessors again after.
// What it read is left in *dc.
qr_status
check_counts(const qr_gltf *g, qr_diag *diag,
    const qr_gltf_primitive_info &pi, size_t m,
    size_t p, const qr_gltf_buffer_view_info &v, const std::string &ext,
    DracoCounts *out)
{
	DracoCounts &dc = *out;
	qr_diag why;
	qr_gltf_accessor_info ai;

	if (!read_counts(v.data, v.byte_length, &dc, &why))
		return fail_at(diag, QR_ERR_PARSE, ext + "/bufferView",
		    "%s", why.msg);
	uint64_t values = 3 * dc.faces + dc.points;
	uint64_t ratio = g->lim.draco_ratio;
	if (values > DRACO_VALUES_FREE + ratio * v.byte_length)
		return fail_limit(diag, QR_LIMIT_DRACO_RATIO, ratio, ext +
		    "/bufferView", "the Draco stream of %llu bytes claims "
		    "%llu faces and %llu points, too many values for its "
		    "size", (unsigned long long)v.byte_length,
		    (unsigned long long)dc.faces,
		    (unsigned long long)dc.points);
	if (pi.indices >= 0 && pi.mode == 4 &&
	    qr_gltf_accessor(g, (size_t)pi.indices, &ai) == QR_OK &&
	    ai.count != 3 * dc.faces)
		return fail_at(diag, QR_ERR_PARSE, "/accessors/" +
		    std::to_string(pi.indices) + "/count", "%llu indices, "
		    "but the Draco stream of /meshes/%zu/primitives/%zu has "
		    "%llu faces", (unsigned long long)ai.count, m, p,
		    (unsigned long long)dc.faces);
	int64_t pos = qr_gltf_find_attribute(g, m, p, -1, "POSITION");
	if (pos >= 0 && qr_gltf_accessor(g, (size_t)pos, &ai) == QR_OK &&
	    (dc.points_exact ? ai.count != dc.points : ai.count < dc.points))
		return fail_at(diag, QR_ERR_PARSE, "/accessors/" +
		    std::to_string(pos) + "/count", "%llu positions, but the "
		    "Draco stream of /meshes/%zu/primitives/%zu has %s%llu "
		    "points", (unsigned long long)ai.count, m, p,
		    dc.points_exact ? "" : "at least ",
		    (unsigned long long)dc.points);
	return QR_OK;
}

// Rotates the POSITION, NORMAL and TANGENT attributes of mesh (decoded
// from primitive p of mesh m), positions about t; *want gets what the
// new stream must decode to, by attribute id.  A quantized attribute
// that the rotation cannot keep is widened to float, its accessor too.
qr_status
rotate_attributes(Context *c, size_t m, size_t p, const std::string &ext,
    draco::PointCloud *mesh, const double *t,
    std::vector<std::pair<int, Columns>> *want)
{
	static const char *const semantics[] = { "POSITION", "NORMAL",
	    "TANGENT" };

	for (const char *s : semantics) {
		int64_t uid = qr_gltf_draco_attribute(c->g, m, p, s);
		int64_t acc = qr_gltf_find_attribute(c->g, m, p, -1, s);

		if (uid < 0)
			continue;
		int id = mesh->GetAttributeIdByUniqueId((uint32_t)uid);
		draco::PointAttribute *att = id >= 0 ? mesh->attribute(id) :
		    nullptr;
		qr_gltf_accessor_info ai;

		if (att == nullptr || acc < 0 ||
		    qr_gltf_accessor(c->g, (size_t)acc, &ai) != QR_OK ||
		    ai.count != mesh->num_points() ||
		    att->num_components() < 3 || att->num_components() > 4)
			return fail_at(c->diag, QR_ERR_PARSE, ptr_key(ext +
			    "/attributes", s), "the Draco attribute does not "
			    "match its accessor (id, count or components)");
		bool position = std::strcmp(s, "POSITION") == 0;
		bool widened = false;

		if (!draco_type_fits(*att, ai))
			return fail_at(c->diag, QR_ERR_PARSE, ptr_key(ext +
			    "/attributes", s), "the Draco attribute's data type "
			    "does not match its accessor's componentType");
		double scale = ai.component_type != GL_FLOAT && ai.normalized ?
		    norm_scale(ai.component_type) : 1;

		// What the new stream must decode to, rotated apart from
		// rotate_values() from the values as decoded.
		want->emplace_back(id, sorted_columns(*mesh, *att, scale, c->rot,
		    position ? t : nullptr));
		if (!rotate_values(c->rot, mesh, id, ai,
		    position ? t : nullptr, &widened))
			return fail_at(c->diag, QR_ERR_INTERNAL, ptr_key(ext +
			    "/attributes", s), "the Draco attribute's values "
			    "cannot be rotated");
		want->back().second.scale = widened ? 1 : scale;
		if (widened) {
			// Now float data: the accessor says so.
			const qrj::Value *a = c->doc.at("/accessors/" +
			    std::to_string(acc));
			const qrj::Value *ct = a != nullptr ?
			    c->doc.member(*a, "componentType") : nullptr;

			if (ct == nullptr)
				return QR_ERR_INTERNAL;
			c->doc.replace(*ct, std::to_string(GL_FLOAT));
			c->doc.remove_member(*a, "normalized");
			c->report.widened++;
		}
	}
	return QR_OK;
}

// Encodes mesh with enc as the input stream was (sequential or not),
// into *out, then decodes it again: the counts, the attributes and the
// values in want must come back (within the quantization step of raw,
// the stream decoded without dequantization), else an internal error.
// *back is the stream decoded.
qr_status
encode_checked(Context *c, const std::string &ext, draco::ExpertEncoder &enc,
    const draco::PointCloud *mesh, const draco::PointCloud *raw,
    const draco::Mesh *faces, const DracoCounts &header,
    const std::vector<std::pair<int, Columns>> &want,
    draco::EncoderBuffer *out, std::unique_ptr<draco::PointCloud> *back)
{
	qr_diag why;

	if (faces != nullptr)
		enc.SetEncodingMethod(header.sequential ?
		    draco::MESH_SEQUENTIAL_ENCODING :
		    draco::MESH_EDGEBREAKER_ENCODING);
	else
		enc.SetEncodingMethod(header.sequential ?
		    draco::POINT_CLOUD_SEQUENTIAL_ENCODING :
		    draco::POINT_CLOUD_KD_TREE_ENCODING);
	draco::Status encoded = enc.EncodeToBuffer(out);

	if (!encoded.ok())
		return fail_at(c->diag, QR_ERR_UNSUPPORTED, ext,
		    "Draco cannot re-encode the rotated primitive: %s",
		    encoded.error_msg_string().c_str());
	// The new stream must decode to the same counts and attributes.
	*back = decode((const unsigned char *)out->data(), out->size(), false,
	    &why);

	if (*back == nullptr || (*back)->num_points() != mesh->num_points() ||
	    (faces != nullptr && static_cast<const draco::Mesh *>(
	    back->get())->num_faces() != faces->num_faces()) ||
	    (*back)->num_attributes() != mesh->num_attributes())
		return fail_at(c->diag, QR_ERR_INTERNAL, ext,
		    "the re-encoded Draco stream does not decode to the same "
		    "geometry");
	for (int a = 0; a < mesh->num_attributes(); a++)
		if ((*back)->GetAttributeByUniqueId(
		    mesh->attribute(a)->unique_id()) == nullptr)
			return fail_at(c->diag, QR_ERR_INTERNAL, ext,
			    "the re-encoded Draco stream lost attribute id %u",
			    mesh->attribute(a)->unique_id());
	// Internal check: the rotated values come back, within the
	// stream's quantization step.
	for (const auto &w : want) {
		uint32_t uid = mesh->attribute(w.first)->unique_id();
		const draco::PointAttribute *got =
		    (*back)->GetAttributeByUniqueId(uid);
		const draco::PointAttribute *r = raw->GetAttributeByUniqueId(uid);
		double s = w.second.scale;
		double tol = draco_tolerance(r, w.second, s == 1 &&
		    got != nullptr && got->data_type() == draco::DT_FLOAT32 ?
		    0 : 1 / s);

		if (got == nullptr || !same_columns(w.second,
		    sorted_columns(**back, *got, s, nullptr, nullptr), tol))
			return fail_at(c->diag, QR_ERR_INTERNAL, ext, "internal "
			    "check: the re-encoded Draco stream does not decode "
			    "to the rotated values of attribute id %u (within "
			    "%.3g)", uid, tol);
	}
	return QR_OK;
}

// The POSITION accessor's min and max from the positions of back (the
// new stream decoded), when the accessor has no bufferView of its own.
qr_status
position_bounds(Context *c, size_t m, size_t p, const std::string &ext,
    const draco::PointCloud &back)
{
	double lo[3] = { INFINITY, INFINITY, INFINITY };
	double hi[3] = { -INFINITY, -INFINITY, -INFINITY };

	// POSITION bounds, as a decoder will see them.
	int64_t uid = qr_gltf_draco_attribute(c->g, m, p, "POSITION");
	const draco::PointAttribute *pos = uid >= 0 ?
	    back.GetAttributeByUniqueId((uint32_t)uid) : nullptr;

	// Bounds in the accessor's own terms: codes for integer data (as
	// for any quantized accessor), values for float data.
	for (draco::AttributeValueIndex i(0); pos != nullptr &&
	    i < (uint32_t)pos->size(); i++) {
		double f[4];

		if (!pos->ConvertValue<double>(i, 3, f))
			return fail_at(c->diag, QR_ERR_INTERNAL, ext,
			    "the re-encoded Draco positions cannot be read");
		for (int k = 0; k < 3; k++) {
			lo[k] = std::fmin(lo[k], f[k]);
			hi[k] = std::fmax(hi[k], f[k]);
		}
	}
	int64_t acc = qr_gltf_find_attribute(c->g, m, p, -1, "POSITION");
	qr_gltf_accessor_info ai;

	if (pos != nullptr && acc >= 0 &&
	    qr_gltf_accessor(c->g, (size_t)acc, &ai) == QR_OK &&
	    ai.buffer_view < 0) {
		const qrj::Value *a = c->doc.at("/accessors/" +
		    std::to_string(acc));
		const qrj::Value *mn = a != nullptr ? c->doc.member(*a, "min") :
		    nullptr;
		const qrj::Value *mx = a != nullptr ? c->doc.member(*a, "max") :
		    nullptr;

		if (mn != nullptr)
			c->doc.replace(*mn, number_list(lo, 3));
		if (mx != nullptr)
			c->doc.replace(*mx, number_list(hi, 3));
	}
	return QR_OK;
}

// Puts the new stream out into v's buffer: the view of primitive pi
// takes it when only this primitive names it, else a new view does.
qr_status
place_stream(Context *c, const qr_gltf_primitive_info &pi,
    const qr_gltf_buffer_view_info &v, const std::string &ext,
    const draco::EncoderBuffer &out)
{
	size_t at = c->buffers[v.buffer].append(out.data(), out.size());
	size_t old = (size_t)pi.draco_buffer_view;

	c->buffers[v.buffer].recoded = true;
	// A view that only this primitive names takes the new stream, and
	// its old bytes become unreferenced (finish() drops them).
	if (!v.meshopt && extensions_all_known(c) &&
	    names_of_view(c->doc, old) == 1 &&
	    c->moved.find(old) == c->moved.end()) {
		c->moved[old] = std::make_pair(at, out.size());
		c->report.draco++;
		return QR_OK;
	}
	size_t view = c->views.add("{\"buffer\":" + std::to_string(v.buffer) +
	    ",\"byteOffset\":" + std::to_string(at) + ",\"byteLength\":" +
	    std::to_string(out.size()) + "}");
	const qrj::Value *bv = c->doc.at(ext + "/bufferView");

	if (bv == nullptr)
		return QR_ERR_INTERNAL;
	c->doc.replace(*bv, std::to_string(view));
	c->report.draco++;
	return QR_OK;
}

using OpenStream = DracoCache::Stream;

// Opens the stream of primitive (m, p) of g into *out: its view there
// and long enough, its counts within the draco-ratio limit and agreeing
// with the accessors, then decoded.
qr_status
open_stream(const qr_gltf *g, qr_diag *diag, size_t m, size_t p,
    OpenStream *out)
{
	qr_diag why;
	qr_status st;

	out->ext = "/meshes/" + std::to_string(m) + "/primitives/" +
	    std::to_string(p) + "/extensions/KHR_draco_mesh_compression";
	if (qr_gltf_primitive(g, m, p, &out->pi) != QR_OK ||
	    qr_gltf_buffer_view(g, (size_t)out->pi.draco_buffer_view,
	    &out->v) != QR_OK)
		return QR_ERR_INTERNAL;
	if (out->v.data == nullptr || out->v.byte_length < 9)
		return fail_at(diag, QR_ERR_PARSE, out->ext + "/bufferView",
		    "the Draco stream is missing or too short");
	if ((st = check_counts(g, diag, out->pi, m, p, out->v, out->ext,
	    &out->header)) != QR_OK)
		return st;
	out->mesh = decode(out->v.data, out->v.byte_length, false, &why);
	if (out->mesh != nullptr)
		out->raw = decode(out->v.data, out->v.byte_length, true, &why);
	if (out->mesh == nullptr || out->raw == nullptr)
		return fail_at(diag, QR_ERR_PARSE, out->ext + "/bufferView",
		    "%s", why.msg);
	if (!qrd::all_finite(*out->mesh, &why))
		return fail_at(diag, QR_ERR_PARSE, out->ext + "/bufferView",
		    "%s", why.msg);
	return QR_OK;
}

// Draco's encoder counts each symbol of an integer or quantized attribute
// in a table as long as the largest symbol (a prediction residual, up to
// twice the values' span): 30 quantization bits or values spread over 2^31
// would take gigabytes.  Such an attribute is refused, by the limit
// draco-symbols, before the encoder is asked.
qr_status
check_symbols(Context *c, const std::string &ext,
    const draco::PointAttribute &att, int bits)
{
	uint64_t max = c->g->lim.draco_symbols, span = 0;

	if (bits > 0) {
		span = (uint64_t)2 << bits;
	} else if (att.data_type() != draco::DT_FLOAT32 &&
	    att.data_type() != draco::DT_FLOAT64 &&
	    att.data_type() != draco::DT_BOOL && att.size() > 0) {
		int n = att.num_components();
		std::vector<double> v((size_t)n);
		double lo = 0, hi = 0;

		for (draco::AttributeValueIndex i(0);
		    i < (uint32_t)att.size(); i++) {
			att.ConvertValue<double>(i, n, v.data());
			for (int k = 0; k < n; k++) {
				lo = i.value() == 0 && k == 0 ? v[0] :
				    std::min(lo, v[(size_t)k]);
				hi = i.value() == 0 && k == 0 ? v[0] :
				    std::max(hi, v[(size_t)k]);
			}
		}
		span = (uint64_t)std::min(2 * (hi - lo) + 1, 0x1p63);
	}
	if (span <= max)
		return QR_OK;
	return fail_limit(c->diag, QR_LIMIT_DRACO_SYMBOLS, max, ext +
	    "/attributes", "re-encoding Draco attribute %d would count %llu "
	    "symbols", att.unique_id(), (unsigned long long)span);
}

} // namespace

qr_status
DracoCache::open(const qr_gltf *g, size_t m, size_t p, qr_diag *diag,
    const Stream **out)
{
	std::unique_ptr<Stream> &slot = streams_[std::make_pair(m, p)];
	qr_status st;

	if (slot == nullptr) {
		std::unique_ptr<Stream> s(new Stream());

		if ((st = open_stream(g, diag, m, p, s.get())) != QR_OK) {
			streams_.erase(std::make_pair(m, p));
			return st;
		}
		slot = std::move(s);
	}
	*out = slot.get();
	return QR_OK;
}

qr_status
rotate_draco(Context *c, size_t m, size_t p, const double *t)
{
	qr_gltf_primitive_info pi;
	OpenStream os;
	qr_status st;

	if (qr_gltf_primitive(c->g, m, p, &pi) != QR_OK)
		return QR_ERR_INTERNAL;
	if (pi.target_count > 0)
		return fail_at(c->diag, QR_ERR_UNSUPPORTED, "/meshes/" +
		    std::to_string(m) + "/primitives/" + std::to_string(p) +
		    "/targets", "morph targets on a Draco-compressed primitive "
		    "cannot be rotated by this version");
	if ((st = open_stream(c->g, c->diag, m, p, &os)) != QR_OK)
		return st;
	const std::string &ext = os.ext;
	const DracoCounts &header = os.header;
	std::unique_ptr<draco::PointCloud> &mesh = os.mesh, &raw = os.raw;
	// Draco decodes a mesh stream to a draco::Mesh.
	const draco::Mesh *faces = header.mesh ?
	    static_cast<const draco::Mesh *>(mesh.get()) : nullptr;
	draco::ExpertEncoder enc = faces != nullptr ?
	    draco::ExpertEncoder(*faces) : draco::ExpertEncoder(*mesh);

	// Every attribute keeps its quantization.
	for (int a = 0; a < mesh->num_attributes(); a++) {
		const draco::PointAttribute *r = raw->attribute(a);
		int bits = r != nullptr ? bits_of(*r) : -1;

		if (bits > 0)
			enc.SetAttributeQuantization(a, bits);
		if ((st = check_symbols(c, ext, *mesh->attribute(a), bits)) !=
		    QR_OK)
			return st;
	}
	// What the new stream must decode to, by attribute id.
	std::vector<std::pair<int, Columns>> want;
	draco::EncoderBuffer out;
	std::unique_ptr<draco::PointCloud> back;

	if ((st = rotate_attributes(c, m, p, ext, mesh.get(), t, &want)) !=
	    QR_OK ||
	    (st = encode_checked(c, ext, enc, mesh.get(), raw.get(), faces,
	    header, want, &out, &back)) != QR_OK ||
	    (st = position_bounds(c, m, p, ext, *back)) != QR_OK)
		return st;
	return place_stream(c, pi, os.v, ext, out);
}

qr_status
draco_positions(const qr_gltf *g, size_t m, size_t p, std::vector<double> *pos,
    double *step, DracoCache *cache, qr_diag *diag)
{
	qr_gltf_accessor_info ai;
	const OpenStream *os;
	qr_status st;

	if ((st = cache->open(g, m, p, diag, &os)) != QR_OK)
		return st;
	const std::string &ext = os->ext;
	const std::unique_ptr<draco::PointCloud> &mesh = os->mesh,
	    &raw = os->raw;
	int64_t uid = qr_gltf_draco_attribute(g, m, p, "POSITION");
	int64_t acc = qr_gltf_find_attribute(g, m, p, -1, "POSITION");
	int id = uid >= 0 ? mesh->GetAttributeIdByUniqueId((uint32_t)uid) : -1;
	const draco::PointAttribute *att = id >= 0 ? mesh->attribute(id) :
	    nullptr;

	if (att == nullptr || acc < 0 ||
	    qr_gltf_accessor(g, (size_t)acc, &ai) != QR_OK ||
	    ai.count != mesh->num_points() || att->num_components() < 3)
		return fail_at(diag, QR_ERR_PARSE, ptr_key(ext + "/attributes",
		    "POSITION"), "the Draco attribute does not match its "
		    "accessor (id, count or components)");
	double scale = ai.component_type != GL_FLOAT && ai.normalized ?
	    norm_scale(ai.component_type) : 1;
	draco::AttributeQuantizationTransform q;

	pos->clear();
	pos->reserve(3 * mesh->num_points());
	for (draco::PointIndex i(0); i < mesh->num_points(); i++) {
		double val[4] = { 0, 0, 0, 0 };

		att->ConvertValue<double>(att->mapped_index(i),
		    (int8_t)att->num_components(), val);
		for (int k = 0; k < 3; k++)
			pos->push_back(scale != 1 ? std::fmax(val[k] / scale,
			    -1) : val[k]);
	}
	// A quantized attribute is one step of its range off at most; codes
	// of integer data are a code apart.
	*step = raw->attribute(id) != nullptr &&
	    q.InitFromAttribute(*raw->attribute(id)) ? q.range() /
	    (double)((1 << q.quantization_bits()) - 1) / scale :
	    scale != 1 || ai.component_type != GL_FLOAT ? 1 / scale : 0;
	return QR_OK;
}


qr_status
draco_values(const qr_gltf *g, size_t m, size_t p, const char *semantic,
    uint32_t n, std::vector<double> *out, bool *found, DracoCache *cache,
    qr_diag *diag)
{
	qr_gltf_accessor_info ai;
	const OpenStream *os;
	qr_status st;
	int64_t uid = qr_gltf_draco_attribute(g, m, p, semantic);
	int64_t acc = qr_gltf_find_attribute(g, m, p, -1, semantic);

	out->clear();
	*found = uid >= 0 && acc >= 0;
	if (!*found)
		return QR_OK;
	if ((st = cache->open(g, m, p, diag, &os)) != QR_OK)
		return st;
	const std::unique_ptr<draco::PointCloud> &mesh = os->mesh;
	int id = mesh->GetAttributeIdByUniqueId((uint32_t)uid);
	const draco::PointAttribute *att = id >= 0 ? mesh->attribute(id) :
	    nullptr;

	if (att == nullptr || qr_gltf_accessor(g, (size_t)acc, &ai) != QR_OK ||
	    ai.count != mesh->num_points())
		return fail_at(diag, QR_ERR_PARSE, ptr_key(os->ext +
		    "/attributes", semantic), "the Draco attribute does not "
		    "match its accessor (id or count)");
	double scale = ai.component_type != GL_FLOAT && ai.normalized ?
	    norm_scale(ai.component_type) : 1;

	out->reserve((size_t)n * mesh->num_points());
	for (draco::PointIndex i(0); i < mesh->num_points(); i++) {
		double val[4] = { 0, 0, 0, 0 };

		att->ConvertValue<double>(att->mapped_index(i),
		    (int8_t)std::min((int)att->num_components(), 4), val);
		for (uint32_t k = 0; k < n; k++)
			out->push_back(scale != 1 ? std::fmax(val[k] / scale,
			    -1) : val[k]);
	}
	return QR_OK;
}

qr_status
draco_triangles(const qr_gltf *g, size_t m, size_t p, std::vector<double> *idx,
    DracoCache *cache, qr_diag *diag)
{
	const OpenStream *os;
	qr_status st;

	idx->clear();
	if ((st = cache->open(g, m, p, diag, &os)) != QR_OK)
		return st;
	const draco::Mesh *mesh = os->header.mesh ?
	    static_cast<const draco::Mesh *>(os->mesh.get()) : nullptr;

	for (uint32_t f = 0; mesh != nullptr && f < mesh->num_faces(); f++)
		for (int k = 0; k < 3; k++)
			idx->push_back(mesh->face(draco::FaceIndex(f))[k].value());
	return QR_OK;
}

} // namespace qrg
