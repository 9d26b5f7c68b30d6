"$QUATROT" --print -r q:90
