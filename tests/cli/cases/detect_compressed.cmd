# Compressed input is refused by its magic number (whatever its name or
# -f says) or by its extension, exit 3, nothing written.
mkdir "$SCRATCH/detect_compressed" && cd "$SCRATCH/detect_compressed" || exit 9
printf '\037\213\010\000\000\000\000\000\000\003' > gz.obj
printf '\050\265\057\375\044\000' > zst.bin
printf '\375\067\172\130\132\000\000' > xz.bin
printf 'BZh91AY&SY\001' > bz.bin
printf 'PK\003\004\024\000' > zip.bin
printf 'v 1 2 3\n' > plain.obj.gz
for f in gz.obj zst.bin xz.bin bz.bin zip.bin plain.obj.gz; do
	"$QUATROT" -r z:90 -o out.obj $f; echo "$f $?"
done
"$QUATROT" -f ply -r z:90 < gz.obj; echo "stdin $?"
ls out.obj 2>/dev/null
exit 0
