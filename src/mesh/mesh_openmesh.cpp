/*
 * PLY, OFF and STL output of a finished mesh through OpenMesh's writers;
 * see mesh_write.h.  OpenMesh's readers are not used: its OBJ reader
 * writes out of bounds and its PLY reader trusts header counts, so the
 * mesh comes from quatrot's own readers.
 */
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <new>
#include <sstream>
#include <string>
#include <vector>

/*
 * OpenMesh's vectors are left uninitialized by their default constructor
 * on purpose, and its property arrays grow by pushing one: gcc 12 warns
 * about that inside OpenMesh's templates, which set each value after.
 */
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include "mesh_write.h"

namespace {

struct Traits : OpenMesh::DefaultTraits {
	typedef OpenMesh::Vec3d Point;
	typedef OpenMesh::Vec3d Normal;
	typedef OpenMesh::Vec2d TexCoord2D;
	typedef OpenMesh::Vec4f Color;
};

typedef OpenMesh::PolyMesh_ArrayKernelT<Traits> PolyMesh;

/* What the mesh's arrays hold, by vertex. */
struct Source {
	const struct qr_mesh *m;

	/* Vector i of a (3 or 2 numbers), as doubles. */
	void get(const struct qr_array &a, size_t i, double *out) const
	{
		qr_mesh_get(m, &a, i, out);
	}
	bool has_normals() const { return m->normals.count > 0; }
	bool has_texcoords() const { return m->texcoords.count > 0; }
	bool has_colors() const { return m->colors.count > 0; }
};

/* Adds vertex i of s to pm with its attributes. */
PolyMesh::VertexHandle
add_vertex(PolyMesh &pm, const Source &s, size_t i)
{
	double p[3], n[3], t[2];

	s.get(s.m->positions, i, p);
	PolyMesh::VertexHandle vh = pm.add_vertex(PolyMesh::Point(p[0], p[1],
	    p[2]));

	if (s.has_normals()) {
		s.get(s.m->normals, i, n);
		pm.set_normal(vh, PolyMesh::Normal(n[0], n[1], n[2]));
	}
	if (s.has_texcoords()) {
		s.get(s.m->texcoords, i, t);
		pm.set_texcoord2D(vh, PolyMesh::TexCoord2D(t[0], t[1]));
	}
	if (s.has_colors()) {
		const float *c = static_cast<const float *>(
		    s.m->colors.data) + 4 * i;
		pm.set_color(vh, PolyMesh::Color(c[0], c[1], c[2], c[3]));
	}
	return vh;
}

/*
 * Builds the OpenMesh mesh.  A face the halfedge structure refuses (a
 * non-manifold edge or vertex) gets vertices of its own, copies of its
 * corners, as OpenMesh's own importer does; a face naming one vertex
 * twice is dropped.  Both are counted in out.
 */
void
build(const Source &s, PolyMesh &pm, struct qr_mesh_written *out)
{
	const struct qr_mesh *m = s.m;
	const uint32_t *faces = static_cast<const uint32_t *>(m->faces.data);
	const uint32_t *c = static_cast<const uint32_t *>(m->corners.data);
	std::vector<PolyMesh::VertexHandle> vh, face;
	size_t i, f, at = 0;

	if (s.has_normals())
		pm.request_vertex_normals();
	if (s.has_texcoords())
		pm.request_vertex_texcoords2D();
	if (s.has_colors())
		pm.request_vertex_colors();
	vh.reserve(m->positions.count);
	for (i = 0; i < m->positions.count; i++)
		vh.push_back(add_vertex(pm, s, i));
	for (f = 0; f < m->faces.count; at += faces[f], f++) {
		bool repeated = false;

		face.clear();
		for (i = 0; i < faces[f]; i++) {
			for (size_t k = 0; k < i; k++)
				repeated |= c[at + k] == c[at + i];
			face.push_back(vh[c[at + i]]);
		}
		if (repeated) {
			out->dropped++;
			continue;
		}
		if (pm.add_face(face).is_valid())
			continue;
		for (i = 0; i < faces[f]; i++)
			face[i] = add_vertex(pm, s, c[at + i]);
		pm.add_face(face);
		out->duplicated++;
	}
}

} // namespace

extern "C" qr_status
qr_mesh_write_openmesh(const struct qr_mesh *m, enum qr_mesh_format format,
    int binary, struct qr_mesh_written *out, struct qr_diag *diag)
{
	memset(out, 0, sizeof(*out));
	/* PLY and STL store floats; OFF writes the doubles as text. */
	if (format != QR_MESH_OFF && !qr_mesh_fits_float(m))
		return qr_diag_set(diag, QR_ERR_UNSUPPORTED, 0,
		    "a value beyond the range of float");
	try {
		namespace IO = OpenMesh::IO;
		PolyMesh pm;
		Source s = { m };
		IO::Options opt;
		std::ostringstream text;
		std::string bytes;
		const char *ext = format == QR_MESH_PLY ? ".ply" :
		    format == QR_MESH_OFF ? ".off" : ".stl";

		/* OpenMesh reports on its own streams; the library never
		 * prints. */
		omerr().disable();
		omout().disable();
		omlog().disable();
		build(s, pm, out);
		if (format != QR_MESH_STL) {
			if (s.has_normals())
				opt += IO::Options::VertexNormal;
			if (s.has_texcoords())
				opt += IO::Options::VertexTexCoord;
			if (s.has_colors())
				opt += IO::Options::VertexColor;
			if (s.has_colors() && m->has_alpha)
				opt += IO::Options::ColorAlpha;
		}
		if (binary != 0)
			opt += IO::Options::Binary;
		if (binary == 2)
			opt += IO::Options::MSB;
		if (!IO::write_mesh(pm, text, ext, opt, 9))
			return qr_diag_set(diag, QR_ERR_INTERNAL, 0,
			    "OpenMesh's %s writer failed", ext + 1);
		bytes = text.str();
		if ((out->data = static_cast<unsigned char *>(
		    malloc(bytes.size() + 1))) == NULL)
			return QR_ERR_NOMEM;
		memcpy(out->data, bytes.data(), bytes.size());
		out->len = bytes.size();
		return QR_OK;
	} catch (const std::bad_alloc &) {
		return QR_ERR_NOMEM;
	} catch (const std::exception &e) {
		return qr_diag_set(diag, QR_ERR_INTERNAL, 0, "OpenMesh: %s",
		    e.what());
	} catch (...) {
		return qr_diag_set(diag, QR_ERR_INTERNAL, 0,
		    "OpenMesh: an unknown exception");
	}
}
