# SIGTERM while two files of a batch are half written on two threads: both
# temporary files go, and the signal ends quatrot.  The inputs are FIFOs
# that stall, so both threads are mid-file when the signal comes.
mkdir -p "$SCRATCH/bterm/out" && cd "$SCRATCH/bterm" || exit 9
mkfifo a.obj b.obj || exit 9
for f in a.obj b.obj; do
	{ awk 'BEGIN { for (i = 0; i < 2000; i++) print "v", i, 1, 2 }'; sleep 5; } > $f &
done
"$QUATROT" -r x:90 -j 2 -O out a.obj b.obj &
pid=$!
sleep 1
echo "before: $(ls -A out | sed 's/-[A-Za-z0-9]*$/-XXXXXX/' | tr '\n' ' ')"
kill -TERM $pid
wait $pid 2>/dev/null
echo "status $?"
echo "after: $(ls -A out)"
