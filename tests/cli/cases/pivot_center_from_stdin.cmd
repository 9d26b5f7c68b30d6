D=../../../data
"$QUATROT" -p center -r z:90 < $D/cube.obj > "$SCRATCH/c.obj" || exit 9
awk '$1 == "v" { print $1, 1 - $3, $2, $4; next } $1 == "vn" { print $1, ($3 == "0" ? "0" : -$3), $2, $4; next } { print }' $D/cube.obj | cmp - "$SCRATCH/c.obj" && echo identical
