printf "v 1 0 0\n" | "$QUATROT" --digits 3 -r z:30
