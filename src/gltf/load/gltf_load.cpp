// The C interface of include/quatrot/gltf.h: loading in order (see
// gltf_internal.hpp), buffers, and the accessors.  Every extern "C"
// function that can meet an exception catches it here: std::bad_alloc
// becomes QR_ERR_NOMEM, anything else QR_ERR_INTERNAL with its what().
#include <cstdio>
#include <cstring>
#include <memory>
#include <new>

#include <sys/stat.h>

#include "gltf_internal.hpp"

namespace qrg {

Limits
limits_from(const qr_limits *l)
{
	Limits r;
	r.input = qr_limit_get(l, QR_LIMIT_INPUT);
	r.json = qr_limit_get(l, QR_LIMIT_JSON);
	r.buffer = qr_limit_get(l, QR_LIMIT_BUFFER);
	r.total = qr_limit_get(l, QR_LIMIT_BUFFERS);
	r.data_uri = qr_limit_get(l, QR_LIMIT_DATA_URI);
	r.accessor = qr_limit_get(l, QR_LIMIT_ACCESSOR);
	r.draco_ratio = qr_limit_get(l, QR_LIMIT_DRACO_RATIO);
	r.draco_symbols = qr_limit_get(l, QR_LIMIT_DRACO_SYMBOLS);
	r.meshopt_ratio = qr_limit_get(l, QR_LIMIT_MESHOPT_RATIO);
	r.depth = (uint32_t)qr_limit_get(l, QR_LIMIT_JSON_DEPTH);
	r.node_depth = (uint32_t)qr_limit_get(l, QR_LIMIT_NODE_DEPTH);
	return r;
}

namespace {

// d->msg = "PLACE: TEXT", truncated to fit; allocates nothing (it runs
// in the std::bad_alloc handler too).
void
vset(qr_diag *d, const char *place, const char *fmt, va_list ap)
{
	size_t cap = sizeof(d->msg) - 1;
	size_t n = std::strlen(place);
	if (n > cap / 2)
		n = cap / 2;
	std::memcpy(d->msg, place, n);
	d->msg[n++] = ':';
	d->msg[n++] = ' ';
	vsnprintf(d->msg + n, sizeof(d->msg) - n, fmt, ap);
}

} // namespace

qr_status
fail_at(qr_diag *d, qr_status s, const std::string &ptr,
    const char *fmt, ...)
{
	if (d == nullptr)
		return s;
	va_list ap;
	va_start(ap, fmt);
	vset(d, ptr.empty() ? "JSON document" : ptr.c_str(), fmt, ap);
	va_end(ap);
	snprintf(d->pointer, sizeof(d->pointer), "%s", ptr.c_str());
	d->offset = 0;
	d->has_offset = 0;
	d->limit = QR_LIMIT_NONE;
	return s;
}

qr_status
fail_limit(qr_diag *d, qr_limit id, uint64_t max, const std::string &ptr,
    const char *fmt, ...)
{
	if (d == nullptr)
		return QR_ERR_UNSUPPORTED;
	char what[384], msg[448];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(what, sizeof(what), fmt, ap);
	va_end(ap);
	qr_limit_message(msg, sizeof(msg), id, max, what);
	fail_at(d, QR_ERR_UNSUPPORTED, ptr, "%s", msg);
	d->limit = id;
	return QR_ERR_UNSUPPORTED;
}

qr_status
fail_off(qr_diag *d, qr_status s, uint64_t off, const char *fmt, ...)
{
	if (d == nullptr)
		return s;
	char place[32];
	snprintf(place, sizeof(place), "byte %llu", (unsigned long long)off);
	va_list ap;
	va_start(ap, fmt);
	vset(d, place, fmt, ap);
	va_end(ap);
	d->pointer[0] = '\0';
	d->offset = off;
	d->has_offset = 1;
	d->limit = QR_LIMIT_NONE;
	return s;
}

std::string
ptr_key(const std::string &base, const std::string &key)
{
	std::string p = base + "/";
	for (char c : key) {
		if (c == '~')
			p += "~0";
		else if (c == '/')
			p += "~1";
		else
			p += c;
	}
	return p;
}

std::string
ptr_idx(const std::string &base, uint64_t i)
{
	return base + "/" + std::to_string(i);
}

namespace {

// Reads every buffer quatrot will use, within the limits.
qr_status
load_buffers(Layout &lay, const GlbParts &parts, const Resolver &res,
    const Limits &lim, std::vector<std::vector<unsigned char>> *out,
    qr_diag *d)
{
	uint64_t total = 0;

	out->resize(lay.buffers.size());
	for (size_t i = 0; i < lay.buffers.size(); i++) {
		LBuffer &b = lay.buffers[i];
		std::vector<unsigned char> &v = (*out)[i];
		std::string ptr = ptr_key(ptr_idx("/buffers", i), "uri");
		uint64_t room = lim.total - total;
		switch (b.source) {
		case QR_GLTF_SOURCE_NONE:
			break;
		case QR_GLTF_SOURCE_GLB:
			// Used in place, never copied: counted, not read.
			if (parts.bin_len > room)
				return fail_limit(d, QR_LIMIT_BUFFERS,
				    lim.total, ptr_idx("/buffers", i),
				    "%llu more bytes of buffers",
				    (unsigned long long)parts.bin_len);
			total += parts.bin_len;
			break;
		case QR_GLTF_SOURCE_DATA:
			if (b.data_size > room)
				return fail_limit(d, QR_LIMIT_BUFFERS,
				    lim.total, ptr, "%llu more bytes of "
				    "buffers",
				    (unsigned long long)b.data_size);
			base64_decode(b.uri.data() + b.ref.payload,
			    b.uri.size() - b.ref.payload, &v);
			break;
		case QR_GLTF_SOURCE_FILE: {
			std::string why;
			uint64_t max = std::min(lim.buffer, room);
			qr_status st = res.read(b.ref.path, b.byte_length, max,
			    &v, &b.path, &why);
			if (st == QR_ERR_UNSUPPORTED && max == lim.buffer)
				return fail_limit(d, QR_LIMIT_BUFFER, lim.buffer,
				    ptr, "\"%s\": %s", b.uri.c_str(),
				    why.c_str());
			if (st == QR_ERR_UNSUPPORTED)
				return fail_limit(d, QR_LIMIT_BUFFERS, lim.total,
				    ptr, "\"%s\": %s more bytes of buffers",
				    b.uri.c_str(), why.c_str());
			if (st != QR_OK)
				return fail_at(d, st, ptr, "\"%s\": %s",
				    b.uri.c_str(), why.c_str());
			break;
		}
		}
		total += v.size();
	}
	return QR_OK;
}

// Where each image's uri leads; nothing is read, nothing refused.
void
resolve_images(Layout &lay, const Resolver &res)
{
	for (LImage &im : lay.images) {
		if (im.source == QR_GLTF_IMAGE_VIEW ||
		    im.source == QR_GLTF_IMAGE_REFUSED || !im.has_uri)
			continue;
		UriRef ref;
		if (!uri_parse(im.uri, &ref, &im.why)) {
			im.source = QR_GLTF_IMAGE_REFUSED;
			continue;
		}
		if (ref.kind == UriRef::DATA) {
			im.source = QR_GLTF_IMAGE_DATA;
			continue;
		}
		bool missing = false;
		qr_status st = res.locate(ref.path, &im.path, &im.why,
		    &missing);
		struct stat sb;
		if (st == QR_OK && (stat(im.path.c_str(), &sb) != 0 ||
		    !S_ISREG(sb.st_mode))) {
			im.why = "not a regular file";
			st = QR_ERR_PARSE;
			missing = true;
		}
		if (st == QR_OK) {
			im.source = QR_GLTF_IMAGE_FILE;
			im.why.clear();
		} else {
			im.source = missing || st == QR_ERR_IO ?
			    QR_GLTF_IMAGE_MISSING : QR_GLTF_IMAGE_REFUSED;
			im.path.clear();
		}
	}
}

qr_status
load(const unsigned char *p, size_t n, const char *base_dir,
    const qr_limits *limits, unsigned flags, qr_gltf **out, qr_diag *d)
{
	Limits lim = limits_from(limits);
	if ((uint64_t)n > lim.input)
		return fail_limit(d, QR_LIMIT_INPUT, lim.input, "", "%zu bytes",
		    n);
	if (n == 0)
		return fail_off(d, QR_ERR_PARSE, 0, "empty input");

	bool glb = n >= 4 && std::memcmp(p, "glTF", 4) == 0;
	GlbParts parts;
	const unsigned char *text = p;
	size_t text_len = n;
	uint64_t base = 0;
	qr_status st;
	if (glb) {
		if ((st = glb_split(p, n, &parts, d)) != QR_OK)
			return st;
		text = parts.json;
		text_len = parts.json_len;
		base = 20;
	}
	if ((uint64_t)text_len > lim.json)
		return fail_limit(d, QR_LIMIT_JSON, lim.json, "", "%zu bytes of "
		    "JSON", text_len);
	if ((st = json_prescan(text, text_len, base, lim.depth, d)) != QR_OK)
		return st;

	std::unique_ptr<qr_gltf> g(new qr_gltf);
	g->lim = lim;
	if ((st = json_read(text, text_len, base, RESCAN_DEPTH, &g->doc, d)) !=
	    QR_OK)
		return st;
	JValue root(&g->doc, &g->doc.root());
	// An extension quatrot does not know but that the asset requires
	// may be why it looks broken: then it is unsupported rather than
	// malformed, and the message says both.
	std::string unknown;
	size_t unknown_at = 0;
	JValue ext = root.member("extensionsRequired");
	if (ext.is_array())
		for (size_t i = 0; i < ext.size() && unknown.empty(); i++)
			if (ext[i].is_string() &&
			    !extension_known(ext[i].get<std::string>())) {
				unknown = ext[i].get<std::string>();
				unknown_at = i;
			}
	auto blame = [&](qr_status s) {
		if (s != QR_ERR_PARSE || unknown.empty() || d == nullptr)
			return s;
		std::string was = d->msg;
		return fail_at(d, QR_ERR_UNSUPPORTED, ptr_idx(
		    "/extensionsRequired", unknown_at), "requires extension "
		    "%s, which quatrot does not know; maybe that is why: %s",
		    unknown.c_str(), was.c_str());
	};
	if ((st = validate_structure(root, glb, &parts, lim, &g->lay, d)) !=
	    QR_OK)
		return blame(st);

	Resolver res;
	std::string why;
	bool has_dir = res.open(base_dir, &why);
	std::vector<std::vector<unsigned char>> buffers;
	if (!has_dir) {
		for (size_t i = 0; i < g->lay.buffers.size(); i++)
			if (g->lay.buffers[i].source == QR_GLTF_SOURCE_FILE)
				return fail_at(d, QR_ERR_IO, ptr_key(ptr_idx(
				    "/buffers", i), "uri"), "%s", why.c_str());
	}
	if ((st = load_buffers(g->lay, parts, res, lim, &buffers, d)) != QR_OK)
		return blame(st);
	if ((flags & QR_GLTF_CROSS_CHECK) != 0) {
		json dom;
		if ((st = json_parse(text, text_len, base, lim.depth, &dom,
		    d)) != QR_OK ||
		    (st = tinygltf_cross_check(dom, g->lay, buffers, d)) !=
		    QR_OK)
			return blame(st);
	}
	// The Layout is the model: its buffers point into these bytes, or
	// into the GLB's BIN chunk where it is.
	g->buffer_bytes = std::move(buffers);
	for (size_t i = 0; i < g->lay.buffers.size(); i++) {
		LBuffer &b = g->lay.buffers[i];
		const std::vector<unsigned char> &v = g->buffer_bytes[i];
		if (b.source == QR_GLTF_SOURCE_GLB) {
			b.data = parts.bin;
			b.data_size = parts.bin_len;
		} else {
			b.data = v.empty() ? nullptr : v.data();
			b.data_size = v.size();
		}
	}
	if ((st = validate_data(g->lay, d)) != QR_OK)
		return blame(st);
	resolve_images(g->lay, res);
	*out = g.release();
	return QR_OK;
}

template <typename T>
const T *
at(const std::vector<T> &v, size_t i)
{
	return i < v.size() ? &v[i] : nullptr;
}

} // namespace

} // namespace qrg

using namespace qrg;

extern "C" qr_status
qr_gltf_load(const void *bytes, size_t len, const char *base_dir,
    const struct qr_limits *limits, struct qr_gltf **out,
    struct qr_diag *diag)
{
	return qr_gltf_load_with(bytes, len, base_dir, limits, 0, out, diag);
}

extern "C" qr_status
qr_gltf_load_with(const void *bytes, size_t len, const char *base_dir,
    const struct qr_limits *limits, unsigned flags, struct qr_gltf **out,
    struct qr_diag *diag)
{
	if (out == nullptr || (bytes == nullptr && len != 0))
		return fail_off(diag, QR_ERR_USAGE, 0, "qr_gltf_load: no %s",
		    out == nullptr ? "result pointer" : "bytes");
	*out = nullptr;
	try {
		return load(static_cast<const unsigned char *>(bytes), len,
		    base_dir, limits, flags, out, diag);
	} catch (const std::bad_alloc &) {
		return fail_off(diag, QR_ERR_NOMEM, 0, "out of memory");
	} catch (const std::exception &e) {
		return fail_off(diag, QR_ERR_INTERNAL, 0, "internal error "
		    "(exception: %s)", e.what());
	} catch (...) {
		return fail_off(diag, QR_ERR_INTERNAL, 0, "internal error "
		    "(unknown exception)");
	}
}

extern "C" void
qr_gltf_free(struct qr_gltf *g)
{
	delete g;
}

extern "C" size_t
qr_gltf_count(const struct qr_gltf *g, enum qr_gltf_kind kind)
{
	const Layout &l = g->lay;
	switch (kind) {
	case QR_GLTF_BUFFERS: return l.buffers.size();
	case QR_GLTF_BUFFER_VIEWS: return l.views.size();
	case QR_GLTF_ACCESSORS: return l.accessors.size();
	case QR_GLTF_MESHES: return l.meshes.size();
	case QR_GLTF_NODES: return l.nodes.size();
	case QR_GLTF_SCENES: return l.scenes.size();
	case QR_GLTF_SKINS: return l.skins.size();
	case QR_GLTF_ANIMATIONS: return l.animations.size();
	case QR_GLTF_CAMERAS: return l.cameras;
	case QR_GLTF_IMAGES: return l.images.size();
	case QR_GLTF_MATERIALS: return l.materials;
	case QR_GLTF_KIND_MAX: break;
	}
	return 0;
}

extern "C" int
qr_gltf_is_glb(const struct qr_gltf *g)
{
	return g->lay.glb ? 1 : 0;
}

extern "C" const char *
qr_gltf_unknown_required(const struct qr_gltf *g, size_t *index)
{
	for (size_t i = 0; i < g->lay.required.size(); i++)
		if (!extension_known(g->lay.required[i])) {
			if (index != nullptr)
				*index = i;
			return g->lay.required[i].c_str();
		}
	return nullptr;
}

extern "C" qr_status
qr_gltf_buffer(const struct qr_gltf *g, size_t i, struct qr_gltf_buffer_info *out)
{
	const LBuffer *b = at(g->lay.buffers, i);
	if (b == nullptr)
		return QR_ERR_USAGE;
	out->data = b->data;
	out->byte_length = b->byte_length;
	out->data_size = b->data_size;
	out->source = b->source;
	out->uri = b->has_uri ? b->uri.c_str() : nullptr;
	out->path = b->source == QR_GLTF_SOURCE_FILE ? b->path.c_str() :
	    nullptr;
	return QR_OK;
}

extern "C" qr_status
qr_gltf_buffer_view(const struct qr_gltf *g, size_t i,
    struct qr_gltf_buffer_view_info *out)
{
	const LView *v = at(g->lay.views, i);
	if (v == nullptr)
		return QR_ERR_USAGE;
	out->buffer = v->buffer;
	out->byte_offset = v->offset;
	out->byte_length = v->length;
	out->byte_stride = v->stride;
	out->target = v->target;
	out->meshopt = v->meshopt ? 1 : 0;
	out->data = v->data;
	return QR_OK;
}

extern "C" qr_status
qr_gltf_accessor(const struct qr_gltf *g, size_t i,
    struct qr_gltf_accessor_info *out)
{
	const LAccessor *a = at(g->lay.accessors, i);
	if (a == nullptr)
		return QR_ERR_USAGE;
	out->buffer_view = a->view;
	out->byte_offset = a->offset;
	out->count = a->count;
	out->component_type = a->ctype;
	out->component_size = a->csize;
	out->components = a->ncomp;
	out->element_size = a->elem_size;
	out->stride = a->stride;
	out->normalized = a->normalized ? 1 : 0;
	out->type = a->type.c_str();
	out->data = a->data;
	out->sparse_count = a->scount;
	out->sparse_index_type = a->sidx_type;
	out->sparse_indices_view = a->sidx_view;
	out->sparse_indices_offset = a->sidx_offset;
	out->sparse_values_view = a->sval_view;
	out->sparse_values_offset = a->sval_offset;
	out->sparse_indices = a->sidx;
	out->sparse_values = a->sval;
	return QR_OK;
}

extern "C" size_t
qr_gltf_primitive_count(const struct qr_gltf *g, size_t m)
{
	const LMesh *mesh = at(g->lay.meshes, m);
	return mesh == nullptr ? 0 : mesh->primitives.size();
}

namespace {

const LPrimitive *
find_primitive(const struct qr_gltf *g, size_t m, size_t p)
{
	const LMesh *mesh = at(g->lay.meshes, m);
	return mesh == nullptr ? nullptr : at(mesh->primitives, p);
}

const AttrList *
find_attrs(const struct qr_gltf *g, size_t m, size_t p, int64_t target)
{
	const LPrimitive *prim = find_primitive(g, m, p);
	if (prim == nullptr)
		return nullptr;
	if (target < 0)
		return &prim->attributes;
	return at(prim->targets, (size_t)target);
}

} // namespace

extern "C" qr_status
qr_gltf_primitive(const struct qr_gltf *g, size_t m, size_t p,
    struct qr_gltf_primitive_info *out)
{
	const LPrimitive *prim = find_primitive(g, m, p);
	if (prim == nullptr)
		return QR_ERR_USAGE;
	out->mode = prim->mode;
	out->indices = prim->indices;
	out->material = prim->material;
	out->attribute_count = prim->attributes.size();
	out->target_count = prim->targets.size();
	out->draco_buffer_view = prim->draco_view;
	return QR_OK;
}

extern "C" qr_status
qr_gltf_attribute(const struct qr_gltf *g, size_t m, size_t p,
    int64_t target, size_t k, const char **semantic, uint32_t *accessor)
{
	const AttrList *attrs = find_attrs(g, m, p, target);
	if (attrs == nullptr || k >= attrs->size())
		return QR_ERR_USAGE;
	*semantic = (*attrs)[k].first.c_str();
	*accessor = (*attrs)[k].second;
	return QR_OK;
}

extern "C" int64_t
qr_gltf_find_attribute(const struct qr_gltf *g, size_t m, size_t p,
    int64_t target, const char *semantic)
{
	const AttrList *attrs = find_attrs(g, m, p, target);
	if (attrs == nullptr)
		return -1;
	for (const auto &kv : *attrs)
		if (kv.first == semantic)
			return kv.second;
	return -1;
}

extern "C" int64_t
qr_gltf_draco_attribute(const struct qr_gltf *g, size_t m, size_t p,
    const char *semantic)
{
	const LPrimitive *prim = find_primitive(g, m, p);
	if (prim == nullptr)
		return -1;
	for (const auto &kv : prim->draco_attributes)
		if (kv.first == semantic)
			return kv.second;
	return -1;
}

extern "C" qr_status
qr_gltf_image(const struct qr_gltf *g, size_t i, struct qr_gltf_image_info *out)
{
	const LImage *im = at(g->lay.images, i);
	if (im == nullptr)
		return QR_ERR_USAGE;
	out->source = im->source;
	out->buffer_view = im->source == QR_GLTF_IMAGE_VIEW ? im->view : -1;
	out->uri = im->has_uri ? im->uri.c_str() : nullptr;
	out->path = im->source == QR_GLTF_IMAGE_FILE ? im->path.c_str() :
	    nullptr;
	out->why = im->source == QR_GLTF_IMAGE_MISSING ||
	    im->source == QR_GLTF_IMAGE_REFUSED ? im->why.c_str() : nullptr;
	return QR_OK;
}

const qrg::Layout &
qr_gltf_layout(const struct qr_gltf *g)
{
	return g->lay;
}

const qrj::Document *
qr_gltf_document(const struct qr_gltf *g, std::string_view text)
{
	std::string_view t = g->doc.source();
	return t.data() == text.data() && t.size() == text.size() ? &g->doc :
	    nullptr;
}
