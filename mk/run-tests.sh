#!/bin/sh
# mk/run-tests.sh: run each test program, then print one closing line for them all.
#
# Usage: mk/run-tests.sh TEST...
# Each program is a cmocka group; its own "[  PASSED  ] N test(s).", "[  FAILED  ] N test(s)"
# and "[  SKIPPED ] N test(s)" lines are added up (a test skips what this machine cannot do,
# such as mounting a tmpfs without root; the closing line shows how many did). A program that dies without them
# (a crash, a sanitizer report) counts as one failure. Exit 1 on any failure.
set -u
passed=0; failed=0; skipped=0; broken=""
out=$(mktemp "${TMPDIR:-/tmp}/gearrig-test.XXXXXX") || exit 1
trap 'rm -f "$out"' EXIT
for t in "$@"; do
    "$t" >"$out" 2>&1
    rc=$?
    cat "$out"
    p=$(sed -n 's/^\[  PASSED  \] \([0-9]*\) test.*/\1/p' "$out" | tail -n 1)
    f=$(sed -n 's/^\[  FAILED  \] \([0-9]*\) test.*/\1/p' "$out" | tail -n 1)
    k=$(sed -n 's/^\[  SKIPPED \] \([0-9]*\) test.*/\1/p' "$out" | tail -n 1)
    passed=$((passed + ${p:-0}))
    skipped=$((skipped + ${k:-0}))
    failed=$((failed + ${f:-0}))
    if [ "$rc" -ne 0 ] && [ -z "$f" ]; then failed=$((failed + 1)); broken="$broken $t"; fi
    if [ "$rc" -ne 0 ]; then broken="$broken $t"; fi
done
[ -n "$broken" ] && echo "failing programs:$(printf '%s\n' $broken | sort -u | tr '\n' ' ')"
echo "$passed passed, $failed failed, $skipped skipped"
[ "$failed" -eq 0 ] && [ -z "$broken" ]
