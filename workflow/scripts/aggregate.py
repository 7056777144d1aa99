#!/usr/bin/env python
"""Table 1 and the figures of the mixer study from the per-case NetCDF files.

    python workflow/scripts/aggregate.py --cases results/cases/*.nc \\
        --table-csv results/table.csv --table-md results/table.md \\
        --figures results/figures

For every case: the mixing index D (paper eq. 43) at revolution 15 (linear
interpolation in `revolution`; a case that ran fewer revolutions is read at its
last one, shown in the column `at_revolution`), the improvement
eps = (D_ref - D) / D_ref (eq. 44) over the circular chamber with co-rotating
blades at the same Re and the same numerical parameters, read at the same
revolution, and the paper's Table 1 value beside it.

Figures (results/figures/):
  mixing_index_vs_revolution*.png  D vs revolution, one panel per Re (Fig. 10 data)
  fig10_twin_co*.png               twin/co at the three Re vs revolution and vs time
  snapshots_<case>.png             concentration and initial-half particle maps at
                                   the snapshot revolutions (Figs. 5, 8, 11)
  contours_<case>.png              concentration contours and streamlines at the last
                                   snapshot (Figs. 6, 9, 12)
"""

import argparse
import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.tri as mtri  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import xarray as xr  # noqa: E402

REFERENCE = ("circular", "co")

# Paper Table 1: improvement over circular/co at the 15th revolution, percent.
# (paper.md section 8: column order read from the extracted text; it could be
# mirrored, so compare trends as well as cells.)
PAPER_TABLE1 = {
    ("circular", "counter"): {7.88: 37.04, 5.91: 35.24, 3.94: 34.96},
    ("twin", "counter"): {7.88: 53.28, 5.91: 56.29, 3.94: 60.0},
    ("twin", "co"): {7.88: 65.18, 5.91: 62.3, 3.94: 65.63},
}

# Case parameters that must agree between a case and its reference.
SWEEP_KEYS = ("re", "sc", "particles", "scheme", "beta_t", "shifting")

CASE_ORDER = [("circular", "co"), ("circular", "counter"), ("twin", "counter"), ("twin", "co")]
STYLE = {
    ("circular", "co"): dict(color="tab:blue", ls="-"),
    ("circular", "counter"): dict(color="tab:blue", ls="--"),
    ("twin", "co"): dict(color="tab:red", ls="-"),
    ("twin", "counter"): dict(color="tab:red", ls="--"),
}
TOL = 1e-9


# --------------------------------------------------------------------------- reading
def _scalar(value):
    """NetCDF attribute -> plain Python scalar."""
    if isinstance(value, np.ndarray):
        value = value.item() if value.size == 1 else value.tolist()
    if isinstance(value, np.generic):
        value = value.item()
    return value


def load_case(path):
    """Read one case file into a dict of attributes, time series and snapshots."""
    path = Path(path)
    with xr.open_dataset(path) as ds:
        ds = ds.load()
    case = {k: _scalar(v) for k, v in ds.attrs.items()}
    if str(case.get("status", "complete")) != "complete":
        raise ValueError(f"{path}: the run did not complete ({case['status']}); "
                         "Table 1 needs complete runs")
    case["name"] = path.stem
    case["path"] = str(path)
    case["time"] = np.asarray(ds["time"].values, dtype=float)
    case["revolution"] = np.asarray(ds["revolution"].values, dtype=float)
    case["mixing_index"] = np.asarray(ds["mixing_index"].values, dtype=float)
    if "snap_x" in ds and ds.sizes.get("snapshot", 0) > 0:
        case["snapshots"] = {
            "revolution": np.asarray(ds["snapshot_revolution"].values, dtype=float),
            **{k: np.asarray(ds[f"snap_{k}"].values) for k in ("x", "y", "u", "v", "p", "C", "half")
               if f"snap_{k}" in ds},
        }
    else:
        case["snapshots"] = None
    return case


def sweep_key(case):
    """Parameters that identify a case's reference (same Re and numerics)."""
    out = []
    for k in SWEEP_KEYS:
        v = case.get(k)
        out.append(round(float(v), 10) if isinstance(v, (int, float)) else v)
    return tuple(out)


def variant_key(case):
    """Sweep parameters other than Re (one figure set per variant)."""
    return sweep_key(case)[1:]


def variant_suffixes(cases):
    """'' if all cases share their numerics, else a short label per variant."""
    keys = sorted({variant_key(c) for c in cases}, key=str)
    if len(keys) <= 1:
        return {k: "" for k in keys}
    names = SWEEP_KEYS[1:]
    varying = [i for i in range(len(names)) if len({k[i] for k in keys}) > 1]
    short = {"sc": "sc", "particles": "n", "scheme": "", "beta_t": "bt", "shifting": "sh"}
    out = {}
    for k in keys:
        parts = []
        for i in varying:
            v = k[i]
            parts.append(f"{short[names[i]]}{v:g}" if isinstance(v, float) else f"{short[names[i]]}{v}")
        out[k] = "_" + "-".join(parts)
    return out


# --------------------------------------------------------------------------- table
def mixing_index_at(revolution, mixing_index, target):
    """D at `target` revolutions (linear interpolation), or at the last sample.

    Returns (D, at_revolution, reached).
    """
    ok = np.isfinite(revolution) & np.isfinite(mixing_index)
    rev, d = revolution[ok], mixing_index[ok]
    if rev.size == 0:
        return math.nan, math.nan, False
    order = np.argsort(rev, kind="stable")
    rev, d = rev[order], d[order]
    last = float(rev[-1])
    if last >= target - TOL:
        return float(np.interp(target, rev, d)), float(target), True
    return float(d[-1]), last, False


def paper_value(geometry, rotation, re_value):
    table = PAPER_TABLE1.get((geometry, rotation), {})
    for re_paper, value in table.items():
        if abs(re_paper - float(re_value)) < 5e-3:
            return value
    return math.nan


def build_table(cases, target=15.0):
    """One row per case: D, the reference D, eps (eq. 44) and the paper value."""
    refs = {sweep_key(c): c for c in cases if (c["geometry"], c["rotation"]) == REFERENCE}
    rows = []
    for c in cases:
        d, at_rev, reached = mixing_index_at(c["revolution"], c["mixing_index"], target)
        last = float(np.nanmax(c["revolution"])) if c["revolution"].size else math.nan
        notes = []
        if not reached:
            notes.append(f"ran {last:g} of {target:g} revolutions: D and D_ref read at {last:g}")
        ref = refs.get(sweep_key(c))
        d_ref = math.nan
        if ref is None:
            notes.append("no circular-co reference")
        else:
            d_ref, ref_at, _ = mixing_index_at(ref["revolution"], ref["mixing_index"], at_rev)
            if not ref_at >= at_rev - TOL:
                notes.append(f"reference ran only {ref_at:g} revolutions")
                d_ref = math.nan
        eps = (d_ref - d) / d_ref if np.isfinite(d_ref) and d_ref != 0 else math.nan
        paper = paper_value(c["geometry"], c["rotation"], c["re"])
        rows.append(
            dict(
                case=c["name"],
                geometry=c["geometry"],
                rotation=c["rotation"],
                re=float(c["re"]),
                sc=c.get("sc"),
                particles=c.get("particles"),
                n_fluid_particles=c.get("n_fluid_particles"),
                scheme=c.get("scheme"),
                beta_t=c.get("beta_t"),
                shifting=c.get("shifting"),
                revolutions_run=last,
                at_revolution=at_rev,
                mixing_index=d,
                reference_case=None if ref is None else ref["name"],
                mixing_index_ref=d_ref,
                eps=eps,
                eps_percent=100.0 * eps,
                eps_paper_percent=paper,
                diff_percent=100.0 * eps - paper,
                steps=c.get("steps"),
                wall_time_s=c.get("wall_time_s"),
                sphsolver_version=c.get("sphsolver_version"),
                note="; ".join(notes),
            )
        )
    df = pd.DataFrame(rows)
    if df.empty:
        return df
    df["_order"] = [CASE_ORDER.index((g, r)) for g, r in zip(df.geometry, df.rotation)]
    df["_variant"] = [str(variant_key(c)) for c in cases]
    df = df.sort_values(["_variant", "re", "_order"], kind="stable")
    return df.drop(columns=["_order", "_variant"]).reset_index(drop=True)


def _fmt(value, spec):
    if value is None or (isinstance(value, float) and not np.isfinite(value)):
        return ""
    return format(value, spec)


def package_version():
    """Version of the sphsolver package running this script (or of ../../src)."""
    try:
        import sphsolver
    except ModuleNotFoundError:
        src = Path(__file__).resolve().parents[2] / "src"
        sys.path.insert(0, str(src))
        try:
            import sphsolver
        except ModuleNotFoundError:
            return "not installed"
    return getattr(sphsolver, "__version__", "unknown")


def write_markdown(df, path, target):
    header = ["case", "Re", "at rev.", "D", "D ref", "eps [%]", "paper [%]", "diff [pp]", "note"]
    lines = [
        f"# Improvement over the circular co-rotating mixer at revolution {target:g}",
        "",
        "eps = (D_ref - D) / D_ref (paper eq. 44); D the mixing index (eq. 43); "
        "paper = Table 1 of Shamsoddini, Sefid & Fatehi (2014).",
        "",
        "| " + " | ".join(header) + " |",
        "|" + "|".join("---" for _ in header) + "|",
    ]
    for r in df.itertuples(index=False):
        cells = [
            r.case, _fmt(r.re, "g"), _fmt(r.at_revolution, "g"),
            _fmt(r.mixing_index, ".4f"), _fmt(r.mixing_index_ref, ".4f"),
            _fmt(r.eps_percent, ".2f"), _fmt(r.eps_paper_percent, ".2f"),
            _fmt(r.diff_percent, "+.2f"), r.note,
        ]
        lines.append("| " + " | ".join(str(c) for c in cells) + " |")
    wall = pd.to_numeric(df.get("wall_time_s"), errors="coerce")
    total = float(np.nansum(wall)) if wall is not None and len(wall) else 0.0
    case_versions = sorted({str(v) for v in df.get("sphsolver_version", []) if v is not None})
    h, rem = divmod(int(round(total)), 3600)
    lines += [
        "",
        f"sphsolver {package_version()} (cases written by sphsolver "
        f"{', '.join(case_versions) or 'unknown'}); total wall time of the "
        f"{len(df)} cases: {total:.1f} s ({h} h {rem // 60:02d} min).",
        "",
        "The column order of the paper's Table 1 was read from an extracted "
        "right-to-left table and could be mirrored: compare trends, not only cells.",
    ]
    Path(path).write_text("\n".join(lines) + "\n")


# --------------------------------------------------------------------------- figures
def _label(case):
    return f"{case['geometry']}, {case['rotation']}"


def _ordered(cases):
    return sorted(cases, key=lambda c: (CASE_ORDER.index((c["geometry"], c["rotation"])), c["re"]))


def plot_mixing_index(cases, path):
    """Mixing index vs revolution, one panel per Re, four cases each."""
    res = sorted({float(c["re"]) for c in cases})
    fig, axes = plt.subplots(1, len(res), figsize=(4.2 * len(res), 3.6), squeeze=False,
                             sharey=True)
    for ax, re_value in zip(axes[0], res):
        for c in _ordered([c for c in cases if abs(float(c["re"]) - re_value) < TOL]):
            ax.plot(c["revolution"], c["mixing_index"], label=_label(c),
                    **STYLE[(c["geometry"], c["rotation"])])
        ax.set_title(f"Re = {re_value:g}")
        ax.set_xlabel("revolution")
        ax.grid(alpha=0.3)
    axes[0, 0].set_ylabel("mixing index D")
    axes[0, 0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=150)
    plt.close(fig)


def plot_fig10(cases, path, geometry="twin", rotation="co"):
    """Paper Fig. 10 style: one configuration at the three Re, vs revolution and time."""
    sel = sorted([c for c in cases if (c["geometry"], c["rotation"]) == (geometry, rotation)],
                 key=lambda c: c["re"])
    if not sel:
        return False
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.6), sharey=True)
    for c in sel:
        a1.plot(c["revolution"], c["mixing_index"], label=f"Re = {float(c['re']):g}")
        a2.plot(c["time"], c["mixing_index"], label=f"Re = {float(c['re']):g}")
    a1.set_xlabel("revolution")
    a2.set_xlabel("t [s]")
    a1.set_ylabel("mixing index D")
    a1.set_title(f"{geometry}, {rotation}-rotating")
    for a in (a1, a2):
        a.grid(alpha=0.3)
    a1.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=150)
    plt.close(fig)
    return True


def _scatter_size(n):
    return max(0.5, min(8.0, 12000.0 / max(n, 1)))


def plot_snapshots(case, path):
    """Concentration (top) and initial half (bottom) at each snapshot revolution."""
    s = case["snapshots"]
    if s is None or "C" not in s:
        return False
    n = len(s["revolution"])
    fig, axes = plt.subplots(2, n, figsize=(2.4 * n + 1.2, 5.2), squeeze=False,
                             sharex=True, sharey=True, layout="constrained")
    for k in range(n):
        x, y, C = s["x"][k], s["y"][k], s["C"][k]
        ok = np.isfinite(x) & np.isfinite(y)
        size = _scatter_size(int(ok.sum()))
        sc = axes[0, k].scatter(x[ok], y[ok], c=C[ok], s=size, cmap="viridis", vmin=0, vmax=1,
                                linewidths=0)
        axes[0, k].set_title(f"rev. {s['revolution'][k]:g}", fontsize=9)
        if "half" in s:
            # snap_half is (snapshot, particle) or, being constant, (particle,)
            half = (s["half"][k] if s["half"].ndim == 2 else s["half"])[ok]
            colours = np.where(half == 1, "tab:red", "tab:blue")
            axes[1, k].scatter(x[ok], y[ok], c=colours, s=size, linewidths=0)
        for a in axes[:, k]:
            a.set_aspect("equal")
            a.set_xticks([])
            a.set_yticks([])
    axes[0, 0].set_ylabel("concentration C")
    axes[1, 0].set_ylabel("initial half (red = upper)")
    fig.colorbar(sc, ax=axes.ravel().tolist(), shrink=0.6, label="C (top row)")
    fig.suptitle(case["name"], fontsize=10)
    fig.savefig(path, dpi=150)
    plt.close(fig)
    return True


def particle_triangulation(x, y, stretch=2.5):
    """Delaunay triangulation of the particles without triangles that bridge gaps.

    Triangles with an edge longer than `stretch` times the median edge span the
    blades' particle-free gaps or the concave parts of the chamber; masking them
    keeps contours and streamlines inside the fluid.
    """
    tri = mtri.Triangulation(x, y)
    t = tri.triangles
    edges = np.stack([
        np.hypot(x[t[:, i]] - x[t[:, (i + 1) % 3]], y[t[:, i]] - y[t[:, (i + 1) % 3]])
        for i in range(3)
    ], axis=1)
    # Near-degenerate triangles (particles on a lattice are often collinear)
    # would make matplotlib's TriFinder reject the triangulation.
    area = 0.5 * np.abs((x[t[:, 1]] - x[t[:, 0]]) * (y[t[:, 2]] - y[t[:, 0]])
                        - (x[t[:, 2]] - x[t[:, 0]]) * (y[t[:, 1]] - y[t[:, 0]]))
    long_edge = edges.max(axis=1) > stretch * np.median(edges)
    flat = area < 1e-6 * np.median(area)
    tri.set_mask(long_edge | flat)
    return tri


def plot_contours(case, path, grid=200):
    """Concentration contours and streamlines at the last snapshot."""
    s = case["snapshots"]
    if s is None or not all(k in s for k in ("C", "u", "v")):
        return False
    # The last snapshot that holds data (unfilled snapshots are NaN).
    filled = [j for j in np.argsort(s["revolution"]) if np.isfinite(s["x"][j]).sum() >= 3]
    if not filled:
        return False
    k = int(filled[-1])
    x, y, C, u, v = (np.asarray(s[q][k], dtype=float) for q in ("x", "y", "C", "u", "v"))
    ok = np.isfinite(x) & np.isfinite(y) & np.isfinite(C) & np.isfinite(u) & np.isfinite(v)
    x, y, C, u, v = x[ok], y[ok], C[ok], u[ok], v[ok]
    if x.size < 3:
        return False
    # Lengths in units of the blade length L (paper section 7), if known.
    L = case.get("L", case.get("scene_L"))
    unit = "m" if L is None else "L"
    L = 1.0 if L is None else float(L)
    x, y = x / L, y / L
    tri = particle_triangulation(x, y)
    fig, ax = plt.subplots(figsize=(6, 5))
    cf = ax.tricontourf(tri, C, levels=np.linspace(0, 1, 21), cmap="viridis", extend="both")
    fig.colorbar(cf, ax=ax, label="C")
    span = max(x.max() - x.min(), y.max() - y.min())
    nx = max(20, int(grid * (x.max() - x.min()) / span))
    ny = max(20, int(grid * (y.max() - y.min()) / span))
    X, Y = np.meshgrid(np.linspace(x.min(), x.max(), nx), np.linspace(y.min(), y.max(), ny))
    try:
        U = mtri.LinearTriInterpolator(tri, u)(X, Y)
        V = mtri.LinearTriInterpolator(tri, v)(X, Y)
    except RuntimeError as err:  # a triangulation the TriFinder cannot use
        print(f"{case['name']}: no streamlines ({err})", file=sys.stderr)
    else:
        if np.ma.count(U) > 0:
            ax.streamplot(X, Y, U, V, color="k", linewidth=0.6, density=1.4, arrowsize=0.7)
    ax.set_aspect("equal")
    ax.set_xlabel(f"x / {unit}" if unit == "L" else "x [m]")
    ax.set_ylabel(f"y / {unit}" if unit == "L" else "y [m]")
    ax.set_title(f"{case['name']}: revolution {s['revolution'][k]:g}", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=150)
    plt.close(fig)
    return True


def make_figures(cases, outdir):
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    written = []
    suffixes = variant_suffixes(cases)
    for key, suffix in suffixes.items():
        group = [c for c in cases if variant_key(c) == key]
        p = outdir / f"mixing_index_vs_revolution{suffix}.png"
        plot_mixing_index(group, p)
        written.append(p)
        p = outdir / f"fig10_twin_co{suffix}.png"
        if plot_fig10(group, p):
            written.append(p)
    for c in cases:
        for kind, fn in (("snapshots", plot_snapshots), ("contours", plot_contours)):
            p = outdir / f"{kind}_{c['name']}.png"
            if fn(c, p):
                written.append(p)
    return written


# --------------------------------------------------------------------------- main
def build_parser():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--cases", nargs="+", required=True, type=Path, metavar="NC",
                   help="case NetCDF files written by run_case.py")
    p.add_argument("--table-csv", required=True, type=Path, metavar="FILE")
    p.add_argument("--table-md", required=True, type=Path, metavar="FILE")
    p.add_argument("--figures", type=Path, default=None, metavar="DIR",
                   help="directory for the figures (omit to skip them)")
    p.add_argument("--revolution", type=float, default=15.0, metavar="R",
                   help="revolution at which D and eps are reported (default: 15)")
    return p


def main(argv=None):
    args = build_parser().parse_args(argv)
    missing = [str(p) for p in args.cases if not p.is_file()]
    if missing:
        print(f"aggregate.py: error: argument --cases: no such file: {', '.join(missing)}",
              file=sys.stderr)
        return 2
    cases = [load_case(p) for p in args.cases]
    table = build_table(cases, target=args.revolution)
    for p in (args.table_csv, args.table_md):
        p.parent.mkdir(parents=True, exist_ok=True)
    table.to_csv(args.table_csv, index=False)
    write_markdown(table, args.table_md, args.revolution)
    print(f"wrote {args.table_csv} and {args.table_md} ({len(table)} cases)")
    if args.figures is not None:
        written = make_figures(cases, args.figures)
        print(f"wrote {len(written)} figures to {args.figures}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
