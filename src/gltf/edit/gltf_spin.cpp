// --spin: an animation that turns every scene about a pivot over time,
// added above what the mode made; see include/quatrot/gltf_rotate.h.
#include <string>
#include <vector>

#include "gltf_edit.hpp"
#include "gltf_internal.hpp"
#include "quatrot/gltf_rotate.h"

namespace qrg {

namespace {

// A node's JSON: a name, children, and a translation unless it is zero.
std::string
spin_node(const char *name, const uint32_t *children, size_t count,
    const double t[3])
{
	std::string node = std::string("{\"name\":\"") + name + "\"";

	if (count > 0) {
		node += ",\"children\":[";
		for (size_t i = 0; i < count; i++)
			node += (i > 0 ? "," : "") + std::to_string(children[i]);
		node += "]";
	}
	if (t[0] != 0 || t[1] != 0 || t[2] != 0)
		node += ",\"translation\":" + number_list(t, 3);
	return node + "}";
}

} // namespace

qr_status
edit_spin(Context *c, const qr_gltf_request *req)
{
	const double p[3] = { req->spin_pivot.x, req->spin_pivot.y,
	    req->spin_pivot.z };
	const double minus_p[3] = { -p[0], -p[1], -p[2] };
	bool pivoted = p[0] != 0 || p[1] != 0 || p[2] != 0;
	// Root mode without --spin puts its node above the roots; with it,
	// the spin's nodes go above that one.
	bool root = req->mode == QR_GLTF_ROOT && !c->rot->is_identity;
	Wrapper under = root_wrapper(c);
	std::vector<size_t> spinning;	// the animated node of each scene
	Wrapper wrap = [&](const uint32_t *children, size_t count) {
		uint32_t below;

		if (root) {
			below = (uint32_t)under(children, count);
			children = &below;
			count = 1;
		}
		if (pivoted) {
			below = (uint32_t)c->nodes.add(spin_node(
			    "quatrot-spin-pivot", children, count, minus_p));
			children = &below;
			count = 1;
		}
		const double zero[3] = { 0, 0, 0 };
		size_t top = c->nodes.add(spin_node("quatrot-spin", children,
		    count, pivoted ? p : zero));

		spinning.push_back(top);
		return top;
	};
	size_t scenes = 0;
	qr_status st = wrap_scenes(c, wrap, &scenes);

	if (st != QR_OK)
		return st;
	if (scenes == 0) {
		c->note("spin: no scene has nodes, so nothing to turn; no "
		    "animation added");
		return QR_OK;
	}
	// Times and keys as float; the last time is the duration itself.
	size_t n = req->spin_count;
	std::vector<float> times(n), keys(4 * n);

	for (size_t k = 0; k < n; k++) {
		const qr_quat &q = req->spin_keys[k];

		times[k] = (float)(req->spin_duration * (double)k /
		    (double)(n - 1));
		keys[4 * k] = (float)q.x;
		keys[4 * k + 1] = (float)q.y;
		keys[4 * k + 2] = (float)q.z;
		keys[4 * k + 3] = (float)q.w;
	}
	times[n - 1] = (float)req->spin_duration;
	double lo = times[0], hi = times[n - 1];
	size_t b = !c->buffers.empty() && !c->buffers[0].no_data ? 0 :
	    c->add_buffer();
	size_t input = add_float_accessor(c, b, times, n, "SCALAR",
	    ",\"min\":" + number_list(&lo, 1) + ",\"max\":" +
	    number_list(&hi, 1));
	size_t output = add_float_accessor(c, b, keys, n, "VEC4", "");
	std::string channels;

	for (size_t node : spinning)
		channels += (channels.empty() ? "" : ",") + std::string(
		    "{\"sampler\":0,\"target\":{\"node\":") +
		    std::to_string(node) + ",\"path\":\"rotation\"}}";
	size_t index = c->animations.add("{\"name\":\"quatrot-spin\","
	    "\"channels\":[" + channels + "],\"samplers\":[{\"input\":" +
	    std::to_string(input) + ",\"interpolation\":\"LINEAR\","
	    "\"output\":" + std::to_string(output) + "}]}");

	c->note("spin: animation " + std::to_string(index) + " \"quatrot-spin\""
	    ", " + std::to_string(n) + " keys over " + number(hi) + " s, " +
	    std::to_string(scenes) + " scene" + (scenes == 1 ? "" : "s"));
	return QR_OK;
}

} // namespace qrg
