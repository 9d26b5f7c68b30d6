"$QUATROT" in.obj
