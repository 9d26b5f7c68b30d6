#!/usr/bin/env python3
"""Seeds for the glTF fuzz harness (tests/fuzz/fuzz_gltf.cpp).

usage: make_gltf_seeds.py [DIR]

Writes small .glb and .gltf assets to DIR (default: tests/fuzz/corpus/gltf
next to this script), each built here from numpy arrays with the accessor
encoder of tests/gltf/test_harness.py (its Builder and Data), each aimed
at one part of the loader or of the rotation: a node hierarchy with TRS
and matrix nodes, animations of translation, rotation and scale (LINEAR,
STEP and CUBICSPLINE), a skin with inverse bind matrices, sparse
accessors, morph targets with a weights animation, KHR_mesh_quantization
int8 and int16 attributes, cameras and KHR_lights_punctual, the
EXT_mesh_gpu_instancing attributes, accessors that share bytes, .gltf
files whose buffer is a data: URI, a Draco mesh whose stream carries
metadata and a Draco point cloud.  Nothing of quatrot is used here, and
the output is the same on every run.
"""

from __future__ import annotations

import base64
import json
import os
import struct
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "gltf"))
sys.dont_write_bytecode = True

import synthetic  # noqa: E402
import test_harness as th  # noqa: E402

Data = th.Data
FLOAT, BYTE, UBYTE, SHORT, USHORT, UINT = th.FLOAT, th.BYTE, th.UBYTE, th.SHORT, th.USHORT, th.UINT
ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER = 34962, 34963


def quat(axis, deg):
    """A glTF [x, y, z, w] rotation of deg degrees about axis."""
    return th.xyzw(th.quat_axis_angle(axis, deg))


def triangle():
    pos = np.array([[0, 0, 0], [1, 0, 0.25], [0, 1, 0.5]], dtype=float)
    return pos, th.tri_normals(pos)


def quad():
    """Four corners of a unit square, its normals and two triangles."""
    pos = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], dtype=float)
    nrm = np.tile([0, 0, 1.0], (4, 1))
    return pos, nrm, np.array([0, 1, 2, 0, 2, 3], dtype=float)


def new_builder():
    b = th.Builder()
    b.j["asset"]["generator"] = "quatrot make_gltf_seeds.py"
    return b


def document(b):
    """The JSON of the builder with its one buffer (no uri)."""
    b._align()
    j = dict(b.j)
    j["buffers"] = [{"byteLength": len(b.bin)}]
    return j, bytes(b.bin)


def pack_glb(j, body):
    js = json.dumps(j, separators=(",", ":")).encode()
    js += b" " * (-len(js) % 4)
    out = struct.pack("<4sII", b"glTF", 2, 12 + 8 + len(js) + 8 + len(body))
    out += struct.pack("<II", len(js), 0x4E4F534A) + js
    out += struct.pack("<II", len(body), 0x004E4942) + body
    return out


def pack_gltf(j, body):
    """A .gltf whose one buffer is a base64 data: URI, pretty-printed."""
    j = json.loads(json.dumps(j))
    j["buffers"][0]["uri"] = "data:application/octet-stream;base64," + \
        base64.b64encode(body).decode()
    return (json.dumps(j, indent=1) + "\n").encode()


def glb(b):
    return pack_glb(*document(b))


def gltf(b):
    return pack_gltf(*document(b))


def mesh_triangle(b, **extra_attributes):
    """A mesh of one triangle (POSITION and NORMAL); its index."""
    pos, nrm = triangle()
    attrs = {"POSITION": b.accessor(Data(pos, minmax=True), ARRAY_BUFFER),
             "NORMAL": b.accessor(Data(nrm), ARRAY_BUFFER)}
    attrs.update(extra_attributes)
    b.j.setdefault("meshes", []).append({"primitives": [{"attributes": attrs}]})
    return len(b.j["meshes"]) - 1


def scene(b, roots, nodes):
    b.j["scene"] = 0
    b.j["scenes"] = [{"nodes": list(roots)}]
    b.j["nodes"] = nodes


def hierarchy():
    """TRS nodes, matrix nodes and plain nodes, two scenes, one mesh used
    four times."""
    b = new_builder()
    m = mesh_triangle(b)
    r = np.array(th.ws.rotation_matrix_wxyz(th.quat_axis_angle([1, 1, 0], 50)))
    mat = np.eye(4)
    mat[:3, :3] = r * 1.5
    mat[:3, 3] = [0.5, -2, 4]
    scene(b, [0, 4], [
        {"name": "root", "translation": [1, 2, 3], "rotation": quat([0, 1, 0], 30),
         "scale": [2, 2, 2], "children": [1, 2]},
        {"translation": [0.5, 0, 0], "mesh": m},
        {"matrix": [float(x) for x in mat.T.reshape(-1)], "children": [3]},
        {"rotation": quat([0, 0, 1], -75), "scale": [1, 3, 0.5], "mesh": m},
        {"matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 3, 0, 0, 1], "mesh": m,
         "children": [5]},
        {"scale": [-1, 1, 1], "mesh": m},
        {"matrix": [0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1], "children": [7]},
        {"translation": [0, 0, -1], "mesh": m},
    ])
    b.j["scenes"].append({"nodes": [6]})
    return glb(b)


def animation(as_gltf=False):
    """Translation (CUBICSPLINE), rotation (LINEAR and CUBICSPLINE) and
    scale (STEP) channels, one input shared by two samplers."""
    b = new_builder()
    m = mesh_triangle(b)
    scene(b, [0, 1], [
        {"translation": [1, 0, 0], "rotation": quat([0, 0, 1], 10), "mesh": m},
        {"translation": [0, 0, 2], "children": [2]},
        {"scale": [1, 1, 1], "mesh": m},
    ])
    t = b.accessor(Data(np.array([0.0, 1.0, 2.5]), minmax=True))
    vals = np.array([[0, 0, 0], [2, 1, 0], [0, 3, -1]], dtype=float)
    tin = np.array([[0, 0, 0], [1, -1, 2], [0.5, 0.5, 0.5]], dtype=float)
    tout = np.array([[1, 2, 0], [-1, 0, 1], [0, 0, 0]], dtype=float)
    cubic_t = np.stack([tin, vals, tout], axis=1).reshape(-1, 3)
    rots = np.array([quat([0, 0, 1], a) for a in (0, 120, 250)])
    rin = np.zeros((3, 4))
    rin[:, 1] = 0.25
    cubic_r = np.stack([rin, rots, -rin], axis=1).reshape(-1, 4)
    scales = np.array([[1, 1, 1], [2, 2, 2], [0.5, 1, 3]], dtype=float)
    samplers = [
        {"input": t, "output": b.accessor(Data(cubic_t)), "interpolation": "CUBICSPLINE"},
        {"input": t, "output": b.accessor(Data(rots)), "interpolation": "LINEAR"},
        {"input": b.accessor(Data(np.array([0.0, 0.5, 1.0]), minmax=True)),
         "output": b.accessor(Data(scales)), "interpolation": "STEP"},
        {"input": t, "output": b.accessor(Data(cubic_r)), "interpolation": "CUBICSPLINE"},
    ]
    b.j["animations"] = [
        {"name": "move", "samplers": samplers[:3], "channels": [
            {"sampler": 0, "target": {"node": 1, "path": "translation"}},
            {"sampler": 1, "target": {"node": 0, "path": "rotation"}},
            {"sampler": 2, "target": {"node": 2, "path": "scale"}}]},
        {"samplers": [samplers[3]], "channels": [
            {"sampler": 0, "target": {"node": 2, "path": "rotation"}}]},
    ]
    return gltf(b) if as_gltf else glb(b)


def skin():
    """A strip skinned to three joints with inverse bind matrices, a
    skeleton root, the joints animated."""
    b = new_builder()
    pos = np.array([[x, y, 0] for y in (0, 1, 2) for x in (-0.5, 0.5)], dtype=float)
    nrm = np.tile([0, 0, 1.0], (len(pos), 1))
    joints = np.array([[0, 1, 0, 0]] * 2 + [[1, 2, 0, 0]] * 4, dtype=float)
    w = np.array([[1, 0, 0, 0]] * 2 + [[0.5, 0.5, 0, 0]] * 2 + [[0.25, 0.75, 0, 0]] * 2)
    b.j["meshes"] = [{"primitives": [{"attributes": {
        "POSITION": b.accessor(Data(pos, minmax=True), ARRAY_BUFFER),
        "NORMAL": b.accessor(Data(nrm), ARRAY_BUFFER),
        "JOINTS_0": b.accessor(Data(joints, USHORT), ARRAY_BUFFER),
        "WEIGHTS_0": b.accessor(Data(w), ARRAY_BUFFER)}}]}]
    ibm = np.stack([np.eye(4)] * 3)
    ibm[1][:3, 3] = [0, -1, 0]
    ibm[2][:3, 3] = [0, -2, 0]
    ibm[2][:3, :3] = th.ws.rotation_matrix_wxyz(th.quat_axis_angle([0, 0, 1], -20))
    ibm_acc = b.accessor(Data(ibm.transpose(0, 2, 1).reshape(-1, 16)))
    scene(b, [0, 1], [
        {"mesh": 0, "skin": 0},
        {"translation": [0.25, 0, 0], "rotation": quat([0, 1, 0], 15), "children": [2]},
        {"translation": [0, 1, 0], "children": [3]},
        {"translation": [0, 1, 0], "rotation": quat([0, 0, 1], 20)},
    ])
    b.j["skins"] = [{"joints": [1, 2, 3], "inverseBindMatrices": ibm_acc, "skeleton": 1}]
    t = b.accessor(Data(np.array([0.0, 1.0]), minmax=True))
    rots = np.array([quat([1, 0, 0], a) for a in (0, 60)])
    b.j["animations"] = [{"samplers": [
        {"input": t, "output": b.accessor(Data(rots)), "interpolation": "LINEAR"}],
        "channels": [{"sampler": 0, "target": {"node": 2, "path": "rotation"}}]}]
    return glb(b)


def sparse():
    """Sparse POSITION over a base, one without a base (zeros), and a
    sparse NORMAL."""
    b = new_builder()
    pos = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0.5, 0.5, 1]], dtype=float)
    pos2 = np.zeros((4, 3))
    pos2[[1, 3]] = [[2, 0, 1], [0, -2, 1]]
    nrm = np.tile([0, 0, 1.0], (5, 1))
    nrm[2] = [0, 1, 0]
    b.j["meshes"] = [
        {"primitives": [{"attributes": {
            "POSITION": b.accessor(Data(pos, sparse=[1, 4], minmax=True)),
            "NORMAL": b.accessor(Data(nrm, sparse=[2]))}}]},
        {"primitives": [{"attributes": {
            "POSITION": b.accessor(Data(pos2, sparse=[1, 3], no_base=True, minmax=True))}}]},
    ]
    scene(b, [0, 1], [{"mesh": 0, "translation": [0, 0, 1]}, {"mesh": 1}])
    return glb(b)


def morph():
    """Two morph targets (POSITION and NORMAL deltas), mesh and node
    weights, a weights animation."""
    b = new_builder()
    pos, nrm, idx = quad()
    d1 = np.array([[0, 0, 1], [0, 0, 0], [0, 0, -1], [0, 0, 0]], dtype=float)
    d2 = np.array([[0.5, 0, 0], [0, 0.5, 0], [0, 0, 0.5], [0, 0, 0]], dtype=float)
    n1 = np.array([[0.1, 0, 0]] * 4, dtype=float)
    prim = {"attributes": {
        "POSITION": b.accessor(Data(pos, minmax=True), ARRAY_BUFFER),
        "NORMAL": b.accessor(Data(nrm), ARRAY_BUFFER)},
        "indices": b.accessor(Data(idx, USHORT), ELEMENT_ARRAY_BUFFER),
        "targets": [{"POSITION": b.accessor(Data(d1, minmax=True)),
                     "NORMAL": b.accessor(Data(n1))},
                    {"POSITION": b.accessor(Data(d2, minmax=True))}]}
    b.j["meshes"] = [{"primitives": [prim], "weights": [0.5, 0.25]}]
    scene(b, [0, 1], [{"mesh": 0, "rotation": quat([1, 0, 0], 90)},
                      {"mesh": 0, "weights": [1, 0], "translation": [2, 0, 0]}])
    t = b.accessor(Data(np.array([0.0, 1.0, 2.0]), minmax=True))
    wv = b.accessor(Data(np.array([0, 1, 1, 0, 0.5, 0.5])))
    b.j["animations"] = [{"samplers": [{"input": t, "output": wv}],
                          "channels": [{"sampler": 0, "target": {"node": 0, "path": "weights"}}]}]
    return glb(b)


def quantized():
    """KHR_mesh_quantization: int8 normalized positions and int16
    normalized normals, uint8 normalized texture coordinates, a second mesh
    with plain int16 positions, interleaved with byteStride 8."""
    b = new_builder()
    b.j["extensionsUsed"] = ["KHR_mesh_quantization"]
    b.j["extensionsRequired"] = ["KHR_mesh_quantization"]
    rng = np.random.default_rng(3)
    pos = rng.uniform(-0.9, 0.9, size=(12, 3))
    nrm = rng.normal(size=(12, 3))
    nrm /= np.linalg.norm(nrm, axis=1)[:, None]
    uv = rng.uniform(0, 1, size=(12, 2))
    b.j["meshes"] = [
        {"primitives": [{"attributes": {
            "POSITION": b.accessor(Data(pos, BYTE, True, stride=4, minmax=True), ARRAY_BUFFER),
            "NORMAL": b.accessor(Data(nrm, SHORT, True, stride=8).unit_snap(), ARRAY_BUFFER),
            "TEXCOORD_0": b.accessor(Data(uv, UBYTE, True, stride=4), ARRAY_BUFFER)}}]},
        {"primitives": [{"attributes": {
            "POSITION": b.accessor(Data(np.round(pos * 100), SHORT, stride=8, minmax=True),
                                   ARRAY_BUFFER),
            "NORMAL": b.accessor(Data(nrm, BYTE, True, stride=4).unit_snap(), ARRAY_BUFFER)}}]},
    ]
    scene(b, [0, 1], [{"mesh": 0, "translation": [3, -1, 2], "scale": [4, 4, 4]},
                      {"mesh": 1, "scale": [0.01, 0.01, 0.01]}])
    return glb(b)


def camera_lights():
    """Perspective and orthographic cameras and the three
    KHR_lights_punctual kinds, on leaves and on nodes with children."""
    b = new_builder()
    m = mesh_triangle(b)
    b.j["extensionsUsed"] = ["KHR_lights_punctual"]
    scene(b, [0, 3], [
        {"translation": [0, 2, 0], "children": [1, 2], "camera": 0,
         "extensions": {"KHR_lights_punctual": {"light": 0}}},
        {"translation": [1, 0, 0], "camera": 1},
        {"rotation": quat([1, 0, 0], -90), "mesh": m,
         "extensions": {"KHR_lights_punctual": {"light": 1}}},
        {"translation": [0, 0, 5], "extensions": {"KHR_lights_punctual": {"light": 2}}},
    ])
    b.j["cameras"] = [
        {"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1, "zfar": 100,
                                                "aspectRatio": 1.5}},
        {"type": "orthographic", "orthographic": {"xmag": 2, "ymag": 2, "znear": 0.1,
                                                  "zfar": 50}},
    ]
    b.j["extensions"] = {"KHR_lights_punctual": {"lights": [
        {"type": "point", "color": [1, 0.5, 0.25], "intensity": 3, "range": 10},
        {"type": "spot", "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.6}},
        {"type": "directional", "intensity": 2}]}}
    return glb(b)


def instancing():
    """EXT_mesh_gpu_instancing: TRANSLATION, ROTATION and uniform SCALE on
    one node, TRANSLATION alone on another."""
    b = new_builder()
    m = mesh_triangle(b)
    b.j["extensionsUsed"] = ["EXT_mesh_gpu_instancing"]
    tr = b.accessor(Data(np.array([[0, 0, 0], [2, 0, 0], [0, 2, 1], [-1, -1, -1]], dtype=float)))
    ro = b.accessor(Data(np.array([quat([0, 1, 0], a) for a in (0, 45, 90, 180)])))
    sc = b.accessor(Data(np.array([[1, 1, 1], [2, 2, 2], [0.5, 0.5, 0.5], [1, 1, 1]],
                                  dtype=float)))
    tr2 = b.accessor(Data(np.array([[0, 0, 3], [0, 0, 6]], dtype=float)))
    scene(b, [0, 1], [
        {"mesh": m, "translation": [0, 1, 0], "extensions": {"EXT_mesh_gpu_instancing": {
            "attributes": {"TRANSLATION": tr, "ROTATION": ro, "SCALE": sc}}}},
        {"mesh": m, "rotation": quat([0, 0, 1], 30), "extensions": {
            "EXT_mesh_gpu_instancing": {"attributes": {"TRANSLATION": tr2}}}},
    ])
    return glb(b)


def shared_bytes():
    """Accessors that share bytes: two POSITION accessors over one
    bufferView at overlapping offsets, an accessor used by two meshes, and
    two animation outputs (translation and scale) that overlap."""
    b = new_builder()
    pos = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    a0 = b.accessor(Data(pos, minmax=True), ARRAY_BUFFER)
    acc = b.j["accessors"]
    b.j["bufferViews"][acc[a0]["bufferView"]]["byteStride"] = 12
    over = dict(acc[a0])
    over["byteOffset"] = 12
    over["count"] = 4
    over["min"] = [float(x) for x in pos[1:].min(axis=0)]
    over["max"] = [float(x) for x in pos[1:].max(axis=0)]
    acc.append(over)
    a1 = len(acc) - 1
    nrm = b.accessor(Data(np.tile([0, 0, 1.0], (5, 1))), ARRAY_BUFFER)
    t = b.accessor(Data(np.arange(4, dtype=float), minmax=True))
    b.j["meshes"] = [
        {"primitives": [{"attributes": {"POSITION": a0, "NORMAL": nrm}}]},
        {"primitives": [{"attributes": {"POSITION": a1}}, {"attributes": {"POSITION": a0}}]},
    ]
    keys = b.accessor(Data(np.array([[1, 1, 1], [2, 1, 1], [1, 2, 1], [1, 1, 2], [1, 1, 1]],
                                    dtype=float)))
    out_b = dict(acc[keys])
    out_b["byteOffset"] = 12
    out_b["count"] = 4
    acc.append(out_b)
    acc[keys]["count"] = 4
    scene(b, [0, 1, 2], [{"mesh": 0}, {"mesh": 1, "translation": [0, 0, 2]},
                         {"translation": [3, 0, 0], "children": [3]}, {"mesh": 0}])
    b.j["animations"] = [{"samplers": [{"input": t, "output": keys},
                                       {"input": t, "output": len(acc) - 1}], "channels": [
        {"sampler": 0, "target": {"node": 2, "path": "translation"}},
        {"sampler": 1, "target": {"node": 3, "path": "scale"}}]}]
    return glb(b)


def indexed_gltf():
    """A .gltf with an interleaved vertex buffer (byteStride 24), indices
    of two types over one view, two primitives, a material and an image
    stored in a bufferView."""
    b = new_builder()
    pos, nrm, idx = quad()
    inter = np.concatenate([pos, nrm], axis=1).astype("<f4").tobytes()
    v = b.view(inter, stride=24, target=ARRAY_BUFFER)
    acc = b.j.setdefault("accessors", [])
    acc.append({"bufferView": v, "componentType": FLOAT, "count": 4, "type": "VEC3",
                "min": [0, 0, 0], "max": [1, 1, 0]})
    acc.append({"bufferView": v, "byteOffset": 12, "componentType": FLOAT, "count": 4,
                "type": "VEC3"})
    iv = b.view(np.asarray(idx, dtype="<u2").tobytes() +
                np.asarray([0, 2, 3], dtype="<u1").tobytes() + b"\0",
                target=ELEMENT_ARRAY_BUFFER)
    acc.append({"bufferView": iv, "componentType": USHORT, "count": 3, "type": "SCALAR"})
    acc.append({"bufferView": iv, "byteOffset": 12, "componentType": UBYTE, "count": 3,
                "type": "SCALAR"})
    png = bytes.fromhex("89504e470d0a1a0a0000000d4948445200000001000000010806000000"
                        "1f15c4890000000d49444154789c63f8cfc0f01f0005000201e2b7c0"
                        "6b0000000049454e44ae426082")
    img = b.view(png)
    b.j["images"] = [{"bufferView": img, "mimeType": "image/png"}]
    b.j["samplers"] = [{}]
    b.j["textures"] = [{"source": 0, "sampler": 0}]
    b.j["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]
    b.j["meshes"] = [{"primitives": [
        {"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2, "material": 0},
        {"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 3, "mode": 4}]}]
    scene(b, [0], [{"mesh": 0, "rotation": quat([1, 1, 1], 120), "translation": [0, 1, 0]}])
    return gltf(b)


def meshopt():
    """EXT_meshopt_compression: float POSITION and int8 NORMAL (padded to
    4 bytes) in compressed ATTRIBUTES views over a fallback buffer without
    data, plain indices.  Compressed with Debian's libmeshoptimizer through
    ctypes (the generator only; the seed is committed)."""
    import ctypes
    lib = ctypes.CDLL("libmeshoptimizer.so")
    lib.meshopt_encodeVertexBufferBound.restype = ctypes.c_size_t
    lib.meshopt_encodeVertexBufferBound.argtypes = [ctypes.c_size_t] * 2
    lib.meshopt_encodeVertexBuffer.restype = ctypes.c_size_t
    lib.meshopt_encodeVertexBuffer.argtypes = [ctypes.c_char_p, ctypes.c_size_t,
                                               ctypes.c_char_p, ctypes.c_size_t,
                                               ctypes.c_size_t]

    def encode(raw, count, stride):
        bound = lib.meshopt_encodeVertexBufferBound(count, stride)
        out = ctypes.create_string_buffer(bound)
        n = lib.meshopt_encodeVertexBuffer(out, bound, raw, count, stride)
        return out.raw[:n]
    pos, nrm, idx = quad()
    praw = pos.astype("<f4").tobytes()
    nq = np.round(nrm * 127).astype("<i1")
    nraw = np.concatenate([nq, np.zeros((4, 1), dtype="<i1")], axis=1).tobytes()
    body = bytearray()
    views = []
    fallback = 0
    for raw, stride in ((praw, 12), (nraw, 4)):
        while len(body) % 4:
            body.append(0)
        data = encode(raw, 4, stride)
        views.append({"buffer": 1, "byteOffset": fallback, "byteLength": len(raw),
                      "byteStride": stride, "target": ARRAY_BUFFER, "extensions": {
                          "EXT_meshopt_compression": {
                              "buffer": 0, "byteOffset": len(body), "byteLength": len(data),
                              "byteStride": stride, "count": 4, "mode": "ATTRIBUTES"}}})
        body += data
        fallback += len(raw)
    while len(body) % 4:
        body.append(0)
    views.append({"buffer": 0, "byteOffset": len(body), "byteLength": 12,
                  "target": ELEMENT_ARRAY_BUFFER})
    body += idx.astype("<u2").tobytes()
    body += b"\0" * (-len(body) % 4)
    ext = ["EXT_meshopt_compression", "KHR_mesh_quantization"]
    j = {"asset": {"version": "2.0", "generator": "quatrot make_gltf_seeds.py"},
         "extensionsUsed": ext, "extensionsRequired": ext,
         "scene": 0, "scenes": [{"nodes": [0]}],
         "nodes": [{"mesh": 0, "translation": [0, 0, 1]}],
         "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1},
                                     "indices": 2}]}],
         "accessors": [
             {"bufferView": 0, "componentType": FLOAT, "count": 4, "type": "VEC3",
              "min": [0, 0, 0], "max": [1, 1, 0]},
             {"bufferView": 1, "componentType": BYTE, "normalized": True, "count": 4,
              "type": "VEC3"},
             {"bufferView": 2, "componentType": USHORT, "count": 6, "type": "SCALAR"}],
         "bufferViews": views,
         "buffers": [{"byteLength": len(body)},
                     {"byteLength": fallback, "extensions": {
                         "EXT_meshopt_compression": {"fallback": True}}}]}
    return pack_glb(j, bytes(body))


SEEDS = {
    # KHR_draco_mesh_compression: a mesh whose stream has Draco metadata,
    # and a point cloud (built by tests/gltf/synthetic.py with DracoPy).
    "draco-metadata.glb": synthetic.draco_metadata,
    "draco-points.glb": synthetic.draco_points,
    "meshopt.glb": meshopt,
    "hierarchy.glb": hierarchy,
    "animation.glb": animation,
    "animation.gltf": lambda: animation(as_gltf=True),
    "skin.glb": skin,
    "sparse.glb": sparse,
    "morph.glb": morph,
    "quantized.glb": quantized,
    "camera-lights.glb": camera_lights,
    "instancing.glb": instancing,
    "shared-bytes.glb": shared_bytes,
    "indexed.gltf": indexed_gltf,
}


def main(argv):
    if len(argv) > 1:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    out = argv[0] if argv else os.path.join(HERE, "corpus", "gltf")
    os.makedirs(out, exist_ok=True)
    for name, make in SEEDS.items():
        with open(os.path.join(out, name), "wb") as f:
            f.write(make())
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
