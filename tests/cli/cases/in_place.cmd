D=../../../data
cp $D/cube.obj "$SCRATCH/ip.obj" && "$QUATROT" -i -r z:90 "$SCRATCH/ip.obj" && "$QUATROT" -r z:90 $D/cube.obj | cmp - "$SCRATCH/ip.obj" && ls -A "$SCRATCH" | grep quatrot- | wc -l
