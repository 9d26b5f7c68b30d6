# -f names the input's format whatever its name or content says: OBJ text
# read as OFF or as Draco is malformed, exit 1, nothing written; -t drc
# and an -o name ending in .drc write Draco.
D=../../../data
"$QUATROT" -f drc -r z:90 -o "$SCRATCH/fmt.obj" $D/cube.obj; echo "-f drc: $?"
"$QUATROT" -f off -r z:90 -o "$SCRATCH/fmt.obj" $D/cube.obj; echo "-f off: $?"
ls "$SCRATCH" | grep -c fmt
"$QUATROT" --quiet -t drc -r z:90 -o "$SCRATCH/fmt.drc" $D/cube.obj; echo "-t drc: $?"
"$QUATROT" --quiet -r z:90 -o "$SCRATCH/fmt2.drc" $D/cube.obj; echo "-o x.drc: $?"
head -c 5 "$SCRATCH/fmt2.drc"; echo
