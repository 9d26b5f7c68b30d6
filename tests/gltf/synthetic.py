#!/usr/bin/env python3
"""Synthetic glTF assets for the cases the real corpus lacks.

usage: synthetic.py DIR [NAME...]

Writes DIR/gltf/*.glb (and a few .gltf with their files in a folder of
their own), each built here from numpy arrays (with
test_harness.py's builder), each aimed at one rule of DESIGN.md section 3
that no corpus asset exercises: fallback roots for non-uniform scale,
meshes instanced inside and outside a fallback subtree, cameras and lights
that need carriers, skins that need new inverse bind matrices, one
animation output shared by consumers that need different transforms,
EXT_mesh_gpu_instancing, quantized normals and positions that must be
re-encoded or widened, a mesh no node uses.  check.py then judges
quatrot's output on them (`check.py QUATROT --corpus DIR`) exactly as it
judges the corpus: validator, world space, JSON diff.  NAMEs (keys of
ASSETS) write only those, for the CLI cases.  Nothing of quatrot is used
here.
"""

from __future__ import annotations

import json
import os
import struct
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.dont_write_bytecode = True

import test_harness as th  # noqa: E402
import worldspace as ws  # noqa: E402

Data = th.Data


def tri():
    pos = np.array([[0, 0, 0], [1, 0, 0.25], [0, 1, 0.5]], dtype=float)
    return pos, th.tri_normals(pos)


def patch(glb: bytes, edit) -> bytes:
    """The GLB with edit(doc) applied to its JSON (BIN chunk kept)."""
    js, _, _, _ = ws.parse_container(glb)
    doc = js if isinstance(js, dict) else json.loads(js)
    edit(doc)
    return th.glb_with_json(glb, doc)


def glb_json_text(glb: bytes, text: bytes) -> bytes:
    """The GLB with JSON chunk text (BIN chunk kept), for JSON that
    Python's json module cannot write."""
    _, binc, _, _ = ws.parse_container(glb)
    text += b" " * (-len(text) % 4)
    out = struct.pack("<4sII", b"glTF", 2, 12 + 8 + len(text) + 8 + len(binc))
    out += struct.pack("<II", len(text), ws.CHUNK_JSON) + text
    return out + struct.pack("<II", len(binc), ws.CHUNK_BIN) + binc


def huge_numbers():
    """Numbers beyond double range where quatrot reads nothing: a camera's
    zfar, a node's extras.  The JSON is edited as text, so they pass
    through as written (no parser of doubles holds them)."""
    pos, nrm = tri()
    model = {"scenes": [[0]],
             "nodes": [{"translation": [0, 0, 1], "children": [1], "mesh": 0},
                       {"translation": [0, 2, 0]}],
             "meshes": [{"primitives": [{"attributes": {
                 "POSITION": Data(pos, minmax=True), "NORMAL": Data(nrm)}}]}]}

    def edit(doc):
        doc["cameras"] = [{"type": "perspective",
                           "perspective": {"yfov": 0.8, "znear": 0.1, "zfar": 1.25e300}}]
        doc["nodes"][1]["camera"] = 0
        doc["nodes"][0]["extras"] = {"big": [-3.5e300, 4.5e300]}
    glb = patch(th.build(model), edit)
    js, _, _, _ = ws.parse_container(glb)
    text = json.dumps(js if isinstance(js, dict) else json.loads(js),
                      separators=(",", ":")).encode()
    for old, new in ((b"1.25e+300", b"1e309"), (b"-3.5e+300", b"-2.5E+400"),
                     (b"4.5e+300", b"1" + b"0" * 400)):
        assert text.count(old) == 1
        text = text.replace(old, new)
    return glb_json_text(glb, text)


def empty_scene():
    """A second scene without nodes: in root mode it has nothing to
    parent, so no node is added for it."""
    pos, nrm = tri()
    model = {"scenes": [[0], [0]], "nodes": [{"mesh": 0, "translation": [1, 0, 0]}],
             "meshes": [{"primitives": [{"attributes": {
                 "POSITION": Data(pos, minmax=True), "NORMAL": Data(nrm)}}]}]}

    def edit(doc):
        doc["scenes"][1] = {"name": "empty"}
    return patch(th.build(model), edit)


def unreferenced_bin():
    """A GLB whose BIN chunk no buffer uses (its one buffer is a data:
    URI of the same bytes): the chunk is copied, so an identity rotation
    gives back the file byte for byte."""
    import base64

    pos, nrm = tri()
    model = {"scenes": [[0]], "nodes": [{"mesh": 0}],
             "meshes": [{"primitives": [{"attributes": {
                 "POSITION": Data(pos, minmax=True), "NORMAL": Data(nrm)}}]}]}
    glb = th.build(model)
    _, binc, _, _ = ws.parse_container(glb)

    def edit(doc):
        doc["buffers"][0]["uri"] = ("data:application/octet-stream;base64," +
                                    base64.b64encode(binc).decode())
    return patch(glb, edit)


def signed_zeros():
    """Positions and normals that store -0.0 and +0.0 (float32) on a node
    without a transform, min/max written as quatrot writes numbers: under
    quarter-turns a zero keeps its sign bit wherever it moves, so four of
    them give back the file byte for byte (tests/cli: gltf_four_turns)."""
    pos = np.array([[1, 2, 3], [-1, -2, -3], [-0.0, 0.5, -0.0], [0.0, -0.0, 0.25]])
    nrm = np.array([[-0.0, 0.0, 1], [0.0, -0.0, -1], [1, -0.0, 0.0], [-0.0, 1, -0.0]])
    model = {"scenes": [[0]], "nodes": [{"mesh": 0}],
             "meshes": [{"primitives": [{"attributes": {
                 "POSITION": Data(pos), "NORMAL": Data(nrm)}}]}]}
    stored = Data(pos).stored()
    assert (np.signbit(stored) & (stored == 0)).sum() == 3

    def edit(doc):
        acc = doc["accessors"][doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"]]
        acc["min"], acc["max"] = [-1, -2, -3], [1, 2, 3]
        doc["meshes"][0]["primitives"][0]["mode"] = 0
    return patch(th.build(model), edit)


def png_1x1() -> bytes:
    """A valid 1x1 RGB PNG."""
    import zlib

    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data +
                struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 1, 1, 8, 2, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(b"\0\xff\x80\x00")) + chunk(b"IEND", b""))


def glb_external():
    """A GLB whose texture coordinates live in an external buffer
    (extra.bin) and whose image is a file (tex.png): written to another
    folder, the output must find both there."""
    pos, nrm = tri()
    uv = np.array([[0, 0], [1, 0], [0, 1]], dtype="<f4")
    model = {"scenes": [[0]], "nodes": [{"mesh": 0}],
             "meshes": [{"primitives": [{"attributes": {
                 "POSITION": Data(pos, minmax=True), "NORMAL": Data(nrm)}}]}]}

    def edit(doc):
        doc["buffers"].append({"uri": "extra.bin", "byteLength": uv.nbytes})
        doc["bufferViews"].append({"buffer": 1, "byteLength": uv.nbytes, "target": 34962})
        doc["accessors"].append({"bufferView": len(doc["bufferViews"]) - 1,
                                 "componentType": th.FLOAT, "count": 3, "type": "VEC2"})
        doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = len(doc["accessors"]) - 1
        doc["images"] = [{"uri": "tex.png"}]
        doc["textures"] = [{"source": 0}]
        doc["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]
        doc["meshes"][0]["primitives"][0]["material"] = 0
    return {"glb-external/glb-external.glb": patch(th.build(model), edit),
            "glb-external/extra.bin": uv.tobytes(),
            "glb-external/tex.png": png_1x1()}


def morph_pivot():
    """A morph target whose default weights move the mesh: the mesh's
    weights (0.5) on one node, the node's own (1.0) on another.  At rest
    the positions are z = 1 and z = 2 (x 0..1 and 3..4, y 0..1), so by
    hand the center pivot is (2, 0.5, 1.5) and the centroid (11/6, 1/3,
    1.5) (tests/cli: gltf_pivot_morph_weights)."""
    pos = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], dtype=float)
    nrm = np.tile([0, 0, 1.0], (3, 1))
    model = {"scenes": [[0, 1]],
             "nodes": [{"mesh": 0}, {"mesh": 0, "translation": [3, 0, 0], "weights": [1.0]}],
             "meshes": [{"weights": [0.5], "primitives": [{
                 "attributes": {"POSITION": Data(pos, minmax=True), "NORMAL": Data(nrm)},
                 "targets": [{"POSITION": Data(np.tile([0, 0, 2.0], (3, 1)), minmax=True)}]}]}]}
    return th.build(model)


def data_uris():
    """A .gltf whose buffer is a data: URI holding the geometry and a PNG
    in a bufferView, and whose second image is a data: URI: check.py also
    converts it with -t glb, which must put every buffer and image in the
    one BIN chunk (no DATA_URI_GLB, no GLB_EXTRA_DATA)."""
    import base64

    pos, nrm = tri()
    model = {"scenes": [[0]], "nodes": [{"mesh": 0, "translation": [0, 0, 1]}],
             "meshes": [{"primitives": [{"attributes": {
                 "POSITION": Data(pos, minmax=True), "NORMAL": Data(nrm)}}]}]}
    png = png_1x1()
    glb = th.build(model)
    js, binc, _, _ = ws.parse_container(glb)
    doc = js if isinstance(js, dict) else json.loads(js)
    data = bytearray(binc)
    while len(data) % 4:
        data.append(0)
    doc["bufferViews"].append({"buffer": 0, "byteOffset": len(data), "byteLength": len(png)})
    data += png
    doc["buffers"] = [{"byteLength": len(data), "uri": "data:application/octet-stream;base64," +
                       base64.b64encode(bytes(data)).decode()}]
    doc["images"] = [{"bufferView": len(doc["bufferViews"]) - 1, "mimeType": "image/png"},
                     {"uri": "data:image/png;base64," + base64.b64encode(png).decode()}]
    doc["textures"] = [{"source": 0}, {"source": 1}]
    doc["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}},
                         "emissiveTexture": {"index": 1}}]
    doc["meshes"][0]["primitives"][0]["material"] = 0
    return {"data-uris/data-uris.gltf": json.dumps(doc, indent=1).encode()}


def fallback():
    """A non-uniform scale under a rotated root, its mesh also instanced at
    a conjugated leaf and at a conjugated node with children (rule 7), a
    camera on a node with children (rule 6, carrier) and one on a leaf."""
    pos, nrm = tri()
    model = {
        "scenes": [[0, 3]],
        "nodes": [
            {"translation": [1, 0, 0], "rotation": th.xyzw(th.quat_axis_angle([0, 0, 1], 20)),
             "children": [1, 2]},
            {"scale": [1, 2, 3], "translation": [0, 1, 0], "mesh": 0, "children": [4]},
            {"mesh": 0, "translation": [2, 0, 0]},
            {"mesh": 0, "translation": [0, 0, -2], "children": [5]},
            {"translation": [0, 0, 1], "mesh": 0},
            {"translation": [0, 3, 0]},
        ],
        "meshes": [{"primitives": [{"attributes": {
            "POSITION": Data(pos, minmax=True), "NORMAL": Data(nrm)}}]}],
    }

    def edit(doc):
        doc["cameras"] = [{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1}}]
        doc["nodes"][3]["camera"] = 0
        doc["nodes"][5]["camera"] = 0
    return patch(th.build(model), edit)


def lights():
    """Lights on a node with children and on an animated leaf."""
    pos, nrm = tri()
    t = np.array([0.0, 1.0])
    rots = np.array([th.xyzw(th.quat_axis_angle([1, 0, 0], a)) for a in (0, 90)])
    model = {
        "scenes": [[0]],
        "nodes": [
            {"translation": [0, 2, 0], "children": [1, 2], "mesh": 0},
            {"translation": [1, 0, 0]},
            {"translation": [0, 0, 1], "mesh": 0},
        ],
        "meshes": [{"primitives": [{"attributes": {
            "POSITION": Data(pos, minmax=True), "NORMAL": Data(nrm)}}]}],
        "animations": [{"samplers": [(t, Data(rots), "LINEAR")],
                        "channels": [(1, "rotation", 0)]}],
    }

    def edit(doc):
        doc["extensionsUsed"] = ["KHR_lights_punctual"]
        doc["extensions"] = {"KHR_lights_punctual": {"lights": [
            {"type": "spot", "spot": {}}, {"type": "directional"}]}}
        doc["nodes"][0]["extensions"] = {"KHR_lights_punctual": {"light": 0}}
        doc["nodes"][1]["extensions"] = {"KHR_lights_punctual": {"light": 1}}
    return patch(th.build(model), edit)


def shared_output():
    """One translation output used by a root and by a child (pivot term on
    one only), through two samplers and through one shared sampler."""
    pos, nrm = tri()
    t = np.array([0.0, 1.0, 2.0])
    vals = np.array([[0, 0, 0], [1, 2, 0], [0, 1, 3]], dtype=float)
    model = {
        "scenes": [[0]],
        "nodes": [
            {"children": [1, 2], "mesh": 0},
            {"mesh": 0},
            {"mesh": 0, "translation": [0, 0, 1]},
        ],
        "meshes": [{"primitives": [{"attributes": {
            "POSITION": Data(pos, minmax=True), "NORMAL": Data(nrm)}}]}],
        "animations": [{"samplers": [(t, Data(vals), "LINEAR")],
                        "channels": [(0, "translation", 0), (1, "translation", 0)]}],
    }

    def edit(doc):
        a = doc["animations"][0]
        # A second sampler naming the same output accessor, for node 2.
        a["samplers"].append(dict(a["samplers"][0]))
        a["channels"].append({"sampler": 1, "target": {"node": 2, "path": "translation"}})
    return patch(th.build(model), edit)


def shared_translation_scale():
    """One output accessor animating a node's translation and its uniform
    scale through two samplers (section 3 rule 8): under a rotation the
    translations turn and the scales stay, so the one accessor is rotated
    once, for one of them, and copied for the other.  Before the fix the
    scale channel took the rotated values (a general rotation made the
    scales non-uniform)."""
    pos, nrm = tri()
    t = np.array([0.0, 1.0])
    vals = np.array([[1, 1, 1], [2, 2, 2]], dtype=float)
    model = {
        "scenes": [[0]],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {
            "POSITION": Data(pos, minmax=True), "NORMAL": Data(nrm)}}]}],
        "animations": [{"samplers": [(t, Data(vals), "LINEAR")],
                        "channels": [(0, "translation", 0)]}],
    }

    def edit(doc):
        a = doc["animations"][0]
        a["samplers"].append(dict(a["samplers"][0]))
        a["channels"].append({"sampler": 1, "target": {"node": 0, "path": "scale"}})
    return patch(th.build(model), edit)


def skin_fallback():
    """Joints under a non-uniform root, skin without inverse bind matrices:
    its skinned data is rotated but its joints are not, so IBMs are made."""
    pos = np.array([[x, y, 0] for y in (0, 1) for x in (-0.5, 0.5)], dtype=float)
    nrm = np.tile([0, 0, 1.0], (len(pos), 1))
    joints = np.array([[0, 1, 0, 0]] * len(pos), dtype=float)
    w = np.array([[1, 0, 0, 0], [1, 0, 0, 0], [0, 1, 0, 0], [0, 1, 0, 0]], dtype=float)
    model = {
        "scenes": [[0, 3]],
        "nodes": [
            {"scale": [1, 2, 1], "children": [1]},
            {"translation": [0, 0.5, 0], "children": [2]},
            {"translation": [0, 0.5, 0]},
            {"mesh": 0, "skin": 0},
        ],
        "meshes": [{"primitives": [{"attributes": {
            "POSITION": Data(pos, minmax=True), "NORMAL": Data(nrm),
            "JOINTS_0": Data(joints, th.UBYTE), "WEIGHTS_0": Data(w)}}]}],
        "skins": [{"joints": [1, 2], "ibm": np.stack([np.eye(4), np.eye(4)])}],
    }

    def edit(doc):
        del doc["skins"][0]["inverseBindMatrices"]
    return patch(th.build(model), edit)


def instancing():
    """EXT_mesh_gpu_instancing with uniform instance scales."""
    pos, nrm = tri()
    b = th.Builder()
    j = b.j
    j["extensionsUsed"] = ["EXT_mesh_gpu_instancing"]
    tr = b.accessor(Data(np.array([[0, 0, 0], [2, 0, 0], [0, 2, 1]], dtype=float)))
    ro = b.accessor(Data(np.array([th.xyzw(th.quat_axis_angle([0, 1, 0], a))
                                   for a in (0, 45, 90)])))
    sc = b.accessor(Data(np.array([[1, 1, 1], [2, 2, 2], [0.5, 0.5, 0.5]], dtype=float)))
    j["scene"] = 0
    j["scenes"] = [{"nodes": [0]}]
    j["nodes"] = [{"mesh": 0, "translation": [0, 1, 0], "extensions": {
        "EXT_mesh_gpu_instancing": {"attributes": {
            "TRANSLATION": tr, "ROTATION": ro, "SCALE": sc}}}}]
    j["meshes"] = [{"primitives": [{"attributes": {
        "POSITION": b.accessor(Data(pos, minmax=True), 34962),
        "NORMAL": b.accessor(Data(nrm), 34962)}}]}]
    return b.glb()


def quantized():
    """KHR_mesh_quantization: normalized int8 normals and tangents re-encoded
    (with |n| kept within the unit tolerance), int16 normalized positions
    near the corners of the cube (which a general rotation pushes out of
    [-1, 1], so they are widened to float), a mesh no node uses."""
    rng = np.random.default_rng(11)
    pos = rng.uniform(-0.99, 0.99, size=(30, 3))
    pos[:4] = [[0.99, 0.99, 0.99], [-0.99, 0.99, -0.99], [0.99, -0.99, 0.5], [0, 0, 0.99]]
    nrm = rng.normal(size=(30, 3))
    nrm /= np.linalg.norm(nrm, axis=1)[:, None]
    tan = np.cross(nrm, [0.3, 0.5, 0.8])
    tan /= np.linalg.norm(tan, axis=1)[:, None]
    tan = np.concatenate([tan, np.ones((30, 1))], axis=1)
    model = {
        "extensionsUsed": ["KHR_mesh_quantization"],
        "extensionsRequired": ["KHR_mesh_quantization"],
        "scenes": [[0]],
        "nodes": [{"translation": [1, 0, 0], "mesh": 0}],
        "meshes": [
            {"primitives": [{"attributes": {
                "POSITION": Data(pos, th.SHORT, True, stride=8, minmax=True),
                "NORMAL": Data(nrm, th.BYTE, True, stride=4).unit_snap(),
                "TANGENT": Data(tan, th.BYTE, True).unit_snap()}}]},
            {"primitives": [{"attributes": {
                "POSITION": Data(pos * 0.25, th.SHORT, True, stride=8,
                                 minmax=True)}}]},
        ],
    }
    return th.build(model)


def off_unit_codes(div: float, count: int, seed: int) -> np.ndarray:
    """count integer xyz codes (scale div) whose length is just outside the
    unit tolerance (0.005) on the short side, so that a +1 on one component
    would bring it inside: an encoder that re-chooses codes changes them."""
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < count:
        d = rng.normal(size=3)
        d /= np.linalg.norm(d)
        c = np.round(d * div * 0.9947)
        ln = np.linalg.norm(c) / div
        if 0.005 < 1 - ln < 0.0056:
            out.append(c)
    return np.array(out)


def quantized_off_unit():
    """KHR_mesh_quantization normals and tangents as real encoders write
    them: int8 and int16 normalized codes whose length is outside the unit
    tolerance, and the most negative codes (-128, -32768: -1.0, like -127
    and -32767), in xyz and in the tangent's w.  A signed permutation must
    move and negate every stored code exactly (DESIGN.md 4), never re-choose
    one (section 3 rule 9 is for other rotations); -(-128) is +127."""
    prims = []
    for ct, div, seed in ((th.BYTE, 127.0, 5), (th.SHORT, 32767.0, 7)):
        lo, hi = -div - 1, div
        codes = np.concatenate([
            [[37, 37, 115]] if ct == th.BYTE else np.zeros((0, 3)),
            off_unit_codes(div, 20, seed),
            [[lo, 0, 0], [0, lo, 0], [0, 0, lo], [hi, 0, 0], [0, hi, 0], [0, 0, hi],
             [lo, 3, -2], [2, lo, 1], [-1, 4, lo]]])
        n = -(-len(codes) // 3) * 3
        codes = np.concatenate([codes, np.tile([[0, 0, hi]], (n - len(codes), 1))])
        # tangents: the normals' codes turned a quarter about y (still
        # off-unit where they were), w alternately -1 as lo and as -div, +1
        tan = np.stack([codes[:, 2], codes[:, 1], -np.maximum(codes[:, 0], -div)], axis=1)
        w = np.array([[lo], [-div], [hi]] * (n // 3))
        rng = np.random.default_rng(seed + 1)
        pos = rng.uniform(-1, 1, size=(n, 3))
        prims.append({"attributes": {
            "POSITION": Data(pos, minmax=True),
            "NORMAL": Data(codes / div, ct, True, stride=4 if ct == th.BYTE else 8),
            "TANGENT": Data(np.concatenate([tan, w], axis=1) / div, ct, True)}})
    model = {
        "extensionsUsed": ["KHR_mesh_quantization"],
        "extensionsRequired": ["KHR_mesh_quantization"],
        "scenes": [[0]],
        "nodes": [{"translation": [0, 0, 1], "mesh": 0}],
        "meshes": [{"primitives": prims}],
    }
    return th.build(model)


def animated_scale():
    """Animated non-uniform scales under a quarter-turn: a conjugated node's
    scale outputs are permuted (section 3 rule 2: s' = s permuted when R
    is a signed axis permutation), values and CUBICSPLINE tangents alike;
    under a general rotation these nodes are fallback roots (rule 3).  A
    LINEAR channel (1,2,3) -> (3,1,2) on a root with a mesh, a CUBICSPLINE
    one on a root whose child has the mesh."""
    pos, nrm = tri()
    t = np.array([0.0, 1.0])
    lin = np.array([[1, 2, 3], [3, 1, 2]], dtype=float)
    vals = np.array([[1, 2, 3], [2, 0.5, 1]], dtype=float)
    ain = np.array([[0, 0, 0], [1, -2, 0.5]], dtype=float)
    bout = np.array([[2, 0.5, -1], [0, 0, 0]], dtype=float)
    cubic = np.stack([ain, vals, bout], axis=1).reshape(-1, 3)
    model = {
        "scenes": [[0, 1]],
        "nodes": [
            {"translation": [1, 0, 0], "mesh": 0},
            {"translation": [0, 0, 2], "children": [2]},
            {"translation": [0, 1, 0], "mesh": 0},
        ],
        "meshes": [{"primitives": [{"attributes": {
            "POSITION": Data(pos, minmax=True), "NORMAL": Data(nrm)}}]}],
        "animations": [{"samplers": [(t, Data(lin), "LINEAR"), (t, Data(cubic), "CUBICSPLINE")],
                        "channels": [(0, "scale", 0), (1, "scale", 1)]}],
    }
    return th.build(model)


def aliased():
    """Accessors over the same bytes: two meshes' POSITION accessors (one
    rotation serves both) and a custom attribute that must keep them as
    they were (so the positions move to new storage)."""
    pos, nrm = tri()
    b = th.Builder()
    j = b.j
    view = b.view(Data(pos).stored().tobytes(), stride=12, target=34962)
    acc = lambda extra: dict({"bufferView": view, "componentType": th.FLOAT,
                              "count": 3, "type": "VEC3"}, **extra)
    mm = {"min": [float(x) for x in pos.min(0)], "max": [float(x) for x in pos.max(0)]}
    j["accessors"] = [acc(mm), acc(mm), acc({})]
    n = b.accessor(Data(nrm), 34962)
    j["scene"] = 0
    j["scenes"] = [{"nodes": [0, 1]}]
    j["nodes"] = [{"mesh": 0}, {"mesh": 1, "translation": [0, 0, 2]}]
    j["meshes"] = [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": n,
                                                   "_REST": 2}}]},
                   {"primitives": [{"attributes": {"POSITION": 1}}]}]
    return b.glb()


def image_overlap():
    """An image whose bufferView covers the POSITION bytes: the image must
    come out byte for byte, so the positions move to new storage."""
    pos, _ = tri()
    model = {"scenes": [[0]], "nodes": [{"mesh": 0}],
             "meshes": [{"primitives": [{"attributes": {
                 "POSITION": Data(pos, minmax=True)}}]}]}

    def edit(doc):
        v = dict(doc["bufferViews"][doc["accessors"][0]["bufferView"]])
        v.pop("target", None)
        doc["bufferViews"].append(v)
        doc["images"] = [{"bufferView": len(doc["bufferViews"]) - 1,
                          "mimeType": "image/png"}]
    return patch(th.build(model), edit)


def varint(n: int) -> bytes:
    out = bytearray()
    while True:
        b = n & 0x7F
        n >>= 7
        out.append(b | (0x80 if n else 0))
        if not n:
            return bytes(out)


def draco_metadata():
    """A Draco primitive whose stream carries metadata (flag 0x8000 of the
    header): file metadata with an entry and a sub-element with an entry
    of its own, inserted after the 11-byte header of a stream DracoPy
    encoded.  quatrot reads the stream's counts before Draco decodes it,
    so it must skip the metadata the way Draco does."""
    import DracoPy

    g = np.linspace(0, 1, 6)
    xs, ys = np.meshgrid(g, g)
    pos = np.stack([xs.ravel(), ys.ravel(), 0.3 * xs.ravel() * ys.ravel()], 1)
    n = len(g)
    q = np.array([[i * n + j, i * n + j + 1, (i + 1) * n + j] for i in range(n - 1) for j in range(n - 1)] +
                 [[i * n + j + 1, (i + 1) * n + j + 1, (i + 1) * n + j]
                  for i in range(n - 1) for j in range(n - 1)], dtype=np.uint32)
    plain = bytes(DracoPy.encode(pos.astype(np.float32), q, quantization_bits=14))
    assert plain[:5] == b"DRACO" and plain[5:7] == b"\x02\x02"
    flags = int.from_bytes(plain[9:11], "little") | 0x8000
    entry = lambda k, v: bytes([len(k)]) + k + varint(len(v)) + v
    meta = (varint(0)                                   # no attribute metadata
            + varint(1) + entry(b"name", b"grid")        # file metadata: 1 entry
            + varint(1) + bytes([3]) + b"sub"            # 1 sub-element, its key
            + varint(1) + entry(b"k", b"vv") + varint(0))
    stream = plain[:9] + flags.to_bytes(2, "little") + meta + plain[11:]
    decoded = DracoPy.decode(stream)
    assert len(decoded.faces) == len(q), "Draco must accept the metadata"
    return draco_asset(stream, len(q))


def draco_points():
    """A Draco point cloud (primitive mode 0; Draco writes point clouds
    as bitstream 2.3, with the kd-tree method)."""
    import DracoPy

    rng = np.random.default_rng(7)
    pts = rng.uniform(-1, 2, (40, 3)).astype(np.float32)
    stream = bytes(DracoPy.encode(pts, quantization_bits=12))
    assert stream[:7] == b"DRACO\x02\x03" and stream[7] == 0
    return draco_asset(stream, 0)


def draco_quantized():
    """KHR_draco_mesh_compression over KHR_mesh_quantization (normalized
    SHORT positions, BYTE normals, the node's scale undoing the
    quantization), written by glTF-Transform's own Draco writer
    (draco_quantized.mjs; npm ci here installs it): a quarter-turn keeps
    the codes, a general rotation takes corners out of the SHORT range."""
    import subprocess
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "dq.glb")
        subprocess.run(["node", os.path.join(HERE, "draco_quantized.mjs"), out],
                       check=True, cwd=HERE)
        with open(out, "rb") as f:
            return f.read()


def draco_compact():
    """A Draco mesh (positions and normals of a 24 x 24 sphere) whose
    stream comes first in the BIN chunk, then a plain primitive's float
    positions (stride 12) and an image: a re-encoded stream must replace
    the old one's bytes, the views after it move down and keep their
    alignment, and the BIN chunk holds only what the views reference
    (issue 9 item 10; the CLI case gltf_draco_compact checks the sizes)."""
    import DracoPy

    n = 24
    u, v = np.meshgrid(np.linspace(0, np.pi, n), np.linspace(0, 2 * np.pi, n))
    pos = np.stack([np.sin(u) * np.cos(v), np.sin(u) * np.sin(v), np.cos(u)], -1)
    pos = pos.reshape(-1, 3).astype(np.float32)
    faces = []
    for i in range(n - 1):
        for k in range(n - 1):
            a, b, c, d = i * n + k, i * n + k + 1, (i + 1) * n + k, (i + 1) * n + k + 1
            faces += [[a, c, b], [b, c, d]]
    faces = np.asarray(faces, dtype=np.uint32)
    stream = bytes(DracoPy.encode(pos, faces, quantization_bits=14,
                                  normals=pos.astype(np.float64)))
    decoded = DracoPy.decode(stream)
    p32 = np.asarray(decoded.points, dtype=np.float32)
    # DracoPy numbers the normals first: the ids by attribute type.
    uid = {a["attribute_type"]: a["unique_id"] for a in decoded.attributes}
    b = th.Builder()
    view = b.view(stream)
    tri = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], dtype="<f4")
    plain = b.view(tri.tobytes(), stride=12, target=34962)
    png = b.view(b"\x89PNG\r\n\x1a\n" + bytes(range(29)))
    b.j["accessors"] = [
        {"componentType": th.FLOAT, "count": len(p32), "type": "VEC3",
         "min": [float(x) for x in p32.min(0)], "max": [float(x) for x in p32.max(0)]},
        {"componentType": th.FLOAT, "count": len(p32), "type": "VEC3"},
        {"componentType": 5125, "count": 3 * len(decoded.faces), "type": "SCALAR"},
        {"bufferView": plain, "componentType": th.FLOAT, "count": 3, "type": "VEC3",
         "min": [0, 0, 0], "max": [1, 1, 0]}]
    prim = {"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2, "extensions": {
        "KHR_draco_mesh_compression": {"bufferView": view, "attributes": {
            "POSITION": uid[0], "NORMAL": uid[1]}}}}
    b.j["extensionsUsed"] = ["KHR_draco_mesh_compression"]
    b.j["extensionsRequired"] = ["KHR_draco_mesh_compression"]
    b.j["scene"] = 0
    b.j["scenes"] = [{"nodes": [0, 1]}]
    b.j["nodes"] = [{"mesh": 0, "translation": [0, 0, 1]}, {"mesh": 1}]
    b.j["meshes"] = [{"primitives": [prim]}, {"primitives": [{"attributes": {"POSITION": 3}}]}]
    whole = b.glb()
    doc = b.finish()
    doc["images"] = [{"bufferView": png, "mimeType": "image/png"}]
    return th.glb_with_json(whole, doc)


def draco_asset(stream: bytes, faces: int) -> bytes:
    """A GLB of one Draco primitive on a node: triangles with indices when
    the stream has faces, else points."""
    import DracoPy

    decoded = DracoPy.decode(stream)
    b = th.Builder()
    view = b.view(stream)
    p32 = np.asarray(decoded.points, dtype=np.float32)
    b.j["accessors"] = [
        {"componentType": th.FLOAT, "count": len(p32), "type": "VEC3",
         "min": [float(x) for x in p32.min(0)], "max": [float(x) for x in p32.max(0)]}]
    prim = {"attributes": {"POSITION": 0}, "extensions": {
        "KHR_draco_mesh_compression": {"bufferView": view, "attributes": {"POSITION": 0}}}}
    if faces:
        b.j["accessors"].append({"componentType": 5125, "count": 3 * faces, "type": "SCALAR"})
        prim["indices"] = 1
    else:
        prim["mode"] = 0
    b.j["extensionsUsed"] = ["KHR_draco_mesh_compression"]
    b.j["extensionsRequired"] = ["KHR_draco_mesh_compression"]
    b.j["scene"] = 0
    b.j["scenes"] = [{"nodes": [0]}]
    b.j["nodes"] = [{"mesh": 0, "translation": [0, 0, 1]}]
    b.j["meshes"] = [{"primitives": [prim]}]
    return b.glb()


def meshopt_encode(raw: bytes, stride: int) -> bytes:
    """An EXT_meshopt_compression ATTRIBUTES stream (bitstream version 0)
    of raw, count elements of stride bytes: every group of 16 byte deltas
    stored whole (header bits 3), which any decoder reads; the baseline
    element in the tail is zeros."""
    data = np.frombuffer(raw, dtype=np.uint8).reshape(-1, stride)
    out = bytearray([0xA0])
    block = min((8192 // stride) & ~15, 256)
    last = np.zeros(stride, dtype=np.int32)
    for start in range(0, len(data), block):
        part = data[start:start + block].astype(np.int32)
        groups = (len(part) + 15) // 16
        for k in range(stride):
            out += bytes([0xFF]) * ((groups + 3) // 4)
            d = (np.diff(np.concatenate([[last[k]], part[:, k]])) & 0xFF).astype(np.int32)
            z = np.where(d & 0x80, ~(d << 1), d << 1) & 0xFF
            z = np.concatenate([z, np.zeros(groups * 16 - len(z), dtype=np.int32)])
            out += z.astype(np.uint8).tobytes()
            last[k] = part[-1, k]
    return bytes(out) + bytes(max(stride, 32))


def meshopt_fallback():
    """A .gltf whose POSITION and NORMAL views are EXT_meshopt_compression
    streams in meshopt-fallback.bin, over a fallback buffer that has no
    uri (what gltfpack writes): such a buffer is never read, is valid,
    and must stay as it is; check.py also converts it with -t glb."""
    pos, nrm = tri()
    b = th.Builder()
    j = b.j
    j["extensionsUsed"] = ["EXT_meshopt_compression"]
    streams = bytearray()
    views = []
    for arr in (pos, nrm):
        raw = arr.astype("<f4").tobytes()
        enc = meshopt_encode(raw, 12)
        while len(streams) % 4:
            streams.append(0)
        views.append({"buffer": 1, "byteOffset": 12 * 3 * len(views), "byteLength": len(raw),
                      "byteStride": 12, "target": 34962, "extensions": {
                          "EXT_meshopt_compression": {
                              "buffer": 0, "byteOffset": len(streams), "byteLength": len(enc),
                              "byteStride": 12, "count": 3, "mode": "ATTRIBUTES"}}})
        streams += enc
    j["accessors"] = [
        {"bufferView": 0, "componentType": th.FLOAT, "count": 3, "type": "VEC3",
         "min": [float(x) for x in pos.min(0)], "max": [float(x) for x in pos.max(0)]},
        {"bufferView": 1, "componentType": th.FLOAT, "count": 3, "type": "VEC3"}]
    j["bufferViews"] = views
    j["buffers"] = [
        {"uri": "meshopt-fallback.bin", "byteLength": len(streams)},
        {"byteLength": 72, "extensions": {"EXT_meshopt_compression": {"fallback": True}}}]
    j["scene"] = 0
    j["scenes"] = [{"nodes": [0]}]
    j["nodes"] = [{"mesh": 0, "translation": [0, 1, 0]}]
    j["meshes"] = [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}}]}]
    return {"meshopt-fallback/meshopt-fallback.gltf": json.dumps(j, indent=1).encode(),
            "meshopt-fallback/meshopt-fallback.bin": bytes(streams)}


def octahedral(n: np.ndarray) -> bytes:
    """Unit vectors as EXT_meshopt_compression OCTAHEDRAL filter input,
    8 bits (byteStride 4): x and y of the octahedral map in units of the
    third byte, 127; the fourth byte 0."""
    s = np.abs(n).sum(axis=1)
    x, y = n[:, 0] / s, n[:, 1] / s
    sx, sy = np.where(x >= 0, 1.0, -1.0), np.where(y >= 0, 1.0, -1.0)
    back = n[:, 2] < 0
    x, y = np.where(back, (1 - np.abs(y)) * sx, x), np.where(back, (1 - np.abs(x)) * sy, y)
    out = np.zeros((len(n), 4), dtype=np.int8)
    out[:, 0], out[:, 1], out[:, 2] = np.round(x * 127), np.round(y * 127), 127
    return out.tobytes()


def meshopt_compact():
    """A GLB whose BIN chunk starts with EXT_meshopt_compression streams
    (float positions, stride 12; 8-bit normals with the OCTAHEDRAL filter,
    stride 4, KHR_mesh_quantization) over a fallback buffer without data,
    followed by plain views (texture coordinates, indices) and an image:
    re-encoded streams must replace the old ones' bytes in their own views,
    the plain views move down and keep their alignment, and the fallback
    buffer stays as it is (issue 9 item 10; the CLI case
    gltf_meshopt_compact checks the sizes)."""
    n = 12
    u, v = np.meshgrid(np.linspace(0.1, np.pi - 0.1, n), np.linspace(0, 2 * np.pi, n))
    nrm = np.stack([np.sin(u) * np.cos(v), np.sin(u) * np.sin(v), np.cos(u)], -1).reshape(-1, 3)
    pos = (nrm * [1.0, 2.0, 0.5] + [0.25, 0, 0]).astype("<f4")
    uv = np.stack([u, v], -1).reshape(-1, 2).astype("<f4")
    idx = []
    for i in range(n - 1):
        for k in range(n - 1):
            a, b_, c, d = i * n + k, i * n + k + 1, (i + 1) * n + k, (i + 1) * n + k + 1
            idx += [a, c, b_, b_, c, d]
    idx = np.asarray(idx, dtype="<u2")
    count = len(pos)
    b = th.Builder()
    streams = [(pos.tobytes(), 12, None), (octahedral(nrm), 4, "OCTAHEDRAL")]
    fallback_at = 0
    for raw, stride, _ in streams:
        b.view(meshopt_encode(raw, stride))
    uv_view = b.view(uv.tobytes(), stride=8, target=34962)
    idx_view = b.view(idx.tobytes(), target=34963)
    png = b.view(png_1x1())
    for i, (raw, stride, filt) in enumerate(streams):
        bv = b.j["bufferViews"][i]
        mo = {"buffer": 0, "byteOffset": bv["byteOffset"], "byteLength": bv["byteLength"],
              "byteStride": stride, "mode": "ATTRIBUTES", "count": count}
        if filt:
            mo["filter"] = filt
        b.j["bufferViews"][i] = {"buffer": 1, "byteOffset": fallback_at, "byteLength": len(raw),
                                 "byteStride": stride, "target": 34962,
                                 "extensions": {"EXT_meshopt_compression": mo}}
        fallback_at += len(raw)
    b.j["accessors"] = [
        {"bufferView": 0, "componentType": th.FLOAT, "count": count, "type": "VEC3",
         "min": [float(x) for x in pos.min(0)], "max": [float(x) for x in pos.max(0)]},
        {"bufferView": 1, "componentType": 5120, "normalized": True, "count": count,
         "type": "VEC3"},
        {"bufferView": uv_view, "componentType": th.FLOAT, "count": count, "type": "VEC2"},
        {"bufferView": idx_view, "componentType": 5123, "count": len(idx), "type": "SCALAR"}]
    b.j["extensionsUsed"] = ["EXT_meshopt_compression", "KHR_mesh_quantization"]
    b.j["extensionsRequired"] = ["EXT_meshopt_compression", "KHR_mesh_quantization"]
    b.j["scene"] = 0
    b.j["scenes"] = [{"nodes": [0]}]
    b.j["nodes"] = [{"mesh": 0, "translation": [0, 0, 1]}]
    b.j["meshes"] = [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2},
                                      "indices": 3}]}]
    whole = b.glb()
    doc = b.finish()
    doc["buffers"].append({"byteLength": fallback_at,
                           "extensions": {"EXT_meshopt_compression": {"fallback": True}}})
    doc["images"] = [{"bufferView": png, "mimeType": "image/png"}]
    return th.glb_with_json(whole, doc)


ASSETS = {
    "meshopt-fallback": meshopt_fallback,
    "meshopt-compact.glb": meshopt_compact,
    "huge-numbers.glb": huge_numbers,
    "empty-scene.glb": empty_scene,
    "unreferenced-bin.glb": unreferenced_bin,
    "signed-zeros.glb": signed_zeros,
    "glb-external": glb_external,
    "morph-pivot.glb": morph_pivot,
    "data-uris": data_uris,
    "draco-metadata.glb": draco_metadata,
    "draco-points.glb": draco_points,
    "draco-compact.glb": draco_compact,
    "draco-quantized.glb": draco_quantized,
    "image-overlap.glb": image_overlap,
    "aliased.glb": aliased,
    "fallback.glb": fallback,
    "lights.glb": lights,
    "shared-output.glb": shared_output,
    "shared-translation-scale.glb": shared_translation_scale,
    "skin-fallback.glb": skin_fallback,
    "instancing.glb": instancing,
    "quantized.glb": quantized,
    "quantized-off-unit.glb": quantized_off_unit,
    "animated-scale.glb": animated_scale,
    "hierarchy.glb": th.make_hierarchy,
    "animated.glb": th.make_animated,
    "skinned.glb": th.make_skinned,
    "sparse.glb": th.make_sparse,
    "quantized-interleaved.glb": th.make_quantized,
}


def main(argv):
    if len(argv) < 1 or any(a not in ASSETS for a in argv[1:]):
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    out = os.path.join(argv[0], "gltf")
    os.makedirs(out, exist_ok=True)
    for name, make in ASSETS.items():
        if argv[1:] and name not in argv[1:]:
            continue
        data = make()
        files = data if isinstance(data, dict) and all(
            isinstance(v, bytes) for v in data.values()) else {name: data}
        for rel, blob in files.items():
            if isinstance(blob, dict):
                blob = th.build(blob)
            path = os.path.join(out, rel)
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, "wb") as f:
                f.write(blob)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
