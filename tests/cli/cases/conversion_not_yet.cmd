"$QUATROT" -r z:90 -t ply ../../../data/cube.obj
