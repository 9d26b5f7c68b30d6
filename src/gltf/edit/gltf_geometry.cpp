// The world-space geometry of a glTF scene: one walk of the default
// scene at rest (world matrices, default morph weights) for --preview,
// --verify and the pivots (qr_gltf_scene_pivots(), add_mesh_positions()).
// See include/quatrot/gltf_geometry.h.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "gltf_edit.hpp"
#include "gltf_internal.hpp"
#include "quatrot/gltf_geometry.h"
#include "quatrot/gltf_rotate.h"
#include "quatrot/mesh.h"
#include "quatrot/verify.h"

// The world-space points of --verify.
struct qr_gltf_points {
	std::vector<double> world;	// three per point
	std::vector<double> tolerance;	// one per point
	// Runs of points [first, first + count) in an order of their own.
	struct Run {
		size_t first, count;
	};
	std::vector<Run> unordered;
};

// See gltf_edit.hpp.
qr_status
qrg::accessor_values(const qr_gltf *g, int64_t a, uint32_t n,
    const char *what, std::vector<double> *out, qr_diag *diag,
    bool decode)
{
	qr_gltf_accessor_info acc;
	std::vector<unsigned char> decoded;
	qr_status st;

	if (qr_gltf_accessor(g, (size_t)a, &acc) != QR_OK ||
	    acc.components < n)
		return QR_ERR_INTERNAL;
	if (acc.data == nullptr && acc.buffer_view >= 0 && decode) {
		if ((st = meshopt_decode(g, (size_t)acc.buffer_view,
		    &decoded, diag)) != QR_OK)
			return st;
		if (acc.byte_offset + (acc.count - 1) * acc.stride +
		    acc.element_size > decoded.size())
			return QR_ERR_INTERNAL;
		acc.data = decoded.data() + acc.byte_offset;
	}
	if ((acc.data == nullptr && acc.buffer_view >= 0) ||
	    (acc.sparse_count > 0 && (acc.sparse_indices == nullptr ||
	    acc.sparse_values == nullptr)))
		return fail_at(diag, QR_ERR_UNSUPPORTED, "/accessors/" +
		    std::to_string(a), "meshopt-compressed %s cannot be read "
		    "for a preview", what);
	out->assign(acc.count * n, 0.0);
	for (uint64_t i = 0; acc.data != nullptr && i < acc.count; i++)
		for (uint32_t k = 0; k < n; k++)
			(*out)[i * n + k] = component(acc.data +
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
			(*out)[i * n + k] = component(e +
			    k * acc.component_size, acc.component_type,
			    acc.normalized);
	}
	return QR_OK;
}

namespace {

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
	size_t mesh, primitive;
	// The default morph weights applied (the node's, else the mesh's).
	const std::vector<double> *morph;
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
	// A skinned instance (for --verify only): its joints' matrices, and
	// each vertex's joints and weights, four a set, sets one after the
	// other (sets values per vertex); nullptr without a skin.
	const struct Skin *skin = nullptr;
	const std::vector<double> *joints = nullptr, *weights = nullptr;
	size_t sets = 0;
	// The points come in an order of their own (a Draco stream's), so
	// that only the primitive's points as a whole can be compared.
	bool unordered = false;
};

// The joint matrices of a skin at rest: world(joint) times its inverse
// bind matrix, with the Frobenius norm of each and the bound of what
// storing the inverse bind matrix as float may move a point by, per unit
// of its norm plus one.
struct Skin {
	std::vector<double> mats;	// 16 a joint, column-major
	std::vector<double> norm;
	std::vector<double> ibm_tol;
};

// What the walk hands each primitive to; compressed positions (Draco,
// meshopt) go to compressed(), which may refuse them.
struct Visitor {
	// The Draco streams the walk decoded, each once.
	qrg::DracoCache draco;

	virtual ~Visitor() = default;
	virtual qr_status placed(const Placed &pl) = 0;
	// Where compressed positions go when they are not decoded (a
	// visitor that decodes never sees this).
	virtual qr_status
	compressed(const std::string &, const char *, qr_diag *)
	{
		return QR_ERR_INTERNAL;
	}
	// Whether node rotations are read as unit quaternions (as the
	// rotation writes them) and skinned meshes placed by their joints
	// (glTF's skinning at rest) rather than by their node.
	virtual bool as_written() const { return false; }
	// Whether Draco and meshopt compressed positions are decoded (else
	// they go to compressed()).
	virtual bool decodes() const { return as_written(); }
	// Whether the indices are wanted (what is drawn), or the vertices
	// alone.
	virtual bool wants_topology() const { return true; }
};

double
code_step(const qr_gltf_accessor_info &acc)
{
	if (acc.component_type == 5126)
		return 0;
	return acc.normalized ? 1 / qrg::norm_scale(acc.component_type) : 1;
}

// The world matrix of node n at rest, through its parents.
qr_status
node_world(const qr_gltf *g, uint32_t n, double world[16])
{
	double m[16], w[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
	int64_t at = n;

	const std::vector<qrg::LNode> &nodes = qr_gltf_layout(g).nodes;

	for (size_t depth = 0; at >= 0; depth++) {
		double t[16];

		if (depth > g->lim.node_depth || (size_t)at >= nodes.size())
			return QR_ERR_INTERNAL;
		const qrg::LNode &info = nodes[(size_t)at];

		qrg::local_matrix(info, m, true);
		qrg::mat4_mul(m, w, t);
		std::memcpy(w, t, sizeof(t));
		at = info.parent;
	}
	std::memcpy(world, w, sizeof(w));
	return QR_OK;
}

// Skin s's joint matrices at rest.
qr_status
make_skin(const qr_gltf *g, size_t s, Skin *out, qr_diag *diag)
{
	const qrg::LSkin &si = qr_gltf_layout(g).skins.at(s);
	std::vector<double> ibm;
	qr_status st;

	if (si.ibm >= 0 && (st = qrg::accessor_values(g, si.ibm, 16,
	    "inverse bind matrices", &ibm, diag, true)) != QR_OK)
		return st;
	for (size_t j = 0; j < si.joints.size(); j++) {
		double w[16], jm[16], inv[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0,
		    1, 0, 0, 0, 0, 1 }, n = 0, wn = 0, big = 0;

		if ((st = node_world(g, si.joints[j], w)) != QR_OK)
			return st;
		if (16 * j + 16 <= ibm.size())
			std::memcpy(inv, ibm.data() + 16 * j, sizeof(inv));
		qrg::mat4_mul(w, inv, jm);
		for (int k = 0; k < 16; k++) {
			n += jm[k] * jm[k];
			wn += w[k] * w[k];
			big = std::fmax(big, std::fabs(inv[k]));
		}
		out->mats.insert(out->mats.end(), jm, jm + 16);
		out->norm.push_back(std::sqrt(n));
		// Each entry within a float ulp of the largest: |dM|_F <= 4 ulp.
		out->ibm_tol.push_back(std::sqrt(wn) * 4 *
		    std::ldexp(1.0, std::ilogb(big > 0 ? big : 1) - 23));
	}
	return QR_OK;
}

// Visits the primitives of mesh m placed by world, morph targets at
// weights w (the node's or the mesh's defaults), skinned by skin when not
// nullptr.
qr_status
visit_mesh(const qr_gltf *g, size_t m, const double world[16],
    const std::vector<double> &w, const Skin *skin, Visitor *visit,
    qr_diag *diag)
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

		pl.mesh = m;
		pl.primitive = p;
		pl.morph = &w;
		if (a < 0)
			continue;
		if (qr_gltf_primitive(g, m, p, &prim) != QR_OK ||
		    qr_gltf_accessor(g, (size_t)a, &acc) != QR_OK)
			return QR_ERR_INTERNAL;
		bool decode = visit->decodes();

		if (prim.draco_buffer_view >= 0 && decode) {
			if ((st = qrg::draco_positions(g, m, p, &pos,
			    &pl.code_step, &visit->draco, diag)) != QR_OK)
				return st;
			// The stream's own triangles, for what is drawn or
			// converted.
			if (visit->wants_topology() && (st =
			    qrg::draco_triangles(g, m, p, &idx, &visit->draco,
			    diag)) != QR_OK)
				return st;
			pl.prim = &prim;
			pl.pos = &pos;
			pl.idx = visit->wants_topology() ? &idx : nullptr;
			pl.world = world;
			pl.is_float = acc.component_type == 5126;
			pl.weight_sum = 0;
			pl.unordered = true;
			if ((st = visit->placed(pl)) != QR_OK)
				return st;
			continue;
		}
		if (prim.draco_buffer_view >= 0 || (acc.data == nullptr &&
		    acc.buffer_view >= 0 && !decode)) {
			bool draco = prim.draco_buffer_view >= 0;

			if ((st = visit->compressed(draco ? where :
			    "/accessors/" + std::to_string(a), draco ?
			    "Draco" : "meshopt", diag)) != QR_OK)
				return st;
			continue;
		}
		if ((st = qrg::accessor_values(g, a, 3, "positions", &pos,
		    diag, decode)) != QR_OK)
			return st;
		pl.code_step = code_step(acc);
		pl.is_float = acc.component_type == 5126;
		pl.weight_sum = 0;
		for (size_t t = 0; t < prim.target_count && t < w.size(); t++) {
			int64_t d = qr_gltf_find_attribute(g, m, p, (int64_t)t,
			    "POSITION");

			if (d < 0 || w[t] == 0)
				continue;
			if ((st = qrg::accessor_values(g, d, 3, "morph targets",
			    &delta, diag, decode)) != QR_OK)
				return st;
			for (size_t i = 0; i < pos.size() && i < delta.size();
			    i++)
				pos[i] += w[t] * delta[i];
			pl.weight_sum += std::fabs(w[t]);
		}
		if (prim.indices >= 0 && visit->wants_topology() &&
		    (st = qrg::accessor_values(g, prim.indices, 1, "indices",
		    &idx, diag, decode)) != QR_OK)
			return st;
		std::vector<double> joints, weights, set;

		for (size_t k = 0; skin != nullptr; k++) {
			std::string jn = "JOINTS_" + std::to_string(k);
			std::string wn = "WEIGHTS_" + std::to_string(k);
			int64_t ja = qr_gltf_find_attribute(g, m, p, -1,
			    jn.c_str());
			int64_t wa = qr_gltf_find_attribute(g, m, p, -1,
			    wn.c_str());

			if (ja < 0 || wa < 0)
				break;
			if ((st = qrg::accessor_values(g, ja, 4, "joints", &set,
			    diag, true)) != QR_OK)
				return st;
			if (set.size() != pos.size() / 3 * 4)
				return QR_ERR_INTERNAL;
			joints.insert(joints.end(), set.begin(), set.end());
			if ((st = qrg::accessor_values(g, wa, 4, "weights", &set,
			    diag, true)) != QR_OK)
				return st;
			if (set.size() != pos.size() / 3 * 4)
				return QR_ERR_INTERNAL;
			weights.insert(weights.end(), set.begin(), set.end());
			pl.sets++;
		}
		pl.skin = skin;
		pl.joints = &joints;
		pl.weights = &weights;
		pl.prim = &prim;
		pl.pos = &pos;
		pl.idx = prim.indices >= 0 && visit->wants_topology() ? &idx :
		    nullptr;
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
    Visitor *visit, qr_diag *diag, size_t depth)
{
	const std::vector<qrg::LNode> &nodes = qr_gltf_layout(g).nodes;
	double local[16], world[16];
	qr_status st;

	if (depth > g->lim.node_depth || n >= nodes.size())
		return QR_ERR_INTERNAL;
	const qrg::LNode &info = nodes[n];

	qrg::local_matrix(info, local, visit->as_written());
	qrg::mat4_mul(parent, local, world);
	Skin skin;
	bool skinned = info.mesh >= 0 && info.skin >= 0 && visit->as_written();

	if (skinned && (st = make_skin(g, (size_t)info.skin, &skin, diag)) !=
	    QR_OK)
		return st;
	if (info.mesh >= 0 && (st = visit_mesh(g, (size_t)info.mesh, world,
	    info.has_weights ? info.weight_values :
	    qr_gltf_layout(g).meshes[(size_t)info.mesh].weight_values,
	    skinned ? &skin : nullptr, visit, diag)) != QR_OK)
		return st;
	for (size_t c = 0; c < info.children.size(); c++)
		if ((st = visit_node(g, info.children[c], world, visit, diag,
		    depth + 1)) != QR_OK)
			return st;
	return QR_OK;
}

// Visits every mesh instance of the default scene ("scene", else scene
// 0) at rest pose; nothing without scenes.
qr_status
visit_scene(const qr_gltf *g, Visitor *visit, qr_diag *diag)
{
	static const double identity[16] = { 1, 0, 0, 0, 0, 1, 0, 0,
	    0, 0, 1, 0, 0, 0, 0, 1 };
	const qrg::Layout &lay = qr_gltf_layout(g);
	qr_status st;

	if (lay.scenes.empty())
		return QR_OK;
	const std::vector<uint32_t> &roots =
	    lay.scenes[lay.scene < 0 ? 0 : (size_t)lay.scene];

	for (size_t i = 0; i < roots.size(); i++)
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
	    qr_diag *diag) override
	{
		return qrg::fail_at(diag, QR_ERR_UNSUPPORTED, where,
		    "%s-compressed positions cannot be read for a preview",
		    what);
	}
};

// Vertex i of a skinned primitive at p (norm n) placed by its joints:
// sum of (normalized) weight times joint matrix times p, into v; *tol bounds what
// storage moves it: step (the vertex's own) through each joint matrix,
// and each inverse bind matrix's.
void
skin_vertex(const Placed &pl, size_t i, const double *p, double n,
    double step, double v[3], double *tol)
{
	size_t count = pl.pos->size() / 3;
	double sum = 0;

	// Weights that do not add up to 1 (glTF requires it) are scaled
	// to, as viewers do: else a turn's translation would count once per
	// unit of their sum.
	for (size_t k = 0; k < 4 * pl.sets; k++)
		sum += (*pl.weights)[(k / 4) * count * 4 + 4 * i + k % 4];
	v[0] = v[1] = v[2] = 0;
	*tol = 0;
	for (size_t k = 0; k < 4 * pl.sets; k++) {
		size_t at = (k / 4) * count * 4 + 4 * i + k % 4;
		double w = (*pl.weights)[at] / (sum > 0 ? sum : 1), u[3];
		size_t j = (size_t)(*pl.joints)[at];

		if (w == 0 || j >= pl.skin->norm.size())
			continue;
		place(pl.skin->mats.data() + 16 * j, p, u);
		for (int r = 0; r < 3; r++)
			v[r] += w * u[r];
		*tol += std::fabs(w) * (pl.skin->norm[j] * step +
		    pl.skin->ibm_tol[j] * (n + 1));
	}
}

// --verify: world positions, each with the error its storage allows.
struct PointsSink : Visitor {
	qr_gltf_points *out;

	qr_status
	placed(const Placed &pl) override
	{
		// |A x| <= |A|_F |x|, A the world matrix's linear part.
		double a = 0;

		if (pl.unordered)
			out->unordered.push_back({ out->tolerance.size(),
			    pl.pos->size() / 3 });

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
			// the same scale, beside any quantization step.
			if (pl.is_float)
				step += n > 0 ? std::ldexp(1.0, std::ilogb(n) -
				    23) : 0x1p-149;
			double tol = a * std::sqrt(3.0) * step *
			    (1 + pl.weight_sum);

			if (pl.skin != nullptr)
				skin_vertex(pl, i / 3, p, n, std::sqrt(3.0) *
				    step * (1 + pl.weight_sum), v, &tol);
			else
				place(pl.world, p, v);
			out->world.insert(out->world.end(), v, v + 3);
			out->tolerance.push_back(tol);
		}
		return QR_OK;
	}

	bool as_written() const override { return true; }
	bool wants_topology() const override { return false; }
};

// The linear part (3x3, column-major) of the matrix that places vertex i
// of pl: its node's world matrix, or its joints' blend by weight.
void
vertex_matrix(const Placed &pl, size_t i, double a[9])
{
	size_t count = pl.pos->size() / 3;
	double sum = 0;

	if (pl.skin == nullptr) {
		for (int c = 0; c < 3; c++)
			for (int r = 0; r < 3; r++)
				a[3 * c + r] = pl.world[4 * c + r];
		return;
	}
	for (size_t k = 0; k < 4 * pl.sets; k++)
		sum += (*pl.weights)[(k / 4) * count * 4 + 4 * i + k % 4];
	std::fill(a, a + 9, 0.0);
	for (size_t k = 0; k < 4 * pl.sets; k++) {
		size_t at = (k / 4) * count * 4 + 4 * i + k % 4;
		double w = (*pl.weights)[at] / (sum > 0 ? sum : 1);
		size_t j = (size_t)(*pl.joints)[at];

		for (int c = 0; c < 3 && w != 0 && j < pl.skin->norm.size(); c++)
			for (int r = 0; r < 3; r++)
				a[3 * c + r] += w * pl.skin->mats[16 * j +
				    4 * c + r];
	}
}

// The normal n placed by the linear part a: by a's cofactor matrix (the
// inverse transpose times the determinant), then made unit length.
void
place_normal(const double a[9], const double *n, double out[3])
{
	auto e = [&](int r, int c) { return a[3 * c + r]; };
	double len;

	for (int r = 0; r < 3; r++) {
		double v = 0;

		for (int c = 0; c < 3; c++) {
			int r1 = (r + 1) % 3, r2 = (r + 2) % 3;
			int c1 = (c + 1) % 3, c2 = (c + 2) % 3;

			v += (e(r1, c1) * e(r2, c2) - e(r1, c2) * e(r2, c1)) *
			    n[c];
		}
		out[r] = v;
	}
	len = std::sqrt(out[0] * out[0] + out[1] * out[1] + out[2] * out[2]);
	for (int r = 0; r < 3 && len > 0; r++)
		out[r] /= len;
}

// A conversion: the default scene's triangles in world space at rest,
// with their normals, first texture coordinates and first colours.
struct MeshSink : Visitor {
	const qr_gltf *g;
	qr_gltf_flat *flat;
	qr_diag *diag;
	std::vector<double> pos, nrm, tex;
	std::vector<float> col;
	std::vector<int64_t> tri;
	bool any_nrm = false, any_tex = false, any_col = false;

	// The values of semantic in pl's primitive (n per vertex) with the
	// default morph weights, or false if it has none.
	qr_status
	attribute(const Placed &pl, const char *semantic, uint32_t n,
	    std::vector<double> *out, bool *found)
	{
		int64_t a = qr_gltf_find_attribute(g, pl.mesh, pl.primitive,
		    -1, semantic);
		std::vector<double> delta;
		qr_status st;

		*found = a >= 0;
		if (a < 0)
			return QR_OK;
		// A Draco primitive's attributes are in its stream (morph
		// targets are refused there).
		if (pl.prim->draco_buffer_view >= 0)
			return qrg::draco_values(g, pl.mesh, pl.primitive,
			    semantic, n, out, found, &draco, diag);
		if ((st = qrg::accessor_values(g, a, n, semantic, out, diag,
		    true)) != QR_OK)
			return st;
		const std::vector<double> &w = *pl.morph;

		for (size_t t = 0; t < pl.prim->target_count && t < w.size();
		    t++) {
			int64_t d = qr_gltf_find_attribute(g, pl.mesh,
			    pl.primitive, (int64_t)t, semantic);

			if (d < 0 || w[t] == 0)
				continue;
			if ((st = qrg::accessor_values(g, d, n, semantic,
			    &delta, diag, true)) != QR_OK)
				return st;
			for (size_t i = 0; i < out->size() && i < delta.size();
			    i++)
				(*out)[i] += w[t] * delta[i];
		}
		return QR_OK;
	}

	qr_status
	placed(const Placed &pl) override
	{
		size_t first = pos.size() / 3, count = pl.pos->size() / 3;
		std::vector<double> n, t, c;
		bool has_n, has_t, has_c;
		qr_status st;
		int64_t ca = qr_gltf_find_attribute(g, pl.mesh, pl.primitive,
		    -1, "COLOR_0");
		qr_gltf_accessor_info cacc;

		if ((st = attribute(pl, "NORMAL", 3, &n, &has_n)) != QR_OK ||
		    (st = attribute(pl, "TEXCOORD_0", 2, &t, &has_t)) != QR_OK)
			return st;
		uint32_t cn = ca >= 0 && qr_gltf_accessor(g, (size_t)ca,
		    &cacc) == QR_OK ? cacc.components : 3;
		if ((st = attribute(pl, "COLOR_0", cn, &c, &has_c)) != QR_OK)
			return st;
		for (size_t i = 0; i < count; i++) {
			const double *p = pl.pos->data() + 3 * i;
			double v[3], a[9], tol;

			if (pl.skin != nullptr)
				skin_vertex(pl, i, p, 0, 0, v, &tol);
			else
				place(pl.world, p, v);
			pos.insert(pos.end(), v, v + 3);
			vertex_matrix(pl, i, a);
			if (has_n)
				place_normal(a, n.data() + 3 * i, v);
			else
				v[0] = v[1] = v[2] = 0;
			nrm.insert(nrm.end(), v, v + 3);
			flat->no_normal += !has_n;
			tex.push_back(has_t ? t[2 * i] : 0);
			// glTF's texture origin is the top left, the other
			// formats' the bottom left.
			tex.push_back(has_t ? 1 - t[2 * i + 1] : 0);
			flat->no_texcoord += !has_t;
			for (uint32_t k = 0; k < 4; k++)
				col.push_back(has_c && k < cn ?
				    (float)c[cn * i + k] : 1.0f);
		}
		any_nrm |= has_n;
		any_tex |= has_t;
		any_col |= has_c;
		if (pl.prim->mode < 4) {
			flat->non_triangles++;
			return QR_OK;
		}
		qr_geometry tris;

		qr_geometry_init(&tris);
		add_topology(&tris, pl.prim->mode, pl.idx, (int64_t)first,
		    count);
		const uint32_t *v = static_cast<const uint32_t *>(
		    tris.triangles.data);

		for (size_t k = 0; k < 3 * tris.triangles.count; k++)
			tri.push_back(v[k]);
		st = tris.failed ? QR_ERR_NOMEM : QR_OK;
		qr_geometry_free(&tris);
		return st;
	}

	bool as_written() const override { return true; }
	bool decodes() const override { return true; }
};

// Pivots: the bounds and sum of the placed positions, compressed ones
// decoded.
struct PivotSink : Visitor {
	qrg::Pivots *pv;

	qr_status
	placed(const Placed &pl) override
	{
		for (size_t i = 0; i + 2 < pl.pos->size(); i += 3) {
			double v[3];

			place(pl.world, pl.pos->data() + i, v);
			for (int r = 0; r < 3; r++) {
				pv->min[r] = std::fmin(pv->min[r], v[r]);
				pv->max[r] = std::fmax(pv->max[r], v[r]);
				pv->sum[r] += v[r];
			}
			pv->count++;
		}
		return QR_OK;
	}

	bool decodes() const override { return true; }
	bool wants_topology() const override { return false; }
};

} // namespace

qr_status
qrg::add_mesh_positions(const qr_gltf *g, size_t m, const double world[16],
    const std::vector<double> *weights, Pivots *pv, qr_diag *diag)
{
	PivotSink sink;

	sink.pv = pv;
	return visit_mesh(g, m, world, weights != nullptr ? *weights :
	    qr_gltf_layout(g).meshes[m].weight_values, nullptr, &sink, diag);
}

extern "C" qr_status
qr_gltf_scene_pivots(const qr_gltf *g, qr_vec3 *center, qr_vec3 *centroid,
    qr_diag *diag)
{
	return qrg::at_boundary(diag, [&]() {
		qrg::Pivots pv;
		PivotSink sink;
		qr_status st;
		double c[3] = { 0, 0, 0 }, m[3] = { 0, 0, 0 };

		sink.pv = &pv;
		if ((st = visit_scene(g, &sink, diag)) != QR_OK)
			return st;
		for (int k = 0; k < 3 && pv.count > 0; k++) {
			c[k] = pv.min[k] / 2 + pv.max[k] / 2;
			m[k] = (double)(pv.sum[k] / (long double)pv.count);
		}
		*center = qr_vec3{ c[0], c[1], c[2] };
		*centroid = qr_vec3{ m[0], m[1], m[2] };
		return QR_OK;
	});
}

extern "C" qr_status
qr_gltf_scene_mesh(const qr_gltf *g, qr_mesh *out, qr_gltf_flat *flat,
    qr_diag *diag)
{
	memset(flat, 0, sizeof(*flat));
	return qrg::at_boundary(diag, [&]() {
		MeshSink sink;
		qr_status st;

		sink.g = g;
		sink.flat = flat;
		sink.diag = diag;
		if ((st = visit_scene(g, &sink, diag)) != QR_OK)
			return st;
		size_t nv = sink.pos.size() / 3;

		// The vertices were placed in double: kept so, to be turned
		// and rounded to what the target stores once.
		qr_mesh_widen(out, 0);
		for (size_t i = 0; i < nv; i++) {
			qr_mesh_position(out, sink.pos.data() + 3 * i);
			if (sink.any_nrm)
				qr_mesh_normal(out, sink.nrm.data() + 3 * i);
			if (sink.any_tex)
				qr_mesh_texcoord(out, sink.tex.data() + 2 * i);
			if (sink.any_col)
				qr_mesh_color(out, sink.col.data() + 4 * i);
		}
		if (!sink.any_nrm)
			flat->no_normal = 0;
		if (!sink.any_tex)
			flat->no_texcoord = 0;
		for (size_t k = 0; k + 2 < sink.tri.size(); k += 3) {
			qr_mesh_face_begin(out);
			for (size_t j = 0; j < 3; j++)
				qr_mesh_face_corner(out, sink.tri[k + j], -1,
				    -1);
			qr_mesh_face_end(out);
		}
		flat->animations = qr_gltf_count(g, QR_GLTF_ANIMATIONS);
		flat->skins = qr_gltf_count(g, QR_GLTF_SKINS);
		flat->cameras = qr_gltf_count(g, QR_GLTF_CAMERAS);
		flat->materials = qr_gltf_count(g, QR_GLTF_MATERIALS);
		flat->scenes = qr_gltf_count(g, QR_GLTF_SCENES);
		flat->scenes -= flat->scenes > 0;
		return out->failed ? QR_ERR_NOMEM : QR_OK;
	});
}

extern "C" qr_status
qr_gltf_scene_geometry(const qr_gltf *g, qr_geometry *out, qr_diag *diag)
{
	return qrg::at_boundary(diag, [&]() {
		GeometrySink sink;

		sink.out = out;
		return visit_scene(g, &sink, diag);
	});
}

extern "C" qr_status
qr_gltf_scene_points(const qr_gltf *g, qr_gltf_points **out,
    qr_diag *diag)
{
	*out = nullptr;
	return qrg::at_boundary(diag, [&]() {
		std::unique_ptr<qr_gltf_points> points(new qr_gltf_points());
		PointsSink sink;
		qr_status st;

		sink.out = points.get();
		if ((st = visit_scene(g, &sink, diag)) == QR_OK)
			*out = points.release();
		return st;
	});
}

namespace {

// Run r of the points, in an order of their own in each asset: each
// world axis of the rotated input's points, sorted, against the same of
// the output's, within the run's largest tolerance.
void
compare_run(const qr_gltf_points *before, const qr_gltf_points *after,
    const qr_gltf_points::Run &r, qr_verify *v)
{
	std::vector<long double> want[3], got[3];
	long double scale = 0, tol = 0;

	for (size_t i = r.first; i < r.first + r.count; i++) {
		long double p[3], ref[3], d[3];

		for (int k = 0; k < 3; k++) {
			p[k] = before->world[3 * i + k];
			d[k] = p[k] - v->c[k];
		}
		qr_verify_reference(v, QR_POINTS, p, ref);
		for (int k = 0; k < 3; k++) {
			want[k].push_back(ref[k]);
			got[k].push_back(after->world[3 * i + k]);
		}
		scale = std::fmax(scale, std::fmax(std::sqrt(p[0] * p[0] +
		    p[1] * p[1] + p[2] * p[2]), std::sqrt(d[0] * d[0] +
		    d[1] * d[1] + d[2] * d[2])));
		tol = std::fmax(tol, (long double)after->tolerance[i]);
	}
	for (int k = 0; k < 3; k++) {
		std::sort(want[k].begin(), want[k].end());
		std::sort(got[k].begin(), got[k].end());
		for (size_t i = 0; i < r.count; i++)
			qr_verify_component(v, want[k][i], (double)got[k][i],
			    tol, scale, k, "a compressed primitive sorted by "
			    "axis, from placed vertex", r.first);
	}
}

} // namespace

extern "C" qr_status
qr_gltf_points_compare(const qr_gltf_points *before,
    const qr_gltf_points *after, qr_verify *v)
{
	return qrg::at_boundary(nullptr, [&]() {
		size_t n = before->tolerance.size(), run = 0;
		bool same = n == after->tolerance.size() &&
		    before->unordered.size() == after->unordered.size();

		for (size_t r = 0; same && r < before->unordered.size(); r++)
			same = before->unordered[r].first ==
			    after->unordered[r].first &&
			    before->unordered[r].count ==
			    after->unordered[r].count;
		if (!same) {
			qr_verify_changed(v, "the default scene has %zu "
			    "vertices placed, the input's %zu",
			    after->tolerance.size(), n);
			return QR_OK;
		}
		for (size_t i = 0; i < n;) {
			if (run < before->unordered.size() &&
			    before->unordered[run].first == i) {
				compare_run(before, after,
				    before->unordered[run], v);
				i += before->unordered[run++].count;
				continue;
			}
			qr_verify_point(v, before->world.data() + 3 * i,
			    after->world.data() + 3 * i, after->tolerance[i],
			    "placed vertex", i);
			i++;
		}
		return QR_OK;
	});
}

extern "C" void
qr_gltf_points_free(qr_gltf_points *p)
{
	delete p;
}
