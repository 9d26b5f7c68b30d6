# --spin makes a glTF animation: an OBJ or PLY input is a usage error
# (exit 2, nothing written), as are a zero angle, --duration without
# --spin or not above 0, and --spin with --frames.
D=../../../data
"$QUATROT" --spin y:360 $D/cube.obj -o "$SCRATCH/s.obj"; echo "obj $?"
"$QUATROT" --spin y:0 $D/triangle.glb -o "$SCRATCH/s.glb"; echo "zero $?"
"$QUATROT" -r x:90 --duration 2 $D/triangle.glb -o "$SCRATCH/s.glb"; echo "no spin $?"
"$QUATROT" --spin y:90 --duration 0 $D/triangle.glb -o "$SCRATCH/s.glb"; echo "duration 0 $?"
"$QUATROT" --spin y:90 --frames 4 -r x:90 $D/triangle.glb -o "$SCRATCH/s%d.glb"; echo "frames $?"
ls "$SCRATCH"/s*.obj "$SCRATCH"/s*.glb 2>/dev/null
exit 0
