# The Draco stream's face count and the indices accessor disagree: the
# input is malformed (exit 1), nothing written.
T=../tools/gltf_asset.py
python3 $T draco "$SCRATCH/dm" 2 4 3 &&
cd "$SCRATCH/dm" && "$QUATROT" -r x:90 d.glb -o out.glb; s=$?; ls; exit $s
