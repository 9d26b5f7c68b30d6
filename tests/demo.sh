#!/bin/sh
# make demo: shows what quatrot does, on the rotations it prints.
set -eu
q=${1:-./quatrot}
run() {
	echo "\$ quatrot $*"
	"$q" "$@"
	echo
}
run --print -r z:90
run --print -r x:90 -r z:90
run --print --align z:y
run --print -e xyz:30,45,60
