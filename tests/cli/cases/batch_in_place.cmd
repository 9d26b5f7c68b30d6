# -i with several inputs rewrites each in place, as the single-file run
# would write it, and leaves no temporary file.
D=$(pwd)/../../../data
cd "$SCRATCH" && mkdir bip && cd bip || exit 9
cp $D/cube.obj $D/cube_be.ply $D/triangle.glb . || exit 9
for f in cube.obj cube_be.ply triangle.glb; do
	"$QUATROT" -r x:-30 -o want.$f $f || exit 7
done
"$QUATROT" -r x:-30 -i -j 3 cube.obj cube_be.ply triangle.glb || exit 8
for f in cube.obj cube_be.ply triangle.glb; do
	cmp $f want.$f && echo "$f rewritten"
done
ls -A | grep quatrot- | wc -l
