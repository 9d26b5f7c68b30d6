// The structural pass over the scene: nodes (with KHR_lights_punctual
// and EXT_mesh_gpu_instancing), the node forest, scenes, skins,
// animations and images; Structure::run(), which orders all the
// sections, and validate_structure(), which runs it.  Class Structure is
// declared in gltf_validate.hpp.
#include <cmath>
#include <cstring>
#include <set>

#include "gltf_validate.hpp"

namespace qrg {

namespace validation {

namespace {

// Is the column-major 4x4 matrix m a composition T*R*S?  As the
// validator decides it: last row (0, 0, 0, 1), non-zero determinant, and
// rebuilding T*R*S from its decomposition gives m back to 5e-5.
bool
trs_decomposable(const double m[16])
{
	if (m[3] != 0 || m[7] != 0 || m[11] != 0 || m[15] != 1)
		return false;
	double a[3][3];	// a[row][col]
	for (int c = 0; c < 3; c++)
		for (int r = 0; r < 3; r++)
			a[r][c] = m[c * 4 + r];
	double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
	    a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
	    a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
	if (det == 0 || !std::isfinite(det))
		return false;
	double s[3];
	for (int c = 0; c < 3; c++)
		s[c] = std::sqrt(a[0][c] * a[0][c] + a[1][c] * a[1][c] +
		    a[2][c] * a[2][c]);
	if (det < 0)
		s[0] = -s[0];
	double q[3][3];
	for (int c = 0; c < 3; c++)
		for (int r = 0; r < 3; r++)
			q[r][c] = a[r][c] / s[c];
	// Quaternion of q (Shepperd's method), then its matrix.
	double w, x, y, z;
	double tr = q[0][0] + q[1][1] + q[2][2];
	if (tr > 0) {
		double k = std::sqrt(tr + 1) * 2;
		w = k / 4;
		x = (q[2][1] - q[1][2]) / k;
		y = (q[0][2] - q[2][0]) / k;
		z = (q[1][0] - q[0][1]) / k;
	} else if (q[0][0] > q[1][1] && q[0][0] > q[2][2]) {
		double k = std::sqrt(1 + q[0][0] - q[1][1] - q[2][2]) * 2;
		w = (q[2][1] - q[1][2]) / k;
		x = k / 4;
		y = (q[0][1] + q[1][0]) / k;
		z = (q[0][2] + q[2][0]) / k;
	} else if (q[1][1] > q[2][2]) {
		double k = std::sqrt(1 + q[1][1] - q[0][0] - q[2][2]) * 2;
		w = (q[0][2] - q[2][0]) / k;
		x = (q[0][1] + q[1][0]) / k;
		y = k / 4;
		z = (q[1][2] + q[2][1]) / k;
	} else {
		double k = std::sqrt(1 + q[2][2] - q[0][0] - q[1][1]) * 2;
		w = (q[1][0] - q[0][1]) / k;
		x = (q[0][2] + q[2][0]) / k;
		y = (q[1][2] + q[2][1]) / k;
		z = k / 4;
	}
	double n = std::sqrt(w * w + x * x + y * y + z * z);
	if (!(n > 0))
		return false;
	w /= n;
	x /= n;
	y /= n;
	z /= n;
	double rm[3][3] = {
		{1 - 2 * (y * y + z * z), 2 * (x * y - z * w),
		    2 * (x * z + y * w)},
		{2 * (x * y + z * w), 1 - 2 * (x * x + z * z),
		    2 * (y * z - x * w)},
		{2 * (x * z - y * w), 2 * (y * z + x * w),
		    1 - 2 * (x * x + y * y)},
	};
	// Largest absolute row sum of the difference (vector_math's
	// absoluteError on the 4x4; the translation column is exact).
	double worst = 0;
	for (int r = 0; r < 3; r++) {
		double sum = 0;
		for (int c = 0; c < 3; c++)
			sum += std::fabs(rm[r][c] * s[c] - a[r][c]);
		worst = std::max(worst, sum);
	}
	return worst < 5e-5;
}

} // namespace

// ------------------------------------------------------------------- nodes

bool
Structure::nodes()
{
	if (!top_array("nodes", &j_nodes_, true))
		return false;
	size_t cameras = lay_.cameras;
	if (j_nodes_ == nullptr)
		return true;
	lay_.nodes.resize(j_nodes_->size());
	for (size_t i = 0; i < j_nodes_->size(); i++) {
		JValue o = (*j_nodes_)[i];
		std::string ptr = ptr_idx("/nodes", i);
		LNode &n = lay_.nodes[i];
		std::vector<double> m, t, r, s, w;
		bool children = false;

		if (!common(o, ptr) ||
		    !get_index(o, ptr, "camera", false, cameras, "camera",
		    &n.camera) ||
		    !get_index_list(o, ptr, "children", false,
		    j_nodes_->size(), "node", &n.children, &children) ||
		    !get_index(o, ptr, "skin", false, lay_.skins.size(),
		    "skin", &n.skin) ||
		    !get_index(o, ptr, "mesh", false, lay_.meshes.size(),
		    "mesh", &n.mesh) ||
		    !get_numbers(o, ptr, "matrix", 16, &m, &n.has_matrix) ||
		    !get_numbers(o, ptr, "translation", 3, &t, &n.has_t) ||
		    !get_numbers(o, ptr, "rotation", 4, &r, &n.has_r) ||
		    !get_numbers(o, ptr, "scale", 3, &s, &n.has_s) ||
		    !get_numbers(o, ptr, "weights", 0, &w, &n.has_weights))
			return false;
		n.weights = w.size();
		n.weight_values = std::move(w);
		if (n.has_matrix && (n.has_t || n.has_r || n.has_s))
			return err(ptr_key(ptr, "matrix"), "given together with "
			    "translation, rotation or scale");
		if (n.has_matrix) {
			std::copy(m.begin(), m.end(), n.matrix);
			static const double id[16] = {1, 0, 0, 0, 0, 1, 0, 0,
			    0, 0, 1, 0, 0, 0, 0, 1};
			if (std::memcmp(n.matrix, id, sizeof(id)) != 0 &&
			    !trs_decomposable(n.matrix))
				return err(ptr_key(ptr, "matrix"), "not a "
				    "composition of translation, rotation and "
				    "scale");
		}
		if (n.has_t)
			std::copy(t.begin(), t.end(), n.t);
		if (n.has_r) {
			for (size_t k = 0; k < 4; k++)
				if (r[k] < -1 || r[k] > 1)
					return err(ptr_idx(ptr_key(ptr,
					    "rotation"), k), "%g is out of range "
					    "(-1 to 1)", r[k]);
			std::copy(r.begin(), r.end(), n.r);
		}
		if (n.has_s)
			std::copy(s.begin(), s.end(), n.s);
		if (n.skin >= 0 && n.mesh < 0)
			return err(ptr_key(ptr, "skin"), "given without a mesh");
		if (n.has_weights && n.mesh < 0)
			return err(ptr_key(ptr, "weights"), "given without a "
			    "mesh");

		if (!node_extensions(o, ptr))
			return false;
	}
	return true;
}

// The extensions of node o (at ptr) that quatrot reads:
// KHR_lights_punctual's light, EXT_mesh_gpu_instancing's attributes.
bool
Structure::node_extensions(JValue o, const std::string &ptr)
{
	JValue ext = member(o, "extensions");
	if (ext == nullptr)
		return true;
	JValue lp = member(*ext, "KHR_lights_punctual");
	if (lp != nullptr) {
		std::string lptr = ptr_key(ptr_key(ptr, "extensions"),
		    "KHR_lights_punctual");
		int64_t light;
		if (!lp->is_object())
			return err(lptr, "must be an object");
		if (!get_index(*lp, lptr, "light", true, lights_,
		    "light", &light))
			return false;
	}
	JValue gi = member(*ext, "EXT_mesh_gpu_instancing");
	if (gi != nullptr) {
		std::string gptr = ptr_key(ptr_key(ptr, "extensions"),
		    "EXT_mesh_gpu_instancing");
		JValue ga;
		if (!gi->is_object())
			return err(gptr, "must be an object");
		if (!get_object(*gi, gptr, "attributes", true, &ga))
			return false;
		std::string aptr = ptr_key(gptr, "attributes");
		uint64_t count = 0;
		for (auto it = ga->begin(); it != ga->end(); ++it) {
			std::string ap = ptr_key(aptr, it.key());
			uint32_t acc;
			if (!index_value(it.value(), ap,
			    lay_.accessors.size(), "accessor", &acc))
				return false;
			const LAccessor &a = lay_.accessors[acc];
			bool ok = true;
			if (it.key() == "TRANSLATION" ||
			    it.key() == "SCALE")
				ok = a.type == "VEC3" &&
				    a.ctype == GL_FLOAT;
			else if (it.key() == "ROTATION")
				ok = a.type == "VEC4" &&
				    (a.ctype == GL_FLOAT ||
				    a.normalized);
			if (!ok)
				return err(ap, "accessor %u has format "
				    "%s, not valid for %s", acc,
				    format_text(a).c_str(),
				    it.key().c_str());
			if (count != 0 && a.count != count)
				return err(ap, "accessor %u has %llu "
				    "elements, the other instancing "
				    "attributes %llu", acc,
				    (unsigned long long)a.count,
				    (unsigned long long)count);
			count = a.count;
			if (!set_acc_usage(acc, AccUsage::INSTANCING,
			    ap))
				return false;
		}
	}
	return true;
}

// Parents, cycles and depth: the nodes must form a forest.
bool
Structure::graph()
{
	std::vector<LNode> &nodes = lay_.nodes;
	for (size_t i = 0; i < nodes.size(); i++)
		for (size_t k = 0; k < nodes[i].children.size(); k++) {
			uint32_t c = nodes[i].children[k];
			std::string p = ptr_idx(ptr_key(ptr_idx("/nodes", i),
			    "children"), k);
			if (c == i)
				return err(p, "node %zu is its own child", i);
			if (nodes[c].parent >= 0)
				return err(p, "node %u already has parent "
				    "%lld: a node has at most one parent", c,
				    (long long)nodes[c].parent);
			nodes[c].parent = (int64_t)i;
		}
	// With one parent at most, a node that no root reaches is on a
	// cycle or below one.  Walk down from the roots, iteratively.
	std::vector<uint32_t> depth(nodes.size(), 0);
	std::vector<uint32_t> stack;
	for (size_t i = 0; i < nodes.size(); i++)
		if (nodes[i].parent < 0) {
			depth[i] = 1;
			stack.push_back((uint32_t)i);
		}
	while (!stack.empty()) {
		uint32_t n = stack.back();
		stack.pop_back();
		if (depth[n] > lim_.node_depth)
			return err_limit(QR_LIMIT_NODE_DEPTH, lim_.node_depth,
			    ptr_idx("/nodes", n), "a deeper node hierarchy");
		for (uint32_t c : nodes[n].children) {
			depth[c] = depth[n] + 1;
			stack.push_back(c);
		}
	}
	for (size_t i = 0; i < nodes.size(); i++)
		if (depth[i] == 0)
			return err(ptr_key(ptr_idx("/nodes", i), "children"),
			    "node %zu is part of a cycle of children", i);
	return true;
}

// ------------------------------------------------------------------ scenes

bool
Structure::scenes()
{
	if (!top_array("scenes", &j_scenes_, true))
		return false;
	if (j_scenes_ != nullptr) {
		lay_.scenes.resize(j_scenes_->size());
		for (size_t i = 0; i < j_scenes_->size(); i++) {
			JValue o = (*j_scenes_)[i];
			std::string ptr = ptr_idx("/scenes", i);
			JValue e = member(o, "extensions");
			if (e != nullptr && !e->is_object())
				return err(ptr_key(ptr, "extensions"),
				    "must be an object");
			if (!get_index_list(o, ptr, "nodes", false,
			    lay_.nodes.size(), "node", &lay_.scenes[i],
			    nullptr))
				return false;
			for (size_t k = 0; k < lay_.scenes[i].size(); k++) {
				uint32_t n = lay_.scenes[i][k];
				if (lay_.nodes[n].parent >= 0)
					return err(ptr_idx(ptr_key(ptr,
					    "nodes"), k), "node %u is not a "
					    "root: it is a child of node %lld",
					    n, (long long)lay_.nodes[n].parent);
			}
		}
	}
	return get_index(root_, "", "scene", false, lay_.scenes.size(),
	    "scene", &lay_.scene);
}

// ------------------------------------------------------------------- skins

bool
Structure::skins()
{
	if (j_skins_ == nullptr)
		return true;
	for (size_t i = 0; i < j_skins_->size(); i++) {
		JValue o = (*j_skins_)[i];
		std::string ptr = ptr_idx("/skins", i);
		LSkin &s = lay_.skins[i];
		if (!common(o, ptr) ||
		    !get_index_list(o, ptr, "joints", true, lay_.nodes.size(),
		    "node", &s.joints, nullptr) ||
		    !get_index(o, ptr, "skeleton", false, lay_.nodes.size(),
		    "node", &s.skeleton) ||
		    !get_index(o, ptr, "inverseBindMatrices", false,
		    lay_.accessors.size(), "accessor", &s.ibm))
			return false;
		if (s.ibm >= 0) {
			std::string ip = ptr_key(ptr, "inverseBindMatrices");
			const LAccessor &a = lay_.accessors[(size_t)s.ibm];
			if (a.type != "MAT4" || a.ctype != GL_FLOAT)
				return err(ip, "accessor %lld has format %s; "
				    "inverse bind matrices must be MAT4 FLOAT",
				    (long long)s.ibm, format_text(a).c_str());
			if (a.count < s.joints.size())
				return err(ip, "accessor %lld has %llu "
				    "matrices for %zu joints",
				    (long long)s.ibm,
				    (unsigned long long)a.count,
				    s.joints.size());
			if (!view_without_stride(a.view, ip, "inverse bind "
			    "matrices") ||
			    !set_acc_usage((uint32_t)s.ibm, AccUsage::IBM, ip) ||
			    !set_view_usage(a.view, Usage::OTHER, ip))
				return false;
		}
		// The joints need a common root (a joint itself may be it);
		// skeleton, if given, must be one.
		auto ancestors = [&](uint32_t n) {
			std::vector<uint32_t> up;
			for (int64_t k = n; k >= 0; k = lay_.nodes[(size_t)k].parent)
				up.push_back((uint32_t)k);
			return up;
		};
		std::vector<uint32_t> common_up = ancestors(s.joints[0]);
		for (uint32_t j : s.joints) {
			std::vector<uint32_t> up = ancestors(j);
			std::set<uint32_t> have(up.begin(), up.end());
			std::vector<uint32_t> keep;
			for (uint32_t c : common_up)
				if (have.count(c))
					keep.push_back(c);
			common_up.swap(keep);
		}
		if (common_up.empty())
			return err(ptr_key(ptr, "joints"), "the joints have no "
			    "common root");
		if (s.skeleton >= 0) {
			bool found = false;
			for (uint32_t c : common_up)
				found = found || c == (uint32_t)s.skeleton;
			if (!found)
				return err(ptr_key(ptr, "skeleton"), "node %lld "
				    "is not a common root of the joints",
				    (long long)s.skeleton);
		}
	}
	return true;
}

// Checks between nodes and the meshes and skins they name.
bool
Structure::node_links()
{
	for (size_t i = 0; i < lay_.nodes.size(); i++) {
		const LNode &n = lay_.nodes[i];
		std::string ptr = ptr_idx("/nodes", i);
		if (n.mesh < 0)
			continue;
		const LMesh &m = lay_.meshes[(size_t)n.mesh];
		if (n.has_weights && n.weights != m.primitives[0].targets.size())
			return err(ptr_key(ptr, "weights"), "%zu weights for "
			    "the %zu morph targets of mesh %lld", n.weights,
			    m.primitives[0].targets.size(), (long long)n.mesh);
		if (n.skin < 0)
			continue;
		bool skinned = false;
		for (const LPrimitive &p : m.primitives)
			skinned = skinned || p.joints_sets > 0;
		if (!skinned)
			return err(ptr_key(ptr, "skin"), "mesh %lld has no "
			    "JOINTS_0/WEIGHTS_0 to skin", (long long)n.mesh);
	}
	// A skinned node in a scene needs its joints in that scene.
	auto root_of = [&](uint32_t k) {
		while (lay_.nodes[k].parent >= 0)
			k = (uint32_t)lay_.nodes[k].parent;
		return k;
	};
	for (size_t sc = 0; sc < lay_.scenes.size(); sc++) {
		std::set<uint32_t> roots(lay_.scenes[sc].begin(),
		    lay_.scenes[sc].end());
		for (size_t i = 0; i < lay_.nodes.size(); i++) {
			const LNode &n = lay_.nodes[i];
			if (n.skin < 0 || !roots.count(root_of((uint32_t)i)))
				continue;
			const LSkin &s = lay_.skins[(size_t)n.skin];
			if (!roots.count(root_of(s.joints[0])))
				return err(ptr_key(ptr_idx("/nodes", i),
				    "skin"), "skin %lld has its joints outside "
				    "scene %zu, which shows this node",
				    (long long)n.skin, sc);
		}
	}
	return true;
}

// -------------------------------------------------------------- animations

bool
Structure::animations()
{
	if (!top_array("animations", &j_anims_, true))
		return false;
	if (j_anims_ == nullptr)
		return true;
	lay_.animations.resize(j_anims_->size());
	for (size_t i = 0; i < j_anims_->size(); i++) {
		JValue o = (*j_anims_)[i];
		std::string ptr = ptr_idx("/animations", i);
		LAnimation &an = lay_.animations[i];
		if (!common(o, ptr))
			return false;
		JValue js = member(o, "samplers");
		JValue jc = member(o, "channels");
		std::string sptr = ptr_key(ptr, "samplers");
		std::string cptr = ptr_key(ptr, "channels");
		if (js == nullptr)
			return err(sptr, "missing (required)");
		if (jc == nullptr)
			return err(cptr, "missing (required)");
		if (!js->is_array() || js->empty())
			return err(sptr, "must be a non-empty array");
		if (!jc->is_array() || jc->empty())
			return err(cptr, "must be a non-empty array");

		if (!samplers(*js, sptr, an) || !channels(*jc, cptr, an))
			return false;
	}
	return true;
}

// The samplers js (at sptr) of animation an.
bool
Structure::samplers(JValue js, const std::string &sptr, LAnimation &an)
{
	an.samplers.resize(js.size());
	for (size_t k = 0; k < js.size(); k++) {
		JValue so = js[k];
		std::string p = ptr_idx(sptr, k);
		LSampler &s = an.samplers[k];
		int64_t in, out;
		if (!so.is_object())
			return err(p, "must be an object");
		if (!common(so, p) ||
		    !get_index(so, p, "input", true,
		    lay_.accessors.size(), "accessor", &in) ||
		    !get_index(so, p, "output", true,
		    lay_.accessors.size(), "accessor", &out) ||
		    !get_string(so, p, "interpolation", false,
		    &s.interpolation, nullptr))
			return false;
		s.input = (uint32_t)in;
		s.output = (uint32_t)out;
		if (s.interpolation != "LINEAR" &&
		    s.interpolation != "STEP" &&
		    s.interpolation != "CUBICSPLINE")
			return err(ptr_key(p, "interpolation"),
			    "unknown interpolation \"%s\"",
			    s.interpolation.c_str());
		std::string ip = ptr_key(p, "input");
		std::string op = ptr_key(p, "output");
		const LAccessor &ai = lay_.accessors[s.input];
		if (ai.type != "SCALAR" || ai.ctype != GL_FLOAT ||
		    ai.normalized)
			return err(ip, "accessor %u has format %s; "
			    "animation input must be SCALAR FLOAT",
			    s.input, format_text(ai).c_str());
		if (s.interpolation == "CUBICSPLINE" && ai.count < 2)
			return err(ip, "CUBICSPLINE needs at least two "
			    "keyframes");
		if (!view_without_stride(ai.view, ip, "animation "
		    "data") ||
		    !view_without_stride(lay_.accessors[s.output].view,
		    op, "animation data") ||
		    !set_acc_usage(s.input, AccUsage::ANIM_INPUT, ip) ||
		    !set_acc_usage(s.output, AccUsage::ANIM_OUTPUT,
		    op) ||
		    !set_view_usage(ai.view, Usage::OTHER, ip) ||
		    !set_view_usage(lay_.accessors[s.output].view,
		    Usage::OTHER, op))
			return false;
	}
	return true;
}

// The channels jc (at cptr) of animation an, its samplers read.
bool
Structure::channels(JValue jc, const std::string &cptr, LAnimation &an)
{
	an.channels.resize(jc.size());
	for (size_t k = 0; k < jc.size(); k++) {
		JValue co = jc[k];
		std::string p = ptr_idx(cptr, k);
		LChannel &c = an.channels[k];
		int64_t sampler;
		JValue tg;
		if (!co.is_object())
			return err(p, "must be an object");
		if (!common(co, p) ||
		    !get_index(co, p, "sampler", true,
		    an.samplers.size(), "sampler", &sampler) ||
		    !get_object(co, p, "target", true, &tg))
			return false;
		c.sampler = (uint32_t)sampler;
		std::string tp = ptr_key(p, "target");
		if (!common(*tg, tp) ||
		    !get_index(*tg, tp, "node", false,
		    lay_.nodes.size(), "node", &c.node) ||
		    !get_string(*tg, tp, "path", true, &c.path,
		    nullptr))
			return false;
		std::string pp = ptr_key(tp, "path");
		if (c.path != "translation" && c.path != "rotation" &&
		    c.path != "scale" && c.path != "weights" &&
		    c.path != "pointer")
			return err(pp, "unknown path \"%s\"",
			    c.path.c_str());
		for (size_t e = 0; e < k; e++)
			if (c.node >= 0 && an.channels[e].node ==
			    c.node && an.channels[e].path == c.path &&
			    c.path != "pointer")
				return err(tp, "channel %zu already "
				    "animates %s of node %lld", e,
				    c.path.c_str(), (long long)c.node);
		const LSampler &s = an.samplers[c.sampler];
		const LAccessor &ao = lay_.accessors[s.output];
		std::string sp = ptr_key(p, "sampler");
		uint64_t expect = lay_.accessors[s.input].count;
		if (s.interpolation == "CUBICSPLINE")
			expect *= 3;
		bool ok = true;
		if (c.path == "translation" || c.path == "scale") {
			ok = ao.type == "VEC3" && ao.ctype == GL_FLOAT;
		} else if (c.path == "rotation") {
			ok = ao.type == "VEC4" && (ao.ctype == GL_FLOAT ||
			    (ao.normalized && ao.ctype != GL_UNSIGNED_INT));
		} else if (c.path == "weights") {
			ok = ao.type == "SCALAR" && (ao.ctype ==
			    GL_FLOAT || ao.normalized);
		}
		if (!ok)
			return err(sp, "output accessor %u has format "
			    "%s, not valid for %s", s.output,
			    format_text(ao).c_str(), c.path.c_str());
		if (c.node < 0 || c.path == "pointer")
			continue;
		const LNode &n = lay_.nodes[(size_t)c.node];
		if (c.path != "weights" && n.has_matrix)
			return err(ptr_key(tp, "node"), "node %lld has a "
			    "matrix, which cannot be animated by "
			    "%s", (long long)c.node, c.path.c_str());
		if (c.path == "weights") {
			size_t targets = n.mesh >= 0 ?
			    lay_.meshes[(size_t)n.mesh].primitives[0]
			    .targets.size() : 0;
			if (targets == 0)
				return err(ptr_key(tp, "node"), "node "
				    "%lld has no morph targets to "
				    "weigh", (long long)c.node);
			expect *= targets;
		}
		if (ao.count != expect)
			return err(sp, "output accessor %u has %llu "
			    "elements, %llu expected", s.output,
			    (unsigned long long)ao.count,
			    (unsigned long long)expect);
	}
	return true;
}

// ------------------------------------------------------------------ images

// Images are not quatrot's business, except that their bytes must not
// be vertex data too; their URIs are parsed here and resolved later.
bool
Structure::images()
{
	if (j_images_ == nullptr)
		return true;
	lay_.images.resize(j_images_->size());
	for (size_t i = 0; i < j_images_->size(); i++) {
		JValue o = (*j_images_)[i];
		LImage &im = lay_.images[i];
		if (!o.is_object()) {
			im.source = QR_GLTF_IMAGE_REFUSED;
			im.why = "not an object";
			continue;
		}
		JValue u = member(o, "uri");
		JValue v = member(o, "bufferView");
		if (u != nullptr && u->is_string()) {
			im.has_uri = true;
			im.uri = u->get<std::string>();
		}
		if (v != nullptr && v->is_number_unsigned() &&
		    v->get<uint64_t>() < lay_.views.size()) {
			im.view = (int64_t)v->get<uint64_t>();
			im.source = QR_GLTF_IMAGE_VIEW;
			if (!set_view_usage(im.view, Usage::OTHER,
			    ptr_key(ptr_idx("/images", i), "bufferView")))
				return false;
			continue;
		}
		if (v != nullptr) {
			im.source = QR_GLTF_IMAGE_REFUSED;
			im.why = "bufferView is not a valid index";
			continue;
		}
		if (!im.has_uri) {
			im.source = QR_GLTF_IMAGE_REFUSED;
			im.why = "neither uri nor bufferView";
		}
	}
	return true;
}

qr_status
Structure::run()
{
	if (!root_.is_object()) {
		status_ = fail_off(diag_, QR_ERR_PARSE, 0, "the JSON is not an "
		    "object: not a glTF asset");
		return status_;
	}
	JValue ju = member(root_, "extensionsUsed");
	JValue jr = member(root_, "extensionsRequired");
	for (int k = 0; k < 2; k++) {
		JValue a = k == 0 ? ju : jr;
		if (a == nullptr || !a->is_array())
			continue;
		for (JValue e : *a)
			if (e.is_string())
				(k == 0 ? lay_.used : lay_.required)
				    .push_back(e.get<std::string>());
	}
	for (const std::string &e : lay_.used)
		lay_.quantized = lay_.quantized || e == "KHR_mesh_quantization";

	JValue cams = member(root_, "cameras");
	if (cams != nullptr && cams->is_array())
		lay_.cameras = cams->size();
	JValue mats = member(root_, "materials");
	if (mats != nullptr && mats->is_array())
		lay_.materials = mats->size();
	JValue ext = member(root_, "extensions");
	if (ext != nullptr && ext->is_object()) {
		JValue lp = member(*ext, "KHR_lights_punctual");
		JValue ll = lp != nullptr && lp->is_object() ?
		    member(*lp, "lights") : nullptr;
		if (ll != nullptr && ll->is_array())
			lights_ = ll->size();
	}
	if (!top_array("images", &j_images_, false))
		return status_;
	// Skins are counted first: nodes name them, and skins name nodes.
	if (!top_array("skins", &j_skins_, true))
		return status_;
	if (j_skins_ != nullptr)
		lay_.skins.resize(j_skins_->size());

	if (!buffers() || !buffer_views() || !accessors() || !meshes() ||
	    !nodes() || !graph() || !scenes() || !skins() || !node_links() ||
	    !animations() || !images())
		return status_;
	return QR_OK;
}

} // namespace validation

qr_status
validate_structure(JValue root, bool glb, const GlbParts *parts,
    const Limits &lim, Layout *out, qr_diag *d)
{
	validation::Structure s(root, glb, parts, lim, out, d);
	return s.run();
}

} // namespace qrg
