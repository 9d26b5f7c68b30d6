d="$SCRATCH/unwritable"; python3 ../tools/gltf_asset.py make "$d" && mkdir -p "$d/out/a.bin" && cd "$d" && "$QUATROT" -r z:90 -o out/a.gltf a.gltf; s=$?; ls out; exit $s
