D=../../../data
"$QUATROT" -r 1,2,3:37 -o "$SCRATCH/le.ply" $D/cube_le.ply && "$QUATROT" -r 1,2,3:37 -o "$SCRATCH/be.ply" $D/cube_be.ply || exit 9
# One of them against an independent rotation, then the two against each other.
python3 ../tools/rotated.py $D/cube_le.ply "$SCRATCH/le.ply" -r 1,2,3:37 || exit 8
python3 -c "
import struct, sys
le = open(sys.argv[1], \"rb\").read(); be = open(sys.argv[2], \"rb\").read()
h1 = le.index(b\"end_header\n\") + 11; h2 = be.index(b\"end_header\n\") + 11
a = [struct.unpack_from(\"<6f\", le, h1 + 27 * i) for i in range(8)]
b = [struct.unpack_from(\">6f\", be, h2 + 27 * i) for i in range(8)]
print(\"same values\" if a == b else \"differ\")" "$SCRATCH/le.ply" "$SCRATCH/be.ply"
