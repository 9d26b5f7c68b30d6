# A SIGTERM ignored when quatrot starts (as nohup or a trap does) stays
# ignored: the rotation finishes and its output is there.
mkdir "$SCRATCH/ign" && cd "$SCRATCH/ign" || exit 9
{ awk 'BEGIN { for (i = 0; i < 2000; i++) print "v", i, 1, 2 }'; sleep 2; } |
    (trap '' TERM; exec "$QUATROT" -f obj -r x:90 -o out.obj) &
pid=$!
sleep 1
kill -TERM $pid
wait $pid 2>/dev/null
echo "status $?"
echo "after: $(ls -A)"
