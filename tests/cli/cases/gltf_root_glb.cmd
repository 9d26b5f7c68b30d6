"$QUATROT" -m root -r z:90 -o "$SCRATCH/r.glb" ../../../data/triangle.glb && python3 -c "
import json, struct, sys
def chunks(path):
    b = open(path, \"rb\").read()
    n = struct.unpack_from(\"<I\", b, 12)[0]
    return json.loads(b[20:20 + n]), b[20 + n:]
(a, abin), (b, bbin) = chunks(sys.argv[1]), chunks(sys.argv[2])
new = b[\"nodes\"][1]
ok = (b[\"nodes\"][0] == a[\"nodes\"][0] and new[\"children\"] == [0]
      and new[\"rotation\"] == [0, 0, 0.5 ** 0.5, 0.5 ** 0.5]
      and b[\"scenes\"] == [{\"nodes\": [1]}] and abin == bbin
      and {k: v for k, v in b.items() if k not in (\"nodes\", \"scenes\")} ==
          {k: v for k, v in a.items() if k not in (\"nodes\", \"scenes\")})
print(\"root node added, BIN unchanged\" if ok else \"wrong: %r\" % b)" ../../../data/triangle.glb "$SCRATCH/r.glb"
