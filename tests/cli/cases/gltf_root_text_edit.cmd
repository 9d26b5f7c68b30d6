"$QUATROT" -m root -p 1,0,0 -r z:180 ../../../data/triangle.gltf > "$SCRATCH/r.gltf" && python3 -c "
import sys
a = open(sys.argv[1]).read(); b = open(sys.argv[2]).read()
# Only the scene list and an appended node change; the rest is byte for byte.
a2 = a.replace(\"\\\"nodes\\\": [\n        0\n      ]\", \"\\\"nodes\\\": [1]\", 1)
a2 = a2.replace(\"\n      ]\n    }\n  ],\n  \\\"meshes\", \"\n      ]\n    },{\\\"name\\\":\\\"quatrot\\\",\\\"children\\\":[0],\\\"rotation\\\":[0,0,1,0],\\\"translation\\\":[2,0,0]}\n  ],\n  \\\"meshes\", 1)
print(\"only the expected bytes changed\" if a2 == b else \"differs\")" ../../../data/triangle.gltf "$SCRATCH/r.gltf"
