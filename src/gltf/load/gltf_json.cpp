// JSON text to nlohmann::ordered_json, through nlohmann's SAX parser
// (which does not recurse) and a DOM builder of our own, so that:
//  - duplicate keys are refused in everything quatrot follows (nlohmann
//    and tinygltf silently keep the last one; which accessor a primitive
//    means would then depend on the parser), and elsewhere keep the
//    last value as nlohmann does;
//  - members are appended in O(1) (ordered_map's own insertion searches
//    the object linearly, quadratic on a hostile object);
//  - nesting is bounded again, whatever the prescan saw;
//  - a number beyond the range of a double (1e309), which nlohmann
//    refuses, is kept as a binary value holding its text: what quatrot
//    does not read passes through (the output is the original text, see
//    json_splice.hpp), and what it reads is refused where it is read.
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <unordered_set>
#include <vector>

#include "gltf_internal.hpp"

namespace qrg {

namespace {

// Top-level members whose duplicate keys are refused (with all below
// them but extras).  Everything else is not quatrot's business.
bool
walked_member(const std::string &key)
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
		if (f.dup && f.check) {
			status_ = fail_at(diag_, QR_ERR_PARSE,
			    pointer(&k), "duplicate key \"%s\" (which one is "
			    "meant is ambiguous)", k.c_str());
			return false;
		}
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
		bool		 check;		// refuse duplicate keys here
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
		bool check = true;
		std::string segment;
		if (!stack_.empty()) {
			Frame &f = stack_.back();
			check = f.check;
			if (f.value->is_array()) {
				segment = std::to_string(f.value->size());
			} else {
				segment = f.key;
				if (f.key == "extras")
					check = false;
				if (stack_.size() == 1 && !walked_member(f.key))
					check = false;
			}
		}
		json *p = place(std::move(v));
		stack_.push_back(Frame{p, check, false, std::string(), {},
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

} // namespace

bool
number_overflows(const unsigned char *p, size_t n)
{
	// Without an exponent that takes more than 308 digits.
	if (n <= 308 && std::memchr(p, 'e', n) == nullptr &&
	    std::memchr(p, 'E', n) == nullptr)
		return false;
	std::string t((const char *)p, n);
	return std::isinf(std::strtod(t.c_str(), nullptr));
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

} // namespace qrg
