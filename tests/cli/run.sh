#!/bin/sh
# Runs every CLI case in tests/cli/cases.  A case NAME is the shell command
# in NAME.cmd, run with $QUATROT naming the binary and the case folder as
# the working directory, and $SCRATCH a folder of its own; beside it,
# NAME.exit holds the expected exit status, and NAME.stdout and
# NAME.stderr, where present, the exact expected output.  A missing
# NAME.stderr means stderr must be empty.
#
# usage: QUATROT=path/to/quatrot [CLI_JOBS=N] sh tests/cli/run.sh [NAME...]
#
# CLI_JOBS cases run at a time (default 1); the report is in the cases'
# order whatever finishes first.  With CLI_MEMCHECK=1 (make
# test-memcheck, QUATROT being tests/faults/memcheck.sh) only the exit
# status is compared, and a case fails where valgrind reported an error:
# under valgrind long double is only double, so printed digits may differ.

set -u
here=$(cd "$(dirname "$0")" && pwd)
cases="$here/cases"

# One case, NAME, into $CLI_SCRATCH/NAME.result: empty if it passed, else
# what went wrong.
run_case() {
	name=$1
	out="$CLI_SCRATCH/$name.out"
	err="$CLI_SCRATCH/$name.err"
	mkdir "$CLI_SCRATCH/$name.d" || exit 1
	(cd "$cases" && SCRATCH="$CLI_SCRATCH/$name.d" sh "./$name.cmd") \
	    >"$out" 2>"$err" </dev/null
	status=$?
	want=$(cat "$cases/$name.exit")
	problem=
	if [ "$status" != "$want" ]; then
		problem="exit status $status, expected $want"
	elif [ "${CLI_MEMCHECK:-}" = 1 ]; then
		! grep -q '^==[0-9]*==' "$err" ||
		    problem="memcheck: $(grep '^==[0-9]*==' "$err" | head -8)"
	elif [ -f "$cases/$name.stdout" ] &&
	    ! cmp -s "$out" "$cases/$name.stdout"; then
		problem="stdout differs: $(diff "$cases/$name.stdout" "$out" | head -5)"
	elif [ -f "$cases/$name.stderr" ] &&
	    ! cmp -s "$err" "$cases/$name.stderr"; then
		problem="stderr differs: $(diff "$cases/$name.stderr" "$err" | head -5)"
	elif [ ! -f "$cases/$name.stderr" ] && [ -s "$err" ]; then
		problem="unexpected stderr: $(head -3 "$err")"
	fi
	printf '%s' "$problem" >"$CLI_SCRATCH/$name.result"
}

if [ "${1:-}" = --case ]; then
	run_case "$2"
	exit 0
fi

: "${QUATROT:?set QUATROT to the binary under test}"
QUATROT=$(cd "$(dirname "$QUATROT")" && pwd)/$(basename "$QUATROT")
export QUATROT
CLI_SCRATCH=$(mktemp -d "${TMPDIR:-/tmp}/quatrot-cli.XXXXXX")
export CLI_SCRATCH
trap 'rm -rf "$CLI_SCRATCH"' EXIT INT TERM

if [ $# -gt 0 ]; then
	names=$*
else
	names=$(cd "$cases" && ls *.cmd | sed 's/\.cmd$//')
fi

printf '%s\n' $names | xargs -P "${CLI_JOBS:-1}" -n 1 sh "$here/run.sh" \
    --case

passed=0
failed=0
for name in $names; do
	if [ ! -f "$CLI_SCRATCH/$name.result" ]; then
		problem="the case did not run"
	else
		problem=$(cat "$CLI_SCRATCH/$name.result")
	fi
	if [ -n "$problem" ]; then
		echo "FAIL $name: $problem"
		failed=$((failed + 1))
	else
		passed=$((passed + 1))
	fi
done
echo "cli: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
