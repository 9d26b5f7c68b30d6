mkdir -p "$SCRATCH/esc/in" && printf "0123456789ab0123456789ab0123456789ab" > "$SCRATCH/esc/secret.bin" && python3 -c "
import json, sys
d = json.load(open(sys.argv[1]))
d[\"buffers\"][0][\"uri\"] = sys.argv[3]
json.dump(d, open(sys.argv[2], \"w\"))" ../../../data/triangle.gltf "$SCRATCH/esc/in/a.gltf" ../secret.bin && cp "$SCRATCH/esc/in/a.gltf" "$SCRATCH/esc/in/b.gltf" && sed -i "s|\.\./secret|%2e%2e/secret|" "$SCRATCH/esc/in/b.gltf" && cd "$SCRATCH/esc/in" && for f in a b; do "$QUATROT" -m root -r z:90 -o out.gltf $f.gltf; echo "exit $?" >&2; test ! -e out.gltf || echo "output left" >&2; done
