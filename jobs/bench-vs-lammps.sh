#!/bin/bash
# jobs/bench-vs-lammps.sh: dustdem and LAMMPS side by side, one core each, in the same run.
#
#   jobs/bench-vs-lammps.sh [--n-tot N] [--steps K] [--repeats R] [--dustdem BIN]
#
# Runs `dustdem bench --threads 1` and Debian's LAMMPS (`lmp`, pair_style granular: JKR +
# Mindlin sliding + SDS rolling + twisting, the ice constants of Wada et al. 2007, as mapped in
# jobs/lammps/pair_wada.in) on a collision of two BPCA ice aggregates of N/2 monomers each,
# alternately R times, and prints each rate, the medians and their ratio, with the load
# average before and after: on a shared machine only the ratio of the same run means much.
# The two models are not identical (LAMMPS's JKR contact breaks at -F_c, its tangential limits
# are Coulomb-type), so this compares cost per particle-step on the same geometry, not physics.
# The LAMMPS aggregates come from jobs/lammps/bpca.py (needs python3-numpy, python3-scipy).
#
# Skips with exit 0 and a message when lmp or numpy/scipy is missing (install them with
# `apt-get install lammps python3-numpy python3-scipy`); exit 2 on a bad argument, 1 when a
# run fails.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
n_tot=20000
steps=1500
repeats=3
dustdem="$here/../build/cli/dustdem"

usage() { sed -n '2,17p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }
positive() {  # positive NAME VALUE: a whole number >= 1, or exit 2
    if ! [[ "$2" =~ ^[0-9]+$ ]] || [ "$2" -lt 1 ]; then
        echo "bench-vs-lammps: $1 must be a whole number >= 1, not '$2'" >&2
        exit 2
    fi
}
while [ $# -gt 0 ]; do
    case "$1" in
        --n-tot) n_tot=${2:-}; positive --n-tot "$n_tot"; shift 2 ;;
        --steps) steps=${2:-}; positive --steps "$steps"; shift 2 ;;
        --repeats) repeats=${2:-}; positive --repeats "$repeats"; shift 2 ;;
        --dustdem) dustdem=${2:-}; shift 2 ;;
        -h|--help) usage; exit 0 ;;
        *) echo "bench-vs-lammps: unknown argument '$1' (see --help)" >&2; exit 2 ;;
    esac
done
if [ $((n_tot % 2)) -ne 0 ] || [ "$n_tot" -lt 4 ]; then
    echo "bench-vs-lammps: --n-tot must be even and >= 4, not $n_tot" >&2
    exit 2
fi
if ! command -v lmp > /dev/null; then
    echo "bench-vs-lammps: skipped: lmp is not installed (apt-get install lammps)"
    exit 0
fi
if ! /usr/bin/python3 -c 'import numpy, scipy' 2> /dev/null; then
    echo "bench-vs-lammps: skipped: jobs/lammps/bpca.py needs numpy and scipy" \
         "(apt-get install python3-numpy python3-scipy)"
    exit 0
fi
if [ ! -x "$dustdem" ]; then
    echo "bench-vs-lammps: no dustdem at '$dustdem': build first, or pass --dustdem BIN" >&2
    exit 2
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# The same collision as dustdem bench: head-on, v_col = 10 m/s, seed 1; contacts in
# equilibrium (bpca.py --contact eq), as LAMMPS needs them to exist at all.
/usr/bin/python3 "$here/lammps/bpca.py" "$n_tot" 0 10 1 --contact eq -o "$work/c.data" > /dev/null

load() { cut -d' ' -f1-3 /proc/loadavg; }
median() { sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }

echo "N_tot = $n_tot, $steps steps, $repeats repeats, one core each; load before: $(load)"
: > "$work/dustdem.rates"
: > "$work/lammps.rates"
for k in $(seq "$repeats"); do
    rate=$(OMP_NUM_THREADS=1 "$dustdem" bench --n-tot "$n_tot" --steps "$steps" \
               --model frictional_tvis0 --threads 1 2> /dev/null |
           /usr/bin/python3 -c 'import json, sys; print(json.load(sys.stdin)["particle_steps_per_s"])')
    echo "$rate" >> "$work/dustdem.rates"
    (cd "$here/lammps" && OMP_NUM_THREADS=1 lmp -screen none -log "$work/lmp.log" -in collide.in \
        -var data "$work/c.data" -var nsteps "$steps" -var tag "$work/lmp" > /dev/null)
    loop_s=$(awk '/^Loop time of/ {print $4; exit}' "$work/lmp.log")
    if [ -z "$loop_s" ]; then
        echo "bench-vs-lammps: LAMMPS printed no loop time (log: see below)" >&2
        tail -20 "$work/lmp.log" >&2
        exit 1
    fi
    lrate=$(awk -v n="$n_tot" -v k="$steps" -v t="$loop_s" 'BEGIN {printf "%.6g", n * k / t}')
    echo "$lrate" >> "$work/lammps.rates"
    printf 'repeat %d: dustdem %.3e, LAMMPS %.3e particle-steps/s\n' "$k" "$rate" "$lrate"
done
d=$(median < "$work/dustdem.rates")
l=$(median < "$work/lammps.rates")
printf 'median: dustdem %.3e, LAMMPS %.3e particle-steps/s; ratio %.2f; load after: %s\n' \
    "$d" "$l" "$(awk -v a="$d" -v b="$l" 'BEGIN {print a / b}')" "$(load)"
