#!/bin/sh
# Runs every example in the EXAMPLES section of man/quatrot.1: each
# ".Bd -literal" block whose first line is a "$ " command naming quatrot
# is run with $QUATROT in place of quatrot; it must succeed, and its
# standard output must equal the rest of the block.  Each example runs in
# a scratch folder holding copies of data/.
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
		passed=$((passed + 1))
	else
		echo "FAIL man example: $line"
		diff "$scratch/$n.want" "$scratch/$n.got" | head -5
		head -3 "$scratch/$n.err"
		failed=$((failed + 1))
	fi
done
echo "man examples: $passed passed, $failed failed"
[ "$failed" -eq 0 ] && [ "$passed" -gt 0 ]
