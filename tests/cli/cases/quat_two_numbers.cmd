"$QUATROT" --print -q 1,2
