# OBJ texture coordinates and normals that no face corner names have no
# vertex to go with in another format: each conversion says how many it
# drops (they were dropped with nothing said, and a vt that no corner
# named became zeros for every vertex), and --strict makes that exit 3
# with nothing written.
mkdir "$SCRATCH/cur" && cd "$SCRATCH/cur" || exit 9
printf 'v 0 0 0\nv 1 0 0\nvn 0 0 1\nvn 0 1 0\nvt 0.5 0.5\n' > points.obj
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvn 0 1 0\nvt 0.5 0.5\nf 1//1 2//1 3//1\n' > face.obj
"$QUATROT" -r x:90 -o points.ply points.obj; echo "points to ply $?"
"$QUATROT" -r x:90 -o face.ply face.obj; echo "face to ply $?"
grep -c '^property float [uv]$' face.ply
"$QUATROT" --strict -r x:90 -o strict.ply face.obj; echo "strict $?"
ls
exit 0
