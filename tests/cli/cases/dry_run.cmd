D=../../../data
"$QUATROT" -n -r 1,2,3:37 -o "$SCRATCH/dry.obj" $D/cube.obj && test ! -e "$SCRATCH/dry.obj" && echo nothing written
