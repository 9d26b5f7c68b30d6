// The structural pass's groundwork (class Structure is declared in
// gltf_validate.hpp): its diagnostics, the typed members through which
// every section reads the JSON, and the records of what each bufferView
// and accessor serves; beside them format_text() for messages, and
// extension_known(), the extensions quatrot knows.
#include <cmath>
#include <cstdio>
#include <set>

#include "gltf_validate.hpp"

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

namespace validation {

namespace {

// The message for a number beyond double range that quatrot must read.
std::string
huge_number(JValue v)
{
	std::string t(v.text());

	if (t.size() > 40)
		t = t.substr(0, 37) + "...";
	return t + " is beyond the range of a double";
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

} // namespace

std::string
format_text(const LAccessor &a)
{
	return "{" + a.type + ", " + ctype_name(a.ctype) +
	    (a.normalized ? " normalized}" : "}");
}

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

JValue
Structure::member(JValue o, const char *key)
{
	return o.member(key);
}

// A top-level array: absent is fine; present, it must be an array of
// objects and, for what quatrot walks, not empty.
bool
Structure::top_array(const char *name, JValue *out, bool walked)
{
	*out = nullptr;
	JValue a = member(root_, name);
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
Structure::common(JValue o, const std::string &ptr)
{
	JValue v = member(o, "name");
	if (v != nullptr && !v->is_string())
		return err(ptr_key(ptr, "name"), "must be a string");
	v = member(o, "extensions");
	if (v != nullptr && !v->is_object())
		return err(ptr_key(ptr, "extensions"), "must be an object");
	return true;
}

bool
Structure::get_uint(JValue o, const std::string &ptr, const char *key,
    bool required, uint64_t min, uint64_t max, uint64_t *out, bool *present)
{
	JValue v = member(o, key);
	// The place, spelt out only for a message.
	auto p = [&] { return ptr_key(ptr, key); };
	if (present != nullptr)
		*present = v != nullptr;
	if (v == nullptr) {
		if (required)
			return err(p(), "missing (required)");
		return true;
	}
	uint64_t x;
	if (v->is_number_unsigned()) {
		x = v->get<uint64_t>();
	} else if (v->is_number_integer()) {
		return err(p(), "must not be negative (%lld)",
		    (long long)v->get<int64_t>());
	} else {
		return err(p(), "%s", v->is_huge() ? huge_number(*v).c_str() :
		    "must be an integer");
	}
	if (x < min || x > max)
		return err(p(), "%llu is out of range (%llu to %llu)",
		    (unsigned long long)x, (unsigned long long)min,
		    (unsigned long long)max);
	*out = x;
	return true;
}

// Whether v is an index below size (*out), as index_value() accepts
// without a message.
bool
Structure::index_fits(JValue v, size_t size, uint32_t *out)
{
	if (!v.is_number_unsigned() || v.get<uint64_t>() >= (uint64_t)size)
		return false;
	*out = (uint32_t)v.get<uint64_t>();
	return true;
}

bool
Structure::index_value(JValue v, const std::string &ptr, size_t size,
    const char *what, uint32_t *out)
{
	if (v.is_number_integer() && !v.is_number_unsigned())
		return err(ptr, "must not be negative");
	if (!v.is_number_unsigned())
		return err(ptr, "%s", v.is_huge() ? huge_number(v).c_str() :
		    "must be an integer index");
	uint64_t x = v.get<uint64_t>();
	if (x >= (uint64_t)size)
		return err(ptr, "%s %llu does not exist (the asset has %zu)",
		    what, (unsigned long long)x, size);
	*out = (uint32_t)x;
	return true;
}

bool
Structure::get_index(JValue o, const std::string &ptr, const char *key,
    bool required, size_t size, const char *what, int64_t *out)
{
	JValue v = member(o, key);
	// The place, spelt out only for a message.
	auto p = [&] { return ptr_key(ptr, key); };
	*out = -1;
	if (v == nullptr) {
		if (required)
			return err(p(), "missing (required)");
		return true;
	}
	uint32_t x;
	if (!index_fits(*v, size, &x) && !index_value(*v, p(), size, what, &x))
		return false;
	*out = x;
	return true;
}

bool
Structure::get_index_list(JValue o, const std::string &ptr,
    const char *key, bool required, size_t size, const char *what,
    std::vector<uint32_t> *out, bool *present)
{
	JValue v = member(o, key);
	// The place, spelt out only for a message.
	auto p = [&] { return ptr_key(ptr, key); };
	out->clear();
	if (present != nullptr)
		*present = v != nullptr;
	if (v == nullptr) {
		if (required)
			return err(p(), "missing (required)");
		return true;
	}
	if (!v->is_array())
		return err(p(), "must be an array");
	if (v->empty())
		return err(p(), "empty array (omit it instead)");
	std::set<uint32_t> seen;
	for (size_t i = 0; i < v->size(); i++) {
		uint32_t x;
		if (!index_fits((*v)[i], size, &x) && !index_value((*v)[i],
		    ptr_idx(p(), i), size, what, &x))
			return false;
		if (!seen.insert(x).second)
			return err(ptr_idx(p(), i), "%s %u listed twice", what, x);
		out->push_back(x);
	}
	return true;
}

bool
Structure::get_bool(JValue o, const std::string &ptr, const char *key,
    bool *out)
{
	JValue v = member(o, key);
	if (v == nullptr)
		return true;
	if (!v->is_boolean())
		return err(ptr_key(ptr, key), "must be true or false");
	*out = v->get<bool>();
	return true;
}

bool
Structure::get_string(JValue o, const std::string &ptr, const char *key,
    bool required, std::string *out, bool *present)
{
	JValue v = member(o, key);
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
Structure::get_numbers(JValue o, const std::string &ptr,
    const char *key, size_t len, std::vector<double> *out, bool *present)
{
	JValue v = member(o, key);
	// The place, spelt out only for a message.
	auto p = [&] { return ptr_key(ptr, key); };
	out->clear();
	if (present != nullptr)
		*present = v != nullptr;
	if (v == nullptr)
		return true;
	if (!v->is_array())
		return err(p(), "must be an array of numbers");
	if (len != 0 && v->size() != len)
		return err(p(), "must have %zu elements, not %zu", len,
		    v->size());
	if (len == 0 && v->empty())
		return err(p(), "empty array (omit it instead)");
	for (size_t i = 0; i < v->size(); i++) {
		JValue e = (*v)[i];
		if (!e.is_number())
			return err(ptr_idx(p(), i), "%s", e.is_huge() ?
			    huge_number(e).c_str() : "must be a number");
		double x = e.get<double>();
		if (!std::isfinite(x))
			return err(ptr_idx(p(), i), "not a finite number");
		out->push_back(x);
	}
	return true;
}

bool
Structure::get_object(JValue o, const std::string &ptr, const char *key,
    bool required, JValue *out)
{
	JValue v = member(o, key);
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

} // namespace validation

} // namespace qrg
