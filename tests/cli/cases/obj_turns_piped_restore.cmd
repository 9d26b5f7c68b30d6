D=../../../data
for a in x:90 y:90 z:-90; do "$QUATROT" -r $a $D/cube.obj | "$QUATROT" -f obj -r $a -r $a -r $a | cmp - $D/cube.obj || exit 1; done
"$QUATROT" -r 1,1,1:120 $D/cube.obj | "$QUATROT" -r 1,1,1:120 -r 1,1,1:120 | cmp - $D/cube.obj && echo restored
