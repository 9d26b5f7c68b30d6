# A conversion writes each OBJ number as the shortest text of the float or
# double its mesh holds: a float PLY's 1/3 is 0.33333334 and its 0.2 is
# 0.2 (they were written 0.3333333432674408 and 0.20000000298023224, the
# floats' doubles), a double property keeps its double; an OBJ vector of
# short tokens is float32 and one with a longer token double, which a
# float PLY then rounds, saying so.
mkdir "$SCRATCH/cur" && cd "$SCRATCH/cur" || exit 9
python3 - <<'PY'
import struct
hdr = ("ply\nformat binary_little_endian 1.0\nelement vertex 1\n"
       "property %s x\nproperty %s y\nproperty %s z\nend_header\n")
open("float.ply", "wb").write((hdr % (("float",) * 3)).encode() +
                              struct.pack("<3f", 1 / 3, 0.2, 1.5))
open("double.ply", "wb").write((hdr % (("double",) * 3)).encode() +
                               struct.pack("<3d", 1 / 3, 0.2, 1.5))
PY
printf 'v 0.1 0.2 1.5\nv 0.1234567891 0.2 1.5\n' > mixed.obj
for f in float double; do
	"$QUATROT" -r z:90 -o $f.obj $f.ply; echo "$f $?"
	grep '^v ' $f.obj
done
"$QUATROT" -r z:90 -o mixed.ply mixed.obj; echo "mixed to ply $?"
"$QUATROT" -r z:90 -t obj -o - mixed.ply | grep '^v '
exit 0
