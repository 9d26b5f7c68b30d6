#!/usr/bin/env python3
"""Independent world-space check of a rotated glTF asset (numpy only).

usage: worldspace.py INPUT OUTPUT [-q W,X,Y,Z] [-p X,Y,Z] [--mode world|local]
                     [--spin AXIS:DEGREES:SECONDS]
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

Tolerances are DESIGN.md section 4's promises, derived, not guessed (see
"Error bounds" below): rotated float32 data within 1 ulp of each vector's
norm per component; signed permutations exact (stored values moved and
negated, checked bit for bit in bake and local mode); quantized data within
half a step of the output type (normals and tangents: the nearest valid
direction); and in world space the rounding of every node transform quatrot
wrote (JSON doubles, float32 animation, instancing and inverse bind matrix
accessors) carried through the hierarchy as a bound per vertex.  Tangent w
(the handedness) must be the input's.

KHR_draco_mesh_compression primitives are checked through their fallback
accessors where these have data, and always by decoding both streams with
DracoPy (a required dependency): the point sets must match the rotated input
within the output grid's step, in every mode; without fallback data their
POSITION min/max are checked too.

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
        self._alt_views: dict[int, bytes] = {}     # OCTAHEDRAL: other roundings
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
                if mo.get("filter") == "OCTAHEDRAL":
                    self._alt_views[i] = octahedral_other_rounding(
                        meshopt_decode(blob, mo["count"], mo["byteStride"], "ATTRIBUTES", "NONE"),
                        mo["count"], mo["byteStride"])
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

    def raw_alt(self, i: int) -> np.ndarray:
        """raw(i) as another conformant decoder may give it: where its view
        has the OCTAHEDRAL filter, the components that may round either
        way (octahedral_other_rounding) rounded the other way."""
        out = self.raw(i)
        a = self.arr("accessors")[i]
        if "bufferView" not in a or "sparse" in a:
            return out
        data, stride = self.view(a["bufferView"])
        alt = self._alt_views.get(a["bufferView"])
        if alt is None:
            return out
        _, ct, t = self.accessor_info(i)
        return _read_elements(alt, a.get("byteOffset", 0), stride, a.get("count", 0),
                              np.dtype(COMPONENT[ct]), t, f"/accessors/{i}")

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


# The OCTAHEDRAL filter is not bit-exact across decoders: meshoptimizer's
# SIMD decoders scale 8-bit vectors by an approximate reciprocal square root
# (_mm_rsqrt_ps, relative error up to 1.5 * 2^-12: 0.047 of a code; the
# Debian library on x86-64 does this), 16-bit ones in float32 arithmetic.
# A component whose exact value lies that close to a half rounds either way.
OCT_EITHER_WAY = {4: 0.0625, 8: 0.01}     # byteStride -> distance from a half, in codes


def octahedral_other_rounding(raw, count, stride):
    """The OCTAHEDRAL-decoded bytes of raw (unfiltered) as _meshopt_filter
    gives them, except that the components whose exact value lies within
    OCT_EITHER_WAY of a half are rounded the other way."""
    dt = {4: np.int8, 8: np.int16}[stride]
    out = np.frombuffer(_meshopt_filter(raw, count, stride, "OCTAHEDRAL"),
                        dtype=np.dtype(dt).newbyteorder("<")).reshape(count, 4).copy()
    v = np.frombuffer(raw, dtype=np.dtype(dt).newbyteorder("<")).reshape(count, 4).astype(np.float64)
    one = np.where(v[:, 2] == 0, 1, v[:, 2])
    x, y = v[:, 0] / one, v[:, 1] / one
    z = 1.0 - np.abs(x) - np.abs(y)
    t = np.minimum(z, 0.0)
    x, y = x - np.copysign(t, x), y - np.copysign(t, y)
    ln = np.sqrt(x * x + y * y + z * z)
    u = np.stack([x, y, z], axis=1) / np.where(ln == 0, 1, ln)[:, None] * (127.0 if stride == 4 else 32767.0)
    f = np.floor(u)
    either = np.abs(u - f - 0.5) < OCT_EITHER_WAY[stride]
    out[:, :3] = np.where(either, np.where(out[:, :3] == f, f + 1, f), out[:, :3])
    return out.tobytes()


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
# Error bounds
#
# The checks hold quatrot to DESIGN.md section 4: each rotated float32
# component is within 1 ulp (float32) of the vector's norm of the exact
# rotation, signed axis permutations move stored values exactly, and
# quantized data is within half a step.  In world space the output is also
# shaped by node transforms that quatrot wrote (JSON numbers in shortest
# double form, float32 animation, instancing and inverse-bind-matrix
# accessors); their rounding is carried through the node hierarchy here as
# an absolute bound on each world matrix (linear part, spectral norm, and
# translation), so the tolerance is derived, not guessed.

EPS64 = 2.0 ** -53      # unit roundoff of double
EPS32 = 2.0 ** -24      # unit roundoff of float32
# Rounding of one double product or sum, generously counted, per level of
# the node hierarchy and per matrix-vector product of the evaluator.
ARITH = 16 * EPS64


def ulp32(x) -> np.ndarray:
    """The float32 ulp at |x| (elementwise): 2^(e - 23) for 2^e <= |x|."""
    return np.spacing(np.abs(np.asarray(x, dtype=np.float64)).astype(np.float32)).astype(np.float64)


def row_norms(v: np.ndarray) -> np.ndarray:
    return np.linalg.norm(v, axis=1) if len(v) else np.zeros(0)


def stored_error(asset: "Asset", acc: int, vals: np.ndarray) -> np.ndarray:
    """Per row, a bound on the 2-norm of the storage error of accessor acc:
    float32 rows are within 1 ulp of their norm per component (DESIGN.md
    4), integer rows within half a quantization step per component."""
    n = vals.shape[1] if vals.ndim == 2 else 1
    step = asset.step(acc)
    if step == 0.0:
        # (the factor: the exact value's norm may lie just across a power of 2)
        return math.sqrt(n) * ulp32(row_norms(vals.reshape(len(vals), -1)) * (1 + 2.0 ** -20))
    return np.full(len(vals), math.sqrt(n) * 0.5 * step)


def is_signed_permutation(R: np.ndarray) -> bool:
    return bool(np.all(np.isclose(np.abs(R), 0, atol=1e-12) | np.isclose(np.abs(R), 1, atol=1e-12)))


def exact_permutation(R: np.ndarray) -> tuple[list[int], list[float]]:
    """out[i] = sign[i] * in[perm[i]] of a signed permutation matrix."""
    perm = [int(np.argmax(np.abs(R[i]))) for i in range(3)]
    sign = [float(np.sign(R[i, perm[i]])) for i in range(3)]
    return perm, sign


def permute_stored(x: np.ndarray, R: np.ndarray) -> np.ndarray:
    """The stored xyz values x (any dtype) moved and negated by R, exactly."""
    perm, sign = exact_permutation(R)
    out = x.copy()
    for i in range(3):
        col = x[:, perm[i]]
        out[:, i] = col if sign[i] > 0 else negate_stored(col)
    return out


def negate_stored(col: np.ndarray) -> np.ndarray:
    """-col exactly, in its own dtype.  For a signed integer type the most
    negative code (-128, -32768) means -1.0 when normalized, like -127 and
    -32767, so its negation is the largest code (+127, +32767), where numpy
    would wrap it to itself.  (Non-normalized codes whose negation does
    not fit are widened, and then not compared as stored values.)"""
    if col.dtype.kind == "i":
        info = np.iinfo(col.dtype)
        return np.where(col == info.min, col.dtype.type(info.max), -col)
    return -col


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


TRS = ("translation", "rotation", "scale")


def node_local(node: dict, over: dict | None) -> np.ndarray:
    over = {k: v for k, v in (over or {}).items() if k in TRS}
    if "matrix" in node and not over:
        m = np.array(node["matrix"], dtype=np.float64)
        if m.shape != (16,):
            raise ReadError("node matrix is not 16 numbers")
        return m.reshape(4, 4).T
    t = over.get("translation", node.get("translation", [0, 0, 0]))
    r = over.get("rotation", node.get("rotation", [0, 0, 0, 1]))
    s = over.get("scale", node.get("scale", [1, 1, 1]))
    return trs(t, r, s)


def fro(m: np.ndarray) -> float:
    """The Frobenius norm, an upper bound of the spectral norm."""
    return float(np.sqrt(np.sum(np.square(m))))


def trs_error(t, r, s, dt: float, dq: float, ds: float) -> tuple[float, float]:
    """Bounds (linear part, translation) on the error of trs(t, r, s) when
    t, r and s carry absolute 2-norm errors dt, dq and ds.  The rotation
    matrix of a quaternion moves by at most 4 |dq| / |q| (R is quadratic in
    q / |q|); the evaluator's own rounding adds ARITH."""
    qn = float(np.linalg.norm(np.asarray(r, dtype=np.float64)))
    dr = 4 * dq / max(qn, 1e-300) + ARITH
    smax = float(np.abs(np.asarray(s, dtype=np.float64)).max())
    tn = float(np.linalg.norm(np.asarray(t, dtype=np.float64)))
    return smax * dr + ds + ARITH * smax, dt + ARITH * tn


def node_local_error(node: dict, over: dict | None, over_err: dict | None,
                     json_rounded: bool) -> tuple[float, float]:
    """Bounds (linear part, translation) on the error of node_local: its
    JSON numbers count as doubles rounded once (json_rounded, the output)
    or as exact (the input); animated values carry the bounds of over_err
    (a path to the 2-norm error of the sampled value)."""
    over = {k: v for k, v in (over or {}).items() if k in TRS}
    over_err = over_err or {}
    j = EPS64 if json_rounded else 0.0
    if "matrix" in node and not over:
        m = np.array(node["matrix"], dtype=np.float64).reshape(4, 4).T
        return j * fro(m[:3, :3]) + ARITH * fro(m[:3, :3]), (j + ARITH) * fro(m[:3, 3])
    t = over.get("translation", node.get("translation", [0, 0, 0]))
    r = over.get("rotation", node.get("rotation", [0, 0, 0, 1]))
    sc = over.get("scale", node.get("scale", [1, 1, 1]))

    def err(path, v):
        if path in over_err:
            return over_err[path]
        return j * float(np.linalg.norm(np.asarray(v, dtype=np.float64)))
    return trs_error(t, r, sc, err("translation", t), err("rotation", r), err("scale", sc))


def compose_error(pw: np.ndarray, pe: tuple, loc: np.ndarray, le: tuple) -> tuple[float, float]:
    """Bounds on the error of pw @ loc from those of pw (pe) and loc (le):
    d(PL) = dP L + P dL, plus one rounding of the product."""
    pl, pt = fro(pw[:3, :3]), fro(pw[:3, 3])
    ll, lt = fro(loc[:3, :3]), fro(loc[:3, 3])
    eL = pe[0] * ll + pl * le[0] + ARITH * pl * ll
    et = pe[0] * lt + pl * le[1] + pe[1] + ARITH * (pl * lt + pt)
    return eL, et


def sample_error(times, errs, interp, t, rot):
    """A bound on the error of sample_sampler's value when each stored
    output row k carries error errs[k]: linear interpolation is a convex
    combination (slerp's weights sum to at most sqrt 2 within 90 degrees),
    a cubic Hermite segment weighs its values by |h00|, |h01| <= 1 and its
    tangents by |h10|, |h11| <= 4/27 times the interval."""
    n = len(times)
    if interp == "CUBICSPLINE":
        e3 = np.asarray(errs, dtype=np.float64).reshape(n, 3)
        ein, ev, eout = e3[:, 0], e3[:, 1], e3[:, 2]
    else:
        ev = np.asarray(errs, dtype=np.float64).reshape(n)
    if t <= times[0]:
        return float(ev[0])
    if t >= times[-1]:
        return float(ev[-1])
    k = int(np.searchsorted(times, t, side="right")) - 1
    k = min(max(k, 0), n - 2)
    t0, t1 = float(times[k]), float(times[k + 1])
    if t1 <= t0:
        return float(ev[k + 1])
    if interp == "STEP":
        return float(ev[k])
    if interp == "CUBICSPLINE":
        s = (t - t0) / (t1 - t0)
        td = t1 - t0
        s2, s3 = s * s, s * s * s
        return float(abs(2 * s3 - 3 * s2 + 1) * ev[k] + abs(s3 - 2 * s2 + s) * td * eout[k]
                     + abs(-2 * s3 + 3 * s2) * ev[k + 1] + abs(s3 - s2) * td * ein[k + 1])
    return float(max(ev[k], ev[k + 1]) * (math.sqrt(2) if rot else 1.0))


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
    tan_w: np.ndarray | None = None     # (N,) stored tangent w (handedness)
    tan_w_step: float = 0.0             # quantization step of the stored w
    pos_tol: float = 0.0                # quantization: absolute position tolerance
    dir_tol: np.ndarray | float = 0.0   # quantization: direction tolerance (normalized units)
    pos_err: np.ndarray | float = 0.0   # rounding: bound on |world position error| per vertex
    dir_err: np.ndarray | float = 0.0   # rounding: bound on the direction error
    frame: np.ndarray | None = None     # 4x4 world matrix (cameras, lights)
    frame_err: tuple = (0.0, 0.0)       # bounds on its error (linear part, translation)
    valid: np.ndarray | None = None     # vertices with a defined position


def sigma_max(m3: np.ndarray) -> float:
    return float(np.linalg.norm(m3, 2)) if m3.size else 0.0


class Evaluator:
    """World-space evaluation of an asset.  With stored=True (an output of
    quatrot) the rounding of what quatrot wrote is carried as error bounds:
    JSON numbers as doubles, animation and instancing outputs and inverse
    bind matrices as their stored type, and vertex data as rotated float32
    values when rounded_data is set (bake mode with a rotation that is not
    a signed permutation); otherwise stored values count as exact and only
    the evaluator's own double rounding is bounded."""

    def __init__(self, asset: Asset, stored: bool = False, rounded_data: bool = False):
        self.a = asset
        self.stored = stored
        self.rounded_data = rounded_data and stored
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

    def local(self, n, pose):
        """(matrix, error bounds) of node n's local transform in a pose."""
        over = pose.get(n)
        m = node_local(self.nodes[n], over)
        e = node_local_error(self.nodes[n], over, (over or {}).get("_err"), self.stored)
        return m, e

    def global_world(self, n, pose, cache):
        """(world matrix, error bounds) of node n through the parent map."""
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
        base, be = cache[cur] if cur is not None else (np.eye(4), (0.0, 0.0))
        for c in reversed(chain):
            m, e = self.local(c, pose)
            be = compose_error(base, be, m, e)
            base = base @ m
            cache[c] = (base, be)
        return cache[n]

    def evaluate(self, pose: dict | None = None) -> list[list[Item]]:
        """Items of every scene, for a pose {node: {path: value}}."""
        pose = pose or {}
        result = []
        for si, scene in enumerate(self.scenes()):
            world: dict[int, np.ndarray] = {}
            werr: dict[int, tuple] = {}
            order: list[tuple[int, tuple]] = []
            stack = [(r, np.eye(4), (0.0, 0.0), (), f"/scenes/{si}/nodes")
                     for r in reversed(scene.get("nodes", []))]
            while stack:
                n, pw, pe, path, where = stack.pop()
                node = _get(self.nodes, n, where)
                if n in path:
                    raise ReadError(f"/nodes/{n}: cycle in the node graph")
                m, e = self.local(n, pose)
                w = pw @ m
                we = compose_error(pw, pe, m, e)
                if n in world:
                    self.a.notes.append(f"scene {si}: node {n} reached twice")
                world[n] = w
                werr[n] = we
                order.append((n, path + (n,)))
                for c in reversed(node.get("children", [])):
                    stack.append((c, w, we, path + (n,), f"/nodes/{n}/children"))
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
                    add(Item(("camera", node["camera"]), label, 0, frame=w, frame_err=werr[n]))
                light = node.get("extensions", {}).get("KHR_lights_punctual", {}).get("light")
                if light is not None:
                    add(Item(("light", light), label, 0, frame=w, frame_err=werr[n]))
                if "mesh" not in node:
                    continue
                mi = node["mesh"]
                mesh = _get(self.meshes, mi, f"/nodes/{n}/mesh")
                inst = [(np.eye(4), (0.0, 0.0))]
                gi = node.get("extensions", {}).get("EXT_mesh_gpu_instancing")
                if gi:
                    inst = self.instance_matrices(gi, n)
                weights = pose.get(n, {}).get("weights")
                if weights is None:
                    weights = node.get("weights", mesh.get("weights"))
                joints = None
                if "skin" in node:
                    skin = _get(self.skins, node["skin"], f"/nodes/{n}/skin")
                    joints = self.joint_matrices(skin, node["skin"], world, werr, pose, gcache)
                for k, (im, ie) in enumerate(inst):
                    for pi, prim in enumerate(mesh.get("primitives", [])):
                        lab = f"{label} mesh {mi} prim {pi}" + (f" instance {k}" if gi else "")
                        try:
                            it = self.primitive(prim, mi, pi, w @ im, compose_error(w, werr[n], im, ie),
                                                weights, joints, lab)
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
        errs = {}
        for name in ("TRANSLATION", "ROTATION", "SCALE"):
            if name in attrs:
                cols[name] = self.a.floats(attrs[name])
                errs[name] = (stored_error(self.a, attrs[name], cols[name]) if self.stored
                              else np.zeros(len(cols[name])))
                cnt = len(cols[name])
        if cnt is None:
            return [(np.eye(4), (0.0, 0.0))]
        out = []
        for k in range(cnt):
            t = cols["TRANSLATION"][k] if "TRANSLATION" in cols else [0, 0, 0]
            r = cols["ROTATION"][k] if "ROTATION" in cols else [0, 0, 0, 1]
            s = cols["SCALE"][k] if "SCALE" in cols else [1, 1, 1]
            e = {name: float(errs[name][k]) if name in errs else 0.0
                 for name in ("TRANSLATION", "ROTATION", "SCALE")}
            out.append((trs(t, r, s), trs_error(t, r, s, e["TRANSLATION"], e["ROTATION"], e["SCALE"])))
        return out

    def joint_matrices(self, skin, si, world, werr, pose, gcache):
        """(joint matrices, their error bounds (linear part, translation))."""
        js = skin.get("joints", [])
        ibm_err = np.zeros(len(js))
        if "inverseBindMatrices" in skin:
            acc = skin["inverseBindMatrices"]
            ibm = self.a.floats(acc)
            if len(ibm) < len(js):
                raise ReadError(f"/skins/{si}/inverseBindMatrices: too few matrices")
            if self.stored:
                # each stored entry within 1 ulp of the matrix's largest
                ibm_err = 4 * ulp32(np.abs(ibm).max(axis=1, initial=0)) + \
                    4 * 0.5 * self.a.step(acc)
            ibm = ibm[:, :16].reshape(-1, 4, 4).transpose(0, 2, 1)
        else:
            ibm = np.broadcast_to(np.eye(4), (len(js), 4, 4))
        out = np.empty((len(js), 4, 4))
        err = np.empty((len(js), 2))
        for k, jn in enumerate(js):
            _get(self.nodes, jn, f"/skins/{si}/joints/{k}")
            wj = world.get(jn)
            if wj is None:
                wj, we = self.global_world(jn, pose, gcache)
            else:
                we = werr[jn]
            out[k] = wj @ ibm[k]
            err[k] = compose_error(wj, we, ibm[k], (float(ibm_err[k]), float(ibm_err[k])))
        return out, err

    def attr(self, prim, name, mi, pi):
        acc = prim.get("attributes", {}).get(name)
        if acc is None:
            return None
        if not self.a.has_data(acc):
            if "KHR_draco_mesh_compression" in prim.get("extensions", {}):
                raise Skip("KHR_draco_mesh_compression without fallback data (not decoded here)")
        return acc

    def primitive(self, prim, mi, pi, w, werr, weights, joints, label) -> Item:
        """One primitive instance in world space, with its error bounds:
        pos_err per vertex = |linear part| x (rounding of the stored data)
        + (error of the world matrix) x |v| + (error of its translation);
        dir_err the same relative to each normal or tangent, times the
        transform's condition number (normals go by the inverse)."""
        a = self.a
        pacc = self.attr(prim, "POSITION", mi, pi)
        if pacc is None:
            raise Skip("no POSITION")
        pos = a.floats(pacc)[:, :3].copy()
        steps = 0.5 * math.sqrt(3) * a.step(pacc)
        rounded = self.rounded_data

        def data_err(acc, vals):
            # 1 ulp of the norm per rotated float32 component (DESIGN.md 4);
            # the input's norm, which the promise names, is the stored one's
            # within 2 ulp: the factor keeps a power of two between them
            if not rounded or a.step(acc):
                return 0.0
            return math.sqrt(3) * ulp32(row_norms(vals) * (1 + 2.0 ** -20))
        perr = data_err(pacc, pos)
        nacc = self.attr(prim, "NORMAL", mi, pi)
        tacc = self.attr(prim, "TANGENT", mi, pi)
        nrm = a.floats(nacc)[:, :3].copy() if nacc is not None else None
        tan4 = a.floats(tacc) if tacc is not None else None
        tan = tan4[:, :3].copy() if tan4 is not None else None
        tan_w = tan4[:, 3].copy() if tan4 is not None and tan4.shape[1] >= 4 else None
        nstep = a.step(nacc) if nacc is not None else 0.0
        tstep = a.step(tacc) if tacc is not None else 0.0
        # relative rounding of rotated float32 normals and tangents
        rel = math.sqrt(3) * 2 * EPS32 if rounded else 0.0
        targets = prim.get("targets", [])
        if targets:
            wts = list(weights) if weights is not None else [0.0] * len(targets)
            for ti, tg in enumerate(targets):
                wt = float(wts[ti]) if ti < len(wts) else 0.0
                if wt == 0.0:
                    continue
                if "POSITION" in tg:
                    d = a.floats(tg["POSITION"])[:, :3]
                    pos += wt * d
                    perr = perr + abs(wt) * data_err(tg["POSITION"], d)
                    steps += abs(wt) * 0.5 * math.sqrt(3) * a.step(tg["POSITION"])
                if nrm is not None and "NORMAL" in tg:
                    nrm += wt * a.floats(tg["NORMAL"])[:, :3]
                    nstep += abs(wt) * a.step(tg["NORMAL"])
                if tan is not None and "TANGENT" in tg:
                    tan += wt * a.floats(tg["TANGENT"])[:, :3]
                    tstep += abs(wt) * a.step(tg["TANGENT"])
        pn = row_norms(pos)
        valid = None
        if joints is not None and "JOINTS_0" in prim.get("attributes", {}):
            joints, jerr = joints
            blend = np.zeros((len(pos), 4, 4))
            # per vertex: sum of |weight| x (joint error at |v|)
            berr = np.zeros(len(pos))
            s = 0
            while f"JOINTS_{s}" in prim["attributes"] and f"WEIGHTS_{s}" in prim["attributes"]:
                jidx = a.raw(prim["attributes"][f"JOINTS_{s}"]).astype(np.int64)
                jw = a.floats(prim["attributes"][f"WEIGHTS_{s}"])
                if jidx.size and (jidx.min() < 0 or jidx.max() >= len(joints)):
                    raise ReadError(f"{label}: JOINTS_{s} index beyond the skin's joints")
                for c in range(jidx.shape[1]):
                    blend += jw[:, c, None, None] * joints[jidx[:, c]]
                    berr += np.abs(jw[:, c]) * (jerr[jidx[:, c], 0] * pn + jerr[jidx[:, c], 1])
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
            lin_norm = np.linalg.norm(lin_safe, ord=2, axis=(1, 2)) if len(pos) else np.zeros(0)
            pos_err = (lin_norm * perr + berr + ARITH * (lin_norm * pn + 1)) / np.abs(safe)
            inv_norm = np.ones(len(pos))
            if nrm is not None or tan is not None:
                inv = np.linalg.inv(lin_safe)
                inv_norm = np.sqrt(np.sum(np.square(inv), axis=(1, 2)))
            if nrm is not None:
                wn = np.einsum("nij,nj->ni", inv.transpose(0, 2, 1), nrm)
            if tan is not None:
                wt_ = np.einsum("nij,nj->ni", lin_safe, tan)
            jmax = float(jerr[:, 0].max(initial=0.0))
            dir_err = 2 * cond * (rel + jmax * inv_norm + ARITH)
        else:
            m3 = w[:3, :3]
            wpos = pos @ m3.T + w[:3, 3]
            sig = sigma_max(m3)
            cond = float(np.linalg.cond(m3)) if np.linalg.matrix_rank(m3) == 3 else math.inf
            wn = wt_ = None
            inv_norm = 0.0
            if nrm is not None and math.isfinite(cond):
                inv = np.linalg.inv(m3)
                inv_norm = fro(inv)
                wn = nrm @ inv
            elif math.isfinite(cond):
                inv_norm = fro(np.linalg.inv(m3))
            if tan is not None:
                wt_ = tan @ m3.T
            pos_err = sig * perr + werr[0] * pn + werr[1] + ARITH * (fro(m3) * pn + fro(w[:3, 3]))
            dir_err = 2 * cond * (rel + werr[0] * inv_norm + ARITH)
        dir_tol = 0.0
        for vec, st in ((nrm, nstep), (tan, tstep)):
            if vec is not None and st:
                ln = np.linalg.norm(vec, axis=1)
                dir_tol = np.maximum(dir_tol, 2 * math.sqrt(3) * 2 * st * cond / np.maximum(ln, 1e-12))
        return Item(("prim", mi, pi), label, 0, pos=wpos, nrm=wn, tan=wt_, tan_w=tan_w,
                    tan_w_step=a.step(tacc) if tacc is not None else 0.0, pos_tol=steps * sig, dir_tol=dir_tol, pos_err=pos_err,
                    dir_err=dir_err, valid=valid)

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
            if self.stored and path in TRS:
                errs = stored_error(self.a, smp["output"], vals)
                e = sample_error(times, errs, interp, t, path == "rotation")
                pose[node].setdefault("_err", {})[path] = e
        return pose


# --------------------------------------------------------------------------
# Comparison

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
        # R and the pivot term add their own double rounding to e
        tol_t = ot.frame_err[1] + it.frame_err[1] + ARITH * (float(np.linalg.norm(e[:3, 3])) + 1) + 1e-300
        lin_scale = max(sigma_max(e[:3, :3]), 1e-300)
        tol_l = (ot.frame_err[0] + it.frame_err[0]) / lin_scale + ARITH
        dt = float(np.linalg.norm(e[:3, 3] - ot.frame[:3, 3]))
        dl = float(np.abs(e[:3, :3] - ot.frame[:3, :3]).max()) / lin_scale
        res.max_err = max(res.max_err, dt / tol_t, dl / tol_l)
        if dt > tol_t or dl > tol_l:
            report(f"{where} {pair}: world frame differs from R·input "
                   f"(translation by {dt:.3g}, tol {tol_t:.3g}; rotation part by {dl:.3g}, "
                   f"tol {tol_l:.3g})")
        return
    if e.shape != ot.pos.shape:
        report(f"{where} {pair}: {len(e)} vertices in the input, {len(ot.pos)} in the output")
        return
    valid = np.ones(len(e), dtype=bool)
    if it.valid is not None:
        valid &= it.valid
    if ot.valid is not None:
        valid &= ot.valid
    # The output's own bound, the input evaluation's (R keeps lengths), the
    # rounding of R and of the pivot term, and half a quantization step.
    tol = (np.asarray(ot.pos_err) + np.asarray(it.pos_err) + ARITH * (row_norms(e) + 1)
           + ot.pos_tol + 1e-300) * np.ones(len(e))
    err = row_norms(e - ot.pos)
    err[~valid] = 0
    ratio = err / tol
    worst = float(err.max(initial=0.0))
    res.max_err = max(res.max_err, float(ratio.max(initial=0.0)))
    bad = np.nonzero(err > tol)[0]
    if len(bad):
        v = bad[0]
        report(f"{where} {pair}: {len(bad)} of {len(e)} positions differ "
               f"from R·(p - pivot) + pivot by up to {worst:.6g} "
               f"({float(ratio.max()):.3g} times the bound); "
               f"vertex {v}: expected {_fmt(e[v])}, got {_fmt(ot.pos[v])}, bound {float(tol[v]):.3g}")
    if (it.tan_w is None) != (ot.tan_w is None):
        report(f"{where} {pair}: tangent w present in only one of input and output")
    elif it.tan_w is not None:
        # handedness is stored, never computed: equal up to the output's step
        dw = np.abs(it.tan_w - ot.tan_w)
        dw[~valid] = 0
        badw = np.nonzero(dw > ot.tan_w_step)[0]
        if len(badw):
            v = badw[0]
            report(f"{where} {pair}: {len(badw)} of {len(dw)} tangent w differ; vertex {v}: "
                   f"expected {it.tan_w[v]:.6g}, got {ot.tan_w[v]:.6g}")
    for name, a, b in (("normal", it.nrm, ot.nrm), ("tangent", it.tan, ot.tan)):
        if a is None and b is None:
            continue
        if (a is None) != (b is None):
            report(f"{where} {it.label}: {name}s present in only one of input and output")
            continue
        ea = a @ R.T
        derr, ok = _dir_err(ea, b)
        ok &= valid
        dtol = np.broadcast_to(np.asarray(it.dir_tol, dtype=float) + np.asarray(ot.dir_tol, dtype=float)
                               + np.asarray(it.dir_err, dtype=float) + np.asarray(ot.dir_err, dtype=float)
                               + 4 * ARITH, derr.shape)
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


def check_exact_data(res: Result, inp: Asset, out: Asset, R, max_report=5):
    """Bake mode under a signed permutation: every stored vertex value of
    every mesh (POSITION, NORMAL, TANGENT with its w, morph deltas) is the
    input's moved and negated exactly, or the input's unchanged (a fallback
    subtree keeps its data), wherever the storage type stayed the same."""
    mo = out.arr("meshes")
    for mi, mesh in enumerate(inp.arr("meshes")):
        if mi >= len(mo):
            res.fail(f"mesh {mi}: missing in the output")
            continue
        for pi, (pa, pb) in enumerate(zip(mesh.get("primitives", []), mo[mi].get("primitives", []))):
            sets = [(pa.get("attributes", {}), pb.get("attributes", {}), "")]
            sets += [(ta, tb, f" target {ti}") for ti, (ta, tb) in
                     enumerate(zip(pa.get("targets", []), pb.get("targets", [])))]
            for aa, bb, ttag in sets:
                for name in ("POSITION", "NORMAL", "TANGENT"):
                    if name not in aa or name not in bb:
                        continue
                    if not inp.has_data(aa[name]) or not out.has_data(bb[name]):
                        continue        # Draco without fallback data
                    try:
                        xs, ys = inp.raw(aa[name]), out.raw(bb[name])
                    except Skip:
                        continue
                    if xs.dtype != ys.dtype or xs.shape != ys.shape:
                        continue
                    res.compared += 1
                    moved = xs.copy()
                    moved[:, :3] = permute_stored(xs[:, :3], R)
                    alt = inp.raw_alt(aa[name]).copy()      # the input as other decoders read it
                    alt[:, :3] = permute_stored(alt[:, :3], R)
                    off = np.any((ys != moved) & (ys != alt), axis=1)
                    if not np.any(off) or np.array_equal(ys, xs):
                        continue
                    rows = np.nonzero(off & np.any(ys != xs, axis=1))[0]
                    v = int(rows[0]) if len(rows) else 0
                    msg = (f"mesh {mi} prim {pi}{ttag} {name}: the stored values are neither "
                           f"the input's moved exactly by the signed permutation nor unchanged; "
                           f"value {v}: input {xs[v].tolist()}, expected {moved[v].tolist()}, "
                           f"got {ys[v].tolist()}")
                    res.fail(msg if len(res.failures) < max_report else None)


def compare_world(inp: Asset, out: Asset, q, pivot, anim=True, unused=None,
                  max_report=5, name=None, draco_bounds=False, rounded_data=True,
                  draco=None, spin=None) -> Result:
    """The world-space check of OUTPUT against INPUT (bake and root modes).

    unused: None (meshes no scene instances are not checked), "rotated"
    (bake: their data is R v or R (v - p) + p) or "same" (root: unchanged).
    draco: "bake" or "root" (draco_bounds=True is "bake"): Draco primitives
    decoded on both sides and compared as point sets (R p in bake mode, p
    in root mode), and those without fallback data also by their POSITION
    bounds (see check_draco_points and check_draco_bounds).
    rounded_data: the output's vertex data holds rotated, rounded values
    (bake mode); False when it must be the input's unchanged (root mode).
    Under a signed permutation the bake-mode data must be exact instead
    (check_exact_data), and the world-space bound has no rounding term.
    spin: (axis, degrees, duration) of quatrot's --spin: the output has
    one animation more than the input, named "quatrot-spin", whose pose at
    each sampled time t must be the input's static pose turned by R, then
    by degrees * t / duration about axis through the pivot (the angle as
    written: 360 is a full turn).
    """
    res = Result(name or f"{inp.path} -> {out.path}")
    R = rotation_matrix_wxyz(q)
    pivot = np.asarray(pivot, dtype=np.float64)
    try:
        if rounded_data and is_signed_permutation(R):
            check_exact_data(res, inp, out, R, max_report)
            rounded_data = False
        ei, eo = Evaluator(inp), Evaluator(out, stored=True, rounded_data=rounded_data)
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
            if spin is not None:
                nb -= 1
                if nb < 0 or out.arr("animations")[nb].get("name") != "quatrot-spin":
                    res.fail("no animation \"quatrot-spin\" last in the output")
                else:
                    axis, degrees, duration = spin
                    ts = eo.animation_times(nb)
                    if abs(ts[0]) > 0 or abs(ts[-1] - duration) > 0:
                        res.fail(f"spin times run from {ts[0]} to {ts[-1]}, not 0 to {duration}")
                    for t in ts:
                        Rt = rotation_matrix_wxyz(quat_axis_angle(axis, degrees * t / duration)) @ R
                        res.poses += 1
                        compare_items(res, f"spin t={t:.6g}", si, eo.evaluate(eo.pose_at(nb, t)),
                                      Rt, pivot, extents, max_report)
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
        draco = draco or ("bake" if draco_bounds else None)
        if draco == "bake":
            check_draco_bounds(res, inp, out, R, pivot, False)
            check_draco_points(res, inp, out, R, pivot, False)
        elif draco == "root":
            check_draco_bounds(res, inp, out, np.eye(3), np.zeros(3), False)
            check_draco_points(res, inp, out, np.eye(3), np.zeros(3), False, bounds=False)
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


def _vector_bound(x: np.ndarray, c: np.ndarray | None, step: float) -> np.ndarray:
    """Per value, the bound on each component of a rotated vector x (about
    c, or as a direction when c is None): 1 ulp (float32) of N = |x|, or of
    |x| + 2 |c| about a pivot (N bounds both the result and c - R c), as
    DESIGN.md 4 promises; the reference's own double rounding; half a
    quantization step of the output (0 for float)."""
    n = row_norms(x)
    if c is not None and np.any(c):
        n = n + 2 * float(np.linalg.norm(c))
    if step:
        return 0.5 * step + ARITH * (n + 1)
    return ulp32(n) + ARITH * (n + 1)


def _mesh_data_compare(res, label, inp, out, mi, R, pivot, point_pivot_ok, max_report):
    """Local-mode style comparison of one mesh's accessor data: POSITION' =
    R (v - p) + p, NORMAL' = R n, TANGENT' xyz = R t with w as stored, morph
    deltas' = R d.  Float32 output is held to DESIGN.md 4: within 1 ulp of
    the vector's norm per component, and exactly the stored values moved
    and negated when R is a signed permutation without a pivot term.
    Quantized output: half a step per component for positions and deltas,
    the nearest valid direction for normals and tangents."""
    mesh_i = inp.arr("meshes")[mi]
    mesh_o = _get(out.arr("meshes"), mi, "/meshes")
    perm = is_signed_permutation(R)
    if len(mesh_i.get("primitives", [])) != len(mesh_o.get("primitives", [])):
        res.fail(f"{label}: primitive counts differ")
        return

    def report(msg):
        res.fail(msg if len(res.failures) < max_report else None)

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
        for aa, bb, ttag, base in sets:
            for name in ("POSITION", "NORMAL", "TANGENT"):
                if name not in aa:
                    continue
                if name not in bb:
                    res.fail(f"{tag}{ttag}: {name} missing in the output")
                    continue
                try:
                    x4 = inp.floats(aa[name])
                    y4 = out.floats(bb[name])
                except Skip as e:
                    res.notes.append(f"skipped {tag}{ttag} {name}: {e}")
                    continue
                res.compared += 1
                x, y = x4[:, :3], y4[:, :3]
                if x.shape != y.shape:
                    res.fail(f"{tag}{ttag} {name}: {len(x)} values in the input, {len(y)} in the output")
                    continue
                if name == "TANGENT" and base and x4.shape[1] >= 4:
                    # the handedness w is kept as stored
                    dw = np.abs(x4[:, 3] - y4[:, 3]) if y4.shape[1] >= 4 else np.full(len(x4), np.inf)
                    badw = np.nonzero(dw > out.step(bb[name]))[0]
                    if len(badw):
                        v = badw[0]
                        report(f"{tag}{ttag} TANGENT w: {len(badw)} of {len(x4)} differ from the "
                               f"input's; value {v}: expected {x4[v, 3]:.6g}, "
                               f"got {y4[v, 3] if y4.shape[1] >= 4 else 'nothing'}")
                point = name == "POSITION" and base
                piv = pivot if point else np.zeros(3)
                cands = [(x @ R.T + (piv - R @ piv), piv)]
                if point and point_pivot_ok and np.any(pivot):
                    cands.append((x @ R.T, np.zeros(3)))
                step = out.step(bb[name])
                xs, ys = inp.raw(aa[name])[:, :3], out.raw(bb[name])[:, :3]
                if perm and not np.any(piv) and xs.dtype == ys.dtype:
                    # a signed permutation moves and negates the stored values
                    want = permute_stored(xs, R)
                    alt = permute_stored(inp.raw_alt(aa[name])[:, :3], R)   # other decoders
                    bad = np.nonzero(np.any((want != ys) & (alt != ys), axis=1))[0]
                    if len(bad):
                        v = bad[0]
                        report(f"{tag}{ttag} {name}: {len(bad)} of {len(x)} values are not the "
                               f"stored values moved exactly by the signed permutation; value {v}: "
                               f"expected {want[v].tolist()}, got {ys[v].tolist()}")
                    continue
                if name != "POSITION" and base and step:
                    # quantized normals and tangents: the nearest valid direction
                    ex = cands[0][0]
                    derr, ok = _dir_err(ex, y)
                    ln = row_norms(x)
                    dtol = 4 * math.sqrt(3) * step / np.maximum(ln, 1e-12) + 4 * ARITH
                    bad = np.nonzero(ok & (derr > dtol))[0]
                    if len(bad):
                        v = bad[0]
                        report(f"{tag}{ttag} {name}: {len(bad)} of {len(x)} directions are not R·n; "
                               f"value {v}: expected {_fmt(ex[v] / np.linalg.norm(ex[v]))}, "
                               f"got {_fmt(y[v] / max(np.linalg.norm(y[v]), 1e-300))}")
                    continue
                best = None
                for exp, c in cands:
                    tol = _vector_bound(x, c if point else None, step)
                    err = np.abs(exp - y).max(axis=1) if len(x) else np.zeros(0)
                    ratio = err / tol
                    worst = float(ratio.max(initial=0.0))
                    if best is None or worst < best[0]:
                        best = (worst, exp, err, tol)
                worst, exp, err, tol = best
                res.max_err = max(res.max_err, worst)
                bad = np.nonzero(err > tol)[0]
                if len(bad):
                    v = bad[0]
                    what = "R·(v - p) + p" if point else "R·v"
                    report(f"{tag}{ttag} {name}: {len(bad)} of {len(x)} values differ from {what} "
                           f"by up to {worst:.3g} times the bound; value {v}: expected "
                           f"{_fmt(exp[v])}, got {_fmt(y[v])} (bound {float(tol[v]):.3g} per component)")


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
    with DracoPy (Google's decoder, from PyPI; the harness needs it), or
    None when the stream's buffer has no data."""
    try:
        import DracoPy
    except ImportError:
        raise ReadError("DracoPy is not installed (make deps-python): "
                        "Draco primitives cannot be checked") from None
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


def _brute_miss(a, b):
    """max over points of a of the distance to the nearest point of b, by
    squared distances |x|^2 + |y|^2 - 2 x.y in blocks (their cancellation,
    ~1e-16 of |x|^2, is far below any tolerance used here)."""
    worst = 0.0
    bb = np.sum(b * b, axis=1)
    for i in range(0, len(a), 256):
        x = a[i:i + 256]
        d2 = np.sum(x * x, axis=1)[:, None] + bb[None, :] - 2.0 * (x @ b.T)
        worst = max(worst, float(np.sqrt(max(float(d2.min(axis=1).max()), 0.0))))
    return worst


def _farthest_miss(a, b, tol):
    """max over points of a of the distance to the nearest point of b,
    exact where it is at most tol.  Equal point sets answer 0 at once;
    otherwise only the points of b whose projection on one direction lies
    within tol of a point's are its candidates (a distance is at least the
    difference of projections), and the points with none are measured
    against all of b."""
    if len(a) == len(b) and np.array_equal(a[np.lexsort(a.T)], b[np.lexsort(b.T)]):
        return 0.0
    if not len(a) or not len(b):
        return 0.0 if not len(a) else math.inf
    u = np.array([1.0, 0.6180339887, 0.3819660113])
    u /= np.linalg.norm(u)
    order = np.argsort(b @ u)
    bs = b[order]
    pb = bs @ u
    pa = a @ u
    lo = np.searchsorted(pb, pa - tol, side="left")
    hi = np.searchsorted(pb, pa + tol, side="right")
    width = int((hi - lo).max(initial=0))
    if width > 512:
        return _brute_miss(a, b)
    near = np.full(len(a), math.inf)
    if width:
        for i in range(0, len(a), 4096):
            sl = slice(i, i + 4096)
            idx = lo[sl, None] + np.arange(width)[None, :]
            ok = idx < hi[sl, None]
            idx = np.minimum(idx, len(b) - 1)
            d = np.linalg.norm(a[sl, None, :] - bs[idx], axis=2)
            d[~ok] = math.inf
            near[sl] = d.min(axis=1)
    far = near > tol
    if far.any():
        near[far] = [_brute_miss(a[k:k + 1], b) for k in np.nonzero(far)[0][:64]] + \
            [math.inf] * max(0, int(far.sum()) - 64)
        finite = near[np.isfinite(near)]
        return float(finite.max()) if len(finite) else math.inf
    return float(near.max())


def _grid_step(points: np.ndarray) -> float:
    """The quantization step of decoded Draco points, read off the points:
    the smallest positive difference between coordinate values of one axis
    (Draco dequantizes every axis on one grid of 2^bits - 1 steps over the
    largest range)."""
    best = math.inf
    for k in range(points.shape[1] if points.ndim == 2 else 0):
        u = np.unique(points[:, k])
        if len(u) > 1:
            best = min(best, float(np.diff(u).min()))
    return best


def check_draco_points(res: Result, inp: Asset, out: Asset, R, pivot, local: bool,
                       bounds: bool = True):
    """Draco primitives decoded on both sides (DracoPy): the output's points
    must be the input's rotated (R p in bake mode, R (p - pivot) + pivot in
    local mode, p itself with R = I in root mode) as a set -- Draco's
    edgebreaker may reorder points -- with the same point and face counts.
    Each point must lie within one re-quantization of the output's grid
    (sqrt 3 / 2 of its step, plus float32 rounding) of its counterpart, and
    never further than 2^-9 of the extent.  Where a bake-mode fallback root
    is possible, the unrotated input points are accepted too.  With
    bounds (bake and local modes, where quatrot rewrites them), the
    output's POSITION min/max, where given, are the decoded points' bounds;
    root mode leaves the input's as they were."""
    fallback = not local and _may_fall_back(inp)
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
            if a is None or a == "undecodable":
                res.notes.append(f"mesh {mi} prim {pi}: the input's Draco stream "
                                 f"{'has no data' if a is None else 'does not decode'}: not compared")
                continue
            if b is None or b == "undecodable":
                res.fail(f"mesh {mi} prim {pi} (Draco): the output stream "
                         f"{'has no data' if b is None else 'does not decode'}")
                continue
            (pa, fa), (pb, fb) = a, b
            res.compared += 1
            if len(pa) != len(pb) or fa != fb:
                res.fail(f"mesh {mi} prim {pi} (Draco): {len(pb)} points, {fb} faces; "
                         f"the input has {len(pa)}, {fa}")
                continue
            if not len(pa):
                continue
            wants = [pa @ R.T + ((pivot - R @ pivot) if local else 0)]
            if fallback:
                wants.append(pa)
            best = None
            for want in wants:
                ext = float(np.linalg.norm(want.max(axis=0) - want.min(axis=0)))
                step = min(_grid_step(pb), 2.0 ** -9 * ext)
                tol = math.sqrt(3) / 2 * step + 2 * math.sqrt(3) * float(ulp32(np.abs(want).max())) + 1e-12
                miss = max(_farthest_miss(pb, want, tol), _farthest_miss(want, pb, tol))
                if best is None or miss / tol < best[0] / best[1]:
                    best = (miss, tol)
            miss, tol = best
            if miss > tol:
                res.fail(f"mesh {mi} prim {pi} (Draco, decoded): a point is {miss:.3g} away "
                         f"from the rotated input's (tol {tol:.3g}, the output grid's step)")
            acc = po.get("attributes", {}).get("POSITION")
            if bounds and acc is not None and not out.has_data(acc):
                bo = _bounds(out, acc)
                lo, hi = pb.min(axis=0), pb.max(axis=0)
                btol = ulp32(np.maximum(np.abs(lo), np.abs(hi)))
                if bo is not None and (np.any(np.abs(bo[0] - lo) > btol) or
                                       np.any(np.abs(bo[1] - hi) > btol)):
                    res.fail(f"mesh {mi} prim {pi} (Draco): POSITION min/max {_fmt(bo[0])}..{_fmt(bo[1])} "
                             f"are not the decoded points' bounds {_fmt(lo)}..{_fmt(hi)}")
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
    ap.add_argument("--spin", metavar="AXIS:DEGREES:SECONDS",
                    help="the output has quatrot's --spin animation (AXIS x, y, z or X,Y,Z)")
    args = ap.parse_args(argv)
    spin = None
    if args.spin:
        axis, degrees, seconds = args.spin.rsplit(":", 2)
        named = {"x": (1, 0, 0), "y": (0, 1, 0), "z": (0, 0, 1)}
        spin = (named[axis] if axis in named else parse_vec(axis, 3, "--spin"),
                float(degrees), float(seconds))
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
                                args.draco_bounds, spin=spin)
        print(format_result(res, args.max_report))
        if res.error:
            status = max(status, 3)
        elif res.failures:
            status = max(status, 1)
    return status


if __name__ == "__main__":
    sys.exit(main())
