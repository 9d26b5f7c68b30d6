# Counts an OFF or binary STL claims are checked against the file's size
# before anything is read: a tiny file claiming millions is refused at
# once, exit 1, nothing written.  The inputs that break OpenMesh's own
# readers (which quatrot does not use) are refused the same way: an OBJ
# face naming vertex 200000 with a normal (an out-of-bounds write in
# OpenMesh 9.0's OBJ importer), a PLY claiming 4e9 vertices (which
# OpenMesh reserves before reading) and a PLY face of 4e9 corners.
cd "$SCRATCH" || exit 9
printf 'OFF\n4000000000 1 0\n0 0 0\n' > huge.off
printf 'OFF\n3 900000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n' > many.off
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4000000000 0 1 2\n' > corners.off
{ head -c 80 /dev/zero; printf '\377\377\377\017'; head -c 50 /dev/zero; } > huge.stl
printf 'v 0 0 0\nv 1 0 0\nvn 0 0 1\nf 1//1 2//1 200000//1\n' > oob.obj
printf 'ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n' > many.ply
{ printf 'ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uint int vertex_indices\nend_header\n'; head -c 36 /dev/zero; printf '\000\050\153\356'; } > corners.ply
for f in huge.off many.off corners.off huge.stl oob.obj many.ply corners.ply; do
	"$QUATROT" -r z:90 -o out.ply $f; echo "$f $?"
done
ls | grep -c out.ply
exit 0
