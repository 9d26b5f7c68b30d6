# A Draco stream whose float positions hold NaN (96 bytes that fuzz_mesh
# found): as a .drc and inside a GLB, refused with exit 1 and nothing
# written, where the .drc once became an OBJ of "-nan" and a GLB of NaN
# with exit 0, and the GLB's centre a "degenerate rotation" (exit 2).
mkdir "$SCRATCH/cdn" && cd "$SCRATCH/cdn" || exit 9
echo 'RFJBQ08CAwABAAAFAAAAAQEACQMAAAEIAAAABQAAAAQAAAAAAAAAEAAAAP//AAAHAPz/PwAA8AAAAMAEAAAAAAAAAAQAAAAAAAAA9v////////8AAAAAAACAPwg=' | base64 -d > nan.drc
for t in obj glb ply drc; do
	"$QUATROT" -r x:90 -o out.$t nan.drc; echo "drc to $t $?"
done
python3 - <<'PY'
import json, struct
d = open('nan.drc', 'rb').read()
n = (len(d) + 3) // 4 * 4
doc = {"asset": {"version": "2.0"},
       "extensionsUsed": ["KHR_draco_mesh_compression"],
       "extensionsRequired": ["KHR_draco_mesh_compression"],
       "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
       "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "mode": 0,
                   "extensions": {"KHR_draco_mesh_compression": {
                       "bufferView": 0, "attributes": {"POSITION": 0}}}}]}],
       "accessors": [{"componentType": 5126, "count": 5, "type": "VEC3",
                      "min": [0, 0, 0], "max": [1, 1, 1]}],
       "bufferViews": [{"buffer": 0, "byteLength": len(d)}],
       "buffers": [{"byteLength": n}]}
j = json.dumps(doc).encode()
j += b' ' * (-len(j) % 4)
b = d + b'\0' * (n - len(d))
open('nan.glb', 'wb').write(struct.pack('<III', 0x46546C67, 2,
    28 + len(j) + len(b)) + struct.pack('<II', len(j), 0x4E4F534A) + j +
    struct.pack('<II', len(b), 0x004E4942) + b)
PY
"$QUATROT" -r x:90 -o out.glb nan.glb; echo "glb to glb $?"
"$QUATROT" -r x:90 -o out.ply nan.glb; echo "glb to ply $?"
"$QUATROT" -r x:90 -p center -o out.glb nan.glb; echo "glb about its centre $?"
ls
exit 0
