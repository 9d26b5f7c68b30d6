mkdir -p "$SCRATCH/tower" && "$QUATROT" --align z:y -o "$SCRATCH/tower/yup.gltf" ../../../data/tower_zup.gltf && python3 -c "
import json, struct, sys
here, there = sys.argv[1], sys.argv[2]
a, b = json.load(open(here + '/tower_zup.gltf')), json.load(open(there + '/yup.gltf'))
abin = open(here + '/tower_zup.bin', 'rb').read()
bbin = open(there + '/tower_zup.bin', 'rb').read()
def floats(doc, data, i):
    acc = doc['accessors'][i]
    view = doc['bufferViews'][acc['bufferView']]
    n = {'SCALAR': 1, 'VEC3': 3, 'VEC4': 4}[acc['type']]
    return struct.unpack_from('<%df' % (n * acc['count']), data,
                              view.get('byteOffset', 0))
# --align z:y is -90 degrees about x: (x, y, z) -> (x, z, -y), a signed
# permutation, so every float moves exactly; a rotation quaternion's
# vector part turns the same way and its w stays.
def turn(v, n):
    out = []
    for k in range(0, len(v), n):
        x, y, z = v[k:k + 3]
        out += [x, z, -y] + list(v[k + 3:k + n])
    return out
problems = []
for i in (0, 1, 4):
    n = 4 if i == 4 else 3
    if list(floats(b, bbin, i)) != turn(floats(a, abin, i), n):
        problems.append('accessor %d' % i)
if floats(b, bbin, 3) != floats(a, abin, 3) or bbin[576:648] != abin[576:648]:
    problems.append('indices or times changed')
pos = b['accessors'][0]
if pos['min'] != [-0.5, 0, -0.5] or pos['max'] != [0.5, 3, 0.5]:
    problems.append('bounds %r %r' % (pos['min'], pos['max']))
if b['nodes'][0].get('translation') != [2, 0, 0]:
    problems.append('node %r' % b['nodes'][0])
print('; '.join(problems) or 'tower stands up in Y, animation turns about Y')
" ../../../data "$SCRATCH/tower"
