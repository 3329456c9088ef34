#!/usr/bin/env python3
"""Speed-against-error pictures of `sphcast bench`.

    python3 scripts/plot_bench.py BENCH_DIR [--dpi DPI]

For every BENCH_DIR/*.csv (first row: column names with units, as
`sphcast bench` writes them) that has an error column (a name containing
`error`) and a time column (`wall_time_s`, else a name ending in `time_s`):
BENCH_DIR/plots/<name>.png, a log-log plot of error against wall time, and
next to it error against resolution (`n_particles`, `particles`, `cells`,
`dofs`, `dp_m`, `h_m`, ...) with the fitted convergence order, when the CSV
has a resolution column. Rows that differ in a small categorical column
(`variant`, `method`, `scheme`, `kernel`, `degree`, `threads`, `ranks`)
become separate lines.

BENCH_DIR/plots/throughput.png: particle steps per second against the
number of particles, one line per CSV with both columns.
BENCH_DIR/plots/fem_scaling.png: seconds per FEM step against DoFs, one line
per dimension and rank count (mould_fem_ranks.csv, else mould_fem.csv).
BENCH_DIR/plots/profile.png: share of wall time by phase (profile.csv).

Needs Python 3 with numpy and matplotlib (Debian: python3-numpy,
python3-matplotlib); falls back to /usr/bin/python3 like plot_run.py.
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_run  # noqa: E402,F401  (numpy/matplotlib check and fallback to /usr/bin/python3)
from plot_run import label_unit, read_csv, STYLE  # noqa: E402

import argparse  # noqa: E402

import numpy as np  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

RESOLUTION = ("coupling_step_s", "n_particles", "particles", "fluid_particles", "n_cells", "cells",
              "n_dofs", "dofs", "dp_m", "h_m", "dx_m", "spacing_m", "refinement",
              "resolution")
GROUPING = ("variant", "method", "scheme", "kernel", "degree", "fe_degree", "order",
            "stefan_number",
            "threads", "n_threads", "ranks", "n_ranks", "dim")
MARKERS = ("o", "s", "^", "D", "v", "P", "X", "*")


def find(header, names):
    low = {h.lower(): h for h in header}
    for n in names:
        if n in low:
            return low[n]
    return None


def time_column(header):
    c = find(header, ("wall_time_s", "wall_s", "time_s", "run_time_s", "seconds"))
    if c:
        return c
    for h in header:
        if h.lower().endswith("time_s") or h.lower().endswith("wall_time"):
            return h
    return None


def error_columns(header):
    return [h for h in header if "error" in h.lower()]


def groups_of(header, cols):
    """[(label, row mask)]: one per value of a small categorical column."""
    n = len(next(iter(cols.values())))
    for g in GROUPING:
        c = find(header, (g,))
        if c is None:
            continue
        vals = cols[c][np.isfinite(cols[c])]
        uniq = np.unique(vals)
        if 2 <= len(uniq) <= 8:
            lab = label_unit(c)[0]
            return [(f"{lab} {v:g}", cols[c] == v) for v in uniq]
    return [("", np.ones(n, bool))]


def fit_order(x, y):
    """Slope of log y against log x (least squares), or None."""
    ok = np.isfinite(x) & np.isfinite(y) & (x > 0) & (y > 0)
    if ok.sum() < 2 or np.ptp(np.log(x[ok])) == 0:
        return None
    return float(np.polyfit(np.log(x[ok]), np.log(y[ok]), 1)[0])


def axis_label(name):
    label, unit = label_unit(name)
    label = label.replace("n ", "number of ", 1) if label.startswith("n ") else label
    label = label[:1].upper() + label[1:]
    return f"{label} [{unit}]" if unit else label


def plot_csv(path, out_dir, dpi):
    data = read_csv(path)
    if data is None:
        return None
    header, cols = data
    tcol = time_column(header)
    ecols = [e for e in error_columns(header) if np.isfinite(cols[e]).any()]
    if tcol is None or not ecols:
        return None
    rcol = find(header, RESOLUTION)
    groups = groups_of(header, cols)
    stem = os.path.splitext(os.path.basename(path))[0]
    npan = 2 if rcol else 1
    fig = plt.figure(figsize=(6.0 * npan, 4.8), constrained_layout=True)
    axes = fig.subplots(1, npan, squeeze=False)[0]
    k = 0
    for ie, e in enumerate(ecols):
        for ig, (glabel, mask) in enumerate(groups):
            x, y = cols[tcol][mask], cols[e][mask]
            ok = np.isfinite(x) & np.isfinite(y) & (x > 0) & (y > 0)
            if not ok.any():
                continue
            order = np.argsort(x[ok])
            name = label_unit(e)[0] if len(ecols) > 1 else ""
            label = ", ".join(s for s in (name, glabel) if s) or label_unit(e)[0]
            # colour and marker per group, line style per error measure
            m, c, ls = MARKERS[ig % len(MARKERS)], f"C{ig % 10}", ("-", "--", "-.", ":")[ie % 4]
            axes[0].loglog(x[ok][order], y[ok][order], marker=m, ms=5, ls=ls, label=label, color=c)
            if rcol:
                r = cols[rcol][mask]
                ok2 = np.isfinite(r) & np.isfinite(y) & (r > 0) & (y > 0)
                o2 = np.argsort(r[ok2])
                p = fit_order(r[ok2], y[ok2])
                lab2 = label + (f"  (slope {p:.2f})" if p is not None else "")
                axes[1].loglog(r[ok2][o2], y[ok2][o2], marker=m, ms=5, ls=ls, label=lab2, color=c)
            k += 1
    ylabel = axis_label(ecols[0]) if len(ecols) == 1 else "Error"
    axes[0].set_xlabel(axis_label(tcol))
    axes[0].set_ylabel(ylabel)
    axes[0].set_title("Error against wall time")
    if rcol:
        axes[1].set_xlabel(axis_label(rcol))
        axes[1].set_ylabel(ylabel)
        axes[1].set_title(f"Error against {axis_label(rcol).split(' [')[0].lower()}")
    for ax in axes:
        ax.grid(True, which="both", alpha=0.25)
        if k > 1 or rcol:
            ax.legend(loc="best")
    fig.suptitle(f"Benchmark {stem.replace('_', ' ')}", fontsize=12)
    return save_figure(fig, out_dir, stem + ".png", dpi)


def plot_throughput(csvs, out_dir, dpi):
    lines = []
    for path in csvs:
        data = read_csv(path)
        if data is None:
            continue
        header, cols = data
        n = find(header, ("n_particles", "particles", "fluid_particles"))
        s = find(header, ("particle_steps_per_second", "particle_steps_per_s",
                          "particle_updates_per_second"))
        if n is None or s is None:
            continue
        stem = os.path.splitext(os.path.basename(path))[0].replace("_", " ")
        for glabel, mask in groups_of(header, cols):
            x, y = cols[n][mask], cols[s][mask]
            ok = np.isfinite(x) & np.isfinite(y) & (x > 0) & (y > 0)
            if ok.any():
                o = np.argsort(x[ok])
                lines.append((stem + (f", {glabel}" if glabel else ""), x[ok][o], y[ok][o]))
    if not lines:
        return None
    fig, ax = plt.subplots(figsize=(7.5, 4.8), constrained_layout=True)
    for k, (label, x, y) in enumerate(lines):
        ax.loglog(x, y, marker=MARKERS[k % len(MARKERS)], ms=5, label=label)
    finish_axes(ax, "Particles", "Particle steps per second [1/s]", "Throughput")
    return save_figure(fig, out_dir, "throughput.png", dpi)


def finish_axes(ax, xlabel, ylabel, title):
    """Label a one-axes log-log figure; grid and legend."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.25)
    ax.legend(loc="best")


def save_figure(fig, out_dir, name, dpi):
    """Write fig to out_dir/name at dpi, close it; return the path."""
    out = os.path.join(out_dir, name)
    fig.savefig(out, dpi=dpi)
    plt.close(fig)
    return out


def plot_fem_scaling(bench, out_dir, dpi):
    for name in ("mould_fem_ranks.csv", "mould_fem.csv"):
        path = os.path.join(bench, name)
        if os.path.exists(path):
            break
    else:
        return None
    data = read_csv(path)
    if data is None:
        return None
    header, cols = data
    if "n_dofs" not in cols or "seconds_per_step" not in cols:
        return None
    ranks = cols.get("ranks", np.ones_like(cols["n_dofs"]))
    fig, ax = plt.subplots(figsize=(7.5, 4.8), constrained_layout=True)
    k = 0
    for d in np.unique(cols["dim"]):
        for r in np.unique(ranks):
            m = (cols["dim"] == d) & (ranks == r)
            if m.any():
                o = np.argsort(cols["n_dofs"][m])
                ax.loglog(cols["n_dofs"][m][o], cols["seconds_per_step"][m][o],
                          marker=MARKERS[k % len(MARKERS)], ms=5, label=f"{d:g}D, {r:g} rank(s)")
                k += 1
    finish_axes(ax, "DoFs", "Time per step [s]", "Mould FEM: time per step")
    return save_figure(fig, out_dir, "fem_scaling.png", dpi)


def plot_profile(bench, out_dir, dpi):
    import csv
    path = os.path.join(bench, "profile.csv")
    if not os.path.exists(path):
        return None
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    rows = [r for r in rows if not r["section"].startswith("section:")
            and r["section"] != "coupling_share_of_step"]
    if not rows:
        return None
    names = [r["section"].replace("_", " ") for r in rows]
    shares = [100 * float(r["share"]) for r in rows]
    fig, ax = plt.subplots(figsize=(7.5, 4.2), constrained_layout=True)
    ax.barh(names[::-1], shares[::-1], color="C0")
    for y, v in enumerate(shares[::-1]):
        ax.text(v, y, f" {v:.1f} %", va="center")
    ax.set_xlabel("Share of wall time [%]")
    ax.set_title("Profile: coupled gravity plate (shortened)")
    return save_figure(fig, out_dir, "profile.png", dpi)


def main():
    ap = argparse.ArgumentParser(description="Log-log plots of sphcast benchmark CSVs (into BENCH_DIR/plots/).")
    ap.add_argument("bench", help="the folder `sphcast bench` wrote")
    ap.add_argument("--dpi", type=int, default=150)
    a = ap.parse_args()
    if not os.path.isdir(a.bench):
        sys.exit(f"plot_bench.py: no folder '{a.bench}'")
    csvs = sorted(os.path.join(a.bench, f) for f in os.listdir(a.bench) if f.endswith(".csv"))
    out_dir = os.path.join(a.bench, "plots")
    os.makedirs(out_dir, exist_ok=True)
    plt.rcParams.update(STYLE)
    made, failed = [], []
    for path in csvs:
        try:
            p = plot_csv(path, out_dir, a.dpi)
            if p:
                made.append(p)
        except Exception as e:  # one broken CSV should not cost the others
            failed.append(f"{os.path.basename(path)}: {type(e).__name__}: {e}")
            plt.close("all")
    try:
        p = plot_throughput(csvs, out_dir, a.dpi)
        if p:
            made.append(p)
    except Exception as e:
        failed.append(f"throughput: {type(e).__name__}: {e}")
    for extra in (plot_fem_scaling, plot_profile):
        try:
            p = extra(a.bench, out_dir, a.dpi)
            if p:
                made.append(p)
        except Exception as e:
            failed.append(f"{extra.__name__}: {type(e).__name__}: {e}")
            plt.close("all")
    for p in made:
        print(p)
    for f in failed:
        print(f"plot_bench.py: {f}", file=sys.stderr)
    if not made:
        print(f"plot_bench.py: no CSV in {a.bench} with an error and a time column, "
              "or particles and particle steps per second", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
