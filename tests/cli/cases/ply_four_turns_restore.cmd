D=../../../data
for f in cube_ascii.ply cube_le.ply cube_be.ply cube_f64.ply cube_short.ply; do
"$QUATROT" -r y:90 -r y:90 -r y:90 -r y:90 -o "$SCRATCH/$f" $D/$f && cmp "$SCRATCH/$f" $D/$f || exit 1; done; echo restored
