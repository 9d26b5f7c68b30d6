"$QUATROT" -r z:90 -o /dev/full ../../../data/cube.obj
