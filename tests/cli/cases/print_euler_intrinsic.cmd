"$QUATROT" --print -e ZYX:90,0,0
