# Every format is refused an output folder that is missing or not a folder,
# with the same message, before the input is read.
D=../../../data
"$QUATROT" -r z:90 -o no/such/out.gltf $D/triangle.gltf; echo "gltf $?"
"$QUATROT" -r z:90 -o no/such/out.glb $D/triangle.glb; echo "glb $?"
"$QUATROT" -r z:90 -o no/such/out.ply no-such-input.ply; echo "ply $?"
"$QUATROT" -r z:90 -o $D/cube.obj/out.gltf $D/triangle.gltf; echo "not a folder $?"
