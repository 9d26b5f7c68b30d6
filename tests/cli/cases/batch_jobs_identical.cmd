# -j 1 and -j 4 write the same bytes, file for file.
D=$(pwd)/../../../data
cd "$SCRATCH" && mkdir bj bj/j1 bj/j4 && cd bj || exit 9
cp $D/cube.mtl . || exit 9
for f in cube.obj cube_le.ply cube_be.ply cube_f64.ply cube_ascii.ply triangle.glb triangle.gltf; do
	for k in 1 2; do cp $D/$f "$k-$f"; done
done
"$QUATROT" -r 0.3,-1,2:71.5 -j 1 -O j1 [12]-* || exit 8
"$QUATROT" -r 0.3,-1,2:71.5 -j 4 -O j4 [12]-* || exit 7
ls j4 | wc -l
diff -r j1 j4 && echo identical
