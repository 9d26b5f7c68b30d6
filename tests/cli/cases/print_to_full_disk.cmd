"$QUATROT" --print -r z:90 > /dev/full
