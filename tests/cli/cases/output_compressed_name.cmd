# An output named as compressed is not written as plain text: exit 3.
D=$(pwd)/../../../data
mkdir "$SCRATCH/packed" && cd "$SCRATCH/packed" || exit 9
"$QUATROT" -r z:90 -o out.obj.gz "$D/cube.obj"; s=$?
ls; exit $s
