"$QUATROT" --print
