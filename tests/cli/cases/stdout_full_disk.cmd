"$QUATROT" -r z:90 ../../../data/cube.obj > /dev/full
