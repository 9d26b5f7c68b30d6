d="$SCRATCH/img"; mkdir -p "$d/a" "$d/out" && python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
d["images"] = [{"uri": "../x.png"}, {"uri": "link.png"}, {"uri": "gone.png"}, {"uri": "ok.png"}]
json.dump(d, open(sys.argv[2] + "/a/t.gltf", "w"))
for f in ("x.png", "a/ok.png"):
    open(sys.argv[2] + "/" + f, "wb").write(b"\x89PNG\r\n\x1a\n" + bytes(8))
' ../../../data/triangle.gltf "$d" && ln -s ../x.png "$d/a/link.png" && cd "$d" && "$QUATROT" -r z:90 -o out/t.gltf a/t.gltf && "$QUATROT" -r z:90 -t glb -o out/t.glb a/t.gltf && "$QUATROT" --quiet -r z:90 -o out/q.gltf a/t.gltf && ls out
