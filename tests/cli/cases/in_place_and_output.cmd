"$QUATROT" -i -o x.obj -r z:90 ../../../data/cube.obj
