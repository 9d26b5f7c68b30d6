#!/bin/sh
# make demo: rotates the samples in data/ and shows what quatrot did.
set -eu
q=$(cd "$(dirname "${1:-./quatrot}")" && pwd)/$(basename "${1:-./quatrot}")
out=$(mktemp -d "${TMPDIR:-/tmp}/quatrot-demo.XXXXXX")
trap 'rm -rf "$out"' EXIT INT TERM
cd "$(dirname "$0")/../data"

run() {
	echo "\$ quatrot $*"
	"$q" "$@"
}

run --print -r x:90 -r z:90
echo
echo "# A quarter-turn moves and negates the number tokens: no float noise."
run -r z:90 cube.obj | grep '^v ' | head -3
echo
echo "# 37 degrees about (1,2,3): shortest decimals that read back exactly."
run -r 1,2,3:37 cube.obj | grep '^v ' | head -3
echo
echo "# Every sample, with -v reporting what was rotated:"
for f in cube.obj cube_ascii.ply cube_le.ply cube_be.ply cube_f64.ply \
    cube_short.ply; do
	run -v -r z:90 -o "$out/$f" "$f" 2>&1 | sed 's/, [0-9.]* s$//'
done
echo
echo "# Four quarter-turns give the input back, byte for byte:"
for f in cube.obj cube_le.ply; do
	"$q" -r y:90 -r y:90 -r y:90 -r y:90 "$f" | cmp - "$f" &&
	    echo "$f: identical"
done
echo
echo "# glTF: a Z-up tower (data/tower_zup.gltf, 3 units tall along Z, with"
echo "# normals and a turning animation) stood up in Y-up, baked into the data:"
bounds() {
	python3 -c '
import json, sys
doc = json.load(open(sys.argv[1]))
pos = doc["accessors"][doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"]]
print("  %s: POSITION min %s max %s, %d nodes" % (sys.argv[1].split("/")[-1],
    pos["min"], pos["max"], len(doc["nodes"])))' "$1"
}
bounds tower_zup.gltf
run -v --align z:y -o "$out/tower_yup.gltf" tower_zup.gltf 2>&1 |
    sed 's/, [0-9.]* s$//'
bounds "$out/tower_yup.gltf"
echo
echo "# --mode root leaves the data alone and adds one root node instead:"
run -m root --align z:y -o "$out/tower_root.gltf" tower_zup.gltf
bounds "$out/tower_root.gltf"
python3 -c '
import json, sys
doc = json.load(open(sys.argv[1]))
print("  new root:", json.dumps(doc["nodes"][doc["scenes"][0]["nodes"][0]]))' \
    "$out/tower_root.gltf"
echo
echo "# -t glb packs the JSON and the external buffer into one GLB:"
run --align z:y -t glb -o "$out/tower_yup.glb" tower_zup.gltf
ls "$out" | grep tower | sed "s/^/  /"
head -c 4 "$out/tower_yup.glb"; echo " ($(wc -c < "$out/tower_yup.glb") bytes)"
echo
echo "# --spin adds a turntable animation after the asset's own, and"
echo "# --frames writes turntable frames of any format:"
run --align z:y --spin y:360 -p center -o "$out/tower_spin.gltf" tower_zup.gltf
python3 -c '
import json, sys
doc = json.load(open(sys.argv[1]))
for a in doc["animations"]:
    t = doc["accessors"][a["samplers"][0]["input"]]
    print("  animation %r: %d keys from %s to %s s" % (a.get("name"), t["count"],
        t["min"][0], t["max"][0]))' "$out/tower_spin.gltf"
run --frames 4 -r y:360 -o "$out/cube-turn-%d.obj" cube.obj
ls "$out" | grep cube-turn | sed "s/^/  /"
echo
echo "# --preview draws the tower before and after, from the front, the side and"
echo "# the top; with -n nothing else is written (data/preview.png):"
run -v -n --align z:y --preview preview.png tower_zup.gltf 2>&1 | grep preview
echo
echo "# --verify reads each output back and certifies it:"
run -r 1,2,3:37 --verify -o "$out/cube_verified.ply" cube_be.ply
run --align z:y --verify -o "$out/tower_verified.glb" tower_zup.gltf
