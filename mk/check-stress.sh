#!/bin/sh
# mk/check-stress.sh: `make check` on a busy machine, many times in a row (issue 18, item 13).
#
# Usage: make check-stress [STRESS_RUNS=10]      (or: STRESS_RUNS=3 sh mk/check-stress.sh)
# Builds once, then STRESS_RUNS times: two `make check` at once (in the background, as a CI
# script would start them: a POSIX shell starts background jobs with SIGINT ignored, which
# is how the two flaky signal tests were found), beside one busy loop per CPU. Each check's
# output goes to $BUILD/stress/run-<i>-<a|b>.log. Prints one line per run and a summary;
# exit 1 when any check of any run failed. A test that passes only on an idle machine fails
# here: tests must wait for events (a line in a journal, a stopped child), never for time.
set -u
runs=${STRESS_RUNS:-10}
build=${BUILD:-build}
make=${MAKE:-make}
ncpu=$(getconf _NPROCESSORS_ONLN 2>/dev/null || echo 2)
logs="$build/stress"
mkdir -p "$logs" || exit 1

# Build first: two makes building one tree at once would race on its objects.
$make --no-print-directory all tests >"$logs/build.log" 2>&1 || {
    echo "check-stress: the build failed (see $logs/build.log)" >&2
    exit 1
}

# Stopping the script stops everything it started, tests included: killing a make leaves its
# children running (found by doing so), so each tree is walked with pgrep -P.
load=""
checks=""
kill_tree() {
    for c in $(pgrep -P "$1" 2>/dev/null); do kill_tree "$c"; done
    kill "$1" 2>/dev/null
}
stop_load() {
    for p in $load $checks; do kill_tree "$p"; done
    load=""
    checks=""
}
trap 'stop_load' EXIT
trap 'stop_load; exit 130' INT
trap 'stop_load; exit 143' TERM
i=0
while [ "$i" -lt "$ncpu" ]; do
    sh -c 'while :; do :; done' &
    load="$load $!"
    i=$((i + 1))
done

summary() { # the closing line of mk/run-tests.sh in a log, or why there is none
    line=$(grep -E '^[0-9]+ passed, [0-9]+ failed' "$1" | tail -n 1)
    echo "${line:-no result line}"
}

good=0
start=$(date +%s)
r=1
while [ "$r" -le "$runs" ]; do
    la="$logs/run-$r-a.log"
    lb="$logs/run-$r-b.log"
    $make --no-print-directory check >"$la" 2>&1 &
    pa=$!
    $make --no-print-directory check >"$lb" 2>&1 &
    pb=$!
    checks="$pa $pb"
    wait "$pa"
    ra=$?
    wait "$pb"
    rb=$?
    checks=""
    verdict=ok
    if [ "$ra" -ne 0 ] || [ "$rb" -ne 0 ]; then
        verdict=FAILED
    else
        good=$((good + 1))
    fi
    echo "check-stress: run $r/$runs $verdict: a: $(summary "$la") (exit $ra); b: $(summary "$lb") (exit $rb)"
    if [ "$verdict" = FAILED ]; then
        grep -h -E '^\[  FAILED  \] test_|^\[  ERROR   \]|^failing programs' "$la" "$lb" | sort -u | sed 's/^/    /'
    fi
    r=$((r + 1))
done
stop_load
echo "check-stress: $good of $runs runs passed (two make check at once, $ncpu busy loops beside them, $(( $(date +%s) - start )) s; logs in $logs)"
[ "$good" -eq "$runs" ]
