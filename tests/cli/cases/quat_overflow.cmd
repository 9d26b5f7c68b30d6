"$QUATROT" --print -q 1e999,0,0,1
