"$QUATROT" -r z:90 nope.obj
