"$QUATROT" --print --quat-xyzw 0,0,1,1
