D=../../../data
"$QUATROT" -r x:90 $D/cube_ascii.ply > "$SCRATCH/q.ply" || exit 9
awk 'function neg(t) { return t == "0" ? t : (substr(t, 1, 1) == "-" ? substr(t, 2) : "-" t) }
body && n < 8 { n++; $0 = $1 " " neg($3) " " $2 " " $4 " " neg($6) " " $5 " " $7 " " $8 " " $9 }
/^end_header/ { body = 1 } { print }' $D/cube_ascii.ply | cmp - "$SCRATCH/q.ply" && echo identical
