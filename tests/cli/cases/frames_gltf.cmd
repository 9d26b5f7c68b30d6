# --frames on a .gltf with an external buffer: each frame's changed
# buffer is named after the frame (turn-1.bin, turn-2.bin), never one
# name that every frame overwrites, and frame 0 (the identity) keeps the
# input's buffer beside it.  Each frame is checked in world space, every
# animation pose included, by the harness's evaluator.
W=$(pwd)/../../gltf/worldspace.py
cp ../../../data/tower_zup.gltf ../../../data/tower_zup.bin "$SCRATCH/" &&
mkdir "$SCRATCH/out" && cd "$SCRATCH" || exit 9
"$QUATROT" --frames 3 -r y:90 tower_zup.gltf -o out/turn-%d.gltf; echo "frames $?"
ls out
cmp tower_zup.gltf out/turn-0.gltf && echo "frame 0: the input"
for k in 1 2; do
	q=$(python3 -c "import math; a = math.radians(15 * $k); print('%.17g,0,%.17g,0' % (math.cos(a), math.sin(a)))")
	python3 "$W" tower_zup.gltf out/turn-$k.gltf -q "$q" | cut -d: -f1
done
