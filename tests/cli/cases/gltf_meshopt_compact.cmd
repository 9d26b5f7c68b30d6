# Issue 9 item 10: re-encoded EXT_meshopt_compression streams replace the
# old ones' bytes.  A GLB whose BIN chunk starts with two meshopt streams
# (float positions; 8-bit normals with the OCTAHEDRAL filter) over a
# fallback buffer without data, then plain views and an image, rotated
# generally (the normals widened) and by a quarter-turn (kept 8-bit):
# computed from the output's JSON by glb_layout.py, no view is added, the
# BIN chunk is exactly the referenced ranges (views and meshopt ranges)
# laid end to end, each aligned, it grows by no more than the compressed
# data did (plus padding), the image's bytes and the fallback buffer are
# unchanged.  An identity rotation is byte-identical.  Before the fix the
# old streams stayed in the chunk, unreferenced, and the new data went
# into views of its own.
S=../../gltf/synthetic.py
L=$(pwd)/../tools/glb_layout.py
python3 $S "$SCRATCH/mc" meshopt-compact.glb || exit 9
cd "$SCRATCH/mc/gltf" || exit 9
"$QUATROT" -r 1,2,3:37 meshopt-compact.glb -o out.glb || exit 8
"$QUATROT" -r z:90 meshopt-compact.glb -o quarter.glb || exit 8
"$QUATROT" -r x:0 meshopt-compact.glb -o same.glb || exit 7
cmp meshopt-compact.glb same.glb && echo "identity: byte-identical"
echo "-r 1,2,3:37:"
python3 "$L" meshopt-compact.glb out.glb || status=1
echo "-r z:90:"
python3 "$L" meshopt-compact.glb quarter.glb || status=1
exit ${status:-0}
