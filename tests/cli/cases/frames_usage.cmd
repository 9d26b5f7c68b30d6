# --frames needs -o with exactly one %d (flags 0 and a width allowed,
# %% for a percent sign), a file to read more than once, and no -i or
# -O: usage errors (exit 2), nothing read or written.
D=../../../data
mkdir "$SCRATCH/fu" || exit 9
"$QUATROT" --frames 4 -r z:360 $D/cube.obj; echo "no -o $?"
"$QUATROT" --frames 4 -r z:360 $D/cube.obj -o "$SCRATCH/fu/turn.obj"; echo "no %d $?"
"$QUATROT" --frames 4 -r z:360 $D/cube.obj -o "$SCRATCH/fu/t%s.obj"; echo "%s $?"
"$QUATROT" --frames 4 -r z:360 $D/cube.obj -o "$SCRATCH/fu/t%d-%d.obj"; echo "two %d $?"
"$QUATROT" --frames 4 -r z:360 -o "$SCRATCH/fu/t%d.obj" < $D/cube.obj; echo "stdin $?"
"$QUATROT" --frames 4 -r z:360 -i "$SCRATCH/fu/x.obj"; echo "-i $?"
"$QUATROT" --frames 0 -r z:360 $D/cube.obj -o "$SCRATCH/fu/t%d.obj"; echo "zero $?"
"$QUATROT" --frames 2 -r z:360 $D/cube.obj -o "$SCRATCH/fu/100%%-%d.obj"; echo "percent $?"
ls "$SCRATCH/fu"
