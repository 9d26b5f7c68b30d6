"$QUATROT" --print -q 0,0,0,0
