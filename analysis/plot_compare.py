#!/usr/bin/python3
"""<f_gro>(v_col) of several reduced dustdem campaigns in one figure, one panel per model.

Usage: /usr/bin/python3 analysis/plot_compare.py A.h5 B.h5 [C.h5 ...] --out FIG.png
           [--labels "A,B,C"] [--title T] [--dpi D]

For studies that change one thing between campaigns (N_tot, the time step, the material, the
code version; `dustdem compare A.h5 B.h5` gives the numbers with paired error bars): each
campaign's <f_gro> (the trapezoid rule in B_off^2, mean over realizations, as `dustdem reduce`
wrote it into /reduced) against v_col [m/s] on a log axis, with its standard error over
realizations as error bars where there is one (one realization: no bars), and its v_fra
[m/s] as a dotted vertical line of the same colour. Panels are the models of the campaigns,
in the order they first appear; a campaign without a model leaves that panel to the others.
Points of a (model, v_col) column with a task not done are not drawn.

Labels default to "N_tot = N" (the file name too when two files share N_tot); --labels gives
one per file, comma-separated. FIG's extension picks the format (.png, .pdf, .svg).

Exit status 0 on success; 2 on bad input: a file that does not exist, cannot be read, is not
a campaign file, or has no current /reduced (the message names the file and the
`dustdem reduce FILE` that makes it), fewer than two files, or a --labels count that does not
match; nothing is written then.
"""

import argparse
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend is chosen first)
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # for dustdem_path
from dustdem_path import import_dustdem  # noqa: E402

dustdem = import_dustdem()


def fail(message):
    print(f"plot_compare: {message}", file=sys.stderr)
    sys.exit(2)


def read(path):
    """(n_tot, reduced ArrayDict) of one campaign file, or exit 2 naming what is wrong."""
    if not os.path.isfile(path):
        fail(f"'{path}' does not exist or is not a file")
    try:
        campaign = dustdem.open_campaign(path)
        reduced = campaign.reduced_arrays()
        n_tot = campaign.n_tot
    except Exception as e:  # the reader's errors say what and where; one message for all
        fail(f"'{path}': {e}")
    if reduced is None:
        fail(f"'{path}' has no /reduced: make it with `dustdem reduce {path}`")
    return n_tot, reduced


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("files", nargs="+", metavar="FILE.h5", help="reduced campaign files")
    ap.add_argument("--out", required=True, metavar="FIG.png", help="figure file to write")
    ap.add_argument("--labels", help="one label per file, comma-separated")
    ap.add_argument("--title", help="figure title")
    ap.add_argument("--dpi", type=int, default=150, help="PNG resolution (default 150)")
    args = ap.parse_args()
    if len(args.files) < 2:
        fail(f"give at least two campaign files to compare, not {len(args.files)}")
    if args.dpi < 10 or args.dpi > 1200:
        fail(f"--dpi {args.dpi} is not allowed: use 10 to 1200")
    out_dir = os.path.dirname(os.path.abspath(args.out))
    if not os.path.isdir(out_dir):
        fail(f"--out '{args.out}': its folder does not exist")

    campaigns = [read(path) for path in args.files]
    if args.labels is not None:
        labels = [label.strip() for label in args.labels.split(",")]
        if len(labels) != len(args.files):
            fail(f"--labels has {len(labels)} label(s) for {len(args.files)} files")
    else:
        n_tots = [n for n, _ in campaigns]
        labels = [f"N_tot = {n}" + (f" ({os.path.basename(p)})" if n_tots.count(n) > 1 else "")
                  for (n, _), p in zip(campaigns, args.files)]

    models = []
    for _, r in campaigns:
        for m in r["model"]:
            if m not in models:
                models.append(m)
    columns = min(2, len(models))
    rows = math.ceil(len(models) / columns)
    fig, axes = plt.subplots(rows, columns, figsize=(5.2 * columns, 3.8 * rows), squeeze=False,
                             sharex=True, sharey=True)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, model in enumerate(models):
        ax = axes[k // columns][k % columns]
        ax.axhline(0.0, color="0.6", lw=0.8)
        for c, ((_, r), label) in enumerate(zip(campaigns, labels)):
            names = list(r["model"])
            if model not in names:
                continue
            i = names.index(model)
            v = np.asarray(r["v_col_m_s"], dtype=float)
            mean = np.asarray(r["f_gro_mean"][i], dtype=float)
            err = np.asarray(r["f_gro_stderr"][i], dtype=float)
            colour = colours[c % len(colours)]
            shown = np.isfinite(mean)
            ax.errorbar(v[shown], mean[shown],
                        yerr=np.where(np.isfinite(err[shown]), err[shown], 0.0),
                        color=colour, marker="os^vDP"[c % 6], ms=4, lw=1.2, capsize=2,
                        label=label)
            v_fra = float(r["v_fra_m_s"][i])
            if math.isfinite(v_fra):
                ax.axvline(v_fra, color=colour, ls=":", lw=1.0)
        ax.set_xscale("log")
        ax.set_title(model)
        if k % columns == 0:
            ax.set_ylabel(r"$\langle f_\mathrm{gro} \rangle$")
        if k // columns == rows - 1:
            ax.set_xlabel(r"$v_\mathrm{col}$ [m s$^{-1}$]")
        ax.legend(fontsize=8)
    for k in range(len(models), rows * columns):
        axes[k // columns][k % columns].set_visible(False)
    if args.title:
        fig.suptitle(args.title)
    fig.tight_layout()
    fig.savefig(args.out, dpi=args.dpi)
    print(f"plot_compare: wrote {args.out}", file=sys.stderr)


if __name__ == "__main__":
    main()
