# -i writes no binary to the terminal, so it is not refused there, alone
# or in a batch.
cp ../../../data/cube_le.ply "$SCRATCH/tty_le.ply" && cp ../../../data/cube_be.ply "$SCRATCH/tty_be.ply" || exit 9
script -qec "\"$QUATROT\" -i -r z:90 \"$SCRATCH/tty_le.ply\"; echo status \$?; \"$QUATROT\" -i -r z:90 \"$SCRATCH/tty_le.ply\" \"$SCRATCH/tty_be.ply\"; echo status \$?" /dev/null | tr -d "\r"
