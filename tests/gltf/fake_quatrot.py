#!/usr/bin/env python3
"""A stand-in for quatrot used only by test_harness.py to exercise check.py.

usage: fake_quatrot.py INPUT ROTATION-OPTIONS [-p X,Y,Z] [-m MODE] [-t glb] -o OUT
                       [--verify]

-m root: the reference root mode of test_harness.py (a new root node per
scene), buffers and images copied (.gltf) or embedded (-t glb).  Any other
mode writes the input unchanged (so check.py must fail it).  Inputs that
worldspace.py cannot read are refused with exit 1.  --verify prints the
line of a --verify that passed (the harness runs it only where its own
checks passed).
"""

import json
import os
import shutil
import struct
import sys
import urllib.parse

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.dont_write_bytecode = True

import check  # noqa: E402  (rotation_of)
import test_harness  # noqa: E402  (ref_root, glb_with_json)
import worldspace as ws  # noqa: E402


def main(argv):
    verify = "--verify" in argv
    argv = [a for a in argv if a != "--verify"]
    src, out, mode, to = argv[0], None, "bake", None
    i = 1
    while i < len(argv):
        if argv[i] == "-o":
            out = argv[i + 1]
        elif argv[i] in ("-m", "--mode"):
            mode = argv[i + 1]
        elif argv[i] in ("-t", "--to"):
            to = argv[i + 1]
        i += 1
    q, p = check.rotation_of(argv[1:])
    try:
        a = ws.Asset(src)
    except ws.ReadError as e:
        print(f"quatrot: {src}: {e}", file=sys.stderr)
        return 1
    doc = test_harness.ref_root(a.json, q, p) if mode == "root" else a.json
    tmp = out + ".tmp"
    if to == "glb" and a.kind == "gltf":
        blob = bytearray()
        bases = []
        for bi, b in enumerate(doc.get("buffers", [])):
            while len(blob) % 4:
                blob.append(0)
            bases.append(len(blob))
            blob += a.buffer(bi) or b""
        for bv in doc.get("bufferViews", []):
            bv["byteOffset"] = bv.get("byteOffset", 0) + bases[bv["buffer"]]
            bv["buffer"] = 0
        for ii, img in enumerate(doc.get("images", [])):
            if "uri" in img and not img["uri"].startswith("data:"):
                data = a.uri_bytes(img["uri"], f"/images/{ii}")
                while len(blob) % 4:
                    blob.append(0)
                doc.setdefault("bufferViews", []).append(
                    {"buffer": 0, "byteOffset": len(blob), "byteLength": len(data)})
                blob += data
                del img["uri"]
                img["bufferView"] = len(doc["bufferViews"]) - 1
                img["mimeType"] = "image/png" if data[:4] == b"\x89PNG" else "image/jpeg"
        while len(blob) % 4:
            blob.append(0)
        if doc.get("buffers"):
            doc["buffers"] = [{"byteLength": len(blob)}]
        js = json.dumps(doc, separators=(",", ":")).encode()
        js += b" " * (-len(js) % 4)
        data = struct.pack("<4sII", b"glTF", 2, 12 + 8 + len(js) + 8 + len(blob))
        data += struct.pack("<II", len(js), ws.CHUNK_JSON) + js
        data += struct.pack("<II", len(blob), ws.CHUNK_BIN) + bytes(blob)
    elif a.kind == "glb":
        with open(src, "rb") as f:
            data = test_harness.glb_with_json(f.read(), doc)
    else:
        data = json.dumps(doc, indent=2).encode()
        for kind in ("buffers", "images"):
            for b in doc.get(kind, []):
                uri = b.get("uri")
                if isinstance(uri, str) and not uri.startswith("data:"):
                    rel = urllib.parse.unquote(uri)
                    dst = os.path.join(os.path.dirname(out), rel)
                    os.makedirs(os.path.dirname(dst), exist_ok=True)
                    srcf = os.path.join(os.path.dirname(src), rel)
                    if os.path.exists(srcf):
                        shutil.copyfile(srcf, dst)
    with open(tmp, "wb") as f:
        f.write(data)
    os.rename(tmp, out)
    if verify:
        print(f"verify {out}: ...; passed")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
