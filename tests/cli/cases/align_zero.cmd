"$QUATROT" --print --align 0,0,0:y
