# A write that changes one byte of what quatrot meant to write (a fault
# loaded with LD_PRELOAD, tests/cli/tools/corrupt_write.c) is caught by
# --verify: exit 1, a message naming the value or bytes, and the output
# kept.  Each case changes one byte: a digit of a rotated OBJ value, the
# digit of a comment, a middle bit of a float of a binary PLY
# and of a byte outside its values (the header ends at 340; a record is
# x y z, then nx ny nz, as floats), the byte of a GLB's second position
# that holds its sign and exponent, and a byte of a custom attribute
# (_REST, which no rotation changes) of another GLB.
D=$(cd ../../../data && pwd)
T=$(cd ../tools && pwd)
G=$(cd ../../gltf && pwd)
cd "$SCRATCH" || exit 9
cc -shared -fPIC -o corrupt.so "$T/corrupt_write.c" -ldl ||
    exit 9
printf 'v 1 2 3\nvn 0 0 1\n# note 5\nv 0.1 0.2 0.3\n' > "c.obj"
# An AddressSanitizer build lets the fault be loaded before its runtime.
run() {
	at=$1; shift
	ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}verify_asan_link_order=0 \
	    QUATROT_CORRUPT_AT=$at LD_PRELOAD="$PWD/corrupt.so" "$QUATROT" "$@"
	echo "exit $?"
}
run 11 -r x:37 --verify "c.obj" -o "o1.obj"
run 60 -r x:37 --verify "c.obj" -o "o2.obj"
run 342 -r x:37 --verify $D/cube_le.ply -o "o3.ply"
run 300 -r x:37 --verify $D/cube_le.ply -o "o4.ply"
# The GLB's first position: where the same run without the fault puts it.
"$QUATROT" -r x:37 $D/triangle.glb -o "plain.glb" || exit 9
at=$(python3 -c '
import json, struct, sys
b = open(sys.argv[1], "rb").read()
n = struct.unpack_from("<I", b, 12)[0]
j = json.loads(b[20:20 + n])
a = j["accessors"][j["meshes"][0]["primitives"][0]["attributes"]["POSITION"]]
v = j["bufferViews"][a["bufferView"]]
print(20 + n + 8 + v.get("byteOffset", 0) + a.get("byteOffset", 0))
' "plain.glb") || exit 9
run $((at + 15)) -r x:37 --verify $D/triangle.glb -o "o5.glb"
# The first _REST value of aliased.glb (tests/gltf/synthetic.py).
python3 "$G/synthetic.py" syn aliased.glb || exit 9
"$QUATROT" -r x:37 syn/gltf/aliased.glb -o plain6.glb || exit 9
at=$(python3 -c '
import json, struct, sys
b = open(sys.argv[1], "rb").read()
n = struct.unpack_from("<I", b, 12)[0]
j = json.loads(b[20:20 + n])
a = j["accessors"][j["meshes"][0]["primitives"][0]["attributes"]["_REST"]]
v = j["bufferViews"][a["bufferView"]]
print(20 + n + 8 + v.get("byteOffset", 0) + a.get("byteOffset", 0))
' plain6.glb) || exit 9
run $((at + 3)) -r x:37 --verify syn/gltf/aliased.glb -o o6.glb
ls "$SCRATCH" | grep -c '^o[1-6]\.'
