"$QUATROT" --print --quat-xyzw 0,-0,0,0e3
