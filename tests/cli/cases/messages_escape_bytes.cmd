# Messages quoting the input show bytes that are not printable ASCII or
# UTF-8 as \xNN, and name a NUL byte as such.
mkdir "$SCRATCH/escape" && cd "$SCRATCH/escape" || exit 9
printf 'v 1 \033[31m 2\n' > esc.obj
printf 'v 1 caf\351 2\n' > latin1.obj
printf 'v 1 caf\303\251 2\n' > utf8.obj
printf 'v 1 \302\233x 2\n' > c1.obj
printf 'ply\nformat \213\037 1.0\nend_header\n' > format.ply
printf 'ply\nformat ascii 1.0\nelem\000ent vertex 1\nend_header\n' > nul.ply
printf 'ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 \0332 3\n' > body.ply
for f in esc.obj latin1.obj utf8.obj c1.obj format.ply nul.ply body.ply; do
	"$QUATROT" -r z:90 $f; echo "$f $?"
done
