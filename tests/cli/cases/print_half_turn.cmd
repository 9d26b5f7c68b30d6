"$QUATROT" --print -r y:0.5turn
