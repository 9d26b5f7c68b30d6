# Each limit can be lowered and raised, by QUATROT_MAX_NAME or --limit
# NAME=VALUE (the option wins): a legitimate file over a lowered limit is
# refused with exit 3 and nothing written, and the same file goes
# through once the limit is raised to what it needs.
D=../../../data
python3 ../tools/gltf_asset.py limits "$SCRATCH/raised" &&
cp $D/triangle.gltf $D/triangle.glb $D/cube_le.ply "$SCRATCH/raised" &&
cd "$SCRATCH/raised" || exit 9
QUATROT_MAX_ACCESSOR=2 "$QUATROT" -r x:90 triangle.gltf -o t.gltf; echo "accessor=2 $?"
QUATROT_MAX_ACCESSOR=2 "$QUATROT" --limit accessor=3 -r x:90 triangle.gltf -o t.gltf; echo "accessor=3 $?"
"$QUATROT" --limit input=100 -r x:90 triangle.glb -o t.glb; echo "input=100 $?"
"$QUATROT" --limit input=100 -r x:90 -f glb -o t2.glb < triangle.glb; echo "input=100 stdin $?"
"$QUATROT" --limit input=1k -r x:90 triangle.glb -o t.glb; echo "input=1k $?"
"$QUATROT" --limit node-depth=11 -r x:90 deep.gltf -o d.gltf; echo "node-depth=11 $?"
"$QUATROT" --limit json-depth=15 -r x:90 deep.gltf -o d.gltf; echo "json-depth=15 $?"
"$QUATROT" --limit node-depth=12 --limit json-depth=16 -r x:90 deep.gltf -o d.gltf; echo "depths $?"
QUATROT_MAX_PLY_HEADER=339 "$QUATROT" -r x:90 cube_le.ply -o c.ply; echo "ply-header=339 $?"
QUATROT_MAX_PLY_HEADER=340 "$QUATROT" -r x:90 cube_le.ply -o c.ply; echo "ply-header=340 $?"
ls
