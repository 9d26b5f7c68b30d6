# Binary data of no known format is exit 1, never rotated as OBJ: the
# first byte that is not text is named with its offset, a NUL byte as such;
# an OBJ with a NUL byte further on is refused too.
mkdir "$SCRATCH/detect_binary_data" && cd "$SCRATCH/detect_binary_data" || exit 9
printf 'v 1 2 3\n\000\001\002' > nul.bin
printf 'v 1 2 3\nv \002 5 6\n' > control.bin
"$QUATROT" -r z:90 nul.bin; echo "nul $?"
"$QUATROT" -r z:90 < control.bin; echo "control $?"
{ printf 'v 1 2 3\n'; awk 'BEGIN { for (i = 0; i < 1000; i++) print "v 1 2 3" }'; printf 'v 0\000 1 2\n'; } > late.obj
"$QUATROT" -r z:90 -o out.obj late.obj; echo "late $?"
ls out.obj 2>/dev/null
exit 0
