#!/bin/sh
# make demo: rotates the samples in data/ and shows what quatrot did.
set -eu
q=$(cd "$(dirname "${1:-./quatrot}")" && pwd)/$(basename "${1:-./quatrot}")
out=$(mktemp -d "${TMPDIR:-/tmp}/quatrot-demo.XXXXXX")
trap 'rm -rf "$out"' EXIT INT TERM
cd "$(dirname "$0")/../data"

run() {
	echo "\$ quatrot $*"
	"$q" "$@"
}

run --print -r x:90 -r z:90
echo
echo "# A quarter-turn moves and negates the number tokens: no float noise."
run -r z:90 cube.obj | grep '^v ' | head -3
echo
echo "# 37 degrees about (1,2,3): shortest decimals that read back exactly."
run -r 1,2,3:37 cube.obj | grep '^v ' | head -3
echo
echo "# Every sample, with -v reporting what was rotated:"
for f in cube.obj cube_ascii.ply cube_le.ply cube_be.ply cube_f64.ply \
    cube_short.ply; do
	run -v -r z:90 -o "$out/$f" "$f" 2>&1 | sed 's/, [0-9.]* s$//'
done
echo
echo "# Four quarter-turns give the input back, byte for byte:"
for f in cube.obj cube_le.ply; do
	"$q" -r y:90 -r y:90 -r y:90 -r y:90 "$f" | cmp - "$f" &&
	    echo "$f: identical"
done
