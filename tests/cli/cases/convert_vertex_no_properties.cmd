# A binary PLY whose vertex element has no properties (records of no
# bytes): converting one with no vertices gives an empty GLB, where it once
# divided by the record size (SIGFPE); one with vertices and a face is
# refused, as no vertex has a position, exit 1, nothing written.
mkdir "$SCRATCH/cvp" && cd "$SCRATCH/cvp" || exit 9
printf 'ply\nformat binary_little_endian 1.0\nelement vertex 0\nelement face 0\nproperty list char char vertex_indices\nend_header\n' > none.ply
"$QUATROT" -r x:90 -o none.glb none.ply 2>&1 | sed 's|^.*none.ply: ||'; echo "none to glb $?"
head -c 4 none.glb; echo
printf 'ply\nformat binary_little_endian 1.0\nelement vertex 3\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n\003\000\000\000\000\001\000\000\000\002\000\000\000' > three.ply
"$QUATROT" -r x:90 -o three.glb three.ply; echo "three to glb $?"
ls
exit 0
