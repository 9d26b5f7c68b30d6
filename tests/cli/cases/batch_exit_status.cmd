# A batch exits with the status its failed files share, else 1: here 3
# (only gzip-compressed data, which quatrot does not read, failed), then 1
# (that and a malformed OBJ), then 0.
D=$(pwd)/../../../data
cd "$SCRATCH" && mkdir bes bes/out && cd bes || exit 9
printf '\037\213\010\000\000\000\000\000' > a.obj.gz
printf 'v 1 x 0\n' > bad.obj && cp $D/cube_le.ply good.ply || exit 9
"$QUATROT" --quiet -r z:90 -j 1 -O out a.obj.gz good.ply 2>/dev/null; echo "gzip: $?"
"$QUATROT" --quiet -r z:90 -j 1 -O out a.obj.gz bad.obj good.ply 2>/dev/null; echo "gzip and bad: $?"
"$QUATROT" --quiet -r z:90 -O out good.ply; echo "good: $?"
ls out
