#!/usr/bin/env python3
"""Writes the sample assets in data/: a unit cube with normals, in OBJ and
in every PLY encoding, plus a few files that exercise the stream edit's
corners.  Run it from data/; the outputs are committed, so only a change
to this script needs a rerun."""

import struct

# The 8 corners of a unit cube centred on (0.5, 0.5, 0.5), six face normals
# and the quads that use them (1-based for OBJ).
CORNERS = [(x, y, z) for z in (0, 1) for y in (0, 1) for x in (0, 1)]
NORMALS = [(0, 0, -1), (0, 0, 1), (0, -1, 0), (0, 1, 0), (-1, 0, 0), (1, 0, 0)]
QUADS = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2),
         (1, 3, 7, 5)]


def write_obj():
    lines = ["# quatrot sample: a unit cube", "mtllib cube.mtl", "o cube",
             "g faces"]
    lines += ["v %g %g %g" % c for c in CORNERS]
    lines += ["vt 0 0", "vt 1 0", "vt 1 1", "vt 0 1"]
    lines += ["vn %g %g %g" % n for n in NORMALS]
    lines += ["usemtl grey", "s off"]
    for i, q in enumerate(QUADS):
        lines.append("f " + " ".join("%d/%d/%d" % (v + 1, k + 1, i + 1)
                                     for k, v in enumerate(q)))
    lines.append("l 1 8")
    with open("cube.obj", "w", newline="\n") as f:
        f.write("\n".join(lines) + "\n")
    with open("cube.mtl", "w", newline="\n") as f:
        f.write("newmtl grey\nKd 0.5 0.5 0.5\n")


def ply_header(fmt, ptype="float"):
    # Vertex positions and per-vertex normals (the corner's direction from
    # the centre, not unit length: any direction will do), a colour, then
    # the faces with a per-face property after the list.
    return ("ply\nformat %s 1.0\ncomment quatrot sample: a unit cube\n"
            "element vertex 8\nproperty %s x\nproperty %s y\nproperty %s z\n"
            "property %s nx\nproperty %s ny\nproperty %s nz\n"
            "property uchar red\nproperty uchar green\nproperty uchar blue\n"
            "element face 6\nproperty list uchar int vertex_indices\n"
            "property uchar flags\nend_header\n"
            % ((fmt,) + (ptype,) * 6)).encode()


def vertex_rows():
    for i, (x, y, z) in enumerate(CORNERS):
        yield (x, y, z, 2 * x - 1, 2 * y - 1, 2 * z - 1, 30 * i, 255 - 30 * i,
               7 * i)


def write_ply_ascii():
    body = ["%g %g %g %g %g %g %d %d %d" % r for r in vertex_rows()]
    body += ["4 %d %d %d %d %d" % (q + (i,)) for i, q in enumerate(QUADS)]
    with open("cube_ascii.ply", "wb") as f:
        f.write(ply_header("ascii") + ("\n".join(body) + "\n").encode())


def write_ply_binary(name, fmt, order, ptype="float", code="f"):
    with open(name, "wb") as f:
        f.write(ply_header(fmt, ptype))
        for r in vertex_rows():
            f.write(struct.pack(order + code * 6 + "BBB", *r))
        for i, q in enumerate(QUADS):
            f.write(struct.pack(order + "B4iB", 4, *q, i))


def write_ply_int():
    # Integer coordinates: quarter-turns only.
    with open("cube_short.ply", "wb") as f:
        f.write(b"ply\nformat binary_little_endian 1.0\nelement vertex 8\n"
                b"property short x\nproperty short y\nproperty short z\n"
                b"end_header\n")
        for x, y, z in CORNERS:
            f.write(struct.pack("<3h", 100 * x - 50, 100 * y - 50,
                                100 * z - 50))


write_obj()
write_ply_ascii()
write_ply_binary("cube_le.ply", "binary_little_endian", "<")
write_ply_binary("cube_be.ply", "binary_big_endian", ">")
write_ply_binary("cube_f64.ply", "binary_little_endian", "<", "double", "d")
write_ply_int()


def write_gltf():
    # One triangle in a data: URI buffer, one node that moves it, one
    # scene; and the same as GLB with the buffer in the BIN chunk.
    import base64
    import json
    positions = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
    doc = {
        "asset": {"version": "2.0", "generator": "quatrot make_samples.py"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0, "translation": [1, 0, 0]}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3,
                       "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}],
        "bufferViews": [{"buffer": 0, "byteLength": 36, "target": 34962}],
        "buffers": [{"byteLength": 36}],
    }
    embedded = json.loads(json.dumps(doc))
    embedded["buffers"][0]["uri"] = (
        "data:application/octet-stream;base64," +
        base64.b64encode(positions).decode())
    with open("triangle.gltf", "w", newline="\n") as f:
        f.write(json.dumps(embedded, indent=2) + "\n")
    text = json.dumps(doc, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 4)
    body = struct.pack("<II", len(text), 0x4E4F534A) + text
    body += struct.pack("<II", len(positions), 0x004E4942) + positions
    with open("triangle.glb", "wb") as f:
        f.write(struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body)


write_gltf()
