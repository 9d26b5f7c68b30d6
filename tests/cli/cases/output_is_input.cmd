D=../../../data
cp $D/cube_le.ply "$SCRATCH/same.ply" && "$QUATROT" -r z:90 -o "$SCRATCH/same.ply" "$SCRATCH/same.ply" && python3 ../tools/rotated.py $D/cube_le.ply "$SCRATCH/same.ply" -r z:90 && "$QUATROT" -r z:-90 "$SCRATCH/same.ply" -o "$SCRATCH/same.ply" && cmp "$SCRATCH/same.ply" $D/cube_le.ply && echo restored
