# A batch exits with the status its failed files share, else 1: here 3
# (only an STL, which this version does not read, failed), then 1 (an STL
# and a malformed OBJ), then 0.
D=$(pwd)/../../../data
cd "$SCRATCH" && mkdir bes bes/out && cd bes || exit 9
printf 'solid s\nfacet normal 0 0 1\nendsolid s\n' > a.stl
printf 'v 1 x 0\n' > bad.obj && cp $D/cube_le.ply good.ply || exit 9
"$QUATROT" --quiet -r z:90 -j 1 -O out a.stl good.ply 2>/dev/null; echo "stl: $?"
"$QUATROT" --quiet -r z:90 -j 1 -O out a.stl bad.obj good.ply 2>/dev/null; echo "stl and bad: $?"
"$QUATROT" --quiet -r z:90 -O out good.ply; echo "good: $?"
ls out
