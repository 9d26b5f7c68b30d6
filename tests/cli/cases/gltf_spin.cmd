# --spin adds an animation "quatrot-spin" turning the whole scene about
# the pivot after the static rotation: stand a Z-up tower up (-r x:-90),
# then spin it a full turn about y in 4 s, about the pivot (1, 2, 3).  The
# Khronos validator finds nothing; the harness's evaluator samples the new
# animation at its keys and between them and checks the world-space pose
# at each time t against R(360 t / 4 about y) R(x:-90) input, about the
# pivot (the angle as written: the quaternion of 360 is the identity);
# the input's own animation is checked at its times with the static
# rotation alone.  Keys are 90 degrees apart at exact float times, the new
# nodes come after the input's, and in root mode the input's animation is
# not touched.  Two turns (720) on a GLB without animations: 9 keys.
W=$(pwd)/../../gltf/worldspace.py
V=$(pwd)/../../gltf/validate.js
cp ../../../data/tower_zup.gltf ../../../data/tower_zup.bin ../../../data/triangle.glb "$SCRATCH/" &&
mkdir -p "$SCRATCH/spin" && cd "$SCRATCH" || exit 9
X=0.70710678118654757,-0.70710678118654757,0,0
"$QUATROT" -r x:-90 --spin y:360 --duration 4 -p 1,2,3 tower_zup.gltf -o spin/bake.gltf; echo "bake $?"
node "$V" spin/bake.gltf | grep -E '"num(Errors|Warnings)"'
python3 "$W" tower_zup.gltf spin/bake.gltf -q $X -p 1,2,3 --spin y:360:4 | cut -d: -f1
"$QUATROT" -m root -r x:-90 --spin y:360 -p 1,2,3 tower_zup.gltf -o spin/root.gltf; echo "root $?"
python3 "$W" tower_zup.gltf spin/root.gltf -q $X -p 1,2,3 --spin y:360:4 | cut -d: -f1
python3 - <<'PY'
import json, struct
i = json.load(open("tower_zup.gltf"))
for name in ("bake", "root"):
    o = json.load(open("spin/%s.gltf" % name))
    a = o["animations"][-1]
    times = o["accessors"][a["samplers"][0]["input"]]
    print(name, a["name"], "keys", times["count"], "min", times["min"], "max", times["max"],
          "nodes", len(i["nodes"]), "->", len(o["nodes"]),
          "spun", sorted(c["target"]["node"] for c in a["channels"]))
    if name == "root":
        print("root: input animation kept:", o["animations"][0] == i["animations"][0])
PY
"$QUATROT" --spin z:720 triangle.glb -o spin/two.glb; echo "two turns $?"
python3 "$W" triangle.glb spin/two.glb --spin z:720:4 | cut -d: -f1
node "$V" spin/two.glb | grep -E '"num(Errors|Warnings)"'
