# -i keeps the file's mode and, for the superuser, its owner and group; a
# hard link to it keeps the old content (the file is replaced by a new one).
D=../../../data
cp $D/cube.obj "$SCRATCH/own.obj" && chmod 640 "$SCRATCH/own.obj" || exit 9
[ "$(id -u)" = 0 ] && chown 65534:65534 "$SCRATCH/own.obj"
ln "$SCRATCH/own.obj" "$SCRATCH/link.obj" || exit 9
before=$(stat -c '%a %u %g' "$SCRATCH/own.obj")
"$QUATROT" -i -r z:90 "$SCRATCH/own.obj" || exit 8
after=$(stat -c '%a %u %g' "$SCRATCH/own.obj")
[ "$before" = "$after" ] && echo "kept $(stat -c %a "$SCRATCH/own.obj")"
cmp -s $D/cube.obj "$SCRATCH/link.obj" && echo "link unchanged"
"$QUATROT" -r z:90 $D/cube.obj | cmp - "$SCRATCH/own.obj" && echo rotated
