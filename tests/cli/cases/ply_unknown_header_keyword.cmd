# A header line of an unknown keyword is kept with a warning naming it;
# comment and obj_info stay silent; the lines quatrot needs stay strict.
mkdir "$SCRATCH/plykw" && cd "$SCRATCH/plykw" || exit 9
printf 'ply\nformat ascii 1.0\ncomment c\nCreated by Foo 1.0\nobj_info o\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 0 0\n0 2 0\n' > in.ply
"$QUATROT" -r z:90 in.ply
"$QUATROT" --quiet -r z:90 in.ply > /dev/null; echo "quiet $?"
printf 'ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header now\n' > strict.ply
"$QUATROT" -r z:90 strict.ply; echo "strict $?"
