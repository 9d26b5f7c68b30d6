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
	expect_refused("[nul]", 64, "unexpected character");
	expect_refused("\"abc", 64, "unterminated");
	expect_refused("", 64, "unexpected end");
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
		cmocka_unit_test(test_quote),
	};

	return cmocka_run_group_tests_name("json_splice", tests, NULL, NULL);
}
