# drc is a format quatrot knows by name but does not handle: as for
# -o x.drc, exit 3, nothing written.  -f off reads the OBJ text as OFF,
# which it is not: exit 1.
D=../../../data
"$QUATROT" -f drc -r z:90 $D/cube.obj; echo "-f drc: $?"
"$QUATROT" -t drc -r z:90 -o "$SCRATCH/fmt.drc" $D/cube.obj; echo "-t drc: $?"
"$QUATROT" -r z:90 -o "$SCRATCH/fmt.drc" $D/cube.obj; echo "-o x.drc: $?"
"$QUATROT" -f off -r z:90 -o "$SCRATCH/fmt.obj" $D/cube.obj; echo "-f off: $?"
ls "$SCRATCH" | grep fmt | wc -l
