// KHR_draco_mesh_compression primitives: decoded with Draco's core
// decoder, POSITION / NORMAL / TANGENT values rotated, re-encoded with the
// original method and quantization bits, checked by decoding the result
// again.  The new stream is appended to the buffer of the old one and the
// extension pointed at it.  Draco's glTF readers are never used (they
// bring a second tinygltf, deps.md); Draco 1.5.5 lacks the security fixes
// of 1.5.6, so the stream is only decoded after the loader checked its
// view, and the decoded counts are compared with the accessors'.
#include <cmath>
#include <cstring>
#include <memory>
#include <string>

#include <draco/attributes/attribute_octahedron_transform.h>
#include <draco/attributes/attribute_quantization_transform.h>
#include <draco/compression/decode.h>
#include <draco/compression/expert_encode.h>
#include <draco/mesh/mesh.h>

#include "gltf_edit.hpp"
#include "gltf_internal.hpp"

namespace qrg {

namespace {

std::unique_ptr<draco::Mesh>
decode(const unsigned char *p, size_t n, bool raw, std::string *why)
{
	draco::DecoderBuffer db;
	draco::Decoder d;

	db.Init((const char *)p, n);
	if (raw)
		for (int t = 0; t < draco::GeometryAttribute::NAMED_ATTRIBUTES_COUNT;
		    t++)
			d.SetSkipAttributeTransform(
			    (draco::GeometryAttribute::Type)t);
	auto so = d.DecodeMeshFromBuffer(&db);

	if (!so.ok()) {
		*why = so.status().error_msg_string();
		return nullptr;
	}
	return std::move(so).value();
}

// The quantization bits an attribute was stored with, or -1.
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

} // namespace

qr_status
rotate_draco(Context *c, size_t m, size_t p, const double *t)
{
	qr_gltf_primitive_info pi;
	qr_gltf_buffer_view_info v;
	std::string pp = "/meshes/" + std::to_string(m) + "/primitives/" +
	    std::to_string(p);
	std::string ext = pp + "/extensions/KHR_draco_mesh_compression";
	std::string why;

	if (qr_gltf_primitive(c->g, m, p, &pi) != QR_OK ||
	    qr_gltf_buffer_view(c->g, (size_t)pi.draco_buffer_view, &v) !=
	    QR_OK)
		return QR_ERR_INTERNAL;
	if (pi.target_count > 0)
		return fail_at(c->diag, QR_ERR_UNSUPPORTED, pp + "/targets",
		    "morph targets on a Draco-compressed primitive cannot be "
		    "rotated by this version; nothing was written");
	if (v.data == nullptr || v.byte_length < 9)
		return fail_at(c->diag, QR_ERR_PARSE, ext + "/bufferView",
		    "the Draco stream is missing or too short");
	std::unique_ptr<draco::Mesh> mesh = decode(v.data, v.byte_length,
	    false, &why), raw;

	if (mesh != nullptr)
		raw = decode(v.data, v.byte_length, true, &why);
	if (mesh == nullptr || raw == nullptr)
		return fail_at(c->diag, QR_ERR_PARSE, ext + "/bufferView",
		    "Draco cannot decode the stream: %s", why.c_str());
	int method = v.data[8];	// 0 sequential, 1 edgebreaker
	static const char *const semantics[] = { "POSITION", "NORMAL",
	    "TANGENT" };
	double lo[3] = { INFINITY, INFINITY, INFINITY };
	double hi[3] = { -INFINITY, -INFINITY, -INFINITY };
	draco::ExpertEncoder enc(*mesh);

	// Every attribute keeps its quantization.
	for (int a = 0; a < mesh->num_attributes(); a++) {
		const draco::PointAttribute *r = raw->attribute(a);
		int bits = r != nullptr ? bits_of(*r) : -1;

		if (bits > 0)
			enc.SetAttributeQuantization(a, bits);
	}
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

		for (draco::AttributeValueIndex i(0); i < (uint32_t)att->size();
		    i++) {
			float f[4];
			double in[3], out[3];

			att->GetValue(i, f);
			for (int k = 0; k < 3; k++)
				in[k] = f[k];
			for (int r = 0; r < 3; r++) {
				out[r] = c->rot->r.m[r * 3] * in[0] +
				    c->rot->r.m[r * 3 + 1] * in[1] +
				    c->rot->r.m[r * 3 + 2] * in[2];
				if (position && t != nullptr)
					out[r] += t[r];
			}
			for (int k = 0; k < 3; k++)
				f[k] = (float)out[k];
			att->SetAttributeValue(i, f);
		}
	}
	enc.SetEncodingMethod(method == 0 ? draco::MESH_SEQUENTIAL_ENCODING :
	    draco::MESH_EDGEBREAKER_ENCODING);
	draco::EncoderBuffer out;
	draco::Status st = enc.EncodeToBuffer(&out);

	if (!st.ok())
		return fail_at(c->diag, QR_ERR_UNSUPPORTED, ext,
		    "Draco cannot re-encode the rotated primitive: %s; nothing "
		    "was written", st.error_msg_string().c_str());
	// The new stream must decode to the same counts and attributes.
	std::unique_ptr<draco::Mesh> back = decode((const unsigned char *)
	    out.data(), out.size(), false, &why);

	if (back == nullptr || back->num_points() != mesh->num_points() ||
	    back->num_faces() != mesh->num_faces() ||
	    back->num_attributes() != mesh->num_attributes())
		return fail_at(c->diag, QR_ERR_INTERNAL, ext,
		    "the re-encoded Draco stream does not decode to the same "
		    "mesh");
	for (int a = 0; a < mesh->num_attributes(); a++)
		if (back->GetAttributeByUniqueId(
		    mesh->attribute(a)->unique_id()) == nullptr)
			return fail_at(c->diag, QR_ERR_INTERNAL, ext,
			    "the re-encoded Draco stream lost attribute id %u",
			    mesh->attribute(a)->unique_id());
	// POSITION bounds, as a decoder will see them.
	int64_t uid = qr_gltf_draco_attribute(c->g, m, p, "POSITION");
	const draco::PointAttribute *pos = uid >= 0 ?
	    back->GetAttributeByUniqueId((uint32_t)uid) : nullptr;

	for (draco::AttributeValueIndex i(0); pos != nullptr &&
	    i < (uint32_t)pos->size(); i++) {
		float f[4];

		pos->GetValue(i, f);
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
	size_t at = c->buffers[v.buffer].append(out.data(), out.size());
	size_t view = c->views.add("{\"buffer\":" + std::to_string(v.buffer) +
	    ",\"byteOffset\":" + std::to_string(at) + ",\"byteLength\":" +
	    std::to_string(out.size()) + "}");
	const qrj::Value *bv = c->doc.at(ext + "/bufferView");

	if (bv == nullptr)
		return QR_ERR_INTERNAL;
	c->doc.replace(*bv, std::to_string(view));
	return QR_OK;
}

} // namespace qrg
