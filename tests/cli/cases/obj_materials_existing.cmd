# A material file already at the destination with the same bytes is fine;
# a different one is kept, not overwritten, and named in a warning.  In
# the input's own folder (-i, or -o beside it) nothing is copied.
D=$(pwd)/../../../data
cd "$SCRATCH" && mkdir -p mex/in mex/same mex/other && cd mex || exit 9
cp $D/cube.obj $D/cube.mtl in/ && cp $D/cube.mtl same/ && echo mine > other/cube.mtl || exit 9
"$QUATROT" -r z:90 -o same/cube.obj in/cube.obj && echo "same: $?"
"$QUATROT" -r z:90 -o other/cube.obj in/cube.obj && echo "other: $?"
cat other/cube.mtl
"$QUATROT" -r z:90 -o in/beside.obj in/cube.obj && ls in
