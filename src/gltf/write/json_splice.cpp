// Editing a JSON text in place; see json_splice.hpp.
#include <algorithm>
#include <cstdint>
#include <cstdio>

#include "json_splice.hpp"

namespace qrj {

namespace {

bool
is_digit(char c)
{
	return c >= '0' && c <= '9';
}

int
hex_value(char c)
{
	if (c >= '0' && c <= '9')
		return c - '0';
	if (c >= 'a' && c <= 'f')
		return c - 'a' + 10;
	if (c >= 'A' && c <= 'F')
		return c - 'A' + 10;
	return -1;
}

void
append_utf8(std::string *out, uint32_t cp)
{
	if (cp < 0x80) {
		out->push_back((char)cp);
	} else if (cp < 0x800) {
		out->push_back((char)(0xc0 | (cp >> 6)));
		out->push_back((char)(0x80 | (cp & 0x3f)));
	} else if (cp < 0x10000) {
		out->push_back((char)(0xe0 | (cp >> 12)));
		out->push_back((char)(0x80 | ((cp >> 6) & 0x3f)));
		out->push_back((char)(0x80 | (cp & 0x3f)));
	} else {
		out->push_back((char)(0xf0 | (cp >> 18)));
		out->push_back((char)(0x80 | ((cp >> 12) & 0x3f)));
		out->push_back((char)(0x80 | ((cp >> 6) & 0x3f)));
		out->push_back((char)(0x80 | (cp & 0x3f)));
	}
}

// Decodes one RFC 6901 reference token: ~1 is '/', ~0 is '~'.
bool
unescape_token(std::string_view token, std::string *out)
{
	out->clear();
	for (size_t i = 0; i < token.size(); i++) {
		if (token[i] != '~') {
			out->push_back(token[i]);
			continue;
		}
		if (i + 1 == token.size() || (token[i + 1] != '0' &&
		    token[i + 1] != '1'))
			return false;
		out->push_back(token[++i] == '0' ? '~' : '/');
	}
	return true;
}

// The length of the UTF-8 sequence (RFC 3629: no overlong form, no
// surrogate, nothing above U+10FFFF) that starts at text[p], a byte of
// 0x80 or more; 0 where there is none.
size_t
utf8_length(std::string_view text, size_t p)
{
	unsigned char c = (unsigned char)text[p];
	size_t n;
	unsigned char lo = 0x80, hi = 0xbf;	// the second byte's range

	if (c >= 0xc2 && c <= 0xdf)
		n = 2;
	else if (c >= 0xe0 && c <= 0xef)
		n = 3;
	else if (c >= 0xf0 && c <= 0xf4)
		n = 4;
	else
		return 0;
	if (c == 0xe0)
		lo = 0xa0;
	else if (c == 0xed)
		hi = 0x9f;
	else if (c == 0xf0)
		lo = 0x90;
	else if (c == 0xf4)
		hi = 0x8f;
	if (text.size() - p < n)
		return 0;
	for (size_t k = 1; k < n; k++) {
		unsigned char b = (unsigned char)text[p + k];

		if (b < (k == 1 ? lo : 0x80) || b > (k == 1 ? hi : 0xbf))
			return 0;
	}
	return n;
}

// Reads the JSON string whose opening quote is at text[*pos], leaving
// *pos one past its closing quote and, where decoded is not NULL,
// appending its decoded bytes there; on a fault returns what is wrong
// with *pos where it was met.
const char *
read_string(std::string_view text, size_t *pos, std::string *decoded)
{
	size_t p = *pos + 1;	// past the opening quote
	const char *fault = "unterminated string";

	while (p < text.size()) {
		unsigned char c = (unsigned char)text[p];

		if (c == '"') {
			*pos = p + 1;
			return nullptr;
		}
		if (c < 0x20) {
			fault = "control character in a string";
			break;
		}
		if (c >= 0x80) {
			size_t n = utf8_length(text, p);

			if (n == 0) {
				fault = "ill-formed UTF-8 in a string";
				break;
			}
			if (decoded != nullptr)
				decoded->append(text.substr(p, n));
			p += n;
			continue;
		}
		if (c != '\\') {
			if (decoded != nullptr)
				decoded->push_back((char)c);
			p++;
			continue;
		}
		if (p + 1 >= text.size())
			break;
		char e = text[p + 1];
		static const char simple[] = "\"\\/bfnrt";
		static const char meaning[] = "\"\\/\b\f\n\r\t";
		const char *s = std::char_traits<char>::find(simple, 8, e);

		if (s != nullptr) {
			if (decoded != nullptr)
				decoded->push_back(meaning[s - simple]);
			p += 2;
			continue;
		}
		if (e != 'u') {
			fault = "bad escape in a string";
			break;
		}
		uint32_t cp = 0;
		int k;

		for (k = 0; k < 4; k++) {
			int h = p + 2 + (size_t)k < text.size() ?
			    hex_value(text[p + 2 + k]) : -1;

			if (h < 0)
				break;
			cp = cp * 16 + (uint32_t)h;
		}
		if (k < 4) {
			fault = "bad \\u escape in a string";
			break;
		}
		// A high surrogate joins the low one that must follow it; a
		// surrogate alone is no character.
		if (cp >= 0xdc00 && cp < 0xe000) {
			fault = "\\u escape of a lone low surrogate in a string";
			break;
		}
		if (cp >= 0xd800 && cp < 0xdc00) {
			uint32_t lo = 0;

			for (k = 0; k < 4 && p + 12 <= text.size() &&
			    text[p + 6] == '\\' && text[p + 7] == 'u'; k++) {
				int h = hex_value(text[p + 8 + k]);

				if (h < 0)
					break;
				lo = lo * 16 + (uint32_t)h;
			}
			if (k < 4 || lo < 0xdc00 || lo >= 0xe000) {
				fault = "\\u escape of a high surrogate without "
				    "its low one in a string";
				break;
			}
			cp = 0x10000 + ((cp - 0xd800) << 10) + (lo - 0xdc00);
			p += 6;
		}
		p += 6;
		if (decoded != nullptr)
			append_utf8(decoded, cp);
	}
	*pos = p;
	return fault;
}

} // namespace

bool
Document::refuse(const char *what)
{
	if (error_ != nullptr)
		*error_ = what;
	return false;
}

bool
Document::refuse_here(const char *what)
{
	char at[32];
	unsigned char c = pos_ < text_.size() ? (unsigned char)text_[pos_] : 0;

	if (pos_ >= text_.size())
		snprintf(at, sizeof(at), "the end of the text");
	else if (c > 0x20 && c < 0x7f)
		snprintf(at, sizeof(at), "'%c'", (char)c);
	else
		snprintf(at, sizeof(at), "byte 0x%02x", (unsigned)c);
	return refuse((std::string(what) + ", found " + at).c_str());
}

void
Document::skip_space()
{
	while (pos_ < text_.size() && (text_[pos_] == ' ' ||
	    text_[pos_] == '\t' || text_[pos_] == '\n' || text_[pos_] == '\r'))
		pos_++;
}

bool
Document::scan_string(std::string *decoded)
{
	const char *fault = read_string(text_, &pos_, decoded);

	return fault == nullptr || refuse(fault);
}

bool
Document::scan_number()
{
	size_t start = pos_;

	if (pos_ < text_.size() && text_[pos_] == '-')
		pos_++;
	if (pos_ < text_.size() && text_[pos_] == '0') {
		pos_++;
	} else if (pos_ < text_.size() && is_digit(text_[pos_])) {
		while (pos_ < text_.size() && is_digit(text_[pos_]))
			pos_++;
	} else {
		return refuse("bad number");
	}
	if (pos_ < text_.size() && text_[pos_] == '.') {
		pos_++;
		if (pos_ >= text_.size() || !is_digit(text_[pos_]))
			return refuse("bad number");
		while (pos_ < text_.size() && is_digit(text_[pos_]))
			pos_++;
	}
	if (pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
		pos_++;
		if (pos_ < text_.size() && (text_[pos_] == '+' ||
		    text_[pos_] == '-'))
			pos_++;
		if (pos_ >= text_.size() || !is_digit(text_[pos_]))
			return refuse("bad number");
		while (pos_ < text_.size() && is_digit(text_[pos_]))
			pos_++;
	}
	return pos_ > start;
}

// Scans the members or elements of the container value index, whose
// opening bracket is at pos_, and lists them together in the index.
bool
Document::scan_container(size_t index, size_t depth)
{
	Index &ix = *index_;
	bool object = ix.values[index].kind == Kind::Object;
	char close = object ? '}' : ']';
	size_t mark = open_children_.size();

	if (depth >= max_depth_)
		return refuse("JSON nested too deeply");
	pos_++;
	skip_space();
	if (pos_ < text_.size() && text_[pos_] == close) {
		pos_++;
	} else {
		for (;;) {
			skip_space();
			size_t key_at = pos_;

			if (object) {
				if (pos_ >= text_.size() || text_[pos_] != '"')
					return refuse_here("expected a member "
					    "name");
				if (!scan_string(nullptr))
					return false;
				skip_space();
				if (pos_ >= text_.size() || text_[pos_] != ':')
					return refuse_here("expected ':'");
				pos_++;
			}
			size_t child = ix.values.size();

			if (!scan_value(depth + 1))
				return false;
			if (on_number_ != nullptr) {
				ix.values.resize(child);	// checked, not kept
			} else {
				open_children_.push_back((uint32_t)child);
				open_keys_.push_back((uint32_t)key_at);
			}
			skip_space();
			if (pos_ < text_.size() && text_[pos_] == ',') {
				pos_++;
				continue;
			}
			if (pos_ < text_.size() && text_[pos_] == close) {
				pos_++;
				break;
			}
			return refuse_here(object ? "expected ',' or '}'" :
			    "expected ',' or ']'");
		}
	}
	size_t n = open_children_.size() - mark;

	// Fewer values than bytes: both fit in 32 bits.
	ix.values[index].first = (uint32_t)ix.children.size();
	ix.values[index].count = (uint32_t)n;
	ix.children.insert(ix.children.end(), open_children_.begin() +
	    (std::ptrdiff_t)mark, open_children_.end());
	ix.key_at.insert(ix.key_at.end(), open_keys_.begin() +
	    (std::ptrdiff_t)mark, open_keys_.end());
	open_children_.resize(mark);
	open_keys_.resize(mark);
	return true;
}

bool
Document::scan_value(size_t depth)
{
	std::vector<Value> &values = index_->values;
	size_t index = values.size();

	skip_space();
	if (pos_ >= text_.size())
		return refuse("unexpected end of JSON");
	values.push_back(Value{(uint32_t)pos_, (uint32_t)pos_, 0, 0,
	    Kind::Literal});
	char c = text_[pos_];

	if (c == '{' || c == '[') {
		values[index].kind = c == '{' ? Kind::Object : Kind::Array;
		if (!scan_container(index, depth))
			return false;
	} else if (c == '"') {
		values[index].kind = Kind::String;
		if (!scan_string(nullptr))
			return false;
	} else if (c == '-' || is_digit(c)) {
		values[index].kind = Kind::Number;
		if (!scan_number())
			return false;
		if (on_number_ != nullptr)
			(*on_number_)(text_.substr(values[index].begin,
			    pos_ - values[index].begin));
	} else {
		static const char *const words[] = { "true", "false", "null" };
		bool found = false;

		for (const char *w : words) {
			std::string_view word(w);

			if (text_.substr(pos_, word.size()) == word) {
				pos_ += word.size();
				found = true;
				break;
			}
		}
		if (!found)
			return refuse_here("expected a value");
	}
	values[index].end = (uint32_t)pos_;
	return true;
}

bool
Document::scan(std::string_view text, size_t max_depth, std::string *error,
    size_t *offset)
{
	text_ = text;
	pos_ = 0;
	max_depth_ = max_depth;
	error_ = error;
	index_ = std::make_shared<Index>();
	if (text.size() > UINT32_MAX) {
		*offset = 0;
		return refuse("more than 4 GiB - 1 bytes of JSON");
	}
	// A value takes some bytes of text: room for a value per 8 is
	// seldom outgrown, and what is not used is never touched.  check()
	// keeps nothing.
	if (on_number_ == nullptr) {
		index_->values.reserve(text.size() / 8 + 1);
		index_->children.reserve(text.size() / 8 + 1);
		index_->key_at.reserve(text.size() / 8 + 1);
	}
	open_children_.clear();
	open_keys_.clear();
	edits_.clear();
	added_.clear();
	removed_.clear();
	if (!scan_value(0)) {
		*offset = pos_;
		index_->values.clear();
		return false;
	}
	skip_space();
	if (pos_ != text_.size()) {
		*offset = pos_;
		index_->values.clear();
		return refuse_here("text after the JSON value");
	}
	open_children_ = std::vector<uint32_t>();
	open_keys_ = std::vector<uint32_t>();
	return true;
}

bool
Document::check(std::string_view text, size_t max_depth, std::string *error,
    size_t *offset, const std::function<void(std::string_view)> &on_number)
{
	on_number_ = &on_number;
	bool ok = scan(text, max_depth, error, offset);
	on_number_ = nullptr;
	index_->values.clear();
	return ok;
}

std::string_view
Document::raw_key(const Value &v, size_t i, bool *escaped) const
{
	size_t from = key_begin(v, i) + 1, to = from;
	bool any = false;

	while (text_[to] != '"') {
		any |= text_[to] == '\\';
		to += text_[to] == '\\' ? 2 : 1;
	}
	if (escaped != nullptr)
		*escaped = any;
	return text_.substr(from, to - from);
}

std::string
Document::key(const Value &v, size_t i) const
{
	std::string out;
	size_t at = key_begin(v, i);

	read_string(text_, &at, &out);
	return out;
}

std::string
Document::decoded(const Value &v) const
{
	std::string out;
	size_t at = v.begin;

	read_string(text_, &at, &out);
	return out;
}

bool
Document::key_is(const Value &v, size_t i, std::string_view key) const
{
	size_t at = key_begin(v, i) + 1;

	// The written key, while it holds no escape, is the decoded one.
	for (size_t k = 0;; k++, at++) {
		char c = text_[at];

		if (c == '\\')
			return this->key(v, i) == key;
		if (c == '"')
			return k == key.size();
		if (k == key.size() || c != key[k])
			return false;
	}
}

const Value *
Document::member(const Value &object, std::string_view key) const
{
	if (object.kind != Kind::Object)
		return nullptr;
	for (size_t m = 0; m < object.count; m++)
		if (key_is(object, m, key))
			return &index_->values[child(object, m)];
	return nullptr;
}

const Value *
Document::at(std::string_view pointer) const
{
	const Value *v = &index_->values[0];
	std::string token;

	if (pointer.empty())
		return v;
	if (pointer[0] != '/')
		return nullptr;
	while (!pointer.empty()) {
		size_t next = pointer.find('/', 1);
		std::string_view raw = pointer.substr(1, next == std::string_view::npos ?
		    std::string_view::npos : next - 1);

		if (!unescape_token(raw, &token))
			return nullptr;
		if (v->kind == Kind::Object) {
			v = member(*v, token);
		} else if (v->kind == Kind::Array) {
			size_t i = 0;

			if (token.empty() || (token.size() > 1 && token[0] == '0'))
				return nullptr;
			for (char c : token) {
				if (!is_digit(c) || i > SIZE_MAX / 10)
					return nullptr;
				i = i * 10 + (size_t)(c - '0');
			}
			if (i >= v->count)
				return nullptr;
			v = &index_->values[child(*v, i)];
		} else {
			return nullptr;
		}
		if (v == nullptr)
			return nullptr;
		pointer = next == std::string_view::npos ? std::string_view() :
		    pointer.substr(next);
	}
	return v;
}

void
Document::replace(const Value &v, std::string text)
{
	edits_.push_back(Edit{v.begin, v.end - v.begin, std::move(text),
	    edits_.size()});
}

void
Document::append(const Value &array, std::string text)
{
	size_t at = array.count == 0 ? array.end - 1 :
	    index_->values[child(array, array.count - 1)].end;
	size_t &count = added_[array.begin];

	if (array.count > 0 || count > 0)
		text.insert(0, ",");
	count++;
	edits_.push_back(Edit{at, 0, std::move(text), edits_.size()});
}

void
Document::add_member(const Value &object, std::string_view key,
    std::string text)
{
	size_t at = object.count == 0 ? object.end - 1 :
	    index_->values[child(object, object.count - 1)].end;
	size_t &count = added_[object.begin];
	std::string member = quote(key) + ":" + text;

	if (object.count > 0 || count > 0)
		member.insert(0, ",");
	count++;
	edits_.push_back(Edit{at, 0, std::move(member), edits_.size(),
	    (size_t)(&object - index_->values.data())});
}

void
Document::remove_member(const Value &object, std::string_view key)
{
	size_t index = (size_t)(&object - index_->values.data());

	for (size_t m = 0; m < object.count; m++)
		if (key_is(object, m, key))
			removed_.emplace(index, m);
}

bool
Document::removed(size_t object, size_t member) const
{
	return removed_.count({object, member}) > 0;
}

std::string
Document::apply() const
{
	std::vector<const Edit *> order;
	std::string out;
	size_t from = 0;

	std::vector<Edit> removals;

	// A removed member takes the comma before it when a kept member
	// precedes it; otherwise (all before it removed too) the text up to
	// the next member's key.  The ranges never overlap.
	for (const auto &r : removed_) {
		const Value &obj = index_->values[r.first];
		size_t m = r.second, n = obj.count;
		bool kept_before = false;

		for (size_t k = 0; k < m; k++)
			kept_before |= !removed(r.first, k);
		size_t start = kept_before ?
		    index_->values[child(obj, m - 1)].end : key_begin(obj, m);
		size_t to = kept_before || m + 1 == n ?
		    index_->values[child(obj, m)].end : key_begin(obj, m + 1);

		removals.push_back(Edit{start, to - start, "", 0});
	}
	for (const Edit &e : removals)
		order.push_back(&e);
	std::vector<Edit> first_added;
	// Per object: how many of its members go, and its first addition.
	std::unordered_map<size_t, size_t> gone, first_addition;

	for (const auto &r : removed_)
		gone[r.first]++;
	for (const Edit &e : edits_)
		if (e.object != SIZE_MAX) {
			auto it = first_addition.emplace(e.object, e.order).first;
			it->second = std::min(it->second, e.order);
		}
	// An object that lost every member takes its first addition without
	// the comma.
	for (const Edit &e : edits_) {
		bool emptied = e.object != SIZE_MAX &&
		    index_->values[e.object].count > 0 &&
		    gone[e.object] == index_->values[e.object].count &&
		    first_addition[e.object] == e.order;

		if (emptied)
			first_added.push_back(Edit{e.at, e.length,
			    e.text.substr(1), e.order, e.object});
		else
			order.push_back(&e);
	}
	for (const Edit &e : first_added)
		order.push_back(&e);
	std::sort(order.begin(), order.end(), [](const Edit *a, const Edit *b) {
		return a->at != b->at ? a->at < b->at : a->order < b->order;
	});
	out.reserve(text_.size());
	for (const Edit *e : order) {
		if (e->at < from)
			continue;	// inside a value already replaced
		out.append(text_.substr(from, e->at - from));
		out.append(e->text);
		from = e->at + e->length;
	}
	out.append(text_.substr(from));
	return out;
}

std::string
quote(std::string_view s)
{
	static const char hex[] = "0123456789abcdef";
	std::string out = "\"";

	for (char ch : s) {
		unsigned char c = (unsigned char)ch;

		if (c == '"' || c == '\\') {
			out.push_back('\\');
			out.push_back(ch);
		} else if (c < 0x20) {
			out += "\\u00";
			out.push_back(hex[c >> 4]);
			out.push_back(hex[c & 15]);
		} else {
			out.push_back(ch);
		}
	}
	out.push_back('"');
	return out;
}

} // namespace qrj
