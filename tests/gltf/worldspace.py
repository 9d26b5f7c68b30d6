#!/usr/bin/env python3
"""Independent world-space check of a rotated glTF asset (numpy only).

usage: worldspace.py INPUT OUTPUT [-q W,X,Y,Z] [-p X,Y,Z] [--mode world|local]
                     [--no-anim] [--unused] [--max-report N]
       worldspace.py --read FILE...

INPUT and OUTPUT are .gltf or .glb files; their buffers and images are read
relative to each file's own folder (and never from outside it).  Nothing
here uses quatrot's code: the glTF JSON and GLB container are parsed here,
accessors are read here (byteStride, sparse, normalized integers,
KHR_mesh_quantization types, matrix column padding), EXT_meshopt_compression
ATTRIBUTES streams are decoded here (with their filters), and the scene is
evaluated here.

--mode world (default; quatrot's bake and root modes): for every scene, the
world-space positions, normals and tangents of every instance of every mesh
primitive (node mesh, EXT_mesh_gpu_instancing instances, skins, morph
targets), and the world frames of cameras and KHR_lights_punctual lights,
at the static pose (default morph weights) and, for each animation, at its
keyframe times and at 1/4, 1/2 and 3/4 of every interval between them (at
most 129 times per animation, evenly chosen), must satisfy

    output = R (input - pivot) + pivot          (positions, frames)
    output ~ R input                            (normals, tangents: directions)

R being the rotation of the unit quaternion q (w, x, y, z).  Instances are
paired per scene and per (mesh, primitive) by their transformed bounding
boxes (ties by traversal order), so new root nodes or carrier nodes in the
output do not matter, only what a viewer would show.
--unused rotated (bake mode): meshes that no node of any scene instances
must have their data rotated as well (R v, or R (v - p) + p); --unused same
(root mode): their data must be unchanged.

--mode local (quatrot's local mode): each mesh's own data is rotated in its
own frame: POSITION' = R (POSITION - p) + p, NORMAL' = R NORMAL, TANGENT'
xyz = R TANGENT xyz, morph deltas' = R deltas; nothing else is evaluated.

Tolerance for positions: 1e-5 of the scene's extent plus float32 noise;
quantized output data (integer accessors) adds half a quantization step of
the output type, carried into world space.  Normals and tangents: 1e-5 for
float data, two quantization steps (normalized units) for integer data.

KHR_draco_mesh_compression primitives are checked through their fallback
accessors where these have data; otherwise skipped with a visible note (and,
with --draco-bounds in bake mode and always in local mode, their POSITION
min/max are checked against the rotated input bounds).

--read: read each file, decode every accessor, and evaluate it against
itself with the identity (static pose, animations, unused meshes), to show
the reader copes with it.

Prints one line per asset ("ok ..." / "FAIL ..."), the first mismatches
indented under a failure, notes as "  note: ...".  Exit status 0 all ok,
1 a mismatch, 2 usage error, 3 a file could not be read.
"""

from __future__ import annotations

import argparse
import base64
import json
import math
import os
import re
import struct
import sys
import urllib.parse
from dataclasses import dataclass, field

import numpy as np

# --------------------------------------------------------------------------
# Container and JSON

GLB_MAGIC = b"glTF"
CHUNK_JSON = 0x4E4F534A
CHUNK_BIN = 0x004E4942


class ReadError(Exception):
    """The asset cannot be read (with a JSON pointer or byte offset)."""


class Skip(Exception):
    """Data that cannot be evaluated here (e.g. Draco without fallback)."""


def _pairs_keep_order(pairs):
    d = {}
    for k, v in pairs:
        d[k] = v            # last duplicate wins, as most parsers do
    return d


def parse_container(data: bytes):
    """(json object, BIN chunk bytes or None, 'glb' | 'gltf', json bytes)."""
    if data[:4] == GLB_MAGIC:
        if len(data) < 12:
            raise ReadError("GLB: header truncated (offset 0)")
        version, length = struct.unpack_from("<II", data, 4)
        if version != 2:
            raise ReadError(f"GLB: version {version} (offset 4)")
        if length > len(data) or length < 12:
            raise ReadError(f"GLB: length {length} but file has {len(data)} bytes (offset 8)")
        pos, jchunk, bchunk = 12, None, None
        while pos < length:
            if pos + 8 > length:
                raise ReadError(f"GLB: chunk header truncated (offset {pos})")
            clen, ctype = struct.unpack_from("<II", data, pos)
            if pos + 8 + clen > length:
                raise ReadError(f"GLB: chunk of {clen} bytes overruns the file (offset {pos})")
            body = data[pos + 8:pos + 8 + clen]
            if ctype == CHUNK_JSON and jchunk is None and pos == 12:
                jchunk = body
            elif ctype == CHUNK_BIN and bchunk is None and jchunk is not None:
                bchunk = body
            elif ctype in (CHUNK_JSON, CHUNK_BIN):
                raise ReadError(f"GLB: unexpected chunk (offset {pos})")
            pos += 8 + clen
        if jchunk is None:
            raise ReadError("GLB: no JSON chunk (offset 12)")
        return _loads(jchunk), bchunk, "glb", bytes(jchunk)
    return _loads(data), None, "gltf", bytes(data)


def _loads(raw: bytes):
    if raw[:3] == b"\xef\xbb\xbf":
        raise ReadError("JSON starts with a byte order mark (offset 0)")
    try:
        text = raw.decode("utf-8")
        obj = json.loads(text, object_pairs_hook=_pairs_keep_order)
    except (UnicodeDecodeError, ValueError) as e:
        raise ReadError(f"invalid JSON: {e}") from None
    if not isinstance(obj, dict):
        raise ReadError("JSON root is not an object (pointer \"\")")
    return obj


def read_json_file(path: str):
    """The glTF JSON of a .gltf or .glb file (key order kept)."""
    with open(path, "rb") as f:
        return parse_container(f.read())[0]


# --------------------------------------------------------------------------
# Accessors

COMPONENT = {5120: "<i1", 5121: "<u1", 5122: "<i2", 5123: "<u2",
             5125: "<u4", 5126: "<f4"}
NORM_DIV = {5120: 127.0, 5121: 255.0, 5122: 32767.0, 5123: 65535.0}
NCOMP = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4,
         "MAT2": 4, "MAT3": 9, "MAT4": 16}
MAT_ROWS = {"MAT2": 2, "MAT3": 3, "MAT4": 4}


def _get(lst, i, what):
    if not isinstance(i, int) or isinstance(i, bool) or i < 0 or i >= len(lst):
        raise ReadError(f"{what}: index {i!r} out of range")
    return lst[i]


class Asset:
    """A glTF asset read from a file: JSON, buffers, decoded accessors."""

    def __init__(self, path: str, data: bytes | None = None):
        self.path = path
        self.dir = os.path.dirname(os.path.abspath(path))
        if data is None:
            with open(path, "rb") as f:
                data = f.read()
        self.json, self.bin, self.kind, self.json_bytes = parse_container(data)
        self.notes: list[str] = []
        self._buffers: dict[int, bytes | None] = {}
        self._views: dict[int, tuple[bytes, int | None]] = {}
        self._acc: dict[int, np.ndarray] = {}
        self.meshopt_decoded = 0

    def arr(self, name):
        v = self.json.get(name, [])
        if not isinstance(v, list):
            raise ReadError(f"/{name} is not an array")
        return v

    # ---- buffers
    def resolve_uri(self, uri: str) -> str:
        """The file a relative URI names, confined to the asset's folder."""
        if re.match(r"^[A-Za-z][A-Za-z0-9+.-]*:", uri):
            raise ReadError(f"URI {uri!r} is not relative")
        rel = urllib.parse.unquote(uri)
        if os.path.isabs(rel):
            raise ReadError(f"URI {uri!r} is absolute")
        full = os.path.realpath(os.path.join(self.dir, rel))
        root = os.path.realpath(self.dir)
        if os.path.commonpath([full, root]) != root:
            raise ReadError(f"URI {uri!r} resolves outside the asset folder")
        return full

    def uri_bytes(self, uri: str, where: str) -> bytes:
        if uri.startswith("data:"):
            head, sep, payload = uri.partition(",")
            if not sep:
                raise ReadError(f"{where}: data URI without ','")
            if head.endswith(";base64"):
                try:
                    return base64.b64decode(payload, validate=True)
                except ValueError:
                    raise ReadError(f"{where}: bad base64 in data URI") from None
            return urllib.parse.unquote_to_bytes(payload)
        path = self.resolve_uri(uri)
        try:
            with open(path, "rb") as f:
                return f.read()
        except OSError as e:
            raise ReadError(f"{where}: cannot read {uri!r}: {e.strerror}") from None

    def buffer(self, i: int) -> bytes | None:
        """Bytes of buffer i, or None for a placeholder without data."""
        if i in self._buffers:
            return self._buffers[i]
        b = _get(self.arr("buffers"), i, "/buffers")
        where = f"/buffers/{i}"
        if "uri" in b:
            data = self.uri_bytes(b["uri"], where)
        elif self.kind == "glb" and i == 0 and self.bin is not None:
            data = self.bin
        else:
            data = None
        if data is not None and len(data) < b.get("byteLength", 0):
            raise ReadError(f"{where}: {len(data)} bytes, byteLength {b.get('byteLength')}")
        self._buffers[i] = data
        return data

    def view(self, i: int) -> tuple[bytes, int | None]:
        """Bytes of bufferView i (decoded if meshopt-compressed), byteStride."""
        if i in self._views:
            return self._views[i]
        bv = _get(self.arr("bufferViews"), i, "/bufferViews")
        where = f"/bufferViews/{i}"
        length = bv.get("byteLength", 0)
        off = bv.get("byteOffset", 0)
        stride = bv.get("byteStride")
        mo = bv.get("extensions", {}).get("EXT_meshopt_compression")
        plain = self.buffer(bv.get("buffer", -1))
        data = None
        if mo is not None:
            try:
                src = self.buffer(mo.get("buffer", -1))
                if src is None:
                    raise Skip(f"{where}: meshopt source buffer has no data")
                mo_off = mo.get("byteOffset", 0)
                blob = src[mo_off:mo_off + mo["byteLength"]]
                data = meshopt_decode(blob, mo["count"], mo["byteStride"],
                                      mo.get("mode", "ATTRIBUTES"),
                                      mo.get("filter", "NONE"))
                self.meshopt_decoded += 1
                if plain is not None and plain[off:off + length] != data[:length]:
                    self.notes.append(f"{where}: EXT_meshopt_compression data differs "
                                      "from the uncompressed fallback bytes")
            except Skip as e:
                if plain is None:
                    raise
                self.notes.append(f"{e}; using the fallback bytes")
                data = None
        if data is None:
            if plain is None:
                raise Skip(f"{where}: buffer {bv.get('buffer')} has no data")
            if off + length > len(plain):
                raise ReadError(f"{where}: range {off}+{length} beyond buffer of {len(plain)} bytes")
            data = plain[off:off + length]
        self._views[i] = (data, stride)
        return data, stride

    # ---- accessors
    def accessor_info(self, i: int):
        a = _get(self.arr("accessors"), i, "/accessors")
        ct = a.get("componentType")
        if ct not in COMPONENT:
            raise ReadError(f"/accessors/{i}/componentType: {ct!r}")
        t = a.get("type")
        if t not in NCOMP:
            raise ReadError(f"/accessors/{i}/type: {t!r}")
        return a, ct, t

    def raw(self, i: int) -> np.ndarray:
        """Stored values of accessor i, shape (count, ncomp), stored dtype."""
        if i in self._acc:
            return self._acc[i]
        a, ct, t = self.accessor_info(i)
        where = f"/accessors/{i}"
        dt = np.dtype(COMPONENT[ct])
        n = NCOMP[t]
        count = a.get("count", 0)
        if "bufferView" in a:
            data, stride = self.view(a["bufferView"])
            out = _read_elements(data, a.get("byteOffset", 0), stride, count, dt, t, where)
        else:
            out = np.zeros((count, n), dtype=dt)
        sp = a.get("sparse")
        if sp is not None:
            out = out.copy()
            sc = sp["count"]
            ind, val = sp["indices"], sp["values"]
            ict = ind.get("componentType")
            if ict not in (5121, 5123, 5125):
                raise ReadError(f"{where}/sparse/indices/componentType: {ict!r}")
            idata, _ = self.view(ind["bufferView"])
            idx = _read_elements(idata, ind.get("byteOffset", 0), None, sc,
                                 np.dtype(COMPONENT[ict]), "SCALAR",
                                 where + "/sparse/indices")[:, 0].astype(np.int64)
            vdata, _ = self.view(val["bufferView"])
            vals = _read_elements(vdata, val.get("byteOffset", 0), None, sc, dt, t,
                                  where + "/sparse/values")
            if sc and (idx.min() < 0 or idx.max() >= count):
                raise ReadError(f"{where}/sparse/indices: index out of range")
            out[idx] = vals
        self._acc[i] = out
        return out

    def floats(self, i: int) -> np.ndarray:
        """Values of accessor i as float64 (normalized integers mapped)."""
        a, ct, _ = self.accessor_info(i)
        r = self.raw(i)
        if ct == 5126:
            return r.astype(np.float64)
        if a.get("normalized", False):
            return np.maximum(r.astype(np.float64) / NORM_DIV[ct], -1.0)
        return r.astype(np.float64)

    def step(self, i: int) -> float:
        """Quantization step of accessor i in its own units (0 for float)."""
        a, ct, _ = self.accessor_info(i)
        if ct == 5126:
            return 0.0
        return 1.0 / NORM_DIV[ct] if a.get("normalized", False) else 1.0

    def has_data(self, i: int) -> bool:
        a = _get(self.arr("accessors"), i, "/accessors")
        return "bufferView" in a or "sparse" in a


def _read_elements(data, offset, stride, count, dt, typ, where):
    n = NCOMP[typ]
    csize = dt.itemsize
    if typ in MAT_ROWS:
        rows = MAT_ROWS[typ]
        colstride = (rows * csize + 3) & ~3
        cols = n // rows
    else:
        rows, cols, colstride = n, 1, n * csize
    elem = cols * colstride if typ in MAT_ROWS else n * csize
    stride = stride or elem
    if count == 0:
        return np.zeros((0, n), dtype=dt)
    end = offset + stride * (count - 1) + elem
    if offset < 0 or end > len(data):
        raise ReadError(f"{where}: needs bytes {offset}..{end} of a {len(data)}-byte view")
    arr = np.ndarray(shape=(count, cols, rows), dtype=dt, buffer=data, offset=offset,
                     strides=(stride, colstride, csize))
    return arr.reshape(count, n).copy()


# --------------------------------------------------------------------------
# EXT_meshopt_compression (ATTRIBUTES mode, bitstream version 0, filters)

def _unzigzag8(v: np.ndarray) -> np.ndarray:
    v = v.astype(np.int32)
    return np.where(v & 1, ~(v >> 1), v >> 1).astype(np.int32)


def meshopt_decode(blob: bytes, count: int, stride: int, mode: str, filt: str) -> bytes:
    if mode != "ATTRIBUTES":
        raise Skip(f"meshopt mode {mode} not decoded here (only vertex data is read)")
    if not blob or blob[0] != 0xA0:
        raise Skip(f"meshopt attribute stream header 0x{blob[0] if blob else 0:02x} "
                   "not decoded here (only version 0)")
    tail = max(stride, 32)
    if len(blob) < 1 + tail:
        raise ReadError("meshopt stream shorter than its tail")
    # the baseline element is the last byteStride bytes (padding comes first)
    last = np.frombuffer(blob[len(blob) - stride:], dtype=np.uint8).astype(np.int32)
    out = np.zeros((count, stride), dtype=np.uint8)
    pos = 1
    end = len(blob) - tail
    max_block = min((8192 // stride) & ~15, 256)
    done = 0
    while done < count:
        n = min(count - done, max_block)
        groups = (n + 15) // 16
        for k in range(stride):
            hdr_len = (groups + 3) // 4
            if pos + hdr_len > end:
                raise ReadError("meshopt stream truncated")
            hdr = blob[pos:pos + hdr_len]
            pos += hdr_len
            deltas = np.zeros(groups * 16, dtype=np.uint8)
            for g in range(groups):
                bits = (hdr[g // 4] >> ((g % 4) * 2)) & 3
                if bits == 0:
                    continue
                if bits == 3:
                    deltas[g * 16:g * 16 + 16] = np.frombuffer(blob[pos:pos + 16], dtype=np.uint8)
                    pos += 16
                    continue
                width = 2 if bits == 1 else 4
                nbytes = 16 * width // 8
                packed = blob[pos:pos + nbytes]
                pos += nbytes
                per = 8 // width
                sentinel = (1 << width) - 1
                for j in range(16):
                    byte = packed[j // per]
                    shift = 8 - width * (j % per + 1)
                    v = (byte >> shift) & sentinel
                    if v == sentinel:
                        v = blob[pos]
                        pos += 1
                    deltas[g * 16 + j] = v
                if pos > end:
                    raise ReadError("meshopt stream truncated")
            d = _unzigzag8(deltas[:n])
            vals = (last[k] + np.cumsum(d)) & 0xFF
            out[done:done + n, k] = vals
            last[k] = vals[-1]
        done += n
    raw = out.tobytes()
    if filt in (None, "NONE"):
        return raw
    return _meshopt_filter(raw, count, stride, filt)


def _meshopt_filter(raw, count, stride, filt):
    if filt == "OCTAHEDRAL":
        dt = {4: np.int8, 8: np.int16}[stride]
        v = np.frombuffer(raw, dtype=np.dtype(dt).newbyteorder("<")).reshape(count, 4).astype(np.float32)
        one = v[:, 2]
        one = np.where(one == 0, 1, one)
        x, y = v[:, 0] / one, v[:, 1] / one
        z = 1.0 - np.abs(x) - np.abs(y)
        t = np.minimum(z, 0.0)
        x = x - np.copysign(t, x)
        y = y - np.copysign(t, y)
        ln = np.sqrt(x * x + y * y + z * z)
        ln = np.where(ln == 0, 1, ln)
        mx = 127.0 if stride == 4 else 32767.0
        o = np.empty((count, 4), dtype=dt)
        o[:, 0] = np.round(x / ln * mx)
        o[:, 1] = np.round(y / ln * mx)
        o[:, 2] = np.round(z / ln * mx)
        o[:, 3] = v[:, 3]
        return o.astype(np.dtype(dt).newbyteorder("<")).tobytes()
    if filt == "QUATERNION":
        v = np.frombuffer(raw, dtype="<i2").reshape(count, 4).astype(np.int32)
        one = (v[:, 3] | 3).astype(np.float32)
        rng = np.float32(1.0 / math.sqrt(2.0))
        x, y, z = (v[:, c] / one * rng for c in range(3))
        w = np.sqrt(np.maximum(0.0, 1.0 - x * x - y * y - z * z))
        mc = v[:, 3] & 3
        o = np.empty((count, 4), dtype=np.int16)
        rows = np.arange(count)
        o[rows, (mc + 1) % 4] = np.round(x * 32767.0)
        o[rows, (mc + 2) % 4] = np.round(y * 32767.0)
        o[rows, (mc + 3) % 4] = np.round(z * 32767.0)
        o[rows, mc % 4] = np.round(w * 32767.0)
        return o.astype("<i2").tobytes()
    if filt == "EXPONENTIAL":
        v = np.frombuffer(raw, dtype="<i4")
        e = v >> 24
        m = (v << 8) >> 8
        return (np.ldexp(m.astype(np.float64), e).astype("<f4")).tobytes()
    raise Skip(f"meshopt filter {filt} unknown")


# --------------------------------------------------------------------------
# Transforms

def quat_matrix(q_xyzw) -> np.ndarray:
    """3x3 rotation of a (normalized) glTF quaternion [x, y, z, w]."""
    x, y, z, w = (float(c) for c in q_xyzw)
    n = math.sqrt(x * x + y * y + z * z + w * w)
    if n == 0:
        return np.eye(3)
    x, y, z, w = x / n, y / n, z / n, w / n
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def quat_axis_angle(axis, degrees):
    """(w, x, y, z) of a turn by degrees about axis."""
    u = np.asarray(axis, dtype=float)
    u = u / np.linalg.norm(u)
    h = math.radians(degrees) / 2
    return np.concatenate([[math.cos(h)], math.sin(h) * u])


def qmul(a, b):
    """The Hamilton product of two (w, x, y, z) quaternions."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return np.array([aw * bw - ax * bx - ay * by - az * bz,
                     aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw])


def rotation_matrix_wxyz(q) -> np.ndarray:
    w, x, y, z = q
    return quat_matrix([x, y, z, w])


def trs(t, r, s) -> np.ndarray:
    m = np.eye(4)
    m[:3, :3] = quat_matrix(r) * np.asarray(s, dtype=np.float64)[None, :]
    m[:3, 3] = t
    return m


def node_local(node: dict, over: dict | None) -> np.ndarray:
    if "matrix" in node and not over:
        m = np.array(node["matrix"], dtype=np.float64)
        if m.shape != (16,):
            raise ReadError("node matrix is not 16 numbers")
        return m.reshape(4, 4).T
    over = over or {}
    t = over.get("translation", node.get("translation", [0, 0, 0]))
    r = over.get("rotation", node.get("rotation", [0, 0, 0, 1]))
    s = over.get("scale", node.get("scale", [1, 1, 1]))
    return trs(t, r, s)


def slerp(a, b, s):
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    d = float(np.dot(a, b))
    if d < 0:
        b, d = -b, -d
    if d > 0.9995:
        r = a + s * (b - a)
        return r / np.linalg.norm(r)
    th0 = math.acos(min(d, 1.0))
    th = th0 * s
    st0 = math.sin(th0)
    return a * (math.sin(th0 - th) / st0) + b * (math.sin(th) / st0)


def sample_sampler(times, vals, interp, t, rot):
    """Value of a sampler at time t (glTF 2.0 interpolation rules)."""
    n = len(times)
    if interp == "CUBICSPLINE":
        v3 = vals.reshape(n, 3, -1)
        ain, v, bout = v3[:, 0], v3[:, 1], v3[:, 2]
    else:
        v = vals.reshape(n, -1)
    if t <= times[0]:
        return v[0].copy()
    if t >= times[-1]:
        return v[-1].copy()
    k = int(np.searchsorted(times, t, side="right")) - 1
    k = min(max(k, 0), n - 2)
    t0, t1 = float(times[k]), float(times[k + 1])
    if t1 <= t0:
        return v[k + 1].copy()
    s = (t - t0) / (t1 - t0)
    if interp == "STEP":
        return v[k].copy()
    if interp == "CUBICSPLINE":
        td = t1 - t0
        s2, s3 = s * s, s * s * s
        r = ((2 * s3 - 3 * s2 + 1) * v[k] + (s3 - 2 * s2 + s) * td * bout[k]
             + (-2 * s3 + 3 * s2) * v[k + 1] + (s3 - s2) * td * ain[k + 1])
        if rot:
            nr = np.linalg.norm(r)
            r = r / nr if nr else r
        return r
    if rot:
        return slerp(v[k], v[k + 1], s)
    return v[k] + s * (v[k + 1] - v[k])


# --------------------------------------------------------------------------
# Scene evaluation

@dataclass
class Item:
    """One primitive instance (or camera / light) in world space."""
    key: tuple              # ("prim", mesh, prim) / ("camera", i) / ("light", i)
    label: str              # where it came from, for messages
    order: int              # traversal order among items of the same key
    pos: np.ndarray | None = None       # (N, 3) world positions
    nrm: np.ndarray | None = None       # (N, 3) world normals (unnormalized)
    tan: np.ndarray | None = None       # (N, 3) world tangents
    pos_tol: float = 0.0                # extra absolute position tolerance
    dir_tol: np.ndarray | float = 0.0   # extra direction tolerance (normalized units)
    frame: np.ndarray | None = None     # 4x4 world matrix (cameras, lights)
    valid: np.ndarray | None = None     # vertices with a defined position
    data_scale: float = 0.0


def sigma_max(m3: np.ndarray) -> float:
    return float(np.linalg.norm(m3, 2)) if m3.size else 0.0


class Evaluator:
    def __init__(self, asset: Asset):
        self.a = asset
        self.j = asset.json
        self.nodes = asset.arr("nodes")
        self.meshes = asset.arr("meshes")
        self.skins = asset.arr("skins")
        self.skipped: set[str] = set()
        # global parent map (for joints not reached from a scene)
        self.parent: dict[int, int] = {}
        for i, n in enumerate(self.nodes):
            for c in n.get("children", []):
                _get(self.nodes, c, f"/nodes/{i}/children")
                self.parent.setdefault(c, i)

    def scenes(self):
        sc = self.a.arr("scenes")
        return sc

    def global_world(self, n, pose, cache):
        if n in cache:
            return cache[n]
        chain = []
        cur = n
        seen = set()
        while cur is not None and cur not in cache:
            if cur in seen:
                raise ReadError(f"/nodes/{n}: cycle in the node graph")
            seen.add(cur)
            chain.append(cur)
            cur = self.parent.get(cur)
        base = cache[cur] if cur is not None else np.eye(4)
        for c in reversed(chain):
            base = base @ node_local(self.nodes[c], pose.get(c))
            cache[c] = base
        return cache[n]

    def evaluate(self, pose: dict | None = None) -> list[list[Item]]:
        """Items of every scene, for a pose {node: {path: value}}."""
        pose = pose or {}
        result = []
        for si, scene in enumerate(self.scenes()):
            world: dict[int, np.ndarray] = {}
            order: list[tuple[int, tuple]] = []
            stack = [(r, np.eye(4), (), f"/scenes/{si}/nodes") for r in reversed(scene.get("nodes", []))]
            while stack:
                n, pw, path, where = stack.pop()
                node = _get(self.nodes, n, where)
                if n in path:
                    raise ReadError(f"/nodes/{n}: cycle in the node graph")
                w = pw @ node_local(node, pose.get(n))
                if n in world:
                    self.a.notes.append(f"scene {si}: node {n} reached twice")
                world[n] = w
                order.append((n, path + (n,)))
                for c in reversed(node.get("children", [])):
                    stack.append((c, w, path + (n,), f"/nodes/{n}/children"))
            gcache: dict[int, np.ndarray] = {}
            items: list[Item] = []
            counts: dict[tuple, int] = {}

            def add(item):
                item.order = counts.get(item.key, 0)
                counts[item.key] = item.order + 1
                items.append(item)

            for n, path in order:
                node = self.nodes[n]
                w = world[n]
                label = f"scene {si} node {n}"
                if "camera" in node:
                    add(Item(("camera", node["camera"]), label, 0, frame=w))
                light = node.get("extensions", {}).get("KHR_lights_punctual", {}).get("light")
                if light is not None:
                    add(Item(("light", light), label, 0, frame=w))
                if "mesh" not in node:
                    continue
                mi = node["mesh"]
                mesh = _get(self.meshes, mi, f"/nodes/{n}/mesh")
                inst = [np.eye(4)]
                gi = node.get("extensions", {}).get("EXT_mesh_gpu_instancing")
                if gi:
                    inst = self.instance_matrices(gi, n)
                weights = pose.get(n, {}).get("weights")
                if weights is None:
                    weights = node.get("weights", mesh.get("weights"))
                joints = None
                if "skin" in node:
                    skin = _get(self.skins, node["skin"], f"/nodes/{n}/skin")
                    joints = self.joint_matrices(skin, node["skin"], world, pose, gcache)
                for k, im in enumerate(inst):
                    for pi, prim in enumerate(mesh.get("primitives", [])):
                        lab = f"{label} mesh {mi} prim {pi}" + (f" instance {k}" if gi else "")
                        try:
                            it = self.primitive(prim, mi, pi, w @ im, weights, joints, lab)
                        except Skip as e:
                            self.skipped.add(f"mesh {mi} prim {pi}: {e}")
                            continue
                        add(it)
            result.append(items)
        return result

    def instance_matrices(self, gi, n):
        attrs = gi.get("attributes", {})
        cnt = None
        cols = {}
        for name in ("TRANSLATION", "ROTATION", "SCALE"):
            if name in attrs:
                cols[name] = self.a.floats(attrs[name])
                cnt = len(cols[name])
        if cnt is None:
            return [np.eye(4)]
        out = []
        for k in range(cnt):
            t = cols["TRANSLATION"][k] if "TRANSLATION" in cols else [0, 0, 0]
            r = cols["ROTATION"][k] if "ROTATION" in cols else [0, 0, 0, 1]
            s = cols["SCALE"][k] if "SCALE" in cols else [1, 1, 1]
            out.append(trs(t, r, s))
        return out

    def joint_matrices(self, skin, si, world, pose, gcache):
        js = skin.get("joints", [])
        if "inverseBindMatrices" in skin:
            ibm = self.a.floats(skin["inverseBindMatrices"])
            if len(ibm) < len(js):
                raise ReadError(f"/skins/{si}/inverseBindMatrices: too few matrices")
            ibm = ibm[:, :16].reshape(-1, 4, 4).transpose(0, 2, 1)
        else:
            ibm = np.broadcast_to(np.eye(4), (len(js), 4, 4))
        out = np.empty((len(js), 4, 4))
        for k, jn in enumerate(js):
            _get(self.nodes, jn, f"/skins/{si}/joints/{k}")
            wj = world.get(jn)
            if wj is None:
                wj = self.global_world(jn, pose, gcache)
            out[k] = wj @ ibm[k]
        return out

    def attr(self, prim, name, mi, pi):
        acc = prim.get("attributes", {}).get(name)
        if acc is None:
            return None
        if not self.a.has_data(acc):
            if "KHR_draco_mesh_compression" in prim.get("extensions", {}):
                raise Skip("KHR_draco_mesh_compression without fallback data (not decoded here)")
        return acc

    def primitive(self, prim, mi, pi, w, weights, joints, label) -> Item:
        a = self.a
        pacc = self.attr(prim, "POSITION", mi, pi)
        if pacc is None:
            raise Skip("no POSITION")
        pos = a.floats(pacc)[:, :3].copy()
        steps = 0.5 * math.sqrt(3) * a.step(pacc)
        nacc = self.attr(prim, "NORMAL", mi, pi)
        tacc = self.attr(prim, "TANGENT", mi, pi)
        nrm = a.floats(nacc)[:, :3].copy() if nacc is not None else None
        tan = a.floats(tacc)[:, :3].copy() if tacc is not None else None
        nstep = a.step(nacc) if nacc is not None else 0.0
        tstep = a.step(tacc) if tacc is not None else 0.0
        targets = prim.get("targets", [])
        if targets:
            wts = list(weights) if weights is not None else [0.0] * len(targets)
            for ti, tg in enumerate(targets):
                wt = float(wts[ti]) if ti < len(wts) else 0.0
                if wt == 0.0:
                    continue
                if "POSITION" in tg:
                    pos += wt * a.floats(tg["POSITION"])[:, :3]
                    steps += abs(wt) * 0.5 * math.sqrt(3) * a.step(tg["POSITION"])
                if nrm is not None and "NORMAL" in tg:
                    nrm += wt * a.floats(tg["NORMAL"])[:, :3]
                    nstep += abs(wt) * a.step(tg["NORMAL"])
                if tan is not None and "TANGENT" in tg:
                    tan += wt * a.floats(tg["TANGENT"])[:, :3]
                    tstep += abs(wt) * a.step(tg["TANGENT"])
        data_scale = float(np.abs(pos).max()) if len(pos) else 0.0
        valid = None
        if joints is not None and "JOINTS_0" in prim.get("attributes", {}):
            blend = np.zeros((len(pos), 4, 4))
            s = 0
            while f"JOINTS_{s}" in prim["attributes"] and f"WEIGHTS_{s}" in prim["attributes"]:
                jidx = a.raw(prim["attributes"][f"JOINTS_{s}"]).astype(np.int64)
                jw = a.floats(prim["attributes"][f"WEIGHTS_{s}"])
                if jidx.size and (jidx.min() < 0 or jidx.max() >= len(joints)):
                    raise ReadError(f"{label}: JOINTS_{s} index beyond the skin's joints")
                for c in range(jidx.shape[1]):
                    blend += jw[:, c, None, None] * joints[jidx[:, c]]
                s += 1
            h = np.einsum("nij,nj->ni", blend, np.concatenate([pos, np.ones((len(pos), 1))], axis=1))
            hw = h[:, 3]
            valid = np.abs(hw) > 1e-6
            safe = np.where(valid, hw, 1.0)
            wpos = h[:, :3] / safe[:, None]
            lin = blend[:, :3, :3]
            sig = max((sigma_max(j[:3, :3]) for j in joints), default=1.0)
            cond = max((np.linalg.cond(j[:3, :3]) for j in joints), default=1.0)
            wn = wt_ = None
            det = np.linalg.det(lin)
            valid &= np.abs(det) > 1e-12
            lin_safe = np.where(valid[:, None, None], lin, np.eye(3))
            if nrm is not None:
                inv_t = np.linalg.inv(lin_safe).transpose(0, 2, 1)
                wn = np.einsum("nij,nj->ni", inv_t, nrm)
            if tan is not None:
                wt_ = np.einsum("nij,nj->ni", lin_safe, tan)
        else:
            m3 = w[:3, :3]
            wpos = pos @ m3.T + w[:3, 3]
            sig = sigma_max(m3)
            cond = float(np.linalg.cond(m3)) if np.linalg.matrix_rank(m3) == 3 else math.inf
            wn = wt_ = None
            if nrm is not None and math.isfinite(cond):
                wn = nrm @ np.linalg.inv(m3)
            if tan is not None:
                wt_ = tan @ m3.T
        dir_tol = 0.0
        for vec, st in ((nrm, nstep), (tan, tstep)):
            if vec is not None and st:
                ln = np.linalg.norm(vec, axis=1)
                dir_tol = np.maximum(dir_tol, 2 * math.sqrt(3) * 2 * st * cond / np.maximum(ln, 1e-12))
        return Item(("prim", mi, pi), label, 0, pos=wpos, nrm=wn, tan=wt_,
                    pos_tol=steps * sig, dir_tol=dir_tol, valid=valid,
                    data_scale=data_scale * sig)

    # ---- animations
    def animation_times(self, ai: int, cap: int = 129) -> list[float]:
        an = _get(self.a.arr("animations"), ai, "/animations")
        ts = set()
        for s in an.get("samplers", []):
            ts.update(float(x) for x in self.a.floats(s["input"])[:, 0])
        ts = sorted(ts)
        # midpoints alone are not enough: the same error on a CUBICSPLINE
        # segment's in- and out-tangents cancels exactly at s = 1/2
        mids = [ts[i] + f * (ts[i + 1] - ts[i]) for i in range(len(ts) - 1)
                for f in (0.25, 0.5, 0.75)]
        allt = sorted(set(ts) | set(mids))
        if len(allt) > cap:
            idx = np.unique(np.linspace(0, len(allt) - 1, cap).round().astype(int))
            allt = [allt[i] for i in idx]
        return allt

    def pose_at(self, ai: int, t: float) -> dict:
        an = _get(self.a.arr("animations"), ai, "/animations")
        samplers = an.get("samplers", [])
        pose: dict[int, dict] = {}
        for ci, ch in enumerate(an.get("channels", [])):
            tgt = ch.get("target", {})
            node, path = tgt.get("node"), tgt.get("path")
            if path == "pointer":
                ptr = tgt.get("extensions", {}).get("KHR_animation_pointer", {}).get("pointer", "")
                m = re.match(r"^/nodes/(\d+)/(translation|rotation|scale|weights)$", ptr)
                if not m:
                    self.skipped.add(f"animation {ai} channel {ci}: pointer {ptr} not evaluated")
                    continue
                node, path = int(m.group(1)), m.group(2)
            if node is None or path not in ("translation", "rotation", "scale", "weights"):
                continue
            smp = _get(samplers, ch.get("sampler"), f"/animations/{ai}/channels/{ci}/sampler")
            times = self.a.floats(smp["input"])[:, 0]
            vals = self.a.floats(smp["output"])
            interp = smp.get("interpolation", "LINEAR")
            v = sample_sampler(times, vals, interp, t, path == "rotation")
            pose.setdefault(node, {})[path] = [float(x) for x in np.ravel(v)]
        return pose


# --------------------------------------------------------------------------
# Comparison

EPS32 = 2.0 ** -24


@dataclass
class Result:
    name: str
    failures: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    compared: int = 0       # item comparisons
    poses: int = 0
    max_err: float = 0.0    # worst position error / tolerance ratio
    error: str | None = None

    @property
    def ok(self):
        return self.error is None and not self.failures

    def fail(self, msg):
        self.failures.append(msg)


def _bbox(p, valid):
    if p is None or len(p) == 0:
        return np.zeros(6)
    q = p[valid] if valid is not None and valid.any() else p
    return np.concatenate([q.min(axis=0), q.max(axis=0)])


def scene_extent(items: list[Item]) -> float:
    pts = [it.pos[it.valid] if it.valid is not None else it.pos
           for it in items if it.pos is not None and len(it.pos)]
    pts += [it.frame[None, :3, 3] for it in items if it.frame is not None]
    if not pts:
        return 0.0
    allp = np.concatenate(pts)
    return float(np.linalg.norm(allp.max(axis=0) - allp.min(axis=0)))


def _dir_err(a, b):
    """|a/|a| - b/|b||, rows where both are non-degenerate (else 0)."""
    la = np.linalg.norm(a, axis=1)
    lb = np.linalg.norm(b, axis=1)
    ok = (la > 1e-12) & (lb > 1e-12)
    err = np.zeros(len(a))
    err[ok] = np.linalg.norm(a[ok] / la[ok, None] - b[ok] / lb[ok, None], axis=1)
    return err, ok


def compare_items(res: Result, where: str, ins: list[list[Item]], outs: list[list[Item]],
                  R: np.ndarray, pivot: np.ndarray, extents: list[float], max_report: int):
    A = np.eye(4)
    A[:3, :3] = R
    A[:3, 3] = pivot - R @ pivot
    if len(ins) != len(outs):
        res.fail(f"{where}: {len(ins)} scenes in the input, {len(outs)} in the output")
        return
    for si, (ii, oo) in enumerate(zip(ins, outs)):
        ext = max(extents[si], scene_extent(ii))
        groups_in: dict[tuple, list[Item]] = {}
        groups_out: dict[tuple, list[Item]] = {}
        for it in ii:
            groups_in.setdefault(it.key, []).append(it)
        for it in oo:
            groups_out.setdefault(it.key, []).append(it)
        for key in sorted(set(groups_in) | set(groups_out), key=str):
            gi, go = groups_in.get(key, []), groups_out.get(key, [])
            kname = " ".join(str(k) for k in key)
            if len(gi) != len(go):
                res.fail(f"{where} scene {si} {kname}: {len(gi)} instances in the input, "
                         f"{len(go)} in the output")
                continue
            # expected world data of each input item
            exp = []
            for it in gi:
                if it.frame is not None:
                    exp.append(A @ it.frame)
                else:
                    exp.append(it.pos @ R.T + A[:3, 3])
            # pair by bounding boxes, ties by traversal order
            cost = []
            for x, e in enumerate(exp):
                for y, ot in enumerate(go):
                    if gi[x].frame is not None:
                        c = float(np.abs(e[:3, 3] - ot.frame[:3, 3]).max())
                    elif e.shape != ot.pos.shape:
                        c = math.inf
                    else:
                        c = float(np.abs(_bbox(e, gi[x].valid) - _bbox(ot.pos, ot.valid)).max())
                    cost.append((c, abs(x - y), x, y))
            cost.sort()
            used_x, used_y, pairs = set(), set(), []
            for c, _, x, y in cost:
                if x in used_x or y in used_y:
                    continue
                used_x.add(x)
                used_y.add(y)
                pairs.append((x, y))
            for x, y in sorted(pairs):
                res.compared += 1
                _compare_pair(res, where, gi[x], go[y], exp[x], R, ext, max_report)


def _compare_pair(res, where, it, ot, e, R, ext, max_report):
    def report(msg):
        if len(res.failures) < max_report:
            res.fail(msg)
        else:
            res.failures.append(None)       # counted, not shown

    pair = it.label + (f" (output: {ot.label})" if ot.label != it.label else "")
    if it.frame is not None:
        tol_t = 1e-5 * ext + 8 * EPS32 * float(np.abs(e[:3, 3]).max()) + 1e-12
        lin_scale = max(sigma_max(e[:3, :3]), 1e-300)
        dt = float(np.abs(e[:3, 3] - ot.frame[:3, 3]).max())
        dl = float(np.abs(e[:3, :3] - ot.frame[:3, :3]).max()) / lin_scale
        res.max_err = max(res.max_err, dt / tol_t)
        if dt > tol_t or dl > 1e-5:
            report(f"{where} {pair}: world frame differs from R·input "
                   f"(translation by {dt:.3g}, tol {tol_t:.3g}; rotation part by {dl:.3g})")
        return
    if e.shape != ot.pos.shape:
        report(f"{where} {pair}: {len(e)} vertices in the input, {len(ot.pos)} in the output")
        return
    valid = np.ones(len(e), dtype=bool)
    if it.valid is not None:
        valid &= it.valid
    if ot.valid is not None:
        valid &= ot.valid
    noise = 8 * EPS32 * (float(np.abs(e).max(initial=0.0)) + max(it.data_scale, ot.data_scale))
    tol = 1e-5 * ext + noise + ot.pos_tol + 1e-12
    err = np.abs(e - ot.pos).max(axis=1)
    err[~valid] = 0
    worst = float(err.max(initial=0.0))
    res.max_err = max(res.max_err, worst / tol)
    bad = np.nonzero(err > tol)[0]
    if len(bad):
        v = bad[0]
        report(f"{where} {pair}: {len(bad)} of {len(e)} positions differ "
               f"from R·(p - pivot) + pivot by up to {worst:.6g} (tol {tol:.3g}); "
               f"vertex {v}: expected {_fmt(e[v])}, got {_fmt(ot.pos[v])}")
    for name, a, b in (("normal", it.nrm, ot.nrm), ("tangent", it.tan, ot.tan)):
        if a is None and b is None:
            continue
        if (a is None) != (b is None):
            report(f"{where} {it.label}: {name}s present in only one of input and output")
            continue
        ea = a @ R.T
        derr, ok = _dir_err(ea, b)
        ok &= valid
        dtol = 1e-5 + np.broadcast_to(np.asarray(it.dir_tol, dtype=float) +
                                      np.asarray(ot.dir_tol, dtype=float), derr.shape)
        badn = np.nonzero(ok & (derr > dtol))[0]
        if len(badn):
            v = badn[0]
            report(f"{where} {pair}: {len(badn)} of {len(a)} {name}s are not R·n "
                   f"(direction off by up to {float(derr[ok].max()):.3g}, tol {float(dtol[v]):.3g}); "
                   f"vertex {v}: expected {_fmt(ea[v] / np.linalg.norm(ea[v]))}, "
                   f"got {_fmt(b[v] / max(np.linalg.norm(b[v]), 1e-300))}")


def _fmt(v):
    return "(" + ", ".join(f"{x:.6g}" for x in v) + ")"


_CACHE: dict = {}


def _input_cache(asset: Asset) -> dict:
    """Evaluations of an input file, reused across the cases of one asset
    (keyed by the file's path, size and modification time)."""
    try:
        st = os.stat(asset.path)
    except OSError:
        return {}
    key = (os.path.abspath(asset.path), st.st_size, st.st_mtime_ns)
    if key not in _CACHE:
        if len(_CACHE) > 4:
            _CACHE.clear()
        _CACHE[key] = {}
    return _CACHE[key]


def compare_world(inp: Asset, out: Asset, q, pivot, anim=True, unused=None,
                  max_report=5, name=None, draco_bounds=False) -> Result:
    """The world-space check of OUTPUT against INPUT (bake and root modes).

    unused: None (meshes no scene instances are not checked), "rotated"
    (bake: their data is R v or R (v - p) + p) or "same" (root: unchanged).
    draco_bounds (bake): Draco primitives without fallback data checked by
    their POSITION bounds (see check_draco_bounds).
    """
    res = Result(name or f"{inp.path} -> {out.path}")
    R = rotation_matrix_wxyz(q)
    pivot = np.asarray(pivot, dtype=np.float64)
    try:
        ei, eo = Evaluator(inp), Evaluator(out)
        cached = _input_cache(inp)
        si = cached.get("static")
        if si is None:
            si = cached["static"] = ei.evaluate()
        so = eo.evaluate()
        extents = [scene_extent(s) for s in si]
        res.poses += 1
        compare_items(res, "static pose", si, so, R, pivot, extents, max_report)
        if anim:
            na, nb = len(inp.arr("animations")), len(out.arr("animations"))
            if na != nb:
                res.fail(f"{na} animations in the input, {nb} in the output")
            for ai in range(min(na, nb)):
                for t in ei.animation_times(ai):
                    key = ("pose", ai, t)
                    if key not in cached:
                        cached[key] = ei.evaluate(ei.pose_at(ai, t))
                    po = eo.pose_at(ai, t)
                    res.poses += 1
                    compare_items(res, f"animation {ai} t={t:.6g}", cached[key],
                                  eo.evaluate(po), R, pivot, extents, max_report)
        ei.skipped |= cached.setdefault("skipped", set())
        cached["skipped"] |= ei.skipped
        if unused:
            _compare_unused(res, inp, out, R, pivot, unused, max_report)
        if draco_bounds:
            check_draco_bounds(res, inp, out, R, pivot, False)
            check_draco_points(res, inp, out, R, pivot, False)
        res.notes += _skip_notes("input", ei.skipped)
        res.notes += _skip_notes("output", eo.skipped - ei.skipped)
        res.notes += ["input: " + n for n in dict.fromkeys(inp.notes)]
        res.notes += ["output: " + n for n in dict.fromkeys(out.notes)]
    except (ReadError, Skip, KeyError, TypeError, ValueError, IndexError) as e:
        res.error = f"{type(e).__name__}: {e}"
    return res


def _skip_notes(side, skipped):
    """One note per reason: 'input: skipped 3 primitives (...): reason'."""
    by: dict[str, list[str]] = {}
    for s in skipped:
        what, _, why = s.partition(": ")
        by.setdefault(why, []).append(what)
    out = []
    for why, whats in sorted(by.items()):
        whats.sort(key=lambda w: [int(x) if x.isdigit() else x for x in w.split()])
        shown = ", ".join(whats[:4]) + (f", ... ({len(whats)} in all)" if len(whats) > 4 else "")
        out.append(f"{side}: skipped {shown}: {why}")
    return out


def _mesh_data_compare(res, label, inp, out, mi, R, pivot, point_pivot_ok, max_report):
    """Local-mode style comparison of one mesh's accessor data."""
    mesh_i = inp.arr("meshes")[mi]
    mesh_o = _get(out.arr("meshes"), mi, "/meshes")
    if len(mesh_i.get("primitives", [])) != len(mesh_o.get("primitives", [])):
        res.fail(f"{label}: primitive counts differ")
        return
    for pi, (pa, pb) in enumerate(zip(mesh_i["primitives"], mesh_o["primitives"])):
        tag = f"{label} prim {pi}"
        if "KHR_draco_mesh_compression" in pa.get("extensions", {}):
            acc = pa.get("attributes", {}).get("POSITION")
            if acc is None or not inp.has_data(acc):
                res.notes.append(f"skipped {tag}: KHR_draco_mesh_compression without fallback data")
                continue
        sets = [(pa.get("attributes", {}), pb.get("attributes", {}), "", True)]
        for ti, (ta, tb) in enumerate(zip(pa.get("targets", []), pb.get("targets", []))):
            sets.append((ta, tb, f" target {ti}", False))
        if len(pa.get("targets", [])) != len(pb.get("targets", [])):
            res.fail(f"{tag}: morph target counts differ")
        ext = None
        for aa, bb, ttag, base in sets:
            for name in ("POSITION", "NORMAL", "TANGENT"):
                if name not in aa:
                    continue
                if name not in bb:
                    res.fail(f"{tag}{ttag}: {name} missing in the output")
                    continue
                try:
                    x = inp.floats(aa[name])[:, :3]
                    y = out.floats(bb[name])[:, :3]
                except Skip as e:
                    res.notes.append(f"skipped {tag}{ttag} {name}: {e}")
                    continue
                res.compared += 1
                if x.shape != y.shape:
                    res.fail(f"{tag}{ttag} {name}: {len(x)} values in the input, {len(y)} in the output")
                    continue
                if name == "POSITION":
                    if ext is None:
                        ext = float(np.linalg.norm(x.max(axis=0) - x.min(axis=0))) if len(x) else 0.0
                    piv = pivot if base else np.zeros(3)
                    cands = [x @ R.T + (piv - R @ piv)]
                    if point_pivot_ok and base and np.any(pivot):
                        cands.append(x @ R.T)
                    step = 0.5 * math.sqrt(3) * out.step(bb[name])
                    tol = 1e-5 * ext + 8 * EPS32 * float(np.abs(cands[0]).max(initial=0) + np.abs(x).max(initial=0)) + step + 1e-12
                    errs = [np.abs(c - y).max(axis=1) for c in cands]
                    best = min(range(len(errs)), key=lambda k: float(errs[k].max(initial=0)))
                    err, exp = errs[best], cands[best]
                    worst = float(err.max(initial=0))
                    res.max_err = max(res.max_err, worst / tol)
                    bad = np.nonzero(err > tol)[0]
                    if len(bad):
                        v = bad[0]
                        msg = (f"{tag}{ttag} POSITION: {len(bad)} of {len(x)} values differ from "
                               f"R·(v - p) + p by up to {worst:.6g} (tol {tol:.3g}); value {v}: "
                               f"expected {_fmt(exp[v])}, got {_fmt(y[v])}")
                        res.fail(msg if len(res.failures) < max_report else None)
                else:
                    ex = x @ R.T
                    if not base:
                        # deltas: compare as vectors (not normalized)
                        scale = float(np.abs(x).max(initial=0))
                        tol = 1e-5 * max(scale, 1e-30) + 8 * EPS32 * scale + out.step(bb[name]) * math.sqrt(3)
                        err = np.abs(ex - y).max(axis=1)
                        bad = np.nonzero(err > tol)[0]
                        if len(bad):
                            v = bad[0]
                            res.fail(f"{tag}{ttag} {name}: {len(bad)} deltas are not R·d; value {v}: "
                                     f"expected {_fmt(ex[v])}, got {_fmt(y[v])}"
                                     if len(res.failures) < max_report else None)
                        continue
                    derr, ok = _dir_err(ex, y)
                    st = out.step(bb[name])
                    ln = np.linalg.norm(x, axis=1)
                    dtol = 1e-5 + 4 * math.sqrt(3) * st / np.maximum(ln, 1e-12)
                    bad = np.nonzero(ok & (derr > dtol))[0]
                    if len(bad):
                        v = bad[0]
                        res.fail(f"{tag}{ttag} {name}: {len(bad)} of {len(x)} directions are not R·n; "
                                 f"value {v}: expected {_fmt(ex[v] / np.linalg.norm(ex[v]))}, "
                                 f"got {_fmt(y[v] / max(np.linalg.norm(y[v]), 1e-300))}"
                                 if len(res.failures) < max_report else None)


def unused_meshes(asset: Asset) -> list[int]:
    """Meshes that no node reachable from any scene instances."""
    nodes = asset.arr("nodes")
    reach: set[int] = set()
    for sc in asset.arr("scenes"):
        stack = list(sc.get("nodes", []))
        while stack:
            n = stack.pop()
            if n in reach:
                continue
            reach.add(n)
            stack.extend(_get(nodes, n, "/nodes").get("children", []))
    used = {nodes[n]["mesh"] for n in reach if "mesh" in nodes[n]}
    return [mi for mi in range(len(asset.arr("meshes"))) if mi not in used]


def _compare_unused(res, inp, out, R, pivot, how, max_report):
    """Meshes no scene instances: 'rotated' (R v or R (v-p)+p) or 'same'."""
    for mi in unused_meshes(inp):
        if how == "same":
            _mesh_data_compare(res, f"unused mesh {mi}", inp, out, mi, np.eye(3),
                               np.zeros(3), False, max_report)
        else:
            _mesh_data_compare(res, f"unused mesh {mi}", inp, out, mi, R, pivot, True,
                               max_report)


def _may_fall_back(asset: Asset) -> bool:
    """True if some node could be a bake-mode fallback root (non-uniform or
    animated scale, a matrix with unequal column norms, instancing SCALE)."""
    def uniform(s):
        s = [abs(float(x)) for x in s]
        return max(s) - min(s) <= 1e-6 * max(max(s), 1e-300)
    for n in asset.arr("nodes"):
        if "scale" in n and not uniform(n["scale"]):
            return True
        if "matrix" in n:
            m = np.array(n["matrix"], dtype=float).reshape(4, 4)
            if not uniform(np.linalg.norm(m[:3, :3], axis=1)):
                return True
        if "SCALE" in n.get("extensions", {}).get("EXT_mesh_gpu_instancing", {}).get("attributes", {}):
            return True
    for a in asset.arr("animations"):
        if any(ch.get("target", {}).get("path") == "scale" for ch in a.get("channels", [])):
            return True
    return False


def _bounds(asset: Asset, acc: int):
    a, ct, _ = asset.accessor_info(acc)
    if "min" not in a or "max" not in a:
        return None
    lo = np.array(a["min"][:3], dtype=float)
    hi = np.array(a["max"][:3], dtype=float)
    if ct != 5126 and a.get("normalized"):
        lo, hi = np.maximum(lo / NORM_DIV[ct], -1), np.maximum(hi / NORM_DIV[ct], -1)
    return lo, hi


def _draco_points(asset: Asset, prim: dict):
    """The decoded Draco POSITION points and face count of a primitive,
    with DracoPy (Google's decoder, from PyPI), or None without it."""
    try:
        import DracoPy
    except ImportError:
        return None
    ext = prim["extensions"]["KHR_draco_mesh_compression"]
    v = _get(asset.arr("bufferViews"), ext["bufferView"], "/bufferViews")
    data = asset.buffer(v["buffer"])
    if data is None:
        return None
    o = v.get("byteOffset", 0)
    try:
        mesh = DracoPy.decode(bytes(data[o:o + v["byteLength"]]))
    except Exception:   # DracoPy raises its own types for bad streams
        return "undecodable"
    faces = getattr(mesh, "faces", None)
    pts = np.asarray(mesh.points, dtype=np.float64).reshape(-1, 3)
    # DracoPy gives integer attributes as their codes; the POSITION
    # accessor says what they mean (KHR_mesh_quantization).
    a, ct, _ = asset.accessor_info(prim["attributes"]["POSITION"])
    if ct != 5126 and a.get("normalized"):
        pts = np.maximum(pts / NORM_DIV[ct], -1)
    return pts, 0 if faces is None else len(np.asarray(faces).reshape(-1, 3))


def _farthest_miss(a, b):
    """max over points of a of the distance to the nearest point of b."""
    worst = 0.0
    for i in range(0, len(a), 512):
        d = np.linalg.norm(a[i:i + 512, None, :] - b[None, :, :], axis=2)
        worst = max(worst, float(d.min(axis=1).max()))
    return worst


def check_draco_points(res: Result, inp: Asset, out: Asset, R, pivot, local: bool):
    """Draco primitives decoded on both sides (DracoPy): the output's points
    must be the input's rotated (R p in bake mode, R (p - pivot) + pivot in
    local mode) as a set -- Draco's edgebreaker may reorder points -- to
    within 2^-9 of the extent (two re-quantizations), with the same point
    and face counts."""
    if not local and _may_fall_back(inp):
        return
    mi_o = out.arr("meshes")
    for mi, mesh in enumerate(inp.arr("meshes")):
        for pi, prim in enumerate(mesh.get("primitives", [])):
            if "KHR_draco_mesh_compression" not in prim.get("extensions", {}):
                continue
            try:
                po = mi_o[mi]["primitives"][pi]
            except (IndexError, KeyError):
                res.fail(f"mesh {mi} prim {pi}: missing in the output")
                continue
            a, b = _draco_points(inp, prim), _draco_points(out, po)
            if a is None or b is None or a == "undecodable":
                continue
            if b == "undecodable":
                res.fail(f"mesh {mi} prim {pi} (Draco): the output stream does not decode")
                continue
            (pa, fa), (pb, fb) = a, b
            want = pa @ R.T + ((pivot - R @ pivot) if local else 0)
            res.compared += 1
            if len(pa) != len(pb) or fa != fb:
                res.fail(f"mesh {mi} prim {pi} (Draco): {len(pb)} points, {fb} faces; "
                         f"the input has {len(pa)}, {fa}")
                continue
            ext = float(np.linalg.norm(want.max(axis=0) - want.min(axis=0))) if len(want) else 0
            tol = 2.0 ** -9 * ext + 1e-9
            miss = max(_farthest_miss(pb, want), _farthest_miss(want, pb)) if len(pa) else 0
            if miss > tol:
                res.fail(f"mesh {mi} prim {pi} (Draco, decoded): a point is {miss:.3g} away "
                         f"from the rotated input's (tol {tol:.3g})")
            res.notes.append(f"mesh {mi} prim {pi}: KHR_draco_mesh_compression decoded, "
                             f"{len(pa)} points within {miss:.3g} (tol {tol:.3g})")


def check_draco_bounds(res: Result, inp: Asset, out: Asset, R, pivot, local: bool):
    """Draco primitives without fallback data cannot be decoded here: their
    POSITION bounds are checked instead.  With R a signed axis permutation
    the output box must be the input box moved the same way; otherwise it
    must lie inside the box of the rotated input box's corners.  Tolerance
    2^-10 of the extent (Draco re-quantization)."""
    if not local and _may_fall_back(inp):
        return
    perm = bool(np.all(np.isclose(np.abs(R), 0, atol=1e-12) | np.isclose(np.abs(R), 1, atol=1e-12)))
    mi_o = out.arr("meshes")
    for mi, mesh in enumerate(inp.arr("meshes")):
        for pi, prim in enumerate(mesh.get("primitives", [])):
            if "KHR_draco_mesh_compression" not in prim.get("extensions", {}):
                continue
            acc = prim.get("attributes", {}).get("POSITION")
            if acc is None or inp.has_data(acc):
                continue
            try:
                po = mi_o[mi]["primitives"][pi]["attributes"]["POSITION"]
            except (IndexError, KeyError):
                res.fail(f"mesh {mi} prim {pi}: missing in the output")
                continue
            bi, bo = _bounds(inp, acc), _bounds(out, po)
            if bi is None:
                continue
            if bo is None:
                res.fail(f"mesh {mi} prim {pi} (Draco): output POSITION has no min/max")
                continue
            corners = np.array([[bi[i >> k & 1][k] for k in range(3)] for i in range(8)])
            rc = corners @ R.T + ((pivot - R @ pivot) if local else 0)
            lo, hi = rc.min(axis=0), rc.max(axis=0)
            tol = 2.0 ** -10 * float(np.linalg.norm(hi - lo)) + 8 * EPS32 * float(np.abs(rc).max()) + 1e-12
            res.compared += 1
            if perm:
                bad = np.abs(bo[0] - lo).max() > tol or np.abs(bo[1] - hi).max() > tol
                what = "the input box moved by the rotation"
            else:
                bad = np.any(bo[0] < lo - tol) or np.any(bo[1] > hi + tol)
                what = "inside the rotated input box"
            if bad:
                res.fail(f"mesh {mi} prim {pi} (Draco, bounds only): output POSITION box "
                         f"{_fmt(bo[0])}..{_fmt(bo[1])} is not {what} {_fmt(lo)}..{_fmt(hi)}")
            res.notes.append(f"mesh {mi} prim {pi}: KHR_draco_mesh_compression, checked by its bounds only")


def compare_local(inp: Asset, out: Asset, q, pivot, max_report=5, name=None) -> Result:
    """Local mode: each mesh's data rotated in its own frame about pivot."""
    res = Result(name or f"{inp.path} -> {out.path}")
    R = rotation_matrix_wxyz(q)
    pivot = np.asarray(pivot, dtype=np.float64)
    try:
        for mi in range(len(inp.arr("meshes"))):
            _mesh_data_compare(res, f"mesh {mi}", inp, out, mi, R, pivot, False, max_report)
        check_draco_bounds(res, inp, out, R, pivot, True)
        check_draco_points(res, inp, out, R, pivot, True)
        res.notes += ["input: " + n for n in dict.fromkeys(inp.notes)]
        res.notes += ["output: " + n for n in dict.fromkeys(out.notes)]
    except (ReadError, Skip, KeyError, TypeError, ValueError, IndexError) as e:
        res.error = f"{type(e).__name__}: {e}"
    return res


def read_all(asset: Asset, name: str, max_report: int = 5) -> Result:
    """--read: every accessor decoded, then the asset against itself."""
    res = compare_world(asset, asset, [1, 0, 0, 0], [0, 0, 0], True, "same",
                        max_report, name)
    n = skipped = 0
    for i in range(len(asset.arr("accessors"))):
        try:
            asset.floats(i)
            n += 1
        except Skip:
            skipped += 1
        except (ReadError, KeyError, TypeError, ValueError, IndexError) as e:
            res.error = res.error or f"accessor {i}: {type(e).__name__}: {e}"
    res.notes.insert(0, f"{n} accessors decoded" + (f", {skipped} without data here" if skipped else "")
                     + (f", {asset.meshopt_decoded} meshopt bufferViews decoded" if asset.meshopt_decoded else ""))
    return res


def format_result(res: Result, max_report: int = 5) -> str:
    shown = [f for f in res.failures if f is not None]
    hidden = len(res.failures) - len(shown)
    if res.error:
        head = f"ERROR {res.name}: {res.error}"
    elif res.failures:
        head = (f"FAIL {res.name}: {len(res.failures)} mismatches "
                f"({res.compared} comparisons, {res.poses} poses)")
    else:
        head = (f"ok   {res.name}: {res.compared} comparisons, {res.poses} poses, "
                f"worst {res.max_err:.3g} of tolerance")
    lines = [head]
    lines += ["  " + f for f in shown[:max_report]]
    if hidden or len(shown) > max_report:
        lines.append(f"  ... and {hidden + max(0, len(shown) - max_report)} more")
    lines += ["  note: " + n for n in res.notes]
    return "\n".join(lines)


def parse_vec(s, n, what):
    try:
        v = [float(x) for x in s.split(",")]
    except ValueError:
        v = []
    if len(v) != n or not all(math.isfinite(x) for x in v):
        raise SystemExit(f"worldspace.py: {what} needs {n} comma-separated numbers: {s!r}")
    return v


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("files", nargs="*")
    ap.add_argument("-q", "--quat", default="1,0,0,0", help="rotation W,X,Y,Z")
    ap.add_argument("-p", "--pivot", default="0,0,0", help="pivot X,Y,Z")
    ap.add_argument("--mode", choices=("world", "local"), default="world")
    ap.add_argument("--no-anim", action="store_true")
    ap.add_argument("--draco-bounds", action="store_true",
                    help="bake mode: check Draco primitives by their bounds")
    ap.add_argument("--unused", choices=("rotated", "same"),
                    help="also check meshes no scene instances")
    ap.add_argument("--read", action="store_true",
                    help="evaluate each FILE against itself with the identity")
    ap.add_argument("--max-report", type=int, default=5)
    args = ap.parse_args(argv)
    q = parse_vec(args.quat, 4, "--quat")
    if not any(q):
        print("worldspace.py: zero quaternion", file=sys.stderr)
        return 2
    p = parse_vec(args.pivot, 3, "--pivot")
    if args.read:
        pairs = [(f, f) for f in args.files]
        q, p = [1, 0, 0, 0], [0, 0, 0]
    else:
        if len(args.files) != 2:
            ap.print_usage(sys.stderr)
            return 2
        pairs = [tuple(args.files)]
    status = 0
    for fi, fo in pairs:
        try:
            ai, ao = Asset(fi), Asset(fo)
        except (ReadError, OSError) as e:
            print(f"ERROR {fi}: {e}")
            status = max(status, 3)
            continue
        name = fi if args.read else f"{fi} -> {fo}"
        if args.read:
            res = read_all(ai, name, args.max_report)
        elif args.mode == "local":
            res = compare_local(ai, ao, q, p, args.max_report, name)
        else:
            res = compare_world(ai, ao, q, p, not args.no_anim, args.unused, args.max_report, name,
                                args.draco_bounds)
        print(format_result(res, args.max_report))
        if res.error:
            status = max(status, 3)
        elif res.failures:
            status = max(status, 1)
    return status


if __name__ == "__main__":
    sys.exit(main())
