"$QUATROT" -m root -r z:90 ../../../data/cube.obj
