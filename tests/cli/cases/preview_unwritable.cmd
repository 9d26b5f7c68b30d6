# A picture that cannot be written (its folder does not exist) fails as
# any output does, before the input is read: exit 1, nothing written,
# the asset included.  From standard input an OBJ is spooled for its
# second pass and previewed like a file.
D=$(pwd)/../../../data
C=$(pwd)/../tools/png_check.py
mkdir "$SCRATCH/pw" && cd "$SCRATCH/pw" || exit 9
"$QUATROT" -r z:90 --preview no/such/p.png -o o.obj "$D/cube.obj"; echo "exit $?"
ls
"$QUATROT" -f obj -r z:90 --preview stdin.png < "$D/cube.obj" > o.obj; echo "stdin $?"
cmp -s o.obj "$D/cube.obj" || echo "o.obj rotated"
python3 "$C" stdin.png 1200 800
