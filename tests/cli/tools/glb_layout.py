#!/usr/bin/env python3
"""The BIN chunk of a rotated GLB against its input, for the CLI cases of
re-encoded Draco and EXT_meshopt_compression data (issue 9 item 10).

usage: glb_layout.py INPUT.glb OUTPUT.glb

Computed here from the output's JSON: the byte ranges that the BIN buffer
holds for views that something names (their own ranges on it, and the
compressed ranges of meshopt views) must
be laid end to end in the order of their offsets, each at a multiple of 4
(of its byteStride if larger), the buffer's byteLength their extent and
the BIN chunk that padded to 4; the chunk may grow by no more than the
compressed data did (Draco streams, meshopt ranges; plus 16 bytes); no
view is added; images keep their bytes; buffers without data (meshopt
fallbacks) keep their JSON.  Prints one "what: True|False" line each;
exit 1 when one is False.  Nothing of quatrot is used.
"""

import json
import struct
import sys


def glb(path):
    b = open(path, "rb").read()
    n = struct.unpack_from("<I", b, 12)[0]
    j = json.loads(b[20:20 + n])
    at = 20 + n
    bn, kind = struct.unpack_from("<I4s", b, at)
    assert kind == b"BIN\0"
    return j, b[at + 8:at + 8 + bn]


def meshopt(view):
    return view.get("extensions", {}).get("EXT_meshopt_compression")


def named(doc):
    """The views that some "bufferView" member names."""
    if isinstance(doc, dict):
        return ({doc["bufferView"]} if isinstance(doc.get("bufferView"), int) else set()) | \
            set().union(*(named(v) for v in doc.values()))
    if isinstance(doc, list):
        return set().union(*(named(v) for v in doc))
    return set()


def ranges(j, buffer):
    """(offset, length, alignment) of every range in buffer that a named
    view references: a view nothing names is no content."""
    out = []
    live = named(j)
    for i, v in enumerate(j.get("bufferViews", [])):
        if i not in live:
            continue
        if v["buffer"] == buffer:
            out.append((v.get("byteOffset", 0), v["byteLength"], max(4, v.get("byteStride", 0))))
        mo = meshopt(v)
        if mo is not None and mo["buffer"] == buffer:
            out.append((mo.get("byteOffset", 0), mo["byteLength"], 4))
    return sorted(out)


def compressed(j):
    """Bytes of compressed data: Draco streams and meshopt ranges."""
    views = j.get("bufferViews", [])
    n = sum(meshopt(v)["byteLength"] for v in views if meshopt(v) is not None)
    for m in j.get("meshes", []):
        for p in m.get("primitives", []):
            d = p.get("extensions", {}).get("KHR_draco_mesh_compression")
            if d is not None:
                n += views[d["bufferView"]]["byteLength"]
    return n


def no_data(j):
    return [b for b in j.get("buffers", []) if "uri" not in b and
            meshopt(b) is not None and meshopt(b).get("fallback")]


def image(j, b):
    v = j["bufferViews"][j["images"][0]["bufferView"]]
    return b[v.get("byteOffset", 0):v.get("byteOffset", 0) + v["byteLength"]]


def main(argv):
    ji, bi = glb(argv[0])
    jo, bo = glb(argv[1])
    failed = []

    def say(what, ok):
        print(what + ":", ok)
        if not ok:
            failed.append(what)

    say("same number of views", len(ji["bufferViews"]) == len(jo["bufferViews"]))
    say("BIN chunk within input's + stream growth + 16",
        len(bo) <= len(bi) + compressed(jo) - compressed(ji) + 16)
    at = 0
    aligned = True
    for off, length, align in ranges(jo, 0):
        at = (at + align - 1) // align * align
        aligned &= off == at
        at += length
    say("referenced ranges packed in order, aligned", aligned)
    say("buffer byteLength is their extent", jo["buffers"][0]["byteLength"] == at)
    say("BIN chunk is that, padded to 4", len(bo) == (at + 3) // 4 * 4)
    say("image bytes unchanged", image(ji, bi) == image(jo, bo))
    if no_data(ji):
        say("fallback buffers unchanged", no_data(ji) == no_data(jo))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
