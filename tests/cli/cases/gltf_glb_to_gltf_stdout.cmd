"$QUATROT" -r z:90 -t gltf ../../../data/triangle.glb | python3 -c "
import base64, json, struct, sys
j = json.load(sys.stdin)
uri = j['buffers'][0]['uri']
head, data = uri.split(',', 1)
print(head, struct.unpack('<9f', base64.b64decode(data)))"
