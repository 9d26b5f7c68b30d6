"$QUATROT" -f fbx -r z:90 ../../../data/cube.obj
