"$QUATROT" --help | head -1
