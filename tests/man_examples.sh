#!/bin/sh
# Runs every example in the EXAMPLES section of man/quatrot.1: each
# ".Bd -literal" block whose first line is a "$ " command naming quatrot
# is run with $QUATROT in place of quatrot; it must succeed, and its
# standard output must equal the rest of the block.  Each example runs in
# a scratch folder holding copies of data/.  An example whose block shows
# no output must also pass the check of what its text claims (claim_check
# below, chosen by the command line), computed by tools that share nothing
# with quatrot (tests/cli/tools/rotated.py, tests/gltf/worldspace.py and
# jsondiff.py); an example with neither fails as checking nothing.
#
# usage: QUATROT=path/to/quatrot sh tests/man_examples.sh [man/quatrot.1]

set -u
page=${1:-man/quatrot.1}
: "${QUATROT:?set QUATROT to the binary under test}"
QUATROT=$(cd "$(dirname "$QUATROT")" && pwd)/$(basename "$QUATROT")
root=$(pwd)
scratch=$(mktemp -d "${TMPDIR:-/tmp}/quatrot-man.XXXXXX")
trap 'rm -rf "$scratch"' EXIT INT TERM

# Splits the examples into scratch/N.cmd and scratch/N.want.
awk -v dir="$scratch" '
	/^\.Sh / { in_examples = ($2 == "EXAMPLES") }
	in_examples && /^\.Bd -literal/ { n++; block = 1; first = 1; next }
	block && /^\.Ed/ { block = 0; next }
	block && first {
		first = 0
		if ($0 !~ /^\$ / || $0 !~ /quatrot/) { block = 0; n--; next }
		sub(/^\$ /, "")
		print > (dir "/" n ".cmd")
		printf "" > (dir "/" n ".want")
		next
	}
	block { gsub(/\\e/, "\\"); print >> (dir "/" n ".want") }
' "$page"

# The check of what an example without output claims, run in its folder
# after it; $1 is the command line.  Status 2: no check for this example.
rotated="$root/tests/cli/tools/rotated.py"
gltf_claim() {
	python3 - "$root/tests/gltf" "$@" <<'PY'
import os, sys
import numpy as np
sys.path.insert(0, sys.argv[1])
import jsondiff, worldspace as ws
claim, src, out = sys.argv[2:5]
q = np.array([float(x) for x in sys.argv[5].split(",")])
a, b = ws.Asset(src), ws.Asset(out)
problems = []
def world(pivot, rounded):
    r = ws.compare_world(a, b, q, pivot, unused="rotated" if rounded else "same",
                         rounded_data=rounded)
    if not r.ok or not r.compared:
        problems.append(ws.format_result(r))
def points(asset):
    items = [it for it in ws.Evaluator(asset).evaluate()[asset.json.get("scene", 0)] if it.pos is not None]
    return np.concatenate([it.pos for it in items])
if claim == "bake":
    # vertices, nodes and animations baked: no node added, the world turned
    world(np.zeros(3), True)
    if len(b.arr("nodes")) != len(a.arr("nodes")):
        problems.append("nodes were added: not baked")
elif claim == "root":
    # one new root node; every accessor's bytes as they were
    world(np.zeros(3), False)
    problems += jsondiff.compare_accessors(a, b, range(len(a.arr("accessors"))))
    if len(b.arr("nodes")) != len(a.arr("nodes")) + 1:
        problems.append("not exactly one node added")
elif claim == "center-glb":
    # about the centre of the world-space bounding box, written as GLB
    p = points(a)
    world((p.min(axis=0) + p.max(axis=0)) / 2, True)
    if b.kind != "glb":
        problems.append("the output is not a GLB")
elif claim == "local-centroid":
    # each mesh in its own frame about the mean of its own positions; nodes alone
    for mi in range(len(a.arr("meshes"))):
        pos = a.floats(a.arr("meshes")[mi]["primitives"][0]["attributes"]["POSITION"])
        r = ws.Result("local")
        ws._mesh_data_compare(r, f"mesh {mi}", a, b, mi, ws.rotation_matrix_wxyz(q),
                              pos.mean(axis=0), False, 5)
        if not r.ok or not r.compared:
            problems.append(ws.format_result(r))
    if a.json.get("nodes") != b.json.get("nodes"):
        problems.append("the nodes changed")
for p in problems:
    print(p)
sys.exit(1 if problems else 0)
PY
}
claim_check() {
	case $1 in
	"quatrot --align z:y -o cube-yup.obj cube.obj")
		# -90 degrees about x; every line but v and vn as it was
		python3 "$rotated" "$root/data/cube.obj" cube-yup.obj -r x:-90 &&
		    grep -v '^vn\{0,1\} ' "$root/data/cube.obj" >"$scratch/a" &&
		    grep -v '^vn\{0,1\} ' cube-yup.obj >"$scratch/b" &&
		    cmp "$scratch/a" "$scratch/b" ;;
	"cat cube_le.ply | quatrot -f ply -r x:-90 > cube-up.ply")
		python3 "$rotated" "$root/data/cube_le.ply" cube-up.ply -r x:-90 ;;
	"quatrot -i -p center -r y:30 cube_ascii.ply")
		# the cube spans 0..1: its centre is (0.5, 0.5, 0.5)
		python3 "$rotated" "$root/data/cube_ascii.ply" cube_ascii.ply \
		    -r y:30 -p 0.5,0.5,0.5 ;;
	"quatrot --align z:y -o triangle-yup.glb triangle.glb")
		gltf_claim bake "$root/data/triangle.glb" triangle-yup.glb \
		    0.70710678118654752,-0.70710678118654752,0,0 ;;
	"quatrot -m root --align z:y -o triangle-yup.glb triangle.glb")
		gltf_claim root "$root/data/triangle.glb" triangle-yup.glb \
		    0.70710678118654752,-0.70710678118654752,0,0 ;;
	"quatrot -p center -r y:90 -t glb -o spun.glb triangle.gltf")
		gltf_claim center-glb "$root/data/triangle.gltf" spun.glb \
		    0.70710678118654752,0,0.70710678118654752,0 ;;
	"quatrot -m local -p centroid -r x:90 -o fixed.glb triangle.glb")
		gltf_claim local-centroid "$root/data/triangle.glb" fixed.glb \
		    0.70710678118654752,0.70710678118654752,0,0 ;;
	"quatrot -n --align z:y --preview tower.png tower_zup.gltf && od -An -c -N 4 tower.png")
		# a 1200x800 PNG whose before and after views differ, and
		# nothing else written
		python3 "$root/tests/cli/tools/png_check.py" tower.png 1200 800 &&
		    (cd "$root/data" && ls; echo tower.png) | sort >"$scratch/a" &&
		    ls | sort >"$scratch/b" && cmp "$scratch/a" "$scratch/b" ;;
	"quatrot -n -r 1,1,0:45 cube_be.ply && echo ok")
		# nothing written: the folder is as it was
		(cd "$root/data" && ls -l --time-style=+ . | sed 1d) >"$scratch/a" &&
		    ls -l --time-style=+ . | sed 1d >"$scratch/b" &&
		    cmp "$scratch/a" "$scratch/b" ;;
	*)
		return 2 ;;
	esac
}

passed=0
failed=0
for cmd in "$scratch"/*.cmd; do
	[ -e "$cmd" ] || break
	n=$(basename "$cmd" .cmd)
	work="$scratch/work.$n"
	mkdir -p "$work"
	[ -d "$root/data" ] && cp -R "$root/data/." "$work/"
	line=$(cat "$cmd")
	if (cd "$work" && quatrot() { "$QUATROT" "$@"; } &&
	    eval "$line") >"$scratch/$n.got" 2>"$scratch/$n.err" &&
	    cmp -s "$scratch/$n.got" "$scratch/$n.want"; then
		(cd "$work" && claim_check "$line") >"$scratch/$n.claim" 2>&1
		status=$?
		if [ $status = 2 ] && [ ! -s "$scratch/$n.want" ]; then
			echo "FAIL man example checks nothing (no output shown," \
			    "no claim check): $line"
			failed=$((failed + 1))
		elif [ $status != 0 ] && [ $status != 2 ]; then
			echo "FAIL man example does not do what it says: $line"
			head -5 "$scratch/$n.claim"
			failed=$((failed + 1))
		else
			passed=$((passed + 1))
		fi
	else
		echo "FAIL man example: $line"
		diff "$scratch/$n.want" "$scratch/$n.got" | head -5
		head -3 "$scratch/$n.err"
		failed=$((failed + 1))
	fi
done
echo "man examples: $passed passed, $failed failed"
[ "$failed" -eq 0 ] && [ "$passed" -gt 0 ]
