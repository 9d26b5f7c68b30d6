# -t glb merges a .gltf's buffers into the BIN chunk: the
# EXT_meshopt_compression extension of each view points into a buffer
# too, and is renumbered and shifted as the view is.  Here the fallback
# buffer (no data) comes first and the compressed one second, so the BIN
# buffer's index changes from 1 to 0.  The output is checked in world
# space by the harness's own reader (which decodes meshopt itself), and
# rotates back.  Before the fix the extension kept buffer 1, now the
# fallback buffer: exit 0 with a file no reader can decode.
S=../../gltf/synthetic.py
W=$(pwd)/../../gltf/worldspace.py
python3 $S "$SCRATCH/mg" meshopt-compact.glb || exit 9
cd "$SCRATCH/mg/gltf" || exit 9
"$QUATROT" -r x:0 -t gltf meshopt-compact.glb -o a.gltf || exit 8
python3 - <<'PY' || exit 9
import json
j = json.load(open("a.gltf"))
assert len(j["buffers"]) == 2 and "uri" not in j["buffers"][1]
j["buffers"].reverse()
for v in j["bufferViews"]:
    v["buffer"] = 1 - v["buffer"]
    e = v.get("extensions", {}).get("EXT_meshopt_compression")
    if e:
        e["buffer"] = 1 - e["buffer"]
json.dump(j, open("b.gltf", "w"))
PY
"$QUATROT" -r z:90 -t glb b.gltf -o b.glb; echo "to glb $?"
python3 "$W" b.gltf b.glb -q 0.7071067811865476,0,0,0.7071067811865476 | cut -d: -f1
"$QUATROT" -r z:-90 b.glb -o back.glb; echo "back $?"
