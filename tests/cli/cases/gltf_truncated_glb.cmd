cd "$SCRATCH" && head -c 60 "$OLDPWD/../../../data/triangle.glb" > t.glb && "$QUATROT" -m root -r z:90 -o out.glb t.glb; s=$?; test ! -e out.glb && exit $s
