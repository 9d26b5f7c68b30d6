D=../../../data
"$QUATROT" -p center -r x:180 -o "$SCRATCH/p.ply" $D/cube_le.ply && "$QUATROT" -p center -r x:180 -o "$SCRATCH/back.ply" "$SCRATCH/p.ply" && cmp "$SCRATCH/back.ply" $D/cube_le.ply && echo restored
