D=../../../data
"$QUATROT" -r z:90 -r z:90 -r z:90 -r z:90 $D/cube.obj | cmp - $D/cube.obj && echo restored
