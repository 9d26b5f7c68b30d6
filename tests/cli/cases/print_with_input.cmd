"$QUATROT" --print -r x:90 in.obj
