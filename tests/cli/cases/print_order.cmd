"$QUATROT" --print -r x:90 -r z:90
