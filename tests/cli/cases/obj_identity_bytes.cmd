D=../../../data
"$QUATROT" -r x:90 -r x:-90 $D/cube.obj | cmp - $D/cube.obj && "$QUATROT" -q 5,0,0,0 $D/cube_ascii.ply | cmp - $D/cube_ascii.ply && echo identical
