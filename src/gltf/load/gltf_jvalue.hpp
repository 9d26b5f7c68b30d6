// One value of the asset's JSON, as the validator reads it: a handle on
// the qrj index that the loader made of the text (json_read() in
// gltf_json.cpp), the same index the editor splices into.  Nothing is
// copied out of the text until asked for.
//
// Its questions are those nlohmann::json answers, with the same meaning,
// so that what is accepted does not depend on which reader asks:
//  - a number written without fraction or exponent is an integer where
//    it fits in int64 (negative) or uint64 (else), otherwise a float;
//  - a number beyond the range of a double (1e309) is not a number but
//    "huge" (is_huge()): it passes through where quatrot does not read
//    it, and is refused where it does, its text quoted;
//  - where an object repeats a key (allowed only where quatrot does not
//    follow), member() gives the last value.
// A handle may be empty, as a pointer may be NULL: the result of member()
// for an absent key compares equal to nullptr.
#ifndef QUATROT_GLTF_JVALUE_HPP
#define QUATROT_GLTF_JVALUE_HPP

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "json_splice.hpp"

namespace qrg {

class JValue {
public:
	JValue() = default;
	JValue(std::nullptr_t) {}
	JValue(const qrj::Document *doc, const qrj::Value *v) : doc_(doc),
	    v_(v) {}

	bool operator==(std::nullptr_t) const { return v_ == nullptr; }
	bool operator!=(std::nullptr_t) const { return v_ != nullptr; }
	// A handle reads as the pointer it stands for.
	const JValue &operator*() const { return *this; }
	const JValue *operator->() const { return this; }

	bool	is_object() const { return kind_is(qrj::Kind::Object); }
	bool	is_array() const { return kind_is(qrj::Kind::Array); }
	bool	is_string() const { return kind_is(qrj::Kind::String); }
	bool	is_boolean() const { return literal('t') || literal('f'); }
	bool	is_null() const { return literal('n'); }
	bool	is_number() const;
	bool	is_number_integer() const;
	bool	is_number_unsigned() const;
	bool	is_huge() const;

	// Members of an object or elements of an array; 0 for null and 1
	// for any other value, as nlohmann counts.
	size_t	size() const;
	bool	empty() const { return size() == 0; }
	// Element (or member value) i < size() of a container.
	JValue	operator[](size_t i) const
	{
		return JValue(doc_, &doc_->value(doc_->child(*v_, i)));
	}
	// The value of member key of an object, the last where it repeats;
	// empty where there is none (or this is not an object).
	JValue	member(const char *key) const;

	// The value: T is bool, uint64_t, int64_t, double or std::string
	// (decoded), asked only of a value of that type; a float read as an
	// integer is truncated, an integer read as a double rounded.
	template <typename T> T get() const;
	// The text of the value as written (a huge number's digits).
	std::string_view text() const { return doc_->text(*v_); }

	// Walks the members of an object (key() and value()) or the
	// elements of an array (*it).
	class iterator {
	public:
		iterator(const JValue *c, size_t i) : c_(c), i_(i) {}
		bool	operator!=(const iterator &o) const
		{
			return i_ != o.i_;
		}
		iterator &operator++() { i_++; return *this; }
		JValue	operator*() const { return (*c_)[i_]; }
		JValue	value() const { return (*c_)[i_]; }
		std::string key() const { return c_->doc_->key(*c_->v_, i_); }

	private:
		const JValue	*c_;
		size_t		 i_;
	};
	iterator begin() const { return iterator(this, 0); }
	iterator end() const { return iterator(this, size()); }

private:
	bool	kind_is(qrj::Kind k) const { return v_ != nullptr &&
		    v_->kind == k; }
	bool	literal(char first) const
	{
		return kind_is(qrj::Kind::Literal) && text()[0] == first;
	}
	// The number as nlohmann classes it: 'u' uint64, 'i' int64 (a
	// negative integer), 'f' a float within double range, 'h' huge,
	// 0 not a number; *u and *i get an integer's value.
	char	number_class(uint64_t *u, int64_t *i) const;
	// The number converted to T as a cast would, a float outside an
	// integer T's range being 0.
	template <typename T> T number_as() const;

	const qrj::Document	*doc_ = nullptr;
	const qrj::Value	*v_ = nullptr;
};

template <> bool	JValue::get<bool>() const;
template <> uint64_t	JValue::get<uint64_t>() const;
template <> int64_t	JValue::get<int64_t>() const;
template <> double	JValue::get<double>() const;
template <> std::string	JValue::get<std::string>() const;

} // namespace qrg

#endif // !QUATROT_GLTF_JVALUE_HPP
