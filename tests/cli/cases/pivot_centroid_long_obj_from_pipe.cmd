# An OBJ longer than the 4 MiB that OBJ reads at a time, from a pipe.
awk 'BEGIN { for (i = 0; i < 450000; i++) printf "v %d 0.5 -%d\n", i % 7, i % 3 }' > "$SCRATCH/big.obj"
"$QUATROT" -p centroid -r x:90 "$SCRATCH/big.obj" > "$SCRATCH/file.obj" || exit 9
cat "$SCRATCH/big.obj" | "$QUATROT" -p centroid -r x:90 > "$SCRATCH/pipe.obj" || exit 8
cmp "$SCRATCH/file.obj" "$SCRATCH/pipe.obj" && wc -c < "$SCRATCH/big.obj"
