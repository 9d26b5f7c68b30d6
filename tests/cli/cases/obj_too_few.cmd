cd "$SCRATCH" && printf "# c\n\nvn 1 2\n" > few.obj && "$QUATROT" -r z:90 few.obj
