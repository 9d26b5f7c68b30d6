# A read-only output is refused, as by cp, before the input is read (the
# second input does not exist); for the superuser "read-only" means no write
# bit for anyone, a file with one is replaced.
D=$(pwd)/../../../data
mkdir "$SCRATCH/ro" && cd "$SCRATCH/ro" || exit 9
printf 'keep\n' > ro.obj && chmod 444 ro.obj && cp ro.obj ro.glb || exit 9
"$QUATROT" -r z:90 -o ro.obj "$D/cube.obj"; echo "obj $?"
"$QUATROT" -r z:90 -o ro.glb no-such-input.glb; echo "glb $?"
cp "$D/cube.obj" in.obj && chmod 444 in.obj && "$QUATROT" -i -r z:90 in.obj; echo "in place $?"
cmp in.obj "$D/cube.obj" && cat ro.obj ro.glb && ls -A
# The superuser replaces a file that someone may write (another user, who
# would be refused it, has nothing to check here).
[ "$(id -u)" != 0 ] && echo 442 && exit 0
printf 'old\n' > other.obj && chmod 442 other.obj && "$QUATROT" -r z:90 -o other.obj "$D/cube.obj" && stat -c %a other.obj
