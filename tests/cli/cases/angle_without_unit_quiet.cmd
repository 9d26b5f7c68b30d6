"$QUATROT" --print -r y:90 -e zyx:0.5,-1.25,0 --quiet -r x:0.25turn > /dev/null
"$QUATROT" --print -e zyx:0.5,-1.25,0 -r y:45.5 -e xyz:90,0.5,0 > /dev/null
