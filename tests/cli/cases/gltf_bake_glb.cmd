"$QUATROT" -r z:90 -p 2,0,0 -o "$SCRATCH/b.glb" ../../../data/triangle.glb && python3 -c "
import json, struct, sys
def chunks(path):
    b = open(path, \"rb\").read()
    n = struct.unpack_from(\"<I\", b, 12)[0]
    return json.loads(b[20:20 + n]), b[28 + n:]
(a, abin), (b, bbin) = chunks(sys.argv[1]), chunks(sys.argv[2])
# z:90 about (2,0,0): each vertex (x,y,z) -> (-y,x,z) exactly, and the
# root node's translation t -> R t + p - R p = (0,1,0) + (2,-2,0).
want = struct.pack(\"<9f\", 0, 0, 0, 0, 1, 0, -1, 0, 0)
acc = b[\"accessors\"][0]
ok = (bbin == want and acc[\"min\"] == [-1, 0, 0] and acc[\"max\"] == [0, 1, 0]
      and b[\"nodes\"] == [{\"mesh\": 0, \"translation\": [2, -1, 0]}]
      and {k: v for k, v in b.items() if k not in (\"nodes\", \"accessors\")} ==
          {k: v for k, v in a.items() if k not in (\"nodes\", \"accessors\")})
print(\"vertices turned exactly, node moved\" if ok else \"wrong: %r %r\" % (b, bbin))" ../../../data/triangle.glb "$SCRATCH/b.glb"
