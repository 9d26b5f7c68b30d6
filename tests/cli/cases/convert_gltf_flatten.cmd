# A glTF asset into a mesh format: the default scene at rest in world
# space, one mesh; what the mesh cannot hold (here the tower's animation)
# is named with its count.  A mesh into .gltf: its buffer beside it in
# STEM.bin, or as a data: URI on standard output.
D=$(pwd)/../../../data
mkdir "$SCRATCH/cgf" && cd "$SCRATCH/cgf" || exit 9
"$QUATROT" -r x:-90 -o tower.obj $D/tower_zup.gltf 2>&1 | sed 's|^.*data/||'
grep -c '^v ' tower.obj
grep -c '^f ' tower.obj
"$QUATROT" --strict -r x:-90 -o strict.ply $D/tower_zup.gltf 2>/dev/null; echo "strict $?"
"$QUATROT" -r x:90 -o "my cube.gltf" $D/cube.obj 2>/dev/null; echo "gltf $?"
ls
grep -o '"uri":"[^"]*"' "my cube.gltf"
"$QUATROT" -r x:90 -t gltf $D/cube.obj 2>/dev/null | grep -o '"uri":"data:application/octet-stream;base64,' 
