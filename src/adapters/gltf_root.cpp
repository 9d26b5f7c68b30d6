// --mode root, and the world-space pivots of a scene; see
// include/quatrot/gltf_rotate.h.  The JSON is edited in place through
// json_splice.hpp, never re-serialized.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <string>
#include <vector>

#include "gltf_internal.hpp"
#include "json_splice.hpp"
#include "quatrot/gltf_rotate.h"

namespace {

constexpr size_t kMaxJsonDepth = 64;

qr_status
fail(qr_gltf_diag *d, qr_status s, const char *pointer, const char *msg)
{
	if (d != nullptr) {
		std::snprintf(d->msg, sizeof(d->msg), "%s: %s", pointer, msg);
		std::snprintf(d->pointer, sizeof(d->pointer), "%s", pointer);
		d->offset = 0;
		d->has_offset = 0;
	}
	return s;
}

uint32_t
read_u32(const unsigned char *p)
{
	return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 |
	    (uint32_t)p[3] << 24;
}

void
put_u32(std::string *out, uint32_t v)
{
	for (int i = 0; i < 4; i++)
		out->push_back((char)(v >> (8 * i) & 0xff));
}

// The shortest decimal that reads back as v; -0 is written as 0.
std::string
number(double v)
{
	char buf[64];

	if (v == 0)
		v = 0;
	std::to_chars_result r = std::to_chars(buf, buf + sizeof(buf), v);
	return std::string(buf, r.ptr);
}

std::string
number_list(const double *v, size_t n)
{
	std::string s = "[";

	for (size_t i = 0; i < n; i++) {
		if (i > 0)
			s += ",";
		s += number(v[i]);
	}
	return s + "]";
}

// The new root node of one scene: the rotation, the pivot's translation
// where it is not zero, and the scene's old roots as children.
std::string
root_node(const qr_rotation *rot, const uint32_t *roots, size_t count)
{
	double q[4] = { rot->q.x, rot->q.y, rot->q.z, rot->q.w };
	std::string node = "{\"name\":\"quatrot\"";

	if (count > 0) {
		node += ",\"children\":[";
		for (size_t i = 0; i < count; i++) {
			if (i > 0)
				node += ",";
			node += std::to_string(roots[i]);
		}
		node += "]";
	}
	if (!rot->is_identity)
		node += ",\"rotation\":" + number_list(q, 4);
	if (rot->t[0] != 0 || rot->t[1] != 0 || rot->t[2] != 0)
		node += ",\"translation\":" + number_list(rot->t, 3);
	return node + "}";
}

// Edits the JSON text for root mode; returns false with diag filled.
qr_status
edit_root(const qr_gltf *g, std::string_view json, const qr_rotation *rot,
    std::string *edited, qr_gltf_diag *diag)
{
	qrj::Document doc;
	std::string error;
	size_t offset = 0;
	size_t scenes = qr_gltf_count(g, QR_GLTF_SCENES);
	size_t next = qr_gltf_count(g, QR_GLTF_NODES);

	if (!doc.scan(json, kMaxJsonDepth, &error, &offset)) {
		if (diag != nullptr) {
			std::snprintf(diag->msg, sizeof(diag->msg),
			    "byte %zu: %s", offset, error.c_str());
			diag->pointer[0] = '\0';
			diag->offset = offset;
			diag->has_offset = 1;
		}
		return QR_ERR_PARSE;
	}
	const qrj::Value *nodes = doc.at("/nodes");
	std::string added;

	for (size_t s = 0; s < scenes; s++) {
		std::string pointer = "/scenes/" + std::to_string(s);
		const qrj::Value *scene = doc.at(pointer);
		const uint32_t *roots = nullptr;
		size_t count = 0;
		qr_status st = qr_gltf_scene(g, s, &roots, &count);

		if (st != QR_OK || scene == nullptr)
			return fail(diag, QR_ERR_INTERNAL, pointer.c_str(),
			    "scene not found again");
		std::string node = root_node(rot, roots, count);
		std::string list = "[" + std::to_string(next + s) + "]";
		const qrj::Value *old = doc.member(*scene, "nodes");

		if (nodes != nullptr)
			doc.append(*nodes, node);
		else
			added += (added.empty() ? "" : ",") + node;
		if (old != nullptr)
			doc.replace(*old, list);
		else
			doc.add_member(*scene, "nodes", list);
	}
	if (nodes == nullptr && !added.empty())
		doc.add_member(doc.root(), "nodes", "[" + added + "]");
	*edited = doc.apply();
	return QR_OK;
}

// A GLB with its JSON chunk replaced by json (padded with spaces to a
// multiple of 4 bytes) and every other chunk copied as it was.
qr_status
rebuild_glb(const unsigned char *in, size_t len, const std::string &json,
    std::string *out, qr_gltf_diag *diag)
{
	uint32_t old_json = read_u32(in + 12);
	size_t rest = 20 + (size_t)old_json;
	std::string padded = json;

	if (len < 20 || rest > len)
		return fail(diag, QR_ERR_INTERNAL, "", "GLB container changed");
	while (padded.size() % 4 != 0)
		padded.push_back(' ');
	if (padded.size() > UINT32_MAX - 20 - (len - rest))
		return fail(diag, QR_ERR_UNSUPPORTED, "",
		    "GLB would exceed 4 GiB");
	out->clear();
	out->reserve(20 + padded.size() + (len - rest));
	out->append((const char *)in, 8);	// magic and version
	put_u32(out, (uint32_t)(12 + 8 + padded.size() + (len - rest)));
	put_u32(out, (uint32_t)padded.size());
	out->append((const char *)in + 16, 4);	// chunk type "JSON"
	out->append(padded);
	out->append((const char *)in + rest, len - rest);
	return QR_OK;
}

// Column-major 4x4 product a b.
void
mat4_mul(const double a[16], const double b[16], double out[16])
{
	double r[16];

	for (int c = 0; c < 4; c++)
		for (int row = 0; row < 4; row++) {
			double s = 0;

			for (int k = 0; k < 4; k++)
				s += a[k * 4 + row] * b[c * 4 + k];
			r[c * 4 + row] = s;
		}
	std::memcpy(out, r, sizeof(r));
}

// The local matrix of a node: its matrix, or T R S.
void
local_matrix(const qr_gltf_node_info &n, double m[16])
{
	if (n.has_matrix) {
		std::memcpy(m, n.matrix, sizeof(n.matrix));
		return;
	}
	double x = n.rotation[0], y = n.rotation[1], z = n.rotation[2];
	double w = n.rotation[3];
	double r[9] = {
		1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y),
		2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x),
		2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)
	};

	for (int c = 0; c < 3; c++) {
		for (int row = 0; row < 3; row++)
			m[c * 4 + row] = r[c * 3 + row] * n.scale[c];
		m[c * 4 + 3] = 0;
	}
	m[12] = n.translation[0];
	m[13] = n.translation[1];
	m[14] = n.translation[2];
	m[15] = 1;
}

// One component of an accessor element as glTF reads it: normalized
// integers scaled to [0, 1] or, clamped, [-1, 1].
double
component(const unsigned char *p, uint32_t type, int normalized)
{
	static const double scale[] = { 127, 255, 32767, 65535 };
	double v = qrg::load_value(type, p);

	if (!normalized || type < 5120 || type > 5123)
		return v;
	return std::fmax(v / scale[type - 5120], -1.0);
}

struct Pivots {
	double	min[3] = { INFINITY, INFINITY, INFINITY };
	double	max[3] = { -INFINITY, -INFINITY, -INFINITY };
	long double sum[3] = { 0, 0, 0 };
	uint64_t count = 0;
};

// Adds the POSITION values of mesh m's primitives, placed by world.
qr_status
add_mesh(const qr_gltf *g, size_t m, const double world[16], Pivots *pv,
    qr_gltf_diag *diag)
{
	size_t prims = qr_gltf_primitive_count(g, m);

	for (size_t p = 0; p < prims; p++) {
		int64_t a = qr_gltf_find_attribute(g, m, p, -1, "POSITION");
		qr_gltf_accessor_info acc;

		if (a < 0)
			continue;
		if (qr_gltf_accessor(g, (size_t)a, &acc) != QR_OK)
			return QR_ERR_INTERNAL;
		if (acc.data == nullptr && acc.buffer_view >= 0) {
			std::string ptr = "/accessors/" + std::to_string(a);
			return fail(diag, QR_ERR_UNSUPPORTED, ptr.c_str(),
			    "compressed positions cannot be read for a "
			    "center or centroid pivot");
		}
		size_t isize = acc.sparse_index_type == 5121 ? 1 :
		    acc.sparse_index_type == 5123 ? 2 : 4;
		uint64_t s = 0;	// next sparse entry: indices increase

		for (uint64_t i = 0; i < acc.count; i++) {
			double v[3] = { 0, 0, 0 }, w[3];
			const unsigned char *e = acc.data != nullptr ?
			    acc.data + i * acc.stride : nullptr;

			// Sparse values replace the base where given.
			if (s < acc.sparse_count && acc.sparse_indices != nullptr &&
			    (uint64_t)component(acc.sparse_indices + s * isize,
			    acc.sparse_index_type, 0) == i)
				e = acc.sparse_values + s++ * acc.element_size;
			for (int k = 0; k < 3 && e != nullptr; k++)
				v[k] = component(e + k * acc.component_size,
				    acc.component_type, acc.normalized);
			for (int r = 0; r < 3; r++) {
				w[r] = world[r] * v[0] + world[4 + r] * v[1] +
				    world[8 + r] * v[2] + world[12 + r];
				pv->min[r] = std::fmin(pv->min[r], w[r]);
				pv->max[r] = std::fmax(pv->max[r], w[r]);
				pv->sum[r] += w[r];
			}
			pv->count++;
		}
	}
	return QR_OK;
}

qr_status
add_node(const qr_gltf *g, uint32_t n, const double parent[16], Pivots *pv,
    qr_gltf_diag *diag, size_t depth)
{
	qr_gltf_node_info info;
	double local[16], world[16];
	qr_status st;

	if (depth > QR_GLTF_DEFAULT_MAX_NODE_DEPTH ||
	    qr_gltf_node(g, n, &info) != QR_OK)
		return QR_ERR_INTERNAL;
	local_matrix(info, local);
	mat4_mul(parent, local, world);
	if (info.mesh >= 0 &&
	    (st = add_mesh(g, (size_t)info.mesh, world, pv, diag)) != QR_OK)
		return st;
	for (size_t c = 0; c < info.child_count; c++)
		if ((st = add_node(g, info.children[c], world, pv, diag,
		    depth + 1)) != QR_OK)
			return st;
	return QR_OK;
}

} // namespace

extern "C" qr_status
qr_gltf_rotate_root(const qr_gltf *g, const void *bytes, size_t len,
    const qr_rotation *rot, qr_gltf_output *out, qr_gltf_diag *diag)
{
	try {
		const unsigned char *in = (const unsigned char *)bytes;
		std::string json, edited, file;
		qr_status st;

		out->data = nullptr;
		out->len = 0;
		if (rot->is_identity) {
			file.assign((const char *)in, len);
		} else if (qr_gltf_is_glb(g)) {
			json.assign((const char *)in + 20, read_u32(in + 12));
			if ((st = edit_root(g, json, rot, &edited, diag)) != QR_OK)
				return st;
			if ((st = rebuild_glb(in, len, edited, &file, diag)) !=
			    QR_OK)
				return st;
		} else {
			std::string_view text((const char *)in, len);

			if ((st = edit_root(g, text, rot, &file, diag)) != QR_OK)
				return st;
		}
		out->data = (unsigned char *)std::malloc(file.size() + 1);
		if (out->data == nullptr)
			return QR_ERR_NOMEM;
		std::memcpy(out->data, file.data(), file.size());
		out->len = file.size();
		return QR_OK;
	} catch (const std::bad_alloc &) {
		return QR_ERR_NOMEM;
	} catch (const std::exception &e) {
		return fail(diag, QR_ERR_INTERNAL, "", e.what());
	} catch (...) {
		return fail(diag, QR_ERR_INTERNAL, "", "unexpected exception");
	}
}

extern "C" qr_status
qr_gltf_scene_pivots(const qr_gltf *g, qr_vec3 *center, qr_vec3 *centroid,
    qr_gltf_diag *diag)
{
	try {
		static const double identity[16] = { 1, 0, 0, 0, 0, 1, 0, 0,
		    0, 0, 1, 0, 0, 0, 0, 1 };
		int64_t s = qr_gltf_default_scene(g);
		const uint32_t *roots = nullptr;
		size_t count = 0;
		Pivots pv;
		qr_status st;

		if (s < 0)
			s = 0;
		if (qr_gltf_count(g, QR_GLTF_SCENES) > 0) {
			if (qr_gltf_scene(g, (size_t)s, &roots, &count) != QR_OK)
				return QR_ERR_INTERNAL;
			for (size_t i = 0; i < count; i++)
				if ((st = add_node(g, roots[i], identity, &pv,
				    diag, 0)) != QR_OK)
					return st;
		}
		double c[3] = { 0, 0, 0 }, m[3] = { 0, 0, 0 };

		for (int k = 0; k < 3 && pv.count > 0; k++) {
			c[k] = pv.min[k] / 2 + pv.max[k] / 2;
			m[k] = (double)(pv.sum[k] / (long double)pv.count);
		}
		*center = qr_vec3{ c[0], c[1], c[2] };
		*centroid = qr_vec3{ m[0], m[1], m[2] };
		return QR_OK;
	} catch (const std::bad_alloc &) {
		return QR_ERR_NOMEM;
	} catch (...) {
		return fail(diag, QR_ERR_INTERNAL, "", "unexpected exception");
	}
}

extern "C" void
qr_gltf_output_free(qr_gltf_output *out)
{
	std::free(out->data);
	out->data = nullptr;
	out->len = 0;
}
