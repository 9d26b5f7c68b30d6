# off, stl and drc are formats quatrot knows by name but does not handle:
# as for -o x.stl, exit 3, nothing written.
D=../../../data
for f in off stl drc; do "$QUATROT" -f $f -r z:90 $D/cube.obj; echo "-f $f: $?"; done
for f in off stl drc; do "$QUATROT" -t $f -r z:90 -o "$SCRATCH/fmt.$f" $D/cube.obj; echo "-t $f: $?"; done
"$QUATROT" -r z:90 -o "$SCRATCH/fmt.stl" $D/cube.obj; echo "-o x.stl: $?"
ls "$SCRATCH" | grep fmt | wc -l
