"$QUATROT" --print -r x:90 -r x:-90
