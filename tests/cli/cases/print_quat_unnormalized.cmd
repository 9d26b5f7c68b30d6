"$QUATROT" --print -q 2,0,0,2
