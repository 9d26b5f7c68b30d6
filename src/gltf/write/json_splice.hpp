// Editing a JSON text in place: the text is indexed by the byte span of
// every value, and edits (a value replaced, an array element or object
// member added) are spliced into the original bytes, so that everything
// not edited survives byte for byte -- number spellings such as 1.0 or
// 1e-7, \u escapes, key order, whitespace.  nlohmann::ordered_json keeps
// key order but re-spells numbers and escapes when it dumps, so
// the glTF writer edits through this instead, and uses nlohmann only to
// read.
#ifndef QUATROT_JSON_SPLICE_HPP
#define QUATROT_JSON_SPLICE_HPP

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <set>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

namespace qrj {

enum class Kind : uint8_t { Object, Array, String, Number, Literal };

// One value of an indexed text.  Values are numbered in the order their
// text begins (the root is 0); a container's children are listed by the
// Document (child(), elements()), so that a value holds no memory of its
// own.  Offsets are 32-bit: a text is at most UINT32_MAX bytes.
struct Value {
	uint32_t	begin;		// first byte of the value's text
	uint32_t	end;		// one past its last byte
	uint32_t	first;		// containers: where the children start
	uint32_t	count;		// containers: members or elements
	Kind		kind;
};

// The indices of a container's children, in text order.
class Children {
public:
	Children(const uint32_t *b, size_t n) : b_(b), n_(n) {}
	const uint32_t	*begin() const { return b_; }
	const uint32_t	*end() const { return b_ + n_; }
	size_t		 size() const { return n_; }
	bool		 empty() const { return n_ == 0; }
	size_t		 operator[](size_t i) const { return b_[i]; }

private:
	const uint32_t	*b_;
	size_t		 n_;
};

class Document {
public:
	// Indexes text, which must outlive the Document and hold at most
	// UINT32_MAX bytes: one JSON value with optional surrounding
	// whitespace (RFC 8259, strings in UTF-8), nested at most
	// max_depth arrays and objects deep.  On failure returns false with
	// *error saying what is wrong and *offset where.
	bool	scan(std::string_view text, size_t max_depth, std::string *error,
		    size_t *offset);
	// Checks text as scan() does, without indexing it: memory stays in
	// proportion to the nesting depth, not to the text, and the Document
	// holds no value afterwards.  Each number token is handed to
	// on_number as it is met.
	bool	check(std::string_view text, size_t max_depth,
		    std::string *error, size_t *offset,
		    const std::function<void(std::string_view)> &on_number);

	const Value	&root() const { return index_->values[0]; }
	// The children of container v (member values for an object), as
	// value indices; child(v, i) is the ith, i < v.count.
	Children	 elements(const Value &v) const
	{
		return Children(index_->children.data() + v.first, v.count);
	}
	size_t		 child(const Value &v, size_t i) const
	{
		return index_->children[v.first + i];
	}
	// The key of member i of object v: key() decoded, raw_key() as
	// written between its quotes (*escaped, where given, says whether it
	// holds an escape); key_is() compares the decoded key.
	std::string	 key(const Value &v, size_t i) const;
	std::string_view raw_key(const Value &v, size_t i,
			    bool *escaped = nullptr) const;
	bool		 key_is(const Value &v, size_t i, std::string_view key)
		    const;
	// The decoded text of string value v.
	std::string	 decoded(const Value &v) const;
	const Value	&value(size_t i) const { return index_->values[i]; }
	// How many values the text holds (value(0) ... value(size() - 1)).
	size_t		 size() const { return index_->values.size(); }
	// The whole text indexed, and the text of value v.
	std::string_view source() const { return text_; }
	std::string_view text(const Value &v) const
	{
		return text_.substr(v.begin, v.end - v.begin);
	}
	// The value at an RFC 6901 pointer ("" is the root), or nullptr.
	const Value	*at(std::string_view pointer) const;
	// The member key of an object, or nullptr.
	const Value	*member(const Value &object, std::string_view key) const;

	// Edits, applied together by apply().  Each value may be replaced
	// once, and nothing inside a replaced value may be edited.
	void	replace(const Value &v, std::string text);
	// Adds text as the last element of an array.
	void	append(const Value &array, std::string text);
	// Adds "key": text as the last member of an object.
	void	add_member(const Value &object, std::string_view key,
		    std::string text);
	// Removes the member key of object (nothing if it has none), with its
	// comma; several members of one object may go, and members may be
	// added to an object that lost all of its own.
	void	remove_member(const Value &object, std::string_view key);
	// The original text with every edit spliced in.
	std::string	apply() const;

private:
	struct Edit {
		size_t		at;		// where the replaced bytes start
		size_t		length;		// how many are replaced (0: insert)
		std::string	text;
		size_t		order;		// insertions at one place keep order
		size_t		object = SIZE_MAX; // an addition: its object
	};

	bool	scan_value(size_t depth);
	bool	scan_container(size_t index, size_t depth);
	// Where member i of object v has its key: the opening quote.
	size_t	key_begin(const Value &v, size_t i) const
	{
		return index_->key_at[v.first + i];
	}
	bool	removed(size_t object, size_t member) const;
	bool	scan_string(std::string *decoded);
	bool	scan_number();
	bool	refuse(const char *what);
	// refuse() with what is at pos_ said: "WHAT, found 'x'".
	bool	refuse_here(const char *what);
	void	skip_space();
	size_t	closing(const Value &v) const { return v.end - 1; }

	std::string_view	 text_;
	size_t			 pos_ = 0;
	size_t			 max_depth_ = 0;
	std::string		*error_ = nullptr;
	// The index of the text: the values, every container's children
	// (each container's together) and, at the same place, where each
	// member's key begins (elements: unused).  A copy of the Document
	// shares it, and edits apart.
	struct Index {
		std::vector<Value>	values;
		std::vector<uint32_t>	children;
		std::vector<uint32_t>	key_at;
	};
	std::shared_ptr<Index>	 index_ = std::make_shared<Index>();
	// Children of the containers being scanned, innermost last.
	std::vector<uint32_t>	 open_children_, open_keys_;
	// Set while check() runs: children are dropped once checked.
	const std::function<void(std::string_view)> *on_number_ = nullptr;
	std::vector<Edit>	 edits_;
	// Elements and members added so far to each array or object (by
	// its first byte), so that a second addition is preceded by a comma
	// too.
	std::unordered_map<size_t, size_t> added_;
	// Removed members: (object's value index, member position).
	std::set<std::pair<size_t, size_t>> removed_;
};

// A JSON string literal for s: quotes, and escapes for '"', '\\' and
// control characters.  s must be UTF-8.
std::string	quote(std::string_view s);

} // namespace qrj

#endif // !QUATROT_JSON_SPLICE_HPP
