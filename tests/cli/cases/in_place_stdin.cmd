"$QUATROT" -i -r z:90 < ../../../data/cube.obj
