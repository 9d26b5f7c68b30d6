# One bad file among good ones: the others are written, the bad one is
# named, nothing is written for it, and the exit status is 1.
D=$(pwd)/../../../data
cd "$SCRATCH" && mkdir bbad bbad/out && cd bbad || exit 9
cp $D/cube.mtl . && cp $D/cube.obj a.obj && cp $D/cube_le.ply b.ply && cp $D/triangle.gltf c.gltf || exit 9
cp $D/cube.obj bad.obj && echo "v 1 nan 2" >> bad.obj
"$QUATROT" -r z:90 -j 2 -O out a.obj bad.obj b.ply c.gltf; s=$?
ls out
"$QUATROT" -r z:90 a.obj | cmp - out/a.obj && echo a.obj ok
exit $s
