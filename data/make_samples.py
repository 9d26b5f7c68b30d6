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


def write_tower():
    # A Z-up scene as CAD tools and Blender's raw data have it: a 1 x 1 x 3
    # tower standing on the XY plane, with flat normals (24 vertices, 12
    # triangles), turning a half-turn about its own Z axis over two
    # seconds.  The buffer is an external file, so that -t glb has
    # something to embed.
    import json
    faces = [  # (normal, the axis along u, the axis along v), all outward
        ((1, 0, 0), (0, 1, 0), (0, 0, 1)), ((-1, 0, 0), (0, 0, 1), (0, 1, 0)),
        ((0, 1, 0), (0, 0, 1), (1, 0, 0)), ((0, -1, 0), (1, 0, 0), (0, 0, 1)),
        ((0, 0, 1), (1, 0, 0), (0, 1, 0)), ((0, 0, -1), (0, 1, 0), (1, 0, 0))]
    half = (0.5, 0.5, 1.5)
    positions, normals, indices = [], [], []
    for n, u, v in faces:
        base = len(positions)
        for su, sv in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
            positions.append(tuple(
                half[k] * (n[k] + su * u[k] + sv * v[k]) + (1.5 if k == 2
                                                            else 0)
                for k in range(3)))
            normals.append(n)
        indices += [base, base + 1, base + 2, base, base + 2, base + 3]
    times = [0.0, 1.0, 2.0]
    s = 0.5 ** 0.5
    spins = [(0, 0, 0, 1), (0, 0, s, s), (0, 0, 1, 0)]
    parts = [
        b"".join(struct.pack("<3f", *p) for p in positions),
        b"".join(struct.pack("<3f", *n) for n in normals),
        struct.pack("<%dH" % len(indices), *indices) + b"\0\0" *
        (len(indices) % 2),
        struct.pack("<3f", *times),
        b"".join(struct.pack("<4f", *q) for q in spins)]
    views, offset = [], 0
    for i, part in enumerate(parts):
        view = {"buffer": 0, "byteOffset": offset, "byteLength": len(part)}
        if i < 3:
            view["target"] = 34963 if i == 2 else 34962
        views.append(view)
        offset += len(part)
    views[2]["byteLength"] = 2 * len(indices)
    doc = {
        "asset": {"version": "2.0", "generator": "quatrot make_samples.py"},
        "scene": 0,
        "scenes": [{"name": "Z-up", "nodes": [0]}],
        "nodes": [{"name": "tower", "mesh": 0, "translation": [2, 0, 0]}],
        "meshes": [{"name": "tower", "primitives": [{
            "attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2}]}],
        "animations": [{"name": "turn", "channels": [
            {"sampler": 0, "target": {"node": 0, "path": "rotation"}}],
            "samplers": [{"input": 3, "output": 4,
                          "interpolation": "LINEAR"}]}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 24,
             "type": "VEC3", "min": [-0.5, -0.5, 0], "max": [0.5, 0.5, 3]},
            {"bufferView": 1, "componentType": 5126, "count": 24,
             "type": "VEC3"},
            {"bufferView": 2, "componentType": 5123, "count": len(indices),
             "type": "SCALAR"},
            {"bufferView": 3, "componentType": 5126, "count": 3,
             "type": "SCALAR", "min": [0], "max": [2]},
            {"bufferView": 4, "componentType": 5126, "count": 3,
             "type": "VEC4"}],
        "bufferViews": views,
        "buffers": [{"uri": "tower_zup.bin", "byteLength": offset}],
    }
    with open("tower_zup.bin", "wb") as f:
        f.write(b"".join(parts))
    with open("tower_zup.gltf", "w", newline="\n") as f:
        f.write(json.dumps(doc, indent=2) + "\n")


write_tower()
