# The centroid of a conversion is the mean of the input's positions, as
# for a rotation within one format: v 1, which its corners split into two
# vertices (two normals), counts once.  The input's centroid is
# (2.25, 1.5, 0); counting v 1 twice would give (1.8, 1.2, 0).  Turned
# into OFF directly, or first as OBJ and then into OFF unturned, the
# positions are the same (a quarter-turn: exact either way).
mkdir "$SCRATCH/cpc" && cd "$SCRATCH/cpc" || exit 9
printf 'v 0 0 0\nv 6 0 0\nv 0 3 0\nv 3 3 0\nvn 0 0 1\nvn 0 0 -1\nf 1//1 2//1 3//1\nf 1//2 3//1 4//1\n' > split.obj
"$QUATROT" --quiet -p centroid -r z:90 -o direct.off split.obj
"$QUATROT" --quiet -p centroid -r z:90 -o stream.obj split.obj
"$QUATROT" --quiet -r z:0 -o via.off stream.obj
for f in direct.off via.off; do
	awk 'NR > 2 && NF == 6 { print $1, $2, $3 }' "$f" | sort -u
	echo "--"
done
