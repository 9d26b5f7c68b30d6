// qr_gltf_rotate: one entry for the three modes and --spin, every
// exception caught at the C boundary.  See include/quatrot/gltf_rotate.h.
#include <new>

#include "gltf_edit.hpp"
#include "gltf_internal.hpp"
#include "quatrot/gltf_rotate.h"

extern "C" qr_status
qr_gltf_rotate(const qr_gltf *g, void *bytes, size_t len,
    const qr_rotation *rot, const qr_gltf_request *req, qr_gltf_output *out,
    qr_gltf_diag *diag)
{
	qrg::Output *o = nullptr;

	*out = qr_gltf_output{};
	try {
		unsigned char *in = (unsigned char *)bytes;
		unsigned char *json = in;
		size_t json_len = len;
		qr_status st;

		o = new qrg::Output;
		qrg::Context &c = o->context;

		if (qr_gltf_is_glb(g)) {
			json = in + 20;
			json_len = (size_t)in[12] | (size_t)in[13] << 8 |
			    (size_t)in[14] << 16 | (size_t)in[15] << 24;
		}
		if ((st = c.open(g, json, json_len, rot, diag)) != QR_OK) {
			delete o;
			return st;
		}
		bool spin = req->spin_count >= 2;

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
			if (st != QR_OK) {
				delete o;
				return st;
			}
		}
		if (spin && (st = qrg::edit_spin(&c, req)) != QR_OK) {
			delete o;
			return st;
		}
		if ((st = qrg::finish(&c, in, len, req, o)) != QR_OK) {
			delete o;
			return st;
		}
		*out = o->out;
		out->owner = o;
		return QR_OK;
	} catch (const std::bad_alloc &) {
		delete o;
		return QR_ERR_NOMEM;
	} catch (const std::exception &e) {
		delete o;
		return qrg::fail_at(diag, QR_ERR_INTERNAL, "", "%s", e.what());
	} catch (...) {
		delete o;
		return qrg::fail_at(diag, QR_ERR_INTERNAL, "",
		    "unexpected exception");
	}
}

extern "C" void
qr_gltf_output_free(qr_gltf_output *out)
{
	delete (qrg::Output *)out->owner;
	*out = qr_gltf_output{};
}
