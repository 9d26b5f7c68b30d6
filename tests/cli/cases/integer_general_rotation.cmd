"$QUATROT" -r z:45 -o "$SCRATCH/int.ply" ../../../data/cube_short.ply; s=$?; test ! -e "$SCRATCH/int.ply" && exit $s
