# --ply-format turns a PLY into another encoding (a conversion of its
# own); the same encoding stays the lossless stream pass.  The header of
# each output names its encoding.
D=../../../data
"$QUATROT" --quiet -r z:90 --ply-format ascii -o "$SCRATCH/a.ply" $D/cube_le.ply && sed -n 2p "$SCRATCH/a.ply"
"$QUATROT" --quiet -r z:90 --ply-format binary_big_endian -o "$SCRATCH/b.ply" $D/cube_ascii.ply && sed -n 2p "$SCRATCH/b.ply"
"$QUATROT" --quiet -r z:90 -o "$SCRATCH/c.ply" $D/cube.obj && sed -n 2p "$SCRATCH/c.ply"
"$QUATROT" -r z:90 --ply-format ascii $D/cube_ascii.ply | cmp -s - "$SCRATCH/a.ply"; echo "stream pass differs from conversion: $?"
"$QUATROT" -r z:90 --ply-format text $D/cube_ascii.ply; echo "bad encoding $?"
