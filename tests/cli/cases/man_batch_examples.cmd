# The man page's find | xargs and Makefile examples, taken from the page
# itself, run with quatrot on PATH: each rotated file equals the single
# run's output.
D=$(pwd)/../../../data
page=$(pwd)/../../../man/quatrot.1
block() {	# the literal block of the page whose first line starts with $1
	awk -v first="$1" '
		/^\.Bd -literal/ { getline; on = index($0, first) == 1 }
		on && /^\.Ed/ { on = 0 }
		on { print }' "$page"
}
mkdir -p "$SCRATCH/mbx/bin" "$SCRATCH/mbx/x/models" "$SCRATCH/mbx/m/models" || exit 9
ln -s "$QUATROT" "$SCRATCH/mbx/bin/quatrot" && PATH="$SCRATCH/mbx/bin:$PATH" || exit 9
i=0
while [ $i -lt 40 ]; do
	sed "s/^v 1 /v $i /" $D/cube.obj > "$SCRATCH/mbx/x/models/part $i.obj"
	cp "$SCRATCH/mbx/x/models/part $i.obj" "$SCRATCH/mbx/m/models/p$i.obj"
	i=$((i + 1))
done
cp $D/cube.mtl "$SCRATCH/mbx/x/models/" && cp $D/cube.mtl "$SCRATCH/mbx/m/models/" || exit 9
cd "$SCRATCH/mbx/x" && cp -R models orig || exit 9
block "find models" > run.sh && sh run.sh || exit 8
n=0
for f in orig/*.obj; do
	quatrot --align z:y "$f" | cmp -s - "models/${f#orig/}" && n=$((n + 1))
done
echo "xargs: $n of 40 rotated in place"
cd "$SCRATCH/mbx/m" && block "MODELS =" > Makefile || exit 9
# Run as a make of its own, not as a part of the make that runs the tests.
env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL make -s -j4 || exit 7
n=0
for f in models/*.obj; do
	quatrot --align z:y "$f" | cmp -s - "yup/${f#models/}" && n=$((n + 1))
done
echo "make -j4: $n of 40 written, $(ls yup | grep -c mtl) material library"
