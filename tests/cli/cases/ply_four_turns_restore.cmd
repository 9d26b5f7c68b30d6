D=../../../data
# One turn must be the turn asked for (four turns the wrong way restore too).
for f in cube_ascii.ply cube_le.ply cube_be.ply cube_f64.ply cube_short.ply; do
"$QUATROT" -r y:90 -o "$SCRATCH/one.$f" $D/$f && python3 ../tools/rotated.py $D/$f "$SCRATCH/one.$f" -r y:90 || exit 1
"$QUATROT" -r y:90 -r y:90 -r y:90 -r y:90 -o "$SCRATCH/$f" $D/$f && cmp "$SCRATCH/$f" $D/$f || exit 1; done; echo restored
