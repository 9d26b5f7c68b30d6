# Issue 9 item 10: a re-encoded Draco stream replaces the old one's bytes.
# A GLB whose BIN chunk holds a Draco stream, then a plain view and an
# image, rotated generally: computed from the output's JSON by
# glb_layout.py, the BIN chunk is exactly the referenced views laid end to
# end (each at a multiple of 4, or of its byteStride if larger, in their
# order), the BIN chunk grows by no more than the stream did (plus
# padding), and the image's bytes are unchanged.  An identity rotation is
# byte-identical.  Before the fix the old stream stayed in the chunk,
# unreferenced, and the new one went after the image in a view of its own.
S=../../gltf/synthetic.py
L=$(pwd)/../tools/glb_layout.py
python3 $S "$SCRATCH/dc" draco-compact.glb || exit 9
cd "$SCRATCH/dc/gltf" || exit 9
"$QUATROT" -r 1,2,3:37 draco-compact.glb -o out.glb || exit 8
"$QUATROT" -r x:0 draco-compact.glb -o same.glb || exit 7
cmp draco-compact.glb same.glb && echo "identity: byte-identical"
python3 "$L" draco-compact.glb out.glb
