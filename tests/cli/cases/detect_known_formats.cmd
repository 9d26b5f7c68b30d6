# OFF, STL and Draco are told by their extension or their content, from a
# file or a pipe, and read (the Draco header here is cut short: exit 1).
# Each OBJ written is counted.
mkdir "$SCRATCH/detect_known_formats" && cd "$SCRATCH/detect_known_formats" || exit 9
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n' > off.txt
printf '# made by hand\nCOFF\n3 1 0\n0 0 0 255 0 0\n1 0 0 0 255 0\n0 1 0 0 0 255\n3 0 1 2\n' > coff.txt
printf 'solid t\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 0\n  endloop\n endfacet\nendsolid t\n' > ascii.txt
# A binary STL whose header starts with "solid" too: 80 bytes, a count of
# one, one triangle of 50 bytes.
{ printf 'solid %-74s' x; printf '\001\000\000\000'; head -c 50 /dev/zero; } > binary.txt
printf 'DRACO\002\002\001\001\000\000\000\000' > draco.txt
printf 'v 1 2 3\n' > named.stl
cp off.txt named.off
cp draco.txt named.drc
for f in off.txt coff.txt ascii.txt binary.txt draco.txt named.stl named.off named.drc; do
	rm -f out.obj
	"$QUATROT" --quiet -r z:90 -o out.obj $f; echo "$f $? $(grep -c '^v ' out.obj 2>/dev/null)"
done
cat binary.txt | "$QUATROT" --quiet -r z:90 -t obj | grep -c '^v '; echo "binary from a pipe"
cat ascii.txt | "$QUATROT" --quiet -r z:90 -t obj | grep -c '^f '; echo "ascii from a pipe"
exit 0
