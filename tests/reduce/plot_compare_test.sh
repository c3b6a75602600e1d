#!/bin/sh
# analysis/plot_compare.py end to end: two reduced store-written campaigns (the fixture of
# reduce_make_campaign, full and partial) drawn into one PNG with the right magic bytes; bad
# input exits 2 with a message naming the problem and writes nothing: one file only, a file
# without /reduced (naming `dustdem reduce FILE`), a missing file, a --labels count that does
# not match. Exit 77 (CTest SKIP_RETURN_CODE) with the reason when /usr/bin/python3 lacks
# numpy, matplotlib or h5py.
#
# usage: plot_compare_test.sh MAKE_CAMPAIGN DUSTDEM PLOT_SCRIPT WORKDIR
set -u
make_campaign=$1
dustdem=$2
plot_script=$3
work=$4
python=/usr/bin/python3

fail() {
    echo "FAIL: $*" >&2
    exit 1
}

. "$(dirname "$0")/../support/require_plot_python.sh"
require_plot_python

rm -rf "$work" && mkdir -p "$work" || fail "cannot make $work"
"$make_campaign" "$work/a.h5" || fail "reduce_make_campaign failed"
"$make_campaign" "$work/b.h5" --partial || fail "reduce_make_campaign --partial failed"
cp "$work/b.h5" "$work/unreduced.h5" || fail "cannot copy the fixture"
"$dustdem" reduce "$work/a.h5" >/dev/null 2>&1 || fail "dustdem reduce a.h5 failed"
"$dustdem" reduce "$work/b.h5" >/dev/null 2>&1 || fail "dustdem reduce b.h5 failed"

refused() {  # refused NAME PATTERN ARGS...: exit 2, PATTERN on stderr, no figure
    name=$1
    pattern=$2
    shift 2
    rm -f "$work/fig.png"
    "$python" "$plot_script" "$@" --out "$work/fig.png" 2>"$work/$name.err"
    code=$?
    [ "$code" -eq 2 ] || fail "$name: exit $code, expected 2 ($(cat "$work/$name.err"))"
    grep -q -- "$pattern" "$work/$name.err" || fail "$name: stderr lacks '$pattern': $(cat "$work/$name.err")"
    [ ! -e "$work/fig.png" ] || fail "$name: a figure was written"
    echo "ok $name"
}
refused one_file "at least two campaign files" "$work/a.h5"
refused unreduced "dustdem reduce $work/unreduced.h5" "$work/a.h5" "$work/unreduced.h5"
refused missing "'$work/nothing.h5' does not exist" "$work/a.h5" "$work/nothing.h5"
refused labels "--labels has 3 label(s) for 2 files" "$work/a.h5" "$work/b.h5" --labels "x,y,z"

"$python" "$plot_script" "$work/a.h5" "$work/b.h5" --labels "full,partial" --dpi 40 \
    --out "$work/fig.png" 2>"$work/ok.err" || fail "plot_compare.py failed: $(cat "$work/ok.err")"
magic=$(od -An -c -N4 "$work/fig.png" | tr -d ' ')
[ "$magic" = "211PNG" ] || fail "fig.png is not a PNG (first bytes '$magic')"
echo "ok drawn"
