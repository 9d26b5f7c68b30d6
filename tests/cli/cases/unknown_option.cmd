"$QUATROT" --bogus
