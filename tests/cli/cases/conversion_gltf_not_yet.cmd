# A glTF asset is not flattened into a mesh yet, a mesh is not written as
# .gltf (GLB is), and Draco files are not read: exit 3, nothing written.
D=../../../data
"$QUATROT" -r z:90 -o "$SCRATCH/cgn.obj" $D/triangle.glb; echo "glb to obj $?"
"$QUATROT" -r z:90 -o "$SCRATCH/cgn.gltf" $D/cube.obj; echo "obj to gltf $?"
"$QUATROT" -r z:90 -t drc -o "$SCRATCH/cgn.drc" $D/cube.obj; echo "obj to drc $?"
ls "$SCRATCH" | grep -c cgn
exit 0
