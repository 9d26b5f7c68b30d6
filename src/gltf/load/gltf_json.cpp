// Reading the asset's JSON, in two forms:
//  - json_read(), what loading uses: the text indexed once (qrj, the
//    index the editor splices into) and read through JValue by the
//    validator.  The scan is strict RFC 8259 with UTF-8 strings, as
//    nlohmann's parser is, and duplicate keys are refused in everything
//    quatrot follows: nlohmann and tinygltf silently keep the last one,
//    so which accessor a primitive means would depend on the parser.
//    Elsewhere the last value is the one read.
//  - json_parse(), only for tinygltf's cross-check: text json_read()
//    accepted, to nlohmann::ordered_json through nlohmann's SAX parser
//    (which does not recurse) and a DOM builder of our own, so that
//    members are appended in O(1) (ordered_map's own insertion searches
//    the object linearly, quadratic on a hostile object), a repeated key
//    keeps its last value, and a number beyond the range of a double
//    (1e309), which nlohmann refuses, becomes a binary value holding its
//    text.
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>
#include <unordered_set>
#include <vector>

#include "gltf_internal.hpp"

namespace qrg {

namespace {

// Top-level members whose duplicate keys are refused (with all below
// them but extras).  Everything else is not quatrot's business.
bool
walked_member(std::string_view key)
{
	static const char *const names[] = {
		"accessors", "animations", "buffers", "bufferViews",
		"meshes", "nodes", "scenes", "skins", "scene",
		"extensionsUsed", "extensionsRequired", "extensions",
	};
	for (const char *n : names)
		if (key == n)
			return true;
	return false;
}

// The null literals of a JSON text in order, each with the text of the
// number it stands for ("" for a null of the input).
using NullMarks = std::vector<std::string>;

// If text p[0, n) holds numbers beyond double range, *copy is the text
// with each replaced by null and spaces (offsets kept) and *marks says
// which nulls those are; otherwise both stay empty.
void
mark_huge_numbers(const unsigned char *p, size_t n, std::string *copy,
    NullMarks *marks)
{
	NullMarks seen;
	std::vector<std::pair<size_t, size_t>> huge;

	for (size_t i = 0; i < n;) {
		unsigned char c = p[i];

		if (c == '"') {
			for (i++; i < n && p[i] != '"'; i++)
				if (p[i] == '\\')
					i++;
			i++;
		} else if (c == 'n') {
			seen.emplace_back();
			i += 4;
		} else if (c == '-' || (c >= '0' && c <= '9')) {
			size_t j = i;

			while (j < n && (std::strchr("+-.eE", p[j]) != nullptr ||
			    (p[j] >= '0' && p[j] <= '9')))
				j++;
			if (j - i >= 4 && number_overflows(p + i, j - i)) {
				huge.emplace_back(i, j - i);
				seen.emplace_back((const char *)p + i, j - i);
			}
			i = j;
		} else {
			i++;
		}
	}
	if (huge.empty())
		return;
	copy->assign((const char *)p, n);
	for (const auto &h : huge)
		copy->replace(h.first, h.second, "null" +
		    std::string(h.second - 4, ' '));
	*marks = std::move(seen);
}

class DomBuilder {
public:
	DomBuilder(json *root, uint32_t max_depth, uint64_t base,
	    const NullMarks *marks, qr_diag *d) : root_(root),
	    max_depth_(max_depth), base_(base), marks_(marks), diag_(d) {}

	qr_status status() const { return status_; }

	// SAX interface (nlohmann::json_sax)
	bool null()
	{
		size_t k = nulls_++;

		if (k < marks_->size() && !(*marks_)[k].empty()) {
			const std::string &t = (*marks_)[k];
			return add(json::binary(std::vector<std::uint8_t>(
			    t.begin(), t.end())));
		}
		return add(json(nullptr));
	}
	bool boolean(bool v) { return add(json(v)); }
	bool number_integer(json::number_integer_t v) { return add(json(v)); }
	bool number_unsigned(json::number_unsigned_t v)
	{
		return add(json(v));
	}
	bool number_float(json::number_float_t v, const json::string_t &)
	{
		return add(json(v));
	}
	bool string(json::string_t &v) { return add(json(std::move(v))); }
	bool binary(json::binary_t &) { return refuse("binary value"); }
	bool start_object(std::size_t) { return open(json::object()); }
	bool start_array(std::size_t) { return open(json::array()); }
	bool end_object() { return close(); }
	bool end_array() { return close(); }

	bool key(json::string_t &k)
	{
		Frame &f = stack_.back();
		f.dup = !f.keys.insert(k).second;
		f.key = std::move(k);
		return true;
	}

	bool parse_error(std::size_t pos, const std::string &,
	    const json::exception &ex)
	{
		if (status_ == QR_OK) {
			// what() is "[json.exception.parse_error.101] parse
			// error at line 1, column 2: syntax error ..." or
			// "[json.exception.out_of_range.406] number overflow
			// ...": keep what follows the tag and the line and
			// column (the place is given as a byte offset).
			const char *w = ex.what();
			const char *c = std::strstr(w, "] ");
			if (c != nullptr)
				w = c + 2;
			if (std::strncmp(w, "parse error at ", 15) == 0 &&
			    (c = std::strstr(w, ": ")) != nullptr)
				w = c + 2;
			status_ = fail_off(diag_, QR_ERR_PARSE,
			    base_ + (pos > 0 ? pos - 1 : 0),
			    "invalid JSON: %s", w);
		}
		return false;
	}

private:
	struct Frame {
		json		*value;
		bool		 dup = false;	// pending key is a duplicate
		std::string	 key;		// pending key (objects)
		std::unordered_set<std::string> keys;
		std::string	 segment;	// where this sits in its parent
	};

	bool refuse(const char *what)
	{
		status_ = fail_at(diag_, QR_ERR_PARSE, pointer(nullptr),
		    "unexpected %s", what);
		return false;
	}

	// Puts v where the parser is; returns the stored value.
	json *place(json &&v)
	{
		if (stack_.empty()) {
			*root_ = std::move(v);
			return root_;
		}
		Frame &f = stack_.back();
		if (f.value->is_array()) {
			auto &a = f.value->get_ref<json::array_t &>();
			a.push_back(std::move(v));
			return &a.back();
		}
		auto &o = f.value->get_ref<json::object_t &>();
		if (f.dup) {
			// Allowed duplicate: the last value wins, in the place
			// of the first (what nlohmann's own parser does).
			for (auto &kv : o)
				if (kv.first == f.key) {
					kv.second = std::move(v);
					return &kv.second;
				}
		}
		auto &vec = static_cast<json::object_t::Container &>(o);
		vec.emplace_back(f.key, std::move(v));
		return &vec.back().second;
	}

	bool add(json &&v)
	{
		place(std::move(v));
		return true;
	}

	bool open(json &&v)
	{
		if (stack_.size() >= max_depth_) {
			status_ = fail_limit(diag_, QR_LIMIT_JSON_DEPTH,
			    max_depth_, pointer(nullptr), "JSON nested more "
			    "deeply");
			return false;
		}
		std::string segment;
		if (!stack_.empty()) {
			Frame &f = stack_.back();
			segment = f.value->is_array() ?
			    std::to_string(f.value->size()) : f.key;
		}
		json *p = place(std::move(v));
		stack_.push_back(Frame{p, false, std::string(), {},
		    std::move(segment)});
		return true;
	}

	bool close()
	{
		stack_.pop_back();
		return true;
	}

	// JSON pointer of the current place, plus key k if not NULL.
	std::string pointer(const std::string *k) const
	{
		std::string p;
		for (size_t i = 1; i < stack_.size(); i++)
			p = ptr_key(p, stack_[i].segment);
		if (k != nullptr)
			p = ptr_key(p, *k);
		return p.empty() ? std::string("/") : p;
	}

	json			*root_;
	uint32_t		 max_depth_;
	uint64_t		 base_;
	const NullMarks		*marks_;
	size_t			 nulls_ = 0;
	qr_diag		*diag_;
	std::vector<Frame>	 stack_;
	qr_status		 status_ = QR_OK;
};

// A place in the walk for duplicate keys: member or element i of a
// container, below the place up (NULL at the root).
struct Place {
	const Place		*up;
	const qrj::Value	*container;
	size_t			 i;
};

// The JSON pointer of place at (NULL: the root) in doc.
std::string
pointer_of(const qrj::Document &doc, const Place *at)
{
	if (at == nullptr)
		return std::string();
	std::string up = pointer_of(doc, at->up);
	return at->container->kind == qrj::Kind::Object ?
	    ptr_key(up, doc.key(*at->container, at->i)) : ptr_idx(up, at->i);
}

// Refuses the first key of object v that an earlier member of v has
// (keys compared decoded).
qr_status
unique_keys(const qrj::Document &doc, const qrj::Value &v, const Place *at,
    qr_diag *d)
{
	std::vector<std::string> decoded;	// keys written with escapes
	std::vector<std::string_view> keys(v.count);
	std::unordered_set<std::string_view> seen;

	for (size_t m = 0; m < v.count; m++) {
		bool escaped;
		std::string_view raw = doc.raw_key(v, m, &escaped);

		if (escaped) {
			// Room for every key at once: the views must not move.
			if (decoded.empty())
				decoded.reserve(v.count);
			decoded.push_back(doc.key(v, m));
			raw = decoded.back();
		}
		keys[m] = raw;
		bool again = false;

		if (v.count <= 8) {
			for (size_t k = 0; k < m && !again; k++)
				again = keys[k] == raw;
		} else {
			again = !seen.insert(raw).second;
		}
		if (again) {
			Place here{at, &v, m};
			std::string key(raw);
			return fail_at(d, QR_ERR_PARSE, pointer_of(doc, &here),
			    "duplicate key \"%s\" (which one is meant is "
			    "ambiguous)", key.c_str());
		}
	}
	return QR_OK;
}

// Refuses duplicate keys in v (at place at) and below it, but not below
// a member extras.
qr_status
no_duplicate_keys(const qrj::Document &doc, const qrj::Value &v,
    const Place *at, qr_diag *d)
{
	qr_status st;

	if (v.kind == qrj::Kind::Object &&
	    (st = unique_keys(doc, v, at, d)) != QR_OK)
		return st;
	if (v.kind != qrj::Kind::Object && v.kind != qrj::Kind::Array)
		return QR_OK;
	for (size_t i = 0; i < v.count; i++) {
		const qrj::Value &c = doc.value(doc.child(v, i));
		if (c.kind != qrj::Kind::Object && c.kind != qrj::Kind::Array)
			continue;
		if (v.kind == qrj::Kind::Object && (doc.key_is(v, i,
		    "extras") || (at == nullptr &&
		    !walked_member(doc.key(v, i)))))
			continue;
		Place here{at, &v, i};
		if ((st = no_duplicate_keys(doc, c, &here, d)) != QR_OK)
			return st;
	}
	return QR_OK;
}

// Whether token t, digits with an optional minus sign, fits in uint64
// (*u) or, negative, in int64 (*i).
bool
integer_value(std::string_view t, uint64_t *u, int64_t *i)
{
	bool minus = t[0] == '-';
	std::string_view digits = t.substr(minus ? 1 : 0);
	uint64_t v = 0;
	auto r = std::from_chars(digits.data(), digits.data() + digits.size(),
	    v);

	if (r.ec != std::errc() || r.ptr != digits.data() + digits.size())
		return false;
	if (!minus) {
		*u = v;
		return true;
	}
	if (v > (uint64_t)INT64_MAX + 1)
		return false;
	*i = v == (uint64_t)INT64_MAX + 1 ? INT64_MIN : -(int64_t)v;
	return true;
}

// The double nearest number token t, as strtod gives it (from_chars
// refuses what overflows or underflows, strtod rounds it).
double
float_value(std::string_view t)
{
	double v = 0;
	auto r = std::from_chars(t.data(), t.data() + t.size(), v);

	if (r.ec == std::errc())
		return v;
	std::string z(t);
	return std::strtod(z.c_str(), nullptr);
}

} // namespace

bool
number_overflows(const unsigned char *p, size_t n)
{
	// Without an exponent that takes more than 308 digits.
	if (n <= 308 && std::memchr(p, 'e', n) == nullptr &&
	    std::memchr(p, 'E', n) == nullptr)
		return false;
	return std::isinf(float_value(std::string_view((const char *)p, n)));
}

qr_status
json_parse(const unsigned char *p, size_t n, uint64_t base,
    uint32_t max_depth, json *out, qr_diag *d)
{
	std::string copy;
	NullMarks marks;

	mark_huge_numbers(p, n, &copy, &marks);
	if (!copy.empty())
		p = (const unsigned char *)copy.data();
	DomBuilder b(out, max_depth, base, &marks, d);
	bool ok = json::sax_parse(p, p + n, &b, json::input_format_t::json,
	    true, false);

	if (b.status() != QR_OK)
		return b.status();
	if (!ok)
		return fail_off(d, QR_ERR_PARSE, base, "invalid JSON");
	return QR_OK;
}

qr_status
json_read(const unsigned char *p, size_t n, uint64_t base,
    uint32_t max_depth, qrj::Document *out, qr_diag *d)
{
	std::string error;
	size_t offset = 0;

	if (!out->scan(std::string_view((const char *)p, n), max_depth, &error,
	    &offset))
		return fail_off(d, QR_ERR_PARSE, base + offset, "invalid JSON: "
		    "%s", error.c_str());
	return no_duplicate_keys(*out, out->root(), nullptr, d);
}

char
JValue::number_class(uint64_t *u, int64_t *i) const
{
	if (!kind_is(qrj::Kind::Number))
		return 0;
	std::string_view t = text();
	if (t.find_first_of(".eE") == std::string_view::npos &&
	    integer_value(t, u, i))
		return t[0] == '-' ? 'i' : 'u';
	return std::isinf(float_value(t)) ? 'h' : 'f';
}

bool
JValue::is_number() const
{
	uint64_t u;
	int64_t i;
	char c = number_class(&u, &i);
	return c != 0 && c != 'h';
}

bool
JValue::is_number_integer() const
{
	uint64_t u;
	int64_t i;
	char c = number_class(&u, &i);
	return c == 'u' || c == 'i';
}

bool
JValue::is_number_unsigned() const
{
	uint64_t u;
	int64_t i;
	return number_class(&u, &i) == 'u';
}

bool
JValue::is_huge() const
{
	uint64_t u;
	int64_t i;
	return number_class(&u, &i) == 'h';
}

size_t
JValue::size() const
{
	if (is_object() || is_array())
		return v_->count;
	return is_null() ? 0 : 1;
}

JValue
JValue::member(const char *key) const
{
	if (!is_object())
		return nullptr;
	for (size_t m = v_->count; m-- > 0;)
		if (doc_->key_is(*v_, m, key))
			return (*this)[m];
	return nullptr;
}

template <>
bool
JValue::get<bool>() const
{
	return literal('t');
}

template <typename T>
T
JValue::number_as() const
{
	uint64_t u = 0;
	int64_t i = 0;
	switch (number_class(&u, &i)) {
	case 'u': return (T)u;
	case 'i': return (T)i;
	default: break;
	}
	double f = float_value(text());
	if (std::is_floating_point<T>::value)
		return (T)f;
	// An integer type's range, [min, max + 1), is exact in a double.
	double lo = (double)std::numeric_limits<T>::min();
	double hi = 2.0 * (double)(std::numeric_limits<T>::max() / 2 + 1);
	return f >= lo && f < hi ? (T)f : 0;
}

template <>
uint64_t
JValue::get<uint64_t>() const
{
	return number_as<uint64_t>();
}

template <>
int64_t
JValue::get<int64_t>() const
{
	return number_as<int64_t>();
}

template <>
double
JValue::get<double>() const
{
	return number_as<double>();
}

template <>
std::string
JValue::get<std::string>() const
{
	return doc_->decoded(*v_);
}

} // namespace qrg
