D=../../../data
mkdir "$SCRATCH/ipf" && cp $D/cube.obj "$SCRATCH/ipf/x.obj" && echo "v 1 nan 2" >> "$SCRATCH/ipf/x.obj" && cp "$SCRATCH/ipf/x.obj" "$SCRATCH/ipf.orig"
cd "$SCRATCH/ipf" && "$QUATROT" -i -r 1,2,3:37 x.obj; s=$?; cmp x.obj ../ipf.orig && ls -A; exit $s
