"$QUATROT" -r z:90 -t glb -o nowhere/x.gltf ../../../data/triangle.gltf; echo "$?"
"$QUATROT" -r z:90 -t gltf -o "$SCRATCH/x.gltf" ../../../data/triangle.glb && echo ok
