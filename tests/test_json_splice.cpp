// Unit tests of in-place JSON editing (src/gltf/write/json_splice.cpp).
// Expected texts are written out by hand: every byte not edited must come
// out exactly as it went in.
#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <csetjmp>
extern "C" {
#include <cmocka.h>
}

#include <string>

#include "json_splice.hpp"

namespace {

qrj::Document
scanned(const std::string &text)
{
	qrj::Document d;
	std::string error;
	size_t offset = 0;

	if (!d.scan(text, 64, &error, &offset))
		fail_msg("scan failed at %zu: %s", offset, error.c_str());
	return d;
}

void
expect_refused(const std::string &text, size_t depth, const char *phrase)
{
	qrj::Document d;
	std::string error;
	size_t offset = 0;

	if (d.scan(text, depth, &error, &offset))
		fail_msg("'%s' was accepted", text.c_str());
	if (error.find(phrase) == std::string::npos)
		fail_msg("'%s': error '%s' lacks '%s'", text.c_str(),
		    error.c_str(), phrase);
}

void
test_pointers(void **)
{
	static const std::string text = " {\"a\": [1.0, {\"b~/c\": \"x\\u00e9\"},"
	    " true], \"d\" : -2e-7 } ";
	qrj::Document d = scanned(text);

	assert_true(d.at("") == &d.root());
	assert_string_equal(std::string(d.text(*d.at("/a/0"))).c_str(), "1.0");
	assert_string_equal(std::string(d.text(*d.at("/a/1/b~0~1c"))).c_str(),
	    "\"x\\u00e9\"");
	assert_string_equal(std::string(d.text(*d.at("/d"))).c_str(), "-2e-7");
	assert_true(d.at("/a/2")->kind == qrj::Kind::Literal);
	assert_null(d.at("/a/3"));
	assert_null(d.at("/a/01"));
	assert_null(d.at("/x"));
	assert_null(d.at("a"));
	assert_null(d.at("/d/0"));
}

void
test_edits_keep_other_bytes(void **)
{
	static const std::string text = "{\n  \"nodes\" : [ {\"name\":\"\\u0041\","
	    "\"rotation\":[0,0,0,1.0]} ],\n  \"scenes\":[{\"nodes\":[0]}],\n"
	    "  \"extras\": {\"n\": 12345678901234567890, \"e\": 1e-7}\n}\n";
	qrj::Document d = scanned(text);

	d.replace(*d.at("/nodes/0/rotation"), "[0.5,0.5,0.5,0.5]");
	d.append(*d.at("/nodes"), "{\"children\":[0]}");
	d.append(*d.at("/nodes"), "{}");
	d.replace(*d.at("/scenes/0/nodes"), "[1]");
	d.add_member(*d.at("/scenes/0"), "name", "\"turned\"");
	assert_string_equal(d.apply().c_str(),
	    "{\n  \"nodes\" : [ {\"name\":\"\\u0041\","
	    "\"rotation\":[0.5,0.5,0.5,0.5]},{\"children\":[0]},{} ],\n"
	    "  \"scenes\":[{\"nodes\":[1],\"name\":\"turned\"}],\n"
	    "  \"extras\": {\"n\": 12345678901234567890, \"e\": 1e-7}\n}\n");
}

void
test_empty_containers(void **)
{
	static const std::string text = "{\"a\":[ ],\"b\":{}}";
	qrj::Document d = scanned(text);

	d.append(*d.at("/a"), "1");
	d.append(*d.at("/a"), "2");
	d.add_member(*d.at("/b"), "k\"", "null");
	d.add_member(d.root(), "c", "[]");
	assert_string_equal(d.apply().c_str(),
	    "{\"a\":[ 1,2],\"b\":{\"k\\\"\":null},\"c\":[]}");
}

// Every combination of removed members of a four-member object, checked
// against the text built by hand from the kept ones; then removal next to
// additions and to edits inside the removed values.
void
test_removals(void **)
{
	static const char *const keys[] = { "a", "b", "c", "d" };
	static const char *const values[] = { "1", "[2, {\"x\":0}]", "\"c\"",
	    "{}" };

	for (unsigned mask = 0; mask < 16; mask++) {
		std::string text = "{ ", kept = "{ ";
		bool first = true;

		for (int k = 0; k < 4; k++) {
			std::string m = std::string("\"") + keys[k] + "\" : " +
			    values[k];

			text += (k > 0 ? " , " : "") + m;
			if (mask & 1u << k)
				continue;
			kept += (first ? "" : " , ") + m;
			first = false;
		}
		text += " }";
		kept += " }";
		qrj::Document d = scanned(text);

		for (int k = 0; k < 4; k++)
			if (mask & 1u << k)
				d.remove_member(d.root(), keys[k]);
		d.remove_member(d.root(), "absent");
		std::string got = d.apply();

		// Whitespace around a removed member may differ; compare the
		// text without spaces and check it still scans.
		std::string a, b;

		for (char c : got)
			if (c != ' ')
				a += c;
		for (char c : kept)
			if (c != ' ')
				b += c;
		if (a != b)
			fail_msg("mask %u: got '%s', want '%s'", mask,
			    got.c_str(), kept.c_str());
		scanned(got);
	}
	static const std::string node = "{\"camera\":0,\"mesh\":[1]}";
	static const std::string pair = "{\"a\":1,\"b\":2}";
	qrj::Document d = scanned(node);

	d.replace(*d.at("/mesh/0"), "7");
	d.remove_member(d.root(), "camera");
	d.remove_member(d.root(), "mesh");
	d.add_member(d.root(), "children", "[3]");
	d.add_member(d.root(), "name", "\"n\"");
	assert_string_equal(d.apply().c_str(),
	    "{\"children\":[3],\"name\":\"n\"}");
	qrj::Document e = scanned(pair);

	e.remove_member(e.root(), "b");
	e.add_member(e.root(), "c", "3");
	assert_string_equal(e.apply().c_str(), "{\"a\":1,\"c\":3}");
}

void
test_refusals(void **)
{
	expect_refused("{\"a\":1,}", 64, "member name");
	expect_refused("[1 2]", 64, "expected ','");
	expect_refused("[01]", 64, "expected ','");
	expect_refused("[1.]", 64, "bad number");
	expect_refused("[\"a\tb\"]", 64, "control character");
	expect_refused("[\"\\x\"]", 64, "bad escape");
	expect_refused("{} {}", 64, "text after");
	expect_refused("[[[[1]]]]", 3, "nested too deeply");
	expect_refused("[nul]", 64, "expected a value, found 'n'");
	expect_refused("\x89PNG", 64, "expected a value, found byte 0x89");
	expect_refused("{\"a\" 1}", 64, "expected ':', found '1'");
	expect_refused("[1", 64, "expected ',' or ']', found the end");
	expect_refused("\"abc", 64, "unterminated");
	expect_refused("", 64, "unexpected end");
	// Strings are UTF-8 (RFC 3629) and \\u escapes name characters.
	expect_refused("[\"\x80\"]", 64, "UTF-8");		// continuation
	expect_refused("[\"\xc0\xaf\"]", 64, "UTF-8");	// overlong '/'
	expect_refused("[\"\xe0\x9f\xbf\"]", 64, "UTF-8");	// overlong
	expect_refused("[\"\xed\xa0\x80\"]", 64, "UTF-8");	// surrogate
	expect_refused("[\"\xf4\x90\x80\x80\"]", 64, "UTF-8"); // > U+10FFFF
	expect_refused("[\"\xe2\x82\"]", 64, "UTF-8");	// cut short
	expect_refused("[\"\xff\"]", 64, "UTF-8");
	expect_refused("[\"\\udc00\"]", 64, "low surrogate");
	expect_refused("[\"\\ud800\"]", 64, "high surrogate");
	expect_refused("[\"\\ud800\\u0041\"]", 64, "high surrogate");
	expect_refused("[\"\\ud800\\ud800\"]", 64, "high surrogate");
	scanned("[\"\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80 \xf4\x8f\xbf\xbf\"]");
}

// Keys are compared decoded; the index is shared by a copy, which edits
// apart.
void
test_keys_and_copies(void **)
{
	static const std::string text = "{\"a\\u0062\":1,\"\xc3\xa9\":2,"
	    "\"\\ud83d\\ude00\":3,\"plain\":4}";
	qrj::Document d = scanned(text);
	const qrj::Value &r = d.root();

	assert_int_equal(r.count, 4);
	assert_string_equal(d.key(r, 0).c_str(), "ab");
	bool escaped = false;
	assert_string_equal(std::string(d.raw_key(r, 0, &escaped)).c_str(),
	    "a\\u0062");
	assert_true(escaped);
	d.raw_key(r, 3, &escaped);
	assert_false(escaped);
	assert_true(d.key_is(r, 0, "ab"));
	assert_false(d.key_is(r, 0, "a"));
	assert_false(d.key_is(r, 3, "plai"));
	assert_false(d.key_is(r, 3, "plainer"));
	assert_true(d.key_is(r, 1, "\xc3\xa9"));
	assert_string_equal(d.key(r, 2).c_str(), "\xf0\x9f\x98\x80");
	assert_string_equal(std::string(d.text(*d.member(r, "ab"))).c_str(),
	    "1");
	assert_string_equal(std::string(d.text(*d.at("/plain"))).c_str(), "4");
	qrj::Document e = d;

	e.replace(*e.at("/plain"), "5");
	d.replace(*d.at("/ab"), "0");
	assert_string_equal(e.apply().c_str(), "{\"a\\u0062\":1,\"\xc3\xa9\":2,"
	    "\"\\ud83d\\ude00\":3,\"plain\":5}");
	assert_string_equal(d.apply().c_str(), "{\"a\\u0062\":0,\"\xc3\xa9\":2,"
	    "\"\\ud83d\\ude00\":3,\"plain\":4}");
	qrj::Children c = d.elements(r);
	assert_int_equal(c.size(), 4);
	assert_string_equal(std::string(d.text(d.value(c[3]))).c_str(), "4");
}

void
test_quote(void **)
{
	assert_string_equal(qrj::quote("a\"b\\c\n\x01").c_str(),
	    "\"a\\\"b\\\\c\\u000a\\u0001\"");
}

} // namespace

int
main()
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_pointers),
		cmocka_unit_test(test_edits_keep_other_bytes),
		cmocka_unit_test(test_empty_containers),
		cmocka_unit_test(test_removals),
		cmocka_unit_test(test_refusals),
		cmocka_unit_test(test_keys_and_copies),
		cmocka_unit_test(test_quote),
	};

	return cmocka_run_group_tests_name("json_splice", tests, NULL, NULL);
}
