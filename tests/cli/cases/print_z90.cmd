"$QUATROT" --print -r z:90
