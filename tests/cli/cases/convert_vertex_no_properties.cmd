# A PLY whose vertex element has no x, y and z: converting one with no
# vertices (records of no bytes) gives an empty GLB, where it once divided
# by the record size (SIGFPE); one with vertices is refused, exit 3,
# nothing written, as no vertex has a position (the vertices were dropped
# with exit 0, or normals alone given zero positions); as a PLY it is
# rotated as ever, its records copied.
mkdir "$SCRATCH/cvp" && cd "$SCRATCH/cvp" || exit 9
printf 'ply\nformat binary_little_endian 1.0\nelement vertex 0\nelement face 0\nproperty list char char vertex_indices\nend_header\n' > none.ply
"$QUATROT" -r x:90 -o none.glb none.ply 2>&1 | sed 's|^.*none.ply: ||'; echo "none to glb $?"
head -c 4 none.glb; echo
printf 'ply\nformat binary_little_endian 1.0\nelement vertex 3\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n\003\000\000\000\000\001\000\000\000\002\000\000\000' > three.ply
"$QUATROT" -r x:90 -o three.glb three.ply; echo "three to glb $?"
printf 'ply\nformat ascii 1.0\nelement vertex 2\nproperty float nx\nproperty float ny\nproperty float nz\nend_header\n1 0 0\n0 1 0\n' > normals.ply
"$QUATROT" -r x:90 -o normals.obj normals.ply; echo "normals to obj $?"
"$QUATROT" --quiet -r x:90 -o turned.ply normals.ply; echo "normals to ply $?"
tail -n 2 turned.ply
ls
exit 0
