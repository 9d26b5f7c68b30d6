"$QUATROT" -p middle -r z:90 ../../../data/cube.obj
