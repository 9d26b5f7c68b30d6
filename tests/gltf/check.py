#!/usr/bin/env python3
"""Independent corpus check of quatrot's glTF / GLB rotation.

usage: check.py QUATROT_BINARY [--corpus DIR] [--allow-unsupported]
                [-j N] [--timeout S] [--only REGEX] [--modes bake,root,local]
                [--no-bad] [--no-validator] [--no-validate-inputs] [--keep DIR] [-v]

DIR defaults to ../shared/corpus next to the repository.  Every valid asset
under DIR/gltf (.gltf and .glb, gltf/quirks included) is rotated by
QUATROT_BINARY in each mode (bake, root, local) with each rotation

    z:90       -r z:90
    general    -r 1,2,3:37 -p 0.5,-1,2
    align      --align z:y

into a fresh folder (.gltf -> .gltf, .glb -> .glb, and, for the assets
CONVERSIONS names, .gltf -> .glb runs with -t glb); quatrot must write the
buffers and images a .gltf output refers to next to it itself.  Each output
is then judged by tools that share nothing with quatrot:

  run        exit 0, nothing on stdout, stderr lines start with "quatrot: ",
             the output folder holds the output and the files it refers to
             and nothing else, the input and its folder are unchanged
  validator  Khronos glTF-Validator (validate.js): every error or warning
             (code, JSON pointer) on the output was already on the input
  world      worldspace.py: bake and root modes, world-space positions,
             normals, tangents (and their w), cameras and lights of every
             scene at the static pose and at sampled animation times =
             R (x - p) + p, within DESIGN.md 4's bounds (1 ulp of each
             vector's norm for rotated float32 data, plus the derived
             rounding of the node transforms quatrot wrote; stored values
             exact under a signed permutation); meshes no scene uses:
             rotated in bake mode, unchanged in root mode; local mode: each
             mesh's data = R (v - p) + p, directions R n, to the same bounds;
             Draco primitives: both streams decoded (DracoPy), point sets
             within the output grid's step, in every mode
  json       jsondiff.py: only the members the mode may change changed (key
             order included), per the allow-lists below; root mode adds
             exactly one root node per scene, parent of the old roots
  bytes      images byte-identical; accessors a mode must not touch
             (root: all; bake: all but geometry, skins and node animation
             outputs; local: all but mesh geometry) have identical values;
             TANGENT w as it was, in every mode
  bounds     bake and local: POSITION min/max equal to the smallest and
             largest stored values, recomputed here (not only by the
             validator: --no-validator keeps this check)
  verify     bake and root, where everything above passed and compared
             something: the same run
             with --verify exits 0 and prints its one line ending "passed"
             (quatrot's own certificate must agree with these checks)

A case that compares nothing in world space or mesh data (an asset without
meshes, cameras or lights) is a visible skip, "compared nothing", never a
pass; the summary line counts skips by reason.  Cases listed in
EXPECTED_FAILURES fail through a known product bug: shown as "xfail" with
the reason, counted as skipped; one that passes fails the run.

Exit 3 from quatrot on a valid asset is accepted (counted as skipped) only
for EXT_meshopt_compression data; an asset with extensionsRequired is rerun
with --allow-unknown once if quatrot refuses it with exit 3.

Every file under DIR/bad/gltf (.gltf / .glb) must be refused (in bake mode
with -r z:90 and in root mode with -r 1,2,3:37): exit 1 or 3, a message
starting with "quatrot: " that names a JSON pointer or a byte offset, nothing
on stdout and no output file.

While quatrot answers "glTF and GLB are not supported by this version"
(exit 3) the check reports "not supported yet" and counts every case as
skipped: exit 1, unless --allow-unsupported is given (exit 0).  The inputs
are still validated and read, to show the harness itself works.

One line per case, then "gltf: N passed, M failed[, K skipped (N1 reason,
...)]"; when DIR does not exist, "gltf: 0 passed, 0 failed, 1 suite skipped:
DIR absent".  DracoPy must be installed (make deps-python).  Exit status 1 if
anything failed, 0 otherwise (also when DIR does not exist).
"""

from __future__ import annotations

import argparse
import concurrent.futures
import hashlib
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.dont_write_bytecode = True

import jsondiff  # noqa: E402
import worldspace as ws  # noqa: E402

REPO = os.path.dirname(os.path.dirname(HERE))
DEFAULT_CORPUS = os.path.join(REPO, "..", "shared", "corpus")
UNSUPPORTED = "not supported by this version"

# --------------------------------------------------------------------------
# Rotations, computed here from the option text (quatrot's own --print is
# not used as a reference)

AXES = {"x": (1, 0, 0), "y": (0, 1, 0), "z": (0, 0, 1),
        "-x": (-1, 0, 0), "-y": (0, -1, 0), "-z": (0, 0, -1)}


def _axis(text):
    if text in AXES:
        return np.array(AXES[text], dtype=float)
    v = np.array([float(x) for x in text.split(",")], dtype=float)
    if v.shape != (3,) or not np.any(v):
        raise ValueError(f"bad axis {text!r}")
    return v


quat_axis_angle = ws.quat_axis_angle
qmul = ws.qmul


def quat_align(frm, to):
    a = _axis(frm)
    b = _axis(to)
    a, b = a / np.linalg.norm(a), b / np.linalg.norm(b)
    c = np.cross(a, b)
    d = float(np.dot(a, b))
    if np.linalg.norm(c) < 1e-12:
        if d > 0:
            return np.array([1.0, 0, 0, 0])
        e = np.eye(3)[int(np.argmin(np.abs(a)))]
        ax = np.cross(a, e)
        return quat_axis_angle(ax, 180)
    return quat_axis_angle(c, math.degrees(math.atan2(np.linalg.norm(c), d)))


def rotation_of(args: list[str]):
    """(q (w, x, y, z), pivot) of quatrot rotation options (the subset used)."""
    q = np.array([1.0, 0, 0, 0])
    pivot = np.zeros(3)
    i = 0
    while i < len(args):
        a = args[i]
        if a in ("-r", "--rotate"):
            axis, _, ang = args[i + 1].rpartition(":")
            m = re.fullmatch(r"([-+0-9.eE]+)\s*(deg|rad|turn)?", ang)
            deg = float(m.group(1)) * {"deg": 1, None: 1, "rad": 180 / math.pi,
                                         "turn": 360}[m.group(2)]
            q = qmul(quat_axis_angle(_axis(axis), deg), q)
            i += 2
        elif a == "--align":
            frm, _, to = args[i + 1].partition(":")
            q = qmul(quat_align(frm, to), q)
            i += 2
        elif a in ("-q", "--quat"):
            w = np.array([float(x) for x in args[i + 1].split(",")])
            q = qmul(w / np.linalg.norm(w), q)
            i += 2
        elif a in ("-p", "--pivot"):
            pivot = np.array([float(x) for x in args[i + 1].split(",")])
            i += 2
        else:
            i += 1
    return q, pivot


ROTATIONS = [
    ("z:90", ["-r", "z:90"]),
    ("1,2,3:37@0.5,-1,2", ["-r", "1,2,3:37", "-p", "0.5,-1,2"]),
    ("align-z:y", ["--align", "z:y"]),
]
MODES = ("bake", "root", "local")
# Cases that fail through a known product bug, each with its reason: shown
# as "xfail" and counted in the summary line; one that passes is a failure
# (remove it here).  (asset path under DIR, mode, rotation index)
EXPECTED_FAILURES: dict[tuple[str, str, int], str] = {}
# (asset path under DIR/gltf, mode, rotation index): .gltf -> .glb with -t glb
CONVERSIONS = [("box-textured-specgloss/BoxTextured.gltf", "bake", 0),
               ("box/glTF/Box.gltf", "root", 1),
               ("meshopt-fallback/meshopt-fallback.gltf", "bake", 1),  # synthetic
               ("data-uris/data-uris.gltf", "bake", 0)]  # synthetic

# --------------------------------------------------------------------------
# What each mode may change in the JSON (jsondiff patterns)

STORAGE = [
    "/accessors/*/min", "/accessors/*/min/**", "/accessors/*/max", "/accessors/*/max/**",
    "added:/accessors/*", "added:/bufferViews/*", "added:/buffers/*",
    "added:/accessors", "added:/bufferViews", "added:/buffers",
    "/accessors/*/bufferView", "/accessors/*/byteOffset",
    "/accessors/*/componentType", "/accessors/*/normalized",
    "/accessors/*/sparse/*/bufferView", "/accessors/*/sparse/*/byteOffset",
    "/bufferViews/*/byteLength", "/bufferViews/*/byteOffset", "/bufferViews/*/byteStride",
    "/bufferViews/*/buffer",
    "/bufferViews/*/extensions/EXT_meshopt_compression/byteLength",
    "/bufferViews/*/extensions/EXT_meshopt_compression/byteOffset",
    "/bufferViews/*/extensions/EXT_meshopt_compression/buffer",
    "/buffers/*/byteLength", "changed:/buffers/*/uri",
    "/extensionsUsed", "/extensionsUsed/**", "/extensionsRequired", "/extensionsRequired/**",
    "changed:/meshes/*/primitives/*/attributes/*",
    "changed:/meshes/*/primitives/*/targets/*/*",
    "changed:/meshes/*/primitives/*/extensions/KHR_draco_mesh_compression/bufferView",
]
BAKE = STORAGE + [
    "/nodes/*/translation", "/nodes/*/translation/**", "/nodes/*/rotation", "/nodes/*/rotation/**",
    "/nodes/*/scale", "/nodes/*/scale/**", "/nodes/*/matrix", "/nodes/*/matrix/**",
    "added:/nodes/*", "/nodes/*/children", "/nodes/*/children/**",
    "removed:/nodes/*/mesh", "removed:/nodes/*/weights", "removed:/nodes/*/skin",
    "removed:/nodes/*/camera", "removed:/nodes/*/extensions",
    "removed:/nodes/*/extensions/KHR_lights_punctual",
    "changed:/nodes/*/extensions/EXT_mesh_gpu_instancing/attributes/*",
    "/skins/*/inverseBindMatrices",
    "changed:/animations/*/samplers/*/output", "added:/animations/*/samplers/*",
    "changed:/animations/*/channels/*/sampler", "changed:/animations/*/channels/*/target/node",
]
ROOT = ["added:/nodes", "added:/nodes/*", "/scenes/*/nodes", "/scenes/*/nodes/**",
        "/nodes/*/children", "/nodes/*/children/**"]
LOCAL = STORAGE
CONVERT = ["/buffers/**", "removed:/buffers/*", "/bufferViews/*/buffer", "/bufferViews/*/byteOffset",
           "added:/bufferViews/*", "added:/bufferViews",
           "removed:/images/*/uri", "added:/images/*/bufferView", "added:/images/*/mimeType"]
ALLOW = {"bake": BAKE, "root": ROOT, "local": LOCAL}

POINTER_RE = re.compile(
    r"(?:^|[^\w/.])/(?:accessors|animations|asset|buffers|bufferViews|cameras|images|materials|"
    r"meshes|nodes|samplers|scenes?|skins|textures|extensions(?:Used|Required)?|extras)\b"
    r"|JSON pointer|pointer \"\"|\(root\)")
OFFSET_RE = re.compile(r"\b(?:byte|bytes|offset)\s+\d+|\boffset\s*[=:]?\s*\d+|\bat byte\b", re.I)


# --------------------------------------------------------------------------
# Cases

@dataclass
class Case:
    asset: str          # path relative to the corpus folder
    mode: str
    rot: int            # index into ROTATIONS
    to_glb: bool = False
    bad: bool = False

    @property
    def name(self):
        r = ROTATIONS[self.rot][0]
        extra = " -t glb" if self.to_glb else ""
        return f"{self.asset} {self.mode} {r}{extra}"


@dataclass
class Outcome:
    case: Case
    status: str = "ok"          # ok | fail | skip | unsupported
    problems: list = field(default_factory=list)
    notes: list = field(default_factory=list)
    output: str | None = None   # kept for the validator
    message: str = ""


def sha(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        h.update(f.read())
    return h.hexdigest()


def folder_state(d):
    out = {}
    for root, _, files in os.walk(d):
        for f in files:
            p = os.path.join(root, f)
            out[os.path.relpath(p, d)] = sha(p)
    return out


def referenced_files(doc) -> set[str]:
    import urllib.parse
    refs = set()
    for kind in ("buffers", "images"):
        for b in doc.get(kind, []):
            uri = b.get("uri")
            if isinstance(uri, str) and not uri.startswith("data:"):
                refs.add(os.path.normpath(urllib.parse.unquote(uri)))
    return refs


def run_quatrot(binary, args, timeout):
    try:
        p = subprocess.run([binary, *args], capture_output=True, timeout=timeout,
                           stdin=subprocess.DEVNULL)
    except subprocess.TimeoutExpired:
        return None, b"", b"timeout"
    return p.returncode, p.stdout, p.stderr


def uses_meshopt(doc):
    return "EXT_meshopt_compression" in doc.get("extensionsUsed", [])


def run_case(binary, corpus, case: Case, work: str, timeout: float) -> Outcome:
    oc = Outcome(case)
    src = os.path.join(corpus, case.asset)
    ext = ".glb" if case.to_glb or src.endswith(".glb") else ".gltf"
    outdir = tempfile.mkdtemp(prefix="case-", dir=work)
    out = os.path.join(outdir, os.path.splitext(os.path.basename(src))[0] + ext)
    rot_args = ROTATIONS[case.rot][1]
    args = [src, *rot_args, "-m", case.mode, "-o", out] + (["-t", "glb"] if case.to_glb else [])
    before = folder_state(os.path.dirname(src))
    rc, so, se = run_quatrot(binary, args, timeout)
    err = se.decode("utf-8", "replace")
    in_doc = ws.read_json_file(src) if not case.bad else None
    if rc == 3 and UNSUPPORTED in err:
        oc.status, oc.message = "unsupported", err.strip().splitlines()[0] if err.strip() else ""
        return oc
    if rc == 3 and not case.bad and in_doc.get("extensionsRequired"):
        oc.notes.append("refused with exit 3; rerun with --allow-unknown")
        args = args + ["--allow-unknown"]
        rc, so, se = run_quatrot(binary, args, timeout)
        err = se.decode("utf-8", "replace")
    after = folder_state(os.path.dirname(src))
    if before != after:
        oc.problems.append("the input's folder changed")
    if rc is None:
        oc.problems.append(f"timeout after {timeout} s")
    elif rc < 0:
        oc.problems.append(f"killed by signal {-rc}")
    left = sorted(os.listdir(outdir))
    if so:
        oc.problems.append(f"{len(so)} bytes on stdout")
    bad_lines = [ln for ln in err.splitlines() if ln and not ln.startswith("quatrot: ")]
    if bad_lines:
        oc.problems.append(f"stderr line not starting with 'quatrot: ': {bad_lines[0]!r}")
    if "runtime error:" in err or "AddressSanitizer" in err or "LeakSanitizer" in err:
        oc.problems.append("sanitizer report: " + err.strip().splitlines()[0])

    if case.bad:
        if rc not in (1, 3):
            oc.problems.append(f"exit {rc}, expected 1 or 3 (must be refused)")
        first = err.strip().splitlines()[0] if err.strip() else ""
        if not first.startswith("quatrot: "):
            oc.problems.append("no message starting with 'quatrot: '")
        else:
            msg = first[len("quatrot: "):]
            if msg.startswith(src + ":"):
                msg = msg[len(src) + 1:]
            if not (POINTER_RE.search(msg) or OFFSET_RE.search(msg)):
                oc.problems.append(f"message names no JSON pointer or byte offset: {first!r}")
        if left:
            oc.problems.append(f"output folder not empty: {left}")
        oc.message = err.strip().splitlines()[0] if err.strip() else ""
        oc.status = "fail" if oc.problems else "ok"
        shutil.rmtree(outdir, ignore_errors=True)
        return oc

    if rc == 3 and uses_meshopt(in_doc):
        if left:
            oc.problems.append(f"exit 3 but files were written: {left}")
        oc.status = "fail" if oc.problems else "skip"
        oc.message = "meshopt refused (exit 3): " + (err.strip().splitlines()[0] if err.strip() else "")
        shutil.rmtree(outdir, ignore_errors=True)
        return oc
    if rc != 0:
        oc.problems.append(f"exit {rc}: " + (err.strip().splitlines()[0] if err.strip() else "(no message)"))
        oc.status = "fail"
        shutil.rmtree(outdir, ignore_errors=True)
        return oc
    if err.strip():
        oc.notes.append("stderr: " + err.strip().splitlines()[0])
    if not os.path.exists(out):
        oc.problems.append("exit 0 but no output file")
        oc.status = "fail"
        return oc
    try:
        ia = ws.Asset(src)
        oa = ws.Asset(out)
    except (ws.ReadError, OSError) as e:
        oc.problems.append(f"output cannot be read: {e}")
        oc.status = "fail"
        return oc
    if (oa.kind == "glb") != (ext == ".glb"):
        oc.problems.append(f"output is {oa.kind}, expected {ext[1:]}")
    # the output folder: the output and what it refers to, nothing else
    refs = referenced_files(oa.json)
    present = {os.path.normpath(p) for p in folder_state(outdir)}
    extra = present - refs - {os.path.basename(out)}
    if extra:
        oc.problems.append(f"stray files next to the output: {sorted(extra)}")
    missing = {r for r in refs if not os.path.exists(os.path.join(outdir, r))}
    in_missing = {r for r in referenced_files(ia.json)
                  if not os.path.exists(os.path.join(os.path.dirname(src), r))}
    if missing - in_missing:
        oc.problems.append(f"referenced files missing next to the output: {sorted(missing - in_missing)}")
    check_json(oc, src, out, ia, oa, case)
    check_bytes(oc, ia, oa, case)
    compared = check_world(oc, ia, oa, case)
    if not oc.problems and compared and case.mode != "local":
        check_verify(oc, binary, args, out, work, timeout)
    oc.output = out
    if oc.problems:
        oc.status = "fail"
    elif not compared:
        # nothing was compared in world space or in the mesh data: a visible
        # skip with its reason, never a pass
        oc.status = "skip"
        why = [n for n in oc.notes if "skipped" in n]
        oc.message = "compared nothing" + (f" ({why[0]})" if why else "")
    else:
        oc.status = "ok"
    return oc


def check_verify(oc, binary, args, out, work, timeout):
    """What passed the checks above passes quatrot's own --verify: the same
    run again into another folder, exit 0 and one line saying passed."""
    outdir = tempfile.mkdtemp(prefix="verify-", dir=work)
    again = os.path.join(outdir, os.path.basename(out))
    vargs = [again if a == out else a for a in args] + ["--verify"]
    rc, so, se = run_quatrot(binary, vargs, timeout)
    lines = so.decode("utf-8", "replace").splitlines()
    if rc != 0 or len(lines) != 1 or not lines[0].startswith("verify ") or \
            not lines[0].endswith("; passed"):
        first = se.decode("utf-8", "replace").strip().splitlines()
        oc.problems.append(f"--verify: exit {rc}, printed {lines!r}"
                           + (f": {first[0]}" if first else ""))
    shutil.rmtree(outdir, ignore_errors=True)


def check_json(oc, src, out, ia, oa, case):
    try:
        a, b = jsondiff.load(src), jsondiff.load(out)
    except (ValueError, ws.ReadError) as e:
        oc.problems.append(f"json: cannot load: {e}")
        return
    changes = jsondiff.diff(a, b)
    pats = list(ALLOW[case.mode]) + (CONVERT if case.to_glb else []) + \
        recoded_meshopt(oa, case.mode)
    for c in jsondiff.disallowed(changes, pats)[:8]:
        oc.problems.append(f"json: not allowed in {case.mode} mode: {c}")
    if case.mode == "root":
        check_root_structure(oc, a, b)
    if fallback_buffers(a) != fallback_buffers(b):
        oc.problems.append("json: a meshopt fallback buffer without uri changed: "
                           f"{fallback_buffers(a)} -> {fallback_buffers(b)}")


def recoded_meshopt(oa, mode):
    """What else may change in an EXT_meshopt_compression view that holds
    rotated geometry (the output's geometry accessors name it), as it may
    in an accessor: its stream is encoded again in place, so the stream's
    byteStride changes with the data's (widened to float) and its filter
    goes (undone by the decoder, and the world check decodes the new
    stream without it).  Other views, and root mode, get nothing more."""
    if mode == "root":
        return []
    accs = oa.json.get("accessors", [])
    views = set()
    for i in jsondiff.geometry_accessors(oa, mode):
        if not isinstance(i, int) or not 0 <= i < len(accs):
            continue
        views.add(accs[i].get("bufferView"))
        views.add(accs[i].get("sparse", {}).get("values", {}).get("bufferView"))
    ext = "extensions/EXT_meshopt_compression"
    return [p for v in sorted(x for x in views if isinstance(x, int))
            for p in (f"changed:/bufferViews/{v}/{ext}/byteStride",
                      f"removed:/bufferViews/{v}/{ext}/filter")]


def fallback_buffers(doc):
    """The EXT_meshopt_compression fallback buffers without uri, which are
    never read and stay as they are."""
    return [bf for bf in doc.get("buffers", []) if "uri" not in bf and
            bf.get("extensions", {}).get("EXT_meshopt_compression", {}).get("fallback")]


def check_root_structure(oc, a, b):
    """One new root per scene, parent of the old roots; except that a
    skinned-mesh root with the identity transform may stay a scene root
    (skinned vertices ignore their node's transform, and the validator
    warns when such a node gets a parent), its children then under one
    new node inserted below it."""
    n_in = len(a.get("nodes", []))
    an, bn = a.get("nodes", []), b.get("nodes", [])
    sa, sb = a.get("scenes", []), b.get("scenes", [])
    ident = {"translation": [0, 0, 0], "rotation": [0, 0, 0, 1], "scale": [1, 1, 1],
             "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]}
    inserted = set()
    for si, (x, y) in enumerate(zip(sa, sb)):
        xn, yn = x.get("nodes", []), y.get("nodes", [])
        if not xn:
            if yn != x.get("nodes", yn):
                oc.problems.append(f"root: /scenes/{si}/nodes changed in a scene without nodes")
            continue
        kept = [n for n in yn if isinstance(n, int) and n < n_in]
        new = [n for n in yn if not (isinstance(n, int) and n < n_in)]
        for n in kept:
            node = an[n]
            if not ("skin" in node and "mesh" in node and
                    all(node.get(k, v) == v for k, v in ident.items())):
                oc.problems.append(f"root: old root {n} of scene {si} kept, "
                                   "but it is not an identity skinned mesh")
            kids = an[n].get("children", [])
            if kids:
                got = bn[n].get("children", [])
                if (len(got) != 1 or got[0] < n_in or
                        bn[got[0]].get("children", []) != kids):
                    oc.problems.append(f"root: kept root {n}: children {got}, not one "
                                       f"new node holding {kids}")
                else:
                    inserted.add(got[0])
        moved = [n for n in xn if n not in kept]
        if moved or not kept:
            if len(new) != 1 or not isinstance(new[0], int):
                oc.problems.append(f"root: /scenes/{si}/nodes is {yn}, not one new root")
                continue
            kids = bn[new[0]].get("children", [])
            if kids != moved:
                oc.problems.append(f"root: the new root of scene {si} has children {kids}, "
                                   f"not the old roots {moved}")
            inserted.add(new[0])
    added = len(bn) - n_in
    if added != len(inserted):
        oc.problems.append(f"root: {added} nodes added, {len(inserted)} accounted for")


def check_bytes(oc, ia, oa, case):
    try:
        for p in jsondiff.compare_images(ia, oa):
            oc.problems.append("bytes: " + p)
        n = len(ia.arr("accessors"))
        if case.mode == "root":
            keep = range(n)
        else:
            geo = jsondiff.geometry_accessors(ia, case.mode)
            keep = [i for i in range(n) if i not in geo]
        for p in jsondiff.compare_accessors(ia, oa, keep)[:5]:
            oc.problems.append("bytes: untouched accessor changed: " + p)
        for p in jsondiff.compare_tangent_w(ia, oa)[:5]:
            oc.problems.append("bytes: " + p)
        if case.mode != "root":
            # root mode leaves every accessor as it was (checked above)
            for p in jsondiff.compare_position_bounds(ia, oa)[:5]:
                oc.problems.append("bounds: " + p)
    except (ws.ReadError, ws.Skip) as e:
        oc.problems.append(f"bytes: {e}")


def check_world(oc, ia, oa, case) -> int:
    """The world-space (bake, root) or mesh-data (local) check; returns the
    number of comparisons made."""
    q, p = rotation_of(ROTATIONS[case.rot][1])
    if case.mode == "local":
        res = ws.compare_local(ia, oa, q, p, name=case.name)
    else:
        res = ws.compare_world(ia, oa, q, p, anim=True,
                               unused="rotated" if case.mode == "bake" else "same",
                               name=case.name, draco=case.mode,
                               rounded_data=case.mode == "bake")
    if res.error:
        oc.problems.append(f"world: {res.error}")
    shown = [f for f in res.failures if f is not None]
    for f in shown[:4]:
        oc.problems.append("world: " + f)
    if len(res.failures) > 4:
        oc.problems.append(f"world: ... {len(res.failures) - 4} more mismatches")
    in_notes = {n[len("input: "):] for n in res.notes if n.startswith("input: ")}
    for n in res.notes:
        if n.startswith("output: ") and n[len("output: "):] not in in_notes \
                and "differs from the uncompressed fallback" in n:
            oc.problems.append("world: " + n)
        else:
            oc.notes.append("world: " + n)
    oc.notes.append(f"world: {res.compared} comparisons over {res.poses} poses, "
                    f"worst {res.max_err:.3g} of tolerance")
    return res.compared


# --------------------------------------------------------------------------
# Validator

def validator_ok():
    return shutil.which("node") and os.path.isdir(os.path.join(HERE, "node_modules", "gltf-validator"))


def validate(paths: list[str], timeout=600) -> dict[str, dict]:
    if not paths:
        return {}
    p = subprocess.run(["node", os.path.join(HERE, "validate.js"), *paths],
                       capture_output=True, text=True, timeout=timeout)
    out = {}
    lines = [ln for ln in p.stdout.splitlines() if ln.strip()]
    if len(paths) == 1:
        r = json.loads(p.stdout)
        out[r["file"]] = r
    else:
        for ln in lines:
            r = json.loads(ln)
            out[r["file"]] = r
    return out


def issue_set(rep, severities=(0, 1)):
    return {(i["code"], i.get("pointer", i.get("offset"))) for i in rep.get("issues", [])
            if i["severity"] in severities}


# --------------------------------------------------------------------------
# Driver

def list_assets(corpus, sub, only):
    root = os.path.join(corpus, sub)
    found = []
    for d, _, files in os.walk(root):
        for f in files:
            if f.endswith((".gltf", ".glb")):
                rel = os.path.relpath(os.path.join(d, f), corpus)
                if only is None or re.search(only, rel):
                    found.append(rel)
    return sorted(found)


def asset_job(binary, corpus, asset, cases, timeout, use_validator, keep):
    """All cases of one asset, then one validator run over input + outputs."""
    work = tempfile.mkdtemp(prefix="quatrot-gltf-")
    outs = [run_case(binary, corpus, c, work, timeout) for c in cases]
    try:
        if use_validator and any(o.output for o in outs) and not any(o.status == "unsupported" for o in outs):
            src = os.path.join(corpus, asset)
            reps = validate([src] + [o.output for o in outs if o.output])
            base = issue_set(reps.get(src, {}))
            if "exception" in reps.get(src, {}):
                base = None
            for o in outs:
                if not o.output:
                    continue
                r = reps.get(o.output)
                if r is None or "exception" in r:
                    o.problems.append(f"validator: {r.get('exception') if r else 'no report'}")
                elif base is not None:
                    new = sorted(issue_set(r) - base, key=str)
                    for code, ptr in new[:5]:
                        o.problems.append(f"validator: new issue {code} at {ptr}")
                    if len(new) > 5:
                        o.problems.append(f"validator: ... {len(new) - 5} more new issues")
                    o.notes.append(f"validator: {r['numErrors']} errors, {r['numWarnings']} warnings")
                if o.problems:
                    o.status = "fail"
    finally:
        if keep:
            dest = os.path.join(keep, asset.replace(os.sep, "__"))
            shutil.rmtree(dest, ignore_errors=True)
            shutil.copytree(work, dest)
        shutil.rmtree(work, ignore_errors=True)
    for o in outs:
        o.output = None
    return outs


def self_check_inputs(corpus, assets, use_validator):
    """Validate and read every input (also when quatrot cannot run them)."""
    lines, bad = [], 0
    reps = validate([os.path.join(corpus, a) for a in assets]) if use_validator else {}
    for a in assets:
        path = os.path.join(corpus, a)
        r = reps.get(path)
        if use_validator and (r is None or "exception" in r):
            lines.append(f"input {a}: validator failed: {r.get('exception') if r else 'no report'}")
            bad += 1
        try:
            res = ws.read_all(ws.Asset(path), a)
            if not res.ok:
                lines.append(f"input {a}: reader: {res.error or res.failures[:1]}")
                bad += 1
        except (ws.ReadError, OSError) as e:
            lines.append(f"input {a}: reader: {e}")
            bad += 1
    return lines, bad


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("binary")
    ap.add_argument("--corpus", default=DEFAULT_CORPUS)
    ap.add_argument("--allow-unsupported", action="store_true")
    ap.add_argument("-j", "--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--timeout", type=float, default=120)
    ap.add_argument("--only", help="regex on the asset path (relative to the corpus)")
    ap.add_argument("--modes", default=",".join(MODES))
    ap.add_argument("--no-bad", action="store_true", help="skip the bad/gltf refusals")
    ap.add_argument("--no-validator", action="store_true")
    ap.add_argument("--no-validate-inputs", action="store_true",
                    help="when quatrot cannot run glTF, do not validate and read the inputs")
    ap.add_argument("--keep", help="copy every output folder under this folder")
    ap.add_argument("-v", "--verbose", action="store_true")
    args = ap.parse_args(argv)

    corpus = os.path.abspath(args.corpus)
    if not os.path.isdir(os.path.join(corpus, "gltf")):
        print(f"gltf: corpus not found at {corpus}/gltf: nothing to check")
        print(f"gltf: 0 passed, 0 failed, 1 suite skipped: {args.corpus} absent")
        return 0
    if not (os.path.isfile(args.binary) and os.access(args.binary, os.X_OK)):
        print(f"gltf: {args.binary}: not an executable")
        print("gltf: 0 passed, 1 failed")
        return 1
    binary = os.path.abspath(args.binary)
    try:
        import DracoPy  # noqa: F401  (the Draco checks decode with it)
    except ImportError:
        print("gltf: DracoPy is not installed: run `make deps-python` "
              "(python3 -m pip install DracoPy)")
        print("gltf: 0 passed, 1 failed")
        return 1
    use_validator = not args.no_validator
    if use_validator and not validator_ok():
        print("gltf: the Khronos validator is not installed: run `npm ci` in tests/gltf "
              "(node and npm needed), or pass --no-validator")
        print("gltf: 0 passed, 1 failed")
        return 1
    modes = [m for m in args.modes.split(",") if m]
    if any(m not in MODES for m in modes):
        print(f"check.py: --modes takes a comma-separated subset of {','.join(MODES)}", file=sys.stderr)
        return 2
    valid = list_assets(corpus, "gltf", args.only)
    bad = [] if args.no_bad else list_assets(corpus, os.path.join("bad", "gltf"), args.only)

    jobs: dict[str, list[Case]] = {}
    for a in valid:
        for m in modes:
            for r in range(len(ROTATIONS)):
                jobs.setdefault(a, []).append(Case(a, m, r))
    for a, m, r in CONVERSIONS:
        rel = os.path.join("gltf", a)
        if rel in jobs and m in modes:
            jobs[rel].append(Case(rel, m, r, to_glb=True))
    for a in bad:
        jobs.setdefault(a, []).extend([Case(a, "bake", 0, bad=True), Case(a, "root", 1, bad=True)])
    total = sum(len(v) for v in jobs.values())

    # probe: does this quatrot handle glTF at all?
    probe_asset = next((a for a in valid if a.endswith("box/glTF/Box.gltf")), valid[0] if valid else None)
    if probe_asset:
        w = tempfile.mkdtemp(prefix="quatrot-gltf-probe-")
        try:
            o = run_case(binary, corpus, Case(probe_asset, modes[0] if modes else "bake", 0), w, args.timeout)
        finally:
            shutil.rmtree(w, ignore_errors=True)
        if o.status == "unsupported":
            print(f"gltf: not supported yet: {binary} answers: {o.message}")
            if not args.no_validate_inputs:
                lines, nbad = self_check_inputs(corpus, valid, use_validator)
                for ln in lines:
                    print(ln)
                print(f"gltf: harness self-check: {len(valid)} inputs "
                      f"{'validated and ' if use_validator else ''}read, {nbad} problems")
            if args.allow_unsupported:
                print(f"gltf: 0 passed, 0 failed, {total} skipped")
                return 0
            print("gltf: FAIL quatrot does not support glTF yet (pass --allow-unsupported to accept)")
            print(f"gltf: 0 passed, 1 failed, {total} skipped")
            return 1

    passed = failed = skipped = 0
    reasons: dict[str, int] = {}
    unsupported_seen = None
    with concurrent.futures.ProcessPoolExecutor(max_workers=max(1, args.jobs)) as ex:
        futs = {ex.submit(asset_job, binary, corpus, a, cs, args.timeout, use_validator, args.keep): a
                for a, cs in jobs.items()}
        results = {}
        for f in concurrent.futures.as_completed(futs):
            results[futs[f]] = f.result()
    for a in sorted(results):
        for o in results[a]:
            c = o.case
            tag = ("refuse " if c.bad else "") + c.name
            if o.status == "unsupported":
                unsupported_seen = o.message
                skipped += 1
                reasons["not supported"] = reasons.get("not supported", 0) + 1
                print(f"skip {tag}: not supported yet ({o.message})")
            elif o.status == "skip":
                skipped += 1
                reason = o.message.split(" (")[0]
                reasons[reason] = reasons.get(reason, 0) + 1
                print(f"skip {tag}: {o.message}")
            elif (c.asset, c.mode, c.rot) in EXPECTED_FAILURES and not c.bad and not c.to_glb:
                why = EXPECTED_FAILURES[(c.asset, c.mode, c.rot)]
                if o.status == "fail":
                    skipped += 1
                    reasons["expected failure"] = reasons.get("expected failure", 0) + 1
                    print(f"xfail {tag}: {why}")
                    for pr in o.problems[:2]:
                        print("  " + pr)
                else:
                    failed += 1
                    print(f"FAIL {tag}: listed as an expected failure ({why}) but passed: "
                          "remove it from EXPECTED_FAILURES")
            elif o.status == "ok":
                passed += 1
                print(f"ok   {tag}" + (f": {o.message}" if args.verbose and o.message else ""))
            else:
                failed += 1
                print(f"FAIL {tag}")
                for pr in o.problems[:10]:
                    print("  " + pr)
            if args.verbose or o.status == "fail":
                for n in o.notes:
                    print("  note: " + n)
    if unsupported_seen and not args.allow_unsupported:
        print(f"gltf: some cases answered 'not supported' ({unsupported_seen})")
        failed += 1
    tail = ""
    if skipped:
        why = ", ".join(f"{n} {r}" for r, n in sorted(reasons.items()))
        tail = f", {skipped} skipped ({why})"
    print(f"gltf: {passed} passed, {failed} failed{tail}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
