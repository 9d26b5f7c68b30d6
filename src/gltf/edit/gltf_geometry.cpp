// The world-space geometry of a glTF scene, for --preview and --verify;
// see include/quatrot/gltf_geometry.h.  It walks the default scene as
// qr_gltf_scene_pivots() does (gltf_root.cpp): world matrices at rest,
// default morph weights.
#include <cmath>
#include <cstring>
#include <new>
#include <string>
#include <vector>

#include "gltf_edit.hpp"
#include "gltf_internal.hpp"
#include "quatrot/gltf_geometry.h"

// The world-space points of --verify.
struct qr_gltf_points {
	std::vector<double> world;	// three per point
	std::vector<double> tolerance;	// one per point
	size_t compressed = 0;		// primitives not read
	size_t skinned = 0;		// skinned mesh instances not read
};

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

// One primitive of a mesh instance with POSITION values that can be read:
// the values with the default morph weights applied, its world matrix,
// what stores them, and its indices (empty when it has none).
struct Placed {
	const qr_gltf_primitive_info *prim;
	const std::vector<double> *pos;
	const std::vector<double> *idx;
	const double *world;
	// The step of one stored unit of the positions and of each weighted
	// morph target, per component: a float's ulp at the vector's norm is
	// left to the caller (0 here), a normalized code's 1 / scale, an
	// integer's 1.
	double code_step;
	bool is_float;
	// The sum of |weight| over the targets added (their storage matters
	// as the base's does).
	double weight_sum;
};

// What the walk hands each primitive to; compressed positions (Draco,
// meshopt) go to compressed(), which may refuse them.
struct Visitor {
	virtual ~Visitor() = default;
	virtual qr_status placed(const Placed &pl) = 0;
	virtual qr_status compressed(const std::string &where,
	    const char *what, qr_gltf_diag *diag) = 0;
	// Whether node rotations are read as unit quaternions (as the
	// rotation writes them) and skinned meshes, which skinning places
	// and not their node, are left out (counted by skinned()).
	virtual bool as_written() const { return false; }
	virtual void skinned() {}
};

double
code_step(const qr_gltf_accessor_info &acc)
{
	if (acc.component_type == 5126)
		return 0;
	return acc.normalized ? 1 / qrg::norm_scale(acc.component_type) : 1;
}

// Visits the primitives of mesh m placed by world, morph targets at
// weights w (the node's or the mesh's defaults).
qr_status
visit_mesh(const qr_gltf *g, size_t m, const double world[16],
    const std::vector<double> &w, Visitor *visit, qr_gltf_diag *diag)
{
	for (size_t p = 0; p < qr_gltf_primitive_count(g, m); p++) {
		std::string where = "/meshes/" + std::to_string(m) +
		    "/primitives/" + std::to_string(p);
		int64_t a = qr_gltf_find_attribute(g, m, p, -1, "POSITION");
		qr_gltf_primitive_info prim;
		qr_gltf_accessor_info acc;
		std::vector<double> pos, delta, idx;
		qr_status st;
		Placed pl;

		if (a < 0)
			continue;
		if (qr_gltf_primitive(g, m, p, &prim) != QR_OK ||
		    qr_gltf_accessor(g, (size_t)a, &acc) != QR_OK)
			return QR_ERR_INTERNAL;
		if (prim.draco_buffer_view >= 0 || (acc.data == nullptr &&
		    acc.buffer_view >= 0)) {
			bool draco = prim.draco_buffer_view >= 0;

			if ((st = visit->compressed(draco ? where :
			    "/accessors/" + std::to_string(a), draco ?
			    "Draco" : "meshopt", diag)) != QR_OK)
				return st;
			continue;
		}
		if ((st = accessor_values(g, a, 3, "positions", &pos,
		    diag)) != QR_OK)
			return st;
		pl.code_step = code_step(acc);
		pl.is_float = acc.component_type == 5126;
		pl.weight_sum = 0;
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
			pl.weight_sum += std::fabs(w[t]);
		}
		if (prim.indices >= 0 && (st = accessor_values(g, prim.indices,
		    1, "indices", &idx, diag)) != QR_OK)
			return st;
		pl.prim = &prim;
		pl.pos = &pos;
		pl.idx = prim.indices >= 0 ? &idx : nullptr;
		pl.world = world;
		if ((st = visit->placed(pl)) != QR_OK)
			return st;
	}
	return QR_OK;
}

// Visits node n's mesh and those of its children, parent being its
// parent's world matrix.
qr_status
visit_node(const qr_gltf *g, uint32_t n, const double parent[16],
    Visitor *visit, qr_gltf_diag *diag, size_t depth)
{
	qr_gltf_node_info info;
	double local[16], world[16];
	qr_status st;

	if (depth > g->lim.node_depth || qr_gltf_node(g, n, &info) != QR_OK)
		return QR_ERR_INTERNAL;
	if (visit->as_written() && info.has_rotation) {
		double *q = info.rotation, norm = std::sqrt(q[0] * q[0] +
		    q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);

		for (int k = 0; k < 4 && norm > 0; k++)
			q[k] /= norm;
	}
	qrg::local_matrix(info, local);
	qrg::mat4_mul(parent, local, world);
	const qrg::LNode &ln = qr_gltf_layout(g).nodes[n];

	if (info.mesh >= 0 && info.skin >= 0 && visit->as_written())
		visit->skinned();
	else if (info.mesh >= 0 && (st = visit_mesh(g, (size_t)info.mesh, world,
	    ln.has_weights ? ln.weight_values :
	    qr_gltf_layout(g).meshes[(size_t)info.mesh].weight_values, visit,
	    diag)) != QR_OK)
		return st;
	for (size_t c = 0; c < info.child_count; c++)
		if ((st = visit_node(g, info.children[c], world, visit, diag,
		    depth + 1)) != QR_OK)
			return st;
	return QR_OK;
}

// Visits every mesh instance of the default scene ("scene", else scene
// 0) at rest pose; nothing without scenes.
qr_status
visit_scene(const qr_gltf *g, Visitor *visit, qr_gltf_diag *diag)
{
	static const double identity[16] = { 1, 0, 0, 0, 0, 1, 0, 0,
	    0, 0, 1, 0, 0, 0, 0, 1 };
	int64_t s = qr_gltf_default_scene(g);
	const uint32_t *roots = nullptr;
	size_t count = 0;
	qr_status st;

	if (qr_gltf_count(g, QR_GLTF_SCENES) == 0)
		return QR_OK;
	if (qr_gltf_scene(g, (size_t)(s < 0 ? 0 : s), &roots, &count) != QR_OK)
		return QR_ERR_INTERNAL;
	for (size_t i = 0; i < count; i++)
		if ((st = visit_node(g, roots[i], identity, visit, diag,
		    0)) != QR_OK)
			return st;
	return QR_OK;
}

// The world-space position of local p[0..2] under world.
void
place(const double world[16], const double *p, double v[3])
{
	for (int r = 0; r < 3; r++)
		v[r] = world[r] * p[0] + world[4 + r] * p[1] +
		    world[8 + r] * p[2] + world[12 + r];
}

// --preview: vertices and topology; compressed positions refused.
struct GeometrySink : Visitor {
	qr_geometry *out;

	qr_status
	placed(const Placed &pl) override
	{
		int64_t first = (int64_t)qr_geometry_vertices(out);

		for (size_t i = 0; i + 2 < pl.pos->size(); i += 3) {
			double v[3];

			place(pl.world, pl.pos->data() + i, v);
			qr_geometry_vertex(out, v);
		}
		add_topology(out, pl.prim->mode, pl.idx, first,
		    pl.pos->size() / 3);
		return out->failed ? QR_ERR_NOMEM : QR_OK;
	}

	qr_status
	compressed(const std::string &where, const char *what,
	    qr_gltf_diag *diag) override
	{
		return qrg::fail_at(diag, QR_ERR_UNSUPPORTED, where,
		    "%s-compressed positions cannot be read for a preview",
		    what);
	}
};

// --verify: world positions, each with the error its storage allows.
struct PointsSink : Visitor {
	qr_gltf_points *out;

	qr_status
	placed(const Placed &pl) override
	{
		// |A x| <= |A|_F |x|, A the world matrix's linear part.
		double a = 0;

		for (int c = 0; c < 3; c++)
			for (int r = 0; r < 3; r++)
				a += pl.world[4 * c + r] * pl.world[4 * c + r];
		a = std::sqrt(a);
		for (size_t i = 0; i + 2 < pl.pos->size(); i += 3) {
			const double *p = pl.pos->data() + i;
			double n = std::sqrt(p[0] * p[0] + p[1] * p[1] +
			    p[2] * p[2]), step = pl.code_step;
			double v[3];

			// A float's ulp at the norm, the morph targets' at
			// the same scale.
			if (pl.is_float)
				step = n > 0 ? std::ldexp(1.0, std::ilogb(n) -
				    23) : 0x1p-149;
			place(pl.world, p, v);
			out->world.insert(out->world.end(), v, v + 3);
			out->tolerance.push_back(a * std::sqrt(3.0) * step *
			    (1 + pl.weight_sum));
		}
		return QR_OK;
	}

	qr_status
	compressed(const std::string &, const char *, qr_gltf_diag *) override
	{
		out->compressed++;
		return QR_OK;
	}

	bool as_written() const override { return true; }
	void skinned() override { out->skinned++; }
};

} // namespace

extern "C" qr_status
qr_gltf_scene_geometry(const qr_gltf *g, qr_geometry *out, qr_gltf_diag *diag)
{
	try {
		GeometrySink sink;

		sink.out = out;
		return visit_scene(g, &sink, diag);
	} catch (const std::bad_alloc &) {
		return QR_ERR_NOMEM;
	} catch (...) {
		return qrg::fail_at(diag, QR_ERR_INTERNAL, "",
		    "unexpected exception");
	}
}

extern "C" qr_status
qr_gltf_scene_points(const qr_gltf *g, qr_gltf_points **out,
    qr_gltf_diag *diag)
{
	try {
		PointsSink sink;
		qr_status st;

		*out = nullptr;
		sink.out = new qr_gltf_points();
		if ((st = visit_scene(g, &sink, diag)) != QR_OK) {
			delete sink.out;
			return st;
		}
		*out = sink.out;
		return QR_OK;
	} catch (const std::bad_alloc &) {
		return QR_ERR_NOMEM;
	} catch (...) {
		return qrg::fail_at(diag, QR_ERR_INTERNAL, "",
		    "unexpected exception");
	}
}

extern "C" size_t
qr_gltf_points_count(const qr_gltf_points *p)
{
	return p->tolerance.size();
}

extern "C" const double *
qr_gltf_points_world(const qr_gltf_points *p, size_t i, double *tolerance)
{
	*tolerance = p->tolerance[i];
	return p->world.data() + 3 * i;
}

extern "C" size_t
qr_gltf_points_compressed(const qr_gltf_points *p)
{
	return p->compressed;
}

extern "C" size_t
qr_gltf_points_skinned(const qr_gltf_points *p)
{
	return p->skinned;
}

extern "C" void
qr_gltf_points_free(qr_gltf_points *p)
{
	delete p;
}
