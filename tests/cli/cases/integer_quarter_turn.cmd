"$QUATROT" -r z:90 -o "$SCRATCH/q.ply" ../../../data/cube_short.ply && python3 -c "
import struct, sys
def verts(path):
    b = open(path, \"rb\").read(); h = b.index(b\"end_header\n\") + 11
    return [struct.unpack_from(\"<3h\", b, h + 6 * i) for i in range(8)]
rotated = [(-y, x, z) for x, y, z in verts(sys.argv[1])]
print(\"exact\" if rotated == verts(sys.argv[2]) else \"differ\")" ../../../data/cube_short.ply "$SCRATCH/q.ply"
