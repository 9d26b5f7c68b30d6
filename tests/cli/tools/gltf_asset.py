#!/usr/bin/env python3
"""Small glTF fixtures and a reader for the CLI cases (independent of
quatrot).

usage: gltf_asset.py make DIR      writes DIR/a.gltf with its buffer in
                                   DIR/a.bin and an image DIR/img.png
       gltf_asset.py scaled DIR    writes DIR/s.gltf: a node with scale
                                   (1, 2, 3) above a triangle
       gltf_asset.py draco DIR FACES POINTS INDICES
                                   writes DIR/d.glb: a Draco primitive
                                   whose stream (edgebreaker, version 2.2)
                                   claims FACES faces and POINTS encoded
                                   vertices, with an indices accessor of
                                   INDICES; only the stream's header is
                                   there, the rest is cut off
       gltf_asset.py limits DIR    writes assets each just over one limit:
                                   sparse.gltf (an accessor of 2^40
                                   elements, all but one zero), deep.gltf
                                   (nodes 12 deep, JSON 16 deep) and
                                   meshopt.gltf (16 compressed bytes that
                                   claim 100 million vertices)
       gltf_asset.py show FILE     prints what a case checks: container,
                                   buffers, images, node 0, and the values
                                   of accessor 0 (POSITION)
"""

import base64
import json
import os
import struct
import sys
import urllib.parse

# Three vertices, 4-byte aligned, then a second view the rotation keeps.
POSITIONS = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
KEPT = struct.pack("<6f", 0.25, 0.5, 0.75, 1.0, 0.125, 0.0625)
PNG = b"\x89PNG\r\n\x1a\n" + bytes(range(24))


def doc(uri, image=True):
    d = {
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0, "translation": [1, 0, 0]}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}}]}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
             "min": [0, 0, 0], "max": [1, 1, 0]},
            {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC2"}],
        "bufferViews": [{"buffer": 0, "byteLength": 36, "target": 34962},
                        {"buffer": 0, "byteOffset": 36, "byteLength": 24,
                         "target": 34962}],
        "buffers": [{"byteLength": 60, "uri": uri}],
    }
    if image:
        d["images"] = [{"uri": "img.png"}]
    return d


def make(folder):
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "a.bin"), "wb") as f:
        f.write(POSITIONS + KEPT)
    with open(os.path.join(folder, "img.png"), "wb") as f:
        f.write(PNG)
    with open(os.path.join(folder, "a.gltf"), "w") as f:
        json.dump(doc("a.bin"), f, indent=1)


def scaled(folder):
    os.makedirs(folder, exist_ok=True)
    d = doc("data:application/octet-stream;base64," +
            base64.b64encode(POSITIONS + KEPT).decode(), image=False)
    d["scenes"] = [{"nodes": [1]}]
    d["nodes"].append({"scale": [1, 2, 3], "children": [0]})
    with open(os.path.join(folder, "s.gltf"), "w") as f:
        json.dump(d, f, indent=1)


def varint(n):
    out = bytearray()
    while True:
        out.append((n & 0x7F) | (0x80 if n > 0x7F else 0))
        n >>= 7
        if not n:
            return bytes(out)


def draco(folder, faces, points, indices):
    os.makedirs(folder, exist_ok=True)
    stream = (b"DRACO" + bytes([2, 2, 1, 1]) + b"\0\0"   # mesh, edgebreaker
              + b"\0" + varint(int(points)) + varint(int(faces)) + b"\0" * 8)
    stream += b"\0" * (-len(stream) % 4)
    j = {"asset": {"version": "2.0"},
         "extensionsUsed": ["KHR_draco_mesh_compression"],
         "extensionsRequired": ["KHR_draco_mesh_compression"],
         "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
         "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "extensions": {
             "KHR_draco_mesh_compression": {"bufferView": 0, "attributes": {"POSITION": 0}}}}]}],
         "accessors": [{"componentType": 5126, "count": int(points), "type": "VEC3",
                        "min": [0, 0, 0], "max": [1, 1, 1]},
                       {"componentType": 5125, "count": int(indices), "type": "SCALAR"}],
         "bufferViews": [{"buffer": 0, "byteLength": len(stream)}],
         "buffers": [{"byteLength": len(stream)}]}
    js = json.dumps(j).encode()
    js += b" " * (-len(js) % 4)
    glb = struct.pack("<4sII", b"glTF", 2, 28 + len(js) + len(stream))
    glb += struct.pack("<I4s", len(js), b"JSON") + js
    glb += struct.pack("<I4s", len(stream), b"BIN\0") + stream
    with open(os.path.join(folder, "d.glb"), "wb") as f:
        f.write(glb)


def data_uri(b):
    return "data:application/octet-stream;base64," + base64.b64encode(b).decode()


def limits(folder):
    os.makedirs(folder, exist_ok=True)
    one = struct.pack("<I3f", 0, 1, 2, 3)
    sparse = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
              "nodes": [{"mesh": 0}], "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "mode": 0}]}],
              "accessors": [{"componentType": 5126, "type": "VEC3", "count": 1 << 40,
                             "min": [0, 0, 0], "max": [1, 2, 3],
                             "sparse": {"count": 1, "indices": {"bufferView": 0, "componentType": 5125},
                                        "values": {"bufferView": 1}}}],
              "bufferViews": [{"buffer": 0, "byteLength": 4}, {"buffer": 0, "byteOffset": 4, "byteLength": 12}],
              "buffers": [{"byteLength": 16, "uri": data_uri(one)}]}
    deep = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
            "nodes": [{"children": [i + 1]} for i in range(11)] + [{"mesh": 0}],
            "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "mode": 0}]}],
            "accessors": [{"bufferView": 0, "componentType": 5126, "type": "VEC3", "count": 1,
                           "min": [1, 2, 3], "max": [1, 2, 3]}],
            "bufferViews": [{"buffer": 0, "byteLength": 12}],
            "buffers": [{"byteLength": 12, "uri": data_uri(one[4:])}],
            "extras": {"a": [[[[[[[[[[[[[[1]]]]]]]]]]]]]]}}
    count, stride = 100000000, 12
    meshopt = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
               "extensionsUsed": ["EXT_meshopt_compression"],
               "extensionsRequired": ["EXT_meshopt_compression"],
               "nodes": [{"mesh": 0}], "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "mode": 0}]}],
               "accessors": [{"bufferView": 0, "componentType": 5126, "type": "VEC3", "count": count,
                              "min": [0, 0, 0], "max": [1, 1, 1]}],
               "bufferViews": [{"buffer": 1, "byteLength": count * stride, "byteStride": stride,
                                "extensions": {"EXT_meshopt_compression": {
                                    "buffer": 0, "byteLength": 16, "byteStride": stride,
                                    "count": count, "mode": "ATTRIBUTES"}}}],
               "buffers": [{"byteLength": 16, "uri": data_uri(bytes(16))},
                           {"byteLength": count * stride,
                            "extensions": {"EXT_meshopt_compression": {"fallback": True}}}]}
    for name, d in (("sparse", sparse), ("deep", deep), ("meshopt", meshopt)):
        with open(os.path.join(folder, name + ".gltf"), "w") as f:
            json.dump(d, f)


def load(path):
    raw = open(path, "rb").read()
    if raw[:4] == b"glTF":
        n = struct.unpack_from("<I", raw, 12)[0]
        j = json.loads(raw[20:20 + n])
        rest = raw[20 + n:]
        binc = rest[8:8 + struct.unpack_from("<I", rest, 0)[0]] if rest else None
        return "glb", j, binc
    return "gltf", json.loads(raw), None


def buffer_bytes(path, j, binc, i):
    b = j["buffers"][i]
    uri = b.get("uri")
    if uri is None:
        return binc
    if uri.startswith("data:"):
        return base64.b64decode(uri.split(",", 1)[1])
    with open(os.path.join(os.path.dirname(path), urllib.parse.unquote(uri)), "rb") as f:
        return f.read()


def show(path):
    kind, j, binc = load(path)
    print("container", kind)
    for b in j.get("buffers", []):
        uri = b.get("uri", "(BIN chunk)")
        print("buffer", "data:..." if uri.startswith("data:") else uri, b["byteLength"])
    for im in j.get("images", []):
        if "bufferView" in im:
            v = j["bufferViews"][im["bufferView"]]
            data = buffer_bytes(path, j, binc, v["buffer"])
            o = v.get("byteOffset", 0)
            same = data[o:o + v["byteLength"]] == PNG
            print("image in bufferView", im.get("mimeType"), "bytes same" if same else "bytes differ")
        else:
            print("image uri", im["uri"])
    print("node", json.dumps(j["nodes"][0], sort_keys=True))
    a = j["accessors"][0]
    v = j["bufferViews"][a["bufferView"]]
    data = buffer_bytes(path, j, binc, v["buffer"])
    o = v.get("byteOffset", 0) + a.get("byteOffset", 0)
    vals = struct.unpack_from("<9f", data, o)
    print("positions", " ".join("%g" % x for x in vals))
    print("min", a.get("min"), "max", a.get("max"))
    k = j["accessors"][1]
    kv = j["bufferViews"][k["bufferView"]]
    kd = buffer_bytes(path, j, binc, kv["buffer"])
    ko = kv.get("byteOffset", 0) + k.get("byteOffset", 0)
    print("kept", "same" if kd[ko:ko + 24] == KEPT else "differs")


if __name__ == "__main__":
    {"make": make, "scaled": scaled, "show": show, "draco": draco,
     "limits": limits}[sys.argv[1]](*sys.argv[2:])
