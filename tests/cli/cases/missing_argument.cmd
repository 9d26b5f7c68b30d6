"$QUATROT" --print -r
