#!/bin/sh
# Fault tests: a disk that fills in the middle of a write, and SIGKILL in
# the middle of a write.  Each must leave the previous output and the input
# byte-identical and no partial output; a full disk must also be reported
# (exit 1, the file named, ENOSPC's message) with no temporary file left.
# The full disk is a small tmpfs, mounted here; where mounting is not
# allowed (not root, or in a container without the right), those cases
# are skipped, saying so.  Cases: OBJ, PLY, GLB, a .gltf with its buffer,
# -i on each of the first three, a batch (-O) of three files, and OBJ
# converted to GLB, PLY and a .gltf with its .bin.
#
# usage: QUATROT=path/to/quatrot sh tests/faults/run.sh
set -u
: "${QUATROT:?set QUATROT to the binary under test}"
QUATROT=$(cd "$(dirname "$QUATROT")" && pwd)/$(basename "$QUATROT")
here=$(cd "$(dirname "$0")" && pwd)
make_asset="python3 $here/make_asset.py"
work=$(mktemp -d "${TMPDIR:-/tmp}/quatrot-faults.XXXXXX")
disk="$work/disk"
mounted=
cleanup() {
	[ -n "$mounted" ] && umount "$disk" 2>/dev/null
	rm -rf "$work"
}
trap cleanup EXIT INT TERM
passed=0
failed=0
skipped=0

pass() { passed=$((passed + 1)); }
fail() { echo "FAIL $1: $2"; failed=$((failed + 1)); }

# The files under DIR other than those named, one a line: what a failed
# run must not leave behind.
strays() {
	dir=$1; shift
	ls -A "$dir" | while read -r f; do
		keep=
		for k in "$@"; do [ "$f" = "$k" ] && keep=1; done
		[ -n "$keep" ] || echo "$f"
	done
}

# Runs quatrot with ARGS on a disk with too little room for its output,
# where an earlier output (made by cp) already stands; expects exit 1 and
# a message naming TARGET and ENOSPC, the old output unchanged and nothing
# else left on the disk but KEEP...
#	full_disk NAME TARGET "KEEP..." ARGS...
full_disk() {
	name=$1 target=$2 keep=$3; shift 3
	(cd "$disk" && "$QUATROT" "$@") >"$work/out" 2>"$work/err"
	status=$?
	problem=
	if [ "$status" != 1 ]; then
		problem="exit status $status, expected 1"
	elif ! grep -q "$target.*No space left on device" "$work/err"; then
		problem="message: $(head -2 "$work/err")"
	elif [ -n "$(strays "$disk" $keep)" ]; then
		problem="left behind: $(strays "$disk" $keep | tr '\n' ' ')"
	else
		for f in $keep; do
			cmp -s "$disk/$f" "$work/before/$f" ||
			    problem="$f changed"
		done
	fi
	if [ -n "$problem" ]; then fail "$name" "$problem"; else pass; fi
}

# Fills the disk with one file, so that free space is about KB kilobytes.
leave_free() {
	rm -f "$disk/ballast"
	free=$(df -k "$disk" | awk 'NR == 2 { print $4 }')
	[ "$free" -gt "$1" ] &&
	    head -c $(( (free - $1) * 1024 )) /dev/zero >"$disk/ballast"
}

# Remembers the disk's files as they are, for full_disk to compare.
snapshot() {
	rm -rf "$work/before" && mkdir "$work/before" &&
	    cp -a "$disk"/. "$work/before"/
}

mkdir -p "$disk" "$work/src"
if [ "$(id -u)" = 0 ] && mount -t tmpfs -o size=4m tmpfs "$disk" 2>/dev/null
then
	mounted=1
	# Inputs of about 1.5 MB on the big disk; 256 KB free on the small.
	$make_asset obj 20000 "$work/src/a.obj"
	$make_asset ply 120000 "$work/src/a.ply"
	$make_asset glb 120000 "$work/src/a.glb"
	$make_asset gltf 120000 "$work/src/a.gltf"

	for f in a.obj a.ply a.glb; do
		rm -rf "$disk"/* "$disk"/.[!.]* 2>/dev/null
		echo "an earlier output" >"$disk/out.${f#a.}"
		leave_free 256
		snapshot
		full_disk "full disk, $f" "out.${f#a.}" "out.${f#a.} ballast" \
		    -r 1,2,3:37 -o "out.${f#a.}" "$work/src/$f"
	done

	# A .gltf's buffer goes first, then the JSON: either may not fit.
	rm -rf "$disk"/*
	leave_free 256
	snapshot
	full_disk "full disk, .gltf with a buffer" "a.bin" "ballast" \
	    -r 1,2,3:37 -o out.gltf "$work/src/a.gltf"

	# Conversions: the whole file, or a .gltf's .bin, may not fit.
	for to in glb ply gltf; do
		rm -rf "$disk"/*
		echo "an earlier output" >"$disk/conv.$to"
		leave_free 256
		snapshot
		# The .bin is written first: it is what the disk refuses.
		named=conv.$to
		[ $to = gltf ] && named=conv.bin
		full_disk "full disk, obj to $to" "$named" "conv.$to ballast" \
		    -r 1,2,3:37 -o "conv.$to" "$work/src/a.obj"
	done

	# In place, the input is on the full disk itself.
	for f in a.obj a.ply a.glb; do
		rm -rf "$disk"/*
		cp "$work/src/$f" "$disk/$f"
		leave_free 256
		snapshot
		full_disk "full disk, -i $f" "$f" "$f ballast" \
		    -r 1,2,3:37 -i "$f"
	done
	# A batch into the full disk: every file fails on its own, each
	# named with ENOSPC, and the earlier outputs stay.
	rm -rf "$disk"/*
	for f in a.obj a.ply a.glb; do echo "an earlier output" >"$disk/$f"; done
	leave_free 256
	snapshot
	full_disk "full disk, batch -O" "a.obj" "a.obj a.ply a.glb ballast" \
	    -r 1,2,3:37 -j 2 -O . "$work/src/a.obj" "$work/src/a.ply" \
	    "$work/src/a.glb"
	for f in a.ply a.glb; do
		grep -q "$f.*No space left on device" "$work/err" ||
		    fail "full disk, batch -O" "no message for $f"
	done
	umount "$disk" && mounted=
else
	echo "faults: cannot mount a tmpfs here (root needed): the full-disk" \
	    "cases are skipped"
	skipped=$((skipped + 11))
fi

# SIGKILL at several points of a large write: the earlier output is
# untouched; a stray temporary (.NAME.quatrot-XXXXXX) may stay, and the
# next run neither fails because of it nor reads it.
kill_dir="$work/kill"
mkdir -p "$kill_dir"
$make_asset ply 3000000 "$work/src/big.ply"
$make_asset obj 300000 "$work/src/big.obj"
for f in big.ply big.obj; do
	out="$kill_dir/out.${f#big.}"
	echo "an earlier output" >"$out"
	for delay in 0.01 0.05 0.1 0.2 0.4; do
		"$QUATROT" -r 1,2,3:37 -o "$out" "$work/src/$f" 2>/dev/null &
		pid=$!
		sleep "$delay"
		kill -KILL "$pid" 2>/dev/null
		wait "$pid" 2>/dev/null
		if [ "$(cat "$out")" != "an earlier output" ] &&
		    ! "$QUATROT" -r 1,2,3:37 "$work/src/$f" | cmp -s - "$out"
		then
			fail "SIGKILL after ${delay}s, $f" "output clobbered"
		else
			pass
		fi
		for t in "$kill_dir"/.*; do
			case $t in
			*/.|*/..) ;;
			*/.out.${f#big.}.quatrot-??????) ;;
			*) fail "SIGKILL after ${delay}s, $f" \
			    "temporary not named .NAME.quatrot-XXXXXX: $t" ;;
			esac
		done
	done
	if "$QUATROT" -r 1,2,3:37 -o "$out" "$work/src/$f" &&
	    "$QUATROT" -r 1,2,3:37 "$work/src/$f" | cmp -s - "$out"; then
		pass
	else
		fail "a run after SIGKILLs, $f" "failed or wrong output"
	fi
	rm -f "$kill_dir"/.out.*
done

echo "faults: $passed passed, $failed failed, $skipped skipped"
[ "$failed" -eq 0 ]
