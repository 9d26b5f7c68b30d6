"$QUATROT" --help > /dev/full
