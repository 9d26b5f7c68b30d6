# Two inputs of one name going into one -O DIR: a usage error before any
# file is read or written (one would overwrite the other).
D=$(pwd)/../../../data
cd "$SCRATCH" && mkdir -p bsame/x bsame/y bsame/out && cd bsame || exit 9
cp $D/cube.obj x/m.obj && cp $D/cube.obj y/m.obj && cp $D/cube.obj z.obj || exit 9
"$QUATROT" -r z:90 -O out z.obj x/m.obj y/m.obj; s=$?
ls -A out
exit $s
