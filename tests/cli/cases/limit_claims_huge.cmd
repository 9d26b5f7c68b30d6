# Tiny files that claim huge counts are refused at once, before anything
# is allocated or looped over, naming the limit and how to raise it: an
# accessor of 2^40 elements (exit 3), 16 meshopt bytes that claim 1.2 GB
# (exit 3), and a PLY header that claims 4 billion vertices in 60 bytes
# (exit 1: the file ends first).  Nothing is written.
T=../tools/gltf_asset.py
python3 $T limits "$SCRATCH/huge" && cd "$SCRATCH/huge" || exit 9
timeout 10 "$QUATROT" -r x:90 sparse.gltf -o out.gltf; echo "sparse $?"
timeout 10 "$QUATROT" -r x:90 meshopt.gltf -o out.gltf; echo "meshopt $?"
printf 'ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n' > v.ply
timeout 10 "$QUATROT" -r x:90 v.ply -o out.ply; echo "ply $?"
ls
