#!/usr/bin/env python3
"""Writes a plain asset of N vertices for the fault tests, independent of
quatrot: a soup of triangles with positions (and normals for OBJ).

usage: make_asset.py obj|ply|glb|gltf N PATH
       (gltf writes PATH and its buffer beside it, as PATH's stem + .bin)
"""

import json
import os
import struct
import sys


def points(n):
    # Deterministic, non-degenerate coordinates with many digits.
    for i in range(n):
        yield (i * 0.001 + 0.1234567, (i % 97) * 0.25 - 3.3333333,
               (i % 13) * 1.0625 + 0.7777777)


def write_obj(n, path):
    with open(path, "w") as f:
        f.write("# fault-test asset\n")
        for x, y, z in points(n):
            f.write("v %.7f %.7f %.7f\nvn 0 0 1\n" % (x, y, z))
        for i in range(1, n - 1, 3):
            f.write("f %d//%d %d//%d %d//%d\n" % (i, i, i + 1, i + 1,
                                                   i + 2, i + 2))


def write_ply(n, path):
    head = ("ply\nformat binary_little_endian 1.0\nelement vertex %d\n"
            "property float x\nproperty float y\nproperty float z\n"
            "end_header\n" % n).encode()
    with open(path, "wb") as f:
        f.write(head)
        f.write(b"".join(struct.pack("<3f", *p) for p in points(n)))


def gltf_parts(n, uri):
    data = b"".join(struct.pack("<3f", *p) for p in points(n))
    pts = list(points(n))
    lo = [min(p[k] for p in pts) for k in range(3)]
    hi = [max(p[k] for p in pts) for k in range(3)]
    # Bounds as float32, as the validator wants them.
    lo = [struct.unpack("<f", struct.pack("<f", v))[0] for v in lo]
    hi = [struct.unpack("<f", struct.pack("<f", v))[0] for v in hi]
    buf = {"byteLength": len(data)}
    if uri is not None:
        buf["uri"] = uri
    doc = {"asset": {"version": "2.0"}, "scene": 0,
           "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
           "meshes": [{"primitives": [{"attributes": {"POSITION": 0},
                                       "mode": 0}]}],
           "accessors": [{"bufferView": 0, "componentType": 5126,
                          "count": n, "type": "VEC3", "min": lo,
                          "max": hi}],
           "bufferViews": [{"buffer": 0, "byteLength": len(data)}],
           "buffers": [buf]}
    return doc, data


def write_glb(n, path):
    doc, data = gltf_parts(n, None)
    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    body = struct.pack("<II", len(text), 0x4E4F534A) + text
    body += struct.pack("<II", len(data), 0x004E4942) + data
    with open(path, "wb") as f:
        f.write(struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body)


def write_gltf(n, path):
    stem = os.path.splitext(os.path.basename(path))[0]
    doc, data = gltf_parts(n, stem + ".bin")
    with open(path, "w") as f:
        json.dump(doc, f)
    with open(os.path.join(os.path.dirname(path), stem + ".bin"), "wb") as f:
        f.write(data)


def main():
    kind, n, path = sys.argv[1], int(sys.argv[2]), sys.argv[3]
    {"obj": write_obj, "ply": write_ply, "glb": write_glb,
     "gltf": write_gltf}[kind](n, path)


if __name__ == "__main__":
    main()
