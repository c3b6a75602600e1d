#!/bin/bash
# jobs/bench-vs-lammps.sh: its arguments, its skip without LAMMPS, and (where lmp and numpy/scipy
# are installed) a small real run that prints both rates and their ratio.
#   bench_vs_lammps_test.sh SCRIPT DUSTDEM
set -u
script=$1
dustdem=$2
fail=0
check() {  # check NAME EXPECTED_EXIT PATTERN -- command...
    local name=$1 want=$2 pattern=$3
    shift 4
    local out rc
    out=$("$@" 2>&1)
    rc=$?
    if [ "$rc" != "$want" ] || ! grep -q -- "$pattern" <<< "$out"; then
        echo "FAIL $name: exit $rc (want $want), output:"
        echo "$out"
        fail=1
    else
        echo "ok   $name"
    fi
}
check help 0 'one core each' -- "$script" --help
check odd_n_tot 2 '--n-tot must be even' -- "$script" --n-tot 201
check zero_steps 2 '--steps must be a whole number >= 1' -- "$script" --steps 0
check word_repeats 2 '--repeats must be a whole number >= 1' -- "$script" --repeats many
check unknown 2 "unknown argument '--bogus'" -- "$script" --bogus

# Without lmp on the PATH: a skip, exit 0. The PATH holds only the tools the script needs
# before that check.
bin=$(mktemp -d)
trap 'rm -rf "$bin"' EXIT
for tool in dirname sed cut; do ln -s "$(command -v $tool)" "$bin/$tool"; done
check skip_without_lmp 0 'skipped: lmp is not installed' -- env PATH="$bin" /bin/bash "$script"

if command -v lmp > /dev/null && /usr/bin/python3 -c 'import numpy, scipy' 2> /dev/null; then
    check small_run 0 'ratio [0-9]' -- "$script" --n-tot 200 --steps 50 --repeats 1 \
        --dustdem "$dustdem"
else
    echo "skip small_run: lmp or numpy/scipy not installed"
fi
exit $fail
