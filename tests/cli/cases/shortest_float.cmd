printf "v 1 0 0\nvn 0 0 1\n" | "$QUATROT" -r z:30
