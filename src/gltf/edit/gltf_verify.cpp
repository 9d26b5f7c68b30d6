// What --verify compares of a glTF asset beyond its placed vertices: the
// data a rotation never changes, as digests; see
// include/quatrot/gltf_geometry.h.
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "gltf_edit.hpp"
#include "gltf_internal.hpp"
#include "quatrot/gltf_geometry.h"
#include "quatrot/verify.h"

// One piece of data that no rotation changes, by where it is, and a
// 64-bit FNV-1a digest of its values (or bytes).
struct qr_gltf_digest {
	struct Entry {
		std::string	where;
		uint64_t	hash;
		uint64_t	size;	// values or bytes
	};
	std::vector<Entry> entries;
	std::vector<std::string> skipped;	// what could not be read
};

namespace {

uint64_t
fnv1a(const void *p, size_t n, uint64_t h = 14695981039346656037ull)
{
	const unsigned char *b = static_cast<const unsigned char *>(p);

	for (size_t i = 0; i < n; i++)
		h = (h ^ b[i]) * 1099511628211ull;
	return h;
}

// Whether a rotation may change data of this semantic: positions,
// normals and tangents are turned.
bool
turned(const char *semantic)
{
	return std::strcmp(semantic, "POSITION") == 0 ||
	    std::strcmp(semantic, "NORMAL") == 0 ||
	    std::strcmp(semantic, "TANGENT") == 0;
}

// Adds accessor a's values (meshopt views decoded) under where.
qr_status
add_accessor(const qr_gltf *g, int64_t a, const std::string &where,
    qr_gltf_digest *d, qr_diag *diag)
{
	qr_gltf_accessor_info acc;
	std::vector<double> v;
	qr_status st;

	if (qr_gltf_accessor(g, (size_t)a, &acc) != QR_OK)
		return QR_ERR_INTERNAL;
	if ((st = qrg::accessor_values(g, a, acc.components, where.c_str(),
	    &v, diag, true)) != QR_OK)
		return st;
	d->entries.push_back({ where, fnv1a(v.data(), v.size() *
	    sizeof(double)), v.size() });
	return QR_OK;
}

// The attributes other than positions, normals and tangents of every
// primitive (and of its morph targets), and its indices.  The attributes
// of a Draco primitive live in its stream, which is left out.
qr_status
add_meshes(const qr_gltf *g, qr_gltf_digest *d, qr_diag *diag)
{
	qr_status st;

	for (size_t m = 0; m < qr_gltf_count(g, QR_GLTF_MESHES); m++)
		for (size_t p = 0; p < qr_gltf_primitive_count(g, m); p++) {
			std::string at = "/meshes/" + std::to_string(m) +
			    "/primitives/" + std::to_string(p);
			qr_gltf_primitive_info pi;

			if (qr_gltf_primitive(g, m, p, &pi) != QR_OK)
				return QR_ERR_INTERNAL;
			if (pi.draco_buffer_view >= 0) {
				d->skipped.push_back(at);
				continue;
			}
			if (pi.indices >= 0 && (st = add_accessor(g, pi.indices,
			    at + "/indices", d, diag)) != QR_OK)
				return st;
			for (int64_t t = -1; t < (int64_t)pi.target_count; t++) {
				std::string base = t < 0 ? at + "/attributes/" :
				    at + "/targets/" + std::to_string(t) + "/";
				size_t n = t < 0 ? pi.attribute_count :
				    qr_gltf_layout(g).meshes[m].primitives[p]
				    .targets[(size_t)t].size();

				for (size_t k = 0; k < n; k++) {
					const char *sem;
					uint32_t a;

					if (qr_gltf_attribute(g, m, p, t, k, &sem,
					    &a) != QR_OK)
						return QR_ERR_INTERNAL;
					if (!turned(sem) && (st = add_accessor(g,
					    a, base + sem, d, diag)) != QR_OK)
						return st;
				}
			}
		}
	return QR_OK;
}

// Every animation sampler's key times, and the values of morph weight
// channels: no rotation changes either.
qr_status
add_animations(const qr_gltf *g, qr_gltf_digest *d, qr_diag *diag)
{
	qr_status st;

	const qrg::Layout &lay = qr_gltf_layout(g);

	for (size_t a = 0; a < lay.animations.size(); a++)
		for (size_t c = 0; c < lay.animations[a].channels.size(); c++) {
			std::string at = "/animations/" + std::to_string(a) +
			    "/channels/" + std::to_string(c);
			qrg::ChannelRef ch = qrg::channel_ref(lay, a, c);

			if ((st = add_accessor(g, ch.sampler.input, at +
			    " input", d, diag)) != QR_OK)
				return st;
			if (ch.channel.path == "weights" &&
			    (st = add_accessor(g, ch.sampler.output, at +
			    " output", d, diag)) != QR_OK)
				return st;
		}
	return QR_OK;
}

// Every image's bytes: a bufferView's, a file's (a copy beside the
// output is read there), or the text of a data: URI.
qr_status
add_images(const qr_gltf *g, qr_gltf_digest *d)
{
	for (size_t i = 0; i < qr_gltf_count(g, QR_GLTF_IMAGES); i++) {
		std::string at = "/images/" + std::to_string(i);
		qr_gltf_image_info im;
		qr_gltf_buffer_view_info v;

		if (qr_gltf_image(g, i, &im) != QR_OK)
			return QR_ERR_INTERNAL;
		if (im.source == QR_GLTF_IMAGE_VIEW &&
		    qr_gltf_buffer_view(g, (size_t)im.buffer_view, &v) ==
		    QR_OK && v.data != nullptr) {
			d->entries.push_back({ at, fnv1a(v.data,
			    v.byte_length), v.byte_length });
		} else if (im.source == QR_GLTF_IMAGE_DATA) {
			// The bytes, which -t glb moves into a bufferView.
			qrg::UriRef ref;
			std::string why, uri = im.uri;
			std::vector<unsigned char> bytes;
			uint64_t n;

			if (qrg::uri_parse(uri, &ref, &why) && ref.base64 &&
			    qrg::base64_length(uri.data() + ref.payload,
			    uri.size() - ref.payload, &n, &why)) {
				qrg::base64_decode(uri.data() + ref.payload,
				    uri.size() - ref.payload, &bytes);
				d->entries.push_back({ at, fnv1a(bytes.data(),
				    bytes.size()), bytes.size() });
			} else {
				d->entries.push_back({ at, fnv1a(im.uri,
				    std::strlen(im.uri)), std::strlen(im.uri) });
			}
		} else if (im.source == QR_GLTF_IMAGE_FILE) {
			std::ifstream f(im.path, std::ios::binary);
			std::vector<char> bytes(
			    (std::istreambuf_iterator<char>(f)),
			    std::istreambuf_iterator<char>());

			if (!f.good() && !f.eof())
				d->skipped.push_back(at);
			else
				d->entries.push_back({ at, fnv1a(bytes.data(),
				    bytes.size()), bytes.size() });
		} else {
			d->skipped.push_back(at);
		}
	}
	return QR_OK;
}

} // namespace

extern "C" qr_status
qr_gltf_data_digest(const qr_gltf *g, qr_gltf_digest **out,
    qr_diag *diag)
{
	*out = nullptr;
	return qrg::at_boundary(diag, [&]() {
		std::unique_ptr<qr_gltf_digest> d(new qr_gltf_digest());
		qr_status st;

		if ((st = add_meshes(g, d.get(), diag)) == QR_OK &&
		    (st = add_animations(g, d.get(), diag)) == QR_OK &&
		    (st = add_images(g, d.get())) == QR_OK)
			*out = d.release();
		return st;
	});
}

extern "C" qr_status
qr_gltf_digest_compare(const qr_gltf_digest *before,
    const qr_gltf_digest *after, qr_verify *v)
{
	return qrg::at_boundary(nullptr, [&]() {
		// The output may hold more (a --spin animation, new nodes).
		std::map<std::string, const qr_gltf_digest::Entry *> out;

		for (const auto &e : after->entries)
			out[e.where] = &e;
		for (const auto &a : before->entries) {
			auto it = out.find(a.where);

			if (it == out.end())
				qr_verify_changed(v, "%s: not in the output "
				    "where the input has it", a.where.c_str());
			else if (it->second->hash != a.hash ||
			    it->second->size != a.size)
				qr_verify_changed(v, "%s: not as in the input",
				    a.where.c_str());
		}
		return QR_OK;
	});
}

extern "C" size_t
qr_gltf_digest_count(const qr_gltf_digest *d)
{
	return d->entries.size();
}

extern "C" void
qr_gltf_digest_free(qr_gltf_digest *d)
{
	delete d;
}
