cd "$SCRATCH" && printf "v 1 2 inf\n" > inf.obj && "$QUATROT" -n -r z:90 inf.obj
