"$QUATROT" --kernel scalar --print -r 0,0,5:90deg
