# An OBJ or PLY in which nothing was rotated warns, and is still written;
# --quiet silences the warning.
mkdir "$SCRATCH/no_vertices_warning" && cd "$SCRATCH/no_vertices_warning" || exit 9
printf '# no vertices\ng a\nvt 0.5 0.5\n' > none.obj
printf 'ply\nformat ascii 1.0\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n' > none.ply
"$QUATROT" -r z:90 -o out.obj none.obj && cmp out.obj none.obj && echo "obj written"
"$QUATROT" -r z:90 none.ply | cmp - none.ply && echo "ply written"
"$QUATROT" --quiet -r z:90 none.obj | cmp - none.obj && echo "quiet"
