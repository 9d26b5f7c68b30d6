D=../../../data
# The mean of the cube's eight corners is (0.5, 0.5, 0.5).
"$QUATROT" -p centroid -r z:90 $D/cube.obj > "$SCRATCH/c.obj" && python3 ../tools/rotated.py $D/cube.obj "$SCRATCH/c.obj" -r z:90 -p 0.5,0.5,0.5 && "$QUATROT" -p 0.5,0.5,0.5 -r z:-90 < "$SCRATCH/c.obj" | cmp - $D/cube.obj && echo restored
