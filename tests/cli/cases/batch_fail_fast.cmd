# --fail-fast starts no file after the first failure (one thread: the
# order is the command line's); the default, --keep-going, does them all.
# The -v summary counts the files.
D=$(pwd)/../../../data
cd "$SCRATCH" && mkdir bff bff/out bff/all && cd bff || exit 9
printf 'v 1 x 0\n' > bad.obj
cp $D/cube.obj a.obj && cp $D/cube.obj b.obj && cp $D/cube.mtl . || exit 9
"$QUATROT" -v -r z:90 -j 1 --fail-fast -O out a.obj bad.obj b.obj 2>&1 |
    grep -v 'points' | sed 's/[0-9.]* s$/T s/'
echo "fail-fast: $(ls out | tr "\n" " ")"
"$QUATROT" -r z:90 -j 1 --fail-fast --keep-going -O all a.obj bad.obj b.obj
echo "status $?, keep-going: $(ls all | tr '\n' ' ')"
