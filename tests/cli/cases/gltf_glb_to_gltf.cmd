d="$SCRATCH/to_gltf"; mkdir -p "$d" && "$QUATROT" -r z:90 -t gltf -o "$d/x.gltf" ../../../data/triangle.glb && ls "$d" && python3 -c "
import json, struct, sys
j = json.load(open(sys.argv[1])); b = open(sys.argv[2], 'rb').read()
print(j['buffers'], struct.unpack('<9f', b))" "$d/x.gltf" "$d/x.bin"
