"$QUATROT" --print -r x90
