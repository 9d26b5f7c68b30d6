# Issue 9 item 10: a re-encoded Draco stream replaces the old one's bytes.
# A GLB whose BIN chunk holds a Draco stream, then a plain view and an
# image, rotated generally: computed here from the output's JSON, the BIN
# chunk is exactly the referenced views laid end to end (each at a
# multiple of 4, or of its byteStride if larger, in their order), the
# BIN chunk grows by no more than the stream did (plus padding), and the
# image's bytes are unchanged.  An identity rotation is byte-identical.
# Before the fix the old stream stayed in the chunk, unreferenced, and the
# new one went after the image in a view of its own.
S=../../gltf/synthetic.py
python3 $S "$SCRATCH/dc" draco-compact.glb || exit 9
cd "$SCRATCH/dc/gltf" || exit 9
"$QUATROT" -r 1,2,3:37 draco-compact.glb -o out.glb || exit 8
"$QUATROT" -r x:0 draco-compact.glb -o same.glb || exit 7
cmp draco-compact.glb same.glb && echo "identity: byte-identical"
python3 - draco-compact.glb out.glb <<'PY'
import json, struct, sys

failed = []

def say(what, ok):
    print(what + ":", ok)
    if not ok:
        failed.append(what)

def glb(path):
    b = open(path, "rb").read()
    n = struct.unpack_from("<I", b, 12)[0]
    j = json.loads(b[20:20 + n])
    at = 20 + n
    bn, kind = struct.unpack_from("<I4s", b, at)
    assert kind == b"BIN\0"
    return j, b[at + 8:at + 8 + bn], len(b)

def stream(j):
    v = j["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]["bufferView"]
    return j["bufferViews"][v]

ji, bi, ni = glb(sys.argv[1])
jo, bo, no = glb(sys.argv[2])
old, new = stream(ji)["byteLength"], stream(jo)["byteLength"]
say("same number of views", len(ji["bufferViews"]) == len(jo["bufferViews"]))
say("BIN chunk within input's + stream growth + 16", len(bo) <= len(bi) + (new - old) + 16)
views = sorted(jo["bufferViews"], key=lambda v: v.get("byteOffset", 0))
at = 0
aligned = True
for v in views:
    a = max(4, v.get("byteStride", 0))
    at = (at + a - 1) // a * a
    aligned &= v.get("byteOffset", 0) == at
    at += v["byteLength"]
say("views packed in order, aligned", aligned)
say("buffer byteLength is their extent", jo["buffers"][0]["byteLength"] == at)
say("BIN chunk is that, padded to 4", len(bo) == (at + 3) // 4 * 4)
def image(j, b):
    v = j["bufferViews"][j["images"][0]["bufferView"]]
    return b[v.get("byteOffset", 0):v.get("byteOffset", 0) + v["byteLength"]]
say("image bytes unchanged", image(ji, bi) == image(jo, bo))
sys.exit(1 if failed else 0)
PY
