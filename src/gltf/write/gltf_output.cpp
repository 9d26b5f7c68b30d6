// The output files of an edited asset: the JSON with every edit applied,
// a GLB's chunks rebuilt around it, changed buffers written, and the
// conversions of -t between .gltf and .glb.  See gltf_edit.hpp.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <new>
#include <set>

#include "gltf_edit.hpp"
#include "gltf_internal.hpp"

namespace qrg {

namespace {

void
put_u32(std::string *out, uint32_t v)
{
	for (int i = 0; i < 4; i++)
		out->push_back((char)(v >> (8 * i) & 0xff));
}

const char zeros[4] = { 0, 0, 0, 0 };

// An image file's media type, from its first bytes.
const char *
image_mime(const std::string &b)
{
	if (b.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0)
		return "image/png";
	if (b.compare(0, 3, "\xff\xd8\xff") == 0)
		return "image/jpeg";
	if (b.size() >= 12 && b.compare(0, 4, "RIFF") == 0 &&
	    b.compare(8, 4, "WEBP") == 0)
		return "image/webp";
	if (b.compare(0, 12, "\xabKTX 20\xbb\r\n\x1a\n") == 0)
		return "image/ktx2";
	return nullptr;
}

class Writer {
public:
	Writer(Context *c, Output *o) : c_(c), o_(o) {}

	// A new file; pieces added go to it.
	void	file(std::string path, int64_t buffer)
	{
		o_->paths.push_back(std::move(path));
		o_->pieces.emplace_back();
		buffers_.push_back(buffer);
	}
	void	piece(const void *p, size_t n)
	{
		if (n > 0)
			o_->pieces.back().push_back(
			    qr_gltf_piece{(const unsigned char *)p, n});
	}
	void	own(std::string bytes)
	{
		o_->store.push_back(std::move(bytes));
		piece(o_->store.back().data(), o_->store.back().size());
	}
	// A buffer's bytes: its data, then, if it has a tail, padding and
	// the tail (buffer_length() bytes).
	void	buffer(const Buffer &b)
	{
		piece(b.data, b.size);
		if (b.tail.empty())
			return;
		piece(zeros, b.tail_at() - b.size);
		piece(b.tail.data(), b.tail.size());
	}
	void	done();

private:
	Context		*c_;
	Output		*o_;
	std::vector<int64_t> buffers_;
	std::vector<qr_gltf_file> files_;
};

void
Writer::done()
{
	files_.resize(o_->paths.size());
	for (size_t i = 0; i < files_.size(); i++)
		files_[i] = qr_gltf_file{o_->paths[i].c_str(), buffers_[i],
		    o_->pieces[i].data(), o_->pieces[i].size()};
	o_->files = std::move(files_);
	o_->out.files = o_->files.data();
	o_->out.file_count = o_->files.size();
	o_->warning_text = c_->warnings;
	o_->out.warnings = o_->warning_text.c_str();
	o_->note_text = c_->notes;
	o_->out.notes = o_->note_text.c_str();
	o_->out.report = c_->report;
	o_->out.report.nodes_added = c_->nodes.next() -
	    qr_gltf_count(c_->g, QR_GLTF_NODES);
	o_->out.report.nodes_changed = (size_t)std::count(
	    c_->node_changed.begin(), c_->node_changed.end(), true);
	o_->out.report.warnings = (size_t)std::count(c_->warnings.begin(),
	    c_->warnings.end(), '\n');
}

size_t
buffer_length(const Buffer &b, uint64_t declared)
{
	if (b.no_data)
		return std::max((size_t)declared, b.need);
	return b.tail.empty() ? (size_t)declared : b.tail_at() + b.tail.size();
}

// Members of one buffer's JSON to set, kept until the buffers array is
// known: -t glb rebuilds that array from the buffers' texts.
using MemberEdits = std::vector<std::pair<std::string, std::string>>;

// The text of obj with edits applied.
std::string
edited_text(const qrj::Document &doc, const qrj::Value &obj,
    const MemberEdits &edits)
{
	std::string copy(doc.text(obj)), error;
	qrj::Document d;
	size_t offset;

	if (edits.empty() || !d.scan(copy, RESCAN_DEPTH, &error, &offset))
		return copy;
	for (const auto &e : edits)
		set_member(&d, d.root(), e.first.c_str(), e.second);
	return d.apply();
}

// Renumbers the buffer and shifts the byteOffset of views added as text.
bool
rebase_views(NewItems *views, const std::vector<int64_t> &index,
    const std::vector<size_t> &base)
{
	for (std::string &text : views->items()) {
		qrj::Document d;
		std::string error, copy = text;
		size_t offset;

		if (!d.scan(copy, 8, &error, &offset))
			return false;
		const qrj::Value *b = d.member(d.root(), "buffer");
		const qrj::Value *o = d.member(d.root(), "byteOffset");

		if (b == nullptr || o == nullptr)
			return false;
		size_t old = std::stoul(std::string(d.text(*b)));

		d.replace(*b, std::to_string(index[old]));
		d.replace(*o, std::to_string(std::stoull(std::string(d.text(*o))) +
		    base[old]));
		text = d.apply();
	}
	return true;
}

// Number tokens of doc beyond double range.
size_t
huge_numbers(const qrj::Document &doc)
{
	size_t n = 0;

	for (size_t i = 0; i < doc.size(); i++) {
		const qrj::Value &v = doc.value(i);

		if (v.kind == qrj::Kind::Number)
			n += number_overflows((const unsigned char *)doc.text(v)
			    .data(), v.end - v.begin);
	}
	return n;
}


// A JSON number's value as an unsigned integer, or false.
bool
json_uint(const qrj::Document &d, const qrj::Value *v, uint64_t *out)
{
	if (v == nullptr || v->kind != qrj::Kind::Number)
		return false;
	std::string t(d.text(*v));
	char *end = nullptr;
	double x = std::strtod(t.c_str(), &end);

	if (end == t.c_str() || *end != '\0' || !(x >= 0) || x > 9e15 ||
	    x != std::floor(x))
		return false;
	*out = (uint64_t)x;
	return true;
}

uint64_t
gcd64(uint64_t a, uint64_t b)
{
	while (b != 0) {
		uint64_t t = a % b;

		a = b;
		b = t;
	}
	return a;
}

// A byte range that the output JSON references: a view's, or an
// EXT_meshopt_compression extension's (its compressed bytes).
struct Range {
	uint64_t	 offset, length, align;
	const qrj::Value *obj;		// whose byteOffset it is
	uint64_t	 moved = 0;	// its new offset
};

} // namespace

qr_status
check_output_json(std::string_view text, const qrj::Document &input,
    qr_diag *d)
{
	qrj::Document out;
	std::string error;
	size_t offset = 0, huge = 0;

	// Edits nest a few levels below what the input had.  The output is
	// checked, not indexed: an index of it would take as much memory
	// again as the input's (a scene of 40000 parts: 140 MB).
	if (!out.check(text, RESCAN_DEPTH, &error, &offset,
	    [&huge](std::string_view number) {
		huge += number_overflows((const unsigned char *)number.data(),
		    number.size());
	    }))
		return fail_off(d, QR_ERR_INTERNAL, offset, "internal check: "
		    "the output JSON is not valid: %s",
		    error.c_str());
	if (huge > huge_numbers(input))
		return fail_at(d, QR_ERR_INTERNAL, "", "internal check: the "
		    "output JSON holds a number beyond double range that the "
		    "input did not");
	return QR_OK;
}

bool
extensions_all_known(const Context *c)
{
	const qrj::Value *used = c->doc.at("/extensionsUsed");

	if (used == nullptr)
		return true;
	if (used->kind != qrj::Kind::Array)
		return false;
	for (size_t e : c->doc.elements(*used)) {
		const qrj::Value &v = c->doc.value(e);
		std::string_view t = c->doc.text(v);

		if (v.kind != qrj::Kind::String || t.size() < 2 ||
		    !extension_known(std::string(t.substr(1, t.size() - 2))))
			return false;
	}
	return true;
}

std::vector<size_t>
names_of_views(const qrj::Document &doc, size_t views)
{
	std::vector<size_t> n(views, 0);
	size_t any = 0;		// members that are not an index

	for (size_t i = 0; i < doc.size(); i++) {
		const qrj::Value &v = doc.value(i);

		if (v.kind != qrj::Kind::Object)
			continue;
		for (size_t m = 0; m < v.count; m++) {
			uint64_t x;

			if (!doc.key_is(v, m, "bufferView"))
				continue;
			if (!json_uint(doc, &doc.value(doc.child(v, m)), &x))
				any++;
			else if (x < views)
				n[(size_t)x]++;
		}
	}
	for (size_t &k : n)
		k += any;
	return n;
}

size_t
names_of_view(const qrj::Document &doc, size_t view)
{
	return names_of_views(doc, view + 1)[view];
}

void
set_member(qrj::Document *d, const qrj::Value &obj, const char *key,
    const std::string &text)
{
	const qrj::Value *m = d->member(obj, key);

	if (m != nullptr)
		d->replace(*m, text);
	else
		d->add_member(obj, key, text);
}

namespace {

// The EXT_meshopt_compression extension of every view in text, renumbered
// and shifted as the views' own buffer and byteOffset were when buffers
// were merged (-t glb): its buffer still holds the input's index, and its
// byteOffset an offset into that buffer.
bool
rebase_meshopt(std::string *text, const std::vector<int64_t> &index,
    const std::vector<size_t> &base)
{
	qrj::Document d;
	std::string error;
	size_t offset;

	if (!d.scan(*text, RESCAN_DEPTH, &error, &offset))
		return false;
	const qrj::Value *views = d.at("/bufferViews");

	if (views == nullptr || views->kind != qrj::Kind::Array)
		return true;
	for (size_t e : d.elements(*views)) {
		const qrj::Value *ex = d.member(d.value(e), "extensions");
		const qrj::Value *mo = ex != nullptr &&
		    ex->kind == qrj::Kind::Object ? d.member(*ex,
		    "EXT_meshopt_compression") : nullptr;

		if (mo == nullptr || mo->kind != qrj::Kind::Object)
			continue;
		const qrj::Value *b = d.member(*mo, "buffer");
		const qrj::Value *o = d.member(*mo, "byteOffset");
		uint64_t old, at = 0;

		// The loader checked both.
		if (!json_uint(d, b, &old) || old >= index.size() ||
		    (o != nullptr && !json_uint(d, o, &at)))
			return false;
		if (index[old] != (int64_t)old)
			d.replace(*b, std::to_string(index[old]));
		if (base[old] != 0)
			set_member(&d, *mo, "byteOffset",
			    std::to_string(at + base[old]));
	}
	*text = d.apply();
	return true;
}

} // namespace

namespace {

// The byte ranges the views of d reference, by buffer: each view's, and
// its EXT_meshopt_compression extension's.  A buffer with a range that
// cannot be read is in *unreadable.  False when the views cannot be read
// at all (then nothing is compacted).
bool
referenced_ranges(const qrj::Document &d,
    std::map<uint64_t, std::vector<Range>> *ranges,
    std::set<uint64_t> *unreadable)
{
	const qrj::Value *views = d.at("/bufferViews");

	if (views == nullptr || views->kind != qrj::Kind::Array)
		return false;
	for (size_t e : d.elements(*views)) {
		const qrj::Value &v = d.value(e);
		uint64_t buffer, off = 0, len, stride = 0;

		if (v.kind != qrj::Kind::Object)
			return false;
		const qrj::Value *o = d.member(v, "byteOffset");
		const qrj::Value *st = d.member(v, "byteStride");

		if (!json_uint(d, d.member(v, "buffer"), &buffer))
			return false;
		if (!json_uint(d, d.member(v, "byteLength"), &len) ||
		    (o != nullptr && !json_uint(d, o, &off)) ||
		    (st != nullptr && !json_uint(d, st, &stride)))
			unreadable->insert(buffer);
		else
			(*ranges)[buffer].push_back(Range{off, len,
			    std::max<uint64_t>(4, stride), &v});
		const qrj::Value *ex = d.member(v, "extensions");
		const qrj::Value *mo = ex != nullptr &&
		    ex->kind == qrj::Kind::Object ? d.member(*ex,
		    "EXT_meshopt_compression") : nullptr;

		if (mo == nullptr || mo->kind != qrj::Kind::Object)
			continue;
		if (!json_uint(d, d.member(*mo, "buffer"), &buffer))
			return false;
		if (!json_uint(d, d.member(*mo, "byteOffset"), &off) ||
		    !json_uint(d, d.member(*mo, "byteLength"), &len))
			unreadable->insert(buffer);
		else
			(*ranges)[buffer].push_back(Range{off, len, 4, mo});
	}
	return true;
}

// The bytes of buf that the ranges rs reference, laid end to end: ranges
// that overlap move together, at an offset that every one of them is
// aligned at (4, or its byteStride if larger); each range's new offset
// goes to its moved.  False when an alignment would pass 64 KiB.
bool
pack_ranges(const Buffer &buf, std::vector<Range> &rs, std::string *out)
{
	std::string &bytes = *out;
	bool ok = true;

	std::sort(rs.begin(), rs.end(), [](const Range &x,
	    const Range &y) { return x.offset < y.offset; });
	for (size_t i = 0; i < rs.size() && ok;) {
		uint64_t start = rs[i].offset, end = start + rs[i].length;
		uint64_t align = rs[i].align;
		size_t j = i + 1;

		for (; j < rs.size() && rs[j].offset < end; j++) {
			end = std::max(end, rs[j].offset + rs[j].length);
			align = align / gcd64(align, rs[j].align) *
			    rs[j].align;
			ok &= align <= 65536;
		}
		// A single range (or ranges each aligned from the
		// first) goes to a multiple of the alignment; other
		// overlaps keep their offsets modulo it.
		uint64_t at = bytes.size();
		bool whole = true;

		for (size_t k = i; k < j; k++)
			whole &= (rs[k].offset - start) % rs[k].align == 0;
		if (whole)
			at = (at + align - 1) / align * align;
		else
			at += (start % align + align - at % align) % align;
		bytes.resize(at, '\0');
		for (uint64_t k = start; k < end; ) {
			// The buffer as written: data, zeros, tail.
			if (k < buf.size) {
				uint64_t n = std::min<uint64_t>(end,
				    buf.size) - k;

				bytes.append((const char *)buf.data + k, n);
				k += n;
			} else if (k < buf.tail_at()) {
				uint64_t n = std::min<uint64_t>(end,
				    buf.tail_at()) - k;

				bytes.append(n, '\0');
				k += n;
			} else {
				bytes.append(buf.tail, k - buf.tail_at(),
				    end - k);
				k = end;
			}
		}
		for (; i < j; i++)
			rs[i].moved = at + (rs[i].offset - start);
	}
	return ok;
}

} // namespace

qr_status
compact_buffers(Context *c, const std::vector<size_t> &which,
    std::string *text, Output *out)
{
	bool any = false;

	for (size_t b : which)
		any |= c->buffers[b].recoded && !c->buffers[b].no_data;
	if (!any || !extensions_all_known(c))
		return QR_OK;
	qrj::Document d;
	std::string error;
	size_t offset;

	if (!d.scan(*text, RESCAN_DEPTH, &error, &offset))
		return QR_ERR_INTERNAL;
	std::map<uint64_t, std::vector<Range>> ranges;	// by buffer
	std::set<uint64_t> unreadable;	// buffers some range of is not clear

	if (!referenced_ranges(d, &ranges, &unreadable))
		return QR_OK;
	bool edited = false;

	for (size_t b : which) {
		Buffer &buf = c->buffers[b];
		size_t have = buf.tail.empty() ? buf.size :
		    buf.tail_at() + buf.tail.size();
		const qrj::Value *bj = d.at("/buffers/" + std::to_string(b));

		if (!buf.recoded || buf.no_data || bj == nullptr ||
		    unreadable.count(b) != 0)
			continue;
		std::vector<Range> &rs = ranges[b];
		bool fits = true;

		for (const Range &r : rs)
			fits &= r.offset <= have && r.length <= have - r.offset;
		if (!fits)
			continue;
		std::string bytes;
		bool ok = pack_ranges(buf, rs, &bytes);

		if (!ok || bytes.size() >= have)
			continue;
		for (const Range &r : rs) {
			if (r.moved != r.offset)
				set_member(&d, *r.obj, "byteOffset",
				    std::to_string(r.moved));
		}
		set_member(&d, *bj, "byteLength", std::to_string(bytes.size()));
		c->note("/buffers/" + std::to_string(b) + ": " +
		    std::to_string(have - bytes.size()) + " bytes no longer "
		    "referenced dropped");
		out->store.push_back(std::move(bytes));
		buf.data = (unsigned char *)&out->store.back()[0];
		buf.size = out->store.back().size();
		buf.tail.clear();
		edited = true;
	}
	if (edited) {
		std::string t = d.apply();

		*text = std::move(t);
	}
	return QR_OK;
}

// The output of one edit, assembled: where each buffer goes (kept,
// written to a file, a data: URI, or the BIN chunk of -t glb), the JSON
// that says so, and the files' pieces.
class Assembly {
public:
	Assembly(Context *context, const unsigned char *input, size_t length,
	    const qr_gltf_request *request, Output *output)
	    : c(context), bytes(input), len(length), req(request),
	    out(output), doc(context->doc), w(context, output),
	    glb_in(qr_gltf_is_glb(context->g)),
	    glb_out(request->container == QR_GLTF_TO_GLB ||
	    (request->container == QR_GLTF_KEEP && glb_in)),
	    nbuf(qr_gltf_count(context->g, QR_GLTF_BUFFERS)),
	    base(context->buffers.size(), 0),
	    new_index(context->buffers.size(), -1), buffer_edits(nbuf) {}

	// Each buffer's place and the JSON edits it needs.
	qr_status	plan_buffers();
	// -t glb: the buffers with data and the images in buffer 0.
	qr_status	renumber_buffers();
	qr_status	embed_images();
	void		list_buffers();
	// Views that took a re-encoded stream, when not renumbered.
	qr_status	place_moved_views();
	// The names of the changed external buffers.
	qr_status	name_changed_files();
	// The output JSON, checked.
	qr_status	json_text(std::string *text);
	// The files' pieces: the asset (text, in a GLB if so), then the
	// changed buffers.
	qr_status	write(std::string *text);

	bool		embedding() const
	{
		return !embedded.empty() || (glb_out && !glb_in);
	}

private:
	Context			*c;
	const unsigned char	*bytes;
	size_t			 len;
	const qr_gltf_request	*req;
	Output			*out;
	qrj::Document		&doc;
	Writer			 w;
	bool			 glb_in, glb_out;
	size_t			 nbuf;
	std::vector<size_t>	 changed_files;
	std::vector<std::string> file_paths;	// where each is written
	// -t glb: the file buffers, in order, become one BIN buffer.
	std::vector<size_t>	 embedded, base;
	std::vector<int64_t>	 new_index;
	std::vector<std::string> added;	// JSON of the buffers the edit added
	bool			 listed = false;	// added went into a
							// rebuilt list
	std::string		 images;	// image bytes embedded, after
						// the buffers
	size_t			 bin_size = 0;
	int64_t			 bin_buffer = -1;	// the buffer in the
							// BIN chunk
	std::vector<MemberEdits> buffer_edits;
	bool			 moved_done = false;	// c->moved written
							// into the views
};

qr_status
Assembly::plan_buffers()
{
	// Buffers the edit added hold little (zeros it had to write out):
	// data: URIs, in GLB and .gltf alike.
	for (size_t b = nbuf; b < c->buffers.size(); b++) {
		const Buffer &buf = c->buffers[b];
		std::string all(buf.tail_at(), '\0');

		all += buf.tail;
		added.push_back("{\"byteLength\":" +
		    std::to_string(all.size()) + ",\"uri\":\"data:application/"
		    "octet-stream;base64," + base64((const unsigned char *)
		    all.data(), all.size()) + "\"}");
	}
	for (size_t b = 0; b < nbuf; b++) {
		qr_gltf_buffer_info info;
		const qrj::Value *bv = doc.at("/buffers/" + std::to_string(b));
		Buffer &buf = c->buffers[b];

		if (qr_gltf_buffer(c->g, b, &info) != QR_OK || bv == nullptr)
			return QR_ERR_INTERNAL;
		if (info.source == QR_GLTF_SOURCE_GLB) {
			bin_buffer = (int64_t)b;
			if (!buf.tail.empty())
				buffer_edits[b].emplace_back("byteLength",
				    std::to_string(buffer_length(buf,
				    info.byte_length)));
			if (!glb_out) {
				std::string uri;

				if (req->bin_stem != nullptr) {
					uri = std::string(req->bin_stem) +
					    ".bin";
					changed_files.push_back(b);
				} else {
					std::string all((const char *)buf.data,
					    buf.size);

					all.append(buf.tail_at() - buf.size, '\0');
					all += buf.tail;
					uri = "data:application/octet-stream;"
					    "base64," + base64((const unsigned
					    char *)all.data(), all.size());
				}
				buffer_edits[b].emplace_back("uri",
				    qrj::quote(uri));
			}
			continue;
		}
		// -t glb: every buffer with data goes into the BIN chunk.
		if ((info.source == QR_GLTF_SOURCE_FILE ||
		    info.source == QR_GLTF_SOURCE_DATA) && glb_out && !glb_in) {
			embedded.push_back(b);
			continue;
		}
		if (!buf.changed)
			continue;
		if (buffer_length(buf, info.byte_length) != info.byte_length)
			buffer_edits[b].emplace_back("byteLength",
			    std::to_string(buffer_length(buf, info.byte_length)));
		if (info.source == QR_GLTF_SOURCE_DATA) {
			UriRef ref;
			std::string why, all((const char *)buf.data, buf.size);

			uri_parse(info.uri, &ref, &why);
			all.append(buf.tail_at() - buf.size, '\0');
			all += buf.tail;
			std::string uri = std::string(info.uri, ref.payload) +
			    base64((const unsigned char *)all.data(), all.size());

			buffer_edits[b].emplace_back("uri", qrj::quote(uri));
		} else if (info.source == QR_GLTF_SOURCE_FILE) {
			changed_files.push_back(b);
		}
	}
	// .gltf -> .glb: the buffers with data (files, data: URIs, those
	// the edit added) concatenated into buffer 0, those without (meshopt
	// fallbacks) after it, views renumbered; file and data: URI images
	// embedded after the buffers as new views.
	if (glb_out && !glb_in) {
		for (size_t b = nbuf; b < c->buffers.size(); b++)
			embedded.push_back(b);
		added.clear();
	}
	return QR_OK;
}

qr_status
Assembly::renumber_buffers()
{
	bool file_images = false;

	for (size_t i = 0; i < qr_gltf_count(c->g, QR_GLTF_IMAGES); i++) {
		qr_gltf_image_info im;

		file_images |= qr_gltf_image(c->g, i, &im) == QR_OK &&
		    (im.source == QR_GLTF_IMAGE_FILE ||
		    im.source == QR_GLTF_IMAGE_DATA);
	}
	size_t next = embedded.empty() && !file_images ? 0 : 1;

	for (size_t b : embedded) {
		bin_size = (bin_size + 3) & ~(size_t)3;
		base[b] = bin_size;
		new_index[b] = 0;
		bin_size += buffer_length(c->buffers[b],
		    c->buffers[b].size);
	}
	for (size_t b = 0; b < c->buffers.size(); b++)
		if (new_index[b] < 0)
			new_index[b] = (int64_t)next++;
	size_t views = qr_gltf_count(c->g, QR_GLTF_BUFFER_VIEWS);

	for (size_t v = 0; v < views; v++) {
		qr_gltf_buffer_view_info info;
		std::string p = "/bufferViews/" + std::to_string(v);
		const qrj::Value *vv = doc.at(p);

		qr_gltf_buffer_view(c->g, v, &info);
		if (vv == nullptr)
			return QR_ERR_INTERNAL;
		auto mv = c->moved.find(v);

		if (new_index[info.buffer] != (int64_t)info.buffer)
			set_member(&doc, *vv, "buffer",
			    std::to_string(new_index[info.buffer]));
		if (mv != c->moved.end()) {
			set_member(&doc, *vv, "byteOffset",
			    std::to_string(mv->second.first +
			    base[info.buffer]));
			set_member(&doc, *vv, "byteLength",
			    std::to_string(mv->second.second));
		} else if (base[info.buffer] != 0) {
			set_member(&doc, *vv, "byteOffset",
			    std::to_string(info.byte_offset +
			    base[info.buffer]));
		}
	}
	moved_done = true;
	// Views the edit added are renumbered the same way.
	if (!rebase_views(&c->views, new_index, base))
		return QR_ERR_INTERNAL;
	return QR_OK;
}

qr_status
Assembly::embed_images()
{
	size_t nimages = qr_gltf_count(c->g, QR_GLTF_IMAGES);

	for (size_t i = 0; i < nimages; i++) {
		qr_gltf_image_info im;
		std::string p = "/images/" + std::to_string(i);
		const qrj::Value *iv = doc.at(p);

		if (qr_gltf_image(c->g, i, &im) != QR_OK || iv == nullptr)
			return QR_ERR_INTERNAL;
		// An image refused for having no uri has none to name.
		if (im.source == QR_GLTF_IMAGE_MISSING ||
		    im.source == QR_GLTF_IMAGE_REFUSED)
			c->warn(im.uri != nullptr ? p + "/uri: " + im.uri +
			    " not embedded: " + im.why : p + ": not embedded: " +
			    im.why);
		if (im.source != QR_GLTF_IMAGE_FILE &&
		    im.source != QR_GLTF_IMAGE_DATA)
			continue;
		std::string data, data_mime;

		if (im.source == QR_GLTF_IMAGE_DATA) {
			UriRef ref;
			std::string why;
			std::vector<unsigned char> raw;

			// The loader checked the URI.
			if (!uri_parse(im.uri, &ref, &why) || !ref.base64)
				return QR_ERR_INTERNAL;
			base64_decode(im.uri + ref.payload,
			    std::strlen(im.uri) - ref.payload, &raw);
			data.assign(raw.begin(), raw.end());
			data_mime = ref.mime;
		} else {
			std::ifstream f(im.path, std::ios::binary);

			data.assign(std::istreambuf_iterator<char>(f),
			    std::istreambuf_iterator<char>());
			if (!f.good() && !f.eof())
				return fail_at(c->diag, QR_ERR_IO,
				    p + "/uri", "cannot read %s", im.path);
		}
		const qrj::Value *mime = doc.member(*iv, "mimeType");
		const char *type = data_mime.rfind("image/", 0) == 0 ?
		    data_mime.c_str() : image_mime(data);

		if (mime == nullptr && type == nullptr)
			return fail_at(c->diag, QR_ERR_UNSUPPORTED,
			    p + "/uri", "the image's media type is not "
			    "known, so it cannot be embedded in a GLB");
		while ((bin_size + images.size()) % 4 != 0)
			images.push_back('\0');
		size_t at = bin_size + images.size();

		images += data;
		size_t view = c->views.add("{\"buffer\":0,"
		    "\"byteOffset\":" + std::to_string(at) +
		    ",\"byteLength\":" + std::to_string(data.size()) +
		    "}");

		doc.remove_member(*iv, "uri");
		doc.add_member(*iv, "bufferView", std::to_string(view));
		if (mime == nullptr)
			doc.add_member(*iv, "mimeType", qrj::quote(type));
	}
	return QR_OK;
}

void
Assembly::list_buffers()
{
	// The buffers array: the BIN buffer, then the data: URI
	// buffers in their order.
	const qrj::Value *list = doc.at("/buffers");
	std::string text = "[";
	size_t total = bin_size + images.size();

	if (!embedded.empty() || !images.empty())
		text += "{\"byteLength\":" + std::to_string(total) + "}";
	for (size_t b = 0; b < nbuf; b++) {
		if (std::find(embedded.begin(), embedded.end(), b) !=
		    embedded.end())
			continue;
		const qrj::Value *bv = doc.at("/buffers/" +
		    std::to_string(b));

		text += (text.size() > 1 ? "," : "") +
		    edited_text(doc, *bv, buffer_edits[b]);
	}
	for (const std::string &t : added)
		text += (text.size() > 1 ? "," : "") + t;
	text += "]";
	listed = !embedded.empty() || !images.empty();
	if (list != nullptr && listed)
		doc.replace(*list, text);
	else if (list == nullptr && listed)
		doc.add_member(doc.root(), "buffers", text);
	bin_buffer = !embedded.empty() || !images.empty() ? 0 : -1;
}

qr_status
Assembly::place_moved_views()
{
	// Views that took a re-encoded Draco stream.
	for (const auto &mv : c->moved) {
		const qrj::Value *vv = doc.at("/bufferViews/" +
		    std::to_string(mv.first));

		if (moved_done)
			break;
		if (vv == nullptr)
			return QR_ERR_INTERNAL;
		set_member(&doc, *vv, "byteOffset",
		    std::to_string(mv.second.first));
		set_member(&doc, *vv, "byteLength",
		    std::to_string(mv.second.second));
	}
	return QR_OK;
}

qr_status
Assembly::name_changed_files()
{
	// Changed external buffers: written under their own name, or renamed
	// when the output shares the input's folder.
	for (size_t b : changed_files) {
		qr_gltf_buffer_info info;
		UriRef ref;
		std::string why, path;

		qr_gltf_buffer(c->g, b, &info);
		if (info.source == QR_GLTF_SOURCE_GLB) {
			path = std::string(req->bin_stem) + ".bin";
		} else if (req->rename_buffers && req->bin_stem != nullptr) {
			path = std::string(req->bin_stem) +
			    (changed_files.size() > 1 ? "-" + std::to_string(b) :
			    "") + ".bin";
			buffer_edits[b].emplace_back("uri", qrj::quote(path));
		} else {
			if (!uri_parse(info.uri, &ref, &why))
				return QR_ERR_INTERNAL;
			path = ref.path;
		}
		file_paths.push_back(path);
	}
	for (size_t b = 0; b < nbuf && !listed; b++)
		for (const auto &e : buffer_edits[b])
			set_member(&doc, *doc.at("/buffers/" + std::to_string(b)),
			    e.first.c_str(), e.second);
	for (size_t i = 0; i < added.size() && !listed; i++)
		c->new_buffers.add(added[i]);
	return QR_OK;
}

qr_status
Assembly::json_text(std::string *text)
{
	c->new_buffers.flush(&doc);
	c->nodes.flush(&doc);
	c->views.flush(&doc);
	c->accessors.flush(&doc);
	c->animations.flush(&doc);
	*text = doc.apply();

	if (moved_done && !rebase_meshopt(text, new_index, base))
		return QR_ERR_INTERNAL;
	// Buffers written as plain bytes (a GLB's BIN chunk kept, .bin
	// files) lose the bytes a re-encoding left unreferenced.
	std::vector<size_t> plain(changed_files);

	if (glb_in && glb_out && bin_buffer >= 0)
		plain.push_back((size_t)bin_buffer);
	qr_status st = compact_buffers(c, plain, text, out);

	if (st != QR_OK)
		return st;
	st = check_output_json(*text, doc, c->diag);

	if (st != QR_OK)
		return st;

	return QR_OK;
}

qr_status
Assembly::write(std::string *text)
{
	w.file("", -1);
	if (!glb_out) {
		w.own(std::move(*text));
	} else {
		GlbParts parts;
		std::string head, bin_head;
		size_t bin_len = 0, rest_at = len, rest = 0;

		if (glb_in && glb_split(bytes, len, &parts, c->diag) != QR_OK)
			return QR_ERR_INTERNAL;
		if (glb_in) {
			// A BIN chunk that no buffer uses is copied with the
			// chunks after it.
			rest_at = parts.bin == nullptr ? 20 + parts.json_len :
			    bin_buffer < 0 ? parts.bin_offset - 8 :
			    parts.bin_offset + parts.bin_len;
			rest = len - rest_at;
		}
		while (text->size() % 4 != 0)
			text->push_back(' ');
		if (glb_in && bin_buffer >= 0)
			bin_len = buffer_length(c->buffers[(size_t)bin_buffer],
			    c->buffers[(size_t)bin_buffer].size);
		else if (bin_buffer >= 0)
			bin_len = bin_size + images.size();
		size_t padded = (bin_len + 3) & ~(size_t)3;
		uint64_t total = 12 + 8 + (uint64_t)text->size() +
		    (bin_buffer >= 0 ? 8 + padded : 0) + rest;

		if (total > UINT32_MAX)
			return fail_at(c->diag, QR_ERR_UNSUPPORTED, "",
			    "the GLB would exceed 4 GiB");
		head = "glTF";
		put_u32(&head, 2);
		put_u32(&head, (uint32_t)total);
		put_u32(&head, (uint32_t)text->size());
		head += "JSON";
		w.own(std::move(head));
		w.own(std::move(*text));
		if (bin_buffer >= 0) {
			put_u32(&bin_head, (uint32_t)padded);
			bin_head.append("BIN\0", 4);
			w.own(std::move(bin_head));
			if (glb_in) {
				w.buffer(c->buffers[(size_t)bin_buffer]);
			} else {
				size_t at = 0;

				for (size_t b : embedded) {
					w.piece(zeros, base[b] - at);
					w.buffer(c->buffers[b]);
					at = base[b] + buffer_length(
					    c->buffers[b], c->buffers[b].size);
				}
				w.piece(zeros, (bin_size - at));
				w.own(std::move(images));
			}
			w.piece(zeros, padded - bin_len);
		}
		w.piece(bytes + rest_at, rest);
	}
	for (size_t i = 0; i < changed_files.size(); i++) {
		w.file(file_paths[i], (int64_t)changed_files[i]);
		w.buffer(c->buffers[changed_files[i]]);
	}
	w.done();
	return QR_OK;
}

qr_status
finish(Context *c, const unsigned char *bytes, size_t len,
    const qr_gltf_request *req, Output *out)
{
	Assembly a(c, bytes, len, req, out);
	std::string text;
	qr_status st;

	if ((st = a.plan_buffers()) != QR_OK)
		return st;
	if (a.embedding()) {
		if ((st = a.renumber_buffers()) != QR_OK ||
		    (st = a.embed_images()) != QR_OK)
			return st;
		a.list_buffers();
	}
	if ((st = a.place_moved_views()) != QR_OK ||
	    (st = a.name_changed_files()) != QR_OK ||
	    (st = a.json_text(&text)) != QR_OK)
		return st;
	return a.write(&text);
}

} // namespace qrg
