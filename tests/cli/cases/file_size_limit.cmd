# ulimit -f: the write fails with EFBIG, reported; no partial file.
mkdir "$SCRATCH/fsize" && cd "$SCRATCH/fsize" || exit 9
awk 'BEGIN { for (i = 0; i < 2000; i++) print "v", i, 1, 2 }' > in.obj
(ulimit -f 8 && "$QUATROT" -r x:90 in.obj -o out.obj)
s=$?
ls -A
exit $s
