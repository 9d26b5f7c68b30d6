D=../../../data
# The cube spans 0..1 on each axis: its bounding-box centre is (0.5, 0.5, 0.5).
"$QUATROT" -p center -r x:180 -o "$SCRATCH/p.ply" $D/cube_le.ply && python3 ../tools/rotated.py $D/cube_le.ply "$SCRATCH/p.ply" -r x:180 -p 0.5,0.5,0.5 && "$QUATROT" -p center -r x:180 -o "$SCRATCH/back.ply" "$SCRATCH/p.ply" && cmp "$SCRATCH/back.ply" $D/cube_le.ply && echo restored
