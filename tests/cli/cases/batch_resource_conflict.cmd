# In one -O DIR, an input never overwrites a file another input of the
# batch put there: two .gltf with a buffer of one name (the second fails,
# nothing of it written), and OBJs whose libraries share a name (the same
# bytes are fine, other bytes are kept with a warning).  One thread: the
# command line's order.
D=$(pwd)/../../../data
T=$(pwd)/../tools
cd "$SCRATCH" && mkdir -p brc/g1 brc/g2 brc/o1 brc/o2 brc/o3 brc/out && cd brc || exit 9
python3 $T/gltf_asset.py make g1 >/dev/null && python3 $T/gltf_asset.py make g2 >/dev/null || exit 9
mv g1/a.gltf g1/x.gltf && mv g2/a.gltf g2/y.gltf || exit 9
for o in o1 o2 o3; do cp $D/cube.obj $o/$o.obj && cp $D/cube.mtl $o/ || exit 9; done
echo "Ka 1 1 1" >> o2/cube.mtl
"$QUATROT" -r z:90 -j 1 -O out g1/x.gltf g2/y.gltf o1/o1.obj o2/o2.obj o3/o3.obj
echo "status $?"
ls out
"$QUATROT" -r z:90 -o x.gltf g1/x.gltf && cmp a.bin out/a.bin && echo "a.bin is x.gltf's"
cmp $D/cube.mtl out/cube.mtl && echo "cube.mtl is o1's"
