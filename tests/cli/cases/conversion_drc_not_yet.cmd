# Draco files are not read or written by this version: exit 3, nothing
# written, from a mesh or a glTF asset.
D=../../../data
"$QUATROT" -r z:90 -t drc -o "$SCRATCH/cdn.drc" $D/cube.obj; echo "obj to drc $?"
"$QUATROT" -r z:90 -o "$SCRATCH/cdn.drc" $D/triangle.glb; echo "glb to drc $?"
ls "$SCRATCH" | grep -c cdn
exit 0
