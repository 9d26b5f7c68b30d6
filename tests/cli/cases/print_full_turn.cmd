"$QUATROT" --print -r -z:360
