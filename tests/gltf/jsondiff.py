#!/usr/bin/env python3
"""Structural diff of two glTF JSON documents, as JSON pointers.

usage: jsondiff.py A B [--allow PATTERN]... [--allow-file FILE] [--number-text]
                       [--json]

A and B are .gltf files or .glb files (their JSON chunk).  Every difference
is reported as one change:

  changed  POINTER  a value differs (numbers by value and by kind: 1 and
                    1.0 differ; --number-text compares the number tokens as
                    written, so 0.50 and 0.5 differ too)
  added    POINTER  a member or array element only B has (a whole new
                    subtree is one change)
  removed  POINTER  a member or array element only A has
  order    POINTER  an object whose members common to A and B come in a
                    different order (key order is part of the document)

Arrays are compared by index, so an element inserted before the end shows as
changes of every later element, and only an appended one as "added".

Allow-list patterns are JSON pointers whose segments may be "*" (any one
segment) or "**" (any number of segments, also none), optionally prefixed by
a kind and a colon: "added:/nodes/*", "/accessors/*/min/**",
"changed:/bufferViews/*/byteLength".  With --allow, the exit status is 1 when
some change matches no pattern (those are listed as "not allowed"), else 0.
Without --allow, exit 0 when the documents are equal and 1 when not.
Exit 2 usage or read error.

Also a library: diff(), disallowed(), and byte comparisons of images,
bufferViews and accessors between two worldspace.Asset objects.
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import dataclass

import os
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.dont_write_bytecode = True
import worldspace  # noqa: E402


class NumText(float):
    """A JSON float that remembers how it was written."""
    text: str

    def __new__(cls, text):
        v = float.__new__(cls, float(text))
        v.text = text
        return v


class IntText(int):
    text: str

    def __new__(cls, text):
        v = int.__new__(cls, int(text))
        v.text = text
        return v


def loads(raw: bytes):
    """glTF JSON (a .gltf text or a .glb's JSON chunk), numbers kept as written."""
    if raw[:4] == b"glTF":
        raw = worldspace.parse_container(raw)[3]
    if raw[:3] == b"\xef\xbb\xbf":
        raise ValueError("byte order mark")
    return json.loads(raw.decode("utf-8"), parse_float=NumText, parse_int=IntText,
                      object_pairs_hook=lambda pairs: dict(pairs))


def load(path: str):
    with open(path, "rb") as f:
        return loads(f.read())


def escape(seg) -> str:
    return str(seg).replace("~", "~0").replace("/", "~1")


@dataclass
class Change:
    kind: str       # changed | added | removed | order
    pointer: str
    old: object = None
    new: object = None

    def __str__(self):
        def short(v):
            s = json.dumps(_plain(v), separators=(",", ":"))
            return s if len(s) <= 60 else s[:57] + "..."
        if self.kind == "changed":
            return f"changed {self.pointer or '/'}: {short(self.old)} -> {short(self.new)}"
        if self.kind == "added":
            return f"added   {self.pointer}: {short(self.new)}"
        if self.kind == "removed":
            return f"removed {self.pointer}: {short(self.old)}"
        return (f"order   {self.pointer or '/'}: keys {list(self.old)} -> {list(self.new)}")


def _plain(v):
    if isinstance(v, dict):
        return {k: _plain(x) for k, x in v.items()}
    if isinstance(v, list):
        return [_plain(x) for x in v]
    if isinstance(v, bool) or v is None or isinstance(v, str):
        return v
    if isinstance(v, int):
        return int(v)
    if isinstance(v, float):
        return float(v)
    return v


def _kind(v):
    if isinstance(v, bool):
        return "bool"
    if isinstance(v, int):
        return "int"
    if isinstance(v, float):
        return "float"
    if v is None:
        return "null"
    return type(v).__name__


def _scalar_equal(a, b, number_text):
    if _kind(a) != _kind(b):
        return False
    if isinstance(a, (int, float)) and not isinstance(a, bool):
        if number_text:
            return getattr(a, "text", repr(a)) == getattr(b, "text", repr(b))
        return a == b or (a != a and b != b)
    return a == b


def diff(a, b, number_text: bool = False, pointer: str = "") -> list[Change]:
    out: list[Change] = []
    _diff(a, b, pointer, out, number_text)
    return out


def _diff(a, b, ptr, out, number_text):
    if isinstance(a, dict) and isinstance(b, dict):
        common_a = [k for k in a if k in b]
        common_b = [k for k in b if k in a]
        if common_a != common_b:
            out.append(Change("order", ptr, list(a.keys()), list(b.keys())))
        for k in a:
            p = f"{ptr}/{escape(k)}"
            if k not in b:
                out.append(Change("removed", p, a[k], None))
            else:
                _diff(a[k], b[k], p, out, number_text)
        for k in b:
            if k not in a:
                out.append(Change("added", f"{ptr}/{escape(k)}", None, b[k]))
        return
    if isinstance(a, list) and isinstance(b, list):
        for i in range(min(len(a), len(b))):
            _diff(a[i], b[i], f"{ptr}/{i}", out, number_text)
        for i in range(len(b), len(a)):
            out.append(Change("removed", f"{ptr}/{i}", a[i], None))
        for i in range(len(a), len(b)):
            out.append(Change("added", f"{ptr}/{i}", None, b[i]))
        return
    if isinstance(a, (dict, list)) or isinstance(b, (dict, list)) or \
            not _scalar_equal(a, b, number_text):
        out.append(Change("changed", ptr, a, b))


# --------------------------------------------------------------------------
# Allow-lists

def _split(pointer: str) -> list[str]:
    if pointer == "":
        return []
    if not pointer.startswith("/"):
        raise ValueError(f"not a JSON pointer: {pointer!r}")
    return pointer[1:].split("/")


def _match(pat: list[str], seg: list[str]) -> bool:
    if not pat:
        return not seg
    if pat[0] == "**":
        return any(_match(pat[1:], seg[i:]) for i in range(len(seg) + 1))
    if not seg:
        return False
    if pat[0] != "*" and pat[0] != seg[0]:
        return False
    return _match(pat[1:], seg[1:])


def matches(pattern: str, change: Change) -> bool:
    kind, sep, ptr = pattern.partition(":")
    if not sep or kind not in ("changed", "added", "removed", "order"):
        kind, ptr = None, pattern
    if kind is not None and kind != change.kind:
        return False
    return _match(_split(ptr), _split(change.pointer))


def disallowed(changes: list[Change], patterns: list[str]) -> list[Change]:
    return [c for c in changes if not any(matches(p, c) for p in patterns)]


# --------------------------------------------------------------------------
# Byte comparisons (images, bufferViews, accessors) between two assets

def image_bytes(asset: "worldspace.Asset", i: int) -> bytes:
    img = worldspace._get(asset.arr("images"), i, "/images")
    if "uri" in img:
        return asset.uri_bytes(img["uri"], f"/images/{i}")
    if "bufferView" in img:
        data, _ = asset.view(img["bufferView"])
        return bytes(data)
    raise worldspace.ReadError(f"/images/{i}: neither uri nor bufferView")


def compare_images(inp, out) -> list[str]:
    """Every image of OUT byte-identical to the image of the same index in INP."""
    problems = []
    ni, no = len(inp.arr("images")), len(out.arr("images"))
    if ni != no:
        problems.append(f"{ni} images in the input, {no} in the output")
    for i in range(min(ni, no)):
        try:
            a = image_bytes(inp, i)
        except (worldspace.ReadError, worldspace.Skip):
            # an input image that cannot be read (a quirk): the output's
            # reference must then be unchanged, which the JSON diff checks
            continue
        try:
            b = image_bytes(out, i)
        except (worldspace.ReadError, worldspace.Skip) as e:
            problems.append(f"/images/{i}: output image cannot be read: {e}")
            continue
        if a != b:
            problems.append(f"/images/{i}: {len(a)} bytes in the input, {len(b)} different "
                            f"bytes in the output (first difference at byte {_first_diff(a, b)})")
    return problems


def _first_diff(a: bytes, b: bytes) -> int:
    for i, (x, y) in enumerate(zip(a, b)):
        if x != y:
            return i
    return min(len(a), len(b))


def compare_views(inp, out, indices=None) -> list[str]:
    """bufferViews (all, or the given indices) byte-identical in content."""
    problems = []
    n = len(inp.arr("bufferViews"))
    for i in (range(n) if indices is None else indices):
        try:
            a, _ = inp.view(i)
        except worldspace.Skip:
            continue
        try:
            b, _ = out.view(i)
        except (worldspace.ReadError, worldspace.Skip) as e:
            problems.append(f"/bufferViews/{i}: output cannot be read: {e}")
            continue
        if bytes(a) != bytes(b):
            problems.append(f"/bufferViews/{i}: bytes differ (first at {_first_diff(a, b)}, "
                            f"lengths {len(a)} and {len(b)})")
    return problems


def compare_accessors(inp, out, indices) -> list[str]:
    """Accessors' stored values (type and every component) identical."""
    import numpy as np
    problems = []
    for i in indices:
        try:
            a = inp.raw(i)
        except worldspace.Skip:
            continue
        try:
            b = out.raw(i)
        except (worldspace.ReadError, worldspace.Skip, IndexError) as e:
            problems.append(f"/accessors/{i}: output cannot be read: {e}")
            continue
        if a.dtype != b.dtype or a.shape != b.shape:
            problems.append(f"/accessors/{i}: {a.dtype}{list(a.shape)} became {b.dtype}{list(b.shape)}")
        elif not np.array_equal(a.view(np.uint8) if a.dtype.kind == "f" else a,
                                b.view(np.uint8) if b.dtype.kind == "f" else b):
            rows = np.nonzero(np.any(a != b, axis=1))[0]
            r = int(rows[0]) if len(rows) else 0
            problems.append(f"/accessors/{i}: values changed (element {r}: "
                            f"{a[r].tolist()} -> {b[r].tolist()})")
    return problems


def _primitive_attributes(asset, name: str):
    """(mesh, primitive, accessor) of every primitive's attribute NAME."""
    for mi, m in enumerate(asset.json.get("meshes", [])):
        for pi, p in enumerate(m.get("primitives", [])):
            acc = p.get("attributes", {}).get(name)
            if isinstance(acc, int):
                yield mi, pi, acc


def compare_tangent_w(inp, out) -> list[str]:
    """TANGENT w (the handedness) is never rotated: in every mode each
    primitive's stored w is the input's, byte for byte where the storage
    type stayed the same, and equal in value where it was widened."""
    import numpy as np
    problems = []
    mo = out.json.get("meshes", [])
    for mi, pi, acc in _primitive_attributes(inp, "TANGENT"):
        try:
            oacc = mo[mi]["primitives"][pi]["attributes"]["TANGENT"]
        except (IndexError, KeyError, TypeError):
            problems.append(f"/meshes/{mi}/primitives/{pi}: TANGENT missing in the output")
            continue
        if not inp.has_data(acc) or not out.has_data(oacc):
            continue                        # Draco without fallback data
        try:
            a, b = inp.raw(acc), out.raw(oacc)
        except worldspace.Skip:
            continue
        except (worldspace.ReadError, IndexError) as e:
            problems.append(f"/accessors/{oacc}: output cannot be read: {e}")
            continue
        if a.shape[1] < 4 or b.shape != a.shape:
            if b.shape[0] != a.shape[0] or b.shape[1] < 4:
                problems.append(f"/accessors/{oacc}: TANGENT shape {list(b.shape)}, "
                                f"input {list(a.shape)}")
            continue
        if a.dtype == b.dtype:
            same = a[:, 3].tobytes() == b[:, 3].tobytes()
        else:
            same = np.array_equal(inp.floats(acc)[:, 3], out.floats(oacc)[:, 3])
        if not same:
            fa, fb = inp.floats(acc)[:, 3], out.floats(oacc)[:, 3]
            rows = np.nonzero(fa != fb)[0]
            r = int(rows[0]) if len(rows) else 0
            problems.append(f"/accessors/{oacc}: TANGENT w changed ({len(rows)} of {len(fa)}; "
                            f"element {r}: {fa[r]:.6g} -> {fb[r]:.6g})")
    return problems


def _stored_units(v, dtype):
    """A JSON min/max number as the accessor stores it (float32 read back
    as float32; integers as they are)."""
    import numpy as np
    return np.float32(v) if dtype.kind == "f" else v


def compare_position_bounds(inp, out, changed_only: bool = True) -> list[str]:
    """POSITION min/max of the output recomputed from its stored values
    (DESIGN.md 3, bake rule 9): equal to the smallest and largest stored
    value of each component (float32: read back as float32; integers: in
    their stored units), also where sparse values overlay the base.
    Accessors whose values are the input's and whose input bounds were
    already stale are left out when changed_only is set (quirk inputs that
    quatrot did not touch); Draco primitives without data are checked with
    their decoded points elsewhere."""
    import numpy as np
    problems = []
    accs = sorted({acc for _, _, acc in _primitive_attributes(out, "POSITION")})
    in_of = {}
    mi_in = inp.json.get("meshes", [])
    for mi, pi, oacc in _primitive_attributes(out, "POSITION"):
        try:
            in_of[oacc] = mi_in[mi]["primitives"][pi]["attributes"]["POSITION"]
        except (IndexError, KeyError, TypeError):
            pass
    for oacc in accs:
        a = out.json["accessors"][oacc]
        if not out.has_data(oacc):
            continue
        try:
            vals = out.raw(oacc)[:, :3]
        except worldspace.Skip:
            continue
        except (worldspace.ReadError, IndexError) as e:
            problems.append(f"/accessors/{oacc}: cannot be read: {e}")
            continue
        if not len(vals):
            continue
        lo, hi = vals.min(axis=0), vals.max(axis=0)
        if "min" not in a or "max" not in a:
            iacc = in_of.get(oacc)
            if iacc is not None and all(k in inp.json["accessors"][iacc] for k in ("min", "max")):
                problems.append(f"/accessors/{oacc}: POSITION min/max dropped")
            continue
        got_lo = np.array([_stored_units(v, vals.dtype) for v in a["min"][:3]])
        got_hi = np.array([_stored_units(v, vals.dtype) for v in a["max"][:3]])
        if np.array_equal(got_lo, lo) and np.array_equal(got_hi, hi):
            continue
        iacc = in_of.get(oacc)
        if changed_only and iacc is not None and inp.has_data(iacc):
            try:
                ivals = inp.raw(iacc)
                ia = inp.json["accessors"][iacc]
                if ivals.dtype == out.raw(oacc).dtype and np.array_equal(ivals[:, :3], vals) and \
                        (ia.get("min"), ia.get("max")) == (a.get("min"), a.get("max")):
                    continue                # untouched, stale in the input already
            except (worldspace.Skip, worldspace.ReadError):
                pass
        problems.append(f"/accessors/{oacc}: POSITION min {a['min'][:3]} max {a['max'][:3]}, "
                        f"but the stored values span {lo.tolist()} .. {hi.tolist()}")
    return problems


def geometry_accessors(asset, mode: str) -> set[int]:
    """Accessors a rotation may legitimately change in MODE (bake/local)."""
    j = asset.json
    out: set[int] = set()
    for m in j.get("meshes", []):
        for p in m.get("primitives", []):
            for name in ("POSITION", "NORMAL", "TANGENT"):
                if name in p.get("attributes", {}):
                    out.add(p["attributes"][name])
                for t in p.get("targets", []):
                    if name in t:
                        out.add(t[name])
    if mode == "bake":
        for s in j.get("skins", []):
            if "inverseBindMatrices" in s:
                out.add(s["inverseBindMatrices"])
        for a in j.get("animations", []):
            smp = a.get("samplers", [])
            for ch in a.get("channels", []):
                path = ch.get("target", {}).get("path")
                if path in ("translation", "rotation", "scale", "pointer"):
                    s = ch.get("sampler")
                    if isinstance(s, int) and 0 <= s < len(smp) and "output" in smp[s]:
                        out.add(smp[s]["output"])
        for n in j.get("nodes", []):
            gi = n.get("extensions", {}).get("EXT_mesh_gpu_instancing", {})
            for name, acc in gi.get("attributes", {}).items():
                if name in ("TRANSLATION", "ROTATION", "SCALE"):
                    out.add(acc)
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--allow", action="append", default=[])
    ap.add_argument("--allow-file")
    ap.add_argument("--number-text", action="store_true")
    ap.add_argument("--json", action="store_true", help="print the changes as JSON")
    args = ap.parse_args(argv)
    pats = list(args.allow)
    if args.allow_file:
        with open(args.allow_file) as f:
            pats += [ln.strip() for ln in f if ln.strip() and not ln.startswith("#")]
    try:
        a, b = load(args.a), load(args.b)
    except (OSError, ValueError, worldspace.ReadError) as e:
        print(f"jsondiff.py: {e}", file=sys.stderr)
        return 2
    changes = diff(a, b, args.number_text)
    bad = disallowed(changes, pats) if pats else changes
    if args.json:
        print(json.dumps([{"kind": c.kind, "pointer": c.pointer,
                           "allowed": c not in bad} for c in changes], indent=1))
    else:
        for c in changes:
            mark = "" if not pats else ("  " if c not in bad else "! ")
            print(mark + str(c))
        if pats:
            print(f"{len(changes)} changes, {len(bad)} not allowed")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
