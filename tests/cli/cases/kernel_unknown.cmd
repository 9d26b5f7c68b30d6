"$QUATROT" --kernel neon9 --print
