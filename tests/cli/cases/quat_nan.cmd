"$QUATROT" --print -q nan,0,0,1
