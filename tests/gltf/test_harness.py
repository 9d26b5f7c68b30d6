#!/usr/bin/env python3
"""Self-test of the glTF harness (worldspace.py, jsondiff.py, validate.js,
check.py): run with `python3 -m unittest` in tests/gltf (or
`python3 -m unittest discover -s tests/gltf -t tests/gltf` from the root).

Small assets are built here from numpy arrays (a model -> GLB / .gltf
builder), together with correctly rotated versions made by two tiny
reference implementations written here: root mode (a new root node with
rotation q and translation p - R p) and bake mode for these simple models
(vertex data R v, nodes conjugated, pivot on root translations, animation
outputs conjugated, inverse bind matrices R IBM R^-1).  The checker must
pass those and fail on deliberately wrong ones.  Nothing of quatrot is used.
"""

from __future__ import annotations

import copy
import importlib.util
import json
import math
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.dont_write_bytecode = True

import jsondiff  # noqa: E402
import worldspace as ws  # noqa: E402

REPO = os.path.dirname(os.path.dirname(HERE))
CORPUS = os.environ.get("QUATROT_CORPUS", os.path.join(REPO, "..", "shared", "corpus"))
HAVE_VALIDATOR = os.path.isdir(os.path.join(HERE, "node_modules", "gltf-validator")) and \
    shutil.which("node") is not None

FLOAT, BYTE, UBYTE, SHORT, USHORT, UINT = 5126, 5120, 5121, 5122, 5123, 5125
DIV = {BYTE: 127.0, UBYTE: 255.0, SHORT: 32767.0, USHORT: 65535.0}
NP = {FLOAT: "<f4", BYTE: "<i1", UBYTE: "<u1", SHORT: "<i2", USHORT: "<u2", UINT: "<u4"}
TYPE = {1: "SCALAR", 2: "VEC2", 3: "VEC3", 4: "VEC4", 16: "MAT4"}


# --------------------------------------------------------------------------
# Quaternion helpers (w, x, y, z)

quat_axis_angle = ws.quat_axis_angle
qmul = ws.qmul


def qconj(q):
    return np.array([q[0], -q[1], -q[2], -q[3]])


def xyzw(q):
    return [float(q[1]), float(q[2]), float(q[3]), float(q[0])]


def from_xyzw(r):
    return np.array([r[3], r[0], r[1], r[2]], dtype=float)


def conj_rot_xyzw(q, r):
    """q r q^-1 on a glTF [x, y, z, w] quaternion."""
    return xyzw(qmul(qmul(q, from_xyzw(r)), qconj(q)))


# --------------------------------------------------------------------------
# A tiny model and its GLB / .gltf builder

class Data:
    """Accessor content: logical values and how they are stored."""

    def __init__(self, values, ctype=FLOAT, normalized=False, sparse=None,
                 stride=None, no_base=False, minmax=False):
        v = np.asarray(values, dtype=np.float64)
        if v.ndim == 1:
            v = v[:, None]
        self.ctype, self.normalized = ctype, normalized
        self.sparse = sparse            # indices that go into the sparse part
        self.stride, self.no_base, self.minmax = stride, no_base, minmax
        self.values = self.snap(v)

    def snap(self, v):
        """The values as stored (quantized ones rounded to their grid)."""
        if self.ctype == FLOAT:
            return v.astype(np.float32).astype(np.float64)
        if self.normalized:
            d = DIV[self.ctype]
            return np.round(v * d) / d
        return np.round(v)

    def unit_snap(self):
        """Quantized directions: among the neighbouring codes of each vector,
        the one nearest in direction whose length is within 0.004 of 1 (as
        a careful encoder does; plain rounding can leave the unit range)."""
        if self.ctype == FLOAT or not self.normalized:
            return self
        d = DIV[self.ctype]
        v = self.values[:, :3]
        out = v.copy()
        offs = np.array([[i, j, k] for i in (-1, 0, 1) for j in (-1, 0, 1) for k in (-1, 0, 1)])
        for r, x in enumerate(v):
            ln = np.linalg.norm(x)
            if ln == 0:
                continue
            base = np.round(x / ln * d)
            cands = (base + offs) / d
            lens = np.linalg.norm(cands, axis=1)
            ok = np.abs(lens - 1) <= 0.004
            if ok.any():
                cos = cands @ x / (lens * ln)
                cos[~ok] = -2
                out[r] = cands[int(np.argmax(cos))]
        self.values = self.values.copy()
        self.values[:, :3] = out
        return self

    def with_values(self, v):
        d = copy.copy(self)
        d.values = d.snap(np.asarray(v, dtype=np.float64).reshape(self.values.shape))
        return d

    def stored(self, v=None):
        v = self.values if v is None else v
        if self.ctype == FLOAT:
            return v.astype("<f4")
        if self.normalized:
            return np.round(v * DIV[self.ctype]).astype(NP[self.ctype])
        return np.round(v).astype(NP[self.ctype])


class Builder:
    def __init__(self):
        self.bin = bytearray()
        self.j = {"asset": {"version": "2.0", "generator": "quatrot test_harness"}}

    def _align(self):
        while len(self.bin) % 4:
            self.bin.append(0)

    def view(self, raw: bytes, stride=None, target=None):
        self._align()
        bv = {"buffer": 0, "byteOffset": len(self.bin), "byteLength": len(raw)}
        if stride:
            bv["byteStride"] = stride
        if target:
            bv["target"] = target
        self.bin += raw
        self.j.setdefault("bufferViews", []).append(bv)
        return len(self.j["bufferViews"]) - 1

    def accessor(self, d: Data, target=None):
        n = d.values.shape[1]
        arr = d.stored()
        acc = {"componentType": d.ctype, "count": len(arr), "type": TYPE[n]}
        if d.normalized:
            acc["normalized"] = True
        base = d.values.copy()
        if d.sparse is not None:
            base[d.sparse] = 0 if d.no_base else base[d.sparse] * 0 + self._sparse_base(base[d.sparse])
        if not d.no_base:
            barr = d.stored(base)
            elem = barr.dtype.itemsize * n
            stride = d.stride
            if stride and stride > elem:
                raw = bytearray()
                for row in barr:
                    raw += row.tobytes() + b"\0" * (stride - elem)
                raw = bytes(raw)
            else:
                raw = barr.tobytes()
            acc["bufferView"] = self.view(raw, stride if stride and stride > elem else None, target)
            acc["byteOffset"] = 0
        if d.sparse is not None:
            idx = np.asarray(d.sparse, dtype="<u2")
            acc["sparse"] = {"count": len(idx),
                             "indices": {"bufferView": self.view(idx.tobytes()),
                                         "componentType": USHORT},
                             "values": {"bufferView": self.view(arr[d.sparse].tobytes())}}
        if d.minmax:
            acc["min"] = [float(x) for x in arr.min(axis=0)]
            acc["max"] = [float(x) for x in arr.max(axis=0)]
            if d.ctype != FLOAT:
                acc["min"] = [int(x) for x in acc["min"]]
                acc["max"] = [int(x) for x in acc["max"]]
        self.j.setdefault("accessors", []).append(acc)
        return len(self.j["accessors"]) - 1

    @staticmethod
    def _sparse_base(v):
        return np.full_like(v, 0.125)       # a different base under the sparse part

    def finish(self):
        self._align()
        self.j["buffers"] = [{"byteLength": len(self.bin)}]
        # put buffers/bufferViews/accessors after the scene description
        order = ["asset", "extensionsUsed", "extensionsRequired", "scene", "scenes", "nodes",
                 "meshes", "skins", "animations", "accessors", "bufferViews", "buffers"]
        return {k: self.j[k] for k in order if k in self.j}

    def glb(self):
        j = self.finish()
        js = json.dumps(j, separators=(",", ":")).encode()
        js += b" " * (-len(js) % 4)
        body = bytes(self.bin)
        out = struct.pack("<4sII", b"glTF", 2, 12 + 8 + len(js) + 8 + len(body))
        out += struct.pack("<II", len(js), ws.CHUNK_JSON) + js
        out += struct.pack("<II", len(body), ws.CHUNK_BIN) + body
        return out


def build(model) -> bytes:
    """GLB bytes of a model (see the make_* functions for its shape)."""
    b = Builder()
    j = b.j
    if model.get("extensionsUsed"):
        j["extensionsUsed"] = list(model["extensionsUsed"])
    if model.get("extensionsRequired"):
        j["extensionsRequired"] = list(model["extensionsRequired"])
    j["scene"] = 0
    j["scenes"] = [{"nodes": list(s)} for s in model["scenes"]]
    j["nodes"] = [dict(n) for n in model["nodes"]]
    meshes = []
    for m in model["meshes"]:
        prims = []
        for p in m["primitives"]:
            pj = {"attributes": {}}
            for name, d in p["attributes"].items():
                pj["attributes"][name] = b.accessor(d, 34962 if d.sparse is None else None)
            if p.get("targets"):
                pj["targets"] = [{k: b.accessor(d) for k, d in t.items()} for t in p["targets"]]
            if p.get("extensions"):
                pj["extensions"] = copy.deepcopy(p["extensions"])
            prims.append(pj)
        mj = {"primitives": prims}
        if "weights" in m:
            mj["weights"] = list(m["weights"])
        meshes.append(mj)
    j["meshes"] = meshes
    if model.get("skins"):
        j["skins"] = []
        for s in model["skins"]:
            ibm = np.asarray(s["ibm"]).transpose(0, 2, 1).reshape(-1, 16)
            j["skins"].append({"joints": list(s["joints"]),
                               "inverseBindMatrices": b.accessor(Data(ibm))})
    if model.get("animations"):
        j["animations"] = []
        for a in model["animations"]:
            smp = [{"input": b.accessor(Data(t, minmax=True)), "output": b.accessor(v),
                    "interpolation": interp} for t, v, interp in a["samplers"]]
            ch = [{"sampler": s, "target": {"node": n, "path": path}}
                  for n, path, s in a["channels"]]
            j["animations"].append({"channels": ch, "samplers": smp})
    return b.glb()


def tri_normals(pos):
    n = np.tile(np.cross(pos[1] - pos[0], pos[2] - pos[0]), (len(pos), 1))
    return n / np.linalg.norm(n, axis=1)[:, None]


def make_hierarchy():
    """A triangle (with normals) under a TRS hierarchy, instanced twice."""
    pos = np.array([[0, 0, 0], [1, 0, 0.25], [0, 1, 0.5]], dtype=float)
    nrm = tri_normals(pos)
    return {
        "scenes": [[0]],
        "nodes": [
            {"translation": [1, 2, 3], "rotation": xyzw(quat_axis_angle([0, 1, 0], 30)),
             "scale": [2, 2, 2], "children": [1, 2]},
            {"translation": [0.5, 0, 0], "mesh": 0},
            {"rotation": xyzw(quat_axis_angle([1, 0, 0], 45)), "children": [3]},
            {"translation": [0, -1, 0], "scale": [0.5, 0.5, 0.5], "mesh": 0},
        ],
        "meshes": [{"primitives": [{"attributes": {
            "POSITION": Data(pos, minmax=True), "NORMAL": Data(nrm)}}]}],
    }


def make_tangent():
    """A triangle with normals and tangents (w of both signs) under a turned node."""
    pos = np.array([[0, 0, 0], [1, 0, 0.25], [0, 1, 0.5]], dtype=float)
    nrm = tri_normals(pos)
    tan = np.array([[1, 0, 0, 1], [0, 1, 0, -1], [0.6, 0.8, 0, 1]], dtype=float)
    return {
        "scenes": [[0]],
        "nodes": [{"translation": [1, -2, 0.5], "rotation": xyzw(quat_axis_angle([0, 1, 1], 50)),
                   "mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {
            "POSITION": Data(pos, minmax=True), "NORMAL": Data(nrm), "TANGENT": Data(tan)}}]}],
    }


def make_animated():
    """Two nodes: LINEAR rotation on one, CUBICSPLINE translation on the other."""
    pos = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    nrm = np.array([[0, 0, 1], [0, 0, 1], [1, 0, 0], [0, 1, 0]], dtype=float)
    t = np.array([0.0, 1.0, 2.5])
    rots = np.array([xyzw(quat_axis_angle([0, 0, 1], a)) for a in (0, 120, 250)])
    vals = np.array([[0, 0, 0], [2, 1, 0], [0, 3, -1]], dtype=float)
    ain = np.array([[0, 0, 0], [1, -1, 2], [0.5, 0.5, 0.5]], dtype=float)
    bout = np.array([[1, 2, 0], [-1, 0, 1], [0, 0, 0]], dtype=float)
    cubic = np.stack([ain, vals, bout], axis=1).reshape(-1, 3)
    return {
        "scenes": [[0, 1]],
        "nodes": [
            {"translation": [1, 0, 0], "rotation": xyzw(quat_axis_angle([0, 0, 1], 0)), "mesh": 0},
            {"translation": [0, 0, 2], "children": [2]},
            {"translation": [0, 1, 0], "mesh": 0},
        ],
        "meshes": [{"primitives": [{"attributes": {
            "POSITION": Data(pos, minmax=True), "NORMAL": Data(nrm)}}]}],
        "animations": [{"samplers": [(t, Data(rots), "LINEAR"), (t, Data(cubic), "CUBICSPLINE")],
                        "channels": [(0, "rotation", 0), (1, "translation", 1)]}],
    }


def make_skinned():
    """A strip skinned to two joints; joint 1 rotates in an animation."""
    pos = np.array([[x, y, 0] for y in (0, 1, 2) for x in (-0.5, 0.5)], dtype=float)
    nrm = np.tile([0, 0, 1.0], (len(pos), 1))
    joints = np.array([[0, 1, 0, 0]] * len(pos), dtype=float)
    w = np.array([[1, 0, 0, 0], [1, 0, 0, 0], [0.5, 0.5, 0, 0], [0.5, 0.5, 0, 0],
                  [0, 1, 0, 0], [0, 1, 0, 0]], dtype=float)
    ibm = np.stack([np.eye(4), np.eye(4)])
    ibm[1][:3, 3] = [0, -1, 0]
    t = np.array([0.0, 1.0])
    rots = np.array([xyzw(quat_axis_angle([1, 0, 0], a)) for a in (0, 60)])
    return {
        "scenes": [[0]],
        "nodes": [
            {"mesh": 0, "skin": 0, "children": [1]},
            {"translation": [0.25, 0, 0], "children": [2]},
            {"translation": [0, 1, 0]},
        ],
        "meshes": [{"primitives": [{"attributes": {
            "POSITION": Data(pos, minmax=True), "NORMAL": Data(nrm),
            "JOINTS_0": Data(joints, UBYTE), "WEIGHTS_0": Data(w)}}]}],
        "skins": [{"joints": [1, 2], "ibm": ibm}],
        "animations": [{"samplers": [(t, Data(rots), "LINEAR")],
                        "channels": [(2, "rotation", 0)]}],
    }


def make_sparse():
    """A sparse POSITION over a base, and one without a base (zeros)."""
    pos = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0.5, 0.5, 1]], dtype=float)
    pos2 = np.zeros((4, 3))
    pos2[[1, 3]] = [[2, 0, 1], [0, -2, 1]]
    return {
        "scenes": [[0, 1]],
        "nodes": [{"mesh": 0, "translation": [0, 0, 1]}, {"mesh": 1}],
        "meshes": [
            {"primitives": [{"attributes": {"POSITION": Data(pos, sparse=[1, 4], minmax=True)}}]},
            {"primitives": [{"attributes": {"POSITION": Data(pos2, sparse=[1, 3], no_base=True,
                                                             minmax=True)}}]},
        ],
    }


def make_quantized():
    """KHR_mesh_quantization: int16 normalized positions, int8 normals, with a
    dequantization transform on the node, interleaved with byteStride 8."""
    rng = np.random.default_rng(7)
    pos = rng.uniform(-0.5, 0.5, size=(40, 3))
    nrm = rng.normal(size=(40, 3))
    nrm /= np.linalg.norm(nrm, axis=1)[:, None]
    return {
        "extensionsUsed": ["KHR_mesh_quantization"],
        "extensionsRequired": ["KHR_mesh_quantization"],
        "scenes": [[0]],
        "nodes": [{"translation": [3, -1, 2], "scale": [4, 4, 4], "mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {
            "POSITION": Data(pos, SHORT, True, stride=8, minmax=True),
            "NORMAL": Data(nrm, BYTE, True, stride=4).unit_snap()}}]}],
    }


# --------------------------------------------------------------------------
# Reference implementations (what quatrot must be equivalent to)

def ref_root(doc: dict, q, pivot) -> dict:
    """Root mode on a glTF JSON document: one new root node per scene."""
    doc = copy.deepcopy(doc)
    R = ws.rotation_matrix_wxyz(q)
    p = np.asarray(pivot, dtype=float)
    t = p - R @ p
    qn = np.asarray(q, dtype=float) / np.linalg.norm(q)
    for sc in doc.get("scenes", []):
        if not sc.get("nodes"):
            continue            # nothing to carry (and no empty children array)
        nodes = doc.setdefault("nodes", [])
        nodes.append({"rotation": xyzw(qn), "translation": [float(x) for x in t],
                      "children": list(sc.get("nodes", []))})
        sc["nodes"] = [len(nodes) - 1]
    return doc


def glb_with_json(glb: bytes, doc: dict) -> bytes:
    """The GLB with its JSON chunk replaced (BIN chunk byte-identical)."""
    _, binc, _, _ = ws.parse_container(glb)
    js = json.dumps(doc, separators=(",", ":")).encode()
    js += b" " * (-len(js) % 4)
    out = struct.pack("<4sII", b"glTF", 2, 12 + 8 + len(js) + (8 + len(binc) if binc is not None else 0))
    out += struct.pack("<II", len(js), ws.CHUNK_JSON) + js
    if binc is not None:
        out += struct.pack("<II", len(binc), ws.CHUNK_BIN) + binc
    return out


def ref_bake(model, q, pivot, *, wrong=None):
    """Bake mode on one of the models above (uniform scales only).

    wrong: None, or one deliberate mistake:
      "sign" (R^-1 used), "twice" (R R), "no-pivot", "key-unrotated" (one
      animation keyframe left as it was), "tangent-pivot" (pivot term also on
      CUBICSPLINE tangents), "normals-translated" (normal data moved like
      points), "sparse-values" (sparse values left unrotated), "ibm" (inverse
      bind matrices left as they were), "normals-unrotated", "tangent-w"
      (every tangent's w negated), "tiny" (the rotation off by 0.0005
      degrees about (1, 1, 1)), "ulp2" (every position's x moved by 2 float32
      ulps of the vector's norm).
    """
    m = copy.deepcopy(model)
    qq = np.asarray(q, dtype=float) / np.linalg.norm(q)
    if wrong == "sign":
        qq = qconj(qq)
    if wrong == "twice":
        qq = qmul(qq, qq)
    if wrong == "tiny":
        qq = qmul(qq, quat_axis_angle([1, 1, 1], 0.0005))
    R = ws.rotation_matrix_wxyz(qq)
    if ws.is_signed_permutation(R):
        R = np.round(R) + 0.0           # moved and negated exactly, as DESIGN.md 4 asks
    p = np.asarray(pivot, dtype=float)
    tp = np.zeros(3) if wrong == "no-pivot" else p - R @ p
    roots = {n for s in m["scenes"] for n in s}
    for mesh in m["meshes"]:
        for prim in mesh["primitives"]:
            at = prim["attributes"]
            for name in ("POSITION", "NORMAL", "TANGENT"):
                if name in at:
                    d = at[name]
                    v = d.values.copy()
                    rot = v[:, :3] @ R.T
                    if name == "NORMAL" and wrong == "normals-translated":
                        rot = rot + tp + np.array([0.3, 0, 0])
                    if name == "NORMAL" and wrong == "normals-unrotated":
                        rot = v[:, :3]
                    if d.sparse is not None and wrong == "sparse-values":
                        rot[d.sparse] = v[d.sparse, :3]
                    if name == "POSITION" and wrong == "ulp2":
                        n32 = np.linalg.norm(rot, axis=1).astype(np.float32)
                        rot[:, 0] = rot[:, 0].astype(np.float32) + 2 * np.spacing(n32)
                    v[:, :3] = rot
                    if name == "TANGENT" and wrong == "tangent-w":
                        v[:, 3] = -v[:, 3]
                    at[name] = d.with_values(v)
                    if name != "POSITION" and wrong is None:
                        at[name].unit_snap()
            for t in prim.get("targets", []):
                for name, d in list(t.items()):
                    t[name] = d.with_values(d.values @ R.T)
    for i, n in enumerate(m["nodes"]):
        t = np.asarray(n.get("translation", [0, 0, 0]), dtype=float)
        t = R @ t + (tp if i in roots else 0)
        if "translation" in n or i in roots:
            n["translation"] = [float(x) for x in t]
        if "rotation" in n or True:
            n["rotation"] = conj_rot_xyzw(qq, n.get("rotation", [0, 0, 0, 1]))
    for s in m.get("skins", []):
        if wrong == "ibm":
            continue
        R4 = np.eye(4)
        R4[:3, :3] = R
        s["ibm"] = np.array([R4 @ b @ R4.T for b in s["ibm"]])
    for a in m.get("animations", []):
        new = list(a["samplers"])
        for node, path, si in a["channels"]:
            t, d, interp = new[si]
            v = d.values.copy()
            if path == "translation":
                v = v @ R.T
                if interp == "CUBICSPLINE":
                    v3 = v.reshape(len(t), 3, 3)
                    if node in roots:
                        v3[:, 1] += tp
                        if wrong == "tangent-pivot":
                            v3[:, 0] += tp
                            v3[:, 2] += tp
                    v = v3.reshape(-1, 3)
                elif node in roots:
                    v = v + tp
                if wrong == "key-unrotated":
                    k = 1 if interp != "CUBICSPLINE" else 4
                    v[k] = d.values[k]
            elif path == "rotation":
                v = np.array([conj_rot_xyzw(qq, r) for r in v])
                if wrong == "key-unrotated":
                    v[1] = d.values[1]
            new[si] = (t, d.with_values(v), interp)
        a["samplers"] = new
    return m


# --------------------------------------------------------------------------
# Tests

Q37 = quat_axis_angle([1, 2, 3], 37)
PIV = [0.5, -1, 2]


def asset(data: bytes, name="x.glb") -> ws.Asset:
    return ws.Asset(name, data)


def check(inp: bytes, out: bytes, q=Q37, pivot=PIV, **kw) -> ws.Result:
    return ws.compare_world(asset(inp, "in.glb"), asset(out, "out.glb"), q, pivot, **kw)


def root_of(glb: bytes, q=Q37, pivot=PIV) -> bytes:
    doc = ws.parse_container(glb)[0]
    return glb_with_json(glb, ref_root(doc, q, pivot))


MODELS = {"hierarchy": make_hierarchy, "animated": make_animated, "skinned": make_skinned,
          "sparse": make_sparse, "quantized": make_quantized, "tangent": make_tangent}
Z90 = quat_axis_angle([0, 0, 1], 90)


class WorldSpace(unittest.TestCase):
    def assertPass(self, res):
        self.assertTrue(res.ok, ws.format_result(res))
        self.assertGreater(res.compared, 0, ws.format_result(res))

    def assertFail(self, res, what=""):
        self.assertIsNone(res.error, ws.format_result(res))
        self.assertFalse(res.ok, f"{what}: a wrong output passed:\n" + ws.format_result(res))

    def test_identity_reads(self):
        for name, mk in MODELS.items():
            with self.subTest(name):
                g = build(mk())
                self.assertPass(check(g, g, [1, 0, 0, 0], [0, 0, 0]))

    def test_reference_root_passes(self):
        for name, mk in MODELS.items():
            for q, p in ((Q37, PIV), (quat_axis_angle([0, 0, 1], 90), [0, 0, 0]),
                         (quat_axis_angle([1, 0, 0], -90), [1, 1, 1])):
                with self.subTest(name, q=q.tolist(), p=p):
                    g = build(mk())
                    self.assertPass(check(g, root_of(g, q, p), q, p))

    def test_reference_bake_passes(self):
        for name, mk in MODELS.items():
            with self.subTest(name):
                m = mk()
                self.assertPass(check(build(m), build(ref_bake(m, Q37, PIV)), unused="rotated"))

    def test_root_wrong_sign_twice_no_pivot(self):
        for name, mk in MODELS.items():
            g = build(mk())
            with self.subTest(name, wrong="sign"):
                self.assertFail(check(g, root_of(g, qconj(Q37), PIV)), "sign")
            with self.subTest(name, wrong="twice"):
                self.assertFail(check(g, root_of(root_of(g, Q37, [0, 0, 0]), Q37, PIV)), "twice")
            with self.subTest(name, wrong="pivot missing"):
                self.assertFail(check(g, root_of(g, Q37, [0, 0, 0])), "pivot")
            with self.subTest(name, wrong="not rotated"):
                self.assertFail(check(g, g), "identity")

    def test_bake_mistakes_fail(self):
        cases = {
            "hierarchy": ["sign", "twice", "no-pivot", "normals-translated", "normals-unrotated"],
            "animated": ["sign", "key-unrotated", "tangent-pivot", "normals-translated"],
            "skinned": ["ibm", "key-unrotated", "no-pivot", "normals-unrotated"],
            "sparse": ["sparse-values", "twice"],
            "quantized": ["sign", "normals-unrotated", "no-pivot"],
        }
        for name, wrongs in cases.items():
            m = MODELS[name]()
            for w in wrongs:
                with self.subTest(name, wrong=w):
                    self.assertFail(check(build(m), build(ref_bake(m, Q37, PIV, wrong=w))), w)

    def test_animation_only_mistake_needs_sampling(self):
        # a keyframe left unrotated is invisible at the static pose
        m = make_animated()
        res = check(build(m), build(ref_bake(m, Q37, PIV, wrong="key-unrotated")), anim=False)
        self.assertTrue(res.ok, ws.format_result(res))
        self.assertFalse(check(build(m), build(ref_bake(m, Q37, PIV, wrong="key-unrotated"))).ok)

    def test_cubic_tangents_scaled_by_interval(self):
        # the checker's sampler against a hand-computed Hermite value
        times = np.array([0.0, 2.0])
        vals = np.array([[0.0], [0.0], [1.0], [0.0], [1.0], [0.0]])   # a0 v0 b0 a1 v1 b1
        got = ws.sample_sampler(times, vals, "CUBICSPLINE", 1.0, False)
        s = 0.5
        want = (s ** 3 - 2 * s * s + s) * 2.0 * 1.0 + (-2 * s ** 3 + 3 * s * s) * 1.0
        self.assertAlmostEqual(float(got[0]), want)

    def test_slerp_shortest_path(self):
        a = np.array(xyzw(quat_axis_angle([0, 0, 1], 10)))
        b = -np.array(xyzw(quat_axis_angle([0, 0, 1], 30)))      # same rotation, other cover
        r = ws.slerp(a, b, 0.5)
        self.assertAlmostEqual(abs(float(np.dot(r, xyzw(quat_axis_angle([0, 0, 1], 20))))), 1.0)

    def test_quantized_output_tolerance(self):
        m = make_quantized()
        res = check(build(m), build(ref_bake(m, Q37, PIV)))
        self.assertPass(res)
        self.assertGreater(res.max_err, 0.0)    # rounding noise really was there

    def test_skin_non_normalized_weights(self):
        m = make_skinned()
        at = m["meshes"][0]["primitives"][0]["attributes"]
        at["WEIGHTS_0"] = at["WEIGHTS_0"].with_values(at["WEIGHTS_0"].values * 1.5)
        g = build(m)
        self.assertPass(check(g, root_of(g)))
        self.assertPass(check(g, build(ref_bake(m, Q37, PIV))))

    def test_unused_mesh(self):
        m = make_hierarchy()
        m["meshes"].append(copy.deepcopy(m["meshes"][0]))
        g = build(m)
        good = build(ref_bake(m, Q37, PIV))
        self.assertPass(check(g, good, unused="rotated"))
        self.assertFalse(check(g, good, unused="same").ok)
        self.assertPass(check(g, root_of(g), unused="same"))

    def test_instances_matched_not_by_order(self):
        # the output lists the two instances of mesh 0 the other way round
        m = make_hierarchy()
        g = build(m)
        doc = ref_root(ws.parse_container(g)[0], Q37, PIV)
        n0 = doc["nodes"][0]
        n0["children"] = n0["children"][::-1]
        self.assertPass(check(g, glb_with_json(g, doc)))

    def test_carrier_node(self):
        # bake rule 7: mesh data left unrotated, each conjugated instance's
        # mesh moved to a new first-child "carrier" node with rotation q
        def carriers(rot):
            m = make_hierarchy()
            b = ref_bake(m, Q37, PIV)
            b["meshes"] = copy.deepcopy(m["meshes"])
            for i in range(len(b["nodes"])):
                n = b["nodes"][i]
                if "mesh" in n:
                    b["nodes"].append({"rotation": rot, "mesh": n.pop("mesh")})
                    n["children"] = [len(b["nodes"]) - 1] + n.get("children", [])
            return build(b)
        g = build(make_hierarchy())
        self.assertPass(check(g, carriers(xyzw(Q37 / np.linalg.norm(Q37)))))
        self.assertFalse(check(g, carriers([0, 0, 0, 1])).ok)

    def test_draco_without_fallback_is_a_visible_skip(self):
        m = make_hierarchy()
        g = build(m)
        doc = ws.parse_container(g)[0]
        prim = doc["meshes"][0]["primitives"][0]
        prim["extensions"] = {"KHR_draco_mesh_compression": {"bufferView": 0, "attributes": {"POSITION": 0}}}
        for k in prim["attributes"].values():
            doc["accessors"][k].pop("bufferView", None)
            doc["accessors"][k].pop("byteOffset", None)
        d = glb_with_json(g, doc)
        res = check(d, d, [1, 0, 0, 0], [0, 0, 0])
        self.assertTrue(res.ok)
        self.assertTrue(any("KHR_draco_mesh_compression" in n for n in res.notes), res.notes)

    def test_draco_bounds(self):
        # a Draco primitive (no accessor data): only its min/max can be checked
        def draco(lo, hi):
            doc = {"asset": {"version": "2.0"}, "extensionsUsed": ["KHR_draco_mesh_compression"],
                   "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
                   "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "extensions": {
                       "KHR_draco_mesh_compression": {"bufferView": 0, "attributes": {"POSITION": 0}}}}]}],
                   "accessors": [{"componentType": FLOAT, "count": 8, "type": "VEC3",
                                  "min": [float(x) for x in lo], "max": [float(x) for x in hi]}],
                   "bufferViews": [{"buffer": 0, "byteLength": 4}], "buffers": [{"byteLength": 4}]}
            return glb_with_json(build(make_hierarchy()), doc)
        lo, hi = np.array([0.0, 1, 2]), np.array([1.0, 3, 6])
        q = quat_axis_angle([0, 0, 1], 90)
        R = ws.rotation_matrix_wxyz(q)
        c = np.array([[[lo, hi][i >> k & 1][k] for k in range(3)] for i in range(8)]) @ R.T
        good, same = draco(c.min(0), c.max(0)), draco(lo, hi)
        inp = draco(lo, hi)
        ok = ws.compare_world(asset(inp), asset(good), q, [0, 0, 0], draco_bounds=True)
        self.assertTrue(ok.ok and ok.compared == 1, ws.format_result(ok))
        self.assertFalse(ws.compare_world(asset(inp), asset(same), q, [0, 0, 0], draco_bounds=True).ok)
        self.assertTrue(ws.compare_local(asset(inp), asset(good), q, [0, 0, 0]).ok)
        self.assertFalse(ws.compare_local(asset(inp), asset(good), q, [1, 0, 0]).ok)

    def test_draco_points(self):
        # Draco streams decoded on both sides: points compared as a set
        import DracoPy
        pts = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1]], dtype=float)
        faces = np.array([[0, 1, 2], [0, 1, 3], [1, 2, 4]])
        q = quat_axis_angle([1, 2, 3], 37)
        R = ws.rotation_matrix_wxyz(q)

        def draco(p):
            stream = bytes(DracoPy.encode(p.astype(np.float32), faces, quantization_bits=14))
            # min/max of the values the stream decodes to, as a writer must give them
            decoded = np.asarray(DracoPy.decode(stream).points, dtype=np.float32)
            lo, hi = decoded.min(0), decoded.max(0)
            doc = {"asset": {"version": "2.0"}, "extensionsUsed": ["KHR_draco_mesh_compression"],
                   "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
                   "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "extensions": {
                       "KHR_draco_mesh_compression": {"bufferView": 0, "attributes": {"POSITION": 0}}}}]}],
                   "accessors": [{"componentType": FLOAT, "count": len(p), "type": "VEC3",
                                  "min": [float(x) for x in lo], "max": [float(x) for x in hi]}],
                   "bufferViews": [{"buffer": 0, "byteLength": len(stream)}],
                   "buffers": [{"byteLength": len(stream) + (-len(stream) % 4)}]}
            js = json.dumps(doc).encode()
            js += b" " * (-len(js) % 4)
            body = stream + b"\0" * (-len(stream) % 4)
            return (struct.pack("<4sII", b"glTF", 2, 28 + len(js) + len(body)) +
                    struct.pack("<II", len(js), ws.CHUNK_JSON) + js +
                    struct.pack("<II", len(body), ws.CHUNK_BIN) + body)
        inp = asset(draco(pts))
        good = ws.compare_world(inp, asset(draco(pts @ R.T)), q, [0, 0, 0], draco_bounds=True)
        self.assertTrue(good.ok, ws.format_result(good))
        self.assertTrue(any("decoded" in n for n in good.notes), good.notes)
        # one point moved: the decoded point sets differ
        moved = pts @ R.T
        moved[4] = moved[:4].mean(axis=0)
        wrong = ws.compare_world(inp, asset(draco(moved)), q, [0, 0, 0], draco_bounds=True)
        self.assertFalse(wrong.ok)
        self.assertFalse(ws.compare_local(inp, asset(draco(pts @ R)), q, [0, 0, 0]).ok)

    def test_camera_frames(self):
        m = make_hierarchy()
        g = build(m)
        doc = ws.parse_container(g)[0]
        doc["cameras"] = [{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1}}]
        doc["nodes"][2]["camera"] = 0
        g = glb_with_json(g, doc)
        self.assertPass(check(g, root_of(g)))
        # bake-like output whose camera node was left as it was
        wrong = ref_root(doc, Q37, PIV)
        wrong["nodes"].append({"camera": 0, "rotation": doc["nodes"][2]["rotation"]})
        del wrong["nodes"][2]["camera"]
        wrong["scenes"][0]["nodes"].append(len(wrong["nodes"]) - 1)
        self.assertFalse(check(g, glb_with_json(g, wrong)).ok)

    def test_gltf_files_and_confinement(self):
        with tempfile.TemporaryDirectory() as d:
            g = build(make_hierarchy())
            doc, binc, _, _ = ws.parse_container(g)
            doc["buffers"][0]["uri"] = "sub%20dir/data.bin"
            os.makedirs(os.path.join(d, "sub dir"))
            with open(os.path.join(d, "sub dir", "data.bin"), "wb") as f:
                f.write(binc)
            with open(os.path.join(d, "a.gltf"), "w") as f:
                json.dump(doc, f)
            a = ws.Asset(os.path.join(d, "a.gltf"))
            self.assertPass(ws.compare_world(a, ws.Asset(os.path.join(d, "a.gltf")), [1, 0, 0, 0], [0, 0, 0]))
            doc["buffers"][0]["uri"] = "../data.bin"
            with open(os.path.join(d, "b.gltf"), "w") as f:
                json.dump(doc, f)
            res = ws.compare_world(ws.Asset(os.path.join(d, "b.gltf")), a, [1, 0, 0, 0], [0, 0, 0])
            self.assertIn("outside the asset folder", res.error or "")


class Strictness(unittest.TestCase):
    """The checks are as strict as DESIGN.md 4 promises (issue 14)."""

    def assertCaught(self, res, what):
        self.assertIsNone(res.error, ws.format_result(res))
        self.assertFalse(res.ok, f"{what}: a wrong output passed:\n" + ws.format_result(res))

    def test_tangent_w_is_compared(self):
        m = make_tangent()
        g = build(m)
        for q, p in ((Q37, PIV), (Z90, [0, 0, 0])):
            good, flipped = build(ref_bake(m, q, p)), build(ref_bake(m, q, p, wrong="tangent-w"))
            with self.subTest(q=q.tolist()):
                self.assertTrue(check(g, good, q, p).ok)
                self.assertCaught(check(g, flipped, q, p), "bake, tangent w negated")
                self.assertEqual(jsondiff.compare_tangent_w(asset(g), asset(good)), [])
                self.assertTrue(jsondiff.compare_tangent_w(asset(g), asset(flipped)))
        # local mode: the mesh data itself
        R = ws.rotation_matrix_wxyz(Q37)
        out = copy.deepcopy(m)
        at = out["meshes"][0]["primitives"][0]["attributes"]
        at["POSITION"] = at["POSITION"].with_values((at["POSITION"].values - PIV) @ R.T + PIV)
        at["NORMAL"] = at["NORMAL"].with_values(at["NORMAL"].values @ R.T)
        t = at["TANGENT"].values.copy()
        t[:, :3] = t[:, :3] @ R.T
        at["TANGENT"] = at["TANGENT"].with_values(t)
        self.assertTrue(ws.compare_local(asset(g), asset(build(out)), Q37, PIV).ok)
        t[:, 3] = -t[:, 3]
        at["TANGENT"] = at["TANGENT"].with_values(t)
        self.assertCaught(ws.compare_local(asset(g), asset(build(out)), Q37, PIV), "local, w negated")

    def test_rotation_off_by_a_little(self):
        # 0.0005 degrees about (1, 1, 1): ~9e-6 of each vector's length, far
        # below the old 1e-5 of the extent, far above 1 float32 ulp
        for name in ("hierarchy", "animated", "skinned", "tangent"):
            m = MODELS[name]()
            g = build(m)
            for q, p in ((Q37, PIV), (Z90, [0, 0, 0])):
                with self.subTest(name, q=q.tolist()):
                    self.assertCaught(check(g, build(ref_bake(m, q, p, wrong="tiny")), q, p),
                                      "bake, rotation off by 0.0005 degrees")
                    self.assertCaught(check(g, root_of(g, qmul(q, quat_axis_angle([1, 1, 1], 0.0005)), p),
                                            q, p, rounded_data=False),
                                      "root, rotation off by 0.0005 degrees")

    def test_ulp_bound(self):
        # bake: 2 float32 ulps of |p| is outside the promise, correct
        # rounding inside it
        m = make_hierarchy()
        g = build(m)
        self.assertTrue(check(g, build(ref_bake(m, Q37, PIV)), Q37, PIV).ok)
        self.assertCaught(check(g, build(ref_bake(m, Q37, PIV, wrong="ulp2")), Q37, PIV), "2 ulp")
        # local: the same on the mesh data, and exactness for a quarter-turn
        pos = m["meshes"][0]["primitives"][0]["attributes"]["POSITION"]
        for q, p, ulps, ok in ((Q37, PIV, 0, True), (Q37, PIV, 2, False),
                               (Z90, [0, 0, 0], 0, True), (Z90, [0, 0, 0], 1, False)):
            R = ws.rotation_matrix_wxyz(q)
            want = (pos.values - p) @ R.T + p
            if q is Z90:
                want = np.round(want, 12)       # the exact permutation
            # the documented N: |v| + 2 |pivot| about a pivot
            n32 = (np.linalg.norm(pos.values, axis=1) + 2 * np.linalg.norm(p)).astype(np.float32)
            want = want.astype(np.float32).astype(np.float64)
            want[1, 1] = float(np.float32(want[1, 1]) + ulps * np.spacing(n32[1]))
            out = copy.deepcopy(m)
            out["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = pos.with_values(want)
            out["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = \
                m["meshes"][0]["primitives"][0]["attributes"]["NORMAL"].with_values(
                    m["meshes"][0]["primitives"][0]["attributes"]["NORMAL"].values @ R.T)
            with self.subTest(q=q.tolist(), ulps=ulps):
                res = ws.compare_local(asset(g), asset(build(out)), q, p)
                self.assertEqual(res.ok, ok, ws.format_result(res))

    def test_position_bounds_recomputed(self):
        m = make_hierarchy()
        g = build(m)
        good = build(ref_bake(m, Q37, PIV))
        self.assertEqual(jsondiff.compare_position_bounds(asset(g), asset(good)), [])
        # the input's min/max kept on rotated data
        doc = ws.parse_container(good)[0]
        src = ws.parse_container(g)[0]
        acc = doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"]
        doc["accessors"][acc]["min"] = src["accessors"][acc]["min"]
        doc["accessors"][acc]["max"] = src["accessors"][acc]["max"]
        self.assertTrue(jsondiff.compare_position_bounds(asset(g), asset(glb_with_json(good, doc))))
        # min/max dropped
        del doc["accessors"][acc]["min"]
        self.assertTrue(jsondiff.compare_position_bounds(asset(g), asset(glb_with_json(good, doc))))


class LocalMode(unittest.TestCase):
    def test_local(self):
        m = make_hierarchy()
        g = build(m)
        R = ws.rotation_matrix_wxyz(Q37)
        p = np.asarray(PIV)
        good = copy.deepcopy(m)
        at = good["meshes"][0]["primitives"][0]["attributes"]
        at["POSITION"] = at["POSITION"].with_values((at["POSITION"].values - p) @ R.T + p)
        at["NORMAL"] = at["NORMAL"].with_values(at["NORMAL"].values @ R.T)
        res = ws.compare_local(asset(g), asset(build(good)), Q37, PIV)
        self.assertTrue(res.ok and res.compared, ws.format_result(res))
        bad = copy.deepcopy(good)
        bad["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = \
            at["POSITION"].with_values(m["meshes"][0]["primitives"][0]["attributes"]["POSITION"].values @ R.T)
        self.assertFalse(ws.compare_local(asset(g), asset(build(bad)), Q37, PIV).ok)


class JsonDiff(unittest.TestCase):
    A = b'{"asset":{"version":"2.0"},"nodes":[{"name":"n","translation":[1,2,3]}],"x":0.5}'

    def test_equal(self):
        self.assertEqual(jsondiff.diff(jsondiff.loads(self.A), jsondiff.loads(self.A)), [])

    def test_reordered_key(self):
        b = b'{"asset":{"version":"2.0"},"nodes":[{"translation":[1,2,3],"name":"n"}],"x":0.5}'
        ch = jsondiff.diff(jsondiff.loads(self.A), jsondiff.loads(b))
        self.assertEqual([(c.kind, c.pointer) for c in ch], [("order", "/nodes/0")])
        top = b'{"nodes":[{"name":"n","translation":[1,2,3]}],"asset":{"version":"2.0"},"x":0.5}'
        ch = jsondiff.diff(jsondiff.loads(self.A), jsondiff.loads(top))
        self.assertEqual([(c.kind, c.pointer) for c in ch], [("order", "")])

    def test_changed_number(self):
        b = self.A.replace(b"[1,2,3]", b"[1,2,3.0000001]")
        ch = jsondiff.diff(jsondiff.loads(self.A), jsondiff.loads(b))
        self.assertEqual([(c.kind, c.pointer) for c in ch], [("changed", "/nodes/0/translation/2")])
        # 3 and 3.0 are different numbers in JSON kind; 0.5 vs 0.50 only as text
        b2 = self.A.replace(b"[1,2,3]", b"[1,2,3.0]")
        self.assertEqual(len(jsondiff.diff(jsondiff.loads(self.A), jsondiff.loads(b2))), 1)
        b3 = self.A.replace(b"0.5", b"0.50")
        self.assertEqual(jsondiff.diff(jsondiff.loads(self.A), jsondiff.loads(b3)), [])
        self.assertEqual(len(jsondiff.diff(jsondiff.loads(self.A), jsondiff.loads(b3), True)), 1)

    def test_allow_list(self):
        b = (b'{"asset":{"version":"2.0"},"nodes":[{"name":"n","translation":[1,2,4]},'
             b'{"children":[0]}],"x":0.5}')
        ch = jsondiff.diff(jsondiff.loads(self.A), jsondiff.loads(b))
        self.assertEqual(jsondiff.disallowed(ch, ["added:/nodes/*", "/nodes/*/translation/**"]), [])
        self.assertEqual(len(jsondiff.disallowed(ch, ["added:/nodes/*"])), 1)
        left = jsondiff.disallowed(ch, ["changed:/nodes/*", "/nodes/*/translation"])
        self.assertEqual([(c.kind, c.pointer) for c in left],
                         [("changed", "/nodes/0/translation/2"), ("added", "/nodes/1")])

    def test_glb_json_chunk(self):
        g = build(make_hierarchy())
        doc = jsondiff.loads(g)
        self.assertEqual(list(doc)[0], "asset")
        r = jsondiff.loads(root_of(g))
        kinds = {(c.kind, c.pointer) for c in jsondiff.diff(doc, r)}
        self.assertEqual(kinds, {("added", "/nodes/4"), ("changed", "/scenes/0/nodes/0")})

    def test_byte_helpers(self):
        g = build(make_quantized())
        a, b = asset(g), asset(root_of(g))
        self.assertEqual(jsondiff.compare_views(a, b), [])
        m = make_quantized()
        c = asset(build(ref_bake(m, Q37, PIV)))
        self.assertTrue(jsondiff.compare_views(a, c))
        self.assertTrue(jsondiff.compare_accessors(a, c, [0]))
        self.assertEqual(jsondiff.compare_accessors(a, b, range(2)), [])


    def test_recoded_meshopt_scope(self):
        """check.py lets a meshopt view's stream change its byteStride and
        lose its filter only where rotated geometry lives, not in root
        mode, and nothing else of the extension."""
        import types
        import check
        ext = {"buffer": 0, "byteOffset": 0, "byteLength": 40, "byteStride": 4,
               "mode": "ATTRIBUTES", "filter": "OCTAHEDRAL", "count": 3}
        a = {"meshes": [{"primitives": [{"attributes": {"NORMAL": 0, "TEXCOORD_0": 1}}]}],
             "accessors": [{"bufferView": 0}, {"bufferView": 1}],
             "bufferViews": [{"buffer": 1, "byteLength": 12, "extensions": {
                 "EXT_meshopt_compression": dict(ext)}} for _ in range(2)]}
        b = copy.deepcopy(a)
        for v in b["bufferViews"]:
            mo = v["extensions"]["EXT_meshopt_compression"]
            mo["byteStride"] = 12
            mo["count"] = 4
            del mo["filter"]
        ch = jsondiff.diff(a, b)
        out = types.SimpleNamespace(json=b)
        left = jsondiff.disallowed(ch, check.recoded_meshopt(out, "bake"))
        ext0, ext1 = ("/bufferViews/%d/extensions/EXT_meshopt_compression" % i for i in (0, 1))
        self.assertEqual(sorted((c.kind, c.pointer) for c in left),
                         [("changed", ext0 + "/count"), ("changed", ext1 + "/byteStride"),
                          ("changed", ext1 + "/count"), ("removed", ext1 + "/filter")])
        self.assertEqual(check.recoded_meshopt(out, "root"), [])


class MeshoptDecoder(unittest.TestCase):
    def test_against_uncompressed_fallback(self):
        path = os.path.join(CORPUS, "gltf", "quirks", "meshopt-fallback", "meshopt-fallback.gltf")
        if not os.path.exists(path):
            self.skipTest("corpus not found")
        a = ws.Asset(path)
        bv = a.json["bufferViews"][0]
        data, _ = a.view(0)
        fb = a.buffer(1)[bv["byteOffset"]:bv["byteOffset"] + bv["byteLength"]]
        self.assertEqual(bytes(data), bytes(fb))     # positions: no filter, exact
        n = a.floats(1)                               # octahedral-filtered normals
        self.assertLess(float(np.abs(np.linalg.norm(n, axis=1) - 1).max()), 0.01)

    def test_exponential_and_quaternion_filters(self):
        e = np.array([(-3 << 24) | (12 & 0xFFFFFF), (2 << 24) | ((-5) & 0xFFFFFF)], dtype="<i4")
        self.assertEqual(np.frombuffer(ws._meshopt_filter(e.tobytes(), 2, 4, "EXPONENTIAL"), "<f4").tolist(),
                         [1.5, -20.0])
        # identity quaternion: max component w (index 3), others 0, K = 16
        qin = np.array([0, 0, 0, (32767 & ~3) | 3], dtype="<i2")
        out = np.frombuffer(ws._meshopt_filter(qin.tobytes(), 1, 8, "QUATERNION"), "<i2")
        self.assertEqual(out.tolist(), [0, 0, 0, 32767])

    def test_octahedral_either_way(self):
        # (-60, -55, K 127): z is 18.523 codes, which meshoptimizer's
        # SIMD decoder (approximate rsqrt) may round down; x, y stay
        raw = np.array([-60, -55, 127, 0], dtype="<i1").tobytes()
        self.assertEqual(np.frombuffer(ws._meshopt_filter(raw, 1, 4, "OCTAHEDRAL"), "<i1").tolist(),
                         [-93, -85, 19, 0])
        self.assertEqual(np.frombuffer(ws.octahedral_other_rounding(raw, 1, 4), "<i1").tolist(),
                         [-93, -85, 18, 0])

    def test_negate_stored(self):
        self.assertEqual(ws.negate_stored(np.array([-128, -127, 0, 5, 127], dtype=np.int8)).tolist(),
                         [127, 127, 0, -5, -127])
        self.assertEqual(ws.negate_stored(np.array([-32768, 3], dtype=np.int16)).tolist(), [32767, -3])


@unittest.skipUnless(HAVE_VALIDATOR, "gltf-validator not installed (npm ci in tests/gltf)")
class Validator(unittest.TestCase):
    def run_validate(self, *paths):
        p = subprocess.run(["node", os.path.join(HERE, "validate.js"), *paths],
                           capture_output=True, text=True, timeout=120)
        return p.returncode, [json.loads(ln) for ln in p.stdout.splitlines() if ln.strip().startswith("{")] \
            if len(paths) > 1 else [json.loads(p.stdout)]

    def test_synthetic_assets_validate(self):
        with tempfile.TemporaryDirectory() as d:
            files = []
            for name, mk in MODELS.items():
                m = mk()
                for tag, data in (("in", build(m)), ("root", root_of(build(m))),
                                  ("bake", build(ref_bake(m, Q37, PIV)))):
                    f = os.path.join(d, f"{name}-{tag}.glb")
                    with open(f, "wb") as fh:
                        fh.write(data)
                    files.append(f)
            rc, reps = self.run_validate(*files)
            self.assertEqual(rc, 0)
            for r in reps:
                errs = [i for i in r["issues"] if i["severity"] == 0]
                self.assertEqual(errs, [], r["file"])

    def test_external_resources_and_exception(self):
        with tempfile.TemporaryDirectory() as d:
            g = build(make_hierarchy())
            doc, binc, _, _ = ws.parse_container(g)
            doc["buffers"][0]["uri"] = "b.bin"
            with open(os.path.join(d, "a.gltf"), "w") as f:
                json.dump(doc, f)
            rc, [r] = self.run_validate(os.path.join(d, "a.gltf"))
            self.assertEqual([i["code"] for i in r["issues"] if i["severity"] == 0], ["IO_ERROR"])
            with open(os.path.join(d, "b.bin"), "wb") as f:
                f.write(binc)
            rc, [r] = self.run_validate(os.path.join(d, "a.gltf"))
            self.assertEqual(r["numErrors"], 0, r)
            with open(os.path.join(d, "e.glb"), "wb") as f:
                f.write(b"")
            rc, [r] = self.run_validate(os.path.join(d, "e.glb"))
            self.assertEqual(rc, 1)
            self.assertIn("exception", r)


class Driver(unittest.TestCase):
    """check.py against stand-in binaries (no quatrot involved)."""

    def fake(self, d, body):
        path = os.path.join(d, "fakequatrot")
        with open(path, "w") as f:
            f.write("#!/bin/sh\n" + body + "\n")
        os.chmod(path, 0o755)
        return path

    def run_check(self, *args):
        return subprocess.run([sys.executable, "-B", os.path.join(HERE, "check.py"), *args],
                              capture_output=True, text=True, timeout=600)

    def test_unsupported(self):
        if not os.path.isdir(os.path.join(CORPUS, "gltf")):
            self.skipTest("corpus not found")
        with tempfile.TemporaryDirectory() as d:
            fq = self.fake(d, 'echo "quatrot: $*: glTF and GLB are not supported by this version" >&2; exit 3')
            p = self.run_check(fq, "--corpus", CORPUS, "--no-validate-inputs")
            self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
            self.assertIn("not supported yet", p.stdout)
            self.assertRegex(p.stdout.splitlines()[-1], r"^gltf: 0 passed, 1 failed, \d+ skipped$")
            p = self.run_check(fq, "--corpus", CORPUS, "--allow-unsupported", "--no-validate-inputs")
            self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
            self.assertRegex(p.stdout.splitlines()[-1], r"^gltf: 0 passed, 0 failed, \d+ skipped$")

    def test_missing_corpus_is_a_counted_skip(self):
        p = self.run_check(sys.executable, "--corpus", "/nonexistent/corpus")
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertEqual(p.stdout.splitlines()[-1],
                         "gltf: 0 passed, 0 failed, 1 suite skipped: /nonexistent/corpus absent")

    def test_nothing_compared_is_a_visible_skip(self):
        # an asset without meshes, cameras or lights, "rotated" by a copy:
        # nothing can be compared, so no case may count as passed
        with tempfile.TemporaryDirectory() as d:
            os.makedirs(os.path.join(d, "gltf"))
            with open(os.path.join(d, "gltf", "empty.gltf"), "w") as f:
                json.dump({"asset": {"version": "2.0"}, "scene": 0,
                           "scenes": [{"nodes": [0]}], "nodes": [{"name": "n"}]}, f)
            fq = self.fake(d, 'src=$1; while [ $# -gt 0 ]; do [ "$1" = -o ] && out=$2; shift; done; '
                              'cp "$src" "$out"')
            p = self.run_check(fq, "--corpus", d, "--modes", "bake,local", "--no-validator")
            self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
            self.assertIn("skip gltf/empty.gltf bake z:90: compared nothing", p.stdout)
            self.assertEqual(p.stdout.splitlines()[-1],
                             "gltf: 0 passed, 0 failed, 6 skipped (6 compared nothing)")

    def test_reference_root_binary(self):
        """A stand-in 'quatrot' doing root mode right passes the root cases."""
        if not os.path.isdir(os.path.join(CORPUS, "gltf")):
            self.skipTest("corpus not found")
        with tempfile.TemporaryDirectory() as d:
            fq = self.fake(d, f'exec "{sys.executable}" -B "{os.path.join(HERE, "fake_quatrot.py")}" "$@"')
            p = self.run_check(fq, "--corpus", CORPUS, "--only",
                               "box/glTF/|triangle-matrix/Triangle.gltf|interpolation-test|multiple-scenes",
                               "--modes", "root", "--no-bad", *([] if HAVE_VALIDATOR else ["--no-validator"]))
            self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
            last = p.stdout.splitlines()[-1]
            self.assertRegex(last, r"^gltf: [1-9]\d* passed, 0 failed")
            # the same stand-in in bake mode leaves the data where it was: fails
            p = self.run_check(fq, "--corpus", CORPUS, "--only", "box/glTF/Box.gltf",
                               "--modes", "bake", "--no-bad", "--no-validator")
            self.assertEqual(p.returncode, 1, p.stdout)
            self.assertRegex(p.stdout.splitlines()[-1], r"^gltf: 0 passed, [1-9]\d* failed")


if __name__ == "__main__":
    unittest.main()
