D=../../../data
# Each first turn is checked on its own (a turn the wrong way also restores).
for a in x:90 y:90 z:-90; do "$QUATROT" -r $a $D/cube.obj > "$SCRATCH/t.obj" && python3 ../tools/rotated.py $D/cube.obj "$SCRATCH/t.obj" -r $a && "$QUATROT" -f obj -r $a -r $a -r $a < "$SCRATCH/t.obj" | cmp - $D/cube.obj || exit 1; done
"$QUATROT" -r 1,1,1:120 $D/cube.obj > "$SCRATCH/t.obj" && python3 ../tools/rotated.py $D/cube.obj "$SCRATCH/t.obj" -r 1,1,1:120 && "$QUATROT" -r 1,1,1:120 -r 1,1,1:120 < "$SCRATCH/t.obj" | cmp - $D/cube.obj && echo restored
