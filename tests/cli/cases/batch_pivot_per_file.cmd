# A centre pivot is each file's own: a batch writes what single runs do.
D=$(pwd)/../../../data
cd "$SCRATCH" && mkdir bpiv bpiv/out && cd bpiv || exit 9
cp $D/cube.mtl . && cp $D/cube.obj a.obj && sed 's/^v 1 /v 9 /' $D/cube.obj > b.obj && cp $D/cube_le.ply c.ply || exit 9
"$QUATROT" -p center -r y:33 -j 3 -O out a.obj b.obj c.ply || exit 8
for f in a.obj b.obj c.ply; do
	"$QUATROT" -p center -r y:33 $f | cmp - out/$f && echo "$f as alone"
done
