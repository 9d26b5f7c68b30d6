# --preview for an OBJ, a PLY and a glTF (with its external buffer), each
# PNG read by png_check.py's own decoder: its size, the "before" and
# "after" rows of views different (the same for the identity), pixels of
# the three axis colours.  With -n nothing but the picture is written;
# without it the asset is written as well.
C=$(pwd)/../tools/png_check.py
D=$(pwd)/../../../data
mkdir "$SCRATCH/preview" && cd "$SCRATCH/preview" || exit 9
cp "$D/cube.obj" "$D/cube.mtl" "$D/cube_be.ply" "$D/tower_zup.gltf" \
    "$D/tower_zup.bin" . || exit 9
"$QUATROT" -n -r z:90 --preview obj.png -o out.obj cube.obj; echo "obj $?"
"$QUATROT" -n --align z:y -p center --preview ply.png \
    --preview-size 600x400 cube_be.ply; echo "ply $?"
"$QUATROT" -n -r y:30 --preview gltf.png -o out.gltf tower_zup.gltf; echo "gltf $?"
"$QUATROT" -n -r x:0 --preview same.png --preview-size 300x200 \
    tower_zup.gltf; echo "identity $?"
ls
python3 "$C" obj.png 1200 800
python3 "$C" ply.png 600 400
python3 "$C" gltf.png 1200 800
python3 "$C" same.png 300 200 --same
python3 "$C" same.png 300 200 || echo "a check that can fail"
"$QUATROT" -r z:90 --preview written.png -o written.obj cube.obj; echo "written $?"
ls written.*
