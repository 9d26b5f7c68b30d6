"$QUATROT" -f stl -r z:90 ../../../data/cube.obj
