#!/bin/sh
# mk/same-bytes.sh: the outputs of two gearrig builds on the same inputs, compared byte for byte.
#
#   mk/same-bytes.sh OLD_GEARRIG NEW_GEARRIG [SUMMARY.json]
#
# Runs each build from the repository root over the configs and rigdata (text, --json and
# --csv of geometry, stiffness, friction, analyze, compare, a small sweep and orbit, claims on
# SUMMARY.json when given, every --help, a few usage errors with their status) into a folder
# of its own, and prints the diff of the two folders: empty when a change moved code without
# changing what it prints. A refactoring commit is checked with it; an intended change (a new
# key) shows as exactly that diff.
set -u
old=$1 new=$2 summary=${3:-}
work=$(mktemp -d "${TMPDIR:-/tmp}/gearrig-same.XXXXXX")
trap 'rm -rf "$work"' EXIT INT TERM

run_all() {
    g=$1 out=$2
    mkdir -p "$out"
    n=0
    # one case: its stdout, stderr and status, under a numbered name
    c() {
        n=$((n + 1))
        "$g" "$@" >"$out/$n.out" 2>"$out/$n.err"
        echo "$? $*" >"$out/$n.status"
    }
    for cmd in geometry stiffness friction analyze compare claims sweep orbit simulate report; do
        c "$cmd" --help
    done
    for cfg in configs/gmbp.ini configs/osg.ini; do
        c geometry "$cfg"
        c geometry --json "$cfg"
        c geometry --csv "$out/geometry-$n.csv" "$cfg"
        c stiffness "$cfg"
        c stiffness --json "$cfg"
        c stiffness --samples 64 --csv - "$cfg"
        c friction "$cfg"
        c friction --json --model all "$cfg"
        c friction --points 9 --csv - "$cfg"
        c sweep "$cfg" --param speed --from 1 --to 1.5 --steps 2 --transient-periods 20 \
            --sample-periods 32 --json
        c sweep "$cfg" --param damping --from 0.05 --to 0.07 --steps 2 --transient-periods 20 \
            --sample-periods 32 --csv -
        mkdir -p "$out/orbit-$n"
        c orbit "$cfg" --param speed --value 1.2 --transient-periods 20 --periods 32 \
            --per-period 16 -o "$out/orbit-$n" --json
    done
    c geometry configs/gmbp.ini configs/osg.ini
    c geometry --schema
    for rec in rigdata/*.ini; do
        c analyze "$rec"
        c analyze --json "$rec"
        c analyze --json --denoise --orders 3 "$rec"
        c analyze --csv - --scaling rms --lines 400 "$rec"
    done
    c analyze --schema
    c compare rigdata/gmbp-1.ini rigdata/osg-1.ini
    c compare --json rigdata/gmbp-1.ini rigdata/gmbp-2.ini
    if [ -n "$summary" ]; then
        c claims --summary "$summary"
        c claims --json --summary "$summary"
    fi
    # usage errors: status and message
    c analyze rigdata/gmbp-1.ini --orders 0
    c analyze rigdata/gmbp-1.ini --frobnicate
    c stiffness --samples 3 configs/osg.ini
    c friction --model nonsense configs/osg.ini
    c sweep configs/gmbp.ini --param speed --from 1 --to 2 --steps 0
    c geometry --json --csv - configs/gmbp.ini
    # the CSV files written beside
    for f in "$out"/*.csv; do [ -e "$f" ] && mv "$f" "$out/$(basename "$f").file"; done
    return 0
}

run_all "$old" "$work/old"
run_all "$new" "$work/new"
# Paths of the two folders differ: name them alike before comparing.
for side in old new; do
    find "$work/$side" -type f | while read -r f; do
        sed -i "s#$work/$side#OUT#g" "$f" 2>/dev/null || true
    done
done
diff -r "$work/old" "$work/new"
