#!/bin/sh
# analysis/plot_campaign.py end to end on a real campaign file: the fixture written through
# CampaignStore (reduce_make_campaign, partial, so the missing-task path is drawn too),
# reduced by `dustdem reduce`, then plotted; every figure 2-8 must exist as a non-empty PNG
# and PDF with the right magic bytes. Exit 77 (CTest SKIP_RETURN_CODE) with the reason when
# /usr/bin/python3 lacks numpy, matplotlib or h5py.
#
# usage: plot_campaign_test.sh MAKE_CAMPAIGN DUSTDEM PLOT_SCRIPT WORKDIR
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

if [ ! -x "$python" ]; then
    echo "SKIPPED: $python does not exist; the figures need it (with numpy, matplotlib, h5py)"
    exit 77
fi
if ! missing=$("$python" -c '
import importlib.util, sys
missing = [m for m in ("numpy", "matplotlib", "h5py") if importlib.util.find_spec(m) is None]
print(" ".join(missing))
sys.exit(1 if missing else 0)'); then
    echo "SKIPPED: $python has no module(s) $missing (Debian: apt-get install python3-matplotlib python3-h5py)"
    exit 77
fi

rm -rf "$work" && mkdir -p "$work" || fail "cannot make $work"
"$make_campaign" "$work/campaign.h5" --partial || fail "reduce_make_campaign failed"
"$dustdem" reduce "$work/campaign.h5" >"$work/reduce.out" 2>"$work/reduce.err" ||
    { cat "$work/reduce.err" >&2; fail "dustdem reduce exited $?"; }
"$python" "$plot_script" "$work/campaign.h5" --out "$work/figures" --dpi 40 \
    2>"$work/plot.err" || { cat "$work/plot.err" >&2; fail "plot_campaign.py exited non-zero"; }
cat "$work/plot.err"

"$python" - "$work/figures" <<'PY' || fail "figure files missing or malformed"
import os, sys
folder = sys.argv[1]
names = ["fig2_f_gro_mean", "fig3_f_gro", "fig4_e_dis_tot", "fig5_e_dis_c", "fig6_n_con",
         "fig7_n_cut", "fig8_n_cum"]
magic = {"png": b"\x89PNG", "pdf": b"%PDF"}
bad = []
for name in names:
    for ext, head in magic.items():
        path = os.path.join(folder, f"{name}.{ext}")
        if not os.path.isfile(path) or os.path.getsize(path) == 0:
            bad.append(f"{path}: missing or empty")
            continue
        with open(path, "rb") as f:
            if f.read(4) != head:
                bad.append(f"{path}: not a {ext.upper()} file")
for line in bad:
    print(line, file=sys.stderr)
print(f"{len(names) * 2 - len(bad)} of {len(names) * 2} figure files present")
sys.exit(1 if bad else 0)
PY
grep -q "not done" "$work/plot.err" || fail "plot_campaign.py did not report the missing tasks"
echo "PASS"
