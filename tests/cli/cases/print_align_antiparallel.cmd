"$QUATROT" --print --align x:-x
