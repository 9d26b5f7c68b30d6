# Counts an OFF or binary STL claims are checked against the file's size
# before anything is read: a tiny file claiming millions is refused at
# once, exit 1, nothing written.
cd "$SCRATCH" || exit 9
printf 'OFF\n4000000000 1 0\n0 0 0\n' > huge.off
printf 'OFF\n3 900000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n' > many.off
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4000000000 0 1 2\n' > corners.off
{ head -c 80 /dev/zero; printf '\377\377\377\017'; head -c 50 /dev/zero; } > huge.stl
for f in huge.off many.off corners.off huge.stl; do
	"$QUATROT" -r z:90 -o out.obj $f; echo "$f $?"
done
ls | grep -c out.obj
exit 0
