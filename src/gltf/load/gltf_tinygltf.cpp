// tinygltf's implementation, compiled from Debian's header into this
// translation unit under the namespace qr_tinygltf (gltf_tinygltf.hpp:
// libdraco.so.7 exports an older tinygltf with the plain name), and
// the one place that calls it.
//
// quatrot's own Layout is the model of an asset that validation and
// editing use: tinygltf 2.7.0 narrows sparse offsets and indices to int,
// drops what it cannot parse and infers bufferView targets, and crashes
// on deeply nested JSON, so its Model cannot be that model.  It is the
// independent second reader that --verify applies to what quatrot wrote
// (QR_GLTF_CROSS_CHECK): its Model is built, compared with the Layout
// and thrown away.
//
// tinygltf is used as a parser of already validated JSON, and is never
// given a path, a GLB container or a buffer URI:
//  - it parses a JSON text we write (gltf_internal.hpp's Layout was
//    checked first) holding only what quatrot follows: asset, scenes,
//    nodes, meshes, accessors, bufferViews, buffers, skins, animations,
//    extensionsUsed/Required, and images when it can take every one
//    safely (see images_acceptable; else Model::images stays empty);
//    materials, textures, samplers, cameras and lights are not its
//    business here and would make 2.7.0 refuse assets quatrot accepts;
//  - every buffer's uri is replaced by a placeholder that our
//    FsCallbacks map to bytes gltf_load.cpp already read (through the
//    confined resolver or the strict data: decoder; the GLB BIN chunk
//    gets a one-byte stand-in and is used in place, uncopied); any
//    other name is refused, and writing is refused;
//  - images are never decoded: our image loader keeps the raw bytes of
//    data: images and leaves bufferView images in their buffer;
//  - where 2.7.0 refuses valid glTF (an indices accessor without
//    bufferView, as Draco primitives have: "accessor[0] invalid
//    bufferView"), the member is hidden from it and put back after;
//  - then the model is checked field by field against the Layout: 2.7.0
//    narrows sparse offsets and indices to int, silently drops what it
//    cannot parse (primitives, channels without target.node) and infers
//    bufferView targets; a disagreement is reported, never used.
// Exceptions (std::bad_alloc, nlohmann's) are caught by the caller at
// the extern "C" boundary (gltf_load.cpp).
#define TINYGLTF_IMPLEMENTATION
#include "gltf_tinygltf.hpp"

#include <climits>
#include <map>

#include "gltf_internal.hpp"

namespace qrg {

namespace {

namespace tg = qr_tinygltf;

// Buffers served to tinygltf under placeholder names.
struct Served {
	std::map<std::string, const std::vector<unsigned char> *> files;
};

std::string
placeholder(size_t i)
{
	return "qr-buffer-" + std::to_string(i);
}

bool
fs_exists(const std::string &path, void *user)
{
	const Served *s = static_cast<const Served *>(user);
	return s->files.count(path) != 0;
}

std::string
fs_expand(const std::string &path, void *)
{
	return path;	// never a shell, never the environment
}

bool
fs_read(std::vector<unsigned char> *out, std::string *err,
    const std::string &path, void *user)
{
	const Served *s = static_cast<const Served *>(user);
	auto it = s->files.find(path);
	if (it == s->files.end()) {
		if (err != nullptr)
			*err = "refused: not a buffer quatrot loaded";
		return false;
	}
	*out = *it->second;	// tinygltf's model is thrown away after
	return true;
}

bool
fs_write(std::string *err, const std::string &, const std::vector<unsigned
    char> &, void *)
{
	if (err != nullptr)
		*err = "refused: quatrot never writes through tinygltf";
	return false;
}

// Raw bytes, never decoded.  For bufferView images tinygltf 2.7.0 hands
// over &buffer.data[bufferView.byteOffset] unchecked; the view was
// checked against the buffer, but the bytes stay there anyway.
bool
keep_image(tg::Image *image, const int, std::string *, std::string *, int,
    int, const unsigned char *bytes, int size, void *)
{
	if (image->bufferView < 0 && bytes != nullptr && size > 0)
		image->image.assign(bytes, bytes + size);
	image->as_is = true;
	return true;
}

// Can tinygltf 2.7.0 take every image as it is?  It refuses an image
// with both or neither of uri and bufferView and a data: URI it cannot
// decode, and for a bufferView image takes &buffer.data[byteOffset]
// unchecked: so the view must have its bytes in the model (not a
// fallback buffer, not the GLB BIN chunk, which is used in place and
// has a one-byte stand-in there).  If not, tinygltf gets no images.
bool
images_acceptable(const json &root, const Layout &lay)
{
	auto it = root.find("images");
	if (it == root.end() || !it->is_array())
		return false;
	for (size_t i = 0; i < it->size(); i++) {
		const json &o = (*it)[i];
		const LImage &im = lay.images[i];
		if (!o.is_object() || o.contains("bufferView") == o.contains("uri"))
			return false;
		if (o.contains("bufferView")) {
			if (im.view < 0 || lay.views[(size_t)im.view].meshopt)
				return false;
			qr_gltf_source src = lay.buffers[
			    lay.views[(size_t)im.view].buffer].source;
			if (src != QR_GLTF_SOURCE_DATA &&
			    src != QR_GLTF_SOURCE_FILE)
				return false;
			continue;
		}
		if (!im.has_uri)
			return false;
		UriRef ref;
		std::string why;
		if (!uri_parse(im.uri, &ref, &why))
			return false;	// tinygltf would keep it; be safe
		if (ref.kind == UriRef::DATA) {
			uint64_t n;
			if (!ref.base64 || !base64_length(im.uri.data() +
			    ref.payload, im.uri.size() - ref.payload, &n,
			    &why) || n == 0 || n > INT_MAX)
				return false;
		}
	}
	return true;
}

// The text tinygltf parses; hidden records the primitives whose indices
// were hidden.
std::string
tinygltf_text(const json &root, const Layout &lay,
    const std::vector<std::vector<unsigned char>> &buffers,
    std::vector<std::pair<size_t, size_t>> *hidden)
{
	static const char *const keep[] = {
		"asset", "scene", "scenes", "nodes", "accessors",
		"bufferViews", "skins", "animations", "extensionsUsed",
		"extensionsRequired",
	};
	json t = json::object();
	for (const char *k : keep) {
		auto it = root.find(k);
		if (it != root.end())
			t[k] = *it;
	}
	auto meshes = root.find("meshes");
	if (meshes != root.end()) {
		json m = *meshes;
		for (size_t i = 0; i < lay.meshes.size(); i++)
			for (size_t k = 0; k < lay.meshes[i].primitives.size();
			    k++) {
				const LPrimitive &p = lay.meshes[i].primitives[k];
				if (p.indices >= 0 &&
				    lay.accessors[(size_t)p.indices].view < 0) {
					m[i]["primitives"][k].erase("indices");
					hidden->emplace_back(i, k);
				}
			}
		t["meshes"] = std::move(m);
	}
	if (!lay.buffers.empty()) {
		json b = json::array();
		for (size_t i = 0; i < lay.buffers.size(); i++)
			b.push_back(json{{"byteLength",
			    std::max<size_t>(buffers[i].size(), 1)},
			    {"uri", placeholder(i)}});
		t["buffers"] = std::move(b);
	}
	if (images_acceptable(root, lay))
		t["images"] = root.at("images");
	std::string s = t.dump();
	while (s.size() < 4)
		s += ' ';	// 2.7.0 refuses shorter texts ("{}")
	return s;
}

// ---- the model against the Layout

class Check {
public:
	Check(const Layout &lay, const tg::Model &m, qr_diag *d) :
	    lay_(lay), m_(m), d_(d) {}
	qr_status run();

private:
	bool counts();
	bool data();
	bool graph();
	bool differ(const std::string &ptr, const char *what)
	{
		st_ = fail_at(d_, QR_ERR_UNSUPPORTED, ptr, "tinygltf 2.7.0 "
		    "reads %s differently (it cannot represent this asset "
		    "exactly)", what);
		return false;
	}
	bool same(bool ok, const std::string &ptr, const char *what)
	{
		return ok || differ(ptr, what);
	}
	static bool attrs_equal(const AttrList &a,
	    const std::map<std::string, int> &b)
	{
		if (a.size() != b.size())
			return false;
		for (const auto &kv : a) {
			auto it = b.find(kv.first);
			if (it == b.end() || it->second != (int)kv.second)
				return false;
		}
		return true;
	}
	static bool index_eq(int64_t a, int b) { return a == (int64_t)b; }

	const Layout		&lay_;
	const tg::Model		&m_;
	qr_diag		*d_;
	qr_status		 st_ = QR_OK;
};

// The arrays have the same lengths, and the default scene is the same.
bool
Check::counts()
{
	if (!same(m_.buffers.size() == lay_.buffers.size(), "/buffers",
	    "the buffers") ||
	    !same(m_.bufferViews.size() == lay_.views.size(), "/bufferViews",
	    "the bufferViews") ||
	    !same(m_.accessors.size() == lay_.accessors.size(), "/accessors",
	    "the accessors") ||
	    !same(m_.meshes.size() == lay_.meshes.size(), "/meshes",
	    "the meshes") ||
	    !same(m_.nodes.size() == lay_.nodes.size(), "/nodes",
	    "the nodes") ||
	    !same(m_.scenes.size() == lay_.scenes.size(), "/scenes",
	    "the scenes") ||
	    !same(m_.skins.size() == lay_.skins.size(), "/skins",
	    "the skins") ||
	    !same(m_.animations.size() == lay_.animations.size(),
	    "/animations", "the animations") ||
	    !same(index_eq(lay_.scene, m_.defaultScene), "/scene",
	    "the default scene"))
		return false;
	return true;
}

// Each bufferView and accessor (sparse parts too) reads the same.
bool
Check::data()
{
	for (size_t i = 0; i < lay_.views.size(); i++) {
		const LView &v = lay_.views[i];
		const tg::BufferView &t = m_.bufferViews[i];
		if (!same(index_eq(v.buffer, t.buffer) &&
		    t.byteOffset == v.offset && t.byteLength == v.length &&
		    t.byteStride == v.stride, ptr_idx("/bufferViews", i),
		    "this bufferView"))
			return false;
	}
	for (size_t i = 0; i < lay_.accessors.size(); i++) {
		const LAccessor &a = lay_.accessors[i];
		const tg::Accessor &t = m_.accessors[i];
		std::string p = ptr_idx("/accessors", i);
		if (!same(index_eq(a.view, t.bufferView) &&
		    t.byteOffset == a.offset && t.count == a.count &&
		    t.componentType == (int)a.ctype &&
		    t.normalized == a.normalized &&
		    tg::GetNumComponentsInType((uint32_t)t.type) ==
		    (int32_t)a.ncomp, p, "this accessor"))
			return false;
		if (!same(t.sparse.isSparse == (a.scount > 0), p, "sparse"))
			return false;
		if (a.scount > 0 && !same((uint64_t)(int64_t)t.sparse.count ==
		    a.scount && index_eq(a.sidx_view,
		    t.sparse.indices.bufferView) &&
		    (int64_t)t.sparse.indices.byteOffset ==
		    (int64_t)a.sidx_offset &&
		    t.sparse.indices.componentType == (int)a.sidx_type &&
		    index_eq(a.sval_view, t.sparse.values.bufferView) &&
		    (int64_t)t.sparse.values.byteOffset ==
		    (int64_t)a.sval_offset, ptr_key(p, "sparse"),
		    "this sparse accessor (offsets above 2^31?)"))
			return false;
	}
	return true;
}

// Each mesh, node, scene, skin and animation reads the same.
bool
Check::graph()
{
	for (size_t i = 0; i < lay_.meshes.size(); i++) {
		const LMesh &mesh = lay_.meshes[i];
		const tg::Mesh &t = m_.meshes[i];
		std::string p = ptr_key(ptr_idx("/meshes", i), "primitives");
		if (!same(t.primitives.size() == mesh.primitives.size(), p,
		    "the primitives"))
			return false;
		for (size_t k = 0; k < mesh.primitives.size(); k++) {
			const LPrimitive &lp = mesh.primitives[k];
			const tg::Primitive &tp = t.primitives[k];
			std::string pp = ptr_idx(p, k);
			bool ok = attrs_equal(lp.attributes, tp.attributes) &&
			    index_eq(lp.indices, tp.indices) &&
			    tp.mode == (int)lp.mode &&
			    tp.targets.size() == lp.targets.size();
			for (size_t n = 0; ok && n < lp.targets.size(); n++)
				ok = attrs_equal(lp.targets[n], tp.targets[n]);
			if (!same(ok, pp, "this primitive"))
				return false;
		}
	}
	for (size_t i = 0; i < lay_.nodes.size(); i++) {
		const LNode &n = lay_.nodes[i];
		const tg::Node &t = m_.nodes[i];
		bool ok = index_eq(n.mesh, t.mesh) && index_eq(n.skin, t.skin) &&
		    index_eq(n.camera, t.camera) &&
		    t.children.size() == n.children.size();
		for (size_t k = 0; ok && k < n.children.size(); k++)
			ok = index_eq(n.children[k], t.children[k]);
		if (n.has_matrix)
			for (size_t k = 0; ok && k < 16; k++)
				ok = t.matrix.size() == 16 &&
				    t.matrix[k] == n.matrix[k];
		if (!same(ok, ptr_idx("/nodes", i), "this node"))
			return false;
	}
	for (size_t i = 0; i < lay_.scenes.size(); i++) {
		bool ok = m_.scenes[i].nodes.size() == lay_.scenes[i].size();
		for (size_t k = 0; ok && k < lay_.scenes[i].size(); k++)
			ok = index_eq(lay_.scenes[i][k], m_.scenes[i].nodes[k]);
		if (!same(ok, ptr_idx("/scenes", i), "this scene"))
			return false;
	}
	for (size_t i = 0; i < lay_.skins.size(); i++) {
		const LSkin &s = lay_.skins[i];
		const tg::Skin &t = m_.skins[i];
		bool ok = index_eq(s.ibm, t.inverseBindMatrices) &&
		    index_eq(s.skeleton, t.skeleton) &&
		    t.joints.size() == s.joints.size();
		for (size_t k = 0; ok && k < s.joints.size(); k++)
			ok = index_eq(s.joints[k], t.joints[k]);
		if (!same(ok, ptr_idx("/skins", i), "this skin"))
			return false;
	}
	for (size_t i = 0; i < lay_.animations.size(); i++) {
		const LAnimation &a = lay_.animations[i];
		const tg::Animation &t = m_.animations[i];
		std::string p = ptr_idx("/animations", i);
		bool ok = t.samplers.size() == a.samplers.size();
		for (size_t k = 0; ok && k < a.samplers.size(); k++)
			ok = index_eq(a.samplers[k].input, t.samplers[k].input) &&
			    index_eq(a.samplers[k].output,
			    t.samplers[k].output) &&
			    t.samplers[k].interpolation ==
			    a.samplers[k].interpolation;
		if (!same(ok, ptr_key(p, "samplers"), "the samplers"))
			return false;
		// 2.7.0 drops channels without target.node (ignored ones,
		// KHR_animation_pointer): compare those it kept, in order.
		size_t k = 0;
		for (const LChannel &c : a.channels) {
			if (c.node < 0)
				continue;
			ok = k < t.channels.size() &&
			    index_eq(c.sampler, t.channels[k].sampler) &&
			    index_eq(c.node, t.channels[k].target_node) &&
			    t.channels[k].target_path == c.path;
			k++;
			if (!ok)
				break;
		}
		if (!same(ok && k == t.channels.size(), ptr_key(p,
		    "channels"), "the channels"))
			return false;
	}
	return true;
}

qr_status
Check::run()
{
	if (!counts() || !data() || !graph())
		return st_;
	return QR_OK;
}

} // namespace

qr_status
tinygltf_cross_check(const json &root, const Layout &lay,
    const std::vector<std::vector<unsigned char>> &buffers, qr_diag *d)
{
	static const std::vector<unsigned char> stand_in(1, 0);
	std::vector<std::pair<size_t, size_t>> hidden;
	Served served;

	// A buffer with no data (or the GLB BIN chunk, which tinygltf never
	// sees) is served as one byte.
	for (size_t i = 0; i < lay.buffers.size(); i++)
		served.files[placeholder(i)] = buffers[i].empty() ? &stand_in :
		    &buffers[i];
	std::string text = tinygltf_text(root, lay, buffers, &hidden);
	if (text.size() >= UINT_MAX)
		return fail_at(d, QR_ERR_UNSUPPORTED, "", "JSON of %zu bytes: "
		    "too big for tinygltf", text.size());

	tg::TinyGLTF loader;
	tg::FsCallbacks fs = {&fs_exists, &fs_expand, &fs_read, &fs_write,
	    &served};
	loader.SetFsCallbacks(fs);
	loader.SetImageLoader(&keep_image, nullptr);
	std::string err, warn;
	tg::Model model;
	if (!loader.LoadASCIIFromString(&model, &err, &warn, text.data(),
	    (unsigned int)text.size(), "", tg::NO_REQUIRE)) {
		while (!err.empty() && (err.back() == '\n' || err.back() == ' '))
			err.pop_back();
		return fail_at(d, QR_ERR_UNSUPPORTED, "", "tinygltf 2.7.0 "
		    "refuses the asset: %s", err.c_str());
	}
	for (const auto &h : hidden)
		model.meshes[h.first].primitives[h.second].indices =
		    (int)lay.meshes[h.first].primitives[h.second].indices;
	return Check(lay, model, d).run();
}

} // namespace qrg
