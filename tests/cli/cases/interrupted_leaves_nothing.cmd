# SIGTERM while the output is half written: the temporary file goes too.
mkdir "$SCRATCH/term" && cd "$SCRATCH/term" || exit 9
{ awk 'BEGIN { for (i = 0; i < 2000; i++) print "v", i, 1, 2 }'; sleep 5; } |
    "$QUATROT" -f obj -r x:90 -o out.obj &
pid=$!
sleep 1
echo "before: $(ls -A | sed 's/-[A-Za-z0-9]*$/-XXXXXX/')"
kill -TERM $pid
wait $pid 2>/dev/null
echo "status $?"
echo "after: $(ls -A)"
