// Editing a loaded glTF asset: what bake, local and root mode share.
//
//   gltf_edit.cpp	accessor data: each accessor transformed once, copied
//			where consumers need different transforms or where
//			its bytes are shared, quantized data re-encoded or
//			widened, min/max recomputed
//   gltf_output.cpp	the output files: GLB chunks or .gltf with its
//			changed buffers, -t conversion between the two
//   gltf_root.cpp	--mode root
//   gltf_bake.cpp	--mode bake: which node is conjugated, which data
//			rotated
//   gltf_local.cpp	--mode local
//
// The JSON is never re-serialized: every change is an edit spliced into
// the original text (json_splice.hpp).  Buffer bytes are rotated where
// they are, in the input's memory, so a large GLB costs little more than
// its own size; new data (copies, widened accessors) is appended to the
// end of a buffer.  A re-encoded Draco stream or meshopt view takes over
// the view it replaces where nothing else names that view, and a buffer
// that so holds bytes no view references any more is rebuilt from the
// referenced ranges when it is written (compact_buffers).
#ifndef QUATROT_GLTF_EDIT_HPP
#define QUATROT_GLTF_EDIT_HPP

#include <array>
#include <cmath>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "json_splice.hpp"
#include "quatrot/gltf.h"
#include "quatrot/gltf_rotate.h"
#include "quatrot/kernel.h"

namespace qrg {

// What the elements of an accessor undergo (R the rotation, q its
// quaternion).
enum class Op : uint8_t {
	None,
	Linear,		// xyz <- R xyz; a VEC4's w kept (tangents, and
			// quaternions conjugated: q r q^-1 = (R r.xyz, r.w))
	Affine,		// xyz <- R xyz + t
	AffineCubic,	// CUBICSPLINE (in-tangent, value, out-tangent):
			// values Affine, tangents Linear
	QuatLeft,	// quaternion r <- q r
	ScalePerm,	// s_i <- s_perm[i] (R a signed axis permutation)
	Matrix		// MAT4 M <- L M Rt, per element: bit 0 of flags[k]
			// puts R on the left, bit 1 R^-1 on the right
};

struct Xform {
	Op			 op = Op::None;
	bool			 unit = false;	// unit vectors (NORMAL, TANGENT):
						// quantized codes keep |v| ~ 1
	double			 t[3] = { 0, 0, 0 };	// Affine
	std::vector<uint8_t>	 flags;		// Matrix

	bool	operator==(const Xform &o) const;
};

// Items added to a top-level array ("nodes", "accessors", ...): indices
// are handed out at once, the text goes into the JSON at flush().
class NewItems {
public:
	NewItems(const char *array, size_t existing)
	    : array_(array), next_(existing) {}
	size_t	add(std::string text)
	{
		items_.push_back(std::move(text));
		return next_++;
	}
	size_t	next() const { return next_; }
	// The text of an item this added, and its replacement.
	const std::string &get(size_t index) const
	{
		return items_[index - (next_ - items_.size())];
	}
	void	set(size_t index, std::string text)
	{
		items_[index - (next_ - items_.size())] = std::move(text);
	}
	void	flush(qrj::Document *doc) const;
	std::vector<std::string> &items() { return items_; }

private:
	const char		*array_;
	size_t			 next_;
	std::vector<std::string> items_;
};

// A buffer's bytes as they will be written: data[0, size) is the
// original (rotated in place), tail is appended at tail_at (size rounded
// up to 4).
struct Buffer {
	unsigned char	*data = nullptr;
	size_t		 size = 0;
	std::string	 tail;
	bool		 changed = false;
	// A buffer without data (an EXT_meshopt_compression fallback): its
	// tail is scratch space that is never written, views on it reuse
	// ranges within its declared size, and need is the byteLength they
	// need when that is more than size.
	bool		 no_data = false;
	size_t		 need = 0;
	// A Draco stream or meshopt view was re-encoded into it, or a
	// meshopt view that took the new data over had its fallback range
	// in it: the bytes superseded may be unreferenced, so finish()
	// rebuilds it from the ranges still referenced (compact_buffers).
	bool		 recoded = false;

	size_t	tail_at() const { return (size + 3) & ~(size_t)3; }
	// Appends bytes, 4-aligned; returns their offset in the buffer.
	size_t	append(const void *bytes, size_t n);
};

// Everything an edit of one asset works on.
struct Context {
	const qr_gltf		*g;
	const qr_rotation	*rot;
	qrj::Document		 doc;
	std::vector<Buffer>	 buffers;
	NewItems		 nodes{"nodes", 0};
	NewItems		 views{"bufferViews", 0};
	NewItems		 accessors{"accessors", 0};
	NewItems		 new_buffers{"buffers", 0};
	NewItems		 animations{"animations", 0};
	std::string		 warnings;	// lines, each ending in '\n'
	std::string		 notes;		// the same, for -v
	qr_gltf_report		 report{};	// counts, for -v
	std::vector<bool>	 node_changed;	// by node, for the report
	// Views whose bytes a re-encoded Draco stream or meshopt view
	// replaced, by view: the new range's offset in the view's buffer and
	// its length.  finish() writes them into the view's JSON.
	std::map<size_t, std::pair<size_t, size_t>> moved;
	// EXT_meshopt_compression views decoded so far, by view.
	std::map<size_t, std::vector<unsigned char>> decoded;
	qr_diag		*diag = nullptr;

	// Scans the JSON of bytes[0, len) (a .gltf, or a GLB's JSON chunk)
	// and takes the buffers' bytes; bytes must be what g was loaded from.
	qr_status	open(const qr_gltf *asset, unsigned char *bytes,
			    size_t len, const qr_rotation *rotation,
			    qr_diag *d);
	void		warn(const std::string &line) { warnings += line + "\n"; }
	void		note(const std::string &line) { notes += line + "\n"; }
	// Node n's JSON is being edited.
	void		touch_node(size_t n) { node_changed.at(n) = true; }
	// A new, empty buffer (written as a data: URI); its index.
	size_t		add_buffer();
};

// Accessor transforms: ask for each consumer's, then apply() once.
struct Footprint;

class AccessorEdits {
public:
	// Where an accessor part's elements are.
	struct Part {
		unsigned char	*data = nullptr;	// first element, or NULL
		size_t		 count = 0;
		size_t		 stride = 0;
		uint32_t	 buffer = 0;
		uint64_t	 start = 0;		// in the buffer
		int64_t		 view = -1;
		int64_t		 meshopt = -1;	// decoded from this view
	};
	explicit AccessorEdits(Context *c) : c_(c) {}
	// The value at JSON pointer consumer holds accessor a and needs it
	// transformed by x.  When a already goes another way, a copy of a
	// is made (or one reused) and consumer is pointed at it.
	qr_status	want(uint32_t a, const Xform &x, const std::string &consumer);
	// The same for a consumer that is new text: *use is the accessor
	// it must name.
	qr_status	want_index(uint32_t a, const Xform &x, size_t *use);
	// A consumer of accessor a needs its bytes as they are: a transform
	// wanted for a after this goes to a copy (rule 8).
	void		keep(uint32_t a) { kept_[a] = true; }
	// A new float MAT4 accessor holding m (count 4x4 column-major
	// matrices), stored in buffer; returns its index.
	size_t		add_matrices(const std::vector<float> &m, uint32_t buffer);
	// Transforms the data, relocating and widening where needed, and
	// recomputes min/max; edits c->doc.
	qr_status	apply();

private:
	struct Job {
		uint32_t	 source;	// accessor whose bytes it reads
		size_t		 index;		// its own index
		Xform		 x;
		std::string	 text;		// copies: the JSON of source
		bool		 relocate = false;
		bool		 widen = false;
		bool		 alias = false;	// its bytes are another job's
		size_t		 master = 0;	// (alias) that job
		bool		 materialize = false; // zeros without a view
					// written out (they move)
	};
	Part		located(const Job &j, const qr_gltf_accessor_info &info,
			    Part p, int which) const;
	// Every byte range an accessor part or a view reads or writes.
	qr_status	footprints(std::vector<Footprint> *out);
	qr_status	resolve_sharing();
	qr_status	check_fit(Job *j);
	// Whether the part of job j in compressed view `view` may take that
	// view over: nothing but the accessor j rewrites names it.
	bool		takes_view(const Job &j, size_t view);
	qr_status	relocate(Job *j);
	qr_status	transform(Job *j);
	qr_status	recompress(Job *j);
	qr_status	bounds(const Job &j, std::string *min, std::string *max);
	qr_status	edit_json(Job *j);

	Context			*c_;
	std::vector<Job>	 jobs_;
	// The jobs of each source accessor, as positions in jobs_.
	std::unordered_map<uint32_t, std::vector<size_t>> jobs_of_;
	// The accessors some consumer needs untransformed (keep()).
	std::unordered_map<uint32_t, bool> kept_;
	// Relocation results, by job: new base and sparse-values views.
	std::vector<int64_t>	 base_view_, values_view_;
	// Where those copies start in their buffers.
	std::vector<std::array<size_t, 2>> reloc_at_;
	std::vector<std::array<uint32_t, 2>> reloc_buf_;
	// The meshopt view a relocated part came from (-1: none), and the
	// index of the view that replaces it.
	std::vector<std::array<int64_t, 2>> reloc_from_, reloc_view_;
	// How many "bufferView" members name each view of the input, once
	// a compressed part is relocated.
	std::vector<size_t>	 view_names_;
};

// Output: the JSON applied, the buffers written, GLB chunks rebuilt.
// It owns the Context whose buffers its pieces point into.
struct Output {
	Context			 context;
	qr_gltf_output		 out{};
	std::deque<std::string>	 store;		// bytes the pieces point into
	std::vector<std::vector<qr_gltf_piece>> pieces;
	std::vector<std::string> paths;
	std::vector<qr_gltf_file> files;
	std::string		 warning_text, note_text;
};

qr_status	finish(Context *c, const unsigned char *bytes, size_t len,
		    const qr_gltf_request *req, Output *out);

// The internal check of an output's JSON text, before anything is
// written: one strict JSON value (RFC 8259: no NaN or infinity tokens)
// holding no more numbers beyond double range than input (the input's
// pass through as written).  QR_ERR_INTERNAL, "internal check: ...".
qr_status	check_output_json(std::string_view text,
		    const qrj::Document &input, qr_diag *d);

// The modes: each edits c->doc and the data.
qr_status	edit_root(Context *c);
// Puts new nodes above each scene's roots: wrap(children, count) adds the
// nodes that go above the given children and returns the topmost one's
// index.  A root that must stay a root (a skinned mesh node with an
// identity transform, not animated) keeps its place and has the new nodes
// put between it and its children.  *wrapped: how many scenes had nodes.
using Wrapper = std::function<size_t(const uint32_t *children,
    size_t count)>;
qr_status	wrap_scenes(Context *c, const Wrapper &wrap, size_t *wrapped);
// The wrapper of --mode root, for c's rotation.
Wrapper		root_wrapper(Context *c);
// A new accessor of count elements of type (SCALAR, VEC4, MAT4...) holding
// the floats v, appended to buffer with a view of its own; bounds is
// JSON added after its type (",\"min\":[..],\"max\":[..]" or "").
// Returns its index.
size_t		add_float_accessor(Context *c, size_t buffer,
		    const std::vector<float> &v, size_t count,
		    const char *type, const std::string &bounds);
// --spin: an animation "quatrot-spin" turning every scene as req says,
// over what the mode made; see gltf_rotate.h.
qr_status	edit_spin(Context *c, const qr_gltf_request *req);
qr_status	edit_bake(Context *c);
qr_status	edit_local(Context *c, const qr_gltf_request *req);

// Asks for the vertex data of mesh m (POSITION, NORMAL, TANGENT, and
// their morph-target deltas) to be rotated; positions also moved by t
// when t is not NULL.
qr_status	want_mesh(Context *c, AccessorEdits *e, size_t m,
		    const double *t);

// The decoded bytes of EXT_meshopt_compression view `view` of g (any
// mode, filters undone) into *out, under the meshopt-ratio limit
// (gltf_meshopt.cpp).
qr_status	meshopt_decode(const qr_gltf *g, size_t view,
		    std::vector<unsigned char> *out, qr_diag *diag);
// The same, kept in c->decoded, for ATTRIBUTES data only (what is
// rotated).
qr_status	meshopt_decoded(Context *c, size_t view,
		    const unsigned char **out);
// Encodes count elements of stride bytes at data, the rotated contents
// of compressed view `view`, into the same compressed buffer, checked by
// decoding it again.  in_place: view takes the stream itself, its
// extension's members edited in c->doc; else *ext is the extension's
// JSON object for a new view.
qr_status	meshopt_encoded(Context *c, size_t view,
		    const unsigned char *data, size_t count, size_t stride,
		    bool in_place, std::string *ext);
// Whether meshopt stream[0, n) decodes to count elements of stride bytes
// equal to data (the internal check of a re-encoded view).
bool		meshopt_round_trip(const unsigned char *stream, size_t n,
		    const unsigned char *data, size_t count, size_t stride);

// Rotates the Draco-compressed data of primitive (m, p) (positions also
// moved by t when not NULL): decoded, rotated, re-encoded with the same
// method and quantization, appended to its buffer (gltf_draco.cpp).  A
// view that nothing else names is pointed at the new stream (c->moved),
// else a new view is added.
qr_status	rotate_draco(Context *c, size_t m, size_t p, const double *t);

// The values of accessor a as glTF defines them, as doubles: count
// elements of n components each (the first n of the element), sparse
// values in place of the base, zeros without a view.  A view compressed
// by meshopt is decoded when decode is set, else QR_ERR_UNSUPPORTED
// "meshopt-compressed WHAT cannot be read for a preview" (so are
// compressed sparse data); gltf_geometry.cpp.
qr_status	accessor_values(const qr_gltf *g, int64_t a, uint32_t n,
		    const char *what, std::vector<double> *out,
		    qr_diag *diag, bool decode = false);

// The Draco streams of one asset's primitives, each checked and decoded
// once however often a walk of its scenes reads it (a mesh that several
// nodes instance; positions, triangles and each attribute of a
// conversion), and kept while the cache lives.  A stream that fails is
// not kept: asking again fails again, the same way.
class DracoCache {
public:
	struct Stream;

	DracoCache();
	~DracoCache();
	DracoCache(const DracoCache &) = delete;
	DracoCache &operator=(const DracoCache &) = delete;

	// The stream of primitive (m, p) of g into *out, opened and decoded
	// at the first call.
	qr_status	open(const qr_gltf *g, size_t m, size_t p,
			    qr_diag *diag, const Stream **out);

private:
	std::map<std::pair<size_t, size_t>, std::unique_ptr<Stream>> streams_;
};

// The POSITION values of Draco primitive (m, p), decoded (integer codes
// as its accessor maps them), in the stream's point order, three a point,
// and *step, how far a value may be from what was encoded: the
// quantization step, a code of integer data, or 0 (float data).
qr_status	draco_positions(const qr_gltf *g, size_t m, size_t p,
		    std::vector<double> *pos, double *step,
		    DracoCache *cache, qr_diag *diag);
// The n values per point of a Draco primitive's attribute semantic, in
// the order draco_positions() gives the points, as its accessor reads
// them (normalized codes divided out); *found false (out empty) when the
// primitive's extension names no such attribute.  And the primitive's
// triangles, three point indices each.
qr_status	draco_values(const qr_gltf *g, size_t m, size_t p,
		    const char *semantic, uint32_t n, std::vector<double> *out,
		    bool *found, DracoCache *cache, qr_diag *diag);
qr_status	draco_triangles(const qr_gltf *g, size_t m, size_t p,
		    std::vector<double> *idx, DracoCache *cache,
		    qr_diag *diag);

// Whether every name in extensionsUsed is an extension quatrot knows
// (one it does not know may name byte ranges quatrot cannot see).
bool		extensions_all_known(const Context *c);
// How many "bufferView" members anywhere in doc name view (one that is
// not an index names every view), and the same for each of views views.
size_t		names_of_view(const qrj::Document &doc, size_t view);
std::vector<size_t> names_of_views(const qrj::Document &doc, size_t views);
// Sets member key of obj to text, adding it when obj has none.
void		set_member(qrj::Document *d, const qrj::Value &obj,
		    const char *key, const std::string &text);
// Rebuilds each buffer that a re-encoding touched (Buffer::recoded) and
// that out writes as plain bytes from the byte ranges that the views of
// *text (the output JSON) still reference, each range keeping its
// alignment; edits *text to match (gltf_output.cpp).
qr_status	compact_buffers(Context *c, const std::vector<size_t> &which,
		    std::string *text, Output *out);

// Bounds and sum of POSITION values.
struct Pivots {
	double		min[3] = { INFINITY, INFINITY, INFINITY };
	double		max[3] = { -INFINITY, -INFINITY, -INFINITY };
	long double	sum[3] = { 0, 0, 0 };
	uint64_t	count = 0;
};

// Adds the POSITION values of mesh m's primitives, placed by world, with
// morph targets at weights (the node's; NULL: the mesh's defaults), Draco
// and meshopt data decoded (gltf_geometry.cpp).
qr_status	add_mesh_positions(const qr_gltf *g, size_t m,
		    const double world[16], const std::vector<double> *weights,
		    Pivots *pv, qr_diag *diag);

// Shared pieces of arithmetic and text.
std::string	number(double v);		// shortest round trip; -0 -> 0
std::string	number_list(const double *v, size_t n);
void		mat4_mul(const double a[16], const double b[16], double out[16]);
// R and R^-1 = R^T as column-major 4x4 matrices.
void		rotation_mat4(const qr_rotation *rot, double r[16],
		    double rt[16]);
// q r for a glTF quaternion r = (x, y, z, w), through qr_quat_mul.
void		quat_left(const qr_rotation *rot, const double r[4],
		    double out[4]);
struct LNode;	// gltf_internal.hpp

// Node n's local transform as a column-major matrix, its rotation read
// as written or (unit) as the unit quaternion it stands for.
void		local_matrix(const LNode &n, double m[16], bool unit = false);
// A node whose local transform is the identity.
bool		identity_node(const LNode &n);
// One component as glTF reads it: normalized integers mapped to [0, 1]
// or [-1, 1].
double		component(const unsigned char *p, uint32_t type, int normalized);
std::string	base64(const unsigned char *p, size_t n);
// The largest code of a normalized integer type (5120 ... 5123), and the
// range of an integer type's codes (5120 ... 5125).
double		norm_scale(uint32_t type);
double		type_min(uint32_t type);
double		type_max(uint32_t type);
// Stores v (a code that fits, for integer types) as one component of
// type at p.
void		store_value(uint32_t type, double v, unsigned char *p);

} // namespace qrg

#endif // !QUATROT_GLTF_EDIT_HPP
