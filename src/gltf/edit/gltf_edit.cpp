// Accessor data edits and the helpers every mode shares; see
// gltf_edit.hpp.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "gltf_edit.hpp"
#include "gltf_internal.hpp"

namespace qrg {

bool
Xform::operator==(const Xform &o) const
{
	bool affine = op == Op::Affine || op == Op::AffineCubic;

	return op == o.op && unit == o.unit && flags == o.flags &&
	    (!affine || (t[0] == o.t[0] && t[1] == o.t[1] && t[2] == o.t[2]));
}

void
NewItems::flush(qrj::Document *doc) const
{
	if (items_.empty())
		return;
	const qrj::Value *a = doc->member(doc->root(), array_);

	if (a != nullptr && a->kind == qrj::Kind::Array) {
		for (const std::string &t : items_)
			doc->append(*a, t);
		return;
	}
	std::string list = "[";

	for (size_t i = 0; i < items_.size(); i++)
		list += (i > 0 ? "," : "") + items_[i];
	doc->add_member(doc->root(), array_, list + "]");
}

size_t
Context::add_buffer()
{
	buffers.emplace_back();
	buffers.back().changed = true;
	return buffers.size() - 1;
}

size_t
Buffer::append(const void *bytes, size_t n)
{
	while (tail.size() % 4 != 0)
		tail.push_back('\0');
	size_t at = tail_at() + tail.size();

	tail.append((const char *)bytes, n);
	changed = true;
	return at;
}

qr_status
Context::open(const qr_gltf *asset, unsigned char *bytes, size_t len,
    const qr_rotation *rotation, qr_diag *d)
{
	std::string error;
	size_t offset = 0;

	g = asset;
	rot = rotation;
	diag = d;
	std::string_view text((const char *)bytes, len);
	const qrj::Document *loaded = qr_gltf_document(asset, text);

	// The loader's index of the same text is shared, not made again.
	if (loaded != nullptr)
		doc = *loaded;
	else if (!doc.scan(text, RESCAN_DEPTH, &error, &offset))
		return fail_off(d, QR_ERR_PARSE, offset, "%s", error.c_str());
	nodes = NewItems("nodes", qr_gltf_count(g, QR_GLTF_NODES));
	views = NewItems("bufferViews", qr_gltf_count(g, QR_GLTF_BUFFER_VIEWS));
	accessors = NewItems("accessors", qr_gltf_count(g, QR_GLTF_ACCESSORS));
	new_buffers = NewItems("buffers", qr_gltf_count(g, QR_GLTF_BUFFERS));
	animations = NewItems("animations", qr_gltf_count(g,
	    QR_GLTF_ANIMATIONS));
	buffers.resize(qr_gltf_count(g, QR_GLTF_BUFFERS));
	node_changed.assign(qr_gltf_count(g, QR_GLTF_NODES), false);
	for (size_t b = 0; b < buffers.size(); b++) {
		qr_gltf_buffer_info info;

		if (qr_gltf_buffer(g, b, &info) != QR_OK)
			return QR_ERR_INTERNAL;
		// The loader's buffers are its own heap memory or the
		// caller's (writable) bytes; they are rotated where they are.
		buffers[b].data = const_cast<unsigned char *>(info.data);
		// A buffer without data (a meshopt fallback) still has its
		// declared length: what is appended goes after it.
		buffers[b].size = info.data != nullptr ?
		    (size_t)info.data_size : (size_t)info.byte_length;
		buffers[b].no_data = info.data == nullptr;
	}
	return QR_OK;
}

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

	for (size_t i = 0; i < n; i++)
		s += (i > 0 ? "," : "") + number(v[i]);
	return s + "]";
}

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

void
rotation_mat4(const qr_rotation *rot, double r[16], double rt[16])
{
	for (int i = 0; i < 16; i++)
		r[i] = rt[i] = i % 5 == 0 ? 1 : 0;
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) {
			r[j * 4 + i] = rot->r.m[i * 3 + j];
			rt[j * 4 + i] = rot->r.m[j * 3 + i];
		}
}

void
quat_left(const qr_rotation *rot, const double r[4], double out[4])
{
	struct qr_quat p = qr_quat_mul(rot->q,
	    qr_quat_make(r[3], r[0], r[1], r[2]));

	out[0] = p.x;
	out[1] = p.y;
	out[2] = p.z;
	out[3] = p.w;
	// A product of unit quaternions can round past 1 (q then q^-1
	// about x gave w = 1.0000000000000002, which glTF refuses).
	for (int i = 0; i < 4; i++)
		out[i] = std::fmin(1.0, std::fmax(-1.0, out[i]));
}

void
local_matrix(const LNode &n, double m[16], bool unit)
{
	if (n.has_matrix) {
		std::memcpy(m, n.matrix, sizeof(n.matrix));
		return;
	}
	double x = n.r[0], y = n.r[1], z = n.r[2], w = n.r[3];
	double norm = std::sqrt(x * x + y * y + z * z + w * w);

	if (unit && n.has_r && norm > 0) {
		x /= norm;
		y /= norm;
		z /= norm;
		w /= norm;
	}
	double r[9] = {
		1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y),
		2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x),
		2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)
	};

	for (int c = 0; c < 3; c++) {
		for (int row = 0; row < 3; row++)
			m[c * 4 + row] = r[c * 3 + row] * n.s[c];
		m[c * 4 + 3] = 0;
	}
	m[12] = n.t[0];
	m[13] = n.t[1];
	m[14] = n.t[2];
	m[15] = 1;
}

bool
identity_node(const LNode &n)
{
	static const double id[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0,
	    0, 0, 1 };
	double m[16];

	local_matrix(n, m);
	return std::memcmp(m, id, sizeof(m)) == 0;
}

double
norm_scale(uint32_t type)
{
	static const double scale[] = { 127, 255, 32767, 65535 };

	return scale[type - GL_BYTE];
}

double
type_min(uint32_t type)
{
	switch (type) {
	case GL_BYTE: return -128;
	case GL_SHORT: return -32768;
	default: return 0;
	}
}

double
type_max(uint32_t type)
{
	switch (type) {
	case GL_BYTE: return 127;
	case GL_UNSIGNED_BYTE: return 255;
	case GL_SHORT: return 32767;
	case GL_UNSIGNED_SHORT: return 65535;
	default: return 4294967295.0;
	}
}

void
store_value(uint32_t type, double v, unsigned char *p)
{
	switch (type) {
	case GL_BYTE: { int8_t x = (int8_t)v; std::memcpy(p, &x, 1); break; }
	case GL_UNSIGNED_BYTE: { uint8_t x = (uint8_t)v; *p = x; break; }
	case GL_SHORT: { int16_t x = (int16_t)v; std::memcpy(p, &x, 2); break; }
	case GL_UNSIGNED_SHORT: { uint16_t x = (uint16_t)v; std::memcpy(p, &x, 2);
		break; }
	case GL_UNSIGNED_INT: { uint32_t x = (uint32_t)v; std::memcpy(p, &x, 4);
		break; }
	default: { float x = (float)v; std::memcpy(p, &x, 4); break; }
	}
}

// The bytes one accessor part reads or writes: its job (SIZE_MAX: only
// read), where, and how (stride, element size, type, components).
struct Footprint {
	size_t		 job;
	uint32_t	 buffer;
	uint64_t	 start, end, stride, elem;
	uint32_t	 ctype, comps;
	uint64_t	 count;
};

namespace {

// The rotation matrix applied to xyz of v.
void
rotate3(const qr_rotation *rot, const double *in, double *out)
{
	const double *m = &rot->r.m[0 * 3 + 0];
	double x = in[0], y = in[1], z = in[2];

	for (int r = 0; r < 3; r++)
		out[r] = m[r * 3] * x + m[r * 3 + 1] * y + m[r * 3 + 2] * z;
}

// The operation of x on one element (n components, index k) in double.
void
apply_op(const qr_rotation *rot, const Xform &x, size_t k, const double *in,
    double *out, uint32_t n)
{
	std::memcpy(out, in, n * sizeof(double));
	switch (x.op) {
	case Op::None:
		break;
	case Op::Linear:
		rotate3(rot, in, out);
		break;
	case Op::Affine:
	case Op::AffineCubic:
		rotate3(rot, in, out);
		if (x.op == Op::Affine || k % 3 == 1)
			for (int i = 0; i < 3; i++)
				out[i] += x.t[i];
		break;
	case Op::QuatLeft:
		quat_left(rot, in, out);
		break;
	case Op::ScalePerm:
		for (int i = 0; i < 3; i++)
			out[i] = in[rot->perm[i]];
		break;
	case Op::Matrix: {
		uint8_t f = k < x.flags.size() ? x.flags[k] : 0;
		double r4[16], rt4[16], m[16];

		rotation_mat4(rot, r4, rt4);
		std::memcpy(m, in, sizeof(m));
		if (f & 2)
			mat4_mul(m, rt4, m);
		if (f & 1)
			mat4_mul(r4, m, m);
		std::memcpy(out, m, sizeof(m));
		break;
	}
	}
}

// Matrix components with column padding: offsets of the n logical
// components of an element.
void
component_offsets(const qr_gltf_accessor_info &a, uint32_t *off)
{
	uint32_t cs = a.component_size;

	if (a.components == 4 && std::strcmp(a.type, "MAT2") == 0 && cs == 1) {
		static const uint32_t m2[] = { 0, 1, 4, 5 };
		std::memcpy(off, m2, sizeof(m2));
		return;
	}
	if (a.components == 9 && cs < 4) {
		// MAT3 columns start on 4-byte boundaries.
		uint32_t col = cs == 1 ? 4 : 8;

		for (uint32_t i = 0; i < 9; i++)
			off[i] = (i / 3) * col + (i % 3) * cs;
		return;
	}
	for (uint32_t i = 0; i < a.components; i++)
		off[i] = i * cs;
}

} // namespace

double
component(const unsigned char *p, uint32_t type, int normalized)
{
	double v = load_value(type, p);

	if (!normalized || type < GL_BYTE || type > GL_UNSIGNED_SHORT)
		return v;
	return std::fmax(v / norm_scale(type), -1.0);
}

std::string
base64(const unsigned char *p, size_t n)
{
	static const char digits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZ"
	    "abcdefghijklmnopqrstuvwxyz0123456789+/";
	std::string s;

	s.reserve((n + 2) / 3 * 4);
	for (size_t i = 0; i < n; i += 3) {
		uint32_t v = (uint32_t)p[i] << 16;

		if (i + 1 < n)
			v |= (uint32_t)p[i + 1] << 8;
		if (i + 2 < n)
			v |= p[i + 2];
		s.push_back(digits[v >> 18 & 63]);
		s.push_back(digits[v >> 12 & 63]);
		s.push_back(i + 1 < n ? digits[v >> 6 & 63] : '=');
		s.push_back(i + 2 < n ? digits[v & 63] : '=');
	}
	return s;
}

// ---- AccessorEdits

qr_status
AccessorEdits::want_index(uint32_t a, const Xform &x, size_t *use)
{
	bool seen = false;

	*use = a;
	if (x.op == Op::None)
		return QR_OK;
	std::vector<size_t> &mine = jobs_of_[a];
	for (size_t k : mine) {
		const Job &j = jobs_[k];
		if (j.x == x) {
			*use = j.index;
			return QR_OK;
		}
		seen = seen || j.index == a;
	}
	if (!seen && kept_.count(a) == 0) {
		mine.push_back(jobs_.size());
		jobs_.push_back(Job{a, a, x, "", false, false, false, 0, false});
		return QR_OK;
	}
	const qrj::Value *v = c_->doc.at("/accessors/" + std::to_string(a));

	if (v == nullptr)
		return fail_at(c_->diag, QR_ERR_INTERNAL, "/accessors",
		    "accessor %u not found again", a);
	Job j{a, 0, x, std::string(c_->doc.text(*v)), false, false, false, 0,
	    false};

	j.index = c_->accessors.add("");	// its text is set by apply()
	*use = j.index;
	mine.push_back(jobs_.size());
	jobs_.push_back(std::move(j));
	return QR_OK;
}

qr_status
AccessorEdits::want(uint32_t a, const Xform &x, const std::string &consumer)
{
	size_t use;
	qr_status st = want_index(a, x, &use);

	if (st != QR_OK || use == a)
		return st;
	const qrj::Value *v = c_->doc.at(consumer);

	if (v == nullptr)
		return fail_at(c_->diag, QR_ERR_INTERNAL, consumer,
		    "consumer not found again");
	c_->doc.replace(*v, std::to_string(use));
	return QR_OK;
}

size_t
add_float_accessor(Context *c, size_t buffer, const std::vector<float> &v,
    size_t count, const char *type, const std::string &bounds)
{
	size_t at = c->buffers[buffer].append(v.data(), v.size() *
	    sizeof(float));
	size_t view = c->views.add("{\"buffer\":" + std::to_string(buffer) +
	    ",\"byteOffset\":" + std::to_string(at) + ",\"byteLength\":" +
	    std::to_string(v.size() * sizeof(float)) + "}");

	return c->accessors.add("{\"bufferView\":" + std::to_string(view) +
	    ",\"componentType\":5126,\"count\":" + std::to_string(count) +
	    ",\"type\":\"" + type + "\"" + bounds + "}");
}

size_t
AccessorEdits::add_matrices(const std::vector<float> &m, uint32_t buffer)
{
	return add_float_accessor(c_, buffer, m, m.size() / 16, "MAT4", "");
}

namespace {

using Part = AccessorEdits::Part;

// The base and sparse-values parts of accessor a, in buffer terms.
// Parts in EXT_meshopt_compression views are decoded; their "buffer" is
// then a number of their own for each view (no real buffer holds them).
qr_status
parts_of(Context *c, uint32_t a, qr_gltf_accessor_info *info, Part *base,
    Part *values, bool decode = true)
{
	const qr_gltf *g = c->g;

	if (qr_gltf_accessor(g, a, info) != QR_OK)
		return QR_ERR_INTERNAL;
	auto place = [&](int64_t view, uint64_t offset, const unsigned char *data,
	    Part *p) {
		qr_gltf_buffer_view_info v;
		const unsigned char *decoded;

		p->data = const_cast<unsigned char *>(data);
		if (view < 0 || qr_gltf_buffer_view(g, (size_t)view, &v) !=
		    QR_OK)
			return QR_OK;
		p->view = view;
		p->buffer = v.buffer;
		p->start = v.byte_offset + offset;
		if (!v.meshopt)
			return QR_OK;
		p->meshopt = view;
		p->buffer = 0x80000000u + (uint32_t)view;
		if (!decode)
			return QR_OK;
		qr_status st = meshopt_decoded(c, (size_t)view, &decoded);

		if (st != QR_OK)
			return st;
		p->meshopt = view;
		p->buffer = 0x80000000u + (uint32_t)view;
		p->start = offset;
		p->data = const_cast<unsigned char *>(decoded) + offset;
		return QR_OK;
	};
	qr_status st = place(info->buffer_view, info->byte_offset, info->data,
	    base);

	if (st != QR_OK)
		return st;
	base->count = base->data != nullptr ? info->count : 0;
	base->stride = info->stride;
	if (info->sparse_count > 0) {
		if ((st = place(info->sparse_values_view,
		    info->sparse_values_offset, info->sparse_values, values)) !=
		    QR_OK)
			return st;
		values->count = info->sparse_count;
		values->stride = info->element_size;
		if (info->sparse_indices == nullptr)
			return fail_at(c->diag, QR_ERR_UNSUPPORTED,
			    "/accessors/" + std::to_string(a) + "/sparse",
			    "sparse indices in a compressed view are not "
			    "read by this version");
	}
	return QR_OK;
}

bool
overlaps(const Footprint &a, const Footprint &b)
{
	return a.buffer == b.buffer && a.start < b.end && b.start < a.end;
}

// Interleaved and apart: the same stride, element windows that never
// meet.
bool
interleaved_apart(const Footprint &a, const Footprint &b)
{
	if (a.stride != b.stride || a.stride == 0)
		return false;
	uint64_t ra = a.start % a.stride, rb = b.start % a.stride;
	uint64_t d = (rb + a.stride - ra) % a.stride;	// b after a

	return d >= a.elem && a.stride - d >= b.elem;
}

bool
same_footprint(const Footprint &a, const Footprint &b)
{
	return a.start == b.start && a.stride == b.stride &&
	    a.elem == b.elem && a.count == b.count && a.ctype == b.ctype &&
	    a.comps == b.comps;
}

} // namespace

// Decides which jobs rotate in place, which share another job's bytes
// (alias) and which must first be copied to new storage (relocate): a
// job may write in place only bytes that nothing else reads in another
// way.
qr_status
AccessorEdits::footprints(std::vector<Footprint> *out)
{
	std::vector<Footprint> &fp = *out;
	size_t naccessors = qr_gltf_count(c_->g, QR_GLTF_ACCESSORS);
	std::vector<size_t> job_of(naccessors, SIZE_MAX);

	for (size_t j = 0; j < jobs_.size(); j++)
		if (jobs_[j].index < naccessors)
			job_of[jobs_[j].index] = j;
	// Parts in meshopt views are never written in place (their jobs
	// relocate), so they take no part here.
	auto add = [&](size_t job, const qr_gltf_accessor_info &info,
	    const Part &p, size_t count) {
		if (p.view < 0 || count == 0 || p.meshopt >= 0)
			return;
		fp.push_back(Footprint{job, p.buffer, p.start,
		    p.start + (count - 1) * p.stride + info.element_size,
		    p.stride, info.element_size, info.component_type,
		    info.components, count});
	};
	// Every accessor reads its bytes: untouched ones (job SIZE_MAX)
	// included, and sparse indices, which nothing transforms.
	for (size_t a = 0; a < naccessors; a++) {
		qr_gltf_accessor_info info;
		Part base, values;

		qr_status st = parts_of(c_, (uint32_t)a, &info, &base, &values,
		    job_of[a] != SIZE_MAX);

		if (st != QR_OK)
			return st;
		add(job_of[a], info, base, info.count);
		add(job_of[a], info, values, info.sparse_count);
		if (info.sparse_count > 0 && info.sparse_indices_view >= 0) {
			qr_gltf_buffer_view_info v;
			uint32_t is = info.sparse_index_type == GL_UNSIGNED_BYTE ?
			    1 : info.sparse_index_type == GL_UNSIGNED_SHORT ? 2 : 4;

			qr_gltf_buffer_view(c_->g,
			    (size_t)info.sparse_indices_view, &v);
			uint64_t s = v.byte_offset + info.sparse_indices_offset;

			fp.push_back(Footprint{SIZE_MAX, v.buffer, s,
			    s + info.sparse_count * is, is, is,
			    info.sparse_index_type, 1, info.sparse_count});
		}
	}
	// Whole views that hold other things are read as they are: images,
	// Draco streams, and the compressed bytes of meshopt views.
	auto whole = [&](uint32_t buffer, uint64_t start, uint64_t length) {
		if (length > 0)
			fp.push_back(Footprint{SIZE_MAX, buffer, start,
			    start + length, 0, length, 0, 1, 1});
	};
	auto view_bytes = [&](int64_t view) {
		qr_gltf_buffer_view_info v;

		if (view >= 0 && qr_gltf_buffer_view(c_->g, (size_t)view, &v) ==
		    QR_OK && !v.meshopt)
			whole(v.buffer, v.byte_offset, v.byte_length);
	};
	for (size_t i = 0; i < qr_gltf_count(c_->g, QR_GLTF_IMAGES); i++) {
		qr_gltf_image_info im;

		if (qr_gltf_image(c_->g, i, &im) == QR_OK)
			view_bytes(im.buffer_view);
	}
	for (size_t m = 0; m < qr_gltf_count(c_->g, QR_GLTF_MESHES); m++)
		for (size_t p = 0; p < qr_gltf_primitive_count(c_->g, m); p++) {
			qr_gltf_primitive_info pi;

			if (qr_gltf_primitive(c_->g, m, p, &pi) == QR_OK)
				view_bytes(pi.draco_buffer_view);
		}
	for (size_t v = 0; v < qr_gltf_count(c_->g, QR_GLTF_BUFFER_VIEWS); v++) {
		std::string e = "/bufferViews/" + std::to_string(v) +
		    "/extensions/EXT_meshopt_compression/";
		const qrj::Value *b = c_->doc.at(e + "buffer");
		const qrj::Value *o = c_->doc.at(e + "byteOffset");
		const qrj::Value *l = c_->doc.at(e + "byteLength");

		// The loader checked these numbers.
		if (b != nullptr && l != nullptr)
			whole((uint32_t)std::stoul(std::string(c_->doc.text(*b))),
			    o != nullptr ? std::stoull(std::string(
			    c_->doc.text(*o))) : 0,
			    std::stoull(std::string(c_->doc.text(*l))));
	}
	// Copies read the bytes of their source.
	for (size_t j = 0; j < jobs_.size(); j++) {
		if (jobs_[j].index < naccessors)
			continue;
		qr_gltf_accessor_info info;
		Part base, values;

		qr_status st;

		if ((st = parts_of(c_, jobs_[j].source, &info, &base, &values)) !=
		    QR_OK)
			return st;
		add(j, info, base, info.count);
		add(j, info, values, info.sparse_count);
	}
	return QR_OK;
}

qr_status
AccessorEdits::resolve_sharing()
{
	std::vector<Footprint> fp;
	qr_status st = footprints(&fp);

	if (st != QR_OK)
		return st;
	std::sort(fp.begin(), fp.end(), [](const Footprint &a,
	    const Footprint &b) {
		return a.buffer != b.buffer ? a.buffer < b.buffer :
		    a.start < b.start;
	});
	for (size_t i = 0; i < fp.size(); i++) {
		for (size_t k = i + 1; k < fp.size() && overlaps(fp[i], fp[k]);
		    k++) {
			Footprint &a = fp[i], &b = fp[k];
			Job *ja = a.job != SIZE_MAX ? &jobs_[a.job] : nullptr;
			Job *jb = b.job != SIZE_MAX ? &jobs_[b.job] : nullptr;

			if (ja == jb || interleaved_apart(a, b))
				continue;
			if (ja != nullptr && ja->relocate)
				ja = nullptr, a.job = SIZE_MAX;
			if (jb != nullptr && jb->relocate)
				jb = nullptr, b.job = SIZE_MAX;
			if (ja == nullptr && jb == nullptr)
				continue;	// both only read
			if (ja != nullptr && jb != nullptr && ja->x == jb->x &&
			    same_footprint(a, b) && !ja->alias && !jb->alias) {
				jb->alias = true;	// a's rotation does it
				jb->master = a.job;
				continue;
			}
			if (ja != nullptr && jb != nullptr && ja->alias &&
			    jb->alias)
				continue;
			// Somebody reads these bytes another way: the later
			// writer (or the only one) moves to new storage.
			Job *moving = jb != nullptr ? jb : ja;

			moving->relocate = true;
			moving->alias = false;
		}
	}
	return QR_OK;
}

namespace {

// Reads element k of a part into v (n logical components).
void
load_element(const qr_gltf_accessor_info &info, const uint32_t *off,
    const unsigned char *e, double *v)
{
	for (uint32_t i = 0; i < info.components; i++)
		v[i] = component(e + off[i], info.component_type,
		    info.normalized);
}

// The integer code nearest x for a quantized component.
double
encode(uint32_t type, int normalized, double x)
{
	double s = normalized ? norm_scale(type) : 1;

	return std::nearbyint(x * s);
}

bool
fits(uint32_t type, int normalized, double code)
{
	double lo = normalized && (type == GL_BYTE || type == GL_SHORT) ?
	    -norm_scale(type) : type_min(type);

	return code >= lo && code <= type_max(type);
}

// Quantized unit vectors: rounding each component can leave |v| outside
// the validator's tolerance; picks among the neighbouring codes the one
// nearest in direction whose length is within it.
void
unit_codes(uint32_t type, const double *want, double *code)
{
	const double tol = 0.005;
	double s = norm_scale(type), best = -2;
	double len = std::sqrt(code[0] * code[0] + code[1] * code[1] +
	    code[2] * code[2]) / s;

	if (std::fabs(len - 1) <= tol)
		return;
	double lo[3], pick[3];

	for (int i = 0; i < 3; i++)
		lo[i] = std::floor(want[i] * s);
	std::memcpy(pick, code, sizeof(pick));
	for (int m = 0; m < 8; m++) {
		double c[3], n2 = 0, dot = 0;

		for (int i = 0; i < 3; i++) {
			c[i] = lo[i] + (m >> i & 1);
			n2 += c[i] * c[i];
			dot += c[i] * want[i];
		}
		double l = std::sqrt(n2);

		if (l == 0 || std::fabs(l / s - 1) > tol || !fits(type, 1, c[0]) ||
		    !fits(type, 1, c[1]) || !fits(type, 1, c[2]))
			continue;
		if (dot / l > best) {
			best = dot / l;
			std::memcpy(pick, c, sizeof(pick));
		}
	}
	std::memcpy(code, pick, sizeof(pick));
}

} // namespace

namespace {

// The stored integer codes of element e where x only moves them: a tangent's
// (or a conjugated quaternion's) w is kept as stored under any rotation, and
// a signed axis permutation moves and negates the xyz codes themselves, as
// exact rotations move stored values.  That is exact, so no code is
// re-chosen, not even one whose length is outside the unit tolerance
// (choosing a neighbouring code of valid length is for the rotations that
// round).  Overwrites those entries of code.
void
moved_codes(const qr_rotation *rot, const Xform &x, uint32_t type,
    int normalized, const unsigned char *e, const uint32_t *off, uint32_t n,
    double *code)
{
	bool moves = x.op == Op::Linear || ((x.op == Op::Affine ||
	    x.op == Op::AffineCubic) && x.t[0] == 0 && x.t[1] == 0 &&
	    x.t[2] == 0);

	if (!moves || n < 3 || n > 4)
		return;
	double stored[4];

	for (uint32_t i = 0; i < n; i++)
		stored[i] = load_value(type, e + off[i]);
	if (n == 4)
		code[3] = stored[3];
	if (!rot->is_permutation)
		return;
	for (int i = 0; i < 3; i++) {
		double c = stored[rot->perm[i]];

		// The most negative code of a signed normalized type (-128,
		// -32768) means -1.0, just like -127 and -32767: its negation
		// is +1.0, the largest code (+127, +32767), exactly -- not 128,
		// which does not fit.  (Non-normalized codes whose negation
		// does not fit were widened to float by check_fit.)
		if (rot->sign[i] < 0)
			c = normalized && c < -norm_scale(type) ?
			    norm_scale(type) : -c;
		code[i] = c;
	}
}

} // namespace

namespace {

// Element size and stride of a part's relocated copy: floats when
// widened; vertex attributes (the base) keep 4-byte alignment.
size_t
copy_elem(bool widen, const qr_gltf_accessor_info &info)
{
	return widen ? 4 * (size_t)info.components : info.element_size;
}

size_t
copy_stride(bool widen, const qr_gltf_accessor_info &info, int which)
{
	size_t elem = copy_elem(widen, info);

	return which == 0 ? (elem + 3) & ~(size_t)3 : elem;
}

// Offsets of the components as the job's data is stored: the accessor's,
// or packed floats when widened.
void
stored_offsets(bool widen, const qr_gltf_accessor_info &info, uint32_t *off)
{
	component_offsets(info, off);
	for (uint32_t i = 0; widen && i < info.components; i++)
		off[i] = 4 * i;
}

} // namespace

// Integer data: does every transformed value fit the type?  If not the
// job is widened to float (and relocated).
qr_status
AccessorEdits::check_fit(Job *j)
{
	qr_gltf_accessor_info info;
	Part base, values;
	qr_status st;

	if ((st = parts_of(c_, j->source, &info, &base, &values)) !=
	    QR_OK)
		return st;
	bool affine = j->x.op == Op::Affine || j->x.op == Op::AffineCubic;

	// Compressed data is decoded, rotated, and encoded into a new view.
	if (base.meshopt >= 0 || values.meshopt >= 0) {
		j->relocate = true;
		for (const Part *p : { &base, &values })
			for (size_t k = 0; info.component_type == GL_FLOAT &&
			    k < p->count; k++)
				for (uint32_t i = 0; i < info.components; i++) {
					float f;

					std::memcpy(&f, p->data + k * p->stride +
					    4 * i, 4);
					if (!std::isfinite(f))
						return fail_at(c_->diag,
						    QR_ERR_PARSE, "/accessors/" +
						    std::to_string(j->source),
						    "element %zu is not finite "
						    "(decoded from "
						    "EXT_meshopt_compression)", k);
				}
	}
	if (info.buffer_view < 0 && affine && (j->x.t[0] != 0 ||
	    j->x.t[1] != 0 || j->x.t[2] != 0))
		j->materialize = j->relocate = true;
	if (info.component_type == GL_FLOAT)
		return QR_OK;
	uint32_t off[16];
	double v[16] = { 0 }, out[16];

	component_offsets(info, off);
	if (j->materialize) {
		// Every element is zero: one stands for all.
		for (uint32_t i = 0; i < info.components; i++)
			v[i] = 0;
		apply_op(c_->rot, j->x, 1, v, out, info.components);
		for (uint32_t i = 0; i < info.components; i++)
			if (!fits(info.component_type, info.normalized,
			    encode(info.component_type, info.normalized,
			    out[i])))
				j->widen = true;
	}
	for (const Part *p : { &base, &values })
		for (size_t k = 0; k < p->count && !j->widen; k++) {
			load_element(info, off, p->data + k * p->stride, v);
			apply_op(c_->rot, j->x, k, v, out, info.components);
			for (uint32_t i = 0; i < info.components; i++)
				if (!fits(info.component_type, info.normalized,
				    encode(info.component_type,
				    info.normalized, out[i])))
					j->widen = true;
		}
	if (j->widen && info.sparse_count > 0)
		return fail_at(c_->diag, QR_ERR_UNSUPPORTED, "/accessors/" +
		    std::to_string(j->source), "rotated sparse quantized "
		    "values do not fit their type; widening sparse data is "
		    "not supported");
	if (j->widen)
		j->relocate = true;
	return QR_OK;
}

// Copies the job's elements to new storage at the end of their buffer
// (as floats when widened); the job then transforms the copy.
namespace {

// Where in a buffer without data (a meshopt fallback, never read) the
// view replacing v puts its n bytes: v's own range when they fit in it,
// else the buffer's start, the buffer's byteLength grown only when it
// is shorter than n.
size_t
fallback_range(Buffer *buf, const qr_gltf_buffer_view_info &v, size_t n)
{
	if (n <= v.byte_length)
		return (size_t)v.byte_offset;
	if (n > buf->size)
		buf->need = std::max(buf->need, n);
	return 0;
}

} // namespace

bool
AccessorEdits::takes_view(const Job &j, size_t view)
{
	if (view_names_.empty())
		view_names_ = names_of_views(c_->doc,
		    qr_gltf_count(c_->g, QR_GLTF_BUFFER_VIEWS));
	return j.index == j.source && extensions_all_known(c_) &&
	    view_names_[view] == 1 && c_->moved.count(view) == 0;
}

qr_status
AccessorEdits::relocate(Job *j)
{
	qr_gltf_accessor_info info;
	Part base, values;
	qr_status st;
	size_t ji = (size_t)(j - jobs_.data());

	if ((st = parts_of(c_, j->source, &info, &base, &values)) !=
	    QR_OK)
		return st;
	uint32_t off[16];

	component_offsets(info, off);
	for (int which = 0; which < 2; which++) {
		Part p = which == 0 ? base : values;
		qr_gltf_buffer_view_info v{};

		if (which == 0 && j->materialize) {
			// Zeros no view holds: written out, to be moved.
			p.count = info.count;
			p.buffer = values.data != nullptr ? values.buffer :
			    c_->buffers.empty() ? c_->add_buffer() : 0;
		} else if (p.data == nullptr || p.count == 0) {
			continue;
		} else {
			qr_gltf_buffer_view(c_->g, (size_t)p.view, &v);
		}
		size_t elem = copy_elem(j->widen, info);
		size_t stride = copy_stride(j->widen, info, which);
		std::string bytes(p.count * stride, '\0');

		for (size_t k = 0; k < p.count && p.data != nullptr; k++) {
			const unsigned char *e = p.data + k * p.stride;
			unsigned char *d = (unsigned char *)&bytes[k * stride];

			if (!j->widen) {
				std::memcpy(d, e, info.element_size);
				continue;
			}
			double val[16];

			load_element(info, off, e, val);
			for (uint32_t i = 0; i < info.components; i++)
				store_value(GL_FLOAT, val[i], d + 4 * i);
		}
		// A decoded part goes to the buffer its view names (for
		// meshopt, the fallback buffer), to be compressed later.
		if (p.meshopt >= 0)
			p.buffer = v.buffer;
		Buffer &buf = c_->buffers[p.buffer];
		size_t at = buf.append(bytes.data(), bytes.size());
		size_t view_at = buf.no_data ? fallback_range(&buf, v,
		    bytes.size()) : at;
		bool strided = which == 0 && (stride != elem ||
		    v.byte_stride != 0);
		size_t index;

		if (p.meshopt >= 0 && takes_view(*j, (size_t)p.meshopt)) {
			// The meshopt view itself takes the data (and, in
			// recompress(), its stream): its old bytes become
			// unreferenced.
			index = (size_t)p.meshopt;
			c_->moved[index] = std::make_pair(view_at, bytes.size());
			buf.recoded = true;
			if (strided)
				set_member(&c_->doc, *c_->doc.at("/bufferViews/" +
				    std::to_string(index)), "byteStride",
				    std::to_string(stride));
		} else {
			std::string view = "{\"buffer\":" +
			    std::to_string(p.buffer) + ",\"byteOffset\":" +
			    std::to_string(view_at) + ",\"byteLength\":" +
			    std::to_string(bytes.size());

			if (strided)
				view += ",\"byteStride\":" + std::to_string(stride);
			if (which == 0 && v.target != 0)
				view += ",\"target\":" + std::to_string(v.target);
			index = c_->views.add(p.meshopt >= 0 ? view : view + "}");
		}
		(which == 0 ? base_view_ : values_view_)[ji] = (int64_t)index;
		reloc_from_[ji][which] = p.meshopt;
		reloc_view_[ji][which] = (int64_t)index;
		reloc_at_[ji][which] = at;
		reloc_buf_[ji][which] = p.buffer;
	}
	return QR_OK;
}

// A part as the job transforms it: where it was, or its relocated copy
// at the end of a buffer.
AccessorEdits::Part
AccessorEdits::located(const Job &j, const qr_gltf_accessor_info &info,
    Part p, int which) const
{
	size_t ji = (size_t)(&j - jobs_.data());

	if (!j.relocate || (p.data == nullptr && !(which == 0 &&
	    j.materialize)))
		return p;
	Buffer &buf = c_->buffers[reloc_buf_[ji][which]];

	p.buffer = reloc_buf_[ji][which];
	p.count = which == 0 ? info.count : info.sparse_count;
	p.data = (unsigned char *)&buf.tail[reloc_at_[ji][which] -
	    buf.tail_at()];
	p.stride = copy_stride(j.widen, info, which);
	return p;
}

// Transforms the job's bytes where they are (the original, or the
// relocated copy at the end of the buffer).
qr_status
AccessorEdits::transform(Job *j)
{
	qr_gltf_accessor_info info;
	Part base, values;
	qr_status st;

	if ((st = parts_of(c_, j->source, &info, &base, &values)) !=
	    QR_OK)
		return st;
	uint32_t ctype = j->widen ? GL_FLOAT : info.component_type;
	uint32_t off[16];

	stored_offsets(j->widen, info, off);
	bool counted = false;	// in the report
	for (int which = 0; which < 2; which++) {
		Part p = located(*j, info, which == 0 ? base : values, which);

		if (p.data == nullptr || p.count == 0)
			continue;
		c_->buffers[p.buffer].changed = true;
		if (!counted) {
			counted = true;
			c_->report.accessors++;
			c_->report.elements += info.count;
			c_->report.widened += j->widen;
		}
		bool vec = info.components >= 3 && (info.components <= 4);

		if (ctype == GL_FLOAT && vec && (j->x.op == Op::Linear ||
		    j->x.op == Op::Affine ||
		    (j->x.op == Op::AffineCubic && which == 0))) {
			qr_rotation r = *c_->rot;

			std::memcpy(r.t, j->x.t, sizeof(r.t));
			if (j->x.op == Op::Linear) {
				qr_rotate(&r, QR_DIRECTIONS, QR_F32, p.data,
				    p.count, p.stride);
			} else if (j->x.op == Op::Affine) {
				qr_rotate(&r, QR_POINTS, QR_F32, p.data,
				    p.count, p.stride);
			} else {
				// Triplets: in-tangent, value, out-tangent.
				size_t n = p.count / 3;

				qr_rotate(&r, QR_DIRECTIONS, QR_F32, p.data, n,
				    3 * p.stride);
				qr_rotate(&r, QR_POINTS, QR_F32,
				    p.data + p.stride, n, 3 * p.stride);
				qr_rotate(&r, QR_DIRECTIONS, QR_F32,
				    p.data + 2 * p.stride, n, 3 * p.stride);
			}
			continue;
		}
		for (size_t k = 0; k < p.count; k++) {
			unsigned char *e = p.data + k * p.stride;
			double v[16] = { 0 }, out[16];

			for (uint32_t i = 0; i < info.components; i++)
				v[i] = component(e + off[i], ctype,
				    j->widen ? 0 : info.normalized);
			apply_op(c_->rot, j->x, which == 0 ? k :
			    (size_t)load_value(info.sparse_index_type,
			    info.sparse_indices + k *
			    (info.sparse_index_type == GL_UNSIGNED_BYTE ? 1 :
			    info.sparse_index_type == GL_UNSIGNED_SHORT ? 2 : 4)),
			    v, out, info.components);
			if (ctype == GL_FLOAT) {
				for (uint32_t i = 0; i < info.components; i++)
					store_value(GL_FLOAT, out[i], e + off[i]);
				continue;
			}
			double code[16];

			for (uint32_t i = 0; i < info.components; i++)
				code[i] = encode(ctype, info.normalized, out[i]);
			if (j->x.unit && info.normalized && vec)
				unit_codes(ctype, out, code);
			moved_codes(c_->rot, j->x, ctype, info.normalized, e, off,
			    info.components, code);
			for (uint32_t i = 0; i < info.components; i++)
				store_value(ctype, code[i], e + off[i]);
		}
	}
	return QR_OK;
}

// Relocated parts that came from EXT_meshopt_compression views are
// compressed again, into a view that keeps the extension.
qr_status
AccessorEdits::recompress(Job *j)
{
	size_t ji = (size_t)(j - jobs_.data());
	qr_gltf_accessor_info info;
	Part base, values;
	qr_status st;

	if ((st = parts_of(c_, j->source, &info, &base, &values)) != QR_OK)
		return st;
	for (int which = 0; which < 2; which++) {
		int64_t from = reloc_from_[ji][which];

		if (from < 0)
			continue;
		Part p = located(*j, info, which == 0 ? base : values, which);

		if (p.stride % 4 != 0 || p.stride > 256)
			return fail_at(c_->diag, QR_ERR_UNSUPPORTED,
			    "/accessors/" + std::to_string(j->source),
			    "rotated elements of %zu bytes cannot be "
			    "compressed again", p.stride);
		std::vector<unsigned char> copy(p.data, p.data +
		    p.count * p.stride);
		size_t view = (size_t)reloc_view_[ji][which];
		std::string ext;

		bool in_place = view == (size_t)from;

		if ((st = meshopt_encoded(c_, (size_t)from, copy.data(),
		    p.count, p.stride, in_place, &ext)) != QR_OK)
			return st;
		if (!in_place)
			c_->views.set(view, c_->views.get(view) +
			    ",\"extensions\":{\"EXT_meshopt_compression\":" +
			    ext + "}}");
		c_->report.meshopt++;
	}
	return QR_OK;
}

// The least and greatest of each of the first n (<= N) float components
// of count (> 0) elements stride bytes apart at p, into lo and hi.  Packed
// data goes four elements at a time through fixed-size arrays, a loop the
// compiler vectorizes.
template <uint32_t N>
static void
float_bounds(const unsigned char *p, size_t count, size_t stride,
    float lo[], float hi[], uint32_t n)
{
	float l[4 * N], h[4 * N];
	size_t k = 0;

	for (uint32_t i = 0; i < 4 * N; i++) {
		std::memcpy(&l[i], p + 4 * (i % n), 4);
		h[i] = l[i];
	}
	if (n == N && stride == 4 * N)
		for (; k + 4 <= count; k += 4)
			for (uint32_t i = 0; i < 4 * N; i++) {
				float v;

				std::memcpy(&v, p + 4 * N * k + 4 * i, 4);
				l[i] = v < l[i] ? v : l[i];
				h[i] = v > h[i] ? v : h[i];
			}
	for (; k < count; k++)
		for (uint32_t i = 0; i < n; i++) {
			float v;

			std::memcpy(&v, p + k * stride + 4 * i, 4);
			l[i] = v < l[i] ? v : l[i];
			h[i] = v > h[i] ? v : h[i];
		}
	for (uint32_t i = 0; i < n; i++) {
		lo[i] = l[i];
		hi[i] = h[i];
		for (uint32_t j = i + n; j < 4 * N && n == N; j += n) {
			lo[i] = l[j] < lo[i] ? l[j] : lo[i];
			hi[i] = h[j] > hi[i] ? h[j] : hi[i];
		}
	}
}

// min and max of the stored values after the transform (sparse values
// substituted), as JSON arrays.
qr_status
AccessorEdits::bounds(const Job &j, std::string *min, std::string *max)
{
	qr_gltf_accessor_info info;
	Part base, values;
	qr_status st;

	if ((st = parts_of(c_, j.source, &info, &base, &values)) !=
	    QR_OK)
		return st;
	uint32_t ctype = j.widen ? GL_FLOAT : info.component_type;
	uint32_t off[16];
	double lo[16], hi[16];

	stored_offsets(j.widen, info, off);
	base = located(j, info, base, 0);
	values = located(j, info, values, 1);
	for (uint32_t i = 0; i < info.components; i++) {
		lo[i] = INFINITY;
		hi[i] = -INFINITY;
	}
	uint32_t is = info.sparse_index_type == GL_UNSIGNED_BYTE ? 1 :
	    info.sparse_index_type == GL_UNSIGNED_SHORT ? 2 : 4;
	size_t s = 0;

	// Plain float data, the common case: loads without conversions.
	// Values are finite (the loader refuses NaN and infinities).
	if (ctype == GL_FLOAT && values.count == 0 && base.data != nullptr &&
	    info.count > 0) {
		float flo[16], fhi[16];

		// One loop per element size up to VEC4; matrices share one.
		static void (*const by_size[5])(const unsigned char *, size_t,
		    size_t, float *, float *, uint32_t) = {float_bounds<16>,
		    float_bounds<1>, float_bounds<2>, float_bounds<3>,
		    float_bounds<4>};

		by_size[info.components <= 4 ? info.components : 0](base.data,
		    info.count, base.stride, flo, fhi, info.components);
		for (uint32_t i = 0; i < info.components; i++) {
			lo[i] = flo[i];
			hi[i] = fhi[i];
		}
		s = SIZE_MAX;	// done
	}
	for (size_t k = 0; k < info.count && s != SIZE_MAX; k++) {
		const unsigned char *e = base.data != nullptr ?
		    base.data + k * base.stride : nullptr;

		if (s < values.count && (size_t)load_value(
		    info.sparse_index_type, info.sparse_indices + s * is) == k)
			e = values.data + s++ * values.stride;
		for (uint32_t i = 0; i < info.components; i++) {
			double v = e != nullptr ? load_value(ctype, e + off[i]) : 0;

			lo[i] = std::fmin(lo[i], v);
			hi[i] = std::fmax(hi[i], v);
		}
	}
	*min = number_list(lo, info.components);
	*max = number_list(hi, info.components);
	return QR_OK;
}

qr_status
AccessorEdits::edit_json(Job *j)
{
	size_t ji = (size_t)(j - jobs_.data());
	qrj::Document sub;
	qrj::Document *d = &c_->doc;
	const qrj::Value *acc;
	std::string text = j->text, min, max;
	qr_status st;

	if (j->index >= qr_gltf_count(c_->g, QR_GLTF_ACCESSORS)) {
		std::string error;
		size_t offset;

		if (!sub.scan(text, RESCAN_DEPTH, &error, &offset))
			return QR_ERR_INTERNAL;
		d = &sub;
		acc = &sub.root();
	} else {
		acc = d->at("/accessors/" + std::to_string(j->index));
	}
	if (acc == nullptr)
		return QR_ERR_INTERNAL;
	auto set = [&](const qrj::Value *obj, const char *key,
	    const std::string &value, bool add) {
		const qrj::Value *m = obj != nullptr ? d->member(*obj, key) :
		    nullptr;

		if (m != nullptr)
			d->replace(*m, value);
		else if (obj != nullptr && add)
			d->add_member(*obj, key, value);
	};
	if (base_view_[ji] >= 0) {
		set(acc, "bufferView", std::to_string(base_view_[ji]), true);
		set(acc, "byteOffset", "0", false);
	}
	if (values_view_[ji] >= 0) {
		const qrj::Value *sp = d->member(*acc, "sparse");
		const qrj::Value *vals = sp != nullptr ?
		    d->member(*sp, "values") : nullptr;

		set(vals, "bufferView", std::to_string(values_view_[ji]), true);
		set(vals, "byteOffset", "0", false);
	}
	if (j->widen) {
		set(acc, "componentType", "5126", true);
		d->remove_member(*acc, "normalized");
	}
	if (d->member(*acc, "min") != nullptr ||
	    d->member(*acc, "max") != nullptr) {
		if ((st = bounds(*j, &min, &max)) != QR_OK)
			return st;
		set(acc, "min", min, false);
		set(acc, "max", max, false);
	}
	if (d == &sub)
		c_->accessors.set(j->index, sub.apply());
	return QR_OK;
}

qr_status
AccessorEdits::apply()
{
	qr_status st;

	base_view_.assign(jobs_.size(), -1);
	values_view_.assign(jobs_.size(), -1);
	reloc_at_.assign(jobs_.size(), { 0, 0 });
	reloc_buf_.assign(jobs_.size(), { 0, 0 });
	reloc_from_.assign(jobs_.size(), { -1, -1 });
	reloc_view_.assign(jobs_.size(), { -1, -1 });
	if ((st = resolve_sharing()) != QR_OK)
		return st;
	for (Job &j : jobs_)
		if (!j.alias && (st = check_fit(&j)) != QR_OK)
			return st;
	// An alias whose master moves must move too.
	for (bool again = true; again;) {
		again = false;
		for (Job &j : jobs_)
			if (j.alias && jobs_[j.master].relocate) {
				j.alias = false;
				j.relocate = again = true;
				if ((st = check_fit(&j)) != QR_OK)
					return st;
			}
	}
	// Copies first, from the bytes as they were.
	for (Job &j : jobs_)
		if (j.relocate && (st = relocate(&j)) != QR_OK)
			return st;
	for (Job &j : jobs_)
		if (!j.alias && (st = transform(&j)) != QR_OK)
			return st;
	for (Job &j : jobs_)
		if ((st = recompress(&j)) != QR_OK)
			return st;
	for (Job &j : jobs_)
		if ((st = edit_json(&j)) != QR_OK)
			return st;
	return QR_OK;
}

// Rule 1: POSITION, NORMAL, TANGENT and their morph-target deltas.
qr_status
want_mesh(Context *c, AccessorEdits *e, size_t m, const double *t)
{
	size_t prims = qr_gltf_primitive_count(c->g, m);
	static const char *const semantics[] = { "POSITION", "NORMAL",
	    "TANGENT" };
	qr_status st;

	for (size_t p = 0; p < prims; p++) {
		qr_gltf_primitive_info pi;
		std::string pp = "/meshes/" + std::to_string(m) +
		    "/primitives/" + std::to_string(p);

		if (qr_gltf_primitive(c->g, m, p, &pi) != QR_OK)
			return QR_ERR_INTERNAL;
		if (pi.draco_buffer_view >= 0 &&
		    (st = rotate_draco(c, m, p, t)) != QR_OK)
			return st;
		for (int64_t k = -1; k < (int64_t)pi.target_count; k++)
			for (const char *s : semantics) {
				int64_t a = qr_gltf_find_attribute(c->g, m, p,
				    k, s);
				Xform x;

				qr_gltf_accessor_info ai;

				// Draco data is rotated above; only fallback
				// accessors that hold data are rotated here.
				if (a < 0 || (pi.draco_buffer_view >= 0 &&
				    (qr_gltf_accessor(c->g, (size_t)a, &ai) !=
				    QR_OK || ai.buffer_view < 0)))
					continue;
				bool position = std::strcmp(s, "POSITION") == 0;

				x.op = position && k < 0 && t != nullptr ?
				    Op::Affine : Op::Linear;
				if (x.op == Op::Affine)
					std::memcpy(x.t, t, sizeof(x.t));
				x.unit = k < 0 && !position;
				std::string consumer = k < 0 ?
				    ptr_key(pp + "/attributes", s) :
				    ptr_key(pp + "/targets/" + std::to_string(k),
				    s);

				if ((st = e->want((uint32_t)a, x, consumer)) !=
				    QR_OK)
					return st;
			}
	}
	return QR_OK;
}

} // namespace qrg
