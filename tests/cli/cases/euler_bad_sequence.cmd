"$QUATROT" --print -e xxy:1,2,3
