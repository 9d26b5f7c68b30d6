// Draco streams, whatever holds them (a glTF primitive's bufferView, a
// .drc file): what the header says before anything is decoded, decoding,
// and the quantization an attribute was stored with.  Draco 1.5.5 lacks
// the security fixes of 1.5.6, so every caller reads the counts first and
// bounds them by the stream's size before asking Draco to decode.
#ifndef QUATROT_DRACO_STREAM_HPP
#define QUATROT_DRACO_STREAM_HPP

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include <draco/point_cloud/point_cloud.h>

#include "quatrot/diag.h"

namespace qrd {

// What a Draco stream says of its size before any of it is decoded
// (Draco bitstream specification: header, metadata, connectivity).
struct DracoCounts {
	bool		mesh = false;		// else a point cloud
	bool		sequential = false;	// else edgebreaker or kd-tree
	uint64_t	faces = 0;
	uint64_t	points = 0;		// sequential: exact; edgebreaker:
						// encoded vertices (a lower bound)
	bool		points_exact = false;
};

// Reads the counts of stream p[0, n) into *out; false (with d's message
// set) when the header is malformed, or of a version this reader does not
// know.
bool	read_counts(const unsigned char *p, size_t n, DracoCounts *out,
	    qr_diag *d);

// The geometry of stream p[0, n): a draco::Mesh when its header says
// mesh, else a point cloud; raw leaves attributes quantized (for their
// codes and quantization).  nullptr, with d's message set, when Draco
// refuses it.
std::unique_ptr<draco::PointCloud> decode(const unsigned char *p, size_t n,
	    bool raw, qr_diag *d);

// Whether every value of pc's float attributes is a finite number (a
// float attribute's stream holds any bits, and NaN would become NaN in
// the output, bounds of NaN or a degenerate pivot); false, with d's
// message naming the attribute and the value, where one is not.
bool	all_finite(const draco::PointCloud &pc, qr_diag *d);

// The quantization bits an attribute was stored with (of a raw decode),
// or -1.
int	bits_of(const draco::PointAttribute &att);

} // namespace qrd

#endif // !QUATROT_DRACO_STREAM_HPP
