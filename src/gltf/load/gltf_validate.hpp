// What the files of the glTF validator's structural pass share: class
// Structure, which runs it, and format_text().  Validation goes in two
// passes, both declared in gltf_internal.hpp:
//
// validate_structure(), on the JSON before anything else uses it:
// types, required members, ranges, every index against its array,
// every byte range against its buffer's declared byteLength (with
// overflow-checked 64-bit arithmetic), alignment, byteStride rules,
// accessor formats per attribute semantic and animation path, bufferView
// and accessor usage conflicts (bytes serving two purposes), the node
// forest, skins, animations; its result is the Layout.  Structure's
// members are defined in:
//   gltf_validate_get.cpp	diagnostics, typed members, usage records
//   gltf_validate_mesh.cpp	buffers, bufferViews, accessors, meshes
//   gltf_validate_scene.cpp	nodes, scenes, skins, animations, images,
//				and run(), which orders the sections
//
// validate_data() (gltf_validate_data.cpp, which needs nothing from this
// header), once the buffers are loaded: the real lengths, then index
// values, sparse indices, non-finite floats, joint indices and inverse
// bind matrices.
//
// The line between refused and accepted: what quatrot reads, writes or
// walks must be sound, and is refused with its place named when it is
// not; what it only passes through (materials, textures, images,
// samplers, cameras' parameters, asset, min/max values) is not checked,
// so a file with validator errors there is rotated and keeps them.
// KHR_draco_mesh_compression and EXT_meshopt_compression are checked as
// structure only (their data is decoded elsewhere).
#ifndef QUATROT_GLTF_VALIDATE_HPP
#define QUATROT_GLTF_VALIDATE_HPP

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "gltf_internal.hpp"

namespace qrg {

// What the structural pass's files share, and nothing else includes.
namespace validation {

// Accessor a's format as messages name it: "{TYPE, COMPONENT_TYPE}",
// with " normalized" before the brace where a is normalized.
std::string	format_text(const LAccessor &a);

// The structural pass over root, its result in *lay (emptied by the
// constructor): run() checks the top-level arrays in an order that has
// every array counted before an index into it is checked, fills *lay as
// it goes, and stops at the first fault, returning its status (the
// diagnostic in d).  Every member that returns bool returns false only
// once a fault has set status_ and d.
class Structure {
public:
	Structure(JValue root, bool glb, const GlbParts *parts,
	    const Limits &lim, Layout *lay, qr_diag *d) :
	    root_(root), parts_(parts), lim_(lim), lay_(*lay), diag_(d)
	{
		lay_ = Layout();
		lay_.glb = glb;
	}

	qr_status run();

private:
	// ---- diagnostics: each returns false with status_ set, err() for
	// a parse error at ptr, err_limit() for going over limit id (of
	// value max) at ptr.
	bool err(const std::string &ptr, const char *fmt, ...)
	    __attribute__((format(printf, 3, 4)));
	bool err_limit(qr_limit id, uint64_t max, const std::string &ptr,
	    const char *fmt, ...) __attribute__((format(printf, 5, 6)));

	// ---- typed members (gltf_validate_get.cpp).  member() gives
	// member key of o, or NULL.  A get_ call reads member key of object
	// o, at JSON pointer ptr: absent, it fails only where required, and
	// *present (where given) says whether key is there; present, the
	// value must be what is asked: get_uint() an integer in [min, max];
	// get_index() an index below size into the array of what
	// ("accessor", ...), *out being -1 when absent; get_index_list() a
	// non-empty array of distinct such indices; get_numbers() finite
	// numbers, len of them (0: any number but none); get_object() an
	// object, *out being NULL when absent.  index_value() checks v, at
	// ptr, as get_index() checks a member.
	static JValue member(JValue o, const char *key);
	bool top_array(const char *name, JValue *out, bool walked);
	bool common(JValue o, const std::string &ptr);
	bool get_uint(JValue o, const std::string &ptr, const char *key,
	    bool required, uint64_t min, uint64_t max, uint64_t *out,
	    bool *present);
	bool get_index(JValue o, const std::string &ptr, const char *key,
	    bool required, size_t size, const char *what, int64_t *out);
	bool index_value(JValue v, const std::string &ptr, size_t size,
	    const char *what, uint32_t *out);
	static bool index_fits(JValue v, size_t size, uint32_t *out);
	bool get_index_list(JValue o, const std::string &ptr,
	    const char *key, bool required, size_t size, const char *what,
	    std::vector<uint32_t> *out, bool *present);
	bool get_bool(JValue o, const std::string &ptr, const char *key,
	    bool *out);
	bool get_string(JValue o, const std::string &ptr, const char *key,
	    bool required, std::string *out, bool *present);
	bool get_numbers(JValue o, const std::string &ptr,
	    const char *key, size_t len, std::vector<double> *out,
	    bool *present);
	bool get_object(JValue o, const std::string &ptr, const char *key,
	    bool required, JValue *out);

	// ---- sections: each checks its part of the asset, from root_ or
	// from what lay_ holds already, and records in lay_ what later
	// steps need.  These are in gltf_validate_mesh.cpp:
	bool buffers();
	bool buffer_views();
	bool meshopt_view(JValue ext, const std::string &ptr, LView &v);
	bool sparse(JValue o, const std::string &ptr, LAccessor &a);
	bool accessors();
	bool accessor_range(const std::string &ptr, uint64_t offset,
	    uint32_t csize, uint64_t length, int64_t view);
	bool meshes();
	bool attribute_sets(const std::string &aptr, LPrimitive &p);
	bool draco_primitive(JValue o, const std::string &ptr,
	    LPrimitive &p);
	bool primitive(JValue o, const std::string &ptr, LPrimitive &p);
	bool attribute_map(JValue o, const std::string &ptr, bool morph,
	    AttrList *out);
	bool check_attribute(const std::string &ptr, const std::string &sem,
	    uint32_t acc, bool morph);
	// These are in gltf_validate_scene.cpp:
	bool node_extensions(JValue o, const std::string &ptr);
	bool nodes();
	bool scenes();
	bool skins();
	bool samplers(JValue js, const std::string &sptr,
	    LAnimation &an);
	bool channels(JValue jc, const std::string &cptr,
	    LAnimation &an);
	bool animations();
	bool images();
	bool graph();
	bool node_links();

	// ---- usage records (gltf_validate_get.cpp): set_view_usage()
	// records that bufferView view (-1: none) holds u, set_acc_usage()
	// that accessor acc serves as u; each fails where it already holds
	// or serves another.  view_without_stride() fails where view has a
	// byteStride, which what (its use) must not have.
	bool set_view_usage(int64_t view, Usage u, const std::string &ptr);
	bool set_acc_usage(uint32_t acc, AccUsage u, const std::string &ptr);
	bool view_without_stride(int64_t view, const std::string &ptr,
	    const char *what);

	JValue			 root_;
	const GlbParts		*parts_;
	const Limits		&lim_;
	Layout			&lay_;
	qr_diag		*diag_;
	qr_status		 status_ = QR_OK;

	// The top-level arrays, as top_array() found them; NULL: absent
	// (or, for images, which are not walked, not an array).
	JValue			 j_buffers_ = nullptr, j_views_ = nullptr;
	JValue			 j_accessors_ = nullptr, j_meshes_ = nullptr;
	JValue			 j_nodes_ = nullptr, j_scenes_ = nullptr;
	JValue			 j_skins_ = nullptr, j_anims_ = nullptr;
	JValue			 j_images_ = nullptr;
	size_t			 lights_ = 0;	// of KHR_lights_punctual
	// vertex accessors per bufferView without byteStride
	std::map<uint32_t, std::set<uint32_t>> packed_users_;
};

} // namespace validation

} // namespace qrg

#endif // !QUATROT_GLTF_VALIDATE_HPP
