"$QUATROT" -r z:90 -o "$SCRATCH/b.glb" ../../../data/triangle.glb; s=$?; test ! -e "$SCRATCH/b.glb" && exit $s
