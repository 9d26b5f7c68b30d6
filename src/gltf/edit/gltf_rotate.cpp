// qr_gltf_rotate: one entry for the three modes and --spin, every
// exception caught at the C boundary.  See include/quatrot/gltf_rotate.h.
#include <memory>
#include <new>

#include "gltf_edit.hpp"
#include "gltf_internal.hpp"
#include "quatrot/gltf_rotate.h"

namespace {

// The edits of one request on g, into o.
qr_status
rotate(const qr_gltf *g, unsigned char *in, size_t len,
    const qr_rotation *rot, const qr_gltf_request *req, qrg::Output *o,
    qr_diag *diag)
{
	qrg::Context &c = o->context;
	unsigned char *json = in;
	size_t json_len = len;
	bool spin = req->spin_count >= 2;
	qr_status st;

	// The loader checked the container: its JSON chunk is edited.
	if (qr_gltf_is_glb(g)) {
		qrg::GlbParts parts;

		if ((st = qrg::glb_split(in, len, &parts, diag)) != QR_OK)
			return st;
		json = in + (parts.json - in);
		json_len = parts.json_len;
	}
	if ((st = c.open(g, json, json_len, rot, diag)) != QR_OK)
		return st;
	if (!rot->is_identity) {
		switch (req->mode) {
		case QR_GLTF_ROOT:
			// With --spin, the root node comes with it.
			st = spin ? QR_OK : qrg::edit_root(&c);
			break;
		case QR_GLTF_BAKE:
			st = qrg::edit_bake(&c);
			break;
		case QR_GLTF_LOCAL:
			st = qrg::edit_local(&c, req);
			break;
		}
		if (st != QR_OK)
			return st;
	}
	if (spin && (st = qrg::edit_spin(&c, req)) != QR_OK)
		return st;
	return qrg::finish(&c, in, len, req, o);
}

} // namespace

extern "C" qr_status
qr_gltf_rotate(const qr_gltf *g, void *bytes, size_t len,
    const qr_rotation *rot, const qr_gltf_request *req, qr_gltf_output *out,
    qr_diag *diag)
{
	*out = qr_gltf_output{};
	return qrg::at_boundary(diag, [&]() {
		std::unique_ptr<qrg::Output> o(new qrg::Output);
		qr_status st = rotate(g, static_cast<unsigned char *>(bytes),
		    len, rot, req, o.get(), diag);

		if (st != QR_OK)
			return st;
		*out = o->out;
		out->owner = o.release();
		return QR_OK;
	});
}

extern "C" void
qr_gltf_output_free(qr_gltf_output *out)
{
	delete (qrg::Output *)out->owner;
	*out = qr_gltf_output{};
}
