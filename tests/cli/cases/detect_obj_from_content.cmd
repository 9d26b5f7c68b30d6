# Real OBJ files start in many ways; from a pipe each is still OBJ.
for head in '# comment' '' 'mtllib a.mtl' 'o thing' 'g group' 's off' 'vn 0 0 1'; do
	printf '%s\nv 1 0 0\n' "$head" | "$QUATROT" -r z:90 | tail -1
done
