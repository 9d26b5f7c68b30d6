cd "$SCRATCH" && printf "v 1 2 3\nv 1 2 x\n" > bad.obj && "$QUATROT" -r z:90 -o out.obj bad.obj; s=$?; test ! -e out.obj && exit $s
