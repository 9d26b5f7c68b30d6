"$QUATROT" -r z:90 -o no/such/out.obj ../../../data/cube.obj
