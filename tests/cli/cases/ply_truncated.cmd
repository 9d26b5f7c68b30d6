cd "$SCRATCH" && head -c 420 "$OLDPWD/../../../data/cube_le.ply" > t.ply && "$QUATROT" -r z:90 -o out.ply t.ply; s=$?; test ! -e out.ply && exit $s
