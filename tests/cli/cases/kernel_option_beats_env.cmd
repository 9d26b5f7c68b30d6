QUATROT_KERNEL=fast "$QUATROT" --kernel scalar --print -r z:90
