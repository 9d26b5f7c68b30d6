// The world-space geometry of a glTF scene, for --preview; see
// include/quatrot/gltf_geometry.h.  It walks the default scene as
// qr_gltf_scene_pivots() does (gltf_root.cpp): world matrices at rest,
// default morph weights.
#include <cstring>
#include <new>
#include <string>
#include <vector>

#include "gltf_edit.hpp"
#include "gltf_internal.hpp"
#include "quatrot/gltf_geometry.h"

namespace {

// The values of accessor a as glTF defines them: count elements of n
// components each (the first n of the element), sparse values in place of
// the base, zeros without a view; QR_ERR_UNSUPPORTED where the bytes are
// compressed (meshopt), what naming it.
qr_status
accessor_values(const qr_gltf *g, int64_t a, uint32_t n, const char *what,
    std::vector<double> *out, qr_gltf_diag *diag)
{
	qr_gltf_accessor_info acc;

	if (qr_gltf_accessor(g, (size_t)a, &acc) != QR_OK ||
	    acc.components < n)
		return QR_ERR_INTERNAL;
	if ((acc.data == nullptr && acc.buffer_view >= 0) ||
	    (acc.sparse_count > 0 && (acc.sparse_indices == nullptr ||
	    acc.sparse_values == nullptr)))
		return qrg::fail_at(diag, QR_ERR_UNSUPPORTED, "/accessors/" +
		    std::to_string(a), "meshopt-compressed %s cannot be read "
		    "for a preview", what);
	out->assign(acc.count * n, 0.0);
	for (uint64_t i = 0; acc.data != nullptr && i < acc.count; i++)
		for (uint32_t k = 0; k < n; k++)
			(*out)[i * n + k] = qrg::component(acc.data +
			    i * acc.stride + k * acc.component_size,
			    acc.component_type, acc.normalized);
	uint32_t isize = acc.sparse_index_type == 5121 ? 1 :
	    acc.sparse_index_type == 5123 ? 2 : 4;

	for (uint64_t s = 0; s < acc.sparse_count; s++) {
		uint64_t i = (uint64_t)qrg::component(acc.sparse_indices +
		    s * isize, acc.sparse_index_type, 0);
		const unsigned char *e = acc.sparse_values +
		    s * acc.element_size;

		for (uint32_t k = 0; k < n && i < acc.count; k++)
			(*out)[i * n + k] = qrg::component(e +
			    k * acc.component_size, acc.component_type,
			    acc.normalized);
	}
	return QR_OK;
}

// Adds the primitive's topology over its vertices first .. first+count-1
// (through idx when it has indices): glTF's modes 0 to 6.
void
add_topology(qr_geometry *out, uint32_t mode, const std::vector<double> *idx,
    int64_t first, size_t count)
{
	size_t n = idx != nullptr ? idx->size() : count;
	auto v = [&](size_t i) {
		return first + (idx != nullptr ? (int64_t)(*idx)[i] : (int64_t)i);
	};

	switch (mode) {
	case 0:
		for (size_t i = 0; i < n; i++)
			qr_geometry_point(out, v(i));
		break;
	case 1:
		for (size_t i = 0; i + 1 < n; i += 2)
			qr_geometry_line(out, v(i), v(i + 1));
		break;
	case 2:
	case 3:
		for (size_t i = 0; i + 1 < n; i++)
			qr_geometry_line(out, v(i), v(i + 1));
		if (mode == 2 && n > 2)
			qr_geometry_line(out, v(n - 1), v(0));
		break;
	case 4:
		for (size_t i = 0; i + 2 < n; i += 3)
			qr_geometry_triangle(out, v(i), v(i + 1), v(i + 2));
		break;
	case 5:
		// Every other triangle of a strip turns the other way.
		for (size_t i = 0; i + 2 < n; i++)
			qr_geometry_triangle(out, v(i), v(i + 1 + i % 2),
			    v(i + 2 - i % 2));
		break;
	case 6:
		for (size_t i = 1; i + 1 < n; i++)
			qr_geometry_triangle(out, v(i), v(i + 1), v(0));
		break;
	default:
		break;
	}
}

// Adds the primitives of mesh m placed by world, morph targets at weights
// w (the node's or the mesh's defaults).
qr_status
add_mesh(const qr_gltf *g, size_t m, const double world[16],
    const std::vector<double> &w, qr_geometry *out, qr_gltf_diag *diag)
{
	for (size_t p = 0; p < qr_gltf_primitive_count(g, m); p++) {
		std::string where = "/meshes/" + std::to_string(m) +
		    "/primitives/" + std::to_string(p);
		int64_t a = qr_gltf_find_attribute(g, m, p, -1, "POSITION");
		qr_gltf_primitive_info prim;
		std::vector<double> pos, delta, idx;
		qr_status st;

		if (a < 0)
			continue;
		if (qr_gltf_primitive(g, m, p, &prim) != QR_OK)
			return QR_ERR_INTERNAL;
		if (prim.draco_buffer_view >= 0)
			return qrg::fail_at(diag, QR_ERR_UNSUPPORTED, where,
			    "Draco-compressed positions cannot be read for a "
			    "preview");
		if ((st = accessor_values(g, a, 3, "positions", &pos,
		    diag)) != QR_OK)
			return st;
		for (size_t t = 0; t < prim.target_count && t < w.size(); t++) {
			int64_t d = qr_gltf_find_attribute(g, m, p, (int64_t)t,
			    "POSITION");

			if (d < 0 || w[t] == 0)
				continue;
			if ((st = accessor_values(g, d, 3, "morph targets",
			    &delta, diag)) != QR_OK)
				return st;
			for (size_t i = 0; i < pos.size() && i < delta.size();
			    i++)
				pos[i] += w[t] * delta[i];
		}
		if (prim.indices >= 0 && (st = accessor_values(g, prim.indices,
		    1, "indices", &idx, diag)) != QR_OK)
			return st;
		int64_t first = (int64_t)qr_geometry_vertices(out);

		for (size_t i = 0; i + 2 < pos.size(); i += 3) {
			double v[3];

			for (int r = 0; r < 3; r++)
				v[r] = world[r] * pos[i] + world[4 + r] *
				    pos[i + 1] + world[8 + r] * pos[i + 2] +
				    world[12 + r];
			qr_geometry_vertex(out, v);
		}
		add_topology(out, prim.mode, prim.indices >= 0 ? &idx : nullptr,
		    first, pos.size() / 3);
		if (out->failed)
			return QR_ERR_NOMEM;
	}
	return QR_OK;
}

// Adds node n's mesh and those of its children, parent being its parent's
// world matrix.
qr_status
add_node(const qr_gltf *g, uint32_t n, const double parent[16],
    qr_geometry *out, qr_gltf_diag *diag, size_t depth)
{
	qr_gltf_node_info info;
	double local[16], world[16];
	qr_status st;

	if (depth > g->lim.node_depth || qr_gltf_node(g, n, &info) != QR_OK)
		return QR_ERR_INTERNAL;
	qrg::local_matrix(info, local);
	qrg::mat4_mul(parent, local, world);
	const qrg::LNode &ln = qr_gltf_layout(g).nodes[n];

	if (info.mesh >= 0 && (st = add_mesh(g, (size_t)info.mesh, world,
	    ln.has_weights ? ln.weight_values :
	    qr_gltf_layout(g).meshes[(size_t)info.mesh].weight_values, out,
	    diag)) != QR_OK)
		return st;
	for (size_t c = 0; c < info.child_count; c++)
		if ((st = add_node(g, info.children[c], world, out, diag,
		    depth + 1)) != QR_OK)
			return st;
	return QR_OK;
}

} // namespace

extern "C" qr_status
qr_gltf_scene_geometry(const qr_gltf *g, qr_geometry *out, qr_gltf_diag *diag)
{
	try {
		static const double identity[16] = { 1, 0, 0, 0, 0, 1, 0, 0,
		    0, 0, 1, 0, 0, 0, 0, 1 };
		int64_t s = qr_gltf_default_scene(g);
		const uint32_t *roots = nullptr;
		size_t count = 0;
		qr_status st;

		if (qr_gltf_count(g, QR_GLTF_SCENES) == 0)
			return QR_OK;
		if (qr_gltf_scene(g, (size_t)(s < 0 ? 0 : s), &roots, &count) !=
		    QR_OK)
			return QR_ERR_INTERNAL;
		for (size_t i = 0; i < count; i++)
			if ((st = add_node(g, roots[i], identity, out, diag,
			    0)) != QR_OK)
				return st;
		return QR_OK;
	} catch (const std::bad_alloc &) {
		return QR_ERR_NOMEM;
	} catch (...) {
		return qrg::fail_at(diag, QR_ERR_INTERNAL, "",
		    "unexpected exception");
	}
}
