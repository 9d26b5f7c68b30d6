# -O DIR with OBJ, PLY and a .gltf with a .bin buffer: each output equals
# the single-file run of the same input, byte for byte; one rotated value
# is checked against Rodrigues' formula, computed here.
D=$(pwd)/../../../data
cd "$SCRATCH" && mkdir bmix bmix/out bmix/one && cd bmix || exit 9
cp $D/cube.obj $D/cube.mtl $D/cube_le.ply $D/cube_ascii.ply $D/tower_zup.gltf $D/tower_zup.bin . || exit 9
"$QUATROT" -r 1,2,3:37 -O out cube.obj cube_le.ply cube_ascii.ply tower_zup.gltf || exit 8
for f in cube.obj cube_le.ply cube_ascii.ply tower_zup.gltf; do
	"$QUATROT" -r 1,2,3:37 -o one/$f $f || exit 7
done
ls out
for f in cube.obj cube_le.ply cube_ascii.ply tower_zup.gltf tower_zup.bin; do
	cmp out/$f one/$f && echo "$f same as alone"
done
sed -n 6p out/cube.obj | python3 -c '
import math, sys
k = [1 / math.sqrt(14), 2 / math.sqrt(14), 3 / math.sqrt(14)]
a = math.radians(37); c, s = math.cos(a), math.sin(a)
v = [1.0, 0.0, 0.0]
kv = sum(x * y for x, y in zip(k, v))
cr = [k[1] * v[2] - k[2] * v[1], k[2] * v[0] - k[0] * v[2], k[0] * v[1] - k[1] * v[0]]
want = [v[i] * c + cr[i] * s + k[i] * kv * (1 - c) for i in range(3)]
got = [float(t) for t in sys.stdin.read().split()[1:4]]
print("v 1 0 0 rotated:", "ok" if all(abs(g - w) < 1e-6 for g, w in zip(got, want)) else (got, want))'
