#!/bin/sh
# Runs the quatrot named by QUATROT_UNDER_MEMCHECK under valgrind's
# memcheck with the arguments given.  An invalid read or write, a use of
# uninitialised memory, or a definite leak makes it exit 99 (which no case
# expects) and copies valgrind's report to stderr; valgrind's other words
# (such as its warning for a system call it does not know, openat2) stay
# in its log.  The CLI cases and the corpus check take this script as
# their QUATROT (make test-memcheck).
log=$(mktemp "${TMPDIR:-/tmp}/quatrot-memcheck.XXXXXX") || exit 98
valgrind --quiet --tool=memcheck --error-exitcode=99 \
    --leak-check=full --errors-for-leak-kinds=definite \
    --show-leak-kinds=definite --log-file="$log" \
    "${QUATROT_UNDER_MEMCHECK:?set it to the quatrot binary}" "$@"
status=$?
[ "$status" = 99 ] && grep -v 'unhandled amd64-linux syscall\|write your own handler\|README_MISSING_SYSCALL\|consider this a bug\|about the syscall' "$log" >&2
rm -f "$log"
exit "$status"
