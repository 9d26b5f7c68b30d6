"$QUATROT" -v --kernel scalar -r z:90 -o "$SCRATCH/v.ply" ../../../data/cube_le.ply 2>&1 | sed "s/, [0-9.]* s$/, T s/"
