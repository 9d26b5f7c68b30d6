"$QUATROT" --print --align z:y
