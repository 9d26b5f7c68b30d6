D=../../../data
"$QUATROT" -r z:90 $D/cube.obj > "$SCRATCH/q.obj" || exit 9
awk 'function neg(t) { return t == "0" ? t : (substr(t, 1, 1) == "-" ? substr(t, 2) : "-" t) }
$1 == "v" || $1 == "vn" { print $1, neg($3), $2, $4; next } { print }' $D/cube.obj | cmp - "$SCRATCH/q.obj" && echo identical
