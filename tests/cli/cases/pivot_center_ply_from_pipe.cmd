# A PLY longer than the 1 MiB read at first, from a pipe.
awk 'BEGIN { n = 120000; printf "ply\nformat ascii 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\nend_header\n", n
	for (i = 0; i < n; i++) printf "%d 0.5 -%d\n", i % 7, i % 3 }' > "$SCRATCH/big.ply"
for p in center centroid; do
	"$QUATROT" -p $p -r z:90 "$SCRATCH/big.ply" > "$SCRATCH/file.ply" || exit 9
	cat "$SCRATCH/big.ply" | "$QUATROT" -f ply -p $p -r z:90 > "$SCRATCH/pipe.ply" || exit 8
	cmp "$SCRATCH/file.ply" "$SCRATCH/pipe.ply" && echo same
done
