"$QUATROT" --print -r 0,0,0:90
