D=../../../data
# One turn must be the turn asked for (four turns the wrong way restore too).
"$QUATROT" -r z:90 $D/cube.obj > "$SCRATCH/one.obj" && python3 ../tools/rotated.py $D/cube.obj "$SCRATCH/one.obj" -r z:90 && "$QUATROT" -r z:90 -r z:90 -r z:90 -r z:90 $D/cube.obj | cmp - $D/cube.obj && echo restored
