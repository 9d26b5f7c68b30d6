// The GLB container and the JSON text, checked before any parser sees
// them; see gltf_internal.hpp.
//
// GLB (glTF 2.0 spec, "Binary glTF Layout"): a 12-byte header (magic
// "glTF", version 2, total length), then chunks of 8-byte header (length,
// type) and data, each length a multiple of 4.  The first chunk is JSON;
// a BIN chunk may follow as the second one; chunks of other types are
// skipped, as the spec says.  tinygltf 2.7.0 does not check the version,
// accepts a length shorter than the file, reads 8 bytes past the end
// when a BIN chunk fills the rest of the file, and does not skip unknown
// chunks: none of that matters here, since tinygltf is never given the
// container (gltf_tinygltf.cpp).
#include <cstdio>
#include <cstring>

#include "gltf_internal.hpp"

namespace qrg {

namespace {

constexpr uint32_t CHUNK_JSON = 0x4E4F534A;	// "JSON"
constexpr uint32_t CHUNK_BIN = 0x004E4942;	// "BIN\0"

uint32_t
le32(const unsigned char *p)
{
	return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 |
	    (uint32_t)p[3] << 24;
}

// The chunk type as text for messages: printable bytes, else hex.
std::string
chunk_name(uint32_t type)
{
	char buf[16];
	bool printable = true;

	for (int i = 0; i < 4; i++) {
		unsigned c = (type >> (8 * i)) & 0xff;
		if (c != 0 && (c < 0x20 || c > 0x7e))
			printable = false;
	}
	if (printable) {
		size_t n = 0;
		for (int i = 0; i < 4; i++) {
			char c = (char)((type >> (8 * i)) & 0xff);
			if (c != '\0')
				buf[n++] = c;
		}
		buf[n] = '\0';
		return std::string("\"") + buf + "\"";
	}
	snprintf(buf, sizeof(buf), "0x%08x", type);
	return buf;
}

} // namespace

qr_status
glb_split(const unsigned char *p, size_t n, GlbParts *out,
    qr_diag *d)
{
	*out = GlbParts();
	if (n < 12)
		return fail_off(d, QR_ERR_PARSE, 0,
		    "GLB file too short for its 12-byte header (%zu bytes)",
		    n);
	if (std::memcmp(p, "glTF", 4) != 0)
		return fail_off(d, QR_ERR_PARSE, 0,
		    "not a GLB file (no \"glTF\" magic)");

	uint32_t version = le32(p + 4);
	if (version == 1)
		return fail_off(d, QR_ERR_UNSUPPORTED, 4,
		    "GLB version 1 (glTF 1.0): only version 2 is supported");
	if (version != 2)
		return fail_off(d, QR_ERR_PARSE, 4,
		    "GLB version %u: only version 2 exists", version);

	uint32_t length = le32(p + 8);
	if ((uint64_t)length != (uint64_t)n)
		return fail_off(d, QR_ERR_PARSE, 8,
		    "GLB header gives a length of %u bytes, the file has %zu",
		    length, n);

	size_t pos = 12;
	unsigned index = 0;
	bool have_bin = false;

	while (pos < n) {
		if (n - pos < 8)
			return fail_off(d, QR_ERR_PARSE, pos,
			    "GLB chunk %u: truncated chunk header (%zu of 8 "
			    "bytes)", index, n - pos);
		uint32_t clen = le32(p + pos);
		uint32_t ctype = le32(p + pos + 4);
		size_t data = pos + 8;

		if ((uint64_t)clen > (uint64_t)(n - data))
			return fail_off(d, QR_ERR_PARSE, pos,
			    "GLB chunk %u (%s): length %u runs past the end of "
			    "the file (%zu bytes left)", index,
			    chunk_name(ctype).c_str(), clen, n - data);
		if (clen % 4 != 0)
			return fail_off(d, QR_ERR_PARSE, pos,
			    "GLB chunk %u (%s): length %u is not a multiple "
			    "of 4", index, chunk_name(ctype).c_str(), clen);

		if (index == 0) {
			if (ctype != CHUNK_JSON)
				return fail_off(d, QR_ERR_PARSE, pos + 4,
				    "GLB chunk 0 is %s: the first chunk must "
				    "be JSON", chunk_name(ctype).c_str());
			if (clen == 0)
				return fail_off(d, QR_ERR_PARSE, pos,
				    "GLB JSON chunk is empty");
			out->json = p + data;
			out->json_len = clen;
		} else if (ctype == CHUNK_JSON) {
			return fail_off(d, QR_ERR_PARSE, pos + 4,
			    "GLB chunk %u: a second JSON chunk", index);
		} else if (ctype == CHUNK_BIN) {
			if (have_bin)
				return fail_off(d, QR_ERR_PARSE, pos + 4,
				    "GLB chunk %u: a second BIN chunk", index);
			if (index != 1)
				return fail_off(d, QR_ERR_PARSE, pos + 4,
				    "GLB chunk %u: the BIN chunk must "
				    "directly follow the JSON chunk", index);
			have_bin = true;
			out->bin = p + data;
			out->bin_len = clen;
			out->bin_offset = data;
		}
		// Any other type: skipped, as the spec says.
		pos = data + clen;
		index++;
	}
	if (index == 0)
		return fail_off(d, QR_ERR_PARSE, 12,
		    "GLB file has no chunk (a JSON chunk is required)");
	return QR_OK;
}

qr_status
json_prescan(const unsigned char *p, size_t n, uint64_t base,
    uint32_t max_depth, qr_diag *d)
{
	if (n >= 3 && p[0] == 0xef && p[1] == 0xbb && p[2] == 0xbf)
		return fail_off(d, QR_ERR_PARSE, base,
		    "JSON starts with a UTF-8 byte order mark, which glTF "
		    "does not allow");

	// Counts open arrays and objects outside strings; a backslash in a
	// string escapes the next byte, whatever it is (the parser checks
	// what escapes mean).  Unbalanced or broken text is the parser's
	// business: this only guarantees that no parser recurses deeper
	// than max_depth.
	uint32_t depth = 0;
	bool in_string = false;

	for (size_t i = 0; i < n; i++) {
		unsigned char c = p[i];

		if (in_string) {
			if (c == '\\')
				i++;
			else if (c == '"')
				in_string = false;
			continue;
		}
		switch (c) {
		case '"':
			in_string = true;
			break;
		case '[':
		case '{':
			if (++depth > max_depth) {
				char msg[128];

				qr_limit_message(msg, sizeof(msg),
				    QR_LIMIT_JSON_DEPTH, max_depth,
				    "JSON nested more deeply");
				fail_off(d, QR_ERR_UNSUPPORTED, base + i, "%s",
				    msg);
				d->limit = QR_LIMIT_JSON_DEPTH;
				return QR_ERR_UNSUPPORTED;
			}
			break;
		case ']':
		case '}':
			if (depth > 0)
				depth--;
			break;
		default:
			break;
		}
	}
	return QR_OK;
}

} // namespace qrg
