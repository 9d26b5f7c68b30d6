# -p center and -p centroid read compressed positions: Draco streams and
# meshopt views are decoded for the pivot, as for --verify.  The centre of
# the meshopt asset is checked by an evaluator that shares nothing with
# quatrot (tests/cli/tools/scene_pivots.py): the new root node of -m root
# turns about it.  The Draco asset's pivots are certified by --verify.
G=$(cd ../../gltf && pwd)
T=$(cd ../tools && pwd)
cd "$SCRATCH" || exit 9
python3 "$G/synthetic.py" syn meshopt-compact.glb draco-quantized.glb \
    draco-compact.glb || exit 9
"$QUATROT" -m root -r 1,2,3:37 -p center syn/gltf/meshopt-compact.glb \
    -o root.glb || exit 1
python3 "$T/scene_pivots.py" syn/gltf/meshopt-compact.glb root.glb || exit 1
for f in meshopt-compact draco-quantized draco-compact; do
	for p in center centroid; do
		"$QUATROT" -r 1,2,3:37 -p $p --verify syn/gltf/$f.glb \
		    -o $f-$p.glb || exit 1
	done
done
