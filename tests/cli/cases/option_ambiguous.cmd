"$QUATROT" --qu 1,0,0,0 ../../../data/cube.obj
