#!/bin/sh
# mk/mpi-check.sh: the MPI path as a tested path (`make mpi-check`, run by CI).
#
# A short speed sweep of the GMBP (8 points, 4 chains, 40 + 32 periods), once with the
# OpenMP program and once with the MPI build under `mpirun -np 2`: the two CSV tables must
# be byte-identical (the ranks split the chains, rank 0 writes every point). Exit 1 when
# they differ or a run fails. As root, Open MPI needs --allow-run-as-root; --oversubscribe
# lets 2 ranks start on a machine that offers fewer slots.
set -eu
PROG=${PROG:-./gearrig}
MPIPROG=${MPIPROG:-build/mpi/gearrig}
NP=${NP:-2}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/gearrig-mpi.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
args="sweep configs/gmbp.ini --param speed --from 0.8 --to 1.6 --steps 8 --chains 4
      --transient-periods 40 --sample-periods 32 --threads 1"
root=
[ "$(id -u)" = 0 ] && root=--allow-run-as-root
# shellcheck disable=SC2086
"$PROG" $args --csv "$tmp/omp.csv" >/dev/null
# shellcheck disable=SC2086
mpirun $root --oversubscribe -np "$NP" "$MPIPROG" $args --csv "$tmp/mpi.csv" >/dev/null
if cmp -s "$tmp/omp.csv" "$tmp/mpi.csv"; then
    echo "mpi-check: $NP ranks give the OpenMP table byte for byte ($(($(wc -l <"$tmp/omp.csv") - 1)) points)"
else
    echo "gearrig: the MPI sweep ($NP ranks) differs from the OpenMP one: '$tmp/mpi.csv'" >&2
    diff "$tmp/omp.csv" "$tmp/mpi.csv" >&2 || true
    exit 1
fi
