# A batch exits with the status its failed files share, else 1: here 3
# (only a Draco file, which this version does not read, failed), then 1
# (that and a malformed OBJ), then 0.
D=$(pwd)/../../../data
cd "$SCRATCH" && mkdir bes bes/out && cd bes || exit 9
printf 'DRACO\002\002\001\001\000\000\000\000' > a.drc
printf 'v 1 x 0\n' > bad.obj && cp $D/cube_le.ply good.ply || exit 9
"$QUATROT" --quiet -r z:90 -j 1 -O out a.drc good.ply 2>/dev/null; echo "drc: $?"
"$QUATROT" --quiet -r z:90 -j 1 -O out a.drc bad.obj good.ply 2>/dev/null; echo "drc and bad: $?"
"$QUATROT" --quiet -r z:90 -O out good.ply; echo "good: $?"
ls out
