# A 28-byte Draco stream that claims 400 million faces: refused before
# Draco sees the stream (exit 3), nothing written.
T=../tools/gltf_asset.py
python3 $T draco "$SCRATCH/bomb" 400000000 3 1200000000 &&
cd "$SCRATCH/bomb" && "$QUATROT" -r x:90 d.glb -o out.glb; s=$?; ls; exit $s
