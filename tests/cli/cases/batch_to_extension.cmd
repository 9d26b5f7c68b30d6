# -t with -O changes each output's extension (gltf <-> glb here); the
# GLB equals the single-file -t glb run.
D=$(pwd)/../../../data
cd "$SCRATCH" && mkdir bt bt/glb bt/gltf && cd bt || exit 9
cp $D/triangle.gltf $D/tower_zup.gltf $D/tower_zup.bin $D/triangle.glb . || exit 9
"$QUATROT" -r y:90 -t glb -O glb triangle.gltf tower_zup.gltf || exit 8
ls glb
"$QUATROT" -r y:90 -t glb -o one.glb tower_zup.gltf && cmp one.glb glb/tower_zup.glb && echo same as alone
mv triangle.glb tri.glb
"$QUATROT" -r y:90 -t gltf -O gltf tri.glb || exit 7
ls gltf
"$QUATROT" -r y:90 -t glb -O glb triangle.gltf tri.glb; echo "-t glb over a .glb: $?"
