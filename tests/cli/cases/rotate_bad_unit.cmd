"$QUATROT" --print -r x:90degs
