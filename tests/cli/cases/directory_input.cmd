"$QUATROT" -r z:90 -f obj .
