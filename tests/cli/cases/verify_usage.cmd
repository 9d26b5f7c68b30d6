# --verify reads a written file back, so it needs a named output, and it
# judges shortest numbers of a scene turned as a whole: not with -n,
# standard output, --digits or --mode local (usage errors, exit 2).
D=../../../data
"$QUATROT" -r x:90 --verify -n $D/cube.obj; echo "exit $?"
"$QUATROT" -r x:90 --verify $D/cube.obj > /dev/null; echo "exit $?"
"$QUATROT" -r x:90 --verify --digits 4 $D/cube.obj -o "$SCRATCH/x.obj"
echo "exit $?"
"$QUATROT" -r x:90 --verify -m local $D/triangle.glb -o "$SCRATCH/x.glb"
echo "exit $?"
