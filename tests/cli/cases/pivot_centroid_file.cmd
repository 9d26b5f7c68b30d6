D=../../../data
"$QUATROT" -p centroid -r z:90 $D/cube.obj | "$QUATROT" -p 0.5,0.5,0.5 -r z:-90 | cmp - $D/cube.obj && echo restored
