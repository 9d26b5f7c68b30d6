# Without -t, the extension of -o names the output format; an extension
# quatrot does not know keeps the input's.
D=../../../data
O="$SCRATCH/fmt"
mkdir "$O" || exit 9
"$QUATROT" -r z:90 -o "$O/turned.glb" $D/triangle.gltf && head -c 4 "$O/turned.glb" && echo
"$QUATROT" -r z:90 -t glb $D/triangle.gltf | cmp - "$O/turned.glb" && echo "same as -t glb"
"$QUATROT" -r z:90 -o "$O/back.gltf" $D/triangle.glb && head -c 1 "$O/back.gltf" && echo
"$QUATROT" -r z:90 -o "$O/turned.txt" $D/cube.obj && "$QUATROT" -r z:90 $D/cube.obj | cmp - "$O/turned.txt" && echo "txt is obj"
"$QUATROT" -r z:90 -o "$O/turned.PLY" $D/cube_le.ply && echo "PLY is ply"
"$QUATROT" -r z:90 -o "$O/turned.ply" $D/cube.obj; echo "obj to ply $?"
ls "$O"
