"$QUATROT" -r z:90 -t glb -o nowhere/x.gltf ../../../data/triangle.gltf; echo "$?"
"$QUATROT" -r z:90 -t gltf -o "$SCRATCH/x.gltf" ../../../data/triangle.glb && echo ok
cp ../../../data/triangle.gltf "$SCRATCH/ip.gltf" && "$QUATROT" -i -t glb -r z:90 "$SCRATCH/ip.gltf" 2>/dev/null; echo "in place $?"
cmp ../../../data/triangle.gltf "$SCRATCH/ip.gltf" && echo unchanged
