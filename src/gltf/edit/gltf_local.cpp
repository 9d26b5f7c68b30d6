// --mode local: every mesh's vertex data rotated in its own frame about
// the pivot (a given point in mesh coordinates, or each mesh's own centre
// or centroid), nodes untouched.  See gltf_edit.hpp.
#include <cmath>
#include <cstring>

#include "gltf_edit.hpp"
#include "gltf_internal.hpp"

namespace qrg {

qr_status
edit_local(Context *c, const qr_gltf_request *req)
{
	static const double identity[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1,
	    0, 0, 0, 0, 1 };
	AccessorEdits edits(c);
	size_t meshes = qr_gltf_count(c->g, QR_GLTF_MESHES);
	qr_status st;

	for (size_t m = 0; m < meshes; m++) {
		double t[3];

		std::memcpy(t, c->rot->t, sizeof(t));
		if (req->local_pivot != 0) {
			Pivots pv;
			double p[3], rp[3];

			if ((st = add_mesh_positions(c->g, m, identity,
			    nullptr, &pv, c->diag)) != QR_OK)
				return st;
			for (int k = 0; k < 3 && pv.count > 0; k++)
				p[k] = req->local_pivot == 1 ?
				    pv.min[k] / 2 + pv.max[k] / 2 :
				    (double)(pv.sum[k] / (long double)pv.count);
			for (int k = 0; k < 3 && pv.count == 0; k++)
				p[k] = 0;
			// P = p - R p, as qr_rotation_init computes it.
			for (int k = 0; k < 3; k++)
				rp[k] = c->rot->r.m[k * 3 + 0] * p[0] +
				    c->rot->r.m[k * 3 + 1] * p[1] +
				    c->rot->r.m[k * 3 + 2] * p[2];
			for (int k = 0; k < 3; k++)
				t[k] = p[k] - rp[k];
		}
		bool moved = t[0] != 0 || t[1] != 0 || t[2] != 0;

		if ((st = want_mesh(c, &edits, m, moved ? t : nullptr)) !=
		    QR_OK)
			return st;
	}
	return edits.apply();
}

} // namespace qrg
