printf "{\"asset\":{\"version\":\"2.0\"}}" > "$SCRATCH/a.gltf"; cd "$SCRATCH" && "$QUATROT" -r z:90 -o out.gltf a.gltf && cmp a.gltf out.gltf && echo same
