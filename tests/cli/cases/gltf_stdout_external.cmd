d="$SCRATCH/stdout_ext"; python3 ../tools/gltf_asset.py make "$d" && cd "$d" && "$QUATROT" -r z:90 a.gltf; s=$?; ls; exit $s
