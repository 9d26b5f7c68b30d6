#!/bin/sh
# make mutate: plants each bug of tests/mutate/bugs.txt, one at a time, in
# a scratch copy of the tree (never in place), builds the release variant
# there, runs the suites the list names for it, fastest first, and prints
# a table: bug -> the suite that caught it, or SURVIVED.  Every survivor is
# a test to write.
#
# usage: sh tests/mutate/run.sh [NAME-REGEX]
#	MUTATE_DIR	scratch folder (default: a fresh one under /tmp, removed)
#	CORPUS		the shared corpus (default: ../shared/corpus)

set -u
root=$(cd "$(dirname "$0")/../.." && pwd)
list="$root/tests/mutate/bugs.txt"
only=${1:-.}
corpus=$(cd "$root" && cd "${CORPUS:-../shared/corpus}" 2>/dev/null && pwd) || corpus=
scratch=${MUTATE_DIR:-$(mktemp -d /tmp/quatrot-mutate.XXXXXX)}
tree="$scratch/tree"
log="$scratch/log"
keep=${MUTATE_DIR:+1}
trap '[ -n "$keep" ] || rm -rf "$scratch"' EXIT INT TERM

# One copy of the tree, built once; each bug changes one file there and
# the file is put back afterwards (with a new time stamp, so that make
# rebuilds what it touched).
mkdir -p "$log"
if [ ! -d "$tree" ]; then
	mkdir -p "$tree"
	(cd "$root" && tar -cf - --exclude=./.git --exclude=./build/asan \
	    --exclude=./build/scalar --exclude=./build/suites .) |
	    (cd "$tree" && tar -xf -)
fi
make_q() {
	make -C "$tree" --no-print-directory VARIANT=release "$@" \
	    >>"$log/build" 2>&1
}
echo "mutate: building the unmutated tree in $tree"
make_q build/release/quatrot || { echo "mutate: the unmutated tree does not build"; exit 1; }
synth="$scratch/synthetic"
[ -d "$synth" ] || python3 "$tree/tests/gltf/synthetic.py" "$synth" >/dev/null

# Runs one suite in the scratch tree; status 0 = the suite passed.
suite() {
	case $1 in
	unit:*)
		t=${1#unit:}
		make_q "build/release/$t" && (cd "$tree" && "build/release/$t") ;;
	cli)
		(cd "$tree" && QUATROT=build/release/quatrot sh tests/cli/run.sh) ;;
	man)
		(cd "$tree" && QUATROT=build/release/quatrot \
		    sh tests/man_examples.sh man/quatrot.1) ;;
	corpus)
		[ -n "$corpus" ] || { echo "no corpus"; return 0; }
		(cd "$tree" && python3 tests/corpus/check.py build/release/quatrot \
		    --corpus "$corpus") ;;
	gltf:*|synth:*)
		where=$corpus
		[ "${1%%:*}" = synth ] && where=$synth
		[ -n "$where" ] || { echo "no corpus"; return 0; }
		(cd "$tree" && python3 tests/gltf/check.py build/release/quatrot \
		    --corpus "$where" --only "${1#*:}" --no-bad --no-validator -j 2) ;;
	*)
		echo "unknown suite $1"; return 0 ;;
	esac
}

total=0
caught=0
table=
while IFS= read -r line; do
	case $line in '#'*|'') continue ;; esac
	# printf, not echo: dash's echo would turn \n and \t into characters
	field() { printf '%s\n' "$line" | awk -F ' :: ' -v k="$1" '{print $k}'; }
	name=$(field 1)
	file=$(field 2)
	expr=$(field 3)
	suites=$(field 4)
	printf '%s\n' "$name" | grep -Eq -- "$only" || continue
	total=$((total + 1))
	cp "$root/$file" "$tree/$file"
	sed -e "$expr" "$root/$file" >"$tree/$file"
	if cmp -s "$root/$file" "$tree/$file"; then
		result="NOT APPLIED (the expression changed nothing)"
	elif ! make_q build/release/quatrot; then
		result="DOES NOT BUILD"
	else
		result=SURVIVED
		for s in $(echo "$suites" | tr ',' ' '); do
			if ! suite "$s" >"$log/$name.$(echo "$s" | tr '/:' '__')" 2>&1; then
				result="caught by $s"
				caught=$((caught + 1))
				break
			fi
		done
	fi
	cp "$root/$file" "$tree/$file"
	printf '%-30s %s\n' "$name" "$result"
	table="$table$(printf '%-30s %s' "$name" "$result")
"
done <"$list"
make_q build/release/quatrot
echo
echo "mutate: bug -> caught by"
printf '%s' "$table"
echo "mutate: $caught of $total planted bugs caught, $((total - caught)) survived"
[ "$caught" -eq "$total" ]
