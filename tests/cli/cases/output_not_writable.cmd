"$QUATROT" -r z:90 -o /proc/version ../../../data/cube.obj
