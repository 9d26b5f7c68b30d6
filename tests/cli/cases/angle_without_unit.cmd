"$QUATROT" -r y:1.5708 ../../../data/cube.obj > "$SCRATCH/a.obj" || exit 9
"$QUATROT" -r y:1.5708deg ../../../data/cube.obj | cmp - "$SCRATCH/a.obj" && echo same
