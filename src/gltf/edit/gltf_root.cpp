// --mode root, and the world-space pivots of a scene; see
// include/quatrot/gltf_rotate.h and gltf_edit.hpp.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <string>
#include <vector>

#include "gltf_edit.hpp"
#include "gltf_internal.hpp"
#include "quatrot/gltf_rotate.h"

using qrg::component;
using qrg::local_matrix;
using qrg::mat4_mul;
using qrg::number_list;
using qrg::identity_node;

namespace {

// The new root node of one scene: the rotation, the pivot's translation
// where it is not zero, and the scene's old roots as children.
std::string
root_node(const qr_rotation *rot, const uint32_t *roots, size_t count)
{
	double q[4] = { rot->q.x, rot->q.y, rot->q.z, rot->q.w };
	std::string node = "{\"name\":\"quatrot\"";

	if (count > 0) {
		node += ",\"children\":[";
		for (size_t i = 0; i < count; i++) {
			if (i > 0)
				node += ",";
			node += std::to_string(roots[i]);
		}
		node += "]";
	}
	if (!rot->is_identity)
		node += ",\"rotation\":" + number_list(q, 4);
	if (rot->t[0] != 0 || rot->t[1] != 0 || rot->t[2] != 0)
		node += ",\"translation\":" + number_list(rot->t, 3);
	return node + "}";
}

qr_status
add_node(const qr_gltf *g, uint32_t n, const double parent[16],
    qrg::Pivots *pv,
    qr_gltf_diag *diag, size_t depth)
{
	qr_gltf_node_info info;
	double local[16], world[16];
	qr_status st;

	if (depth > g->lim.node_depth ||
	    qr_gltf_node(g, n, &info) != QR_OK)
		return QR_ERR_INTERNAL;
	local_matrix(info, local);
	mat4_mul(parent, local, world);
	const qrg::LNode &ln = qr_gltf_layout(g).nodes[n];

	if (info.mesh >= 0 &&
	    (st = qrg::add_mesh_positions(g, (size_t)info.mesh, world,
	    ln.has_weights ? &ln.weight_values : nullptr, pv, diag)) != QR_OK)
		return st;
	for (size_t c = 0; c < info.child_count; c++)
		if ((st = add_node(g, info.children[c], world, pv, diag,
		    depth + 1)) != QR_OK)
			return st;
	return QR_OK;
}

} // namespace

namespace qrg {

namespace {

// Reads the elements of a VEC3 accessor in order, sparse values in
// place of the base (NULL data: zeros), as glTF defines them.
class Vec3Reader {
public:
	explicit Vec3Reader(const qr_gltf_accessor_info &a) : a_(a),
	    isize_(a.sparse_index_type == 5121 ? 1 :
	    a.sparse_index_type == 5123 ? 2 : 4) {}

	// Element i; calls go through i = 0, 1, 2, ...
	void	get(uint64_t i, double v[3])
	{
		const unsigned char *e = a_.data != nullptr ?
		    a_.data + i * a_.stride : nullptr;

		// Sparse indices increase.
		if (s_ < a_.sparse_count && a_.sparse_indices != nullptr &&
		    (uint64_t)component(a_.sparse_indices + s_ * isize_,
		    a_.sparse_index_type, 0) == i)
			e = a_.sparse_values + s_++ * a_.element_size;
		for (int k = 0; k < 3; k++)
			v[k] = e == nullptr ? 0 : component(e +
			    k * a_.component_size, a_.component_type,
			    a_.normalized);
	}

private:
	const qr_gltf_accessor_info &a_;
	size_t		 isize_;
	uint64_t	 s_ = 0;
};

// The accessor a, refused when its data cannot be read here.
qr_status
readable(const qr_gltf *g, int64_t a, qr_gltf_accessor_info *acc,
    qr_gltf_diag *diag)
{
	if (qr_gltf_accessor(g, (size_t)a, acc) != QR_OK)
		return QR_ERR_INTERNAL;
	if (acc->data == nullptr && acc->buffer_view >= 0)
		return qrg::fail_at(diag, QR_ERR_UNSUPPORTED, "/accessors/" +
		    std::to_string(a), "compressed positions cannot be read "
		    "for a center or centroid pivot");
	return QR_OK;
}

} // namespace

qr_status
add_mesh_positions(const qr_gltf *g, size_t m, const double world[16],
    const std::vector<double> *weights, Pivots *pv, qr_gltf_diag *diag)
{
	size_t prims = qr_gltf_primitive_count(g, m);
	const std::vector<double> &w = weights != nullptr ? *weights :
	    qr_gltf_layout(g).meshes[m].weight_values;

	for (size_t p = 0; p < prims; p++) {
		int64_t a = qr_gltf_find_attribute(g, m, p, -1, "POSITION");
		qr_gltf_primitive_info prim;
		qr_gltf_accessor_info acc;
		qr_status st;

		if (a < 0)
			continue;
		if (qr_gltf_primitive(g, m, p, &prim) != QR_OK)
			return QR_ERR_INTERNAL;
		if (prim.draco_buffer_view >= 0)
			return qrg::fail_at(diag, QR_ERR_UNSUPPORTED, "/meshes/" +
			    std::to_string(m) + "/primitives/" +
			    std::to_string(p), "Draco-compressed positions "
			    "cannot be read for a center or centroid pivot");
		if ((st = readable(g, a, &acc, diag)) != QR_OK)
			return st;
		// Morph targets at their default weights add w_t times
		// their POSITION deltas.
		std::vector<qr_gltf_accessor_info> delta;
		std::vector<double> dw;

		for (size_t t = 0; t < prim.target_count && t < w.size(); t++) {
			int64_t d = qr_gltf_find_attribute(g, m, p, (int64_t)t,
			    "POSITION");

			if (d < 0 || w[t] == 0)
				continue;
			delta.emplace_back();
			if ((st = readable(g, d, &delta.back(), diag)) != QR_OK)
				return st;
			dw.push_back(w[t]);
		}
		Vec3Reader base(acc);
		std::vector<Vec3Reader> deltas(delta.begin(), delta.end());

		for (uint64_t i = 0; i < acc.count; i++) {
			double v[3], d[3], out[3];

			base.get(i, v);
			for (size_t t = 0; t < deltas.size(); t++) {
				deltas[t].get(i, d);
				for (int k = 0; k < 3; k++)
					v[k] += dw[t] * d[k];
			}
			for (int r = 0; r < 3; r++) {
				out[r] = world[r] * v[0] + world[4 + r] * v[1] +
				    world[8 + r] * v[2] + world[12 + r];
				pv->min[r] = std::fmin(pv->min[r], out[r]);
				pv->max[r] = std::fmax(pv->max[r], out[r]);
				pv->sum[r] += out[r];
			}
			pv->count++;
		}
	}
	return QR_OK;
}

// A scene root that keeps its place: a skinned mesh whose node has the
// identity transform and no animation.  Skinned vertices ignore their
// node's transform, and the validator warns (NODE_SKINNED_MESH_NON_ROOT)
// when such a node gets a parent; so it stays a scene root, and its
// children, if any, go under a new rotating node inserted below it.
static bool
keeps_root(const qr_gltf *g, uint32_t n, const std::vector<bool> &animated)
{
	qr_gltf_node_info i;

	return qr_gltf_node(g, n, &i) == QR_OK && i.skin >= 0 && i.mesh >= 0 &&
	    i.camera < 0 && !animated[n] && identity_node(i);
}

qr_status
wrap_scenes(Context *c, const Wrapper &wrap, size_t *wrapped)
{
	size_t scenes = qr_gltf_count(c->g, QR_GLTF_SCENES);
	size_t nodes = qr_gltf_count(c->g, QR_GLTF_NODES);
	std::vector<bool> animated(nodes, false), inserted(nodes, false);
	size_t parented = 0;

	for (size_t a = 0; a < qr_gltf_count(c->g, QR_GLTF_ANIMATIONS); a++)
		for (size_t k = 0; k < qr_gltf_channel_count(c->g, a); k++) {
			qr_gltf_channel_info ch;

			if (qr_gltf_channel(c->g, a, k, &ch) == QR_OK &&
			    ch.node >= 0 && std::strcmp(ch.path, "weights") != 0)
				animated[(size_t)ch.node] = true;
		}
	for (size_t s = 0; s < scenes; s++) {
		std::string pointer = "/scenes/" + std::to_string(s);
		const qrj::Value *scene = c->doc.at(pointer);
		const uint32_t *roots = nullptr;
		size_t count = 0;

		if (qr_gltf_scene(c->g, s, &roots, &count) != QR_OK ||
		    scene == nullptr)
			return fail_at(c->diag, QR_ERR_INTERNAL, pointer,
			    "scene not found again");
		std::vector<uint32_t> moved, kept;

		if (count == 0)
			continue;	// nothing to parent
		parented++;
		for (size_t i = 0; i < count; i++)
			(keeps_root(c->g, roots[i], animated) ? kept : moved)
			    .push_back(roots[i]);
		std::string list = "[";

		if (!moved.empty() || kept.empty())
			list += std::to_string(wrap(moved.data(), moved.size()));
		for (uint32_t n : kept) {
			qr_gltf_node_info i;
			std::string np = "/nodes/" + std::to_string(n);
			const qrj::Value *node = c->doc.at(np);

			list += (list.size() > 1 ? "," : "") + std::to_string(n);
			if (qr_gltf_node(c->g, n, &i) != QR_OK || node == nullptr)
				return QR_ERR_INTERNAL;
			if (i.child_count == 0 || inserted[n])
				continue;
			inserted[n] = true;
			size_t q = wrap(i.children, i.child_count);

			c->doc.replace(*c->doc.member(*node, "children"),
			    "[" + std::to_string(q) + "]");
			c->touch_node(n);
		}
		list += "]";
		const qrj::Value *old = c->doc.member(*scene, "nodes");

		if (old != nullptr)
			c->doc.replace(*old, list);
		else
			c->doc.add_member(*scene, "nodes", list);
	}
	*wrapped = parented;
	return QR_OK;
}

// The wrapper of --mode root: one node with the rotation (and the
// pivot's translation) above the children.
Wrapper
root_wrapper(Context *c)
{
	return [c](const uint32_t *children, size_t count) {
		return c->nodes.add(root_node(c->rot, children, count));
	};
}

qr_status
edit_root(Context *c)
{
	size_t parented = 0;
	qr_status st = wrap_scenes(c, root_wrapper(c), &parented);

	if (st == QR_OK && parented == 0)
		c->note(qr_gltf_count(c->g, QR_GLTF_SCENES) == 0 ? "mode root: "
		    "the asset has no scene, so nothing to parent; nothing "
		    "changed" : "mode root: no scene has nodes, so nothing to "
		    "parent; nothing changed");
	return st;
}

} // namespace qrg

extern "C" qr_status
qr_gltf_scene_pivots(const qr_gltf *g, qr_vec3 *center, qr_vec3 *centroid,
    qr_gltf_diag *diag)
{
	try {
		static const double identity[16] = { 1, 0, 0, 0, 0, 1, 0, 0,
		    0, 0, 1, 0, 0, 0, 0, 1 };
		int64_t s = qr_gltf_default_scene(g);
		const uint32_t *roots = nullptr;
		size_t count = 0;
		qrg::Pivots pv;
		qr_status st;

		if (s < 0)
			s = 0;
		if (qr_gltf_count(g, QR_GLTF_SCENES) > 0) {
			if (qr_gltf_scene(g, (size_t)s, &roots, &count) != QR_OK)
				return QR_ERR_INTERNAL;
			for (size_t i = 0; i < count; i++)
				if ((st = add_node(g, roots[i], identity, &pv,
				    diag, 0)) != QR_OK)
					return st;
		}
		double c[3] = { 0, 0, 0 }, m[3] = { 0, 0, 0 };

		for (int k = 0; k < 3 && pv.count > 0; k++) {
			c[k] = pv.min[k] / 2 + pv.max[k] / 2;
			m[k] = (double)(pv.sum[k] / (long double)pv.count);
		}
		*center = qr_vec3{ c[0], c[1], c[2] };
		*centroid = qr_vec3{ m[0], m[1], m[2] };
		return QR_OK;
	} catch (const std::bad_alloc &) {
		return QR_ERR_NOMEM;
	} catch (...) {
		return qrg::fail_at(diag, QR_ERR_INTERNAL, "",
		    "unexpected exception");
	}
}
