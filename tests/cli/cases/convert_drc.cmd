# Draco files: a mesh into .drc (positions quantized to 14 bits, said), a
# .drc back into OBJ with as many vertices and faces, a .drc turned as a
# .drc (decoded by DracoPy to as many points and faces), and an empty mesh
# refused, exit 3, nothing written.
D=$(pwd)/../../../data
mkdir "$SCRATCH/cd" && cd "$SCRATCH/cd" || exit 9
"$QUATROT" -r x:90 -o cube.drc $D/cube.obj 2>&1 | grep quantized | sed 's|^.*data/||'
head -c 5 cube.drc; echo
"$QUATROT" --quiet -r x:-90 -o back.obj cube.drc; echo "drc to obj $?"
grep -c '^v ' back.obj
grep -c '^f ' back.obj
"$QUATROT" --quiet -r z:90 -o turned.drc cube.drc; echo "drc to drc $?"
python3 -c "import DracoPy; m = DracoPy.decode(open('turned.drc', 'rb').read()); print(len(m.points), len(m.faces))"
printf 'ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n' > empty.ply
"$QUATROT" -r z:90 -o empty.drc empty.ply 2>&1 | sed 's|^.*empty.ply: ||'
ls | grep -c empty.drc
exit 0
