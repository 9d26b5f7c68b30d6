"$QUATROT" --rotation z:90 ../../../data/cube.obj
