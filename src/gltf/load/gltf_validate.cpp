// Validation of everything quatrot follows, in two passes:
//
// validate_structure(), on the JSON before tinygltf or anything else
// uses it: types, required members, ranges, every index against its
// array, every byte range against its buffer's declared byteLength (with
// overflow-checked 64-bit arithmetic), alignment, byteStride rules,
// accessor formats per attribute semantic and animation path, bufferView
// and accessor usage conflicts (bytes serving two purposes), the node
// forest, skins, animations; its result is the Layout.
//
// validate_data(), once the buffers are loaded: the real lengths, then
// index values, sparse indices, non-finite floats, joint indices and
// inverse bind matrices.
//
// The line between refused and accepted: what quatrot reads, writes or
// walks must be sound, and is refused with its place named when it is
// not; what it only passes through (materials, textures, images,
// samplers, cameras' parameters, asset, min/max values) is not checked,
// so a file with validator errors there is rotated and keeps them.
// KHR_draco_mesh_compression and EXT_meshopt_compression are checked as
// structure only (their data is decoded elsewhere).
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <set>

#include "gltf_internal.hpp"

namespace qrg {

bool
extension_known(const std::string &name)
{
	static const char *const known[] = {
		"KHR_draco_mesh_compression", "EXT_meshopt_compression",
		"KHR_mesh_quantization", "EXT_mesh_gpu_instancing",
		"KHR_lights_punctual", "KHR_texture_transform",
		"KHR_texture_basisu", "EXT_texture_webp", "EXT_texture_avif",
		"KHR_materials_emissive_strength", "KHR_materials_unlit",
		"KHR_materials_pbrSpecularGlossiness", "KHR_materials_clearcoat",
		"KHR_materials_ior", "KHR_materials_iridescence",
		"KHR_materials_sheen", "KHR_materials_specular",
		"KHR_materials_transmission", "KHR_materials_volume",
		"KHR_materials_variants", "KHR_materials_anisotropy",
		"KHR_materials_dispersion", "KHR_xmp_json_ld",
	};
	for (const char *k : known)
		if (name == k)
			return true;
	return false;
}

namespace {

// The message for a number beyond double range that quatrot must read
// (json_parse keeps its text as a binary value).
std::string
huge_number(const json &v)
{
	const auto &b = v.get_binary();
	std::string t(b.begin(), b.end());

	if (t.size() > 40)
		t = t.substr(0, 37) + "...";
	return t + " is beyond the range of a double";
}

uint32_t
component_size(uint32_t ctype)
{
	switch (ctype) {
	case GL_BYTE:
	case GL_UNSIGNED_BYTE:
		return 1;
	case GL_SHORT:
	case GL_UNSIGNED_SHORT:
		return 2;
	case GL_UNSIGNED_INT:
	case GL_FLOAT:
		return 4;
	default:
		return 0;
	}
}

uint32_t
type_components(const std::string &type)
{
	static const std::pair<const char *, uint32_t> types[] = {
		{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4},
		{"MAT2", 4}, {"MAT3", 9}, {"MAT4", 16},
	};
	for (const auto &t : types)
		if (type == t.first)
			return t.second;
	return 0;
}

const char *
ctype_name(uint32_t ctype)
{
	switch (ctype) {
	case GL_BYTE: return "BYTE";
	case GL_UNSIGNED_BYTE: return "UNSIGNED_BYTE";
	case GL_SHORT: return "SHORT";
	case GL_UNSIGNED_SHORT: return "UNSIGNED_SHORT";
	case GL_UNSIGNED_INT: return "UNSIGNED_INT";
	case GL_FLOAT: return "FLOAT";
	default: return "?";
	}
}

// Element size and tightly packed stride (glTF 2.0 section 3.6.2.4:
// matrix columns start on 4-byte boundaries).
void
element_layout(const std::string &type, uint32_t csize, uint32_t ncomp,
    uint32_t *elem, uint32_t *packed)
{
	if (csize == 1 && type == "MAT2") {
		*elem = 6;
		*packed = 8;
	} else if (csize == 1 && type == "MAT3") {
		*elem = 11;
		*packed = 12;
	} else if (csize == 2 && type == "MAT3") {
		*elem = 22;
		*packed = 24;
	} else {
		*elem = csize * ncomp;
		*packed = *elem;
	}
}

const char *
usage_name(Usage u)
{
	switch (u) {
	case Usage::VERTEX: return "vertex data";
	case Usage::INDEX: return "index data";
	case Usage::OTHER: return "other data (sparse, animation, skin, "
	    "image or Draco)";
	default: return "nothing";
	}
}

const char *
acc_usage_name(AccUsage u)
{
	switch (u) {
	case AccUsage::ATTRIBUTE: return "a vertex attribute";
	case AccUsage::INDICES: return "primitive indices";
	case AccUsage::ANIM_INPUT: return "an animation input";
	case AccUsage::ANIM_OUTPUT: return "an animation output";
	case AccUsage::IBM: return "inverse bind matrices";
	case AccUsage::INSTANCING: return "instancing data";
	default: return "nothing";
	}
}

// Parses the n of a "BASE_n" semantic: decimal, no leading zero.
bool
semantic_index(const std::string &s, size_t from, uint32_t *out)
{
	if (from >= s.size() || s.size() - from > 9)
		return false;
	if (s[from] == '0' && s.size() - from > 1)
		return false;
	uint32_t v = 0;
	for (size_t i = from; i < s.size(); i++) {
		if (s[i] < '0' || s[i] > '9')
			return false;
		v = v * 10 + (uint32_t)(s[i] - '0');
	}
	*out = v;
	return true;
}

// A semantic split into base ("POSITION", "TEXCOORD", ... or "_" for
// application-specific) and set index.
struct Semantic {
	std::string	base;
	uint32_t	set = 0;
};

bool
parse_semantic(const std::string &s, bool morph, Semantic *out)
{
	if (!s.empty() && s[0] == '_') {
		out->base = "_";
		return true;
	}
	if (s == "POSITION" || s == "NORMAL" || s == "TANGENT") {
		out->base = s;
		return true;
	}
	static const char *const sets[] = {
		"TEXCOORD", "COLOR", "JOINTS", "WEIGHTS",
	};
	for (const char *b : sets) {
		size_t n = std::strlen(b);
		if (s.size() > n + 1 && s.compare(0, n, b) == 0 &&
		    s[n] == '_' && semantic_index(s, n + 1, &out->set)) {
			if (morph && (std::strcmp(b, "JOINTS") == 0 ||
			    std::strcmp(b, "WEIGHTS") == 0))
				return false;
			out->base = b;
			return true;
		}
	}
	return false;
}

struct Fmt {
	uint32_t	ncomp;		// 0: any of VEC3, VEC4 (COLOR)
	uint32_t	ctype;
	bool		normalized;
};

bool
format_in(const LAccessor &a, const std::vector<Fmt> &ok)
{
	for (const Fmt &f : ok) {
		bool n = f.ncomp == 0 ? (a.ncomp == 3 || a.ncomp == 4) &&
		    a.type != "MAT2" : a.ncomp == f.ncomp && a.type != "MAT2";
		if (n && a.ctype == f.ctype && a.normalized == f.normalized)
			return true;
	}
	return false;
}

std::string
format_text(const LAccessor &a)
{
	return "{" + a.type + ", " + ctype_name(a.ctype) +
	    (a.normalized ? " normalized}" : "}");
}

// Allowed formats for a vertex attribute (glTF 2.0 section 3.7.2.1,
// morph targets 3.7.2.2, KHR_mesh_quantization).  NULL: any format
// but UNSIGNED_INT (application-specific semantics).
const std::vector<Fmt> *
attribute_formats(const std::string &base, bool morph, bool quant)
{
	static const std::vector<Fmt> position = {{3, GL_FLOAT, false}};
	static const std::vector<Fmt> position_q = {{3, GL_FLOAT, false},
	    {3, GL_BYTE, false}, {3, GL_BYTE, true},
	    {3, GL_UNSIGNED_BYTE, false}, {3, GL_UNSIGNED_BYTE, true},
	    {3, GL_SHORT, false}, {3, GL_SHORT, true},
	    {3, GL_UNSIGNED_SHORT, false}, {3, GL_UNSIGNED_SHORT, true}};
	static const std::vector<Fmt> mposition_q = {{3, GL_FLOAT, false},
	    {3, GL_BYTE, false}, {3, GL_BYTE, true},
	    {3, GL_SHORT, false}, {3, GL_SHORT, true}};
	static const std::vector<Fmt> normal = {{3, GL_FLOAT, false}};
	static const std::vector<Fmt> normal_q = {{3, GL_FLOAT, false},
	    {3, GL_BYTE, true}, {3, GL_SHORT, true}};
	static const std::vector<Fmt> tangent = {{4, GL_FLOAT, false}};
	static const std::vector<Fmt> tangent_q = {{4, GL_FLOAT, false},
	    {4, GL_BYTE, true}, {4, GL_SHORT, true}};
	static const std::vector<Fmt> texcoord = {{2, GL_FLOAT, false},
	    {2, GL_UNSIGNED_BYTE, true}, {2, GL_UNSIGNED_SHORT, true}};
	static const std::vector<Fmt> texcoord_q = {{2, GL_FLOAT, false},
	    {2, GL_UNSIGNED_BYTE, true}, {2, GL_UNSIGNED_SHORT, true},
	    {2, GL_BYTE, false}, {2, GL_BYTE, true},
	    {2, GL_UNSIGNED_BYTE, false}, {2, GL_SHORT, false},
	    {2, GL_SHORT, true}, {2, GL_UNSIGNED_SHORT, false}};
	static const std::vector<Fmt> mtexcoord = {{2, GL_FLOAT, false},
	    {2, GL_BYTE, true}, {2, GL_UNSIGNED_BYTE, true},
	    {2, GL_SHORT, true}, {2, GL_UNSIGNED_SHORT, true}};
	static const std::vector<Fmt> mtexcoord_q = {{2, GL_FLOAT, false},
	    {2, GL_BYTE, true}, {2, GL_UNSIGNED_BYTE, true},
	    {2, GL_SHORT, true}, {2, GL_UNSIGNED_SHORT, true},
	    {2, GL_BYTE, false}, {2, GL_UNSIGNED_BYTE, false},
	    {2, GL_SHORT, false}, {2, GL_UNSIGNED_SHORT, false}};
	static const std::vector<Fmt> color = {{0, GL_FLOAT, false},
	    {0, GL_UNSIGNED_BYTE, true}, {0, GL_UNSIGNED_SHORT, true}};
	static const std::vector<Fmt> mcolor = {{0, GL_FLOAT, false},
	    {0, GL_BYTE, true}, {0, GL_UNSIGNED_BYTE, true},
	    {0, GL_SHORT, true}, {0, GL_UNSIGNED_SHORT, true}};
	static const std::vector<Fmt> joints = {{4, GL_UNSIGNED_BYTE, false},
	    {4, GL_UNSIGNED_SHORT, false}};
	static const std::vector<Fmt> weights = {{4, GL_FLOAT, false},
	    {4, GL_UNSIGNED_BYTE, true}, {4, GL_UNSIGNED_SHORT, true}};
	static const std::vector<Fmt> mtangent = {{3, GL_FLOAT, false}};
	static const std::vector<Fmt> mtangent_q = {{3, GL_FLOAT, false},
	    {3, GL_BYTE, true}, {3, GL_SHORT, true}};

	if (base == "POSITION")
		return morph ? (quant ? &mposition_q : &position) :
		    (quant ? &position_q : &position);
	if (base == "NORMAL")
		return quant ? &normal_q : &normal;
	if (base == "TANGENT")
		return morph ? (quant ? &mtangent_q : &mtangent) :
		    (quant ? &tangent_q : &tangent);
	if (base == "TEXCOORD")
		return morph ? (quant ? &mtexcoord_q : &mtexcoord) :
		    (quant ? &texcoord_q : &texcoord);
	if (base == "COLOR")
		return morph ? &mcolor : &color;
	if (base == "JOINTS")
		return &joints;
	if (base == "WEIGHTS")
		return &weights;
	return nullptr;
}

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

class Structure {
public:
	Structure(const json &root, bool glb, const GlbParts *parts,
	    const Limits &lim, Layout *lay, qr_diag *d) :
	    root_(root), parts_(parts), lim_(lim), lay_(*lay), diag_(d)
	{
		lay_ = Layout();
		lay_.glb = glb;
	}

	qr_status run();

private:
	// ---- diagnostics: each returns false with status_ set
	bool err(const std::string &ptr, const char *fmt, ...)
	    __attribute__((format(printf, 3, 4)));
	bool err_limit(qr_limit id, uint64_t max, const std::string &ptr,
	    const char *fmt, ...) __attribute__((format(printf, 5, 6)));

	// ---- typed members
	static const json *member(const json &o, const char *key);
	bool top_array(const char *name, const json **out, bool walked);
	bool common(const json &o, const std::string &ptr);
	bool get_uint(const json &o, const std::string &ptr, const char *key,
	    bool required, uint64_t min, uint64_t max, uint64_t *out,
	    bool *present);
	bool get_index(const json &o, const std::string &ptr, const char *key,
	    bool required, size_t size, const char *what, int64_t *out);
	bool index_value(const json &v, const std::string &ptr, size_t size,
	    const char *what, uint32_t *out);
	bool get_index_list(const json &o, const std::string &ptr,
	    const char *key, bool required, size_t size, const char *what,
	    std::vector<uint32_t> *out, bool *present);
	bool get_bool(const json &o, const std::string &ptr, const char *key,
	    bool *out);
	bool get_string(const json &o, const std::string &ptr, const char *key,
	    bool required, std::string *out, bool *present);
	bool get_numbers(const json &o, const std::string &ptr,
	    const char *key, size_t len, std::vector<double> *out,
	    bool *present);
	bool get_object(const json &o, const std::string &ptr, const char *key,
	    bool required, const json **out);

	// ---- sections
	bool buffers();
	bool buffer_views();
	bool meshopt_view(const json &ext, const std::string &ptr, LView &v);
	bool sparse(const json &o, const std::string &ptr, LAccessor &a);
	bool accessors();
	bool accessor_range(const std::string &ptr, uint64_t offset,
	    uint32_t csize, uint64_t length, int64_t view);
	bool meshes();
	bool attribute_sets(const std::string &aptr, LPrimitive &p);
	bool draco_primitive(const json &o, const std::string &ptr,
	    LPrimitive &p);
	bool primitive(const json &o, const std::string &ptr, LPrimitive &p);
	bool attribute_map(const json &o, const std::string &ptr, bool morph,
	    AttrList *out);
	bool check_attribute(const std::string &ptr, const std::string &sem,
	    uint32_t acc, bool morph);
	bool node_extensions(const json &o, const std::string &ptr);
	bool nodes();
	bool scenes();
	bool skins();
	bool samplers(const json &js, const std::string &sptr,
	    LAnimation &an);
	bool channels(const json &jc, const std::string &cptr,
	    LAnimation &an);
	bool animations();
	bool images();
	bool graph();
	bool node_links();

	bool set_view_usage(int64_t view, Usage u, const std::string &ptr);
	bool set_acc_usage(uint32_t acc, AccUsage u, const std::string &ptr);
	bool view_without_stride(int64_t view, const std::string &ptr,
	    const char *what);

	const json		&root_;
	const GlbParts		*parts_;
	const Limits		&lim_;
	Layout			&lay_;
	qr_diag		*diag_;
	qr_status		 status_ = QR_OK;

	const json		*j_buffers_ = nullptr, *j_views_ = nullptr;
	const json		*j_accessors_ = nullptr, *j_meshes_ = nullptr;
	const json		*j_nodes_ = nullptr, *j_scenes_ = nullptr;
	const json		*j_skins_ = nullptr, *j_anims_ = nullptr;
	const json		*j_images_ = nullptr;
	size_t			 lights_ = 0;
	// vertex accessors per bufferView without byteStride
	std::map<uint32_t, std::set<uint32_t>> packed_users_;
};

bool
Structure::err(const std::string &ptr, const char *fmt, ...)
{
	char buf[400];
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(buf, sizeof(buf), fmt, ap);
	va_end(ap);
	status_ = fail_at(diag_, QR_ERR_PARSE, ptr, "%s", buf);
	return false;
}

bool
Structure::err_limit(qr_limit id, uint64_t max, const std::string &ptr,
    const char *fmt, ...)
{
	char buf[320];
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(buf, sizeof(buf), fmt, ap);
	va_end(ap);
	status_ = fail_limit(diag_, id, max, ptr, "%s", buf);
	return false;
}

const json *
Structure::member(const json &o, const char *key)
{
	auto it = o.find(key);
	return it == o.end() ? nullptr : &*it;
}

// A top-level array: absent is fine; present, it must be an array of
// objects and, for what quatrot walks, not empty.
bool
Structure::top_array(const char *name, const json **out, bool walked)
{
	*out = nullptr;
	const json *a = member(root_, name);
	std::string ptr = ptr_key("", name);
	if (a == nullptr)
		return true;
	if (!a->is_array()) {
		if (!walked)
			return true;	// not ours: ignored, counted as 0
		return err(ptr, "must be an array");
	}
	if (!walked) {
		*out = a;
		return true;
	}
	if (a->empty())
		return err(ptr, "empty array (omit it instead)");
	for (size_t i = 0; i < a->size(); i++)
		if (!(*a)[i].is_object())
			return err(ptr_idx(ptr, i), "must be an object");
	*out = a;
	return true;
}

// name must be a string and extensions an object, where present.
bool
Structure::common(const json &o, const std::string &ptr)
{
	const json *v = member(o, "name");
	if (v != nullptr && !v->is_string())
		return err(ptr_key(ptr, "name"), "must be a string");
	v = member(o, "extensions");
	if (v != nullptr && !v->is_object())
		return err(ptr_key(ptr, "extensions"), "must be an object");
	return true;
}

bool
Structure::get_uint(const json &o, const std::string &ptr, const char *key,
    bool required, uint64_t min, uint64_t max, uint64_t *out, bool *present)
{
	const json *v = member(o, key);
	std::string p = ptr_key(ptr, key);
	if (present != nullptr)
		*present = v != nullptr;
	if (v == nullptr) {
		if (required)
			return err(p, "missing (required)");
		return true;
	}
	uint64_t x;
	if (v->is_number_unsigned()) {
		x = v->get<uint64_t>();
	} else if (v->is_number_integer()) {
		return err(p, "must not be negative (%lld)",
		    (long long)v->get<int64_t>());
	} else {
		return err(p, "%s", v->is_binary() ? huge_number(*v).c_str() :
		    "must be an integer");
	}
	if (x < min || x > max)
		return err(p, "%llu is out of range (%llu to %llu)",
		    (unsigned long long)x, (unsigned long long)min,
		    (unsigned long long)max);
	*out = x;
	return true;
}

bool
Structure::index_value(const json &v, const std::string &ptr, size_t size,
    const char *what, uint32_t *out)
{
	if (v.is_number_integer() && !v.is_number_unsigned())
		return err(ptr, "must not be negative");
	if (!v.is_number_unsigned())
		return err(ptr, "%s", v.is_binary() ? huge_number(v).c_str() :
		    "must be an integer index");
	uint64_t x = v.get<uint64_t>();
	if (x >= (uint64_t)size)
		return err(ptr, "%s %llu does not exist (the asset has %zu)",
		    what, (unsigned long long)x, size);
	*out = (uint32_t)x;
	return true;
}

bool
Structure::get_index(const json &o, const std::string &ptr, const char *key,
    bool required, size_t size, const char *what, int64_t *out)
{
	const json *v = member(o, key);
	std::string p = ptr_key(ptr, key);
	*out = -1;
	if (v == nullptr) {
		if (required)
			return err(p, "missing (required)");
		return true;
	}
	uint32_t x;
	if (!index_value(*v, p, size, what, &x))
		return false;
	*out = x;
	return true;
}

bool
Structure::get_index_list(const json &o, const std::string &ptr,
    const char *key, bool required, size_t size, const char *what,
    std::vector<uint32_t> *out, bool *present)
{
	const json *v = member(o, key);
	std::string p = ptr_key(ptr, key);
	out->clear();
	if (present != nullptr)
		*present = v != nullptr;
	if (v == nullptr) {
		if (required)
			return err(p, "missing (required)");
		return true;
	}
	if (!v->is_array())
		return err(p, "must be an array");
	if (v->empty())
		return err(p, "empty array (omit it instead)");
	std::set<uint32_t> seen;
	for (size_t i = 0; i < v->size(); i++) {
		uint32_t x;
		if (!index_value((*v)[i], ptr_idx(p, i), size, what, &x))
			return false;
		if (!seen.insert(x).second)
			return err(ptr_idx(p, i), "%s %u listed twice", what, x);
		out->push_back(x);
	}
	return true;
}

bool
Structure::get_bool(const json &o, const std::string &ptr, const char *key,
    bool *out)
{
	const json *v = member(o, key);
	if (v == nullptr)
		return true;
	if (!v->is_boolean())
		return err(ptr_key(ptr, key), "must be true or false");
	*out = v->get<bool>();
	return true;
}

bool
Structure::get_string(const json &o, const std::string &ptr, const char *key,
    bool required, std::string *out, bool *present)
{
	const json *v = member(o, key);
	if (present != nullptr)
		*present = v != nullptr;
	if (v == nullptr) {
		if (required)
			return err(ptr_key(ptr, key), "missing (required)");
		return true;
	}
	if (!v->is_string())
		return err(ptr_key(ptr, key), "must be a string");
	*out = v->get<std::string>();
	return true;
}

// An array of finite numbers, of length len (0: any, but not empty).
bool
Structure::get_numbers(const json &o, const std::string &ptr,
    const char *key, size_t len, std::vector<double> *out, bool *present)
{
	const json *v = member(o, key);
	std::string p = ptr_key(ptr, key);
	out->clear();
	if (present != nullptr)
		*present = v != nullptr;
	if (v == nullptr)
		return true;
	if (!v->is_array())
		return err(p, "must be an array of numbers");
	if (len != 0 && v->size() != len)
		return err(p, "must have %zu elements, not %zu", len,
		    v->size());
	if (len == 0 && v->empty())
		return err(p, "empty array (omit it instead)");
	for (size_t i = 0; i < v->size(); i++) {
		const json &e = (*v)[i];
		if (!e.is_number())
			return err(ptr_idx(p, i), "%s", e.is_binary() ?
			    huge_number(e).c_str() : "must be a number");
		double x = e.get<double>();
		if (!std::isfinite(x))
			return err(ptr_idx(p, i), "not a finite number");
		out->push_back(x);
	}
	return true;
}

bool
Structure::get_object(const json &o, const std::string &ptr, const char *key,
    bool required, const json **out)
{
	const json *v = member(o, key);
	*out = nullptr;
	if (v == nullptr) {
		if (required)
			return err(ptr_key(ptr, key), "missing (required)");
		return true;
	}
	if (!v->is_object())
		return err(ptr_key(ptr, key), "must be an object");
	*out = v;
	return true;
}

bool
Structure::set_view_usage(int64_t view, Usage u, const std::string &ptr)
{
	if (view < 0)
		return true;
	LView &v = lay_.views[(size_t)view];
	if (v.usage == Usage::NONE) {
		v.usage = u;
		return true;
	}
	if (v.usage != u)
		return err(ptr, "bufferView %lld holds %s and is used here for "
		    "%s: the same bytes cannot serve both", (long long)view,
		    usage_name(v.usage), usage_name(u));
	return true;
}

bool
Structure::set_acc_usage(uint32_t acc, AccUsage u, const std::string &ptr)
{
	LAccessor &a = lay_.accessors[acc];
	if (a.usage == AccUsage::NONE) {
		a.usage = u;
		return true;
	}
	if (a.usage != u)
		return err(ptr, "accessor %u is %s and is used here as %s: it "
		    "cannot serve both", acc, acc_usage_name(a.usage),
		    acc_usage_name(u));
	return true;
}

bool
Structure::view_without_stride(int64_t view, const std::string &ptr,
    const char *what)
{
	if (view >= 0 && lay_.views[(size_t)view].stride != 0)
		return err(ptr, "bufferView %lld has a byteStride, which %s "
		    "must not have", (long long)view, what);
	return true;
}

// ------------------------------------------------------------------ buffers

bool
Structure::buffers()
{
	if (!top_array("buffers", &j_buffers_, true))
		return false;
	if (j_buffers_ == nullptr)
		return true;
	lay_.buffers.resize(j_buffers_->size());
	for (size_t i = 0; i < j_buffers_->size(); i++) {
		const json &o = (*j_buffers_)[i];
		std::string ptr = ptr_idx("/buffers", i);
		LBuffer &b = lay_.buffers[i];

		if (!common(o, ptr))
			return false;
		if (!get_uint(o, ptr, "byteLength", true, 1, UINT64_MAX,
		    &b.byte_length, nullptr))
			return false;
		bool has_uri = false;
		if (!get_string(o, ptr, "uri", false, &b.uri, &has_uri))
			return false;
		b.has_uri = has_uri;
		bool fallback = false;
		const json *ext = member(o, "extensions");
		if (ext != nullptr) {
			const json *m = member(*ext, "EXT_meshopt_compression");
			if (m != nullptr && m->is_object()) {
				const json *f = member(*m, "fallback");
				fallback = f != nullptr && f->is_boolean() &&
				    f->get<bool>();
			}
		}
		// Limits are checked where the bytes are known: here for data:
		// URIs and data-less buffers (decompressing one would allocate
		// byteLength bytes), when read for files.
		std::string p_len = ptr_key(ptr, "byteLength");
		if (!has_uri) {
			if (lay_.glb && i == 0 && parts_ != nullptr &&
			    parts_->bin != nullptr) {
				if (b.byte_length > parts_->bin_len)
					return err(p_len, "%llu bytes, but the "
					    "GLB BIN chunk holds only %zu",
					    (unsigned long long)b.byte_length,
					    parts_->bin_len);
				b.source = QR_GLTF_SOURCE_GLB;
			} else if (fallback) {
				if (b.byte_length > lim_.buffer)
					return err_limit(QR_LIMIT_BUFFER,
					    lim_.buffer, p_len, "%llu bytes",
					    (unsigned long long)b.byte_length);
				b.source = QR_GLTF_SOURCE_NONE;
			} else if (lay_.glb && i == 0) {
				return err(ptr, "no uri and no GLB BIN chunk "
				    "to hold the buffer");
			} else {
				return err(ptr_key(ptr, "uri"), "missing: %s",
				    lay_.glb ? "only buffer 0 can be stored "
				    "in the GLB BIN chunk" : "a .gltf buffer "
				    "needs a uri");
			}
			continue;
		}

		std::string p_uri = ptr_key(ptr, "uri");
		std::string why;
		if (!uri_parse(b.uri, &b.ref, &why))
			return err(p_uri, "%s", why.c_str());
		if (b.ref.kind == UriRef::RELATIVE) {
			b.source = QR_GLTF_SOURCE_FILE;
			continue;
		}
		b.source = QR_GLTF_SOURCE_DATA;
		if (b.ref.mime != "application/octet-stream" &&
		    b.ref.mime != "application/gltf-buffer")
			return err(p_uri, "data: URI of type \"%s\": a buffer "
			    "must be application/octet-stream or "
			    "application/gltf-buffer", b.ref.mime.c_str());
		if (!b.ref.base64)
			return err(p_uri, "data: URI without ;base64");
		uint64_t n = 0;
		if (!base64_length(b.uri.data() + b.ref.payload,
		    b.uri.size() - b.ref.payload, &n, &why))
			return err(p_uri, "%s", why.c_str());
		if (n < b.byte_length)
			return err(p_uri, "data: URI holds %llu bytes, fewer "
			    "than byteLength (%llu)", (unsigned long long)n,
			    (unsigned long long)b.byte_length);
		if (n > lim_.data_uri)
			return err_limit(QR_LIMIT_DATA_URI, lim_.data_uri, p_uri,
			    "data: URI of %llu bytes", (unsigned long long)n);
		if (n > lim_.buffer)
			return err_limit(QR_LIMIT_BUFFER, lim_.buffer, p_uri,
			    "data: URI of %llu bytes", (unsigned long long)n);
		b.data_size = n;
	}
	return true;
}

// -------------------------------------------------------------- bufferViews

bool
Structure::meshopt_view(const json &ext, const std::string &ptr, LView &v)
{
	if (!ext.is_object())
		return err(ptr, "must be an object");
	int64_t buffer;
	uint64_t offset = 0, length = 0, stride = 0, count = 0;
	std::string mode, filter = "NONE";
	bool has_filter = false;
	if (!get_index(ext, ptr, "buffer", true, lay_.buffers.size(),
	    "buffer", &buffer) ||
	    !get_uint(ext, ptr, "byteOffset", false, 0, UINT64_MAX, &offset,
	    nullptr) ||
	    !get_uint(ext, ptr, "byteLength", true, 1, UINT64_MAX, &length,
	    nullptr) ||
	    !get_uint(ext, ptr, "byteStride", true, 1, 256, &stride,
	    nullptr) ||
	    !get_uint(ext, ptr, "count", true, 1, UINT64_MAX, &count,
	    nullptr) ||
	    !get_string(ext, ptr, "mode", true, &mode, nullptr) ||
	    !get_string(ext, ptr, "filter", false, &filter, &has_filter))
		return false;
	if (mode != "ATTRIBUTES" && mode != "TRIANGLES" && mode != "INDICES")
		return err(ptr_key(ptr, "mode"), "unknown mode \"%s\"",
		    mode.c_str());
	if (filter != "NONE" && filter != "OCTAHEDRAL" &&
	    filter != "QUATERNION" && filter != "EXPONENTIAL")
		return err(ptr_key(ptr, "filter"), "unknown filter \"%s\"",
		    filter.c_str());
	if (mode == "ATTRIBUTES" ? stride % 4 != 0 :
	    stride != 2 && stride != 4)
		return err(ptr_key(ptr, "byteStride"), "%llu is not valid for "
		    "mode %s", (unsigned long long)stride, mode.c_str());
	const LBuffer &b = lay_.buffers[(size_t)buffer];
	if (b.source == QR_GLTF_SOURCE_NONE)
		return err(ptr_key(ptr, "buffer"), "buffer %lld has no data "
		    "(it is a fallback buffer)", (long long)buffer);
	uint64_t end;
	if (__builtin_add_overflow(offset, length, &end) ||
	    end > b.byte_length)
		return err(ptr_key(ptr, "byteLength"), "compressed data "
		    "(%llu + %llu bytes) runs past the end of buffer %lld "
		    "(%llu bytes)", (unsigned long long)offset,
		    (unsigned long long)length, (long long)buffer,
		    (unsigned long long)b.byte_length);
	uint64_t total;
	if (__builtin_mul_overflow(count, stride, &total) ||
	    total != v.length)
		return err(ptr_key(ptr, "count"), "count * byteStride must "
		    "equal the bufferView's byteLength (%llu)",
		    (unsigned long long)v.length);
	v.meshopt = true;
	v.compressed.buffer = (uint32_t)buffer;
	v.compressed.offset = offset;
	v.compressed.length = length;
	v.compressed.stride = stride;
	v.compressed.count = count;
	v.compressed.mode = mode;
	v.compressed.filter = filter;
	return true;
}

bool
Structure::buffer_views()
{
	if (!top_array("bufferViews", &j_views_, true))
		return false;
	if (j_views_ == nullptr)
		return true;
	lay_.views.resize(j_views_->size());
	for (size_t i = 0; i < j_views_->size(); i++) {
		const json &o = (*j_views_)[i];
		std::string ptr = ptr_idx("/bufferViews", i);
		LView &v = lay_.views[i];
		int64_t buffer;
		uint64_t stride = 0, target = 0;
		bool has_stride = false, has_target = false;

		if (!common(o, ptr) ||
		    !get_index(o, ptr, "buffer", true, lay_.buffers.size(),
		    "buffer", &buffer) ||
		    !get_uint(o, ptr, "byteOffset", false, 0, UINT64_MAX,
		    &v.offset, nullptr) ||
		    !get_uint(o, ptr, "byteLength", true, 1, UINT64_MAX,
		    &v.length, nullptr) ||
		    !get_uint(o, ptr, "byteStride", false, 4, 252, &stride,
		    &has_stride) ||
		    !get_uint(o, ptr, "target", false, 0, UINT32_MAX, &target,
		    &has_target))
			return false;
		v.buffer = (uint32_t)buffer;
		if (has_stride) {
			if (stride % 4 != 0)
				return err(ptr_key(ptr, "byteStride"),
				    "%llu is not a multiple of 4",
				    (unsigned long long)stride);
			if (stride > v.length)
				return err(ptr_key(ptr, "byteStride"),
				    "%llu is larger than byteLength (%llu)",
				    (unsigned long long)stride,
				    (unsigned long long)v.length);
			v.stride = (uint32_t)stride;
		}
		if (has_target) {
			if (target != GL_ARRAY_BUFFER &&
			    target != GL_ELEMENT_ARRAY_BUFFER)
				return err(ptr_key(ptr, "target"), "%llu is "
				    "neither 34962 (ARRAY_BUFFER) nor 34963 "
				    "(ELEMENT_ARRAY_BUFFER)",
				    (unsigned long long)target);
			if (target == GL_ELEMENT_ARRAY_BUFFER && has_stride)
				return err(ptr_key(ptr, "byteStride"),
				    "index data (target 34963) cannot have a "
				    "byteStride");
			v.target = (uint32_t)target;
			v.usage = target == GL_ARRAY_BUFFER ? Usage::VERTEX :
			    Usage::INDEX;
		}
		const LBuffer &b = lay_.buffers[v.buffer];
		uint64_t end;
		if (v.offset >= b.byte_length)
			return err(ptr_key(ptr, "byteOffset"), "%llu is past "
			    "the end of buffer %u (%llu bytes)",
			    (unsigned long long)v.offset, v.buffer,
			    (unsigned long long)b.byte_length);
		if (__builtin_add_overflow(v.offset, v.length, &end) ||
		    end > b.byte_length)
			return err(ptr_key(ptr, "byteLength"), "%llu + %llu "
			    "bytes run past the end of buffer %u (%llu bytes)",
			    (unsigned long long)v.offset,
			    (unsigned long long)v.length, v.buffer,
			    (unsigned long long)b.byte_length);
		const json *ext = member(o, "extensions");
		const json *m = ext != nullptr ?
		    member(*ext, "EXT_meshopt_compression") : nullptr;
		if (m != nullptr && !meshopt_view(*m, ptr_key(ptr_key(ptr,
		    "extensions"), "EXT_meshopt_compression"), v))
			return false;
		if (!v.meshopt && b.source == QR_GLTF_SOURCE_NONE)
			return err(ptr_key(ptr, "buffer"), "buffer %u has no "
			    "data (an EXT_meshopt_compression fallback buffer) "
			    "and this view is not compressed", v.buffer);
	}
	return true;
}

// --------------------------------------------------------------- accessors

// length bytes at offset in view: alignment and fit.
bool
Structure::accessor_range(const std::string &ptr, uint64_t offset,
    uint32_t csize, uint64_t length, int64_t view)
{
	const LView &v = lay_.views[(size_t)view];
	std::string p_off = ptr_key(ptr, "byteOffset");
	if (offset % csize != 0)
		return err(p_off, "%llu is not a multiple of the component "
		    "size (%u)", (unsigned long long)offset, csize);
	uint64_t total;
	if (__builtin_add_overflow(v.offset, offset, &total) ||
	    total % csize != 0)
		return err(p_off, "bufferView %lld byteOffset + byteOffset "
		    "(%llu) is not a multiple of the component size (%u)",
		    (long long)view, (unsigned long long)total, csize);
	uint64_t end;
	if (__builtin_add_overflow(offset, length, &end) || end > v.length)
		return err(ptr, "data (byteOffset %llu + %llu bytes) runs past "
		    "the end of bufferView %lld (%llu bytes)",
		    (unsigned long long)offset, (unsigned long long)length,
		    (long long)view, (unsigned long long)v.length);
	return true;
}

bool
Structure::accessors()
{
	if (!top_array("accessors", &j_accessors_, true))
		return false;
	if (j_accessors_ == nullptr)
		return true;
	lay_.accessors.resize(j_accessors_->size());
	for (size_t i = 0; i < j_accessors_->size(); i++) {
		const json &o = (*j_accessors_)[i];
		std::string ptr = ptr_idx("/accessors", i);
		LAccessor &a = lay_.accessors[i];
		uint64_t ctype = 0;
		bool has_offset = false;

		if (!common(o, ptr) ||
		    !get_index(o, ptr, "bufferView", false, lay_.views.size(),
		    "bufferView", &a.view) ||
		    !get_uint(o, ptr, "byteOffset", false, 0, UINT64_MAX,
		    &a.offset, &has_offset) ||
		    !get_uint(o, ptr, "componentType", true, 0, UINT32_MAX,
		    &ctype, nullptr) ||
		    !get_uint(o, ptr, "count", true, 1, UINT64_MAX, &a.count,
		    nullptr) ||
		    !get_string(o, ptr, "type", true, &a.type, nullptr) ||
		    !get_bool(o, ptr, "normalized", &a.normalized))
			return false;
		// Before anything loops over the elements: an accessor with
		// no bufferView is all zeros (with its sparse values), so a
		// tiny file could claim any number of them.
		if (a.count > lim_.accessor)
			return err_limit(QR_LIMIT_ACCESSOR, lim_.accessor,
			    ptr_key(ptr, "count"), "%llu elements",
			    (unsigned long long)a.count);
		if (has_offset && a.view < 0)
			return err(ptr_key(ptr, "byteOffset"), "given without "
			    "a bufferView");
		a.ctype = (uint32_t)ctype;
		a.csize = component_size(a.ctype);
		if (a.csize == 0)
			return err(ptr_key(ptr, "componentType"), "%llu is not "
			    "a glTF component type", (unsigned long long)ctype);
		a.ncomp = type_components(a.type);
		if (a.ncomp == 0)
			return err(ptr_key(ptr, "type"), "\"%s\" is not an "
			    "accessor type", a.type.c_str());
		if (a.normalized && (a.ctype == GL_FLOAT ||
		    a.ctype == GL_UNSIGNED_INT))
			return err(ptr_key(ptr, "normalized"), "only BYTE, "
			    "UNSIGNED_BYTE, SHORT and UNSIGNED_SHORT can be "
			    "normalized");
		if (a.type.compare(0, 3, "MAT") == 0 && a.offset % 4 != 0)
			return err(ptr_key(ptr, "byteOffset"), "matrix data "
			    "must start on a 4-byte boundary");
		std::vector<double> bound;
		bool has_min = false, has_max = false;
		if (!get_numbers(o, ptr, "min", a.ncomp, &bound, &has_min) ||
		    !get_numbers(o, ptr, "max", a.ncomp, &bound, &has_max))
			return false;
		a.has_bounds = has_min && has_max;

		uint32_t packed;
		element_layout(a.type, a.csize, a.ncomp, &a.elem_size, &packed);
		a.stride = packed;
		if (a.view >= 0) {
			const LView &v = lay_.views[(size_t)a.view];
			if (v.stride != 0) {
				if (v.stride < a.elem_size)
					return err(ptr, "bufferView %lld "
					    "byteStride (%u) is smaller than "
					    "one element (%u bytes)",
					    (long long)a.view, v.stride,
					    a.elem_size);
				a.stride = v.stride;
			}
			uint64_t len;
			if (__builtin_mul_overflow(a.count - 1,
			    (uint64_t)a.stride, &len) ||
			    __builtin_add_overflow(len, (uint64_t)a.elem_size,
			    &len))
				return err(ptr_key(ptr, "count"), "%llu "
				    "elements overflow 64 bits of bytes",
				    (unsigned long long)a.count);
			if (!accessor_range(ptr, a.offset, a.csize, len,
			    a.view))
				return false;
		}

		if (!sparse(o, ptr, a))
			return false;
	}
	return true;
}

// The sparse part of accessor a (at ptr), if any: its counts, types and
// ranges.
bool
Structure::sparse(const json &o, const std::string &ptr, LAccessor &a)
{
	const json *sp;
	if (!get_object(o, ptr, "sparse", false, &sp))
		return false;
	if (sp == nullptr)
		return true;
	std::string sptr = ptr_key(ptr, "sparse");
	const json *ji, *jv;
	uint64_t itype = 0;
	if (!common(*sp, sptr) ||
	    !get_uint(*sp, sptr, "count", true, 1, UINT64_MAX,
	    &a.scount, nullptr) ||
	    !get_object(*sp, sptr, "indices", true, &ji) ||
	    !get_object(*sp, sptr, "values", true, &jv))
		return false;
	if (a.scount > a.count)
		return err(ptr_key(sptr, "count"), "%llu sparse "
		    "elements, more than the accessor's count (%llu)",
		    (unsigned long long)a.scount,
		    (unsigned long long)a.count);
	std::string iptr = ptr_key(sptr, "indices");
	std::string vptr = ptr_key(sptr, "values");
	if (!common(*ji, iptr) || !common(*jv, vptr) ||
	    !get_index(*ji, iptr, "bufferView", true,
	    lay_.views.size(), "bufferView", &a.sidx_view) ||
	    !get_uint(*ji, iptr, "byteOffset", false, 0, UINT64_MAX,
	    &a.sidx_offset, nullptr) ||
	    !get_uint(*ji, iptr, "componentType", true, 0, UINT32_MAX,
	    &itype, nullptr) ||
	    !get_index(*jv, vptr, "bufferView", true,
	    lay_.views.size(), "bufferView", &a.sval_view) ||
	    !get_uint(*jv, vptr, "byteOffset", false, 0, UINT64_MAX,
	    &a.sval_offset, nullptr))
		return false;
	if (itype != GL_UNSIGNED_BYTE && itype != GL_UNSIGNED_SHORT &&
	    itype != GL_UNSIGNED_INT)
		return err(ptr_key(iptr, "componentType"), "%llu: "
		    "sparse indices must be UNSIGNED_BYTE, "
		    "UNSIGNED_SHORT or UNSIGNED_INT",
		    (unsigned long long)itype);
	a.sidx_type = (uint32_t)itype;
	if (!view_without_stride(a.sidx_view, ptr_key(iptr,
	    "bufferView"), "sparse indices") ||
	    !view_without_stride(a.sval_view, ptr_key(vptr,
	    "bufferView"), "sparse values") ||
	    !set_view_usage(a.sidx_view, Usage::OTHER, ptr_key(iptr,
	    "bufferView")) ||
	    !set_view_usage(a.sval_view, Usage::OTHER, ptr_key(vptr,
	    "bufferView")))
		return false;
	uint64_t ilen, vlen;
	if (__builtin_mul_overflow(a.scount,
	    (uint64_t)component_size(a.sidx_type), &ilen) ||
	    __builtin_mul_overflow(a.scount,
	    (uint64_t)a.csize * a.ncomp, &vlen))
		return err(ptr_key(sptr, "count"), "overflows 64 bits "
		    "of bytes");
	if (!accessor_range(iptr, a.sidx_offset,
	    component_size(a.sidx_type), ilen, a.sidx_view) ||
	    !accessor_range(vptr, a.sval_offset, a.csize, vlen,
	    a.sval_view))
		return false;
	return true;
}

// ------------------------------------------------------------------ meshes

bool
Structure::attribute_map(const json &o, const std::string &ptr, bool morph,
    AttrList *out)
{
	if (!o.is_object())
		return err(ptr, "must be an object");
	if (o.empty())
		return err(ptr, "empty object: at least one attribute is "
		    "required");
	for (auto it = o.begin(); it != o.end(); ++it) {
		std::string p = ptr_key(ptr, it.key());
		Semantic s;
		if (!parse_semantic(it.key(), morph, &s))
			return err(p, "\"%s\" is not a valid %sattribute "
			    "semantic", it.key().c_str(),
			    morph ? "morph target " : "");
		uint32_t acc;
		if (!index_value(it.value(), p, lay_.accessors.size(),
		    "accessor", &acc))
			return false;
		out->emplace_back(it.key(), acc);
	}
	return true;
}

bool
Structure::check_attribute(const std::string &ptr, const std::string &sem,
    uint32_t acc, bool morph)
{
	LAccessor &a = lay_.accessors[acc];
	Semantic s;
	parse_semantic(sem, morph, &s);
	const std::vector<Fmt> *ok = attribute_formats(s.base, morph,
	    lay_.quantized);
	if (ok != nullptr && !format_in(a, *ok))
		return err(ptr, "accessor %u has format %s, not valid for %s%s",
		    acc, format_text(a).c_str(), sem.c_str(),
		    morph ? " in a morph target" : "");
	if (ok == nullptr && a.ctype == GL_UNSIGNED_INT)
		return err(ptr, "accessor %u: vertex attributes cannot be "
		    "UNSIGNED_INT", acc);
	if (a.offset % 4 != 0 || (a.view >= 0 && a.elem_size % 4 != 0 &&
	    lay_.views[(size_t)a.view].stride == 0))
		return err(ptr, "accessor %u: vertex attribute data must be "
		    "aligned to 4 bytes (give the bufferView a byteStride "
		    "that is a multiple of 4)", acc);
	if (!set_acc_usage(acc, AccUsage::ATTRIBUTE, ptr) ||
	    !set_view_usage(a.view, Usage::VERTEX, ptr))
		return false;
	if (a.view >= 0 && lay_.views[(size_t)a.view].stride == 0) {
		auto &users = packed_users_[(uint32_t)a.view];
		users.insert(acc);
		if (users.size() > 1)
			return err(ptr, "bufferView %lld is used by several "
			    "vertex accessors and so must have a byteStride",
			    (long long)a.view);
	}
	return true;
}

bool
Structure::primitive(const json &o, const std::string &ptr, LPrimitive &p)
{
	uint64_t mode = 4;
	const json *jattr;
	if (!common(o, ptr) ||
	    !get_uint(o, ptr, "mode", false, 0, 6, &mode, nullptr) ||
	    !get_index(o, ptr, "indices", false, lay_.accessors.size(),
	    "accessor", &p.indices) ||
	    !get_object(o, ptr, "attributes", true, &jattr))
		return false;
	p.mode = (uint32_t)mode;
	const json *jm = member(o, "material");
	if (jm != nullptr && jm->is_number_unsigned())
		p.material = (int64_t)std::min<uint64_t>(jm->get<uint64_t>(),
		    INT64_MAX);
	std::string aptr = ptr_key(ptr, "attributes");
	if (!attribute_map(*jattr, aptr, false, &p.attributes))
		return false;

	if (!attribute_sets(aptr, p))
		return false;

	if (p.indices >= 0) {
		std::string ip = ptr_key(ptr, "indices");
		LAccessor &a = lay_.accessors[(size_t)p.indices];
		if (a.type != "SCALAR" || a.normalized ||
		    (a.ctype != GL_UNSIGNED_BYTE &&
		    a.ctype != GL_UNSIGNED_SHORT &&
		    a.ctype != GL_UNSIGNED_INT))
			return err(ip, "accessor %lld has format %s; indices "
			    "must be SCALAR UNSIGNED_BYTE, UNSIGNED_SHORT or "
			    "UNSIGNED_INT", (long long)p.indices,
			    format_text(a).c_str());
		if (!view_without_stride(a.view, ip, "indices") ||
		    !set_acc_usage((uint32_t)p.indices, AccUsage::INDICES,
		    ip) ||
		    !set_view_usage(a.view, Usage::INDEX, ip))
			return false;
	}

	const json *jt = member(o, "targets");
	if (jt != nullptr) {
		std::string tptr = ptr_key(ptr, "targets");
		if (!jt->is_array())
			return err(tptr, "must be an array");
		if (jt->empty())
			return err(tptr, "empty array (omit it instead)");
		for (size_t t = 0; t < jt->size(); t++) {
			std::string tp = ptr_idx(tptr, t);
			AttrList target;
			if (!attribute_map((*jt)[t], tp, true, &target))
				return false;
			for (const auto &kv : target) {
				std::string ap = ptr_key(tp, kv.first);
				bool base = false;
				for (const auto &b : p.attributes)
					if (b.first == kv.first) {
						base = true;
						if (lay_.accessors[b.second].count !=
						    lay_.accessors[kv.second].count)
							return err(ap, "accessor %u "
							    "has a count unlike the "
							    "base attribute's",
							    kv.second);
					}
				if (!base)
					return err(ap, "morph target attribute "
					    "%s has no base attribute",
					    kv.first.c_str());
				if (!check_attribute(ap, kv.first, kv.second,
				    true))
					return false;
			}
			p.targets.push_back(std::move(target));
		}
	}

	return draco_primitive(o, ptr, p);
}

// Primitive p's attributes (at aptr): one element count, sets numbered
// from 0 without gaps, JOINTS_n and WEIGHTS_n in pairs.
bool
Structure::attribute_sets(const std::string &aptr, LPrimitive &p)
{
	std::map<std::string, std::set<uint32_t>> sets;
	uint64_t count = 0;
	for (const auto &kv : p.attributes) {
		Semantic s;
		parse_semantic(kv.first, false, &s);
		if (s.base == "TEXCOORD" || s.base == "COLOR" ||
		    s.base == "JOINTS" || s.base == "WEIGHTS")
			sets[s.base].insert(s.set);
		std::string ap = ptr_key(aptr, kv.first);
		if (!check_attribute(ap, kv.first, kv.second, false))
			return false;
		uint64_t c = lay_.accessors[kv.second].count;
		if (count != 0 && c != count)
			return err(ap, "accessor %u has %llu elements, the "
			    "primitive's other attributes %llu", kv.second,
			    (unsigned long long)c, (unsigned long long)count);
		count = c;
	}
	for (const auto &kv : sets) {
		uint32_t expect = 0;
		for (uint32_t n : kv.second)
			if (n != expect++)
				return err(aptr, "%s_%u without %s_%u: sets "
				    "must be numbered from 0 without gaps",
				    kv.first.c_str(), n, kv.first.c_str(),
				    expect - 1);
	}
	size_t nj = sets.count("JOINTS") ? sets["JOINTS"].size() : 0;
	size_t nw = sets.count("WEIGHTS") ? sets["WEIGHTS"].size() : 0;
	if (nj != nw)
		return err(aptr, "%zu JOINTS_n but %zu WEIGHTS_n attributes",
		    nj, nw);
	p.joints_sets = (uint32_t)nj;
	return true;
}

// The KHR_draco_mesh_compression extension of primitive o (at ptr), if
// any: its bufferView and attribute ids, each naming an attribute of p.
bool
Structure::draco_primitive(const json &o, const std::string &ptr,
    LPrimitive &p)
{
	const json *ext = member(o, "extensions");
	const json *dr = ext != nullptr ?
	    member(*ext, "KHR_draco_mesh_compression") : nullptr;
	if (dr != nullptr) {
		std::string dp = ptr_key(ptr_key(ptr, "extensions"),
		    "KHR_draco_mesh_compression");
		const json *da;
		if (!dr->is_object())
			return err(dp, "must be an object");
		if (!get_index(*dr, dp, "bufferView", true, lay_.views.size(),
		    "bufferView", &p.draco_view) ||
		    !get_object(*dr, dp, "attributes", true, &da))
			return false;
		if (lay_.views[(size_t)p.draco_view].meshopt)
			return err(ptr_key(dp, "bufferView"), "a Draco "
			    "stream in a meshopt-compressed bufferView");
		if (!set_view_usage(p.draco_view, Usage::OTHER,
		    ptr_key(dp, "bufferView")))
			return false;
		for (auto it = da->begin(); it != da->end(); ++it) {
			std::string ap = ptr_key(ptr_key(dp, "attributes"),
			    it.key());
			if (!it.value().is_number_unsigned() ||
			    it.value().get<uint64_t>() > INT32_MAX)
				return err(ap, "must be a Draco attribute id");
			bool base = false;
			for (const auto &b : p.attributes)
				base = base || b.first == it.key();
			if (!base)
				return err(ap, "%s is not an attribute of the "
				    "primitive", it.key().c_str());
			p.draco_attributes.emplace_back(it.key(),
			    (int64_t)it.value().get<uint64_t>());
		}
	}
	return true;
}

bool
Structure::meshes()
{
	if (!top_array("meshes", &j_meshes_, true))
		return false;
	if (j_meshes_ == nullptr)
		return true;
	lay_.meshes.resize(j_meshes_->size());
	for (size_t i = 0; i < j_meshes_->size(); i++) {
		const json &o = (*j_meshes_)[i];
		std::string ptr = ptr_idx("/meshes", i);
		LMesh &m = lay_.meshes[i];
		std::vector<double> weights;
		if (!common(o, ptr) ||
		    !get_numbers(o, ptr, "weights", 0, &weights,
		    &m.has_weights))
			return false;
		m.weights = weights.size();
		m.weight_values = std::move(weights);
		const json *jp = member(o, "primitives");
		std::string pptr = ptr_key(ptr, "primitives");
		if (jp == nullptr)
			return err(pptr, "missing (required)");
		if (!jp->is_array())
			return err(pptr, "must be an array");
		if (jp->empty())
			return err(pptr, "empty array: a mesh needs a "
			    "primitive");
		m.primitives.resize(jp->size());
		for (size_t k = 0; k < jp->size(); k++) {
			if (!(*jp)[k].is_object())
				return err(ptr_idx(pptr, k), "must be an "
				    "object");
			if (!primitive((*jp)[k], ptr_idx(pptr, k),
			    m.primitives[k]))
				return false;
			if (m.primitives[k].targets.size() !=
			    m.primitives[0].targets.size())
				return err(ptr_idx(pptr, k), "%zu morph "
				    "targets, primitive 0 has %zu: all "
				    "primitives need the same number",
				    m.primitives[k].targets.size(),
				    m.primitives[0].targets.size());
		}
		if (m.has_weights && m.weights !=
		    m.primitives[0].targets.size())
			return err(ptr_key(ptr, "weights"), "%zu weights for "
			    "%zu morph targets", m.weights,
			    m.primitives[0].targets.size());
	}
	return true;
}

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
		const json &o = (*j_nodes_)[i];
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
Structure::node_extensions(const json &o, const std::string &ptr)
{
	const json *ext = member(o, "extensions");
	if (ext == nullptr)
		return true;
	const json *lp = member(*ext, "KHR_lights_punctual");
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
	const json *gi = member(*ext, "EXT_mesh_gpu_instancing");
	if (gi != nullptr) {
		std::string gptr = ptr_key(ptr_key(ptr, "extensions"),
		    "EXT_mesh_gpu_instancing");
		const json *ga;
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
			const json &o = (*j_scenes_)[i];
			std::string ptr = ptr_idx("/scenes", i);
			const json *e = member(o, "extensions");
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
		const json &o = (*j_skins_)[i];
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
		const json &o = (*j_anims_)[i];
		std::string ptr = ptr_idx("/animations", i);
		LAnimation &an = lay_.animations[i];
		if (!common(o, ptr))
			return false;
		const json *js = member(o, "samplers");
		const json *jc = member(o, "channels");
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
Structure::samplers(const json &js, const std::string &sptr, LAnimation &an)
{
	an.samplers.resize(js.size());
	for (size_t k = 0; k < js.size(); k++) {
		const json &so = js[k];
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
Structure::channels(const json &jc, const std::string &cptr, LAnimation &an)
{
	an.channels.resize(jc.size());
	for (size_t k = 0; k < jc.size(); k++) {
		const json &co = jc[k];
		std::string p = ptr_idx(cptr, k);
		LChannel &c = an.channels[k];
		int64_t sampler;
		const json *tg;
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
		const json &o = (*j_images_)[i];
		LImage &im = lay_.images[i];
		if (!o.is_object()) {
			im.source = QR_GLTF_IMAGE_REFUSED;
			im.why = "not an object";
			continue;
		}
		const json *u = member(o, "uri");
		const json *v = member(o, "bufferView");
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
	const json *ju = member(root_, "extensionsUsed");
	const json *jr = member(root_, "extensionsRequired");
	for (int k = 0; k < 2; k++) {
		const json *a = k == 0 ? ju : jr;
		if (a == nullptr || !a->is_array())
			continue;
		for (const json &e : *a)
			if (e.is_string())
				(k == 0 ? lay_.used : lay_.required)
				    .push_back(e.get<std::string>());
	}
	for (const std::string &e : lay_.used)
		lay_.quantized = lay_.quantized || e == "KHR_mesh_quantization";

	const json *cams = member(root_, "cameras");
	if (cams != nullptr && cams->is_array())
		lay_.cameras = cams->size();
	const json *mats = member(root_, "materials");
	if (mats != nullptr && mats->is_array())
		lay_.materials = mats->size();
	const json *ext = member(root_, "extensions");
	if (ext != nullptr && ext->is_object()) {
		const json *lp = member(*ext, "KHR_lights_punctual");
		const json *ll = lp != nullptr && lp->is_object() ?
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

// -------------------------------------------------------------------- data

// Byte offsets of the components of one element: matrix columns of 1-
// and 2-byte components start on 4-byte boundaries (glTF 2.0 section
// 3.6.2.4); packed: as sparse values are stored, without that padding.
void
component_offsets(const LAccessor &a, bool packed, uint32_t off[16])
{
	uint32_t rows = 0;
	if (!packed && a.csize == 1 && a.type == "MAT2")
		rows = 2;
	else if (!packed && a.csize <= 2 && a.type == "MAT3")
		rows = 3;
	for (uint32_t c = 0; c < a.ncomp; c++)
		off[c] = rows == 0 ? c * a.csize :
		    (c / rows) * 4 + (c % rows) * a.csize;
}


uint64_t
read_index(uint32_t type, const unsigned char *p, uint64_t i)
{
	switch (type) {
	case GL_UNSIGNED_BYTE:
		return p[i];
	case GL_UNSIGNED_SHORT: {
		uint16_t v;
		std::memcpy(&v, p + 2 * i, 2);
		return v;
	}
	default: {
		uint32_t v;
		std::memcpy(&v, p + 4 * i, 4);
		return v;
	}
	}
}

// Calls f(element, component, value) for every value of accessor a
// that has data, sparse values included (base values replaced by sparse
// ones are visited too: they are bytes of the file all the same), until
// f returns false.  Bytes quatrot cannot see (meshopt) are skipped.
template <typename F>
void
for_each_value(const LAccessor &a, F f)
{
	uint32_t off[16];
	if (a.data != nullptr) {
		component_offsets(a, false, off);
		const unsigned char *p = a.data;
		for (uint64_t e = 0; e < a.count; e++, p += a.stride)
			for (uint32_t c = 0; c < a.ncomp; c++)
				if (!f(e, c, load_value(a.ctype, p + off[c])))
					return;
	}
	if (a.scount > 0 && a.sval != nullptr && a.sidx != nullptr) {
		component_offsets(a, true, off);
		const unsigned char *p = a.sval;
		uint32_t size = a.csize * a.ncomp;
		for (uint64_t k = 0; k < a.scount; k++, p += size)
			for (uint32_t c = 0; c < a.ncomp; c++)
				if (!f(read_index(a.sidx_type, a.sidx, k), c,
				    load_value(a.ctype, p + off[c])))
					return;
	}
}

// The first of n values of type T packed at p for which bad(v) is
// nonzero, or n if none.  Whole blocks are scanned with no early exit and
// a fixed trip count, a loop the compiler vectorizes even at -O2 (3.5
// times the speed of a loop that stops at the first bad value, measured);
// only a block that has a bad value, and the tail, are searched value by
// value.  Most of an asset's bytes pass through here.
template <typename T, typename Bad>
uint64_t
first_bad_value(const unsigned char *p, uint64_t n, Bad bad)
{
	const uint64_t block = 4096;
	uint64_t start = 0;
	for (; start + block <= n; start += block) {
		const unsigned char *q = p + sizeof(T) * start;
		uint32_t any = 0;
		for (uint64_t k = 0; k < block; k++) {
			T v;
			std::memcpy(&v, q + sizeof(T) * k, sizeof(T));
			any |= bad(v);
		}
		if (any != 0)
			break;
	}
	for (uint64_t k = start; k < n; k++) {
		T v;
		std::memcpy(&v, p + sizeof(T) * k, sizeof(T));
		if (bad(v))
			return k;
	}
	return n;
}

// The first non-finite float of accessor a (FLOAT): false if none.  The
// common case, so a loop of its own: exponent bits all ones.
bool
first_nonfinite(const LAccessor &a, uint64_t *elem, uint32_t *comp)
{
	auto bad = [](uint32_t u) -> uint32_t {
		return (u & 0x7f800000u) == 0x7f800000u;
	};
	if (a.data != nullptr && a.stride == 4 * (uint64_t)a.ncomp) {
		// Packed: one run of count * components floats.
		uint64_t n = a.count * a.ncomp;
		uint64_t k = first_bad_value<uint32_t>(a.data, n, bad);
		if (k < n) {
			*elem = k / a.ncomp;
			*comp = (uint32_t)(k % a.ncomp);
			return true;
		}
	} else if (a.data != nullptr) {
		// Interleaved: the components of each element, a block of
		// elements at a time.
		const uint64_t block = 1024;
		for (uint64_t start = 0; start < a.count; start += block) {
			uint64_t end = std::min(a.count, start + block);
			uint32_t any = 0;
			for (uint64_t e = start; e < end; e++)
				for (uint32_t c = 0; c < a.ncomp; c++) {
					uint32_t u;
					std::memcpy(&u, a.data + e * a.stride +
					    4 * c, 4);
					any |= bad(u);
				}
			for (uint64_t e = start; any != 0 && e < end; e++)
				for (uint32_t c = 0; c < a.ncomp; c++) {
					uint32_t u;
					std::memcpy(&u, a.data + e * a.stride +
					    4 * c, 4);
					if (bad(u)) {
						*elem = e;
						*comp = c;
						return true;
					}
				}
		}
	}
	if (a.scount > 0 && a.sval != nullptr && a.sidx != nullptr) {
		uint64_t n = a.scount * a.ncomp;
		uint64_t k = first_bad_value<uint32_t>(a.sval, n, bad);
		if (k < n) {
			*elem = read_index(a.sidx_type, a.sidx, k / a.ncomp);
			*comp = (uint32_t)(k % a.ncomp);
			return true;
		}
	}
	return false;
}

// The first value of index accessor a that is >= vertices or the
// primitive restart value (all bits set): false if none.  Index views
// have no byteStride (checked), so the base data and the sparse values
// are both packed.
bool
check_indices(const LAccessor &a, uint64_t vertices, uint64_t *elem,
    uint64_t *value)
{
	uint64_t restart = a.ctype == GL_UNSIGNED_BYTE ? 0xff :
	    a.ctype == GL_UNSIGNED_SHORT ? 0xffff : 0xffffffff;
	// Bad: v >= limit, a limit that fits the index type (at most the
	// restart value), so that the comparison is as narrow as the data.
	uint64_t limit = std::min(vertices, restart);
	auto first_bad = [&](const unsigned char *p, uint64_t n) {
		switch (a.ctype) {
		case GL_UNSIGNED_BYTE: {
			uint8_t l = (uint8_t)limit;
			return first_bad_value<uint8_t>(p, n,
			    [l](uint8_t v) -> uint32_t { return v >= l; });
		}
		case GL_UNSIGNED_SHORT: {
			uint16_t l = (uint16_t)limit;
			return first_bad_value<uint16_t>(p, n,
			    [l](uint16_t v) -> uint32_t { return v >= l; });
		}
		default: {
			uint32_t l = (uint32_t)limit;
			return first_bad_value<uint32_t>(p, n,
			    [l](uint32_t v) -> uint32_t { return v >= l; });
		}
		}
	};
	if (a.data != nullptr) {
		uint64_t e = first_bad(a.data, a.count);
		if (e < a.count) {
			*elem = e;
			*value = read_index(a.ctype, a.data, e);
			return true;
		}
	}
	if (a.scount > 0 && a.sval != nullptr && a.sidx != nullptr) {
		uint64_t k = first_bad(a.sval, a.scount);
		if (k < a.scount) {
			*elem = read_index(a.sidx_type, a.sidx, k);
			*value = read_index(a.ctype, a.sval, k);
			return true;
		}
	}
	return false;
}

} // namespace

// One raw component of an accessor element, as a double.
double
load_value(uint32_t ctype, const unsigned char *p)
{
	switch (ctype) {
	case GL_BYTE:
		return (double)(int8_t)p[0];
	case GL_UNSIGNED_BYTE:
		return p[0];
	case GL_SHORT: {
		int16_t v;
		std::memcpy(&v, p, 2);
		return v;
	}
	case GL_UNSIGNED_SHORT: {
		uint16_t v;
		std::memcpy(&v, p, 2);
		return v;
	}
	case GL_UNSIGNED_INT: {
		uint32_t v;
		std::memcpy(&v, p, 4);
		return v;
	}
	default: {
		float v;
		std::memcpy(&v, p, 4);
		return (double)v;
	}
	}
}

qr_status
validate_structure(const json &root, bool glb, const GlbParts *parts,
    const Limits &lim, Layout *out, qr_diag *d)
{
	Structure s(root, glb, parts, lim, out, d);
	return s.run();
}

namespace {

// Each buffer with data holds at least its byteLength.
qr_status
check_buffer_sizes(const Layout &lay, qr_diag *d)
{
	for (size_t i = 0; i < lay.buffers.size(); i++) {
		const LBuffer &b = lay.buffers[i];
		if (b.source != QR_GLTF_SOURCE_NONE && (b.data == nullptr ||
		    b.data_size < b.byte_length))
			return fail_at(d, QR_ERR_PARSE, ptr_key(ptr_idx(
			    "/buffers", i), "byteLength"), "%llu bytes "
			    "declared, %llu present",
			    (unsigned long long)b.byte_length,
			    (unsigned long long)b.data_size);
	}
	return QR_OK;
}

// Where each view's and accessor's data is (sparse parts too).
void
bind_data(Layout &lay)
{
	for (LView &v : lay.views)
		v.data = v.meshopt ? nullptr : lay.buffers[v.buffer].data ==
		    nullptr ? nullptr : lay.buffers[v.buffer].data + v.offset;
	for (LAccessor &a : lay.accessors) {
		a.data = a.view >= 0 && lay.views[(size_t)a.view].data ?
		    lay.views[(size_t)a.view].data + a.offset : nullptr;
		if (a.scount > 0) {
			const LView &iv = lay.views[(size_t)a.sidx_view];
			const LView &vv = lay.views[(size_t)a.sval_view];
			a.sidx = iv.data ? iv.data + a.sidx_offset : nullptr;
			a.sval = vv.data ? vv.data + a.sval_offset : nullptr;
		}
	}
}

// Sparse indices: strictly increasing, below count.
qr_status
check_sparse_indices(const Layout &lay, qr_diag *d)
{
	for (size_t i = 0; i < lay.accessors.size(); i++) {
		const LAccessor &a = lay.accessors[i];
		if (a.scount == 0 || a.sidx == nullptr)
			continue;
		std::string ptr = ptr_key(ptr_idx("/accessors", i),
		    "sparse");
		uint64_t prev = 0;
		for (uint64_t k = 0; k < a.scount; k++) {
			uint64_t x = read_index(a.sidx_type, a.sidx, k);
			if (x >= a.count)
				return fail_at(d, QR_ERR_PARSE, ptr_key(ptr,
				    "indices"), "sparse index %llu is %llu, "
				    "past the accessor's %llu elements",
				    (unsigned long long)k,
				    (unsigned long long)x,
				    (unsigned long long)a.count);
			if (k > 0 && x <= prev)
				return fail_at(d, QR_ERR_PARSE, ptr_key(ptr,
				    "indices"), "sparse index %llu is %llu, "
				    "not above the previous one (%llu)",
				    (unsigned long long)k,
				    (unsigned long long)x,
				    (unsigned long long)prev);
			prev = x;
		}
	}
	return QR_OK;
}

// Floats: finite, in every float accessor.
qr_status
check_floats(const Layout &lay, qr_diag *d)
{
	for (size_t i = 0; i < lay.accessors.size(); i++) {
		const LAccessor &a = lay.accessors[i];
		if (a.ctype != GL_FLOAT)
			continue;
		uint64_t bad_e = 0;
		uint32_t bad_c = 0;
		if (first_nonfinite(a, &bad_e, &bad_c))
			return fail_at(d, QR_ERR_PARSE, ptr_idx("/accessors", i),
			    "element %llu, component %u is not a finite "
			    "number", (unsigned long long)bad_e, bad_c);
	}
	return QR_OK;
}

// Indices: below the vertex count, never the restart value; each
// accessor once per vertex count.
qr_status
check_index_values(const Layout &lay, qr_diag *d)
{
	std::set<std::pair<size_t, uint64_t>> checked;
	for (size_t m = 0; m < lay.meshes.size(); m++)
		for (size_t k = 0; k < lay.meshes[m].primitives.size(); k++) {
			const LPrimitive &p = lay.meshes[m].primitives[k];
			if (p.indices < 0 || p.attributes.empty())
				continue;
			const LAccessor &a = lay.accessors[(size_t)p.indices];
			uint64_t vertices =
			    lay.accessors[p.attributes[0].second].count;
			if (!checked.insert({(size_t)p.indices, vertices}).second)
				continue;
			uint64_t bad_e = 0, bad_v = 0;
			if (!check_indices(a, vertices, &bad_e, &bad_v))
				continue;
			uint64_t restart = a.ctype == GL_UNSIGNED_BYTE ? 0xff :
			    a.ctype == GL_UNSIGNED_SHORT ? 0xffff : 0xffffffff;
			return fail_at(d, QR_ERR_PARSE, ptr_key(ptr_idx(ptr_key(
			    ptr_idx("/meshes", m), "primitives"), k), "indices"),
			    "index %llu of accessor %lld is %llu, %s",
			    (unsigned long long)bad_e, (long long)p.indices,
			    (unsigned long long)bad_v, bad_v == restart ?
			    "the primitive restart value" : ("past the " +
			    std::to_string(vertices) + " vertices").c_str());
		}
	return QR_OK;
}

// Joints: below the joint count of every skin the mesh is used with.
qr_status
check_joint_values(const Layout &lay, qr_diag *d)
{
	for (size_t n = 0; n < lay.nodes.size(); n++) {
		const LNode &node = lay.nodes[n];
		if (node.skin < 0 || node.mesh < 0)
			continue;
		uint64_t joints = lay.skins[(size_t)node.skin].joints.size();
		const LMesh &mesh = lay.meshes[(size_t)node.mesh];
		for (size_t k = 0; k < mesh.primitives.size(); k++)
			for (const auto &kv : mesh.primitives[k].attributes) {
				if (kv.first.compare(0, 7, "JOINTS_") != 0)
					continue;
				const LAccessor &a = lay.accessors[kv.second];
				uint64_t bad_e = 0;
				double bad_v = 0;
				bool bad = false;
				for_each_value(a, [&](uint64_t e, uint32_t,
				    double v) {
					if (v < (double)joints)
						return true;
					bad = true;
					bad_e = e;
					bad_v = v;
					return false;
				});
				if (bad)
					return fail_at(d, QR_ERR_PARSE,
					    ptr_key(ptr_key(ptr_idx(ptr_key(
					    ptr_idx("/meshes", (size_t)node.mesh),
					    "primitives"), k), "attributes"),
					    kv.first), "element %llu of "
					    "accessor %u names joint %.0f, but "
					    "skin %lld (of node %zu) has %llu",
					    (unsigned long long)bad_e, kv.second,
					    bad_v, (long long)node.skin, n,
					    (unsigned long long)joints);
			}
	}
	return QR_OK;
}

// Inverse bind matrices: affine (last row 0, 0, 0, 1).
qr_status
check_bind_matrices(const Layout &lay, qr_diag *d)
{
	for (size_t s = 0; s < lay.skins.size(); s++) {
		if (lay.skins[s].ibm < 0)
			continue;
		const LAccessor &a = lay.accessors[(size_t)lay.skins[s].ibm];
		uint64_t bad_e = 0;
		bool bad = false;
		for_each_value(a, [&](uint64_t e, uint32_t c, double v) {
			if (c % 4 != 3 || v == (c == 15 ? 1.0 : 0.0))
				return true;
			bad = true;
			bad_e = e;
			return false;
		});
		if (bad)
			return fail_at(d, QR_ERR_PARSE, ptr_key(ptr_idx(
			    "/skins", s), "inverseBindMatrices"), "matrix "
			    "%llu of accessor %lld is not affine (last row "
			    "must be 0, 0, 0, 1)", (unsigned long long)bad_e,
			    (long long)lay.skins[s].ibm);
	}
	return QR_OK;
}

} // namespace

qr_status
validate_data(Layout &lay, qr_diag *d)
{
	qr_status st;

	if ((st = check_buffer_sizes(lay, d)) != QR_OK)
		return st;
	bind_data(lay);
	if ((st = check_sparse_indices(lay, d)) != QR_OK ||
	    (st = check_floats(lay, d)) != QR_OK ||
	    (st = check_index_values(lay, d)) != QR_OK ||
	    (st = check_joint_values(lay, d)) != QR_OK)
		return st;
	return check_bind_matrices(lay, d);
}

} // namespace qrg
