// Editing a JSON text in place; see json_splice.hpp.
#include <algorithm>
#include <cstdint>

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

} // namespace

bool
Document::refuse(const char *what)
{
	if (error_ != nullptr)
		*error_ = what;
	return false;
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
	pos_++;		// the opening quote
	while (pos_ < text_.size()) {
		unsigned char c = (unsigned char)text_[pos_];

		if (c == '"') {
			pos_++;
			return true;
		}
		if (c < 0x20)
			return refuse("control character in a string");
		if (c != '\\') {
			if (decoded != nullptr)
				decoded->push_back((char)c);
			pos_++;
			continue;
		}
		if (pos_ + 1 >= text_.size())
			break;
		char e = text_[pos_ + 1];
		static const char simple[] = "\"\\/bfnrt";
		static const char meaning[] = "\"\\/\b\f\n\r\t";
		const char *s = std::char_traits<char>::find(simple, 8, e);

		if (s != nullptr) {
			if (decoded != nullptr)
				decoded->push_back(meaning[s - simple]);
			pos_ += 2;
			continue;
		}
		if (e != 'u')
			return refuse("bad escape in a string");
		uint32_t cp = 0;
		for (int k = 0; k < 4; k++) {
			int h = pos_ + 2 + (size_t)k < text_.size() ?
			    hex_value(text_[pos_ + 2 + k]) : -1;

			if (h < 0)
				return refuse("bad \\u escape in a string");
			cp = cp * 16 + (uint32_t)h;
		}
		pos_ += 6;
		// A high surrogate joins the low one that follows it.
		if (cp >= 0xd800 && cp < 0xdc00 && pos_ + 6 <= text_.size() &&
		    text_[pos_] == '\\' && text_[pos_ + 1] == 'u') {
			uint32_t lo = 0;
			int k;

			for (k = 0; k < 4; k++) {
				int h = hex_value(text_[pos_ + 2 + k]);

				if (h < 0)
					break;
				lo = lo * 16 + (uint32_t)h;
			}
			if (k == 4 && lo >= 0xdc00 && lo < 0xe000) {
				cp = 0x10000 + ((cp - 0xd800) << 10) +
				    (lo - 0xdc00);
				pos_ += 6;
			}
		}
		if (decoded != nullptr)
			append_utf8(decoded, cp);
	}
	return refuse("unterminated string");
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

bool
Document::scan_value(size_t depth)
{
	size_t index = values_.size();

	skip_space();
	if (pos_ >= text_.size())
		return refuse("unexpected end of JSON");
	values_.push_back(Value{Kind::Literal, pos_, pos_, {}, {}, {}});
	char c = text_[pos_];

	if (c == '{' || c == '[') {
		bool object = c == '{';
		char close = object ? '}' : ']';

		if (depth >= max_depth_)
			return refuse("JSON nested too deeply");
		values_[index].kind = object ? Kind::Object : Kind::Array;
		pos_++;
		skip_space();
		if (pos_ < text_.size() && text_[pos_] == close) {
			pos_++;
			values_[index].end = pos_;
			return true;
		}
		for (;;) {
			std::string key;

			skip_space();
			size_t key_at = pos_;

			if (object) {
				if (pos_ >= text_.size() || text_[pos_] != '"')
					return refuse("expected a member name");
				if (!scan_string(&key))
					return false;
				skip_space();
				if (pos_ >= text_.size() || text_[pos_] != ':')
					return refuse("expected ':'");
				pos_++;
			}
			size_t child = values_.size();

			if (!scan_value(depth + 1))
				return false;
			if (on_number_ != nullptr)
				values_.resize(child);	// checked, not kept
			else if (object) {
				values_[index].members.emplace_back(
				    std::move(key), child);
				values_[index].key_begin.push_back(key_at);
			}
			else
				values_[index].elements.push_back(child);
			skip_space();
			if (pos_ < text_.size() && text_[pos_] == ',') {
				pos_++;
				continue;
			}
			if (pos_ < text_.size() && text_[pos_] == close) {
				pos_++;
				break;
			}
			return refuse(object ? "expected ',' or '}'" :
			    "expected ',' or ']'");
		}
	} else if (c == '"') {
		values_[index].kind = Kind::String;
		if (!scan_string(nullptr))
			return false;
	} else if (c == '-' || is_digit(c)) {
		values_[index].kind = Kind::Number;
		if (!scan_number())
			return false;
		if (on_number_ != nullptr)
			(*on_number_)(text_.substr(values_[index].begin,
			    pos_ - values_[index].begin));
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
			return refuse("unexpected character");
	}
	values_[index].end = pos_;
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
	values_.clear();
	edits_.clear();
	added_.clear();
	removed_.clear();
	if (!scan_value(0)) {
		*offset = pos_;
		values_.clear();
		return false;
	}
	skip_space();
	if (pos_ != text_.size()) {
		*offset = pos_;
		values_.clear();
		return refuse("text after the JSON value");
	}
	return true;
}

bool
Document::check(std::string_view text, size_t max_depth, std::string *error,
    size_t *offset, const std::function<void(std::string_view)> &on_number)
{
	on_number_ = &on_number;
	bool ok = scan(text, max_depth, error, offset);
	on_number_ = nullptr;
	values_.clear();
	return ok;
}

const Value *
Document::member(const Value &object, std::string_view key) const
{
	if (object.kind != Kind::Object)
		return nullptr;
	for (const auto &m : object.members)
		if (m.first == key)
			return &values_[m.second];
	return nullptr;
}

const Value *
Document::at(std::string_view pointer) const
{
	const Value *v = &values_[0];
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
			if (i >= v->elements.size())
				return nullptr;
			v = &values_[v->elements[i]];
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
	size_t at = array.elements.empty() ? array.end - 1 :
	    values_[array.elements.back()].end;
	size_t &count = added_[array.begin];

	if (!array.elements.empty() || count > 0)
		text.insert(0, ",");
	count++;
	edits_.push_back(Edit{at, 0, std::move(text), edits_.size()});
}

void
Document::add_member(const Value &object, std::string_view key,
    std::string text)
{
	size_t at = object.members.empty() ? object.end - 1 :
	    values_[object.members.back().second].end;
	size_t &count = added_[object.begin];
	std::string member = quote(key) + ":" + text;

	if (!object.members.empty() || count > 0)
		member.insert(0, ",");
	count++;
	edits_.push_back(Edit{at, 0, std::move(member), edits_.size(),
	    (size_t)(&object - values_.data())});
}

void
Document::remove_member(const Value &object, std::string_view key)
{
	size_t index = (size_t)(&object - values_.data());

	for (size_t m = 0; m < object.members.size(); m++)
		if (object.members[m].first == key)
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
		const Value &obj = values_[r.first];
		size_t m = r.second, n = obj.members.size();
		bool kept_before = false;

		for (size_t k = 0; k < m; k++)
			kept_before |= !removed(r.first, k);
		size_t start = kept_before ?
		    values_[obj.members[m - 1].second].end : obj.key_begin[m];
		size_t to = kept_before || m + 1 == n ?
		    values_[obj.members[m].second].end : obj.key_begin[m + 1];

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
		    !values_[e.object].members.empty() &&
		    gone[e.object] == values_[e.object].members.size() &&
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
