"$QUATROT" --print -q 1,0,0,0x
