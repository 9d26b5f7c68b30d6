d="$SCRATCH/inplace"; python3 ../tools/gltf_asset.py make "$d" && "$QUATROT" -i -r z:180 "$d/a.gltf" && ls "$d" && python3 ../tools/gltf_asset.py show "$d/a.gltf"
