# A 28-byte Draco stream that claims 400 million faces, its index accessor
# 1.2 billion elements: refused at once (exit 3) by the limit accessor,
# and with that limit raised, by the limit draco-ratio before Draco sees
# the stream; a ratio raised that far would let Draco try.  Nothing is
# written.
T=../tools/gltf_asset.py
python3 $T draco "$SCRATCH/bomb" 400000000 3 1200000000 &&
cd "$SCRATCH/bomb" || exit 9
"$QUATROT" -r x:90 d.glb -o out.glb; echo "default $?"
"$QUATROT" --limit accessor=2G -r x:90 d.glb -o out.glb; echo "accessor $?"
ls
