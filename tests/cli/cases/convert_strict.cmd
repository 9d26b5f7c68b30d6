# --strict: a loss the target forces is exit 3, each named, nothing
# written; without it the same losses are warnings and the file is written.
D=$(pwd)/../../../data
mkdir "$SCRATCH/cs" && cd "$SCRATCH/cs" || exit 9
"$QUATROT" --strict -r x:90 -o strict.stl $D/cube.obj 2>messages; echo "strict $?"
sed 's|^.*data/||' messages && rm messages
ls | grep -c strict
"$QUATROT" --quiet -r x:90 -o loose.stl $D/cube.obj; echo "loose $?"
ls | grep -c loose
exit 0
