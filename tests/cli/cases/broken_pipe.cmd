awk 'BEGIN { for (i = 0; i < 200000; i++) print "v", i, i / 7, -i }' > "$SCRATCH/big.obj"
("$QUATROT" -r 1,2,3:37 "$SCRATCH/big.obj"; echo "exit $?" >&2) | head -c 1 > /dev/null
