# Usage errors of the batch forms, each before any file is read.
D=../../../data
"$QUATROT" -r z:90 $D/cube.obj $D/cube_le.ply; echo $?
"$QUATROT" -r z:90 -O "$SCRATCH" -o x.obj $D/cube.obj; echo $?
"$QUATROT" -r z:90 -O "$SCRATCH" -i $D/cube.obj; echo $?
"$QUATROT" -r z:90 -O "$SCRATCH" $D/cube.obj - < $D/cube.obj; echo $?
"$QUATROT" -r z:90 -O "$SCRATCH"; echo $?
"$QUATROT" -r z:90 -j 0 -O "$SCRATCH" $D/cube.obj; echo $?
"$QUATROT" -r z:90 -i $D/cube.obj ./$D/cube.obj; echo $?
"$QUATROT" -r z:90 -O nowhere/out $D/cube.obj; echo $?
