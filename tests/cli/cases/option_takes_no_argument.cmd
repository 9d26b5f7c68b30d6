"$QUATROT" --print=yes -r z:90
