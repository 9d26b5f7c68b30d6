# --verify reads each output back and compares every value with the
# exact rotation of the input and, for OBJ and PLY, every other byte:
# one line each on stdout, exit 0.  Quarter-turns are exact; 37 degrees
# about a pivot stays within a float ulp of |p|.  -i keeps the input to
# compare with though its name is replaced; standard input is spooled to
# be read again; -O verifies each file of a batch.
D=$(cd ../../../data && pwd)
T=$(cd ../tools && pwd)
cd "$SCRATCH" || exit 9
"$QUATROT" -r x:90 --verify $D/cube.obj -o "v1.obj" &&
"$QUATROT" -r 1,2,3:37 -p 1,0,0 --verify $D/cube.obj -o "v2.obj" &&
"$QUATROT" -r y:-61 --verify $D/cube_be.ply -o "v3.ply" &&
"$QUATROT" -r y:-61 --verify $D/cube_f64.ply -o "v4.ply" &&
"$QUATROT" -r x:-90 --verify $D/tower_zup.gltf -o "v5.gltf" &&
"$QUATROT" -r z:30 -m root --verify $D/triangle.glb -o "v6.glb" &&
cp $D/cube_ascii.ply "v7.ply" &&
cd "$SCRATCH" && "$QUATROT" -r z:45 -i --verify v7.ply &&
cat "$D/cube.obj" | "$QUATROT" -r y:90 --verify -f obj -o v8.obj &&
mkdir batch && "$QUATROT" -r x:90 --verify -j 1 -O batch "$D/cube.obj" \
    "$D/cube_le.ply"
