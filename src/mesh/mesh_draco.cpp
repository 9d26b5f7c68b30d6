/*
 * Draco files (.drc) of a conversion: read into a mesh and written from
 * one with Draco's own decoder and encoder, under the limits of Draco in
 * glTF (draco-ratio before decoding, draco-symbols before encoding); see
 * mesh_write.h.
 */
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>

#include "draco_stream.hpp"
#include "mesh_write.h"

namespace {

// Values a stream may decode to before draco-ratio applies, as for glTF.
const uint64_t VALUES_FREE = (uint64_t)1 << 20;

// The attribute of type t, first of its kind, or nullptr.
const draco::PointAttribute *
named(const draco::PointCloud &pc, draco::GeometryAttribute::Type t)
{
	int id = pc.GetNamedAttributeId(t);

	return id >= 0 ? pc.attribute(id) : nullptr;
}

// Point i's n values of att as doubles (a colour's codes over their
// largest value).
void
values(const draco::PointAttribute &att, uint32_t i, int n, double *out)
{
	draco::AttributeValueIndex v = att.mapped_index(draco::PointIndex(i));
	double scale = 1;

	std::fill(out, out + n, 0.0);
	att.ConvertValue<double>(v, (int8_t)n, out);
	if (att.attribute_type() == draco::GeometryAttribute::COLOR) {
		if (att.data_type() == draco::DT_UINT8)
			scale = 255;
		else if (att.data_type() == draco::DT_UINT16)
			scale = 65535;
		for (int k = 0; k < n; k++)
			out[k] /= scale;
	}
}

// Fills m from the decoded pc, whose float values are finite; counts
// what it has no place for.
void
fill(const draco::PointCloud &pc, qr_mesh *m)
{
	const draco::PointAttribute *pos = named(pc,
	    draco::GeometryAttribute::POSITION);
	const draco::PointAttribute *nrm = named(pc,
	    draco::GeometryAttribute::NORMAL);
	const draco::PointAttribute *tex = named(pc,
	    draco::GeometryAttribute::TEX_COORD);
	const draco::PointAttribute *col = named(pc,
	    draco::GeometryAttribute::COLOR);
	int used = (pos != nullptr) + (nrm != nullptr) + (tex != nullptr) +
	    (col != nullptr);

	m->extra.custom += (uint64_t)(pc.num_attributes() - used);
	m->has_alpha = col != nullptr && col->num_components() > 3;
	// A double attribute is kept in double, and so is one of 32-bit
	// integers, which a float cannot hold exactly.
	for (const draco::PointAttribute *a : { pos, nrm, tex })
		if (a != nullptr && (a->data_type() == draco::DT_FLOAT64 ||
		    (a->data_type() != draco::DT_FLOAT32 &&
		    draco::DataTypeLength(a->data_type()) >= 4)))
			qr_mesh_widen(m, a->data_type() == draco::DT_FLOAT64);
	for (uint32_t i = 0; pos != nullptr && i < pc.num_points(); i++) {
		double v[4];

		values(*pos, i, 3, v);
		qr_mesh_position(m, v);
		if (nrm != nullptr) {
			values(*nrm, i, 3, v);
			qr_mesh_normal(m, v);
		}
		if (tex != nullptr) {
			values(*tex, i, 2, v);
			qr_mesh_texcoord(m, v);
		}
		if (col != nullptr) {
			float c[4] = { 0, 0, 0, 1 };

			values(*col, i, 4, v);
			for (int k = 0; k < 4 && k < col->num_components(); k++)
				c[k] = (float)std::fmin(std::fmax(v[k], 0), 1);
			qr_mesh_color(m, c);
		}
	}
	if (pc.num_attributes() == 0 || pos == nullptr)
		return;
	const draco::Mesh *mesh = dynamic_cast<const draco::Mesh *>(&pc);

	for (uint32_t f = 0; mesh != nullptr && f < mesh->num_faces(); f++) {
		const draco::Mesh::Face &face = mesh->face(draco::FaceIndex(f));

		qr_mesh_face_begin(m);
		for (int k = 0; k < 3; k++)
			qr_mesh_face_corner(m, face[k].value(), -1, -1);
		qr_mesh_face_end(m);
	}
}

// Adds to pc an attribute of type t with n float components, the mesh's
// values (count a vertex, n each) set point by point.
int
add_floats(draco::PointCloud *pc, draco::GeometryAttribute::Type t, int n,
    size_t count, const double *d, const float *f, int stride)
{
	draco::GeometryAttribute ga;

	ga.Init(t, nullptr, (uint8_t)n, draco::DT_FLOAT32, false,
	    (int64_t)(sizeof(float) * (size_t)n), 0);
	int id = pc->AddAttribute(ga, true, (uint32_t)count);
	draco::PointAttribute *att = pc->attribute(id);

	for (size_t i = 0; i < count; i++) {
		float v[4];

		for (int k = 0; k < n; k++)
			v[k] = d != nullptr ? (float)d[(size_t)stride * i + k] :
			    f[(size_t)stride * i + k];
		att->SetAttributeValue(draco::AttributeValueIndex((uint32_t)i),
		    v);
	}
	return id;
}

// The same for one of m's vector arrays a (n numbers a vertex), stored
// as float or double.
int
add_vectors(draco::PointCloud *pc, draco::GeometryAttribute::Type t, int n,
    const qr_mesh *m, const qr_array *a)
{
	return add_floats(pc, t, n, a->count, m->doubles ?
	    static_cast<const double *>(a->data) : nullptr, m->doubles ?
	    nullptr : static_cast<const float *>(a->data), n);
}

} // namespace

extern "C" qr_status
qr_drc_read(const char *data, size_t len, const qr_limits *lim,
    qr_mesh *m, qr_drc_info *info, qr_diag *diag)
{
	memset(info, 0, sizeof(*info));
	try {
		qrd::DracoCounts dc;
		const unsigned char *p = (const unsigned char *)data;
		uint64_t ratio = qr_limit_get(lim, QR_LIMIT_DRACO_RATIO);

		if (!qrd::read_counts(p, len, &dc, diag))
			return QR_ERR_PARSE;
		if (3 * dc.faces + dc.points > VALUES_FREE + ratio * len) {
			info->over_limit = 1;
			return qr_diag_set(diag, QR_ERR_UNSUPPORTED, 0, "the "
			    "Draco stream of %zu bytes claims %llu faces and "
			    "%llu points, too many values for its size: over "
			    "the limit draco-ratio=%llu", len,
			    (unsigned long long)dc.faces,
			    (unsigned long long)dc.points,
			    (unsigned long long)ratio);
		}
		std::unique_ptr<draco::PointCloud> pc = qrd::decode(p, len,
		    false, diag), raw;

		if (pc == nullptr || (raw = qrd::decode(p, len, true,
		    diag)) == nullptr)
			return QR_ERR_PARSE;
		info->mesh = dc.mesh;
		info->sequential = dc.sequential;
		for (int a = 0; a < raw->num_attributes(); a++) {
			int t = raw->attribute(a)->attribute_type();

			if (t >= 0 && t < 4 && info->bits[t] == 0)
				info->bits[t] = qrd::bits_of(*raw->attribute(a));
		}
		if (!qrd::all_finite(*pc, diag))
			return QR_ERR_PARSE;
		fill(*pc, m);
		return m->failed ? QR_ERR_NOMEM : QR_OK;
	} catch (const std::bad_alloc &) {
		return QR_ERR_NOMEM;
	} catch (const std::exception &e) {
		return qr_diag_set(diag, QR_ERR_INTERNAL, 0, "Draco: %s",
		    e.what());
	}
}

namespace {

// The point cloud (a draco::Mesh where m has faces) of m's vertices and
// faces.  A face naming one vertex twice is no triangle: Draco's encoders
// drop it, so it is dropped here, and counted in out.
std::unique_ptr<draco::PointCloud>
point_cloud(const qr_mesh *m, qr_mesh_written *out)
{
	namespace G = draco;
	bool faces = m->faces.count > 0;
	std::unique_ptr<G::PointCloud> pc(faces ?
	    static_cast<G::PointCloud *>(new G::Mesh()) : new G::PointCloud());
	size_t nv = m->positions.count;
	const uint32_t *c = (const uint32_t *)m->corners.data;

	pc->set_num_points((uint32_t)nv);
	add_vectors(pc.get(), G::GeometryAttribute::POSITION, 3, m,
	    &m->positions);
	if (m->normals.count > 0) {
		add_vectors(pc.get(), G::GeometryAttribute::NORMAL, 3, m,
		    &m->normals);
		// Octahedral codes hold directions: a zero normal comes back
		// as some unit one.
		for (size_t i = 0; i < nv; i++) {
			double n[3];

			qr_mesh_get(m, &m->normals, i, n);
			out->zero_normals += n[0] == 0 && n[1] == 0 &&
			    n[2] == 0;
		}
	}
	if (m->texcoords.count > 0)
		add_vectors(pc.get(), G::GeometryAttribute::TEX_COORD, 2, m,
		    &m->texcoords);
	if (m->colors.count > 0)
		add_floats(pc.get(), G::GeometryAttribute::COLOR,
		    m->has_alpha ? 4 : 3, nv, nullptr,
		    (const float *)m->colors.data, 4);
	for (size_t f = 0; faces && f < m->faces.count; f++) {
		const uint32_t *t = c + 3 * f;
		G::Mesh::Face face;

		if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
			out->dropped++;
			continue;
		}
		for (int k = 0; k < 3; k++)
			face[k] = G::PointIndex(t[k]);
		static_cast<G::Mesh *>(pc.get())->AddFace(face);
	}
	return pc;
}

// Sets enc's quantization of each kind of attribute: the input's where
// it was a .drc (info), else what glTF-Transform uses, 14, 10, 8 and 12
// bits; each within the limit draco-symbols (max), else
// QR_ERR_UNSUPPORTED.  The bits go into out.
qr_status
set_quantization(draco::Encoder *enc, const qr_drc_info *info, uint64_t max,
    qr_mesh_written *out, qr_diag *diag)
{
	namespace G = draco;
	static const int type[4] = { G::GeometryAttribute::POSITION,
	    G::GeometryAttribute::NORMAL, G::GeometryAttribute::COLOR,
	    G::GeometryAttribute::TEX_COORD };
	static const int fallback[4] = { 14, 10, 8, 12 };

	for (int k = 0; k < 4; k++) {
		int bits = info != nullptr && info->bits[k] > 0 ?
		    info->bits[k] : fallback[k];

		if (((uint64_t)2 << bits) > max)
			return qr_diag_set(diag, QR_ERR_UNSUPPORTED, 0,
			    "encoding with %d-bit quantization would count "
			    "%llu symbols: over the limit draco-symbols=%llu",
			    bits, (unsigned long long)((uint64_t)2 << bits),
			    (unsigned long long)max);
		enc->SetAttributeQuantization(
		    (G::GeometryAttribute::Type)type[k], bits);
		out->quantized[k] = bits;
	}
	return QR_OK;
}

} // namespace

extern "C" qr_status
qr_drc_write(const qr_mesh *m, const qr_drc_info *info, const qr_limits *lim,
    qr_mesh_written *out, qr_diag *diag)
{
	memset(out, 0, sizeof(*out));
	/* Draco's encoders fail on a geometry without points (kd-tree
	 * crashes). */
	if (m->positions.count == 0)
		return qr_diag_set(diag, QR_ERR_UNSUPPORTED, 0, "Draco cannot "
		    "hold a mesh without vertices");
	try {
		namespace G = draco;
		std::unique_ptr<G::PointCloud> pc = point_cloud(m, out);
		size_t nv = m->positions.count;
		bool faces = m->faces.count > out->dropped;
		bool sequential = info != nullptr && info->sequential;
		G::Encoder enc;
		G::EncoderBuffer buf;
		qr_status qs;

		if ((qs = set_quantization(&enc, info, qr_limit_get(lim,
		    QR_LIMIT_DRACO_SYMBOLS), out, diag)) != QR_OK)
			return qs;
		if (faces)
			enc.SetEncodingMethod(sequential ?
			    G::MESH_SEQUENTIAL_ENCODING :
			    G::MESH_EDGEBREAKER_ENCODING);
		else
			enc.SetEncodingMethod(sequential ?
			    G::POINT_CLOUD_SEQUENTIAL_ENCODING :
			    G::POINT_CLOUD_KD_TREE_ENCODING);
		G::Status st = faces ? enc.EncodeMeshToBuffer(
		    *static_cast<G::Mesh *>(pc.get()), &buf) :
		    enc.EncodePointCloudToBuffer(*pc, &buf);

		if (!st.ok())
			return qr_diag_set(diag, QR_ERR_UNSUPPORTED, 0, "Draco "
			    "cannot encode it: %s", st.error_msg_string().c_str());
		// Internal check: the stream decodes to as many points and
		// faces.
		qr_diag scratch;
		std::unique_ptr<G::PointCloud> back = qrd::decode(
		    (const unsigned char *)buf.data(), buf.size(), false,
		    &scratch);
		const G::Mesh *bm = dynamic_cast<const G::Mesh *>(back.get());

		if (back == nullptr || (faces && (bm == nullptr ||
		    bm->num_faces() != m->faces.count - out->dropped)) ||
		    (!faces && back->num_points() != nv))
			return qr_diag_set(diag, QR_ERR_INTERNAL, 0, "internal "
			    "check: the Draco stream written does not decode "
			    "to the same geometry");
		if ((out->data = (unsigned char *)malloc(buf.size() + 1)) ==
		    nullptr)
			return QR_ERR_NOMEM;
		memcpy(out->data, buf.data(), buf.size());
		out->len = buf.size();
		return QR_OK;
	} catch (const std::bad_alloc &) {
		return QR_ERR_NOMEM;
	} catch (const std::exception &e) {
		return qr_diag_set(diag, QR_ERR_INTERNAL, 0, "Draco: %s",
		    e.what());
	}
}
