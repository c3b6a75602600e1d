#!/usr/bin/python3
"""The figures of Arakawa et al. 2023 (A&A 670, L21) from a dustdem campaign file.

Usage: /usr/bin/python3 analysis/plot_campaign.py FILE.h5 --out DIR [--snapshots S.h5] [--dpi D]

Reads the campaign file of design.md §5 with h5py and writes one PNG and one PDF per figure
into DIR:

  fig1_snapshots       frames of one collision projected on the x-y plane (only with --snapshots)
  fig2_f_gro_mean      <f_gro> vs v_col per model, v_fra marked (error bars if n_real > 1)
  fig3_f_gro           f_gro vs v_col, one line per B_off^2, one panel per model
  fig4_e_dis_tot       E_dis,tot vs v_col per B_off^2, initial kinetic energy dashed
  fig5_e_dis_c         E_dis,c (connection/disconnection) vs v_col, the same way
  fig6_n_con, fig7_n_cut   contact creations / breakings vs v_col per B_off^2, N_tot marked
  fig8_n_cum           <N_cum(<=N)> vs N at the grid velocities nearest 20 and 39.8 m/s

Definitions follow physics.md §8 and §10.8, as the C++ reducer in analysis/ does: <A> is the
trapezoid rule in B_off^2, averaged over realizations; v_fra is the log-linear interpolation at
the first + -> - sign change of <f_gro>. /reduced is used when present; otherwise <f_gro>,
v_fra and <N_cum> are computed here from /results. Tasks whose /tasks/status is not 2 (done)
are missing: a B_off^2 average over a (model, v) column with a missing task is not drawn, and
stderr lists what is missing. Messages go to stderr; exit status 0 on success, 2 on bad input,
1 if no figure could be drawn.
"""

import argparse
import json
import math
import os
import sys
import warnings

import matplotlib

matplotlib.use("Agg")
import matplotlib.cm  # noqa: E402  (the backend is chosen first)
import matplotlib.colors  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

import h5py  # noqa: E402

STATUS_DONE = 2  # /tasks/status: 0 pending, 1 running, 2 done, 3 failed (design.md §5)
STATUS_NAMES = {0: "pending", 1: "running", 2: "done", 3: "failed"}
FIG8_TARGET_VELOCITIES_M_S = (20.0, 39.8)  # the velocities of the paper's Fig. 8
DEFAULT_PARTICLE_RADIUS_M = 1.0e-7  # r1 of the ice preset (physics.md §1.1)


def warn(message):
    print(f"plot_campaign: {message}", file=sys.stderr)


class InputError(Exception):
    """The campaign or snapshot file cannot be used; the message says why."""


# --- reading ---------------------------------------------------------------------------------


def _strings(dataset):
    """A 1-D HDF5 string dataset (fixed-length or variable-length) as a list of str."""
    values = dataset[()]
    return [v.decode() if isinstance(v, bytes) else str(v) for v in np.atleast_1d(values)]


def _scalar_string(dataset):
    value = dataset[()]
    if isinstance(value, np.ndarray):
        value = value.reshape(-1)[0]
    return value.decode() if isinstance(value, bytes) else str(value)


class Campaign:
    """The grid, task table and per-task results of a campaign file, as numpy arrays.

    Per-task scalars are returned as arrays [n_real, n_models, n_v, n_b] with NaN for every
    task that is not done, so that no fill value can enter a plot or an average.
    """

    def __init__(self, path):
        self.path = path
        try:
            self.file = h5py.File(path, "r")
        except OSError as e:
            raise InputError(f"cannot open campaign file {path}: {e}") from e
        f = self.file
        for group in ("grid", "tasks", "results"):
            if group not in f:
                raise InputError(f"{path}: no /{group} group; is this a dustdem campaign file?")
        self.models = _strings(f["grid/models"])
        self.friction = np.asarray(f["grid/friction"][()], dtype=bool)
        self.t_vis_ps = np.asarray(f["grid/t_vis_ps"][()], dtype=float)
        self.v_col = np.asarray(f["grid/v_col_m_s"][()], dtype=float)
        self.b_off2 = np.asarray(f["grid/b_off2"][()], dtype=float)
        self.status = np.asarray(f["tasks/status"][()])
        self.realization = np.asarray(f["tasks/realization"][()], dtype=np.int64)
        self.model = np.asarray(f["tasks/model"][()], dtype=np.int64)
        self.v = np.asarray(f["tasks/v"][()], dtype=np.int64)
        self.b = np.asarray(f["tasks/b"][()], dtype=np.int64)
        self.done = self.status == STATUS_DONE
        self.n_real = int(self.realization.max()) + 1 if self.realization.size else 0
        self.config = self._config()
        self.n_tot = self._n_tot()
        trapezoid_weights(self.b_off2)  # validates the B^2 grid before anything is drawn

    def _config(self):
        if "config" not in self.file:
            return {}
        try:
            return json.loads(_scalar_string(self.file["config"]))
        except (ValueError, TypeError) as e:
            raise InputError(f"{self.path}: /config is not valid JSON: {e}") from e

    def _n_tot(self):
        if "n_tot" in self.file.attrs:
            return int(self.file.attrs["n_tot"])
        if "n_tot" in self.config:
            return int(self.config["n_tot"])
        raise InputError(f"{self.path}: N_tot is neither a root attribute nor a key of /config")

    @property
    def shape(self):
        return (self.n_real, len(self.models), len(self.v_col), len(self.b_off2))

    def has_result(self, name):
        return f"results/{name}" in self.file

    def result(self, name):
        """/results/<name> as [n_real, n_models, n_v, n_b], NaN where the task is not done."""
        if not self.has_result(name):
            raise InputError(f"{self.path}: no dataset /results/{name}")
        values = np.asarray(self.file[f"results/{name}"][()], dtype=float)
        out = np.full(self.shape, np.nan)
        d = self.done
        out[self.realization[d], self.model[d], self.v[d], self.b[d]] = values[d]
        return out

    def reduced(self, name):
        """/reduced/<name> as an array, or None when the file has not been reduced."""
        key = f"reduced/{name}"
        return np.asarray(self.file[key][()], dtype=float) if key in self.file else None

    def particle_radius_m(self):
        material = self.config.get("material", {}) if isinstance(self.config, dict) else {}
        return float(material.get("radius_m", DEFAULT_PARTICLE_RADIUS_M))

    def label(self, m):
        """The paper's legend text for model m, e.g. 'frictional, T_vis = 0 ps', with the
        model's name added when another model has the same friction and T_vis."""
        def text(k):
            kind = "frictional" if self.friction[k] else "frictionless"
            return rf"{kind}, $T_\mathrm{{vis}}$ = {self.t_vis_ps[k]:g} ps"

        same = sum(text(k) == text(m) for k in range(len(self.models)))
        return text(m) if same == 1 else f"{text(m)} ({self.models[m]})"

    def report_missing(self):
        """Say on stderr how many tasks are not done and which (model, v) columns they hit."""
        n_tasks = self.status.size
        n_missing = int(np.count_nonzero(~self.done))
        if n_missing == 0:
            return
        counts = ", ".join(
            f"{np.count_nonzero(self.status == s)} {name}"
            for s, name in STATUS_NAMES.items()
            if s != STATUS_DONE and np.any(self.status == s)
        )
        warn(f"{n_missing} of {n_tasks} tasks are not done ({counts}); they are left out")
        missing = np.zeros(self.shape[1:3], dtype=int)
        np.add.at(missing, (self.model[~self.done], self.v[~self.done]), 1)
        per_column = self.n_real * len(self.b_off2)
        for m, name in enumerate(self.models):
            holes = [
                f"v = {self.v_col[v]:.3g} m/s ({missing[m, v]}/{per_column})"
                for v in range(len(self.v_col))
                if missing[m, v]
            ]
            if holes:
                warn(f"  {name}: B_off^2 averages not drawn at " + "; ".join(holes))


# --- the reducer's definitions (the same as analysis/*.hpp) ----------------------------------


def trapezoid_weights(b_off2):
    """Trapezoid weights in B^2 on a grid from 0 to 1 (analysis/weighted_mean.hpp)."""
    x = np.asarray(b_off2, dtype=float)
    problems = []
    if x.size < 2:
        problems.append(f"it has {x.size} point(s), at least 2 are needed")
    else:
        if x[0] != 0.0:
            problems.append(f"b_off2[0] = {x[0]!r} is not 0")
        if x[-1] != 1.0:
            problems.append(f"b_off2[{x.size - 1}] = {x[-1]!r} is not 1")
        for k in np.flatnonzero(~(np.diff(x) > 0)) + 1:
            problems.append(f"b_off2[{k}] = {x[k]!r} is not greater than the point before")
    if problems:
        raise InputError("/grid/b_off2 is not a B_off^2 grid from 0 to 1: " + "; ".join(problems))
    w = np.zeros_like(x)
    half = 0.5 * np.diff(x)
    w[:-1] += half
    w[1:] += half
    return w


def b2_mean(values, b_off2):
    """<A> over the last axis (B^2) with trapezoid weights; NaN if any value is NaN."""
    return np.tensordot(values, trapezoid_weights(b_off2), axes=([-1], [0]))


def mean_and_stderr(per_realization):
    """Mean and standard error (s/sqrt(n), 0 for n = 1) over axis 0; NaN propagates."""
    n = per_realization.shape[0]
    mean = per_realization.mean(axis=0)
    if n == 1:
        return mean, np.where(np.isnan(mean), np.nan, 0.0)
    return mean, per_realization.std(axis=0, ddof=1) / math.sqrt(n)


def fragmentation_velocity(v_col, f_mean):
    """v_fra [m/s] by analysis/threshold.hpp: log-linear interpolation at the first + -> -
    sign change; a run of exact zeros between + and - gives its first grid velocity; NaN if
    there is none or a NaN comes before it."""
    seen_positive, last_positive = False, 0
    for j, f in enumerate(f_mean):
        if math.isnan(f):
            return math.nan
        if f > 0:
            seen_positive, last_positive = True, j
        elif f < 0 and seen_positive:
            i = last_positive
            if j > i + 1:
                return float(v_col[i + 1])
            lo, hi = math.log10(v_col[i]), math.log10(v_col[j])
            return 10.0 ** (lo + (hi - lo) * f_mean[i] / (f_mean[i] - f))
    return math.nan


def cumulative_counts(pairs, sizes):
    """N_cum(<=N) [particles] of one task at each N of `sizes` (analysis/spectra.hpp);
    pairs is the task's [K, 2] (size, count) array, zero-padded."""
    pairs = np.asarray(pairs, dtype=np.int64)
    pairs = pairs[pairs[:, 1] > 0]
    order = np.argsort(pairs[:, 0], kind="stable")
    s, c = pairs[order, 0], pairs[order, 1]
    running = np.concatenate([[0], np.cumsum(s * c)])
    return running[np.searchsorted(s, sizes, side="right")].astype(float)


# --- the figures -----------------------------------------------------------------------------


def _model_style(campaign, m):
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    return {
        "color": colours[m % len(colours)],
        "linestyle": "-" if campaign.friction[m] else "--",
        "marker": "o" if campaign.t_vis_ps[m] == 0 else "s",
    }


def _velocity_axis(ax, label=True):
    ax.set_xscale("log")
    if label:
        ax.set_xlabel(r"collision velocity $v_\mathrm{col}$ [m s$^{-1}$]")


def _panels(n, sharex=True):
    """A figure with n panels in two columns; returns (fig, axes, is_bottom, is_left), the last
    two saying per panel whether it is in the bottom row / left column (where labels go)."""
    ncols = min(n, 2)
    nrows = math.ceil(n / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(5.0 * ncols + 1.0, 3.6 * nrows),
                             squeeze=False, sharex=sharex, layout="constrained")
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    is_bottom = [k + ncols >= n for k in range(n)]
    is_left = [k % ncols == 0 for k in range(n)]
    return fig, list(axes.flat[:n]), is_bottom, is_left


def _save(fig, out_dir, name):
    for ext in ("png", "pdf"):
        fig.savefig(os.path.join(out_dir, f"{name}.{ext}"))  # dpi: rcParams, set by --dpi
    plt.close(fig)
    print(f"plot_campaign: wrote {name}.png, {name}.pdf", file=sys.stderr)


def growth_efficiency(campaign):
    """(<f_gro> [n_models, n_v], stderr, v_fra [n_models], v_fra stderr), from /reduced when
    present, otherwise computed from /results/f_gro."""
    mean = campaign.reduced("f_gro_mean")
    if mean is not None:
        stderr = campaign.reduced("f_gro_stderr")
        v_fra = campaign.reduced("v_fra_m_s")
        v_fra_err = campaign.reduced("v_fra_stderr_m_s")
        if stderr is None:
            stderr = np.zeros_like(mean)
        if v_fra is None:
            v_fra = np.array([fragmentation_velocity(campaign.v_col, f) for f in mean])
        if v_fra_err is None:
            v_fra_err = np.zeros_like(v_fra)
        return mean, stderr, v_fra, v_fra_err
    per_real = b2_mean(campaign.result("f_gro"), campaign.b_off2)  # [r, m, v]
    mean, stderr = mean_and_stderr(per_real)
    v_fra_all = np.array(
        [[fragmentation_velocity(campaign.v_col, per_real[r, m]) for m in range(per_real.shape[1])]
         for r in range(per_real.shape[0])]
    )  # [r, m]; a realization without a crossing is excluded, as analysis/realizations.hpp does
    v_fra = np.full(v_fra_all.shape[1], np.nan)
    v_fra_err = np.full(v_fra_all.shape[1], np.nan)
    for m in range(v_fra_all.shape[1]):
        ok = v_fra_all[~np.isnan(v_fra_all[:, m]), m]
        if ok.size < campaign.n_real:
            warn(f"v_fra of {campaign.models[m]}: {campaign.n_real - ok.size} of "
                 f"{campaign.n_real} realizations have no + -> - crossing, or a missing column "
                 "before it (excluded)")
        if ok.size:
            v_fra[m] = ok.mean()
            v_fra_err[m] = ok.std(ddof=1) / math.sqrt(ok.size) if ok.size > 1 else 0.0
    return mean, stderr, v_fra, v_fra_err


def fig2_growth_efficiency(campaign, out_dir):
    mean, stderr, v_fra, v_fra_err = growth_efficiency(campaign)
    fig, ax = plt.subplots(figsize=(6.4, 4.4), layout="constrained")
    ax.axhline(0.0, color="0.6", linewidth=0.8)
    for m in range(len(campaign.models)):
        style = _model_style(campaign, m)
        label = campaign.label(m)
        if not math.isnan(v_fra[m]):
            label += rf" ($v_\mathrm{{fra}}$ = {v_fra[m]:.3g} m s$^{{-1}}$)"
        if campaign.n_real > 1:
            ax.errorbar(campaign.v_col, mean[m], yerr=stderr[m], capsize=2, label=label, **style)
        else:
            ax.plot(campaign.v_col, mean[m], label=label, **style)
        if not math.isnan(v_fra[m]):
            ax.axvline(v_fra[m], color=style["color"], linestyle=":", linewidth=1.0)
            xerr = v_fra_err[m] if campaign.n_real > 1 and not math.isnan(v_fra_err[m]) else None
            ax.errorbar([v_fra[m]], [0.0], xerr=xerr, color=style["color"], marker="*",
                        markersize=11, capsize=3, linestyle="none")
    _velocity_axis(ax)
    ax.set_ylabel(r"$\langle f_\mathrm{gro} \rangle$ (dimensionless)")
    ax.set_ylim(-1.05, 1.05)
    title = r"growth efficiency averaged over $B_\mathrm{off}^2$"
    if campaign.n_real > 1:
        title += f" (mean ± s.e. of {campaign.n_real} realizations)"
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=8, loc="upper right")
    _save(fig, out_dir, "fig2_f_gro_mean")


def _per_b2_figure(campaign, out_dir, name, values, ylabel, log_y, extra=None):
    """One panel per model, one line per B_off^2 coloured by B_off^2; `values` is
    [n_real, n_models, n_v, n_b]; a (model, v, b) point with a missing realization is left out."""
    per_task = values.mean(axis=0)  # [m, v, b]: NaN unless every realization is done
    fig, axes, is_bottom, is_left = _panels(len(campaign.models))
    cmap = plt.get_cmap("viridis")
    norm = matplotlib.colors.Normalize(vmin=0.0, vmax=1.0)
    finite = per_task[np.isfinite(per_task)]
    use_log = log_y and finite.size > 0 and np.all(finite > 0)
    for m, ax in enumerate(axes):
        for b, b2 in enumerate(campaign.b_off2):
            ax.plot(campaign.v_col, per_task[m, :, b], color=cmap(norm(b2)), marker=".",
                    linewidth=1.0)
        if extra is not None:
            extra(ax, m)
        _velocity_axis(ax, label=is_bottom[m])
        if use_log:
            ax.set_yscale("log")
        if is_left[m]:
            ax.set_ylabel(ylabel)
        ax.set_title(campaign.label(m), fontsize=10)
    mappable = matplotlib.cm.ScalarMappable(norm=norm, cmap=cmap)
    fig.colorbar(mappable, ax=axes, label=r"$B_\mathrm{off}^2$", shrink=0.8)
    if campaign.n_real > 1:
        fig.suptitle(f"mean of {campaign.n_real} realizations", fontsize=10)
    _save(fig, out_dir, name)


def fig3_f_gro(campaign, out_dir):
    def zero_line(ax, m):
        ax.axhline(0.0, color="0.6", linewidth=0.8)
        ax.set_ylim(-1.05, 1.05)

    _per_b2_figure(campaign, out_dir, "fig3_f_gro", campaign.result("f_gro"),
                   r"$f_\mathrm{gro}$ (dimensionless)", log_y=False, extra=zero_line)


def _energy_figure(campaign, out_dir, name, dataset, ylabel):
    e_kin0 = campaign.result("e_kin0_J") if campaign.has_result("e_kin0_J") else None

    def kinetic(ax, m):
        if e_kin0 is None:
            return
        # E_kin0 depends on v only; any done task of the column gives it
        with np.errstate(all="ignore"), warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # a column with no done task: NaN
            line = np.nanmean(e_kin0[:, m], axis=(0, 2))
        ax.plot(campaign.v_col, line, color="k", linestyle="--", linewidth=1.2,
                label="initial kinetic energy")
        ax.legend(fontsize=8, loc="upper left")

    _per_b2_figure(campaign, out_dir, name, campaign.result(dataset), ylabel, log_y=True,
                   extra=kinetic)


def fig4_e_dis_tot(campaign, out_dir):
    _energy_figure(campaign, out_dir, "fig4_e_dis_tot", "e_dis_tot_J",
                   r"total dissipated energy $E_\mathrm{dis,tot}$ [J]")


def fig5_e_dis_c(campaign, out_dir):
    _energy_figure(campaign, out_dir, "fig5_e_dis_c", "e_dis_c_J",
                   r"connection/disconnection energy $E_\mathrm{dis,c}$ [J]")


def _count_figure(campaign, out_dir, name, dataset, ylabel):
    def n_tot_line(ax, m):
        ax.axhline(campaign.n_tot, color="k", linestyle=":", linewidth=1.2,
                   label=rf"$N_\mathrm{{tot}}$ = {campaign.n_tot}")
        ax.legend(fontsize=8, loc="upper left")

    _per_b2_figure(campaign, out_dir, name, campaign.result(dataset), ylabel, log_y=True,
                   extra=n_tot_line)


def fig6_n_con(campaign, out_dir):
    _count_figure(campaign, out_dir, "fig6_n_con", "n_con",
                  r"contact creations $N_\mathrm{con}$ [events]")


def fig7_n_cut(campaign, out_dir):
    _count_figure(campaign, out_dir, "fig7_n_cut", "n_cut",
                  r"contact breakings $N_\mathrm{cut}$ [events]")


def nearest_velocity_indices(v_col, targets):
    """Indices of the grid velocities nearest (in log v) to each target, without repeats."""
    out = []
    for target in targets:
        i = int(np.argmin(np.abs(np.log10(v_col) - math.log10(target))))
        if i not in out:
            out.append(i)
    return out


def cumulative_count_means(campaign, v_indices):
    """(sizes [n_sizes], <N_cum(<=N)> [n_models, len(v_indices), n_sizes]) from /reduced or,
    if absent, from /results/fragments with the common size set of analysis/spectra.hpp
    (every size seen in a done task, plus N_tot)."""
    reduced = campaign.reduced("n_cum_mean")
    sizes = campaign.reduced("n_cum_sizes")
    if reduced is not None and sizes is not None:
        return sizes, reduced[:, v_indices, :]
    if not campaign.has_result("fragments"):
        raise InputError(f"{campaign.path}: neither /reduced/n_cum_mean nor /results/fragments")
    fragments = campaign.file["results/fragments"]
    wanted = campaign.done & np.isin(campaign.v, v_indices)
    rows = {t: np.asarray(fragments[t]) for t in np.flatnonzero(wanted)}
    seen = [r[r[:, 1] > 0, 0] for r in rows.values()]
    sizes = np.unique(np.concatenate(seen + [np.array([campaign.n_tot])]))
    n_cum = np.full((campaign.n_real, len(campaign.models), len(v_indices),
                     len(campaign.b_off2), sizes.size), np.nan)
    for t, row in rows.items():
        n_cum[campaign.realization[t], campaign.model[t], v_indices.index(campaign.v[t]),
              campaign.b[t]] = cumulative_counts(row, sizes)
    per_real = b2_mean(np.moveaxis(n_cum, 3, -1), campaign.b_off2)  # [r, m, v, size]
    return sizes, per_real.mean(axis=0)


def fig8_n_cum(campaign, out_dir):
    v_indices = nearest_velocity_indices(campaign.v_col, FIG8_TARGET_VELOCITIES_M_S)
    sizes, n_cum = cumulative_count_means(campaign, v_indices)
    fig, axes = plt.subplots(1, len(v_indices), figsize=(5.2 * len(v_indices), 4.2),
                             squeeze=False, sharey=True, layout="constrained")
    for k, (ax, v) in enumerate(zip(axes.flat, v_indices)):
        for m in range(len(campaign.models)):
            style = _model_style(campaign, m)
            y = np.where(n_cum[m, k] > 0, n_cum[m, k], np.nan)  # a log axis has no 0
            if np.all(np.isnan(y)):
                continue
            ax.step(sizes, y, where="post", color=style["color"],
                    linestyle=style["linestyle"], label=campaign.label(m))
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(r"fragment size $N$ [particles]")
        ax.set_title(rf"$v_\mathrm{{col}}$ = {campaign.v_col[v]:.3g} m s$^{{-1}}$", fontsize=10)
        ax.axhline(campaign.n_tot, color="0.6", linestyle=":", linewidth=0.8)
        ax.legend(fontsize=8, loc="lower right")
    axes.flat[0].set_ylabel(r"$\langle N_\mathrm{cum}(\leq N) \rangle$ [particles]")
    _save(fig, out_dir, "fig8_n_cum")


def fig1_snapshots(path, radius_m, out_dir):
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        raise InputError(f"cannot open snapshot file {path}: {e}") from e
    with f:
        if "frames" not in f or len(f["frames"]) == 0:
            raise InputError(f"{path}: no /frames/<k> groups")
        keys = sorted(f["frames"], key=lambda k: int(k) if k.isdigit() else k)
        fig, axes, _, _ = _panels(len(keys), sharex=False)
        colours = {0: "tab:blue", 1: "tab:orange"}
        names = {0: "target", 1: "projectile"}
        for ax, key in zip(axes, keys):
            frame = f["frames"][key]
            xy = np.asarray(frame["position_m"][()], dtype=float)[:, :2] * 1e6  # [µm]
            origin = np.asarray(frame["origin"][()])
            time_us = float(frame.attrs["time_s"]) * 1e6
            d = 2 * radius_m * 1e6  # disc diameter [µm]
            for o in (0, 1):
                sel = origin == o
                ax.add_collection(EllipseCollection(
                    d, d, 0.0, units="xy", offsets=xy[sel], transOffset=ax.transData,
                    facecolors=colours[o], edgecolors="none", rasterized=True))
            ax.autoscale_view()
            ax.set_aspect("equal", adjustable="datalim")
            ax.set_xlabel(r"$x$ [µm]")
            ax.set_ylabel(r"$y$ [µm]")
            ax.set_title(f"t = {time_us:.3g} µs", fontsize=10)
        handles = [Line2D([], [], color=colours[o], marker="o", linestyle="none", label=names[o])
                   for o in (0, 1)]
        axes[0].legend(handles=handles, fontsize=8, loc="upper right")
    _save(fig, out_dir, "fig1_snapshots")


def main(argv=None):
    parser = argparse.ArgumentParser(
        description="Draw the figures of Arakawa et al. 2023 from a dustdem campaign file "
        "(one PNG and one PDF per figure).")
    parser.add_argument("campaign", metavar="FILE.h5", help="campaign file (design.md §5)")
    parser.add_argument("--out", metavar="DIR", required=True,
                        help="directory for the figures (created if missing)")
    parser.add_argument("--snapshots", metavar="S.h5",
                        help="snapshot file of one collision for fig1 (/frames/<k> with "
                        "position_m, origin and attribute time_s)")
    parser.add_argument("--dpi", metavar="D", type=float, default=150.0,
                        help="resolution of the PNG files and of rasterized parts of the PDFs "
                        "[dots per inch] (default 150; tests use less)")
    args = parser.parse_args(argv)
    if not (args.dpi > 0 and math.isfinite(args.dpi)):
        parser.error(f"--dpi = {args.dpi:g} is not allowed: it must be a number > 0")
    matplotlib.rcParams["savefig.dpi"] = args.dpi

    try:
        os.makedirs(args.out, exist_ok=True)
        campaign = Campaign(args.campaign)
    except (InputError, OSError) as e:
        warn(str(e))
        return 2

    drawn = 0
    if args.snapshots:
        try:
            fig1_snapshots(args.snapshots, campaign.particle_radius_m(), args.out)
            drawn += 1
        except (InputError, KeyError) as e:
            warn(f"fig1 skipped: {e}")
    else:
        warn("fig1 skipped: no snapshot file given (use --snapshots S.h5)")

    if not np.any(campaign.done):
        warn(f"{args.campaign}: no task is done yet; figures 2-8 need results")
        return 0 if drawn else 1
    campaign.report_missing()
    figures = (fig2_growth_efficiency, fig3_f_gro, fig4_e_dis_tot, fig5_e_dis_c, fig6_n_con,
               fig7_n_cut, fig8_n_cum)
    for figure in figures:
        try:
            figure(campaign, args.out)
            drawn += 1
        except (InputError, KeyError) as e:
            warn(f"{figure.__name__} skipped: {e}")
    return 0 if drawn else 1


if __name__ == "__main__":
    sys.exit(main())
