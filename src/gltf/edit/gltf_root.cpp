// --mode root: a new root node above each scene's roots; see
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

using qrg::number_list;
using qrg::identity_node;
using qrg::LNode;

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

} // namespace

namespace qrg {

// A scene root that keeps its place: a skinned mesh whose node has the
// identity transform and no animation.  Skinned vertices ignore their
// node's transform, and the validator warns (NODE_SKINNED_MESH_NON_ROOT)
// when such a node gets a parent; so it stays a scene root, and its
// children, if any, go under a new rotating node inserted below it.
static bool
keeps_root(const qr_gltf *g, uint32_t n, const std::vector<bool> &animated)
{
	const LNode &i = qr_gltf_layout(g).nodes[n];

	return i.skin >= 0 && i.mesh >= 0 && i.camera < 0 && !animated[n] &&
	    identity_node(i);
}

qr_status
wrap_scenes(Context *c, const Wrapper &wrap, size_t *wrapped)
{
	size_t scenes = qr_gltf_count(c->g, QR_GLTF_SCENES);
	size_t nodes = qr_gltf_count(c->g, QR_GLTF_NODES);
	std::vector<bool> animated(nodes, false), inserted(nodes, false);
	size_t parented = 0;

	for (const qrg::LAnimation &an : qr_gltf_layout(c->g).animations)
		for (const qrg::LChannel &ch : an.channels)
			if (ch.node >= 0 && ch.path != "weights")
				animated[(size_t)ch.node] = true;
	for (size_t s = 0; s < scenes; s++) {
		std::string pointer = "/scenes/" + std::to_string(s);
		const qrj::Value *scene = c->doc.at(pointer);
		const std::vector<uint32_t> &list_of =
		    qr_gltf_layout(c->g).scenes[s];
		const uint32_t *roots = list_of.data();
		size_t count = list_of.size();

		if (scene == nullptr)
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
			const LNode &i = qr_gltf_layout(c->g).nodes[n];
			std::string np = "/nodes/" + std::to_string(n);
			const qrj::Value *node = c->doc.at(np);

			list += (list.size() > 1 ? "," : "") + std::to_string(n);
			if (node == nullptr)
				return QR_ERR_INTERNAL;
			if (i.children.empty() || inserted[n])
				continue;
			inserted[n] = true;
			size_t q = wrap(i.children.data(), i.children.size());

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
