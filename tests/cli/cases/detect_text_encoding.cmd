# Text in UTF-16 or UTF-32 (a byte order mark) is exit 3 naming the
# encoding, also when named .obj; Latin-1 bytes and a UTF-8 byte order mark
# are OBJ text, the mark kept and the first line still a statement.
mkdir "$SCRATCH/detect_text_encoding" && cd "$SCRATCH/detect_text_encoding" || exit 9
printf '\377\376v\000 \0001\000\n\000' > u16le.obj
printf '\376\377\000v\000 \0001\000\n' > u16be.txt
printf '\377\376\000\000v\000\000\000' > u32le.txt
printf '\000\000\376\377\000\000\000v' > u32be.txt
for f in u16le.obj u16be.txt u32le.txt u32be.txt; do
	"$QUATROT" -r z:90 $f; echo "$f $?"
done
printf '\357\273\277v 1 0 0\n# caf\351 cr\350me\nusemtl caf\351\nv 0 2 0\n' | "$QUATROT" -r z:90 | od -An -c
