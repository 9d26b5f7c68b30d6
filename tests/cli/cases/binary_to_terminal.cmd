script -qec "\"$QUATROT\" -r z:90 ../../../data/cube_le.ply; echo status \$?" /dev/null | tr -d "\r"
