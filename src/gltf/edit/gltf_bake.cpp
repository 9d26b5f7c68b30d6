// --mode bake: vertex data rotated, node transforms conjugated so that the
// scene turns as a whole.  The rules the comments below number:
//   1 vertex data v' = R v (POSITION, NORMAL, TANGENT xyz with w kept,
//     morph-target deltas, sparse base and values); meshes no node uses
//     are rotated too, as if instanced at a scene root;
//   2 conjugated nodes M' = R M R^-1 (roots also get P), their animation
//     outputs likewise;
//   3 a node of non-uniform scale (static, a matrix, a scale channel,
//     instancing SCALE) under an R that is no signed permutation becomes a
//     fallback root, M' = R M, its subtree and data unrotated, named in a
//     warning;
//   4 skins: IBM'_k = C_k IBM_k D^-1 (C_k = R for a conjugated joint, D = R
//     for rotated vertex data, else I);
//   5 GPU instancing with uniform instance scales: I'_k = R I_k R^-1;
//   6 a camera or light on a conjugated node: a plain leaf gets M' = R M,
//     any other node a first-child carrier of rotation q;
//   7 a mesh instanced inside and outside fallback subtrees keeps its data
//     unrotated; its conjugated instances get M' = R M (a leaf) or a
//     carrier;
//   8 every consumer of shared data gets the transform it needs, copies
//     made where two need different ones;
//   9 POSITION bounds recomputed; quantized normals and tangents take the
//     neighbouring code of valid length nearest in direction, or widen.
//
// Notation: R the rotation (quaternion q), P = pivot - R pivot, M a
// node's local matrix, W its world matrix.  Every node ends in one of two
// frames: conjugated, W' = T(P) R W R^-1, where data must be rotated
// (v' = R v) to land where R W v + P does; or plain, W' = T(P) R W, where
// data stays as it is.  A node is
//   CONJ  M' = R M R^-1 (roots also get P): its frame is conjugated;
//   LEFT  M' = R M (roots also get P): a fallback root, whose subtree and
//         data stay unrotated, or a leaf whose attachments (camera, an
//         unrotated mesh) must not be conjugated;
//   KEEP  inside a fallback subtree: unchanged.
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "gltf_edit.hpp"
#include "gltf_internal.hpp"

namespace qrg {

namespace {

enum class Kind : uint8_t { Conj, Left, Keep };

// Uniform: equal magnitudes and one sign, to a relative 1e-6.
bool
uniform(const double *s)
{
	double m = std::fmax(std::fabs(s[0]), std::fmax(std::fabs(s[1]),
	    std::fabs(s[2])));
	double tol = 1e-6 * m;

	return std::fabs(s[0] - s[1]) <= tol && std::fabs(s[0] - s[2]) <= tol;
}

// A matrix whose upper 3x3 L has L^T L a multiple of I.
bool
conformal(const double *m)
{
	double g[3][3], big = 0;

	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) {
			g[i][j] = 0;
			for (int k = 0; k < 3; k++)
				g[i][j] += m[i * 4 + k] * m[j * 4 + k];
			big = std::fmax(big, std::fabs(g[i][j]));
		}
	double tol = 1e-6 * big;

	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			if (std::fabs(g[i][j] - (i == j ? g[0][0] : 0)) > tol)
				return false;
	return true;
}

struct Channel {
	size_t		 anim, index;
	uint32_t	 sampler, output;
	std::string	 path;		// translation, rotation, scale, weights
	bool		 cubic;
	size_t		 node;		// the node it drives
	bool		 pointer;	// through KHR_animation_pointer
};

class Bake {
public:
	explicit Bake(Context *c) : c_(c), edits_(c) {}
	qr_status	run();

private:
	qr_status	read();
	qr_status	scale_is_uniform(uint32_t accessor, bool *out);
	int64_t		json_int(const std::string &pointer) const;
	qr_status	read_channels();
	qr_status	classify();
	void		settle_meshes();
	qr_status	carriers();
	qr_status	want_skins();
	Xform		channel_xform(const Channel &ch) const;
	void		keep_unchanged();
	qr_status	want_animations();
	qr_status	want_instancing();
	qr_status	edit_nodes();
	void		place_pivot(size_t n, size_t depth);
	std::string	q_text() const;

	Context			*c_;
	AccessorEdits		 edits_;
	size_t			 nnodes_ = 0, nmeshes_ = 0;
	// The loader's nodes, read where they are.
	const std::vector<LNode> *nodes_ = nullptr;
	std::vector<Kind>	 kind_;
	std::vector<bool>	 fallback_, animated_;
	std::vector<Channel>	 channels_;
	std::vector<bool>	 rotate_mesh_;
	std::vector<int64_t>	 carrier_;	// by node, or -1
	std::vector<bool>	 mesh_moved_;	// by node: its mesh to the carrier
	std::vector<std::array<int64_t, 3>> instancing_;	// T, R, S
	std::vector<bool>	 oriented_light_;
	std::vector<bool>	 pivot_;	// carries P
};

// A non-negative JSON integer at pointer, or -1 (absent, not an integer,
// or too large to be an index).
int64_t
Bake::json_int(const std::string &pointer) const
{
	const qrj::Value *v = c_->doc.at(pointer);

	if (v == nullptr || v->kind != qrj::Kind::Number)
		return -1;
	std::string t(c_->doc.text(*v));

	if (t.empty() || t.size() > 12 ||
	    t.find_first_not_of("0123456789") != std::string::npos)
		return -1;
	return std::stoll(t);
}

qr_status
Bake::scale_is_uniform(uint32_t accessor, bool *out)
{
	qr_gltf_accessor_info a;

	*out = true;
	if (qr_gltf_accessor(c_->g, accessor, &a) != QR_OK)
		return QR_ERR_INTERNAL;
	if (a.components != 3)
		return QR_OK;
	if (a.data == nullptr && a.buffer_view >= 0) {
		// In an EXT_meshopt_compression view: decoded first.
		const unsigned char *d;
		qr_status st = meshopt_decoded(c_, (size_t)a.buffer_view, &d);

		if (st != QR_OK)
			return st;
		a.data = d + a.byte_offset;
	}
	for (uint64_t i = 0; i < a.count && *out; i++) {
		double s[3];

		for (int k = 0; k < 3; k++)
			s[k] = a.data != nullptr ? component(a.data + i * a.stride +
			    k * a.component_size, a.component_type,
			    a.normalized) : 0;
		*out = uniform(s);
	}
	for (uint64_t i = 0; i < a.sparse_count && *out; i++) {
		double s[3];

		for (int k = 0; k < 3; k++)
			s[k] = component(a.sparse_values + i * a.element_size +
			    k * a.component_size, a.component_type,
			    a.normalized);
		*out = uniform(s);
	}
	return QR_OK;
}

qr_status
Bake::read()
{
	const qr_gltf *g = c_->g;

	nnodes_ = qr_gltf_count(g, QR_GLTF_NODES);
	nmeshes_ = qr_gltf_count(g, QR_GLTF_MESHES);
	nodes_ = &qr_gltf_layout(g).nodes;
	kind_.assign(nnodes_, Kind::Keep);
	fallback_.assign(nnodes_, false);
	animated_.assign(nnodes_, false);
	carrier_.assign(nnodes_, -1);
	mesh_moved_.assign(nnodes_, false);
	instancing_.assign(nnodes_, { -1, -1, -1 });
	oriented_light_.assign(nnodes_, false);
	for (size_t n = 0; n < nnodes_; n++) {
		std::string p = "/nodes/" + std::to_string(n) + "/extensions";
		static const char *const names[] = { "TRANSLATION",
		    "ROTATION", "SCALE" };

		// Most nodes have no extensions: nothing more to look up.
		if (c_->doc.at(p) == nullptr)
			continue;
		p += "/";

		for (int k = 0; k < 3; k++) {
			std::string ap = p + "EXT_mesh_gpu_instancing/attributes/" +
			    names[k];
			int64_t a = json_int(ap);
			qr_gltf_accessor_info ai;

			// The loader does not follow this extension: its
			// accessors are checked here, before they are used.
			if (c_->doc.at(ap) != nullptr && (a < 0 ||
			    qr_gltf_accessor(g, (size_t)a, &ai) != QR_OK ||
			    ai.component_type != GL_FLOAT ||
			    ai.components != (k == 1 ? 4u : 3u)))
				return fail_at(c_->diag, QR_ERR_PARSE, ap,
				    "must name a float %s accessor",
				    k == 1 ? "VEC4" : "VEC3");
			instancing_[n][k] = a;
		}
		int64_t light = json_int(p + "KHR_lights_punctual/light");

		// Point lights too: their frame is part of the scene.
		oriented_light_[n] = light >= 0;
	}
	qr_status st = read_channels();

	if (st != QR_OK)
		return st;
	if (c_->rot->is_permutation)
		return QR_OK;
	for (size_t n = 0; n < nnodes_; n++) {
		const LNode &i = (*nodes_)[n];
		bool u = true;

		if (i.has_matrix && !conformal(i.matrix))
			fallback_[n] = true;
		if (!i.has_matrix && !uniform(i.s))
			fallback_[n] = true;
		if (instancing_[n][2] >= 0) {
			st = scale_is_uniform((uint32_t)instancing_[n][2], &u);
			if (st != QR_OK)
				return st;
			if (!u)
				fallback_[n] = true;
		}
	}
	return QR_OK;
}

// The animation channels that target nodes (KHR_animation_pointer ones
// included), into channels_; a node animated other than by weights is
// marked, and one with non-uniform animated scales falls back.
qr_status
Bake::read_channels()
{
	const Layout &lay = qr_gltf_layout(c_->g);

	for (size_t a = 0; a < lay.animations.size(); a++) {
		size_t nch = lay.animations[a].channels.size();

		for (size_t k = 0; k < nch; k++) {
			ChannelRef cr = channel_ref(lay, a, k);
			const LChannel &ch = cr.channel;
			std::string cp = "/animations/" + std::to_string(a) +
			    "/channels/" + std::to_string(k);
			std::string path = ch.path;
			int64_t node = ch.node;

			if (path == "pointer") {
				const qrj::Value *pv = c_->doc.at(cp +
				    "/target/extensions/KHR_animation_pointer/"
				    "pointer");
				std::string ptr = pv != nullptr ?
				    std::string(c_->doc.text(*pv)) : "";
				unsigned long n = 0;
				char what[16] = "";

				// "/nodes/N/translation" and the like.
				if (std::sscanf(ptr.c_str(), "\"/nodes/%lu/%15[a-z]\"",
				    &n, what) != 2 || n >= nnodes_)
					continue;
				path = what;
				node = (int64_t)n;
				if (path == "matrix")
					return fail_at(c_->diag,
					    QR_ERR_UNSUPPORTED, cp, "an animated "
					    "node matrix cannot be baked");
			}
			if (node < 0)
				continue;
			int64_t sampler = json_int(cp + "/sampler");

			if (sampler < 0)
				return QR_ERR_INTERNAL;
			channels_.push_back(Channel{a, k, (uint32_t)sampler,
			    cr.sampler.output, path,
			    cr.sampler.interpolation == "CUBICSPLINE",
			    (size_t)node, ch.node < 0});
			if (path != "weights")
				animated_[(size_t)node] = true;
			if (path == "scale" && !c_->rot->is_permutation) {
				bool u;
				qr_status st = scale_is_uniform(cr.sampler.output,
				    &u);

				if (st != QR_OK)
					return st;
				if (!u)
					fallback_[(size_t)node] = true;
			}
		}
	}
	return QR_OK;
}

// Node kinds, from the roots down.
qr_status
Bake::classify()
{
	std::vector<size_t> stack;

	for (size_t n = 0; n < nnodes_; n++)
		if ((*nodes_)[n].parent < 0)
			stack.push_back(n);
	while (!stack.empty()) {
		size_t n = stack.back();
		int64_t p = (*nodes_)[n].parent;

		stack.pop_back();
		if (p >= 0 && kind_[(size_t)p] != Kind::Conj)
			kind_[n] = Kind::Keep;
		else if (fallback_[n])
			kind_[n] = Kind::Left;
		else
			kind_[n] = Kind::Conj;
		if (kind_[n] == Kind::Left) {
			std::string name = "/nodes/" + std::to_string(n);

			c_->warn(name + ": non-uniform scale under a rotation "
			    "that is not a quarter turn: this subtree is "
			    "rotated at this node, its data left as it is");
		}
		for (size_t k = 0; k < (*nodes_)[n].children.size(); k++)
			stack.push_back((*nodes_)[n].children[k]);
	}
	return QR_OK;
}

// A mesh's data is rotated unless a node in a plain frame shows it
// unskinned (rule 7); meshes no node uses are rotated (rule 1).
void
Bake::settle_meshes()
{
	rotate_mesh_.assign(nmeshes_, true);
	for (size_t n = 0; n < nnodes_; n++)
		if ((*nodes_)[n].mesh >= 0 && (*nodes_)[n].skin < 0 &&
		    kind_[n] != Kind::Conj)
			rotate_mesh_[(size_t)(*nodes_)[n].mesh] = false;
}

std::string
Bake::q_text() const
{
	double q[4] = { c_->rot->q.x, c_->rot->q.y, c_->rot->q.z,
	    c_->rot->q.w };

	return number_list(q, 4);
}

// Roots carry the pivot's translation P, except a skinned-mesh node with
// the identity transform and no animation: skinned vertices ignore their
// node's transform (the joints place them), and the validator warns when
// it stops being the identity; its children carry P instead.
void
Bake::place_pivot(size_t n, size_t depth)
{
	const LNode &i = (*nodes_)[n];

	if (i.skin >= 0 && i.mesh >= 0 && identity_node(i) && !animated_[n] &&
	    i.camera < 0 && !oriented_light_[n] && instancing_[n][0] < 0 &&
	    instancing_[n][1] < 0 && instancing_[n][2] < 0 &&
	    depth < c_->g->lim.node_depth) {
		for (size_t k = 0; k < i.children.size(); k++)
			place_pivot(i.children[k], depth + 1);
		return;
	}
	pivot_[n] = true;
}

// Conjugated nodes whose attachments must not be conjugated: an
// unrotated mesh (rule 7), a camera or an oriented light (rule 6).  A
// leaf without animation turns LEFT; otherwise the attachments move to a
// new first child carrying q.
qr_status
Bake::carriers()
{
	for (size_t n = 0; n < nnodes_; n++) {
		const LNode &i = (*nodes_)[n];

		if (kind_[n] != Kind::Conj)
			continue;
		bool plain_mesh = i.mesh >= 0 && i.skin < 0 &&
		    !rotate_mesh_[(size_t)i.mesh];
		bool attached = i.camera >= 0 || oriented_light_[n];

		if (!plain_mesh && !attached)
			continue;
		bool leaf = i.children.size() == 0;
		bool rotated_mesh = i.mesh >= 0 && !plain_mesh;

		if (leaf && !animated_[n] && !rotated_mesh &&
		    instancing_[n][0] < 0 && instancing_[n][1] < 0 &&
		    instancing_[n][2] < 0) {
			kind_[n] = Kind::Left;
			continue;
		}
		std::string np = "/nodes/" + std::to_string(n);
		const qrj::Value *node = c_->doc.at(np);
		std::string carrier = "{\"name\":\"quatrot carrier\","
		    "\"rotation\":" + q_text();

		if (node == nullptr)
			return QR_ERR_INTERNAL;
		if (i.camera >= 0) {
			carrier += ",\"camera\":" + std::to_string(i.camera);
			c_->doc.remove_member(*node, "camera");
		}
		if (plain_mesh) {
			const qrj::Value *w = c_->doc.member(*node, "weights");

			carrier += ",\"mesh\":" + std::to_string(i.mesh);
			if (w != nullptr)
				carrier += ",\"weights\":" +
				    std::string(c_->doc.text(*w));
			c_->doc.remove_member(*node, "mesh");
			c_->doc.remove_member(*node, "weights");
			mesh_moved_[n] = true;
		}
		if (oriented_light_[n]) {
			const qrj::Value *ext = c_->doc.member(*node, "extensions");
			const qrj::Value *l = c_->doc.member(*ext,
			    "KHR_lights_punctual");

			carrier += ",\"extensions\":{\"KHR_lights_punctual\":" +
			    std::string(c_->doc.text(*l)) + "}";
			if (ext->count == 1)
				c_->doc.remove_member(*node, "extensions");
			else
				c_->doc.remove_member(*ext,
				    "KHR_lights_punctual");
		}
		size_t index = c_->nodes.add(carrier + "}");
		std::string list = "[" + std::to_string(index);

		c_->touch_node(n);
		const qrj::Value *children = c_->doc.member(*node, "children");

		carrier_[n] = (int64_t)index;
		for (size_t k = 0; k < i.children.size(); k++)
			list += "," + std::to_string(i.children[k]);
		if (children != nullptr)
			c_->doc.replace(*children, list + "]");
		else
			c_->doc.add_member(*node, "children", list + "]");
	}
	return QR_OK;
}

// Rule 4: IBM'_k = C_k IBM_k D^-1.
qr_status
Bake::want_skins()
{
	size_t nskins = qr_gltf_count(c_->g, QR_GLTF_SKINS);

	for (size_t s = 0; s < nskins; s++) {
		const LSkin &sk = qr_gltf_layout(c_->g).skins.at(s);
		int d = -1;	// 1: skinned data rotated, 0: not, -1: unused
		std::string sp = "/skins/" + std::to_string(s);

		for (size_t n = 0; n < nnodes_; n++) {
			if ((*nodes_)[n].skin != (int64_t)s || (*nodes_)[n].mesh < 0)
				continue;
			int r = rotate_mesh_[(size_t)(*nodes_)[n].mesh] ? 1 : 0;

			if (d >= 0 && d != r)
				return fail_at(c_->diag, QR_ERR_UNSUPPORTED, sp,
				    "the skin binds meshes of which some stay "
				    "unrotated (non-uniform scale elsewhere); "
				    "use --mode root");
			d = r;
		}
		if (d < 0)
			d = 1;
		Xform x;
		bool needed = false;

		x.op = Op::Matrix;
		for (size_t k = 0; k < sk.joints.size(); k++) {
			uint8_t f = (kind_[sk.joints[k]] == Kind::Conj ? 1 : 0) |
			    (d ? 2 : 0);

			x.flags.push_back(f);
			needed |= f == 1 || f == 2;
		}
		if (sk.ibm >= 0) {
			qr_status st = edits_.want(
			    (uint32_t)sk.ibm, x,
			    sp + "/inverseBindMatrices");

			if (st != QR_OK)
				return st;
			continue;
		}
		if (!needed)
			continue;
		if (c_->buffers.empty())
			return fail_at(c_->diag, QR_ERR_UNSUPPORTED, sp,
			    "inverse bind matrices would be needed, and the "
			    "asset has no buffer to hold them; nothing was "
			    "written");
		// No IBMs (identity): C_k D^-1 itself.
		std::vector<float> m;

		for (size_t k = 0; k < sk.joints.size(); k++) {
			double id[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0,
			    0, 0, 0, 1 };
			double r[16], rt[16], out[16];

			rotation_mat4(c_->rot, r, rt);
			mat4_mul(x.flags[k] & 1 ? r : id, x.flags[k] & 2 ? rt :
			    id, out);
			for (double v : out)
				m.push_back((float)v);
		}
		size_t acc = edits_.add_matrices(m, 0);
		const qrj::Value *skin = c_->doc.at(sp);

		c_->doc.add_member(*skin, "inverseBindMatrices",
		    std::to_string(acc));
	}
	return QR_OK;
}

// What a channel's output needs: Op::None for a channel whose values
// stay as they are (weights, a kept node, a scale the rotation leaves).
Xform
Bake::channel_xform(const Channel &ch) const
{
	Kind k = kind_[ch.node];
	bool root = pivot_[ch.node];
	Xform x;

	if (ch.path == "weights" || k == Kind::Keep)
		return x;
	if (ch.path == "translation") {
		x.op = !root ? Op::Linear : ch.cubic ? Op::AffineCubic :
		    Op::Affine;
		if (root)
			std::memcpy(x.t, c_->rot->t, sizeof(x.t));
		if (root && c_->rot->t[0] == 0 && c_->rot->t[1] == 0 &&
		    c_->rot->t[2] == 0)
			x.op = Op::Linear;
	} else if (ch.path == "rotation") {
		x.op = k == Kind::Conj ? Op::Linear : Op::QuatLeft;
	} else if (ch.path == "scale" && k == Kind::Conj &&
	    c_->rot->is_permutation &&
	    !(c_->rot->perm[0] == 0 && c_->rot->perm[1] == 1)) {
		x.op = Op::ScalePerm;
	}
	return x;
}

// Rule 8, before any transform is asked for: the accessors some consumer
// needs as they are (animation outputs whose channel leaves them, the
// instance scales a rotation leaves) are kept, so that a consumer that
// needs them transformed gets a copy instead of taking them over.
void
Bake::keep_unchanged()
{
	bool scale_kept = !c_->rot->is_permutation ||
	    (c_->rot->perm[0] == 0 && c_->rot->perm[1] == 1);

	for (const Channel &ch : channels_)
		if (ch.path != "weights" && channel_xform(ch).op == Op::None)
			edits_.keep(ch.output);
	for (size_t n = 0; n < nnodes_ && scale_kept; n++)
		if (kind_[n] == Kind::Conj && instancing_[n][2] >= 0)
			edits_.keep((uint32_t)instancing_[n][2]);
}

// Rule 2 for animation outputs; weight channels follow a moved mesh.
qr_status
Bake::want_animations()
{
	// The transform each sampler got, to copy a sampler whose channels
	// need different ones.
	std::vector<std::vector<std::pair<uint32_t, Xform>>> given(
	    qr_gltf_count(c_->g, QR_GLTF_ANIMATIONS));
	std::vector<std::vector<std::string>> added(given.size());

	for (size_t i = 0; i < channels_.size(); i++) {
		const Channel &ch = channels_[i];
		size_t n = ch.node;
		std::string cp = "/animations/" + std::to_string(ch.anim) +
		    "/channels/" + std::to_string(ch.index);
		Xform x;

		if (ch.path == "weights") {
			if (mesh_moved_[n] && !ch.pointer)
				c_->doc.replace(*c_->doc.at(cp + "/target/node"),
				    std::to_string(carrier_[n]));
			continue;
		}
		if ((x = channel_xform(ch)).op == Op::None)
			continue;
		// One sampler, one transform: a second channel on the same
		// sampler wanting another gets its own copy of the sampler.
		auto &list = given[ch.anim];
		std::string sp = "/animations/" + std::to_string(ch.anim) +
		    "/samplers/" + std::to_string(ch.sampler);
		bool clash = false;

		for (auto &e : list)
			if (e.first == ch.sampler && !(e.second == x))
				clash = true;
		if (!clash) {
			bool seen = false;

			for (auto &e : list)
				seen |= e.first == ch.sampler;
			if (seen)
				continue;
			list.emplace_back(ch.sampler, x);
			c_->report.samplers += x.op != Op::None;
			qr_status st = edits_.want(ch.output, x, sp + "/output");

			if (st != QR_OK)
				return st;
			continue;
		}
		const qrj::Value *samplers = c_->doc.at("/animations/" +
		    std::to_string(ch.anim) + "/samplers");
		size_t index = samplers->count +
		    added[ch.anim].size(), use;
		std::string text(c_->doc.text(*c_->doc.at(sp))), error;
		qrj::Document copy;
		size_t offset;
		qr_status st = edits_.want_index(ch.output, x, &use);

		if (st != QR_OK)
			return st;
		if (!copy.scan(text, RESCAN_DEPTH, &error, &offset) ||
		    copy.member(copy.root(), "output") == nullptr)
			return QR_ERR_INTERNAL;
		copy.replace(*copy.member(copy.root(), "output"),
		    std::to_string(use));
		added[ch.anim].push_back(copy.apply());
		c_->report.samplers++;
		c_->doc.append(*samplers, added[ch.anim].back());
		c_->doc.replace(*c_->doc.at(cp + "/sampler"),
		    std::to_string(index));
	}
	return QR_OK;
}

// Rule 5: instance transforms of conjugated nodes, I' = R I R^-1.
qr_status
Bake::want_instancing()
{
	static const char *const names[] = { "TRANSLATION", "ROTATION",
	    "SCALE" };
	bool scale_kept = !c_->rot->is_permutation ||
	    (c_->rot->perm[0] == 0 && c_->rot->perm[1] == 1);

	// Scales that stay as they are were kept (keep_unchanged): an
	// accessor that is also a TRANSLATION or ROTATION is copied for that.
	for (size_t n = 0; n < nnodes_; n++) {
		if (kind_[n] != Kind::Conj)
			continue;
		for (int k = 0; k < 3; k++) {
			Xform x;

			if (instancing_[n][k] < 0)
				continue;
			x.op = k < 2 ? Op::Linear : Op::ScalePerm;
			if (k == 2 && scale_kept)
				continue;
			qr_status st = edits_.want((uint32_t)instancing_[n][k],
			    x, "/nodes/" + std::to_string(n) + "/extensions/"
			    "EXT_mesh_gpu_instancing/attributes/" + names[k]);

			if (st != QR_OK)
				return st;
		}
	}
	return QR_OK;
}

// Rules 2 and 3 for the nodes' own transforms.
qr_status
Bake::edit_nodes()
{
	const qr_rotation *rot = c_->rot;

	for (size_t n = 0; n < nnodes_; n++) {
		const LNode &i = (*nodes_)[n];
		std::string np = "/nodes/" + std::to_string(n);
		const qrj::Value *node = c_->doc.at(np);
		bool root = pivot_[n];
		Kind k = kind_[n];

		if (k == Kind::Keep)
			continue;
		if (node == nullptr)
			return QR_ERR_INTERNAL;
		auto put = [&](const char *key, const double *v,
		    const double *old, size_t len, bool present) {
			bool same = true;

			for (size_t e = 0; e < len; e++)
				same = same && v[e] == old[e];
			if (same)
				return;
			c_->touch_node(n);
			const qrj::Value *m = c_->doc.member(*node, key);

			if (present && m != nullptr)
				c_->doc.replace(*m, number_list(v, len));
			else
				c_->doc.add_member(*node, key,
				    number_list(v, len));
		};
		if (i.has_matrix) {
			double r4[16], rt4[16], m[16];

			rotation_mat4(rot, r4, rt4);
			mat4_mul(r4, i.matrix, m);
			if (k == Kind::Conj)
				mat4_mul(m, rt4, m);
			for (int a = 0; root && a < 3; a++)
				m[12 + a] += rot->t[a];
			put("matrix", m, i.matrix, 16, true);
			continue;
		}
		double t[3], r[4], s[3], v[4];
		double norm = std::sqrt(i.r[0] * i.r[0] +
		    i.r[1] * i.r[1] + i.r[2] * i.r[2] +
		    i.r[3] * i.r[3]);

		// A rotation that is not unit (a validator error already) is
		// normalized, as viewers do, so that no rotated component
		// leaves [-1, 1].
		for (int a = 0; a < 4; a++)
			v[a] = std::fabs(norm - 1) > 1e-6 && norm > 0 ?
			    i.r[a] / norm : i.r[a];

		for (int a = 0; a < 3; a++) {
			t[a] = rot->r.m[a * 3 + 0] * i.t[0] +
			    rot->r.m[a * 3 + 1] * i.t[1] +
			    rot->r.m[a * 3 + 2] * i.t[2];
			if (root)
				t[a] += rot->t[a];
		}
		if (k == Kind::Conj) {
			for (int a = 0; a < 3; a++)
				r[a] = rot->r.m[a * 3 + 0] * v[0] +
				    rot->r.m[a * 3 + 1] * v[1] +
				    rot->r.m[a * 3 + 2] * v[2];
			r[3] = v[3];
			for (int a = 0; a < 3; a++)
				s[a] = rot->is_permutation ?
				    i.s[rot->perm[a]] : i.s[a];
		} else {
			quat_left(rot, v, r);
			std::memcpy(s, i.s, sizeof(s));
		}
		put("translation", t, i.t, 3, i.has_t);
		put("rotation", r, i.r, 4, i.has_r);
		put("scale", s, i.s, 3, i.has_s);
	}
	return QR_OK;
}

qr_status
Bake::run()
{
	qr_status st;

	if ((st = read()) != QR_OK || (st = classify()) != QR_OK)
		return st;
	settle_meshes();
	pivot_.assign(nnodes_, false);
	for (size_t n = 0; n < nnodes_; n++)
		if ((*nodes_)[n].parent < 0)
			place_pivot(n, 0);
	if ((st = carriers()) != QR_OK)
		return st;
	keep_unchanged();
	for (size_t m = 0; m < nmeshes_; m++)
		if (rotate_mesh_[m] &&
		    (st = want_mesh(c_, &edits_, m, nullptr)) != QR_OK)
			return st;
	if ((st = want_skins()) != QR_OK || (st = want_animations()) != QR_OK ||
	    (st = want_instancing()) != QR_OK || (st = edit_nodes()) != QR_OK)
		return st;
	return edits_.apply();
}

} // namespace

qr_status
edit_bake(Context *c)
{
	Bake b(c);

	return b.run();
}

} // namespace qrg
