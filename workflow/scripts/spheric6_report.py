#!/usr/bin/env python
"""Figures and table of the SPHERIC test 6 validation runs (paper Figs. 2 and 3).

    python workflow/scripts/spheric6_report.py [--inputs results/validation/spheric6_*.nc]
        [--reference-dir DIR] [--output-dir results/validation]

Writes into --output-dir:
* spheric6_cd.png         C_D(t) per Reynolds number: reference, recoupled, standard
                          (the runs with the most particles; like paper Fig. 2);
* spheric6_resolution.png C_D(t) at Re = 150 (recoupled) for every particle count and c0
                          (0.5 s moving averages: the slow part of the deviation);
* spheric6_velocity.png   fluid speed |u| at the end of the runs (t = 8 s; paper Fig. 3),
                          recoupled and standard at Re = 150;
* spheric6_table.md/.csv  per run: MAD of total C_D from the reference over t in [1.5, 8]
                          divided by the reference mean there (%), noise = RMS of
                          C_D - its 0.5 s moving average (fast noise: 0.1 s), mean C_D and its viscous part,
                          wall time (definitions: sphsolver.studies.spheric6).
The reference folder (the benchmark's Force_Re*.dat) is required.
"""

import argparse
import glob
import sys
from pathlib import Path

from checkout import REPO  # noqa: E402  (this folder: the checkout's sphsolver)
from sphsolver.numerics.options import shifting_form_of   # no Numba

COLOURS = {"recoupled": "tab:red", "standard": "tab:blue"}


def build_parser():
    p = argparse.ArgumentParser(prog="spheric6_report.py", description=__doc__.split("\n")[0],
                                formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("--inputs", nargs="*", type=Path, default=None,
                   help="run files (default: <output-dir>/spheric6_*.nc)")
    p.add_argument("--reference-dir", type=Path, default=None,
                   help="folder holding the benchmark's Force_Re050/100/150.dat (default: the copies shipped in sphsolver/data/spheric6)")
    p.add_argument("--output-dir", type=Path, default=REPO / "results" / "validation")
    return p


def load_runs(paths):
    import xarray as xr
    runs = []
    for path in paths:
        with xr.open_dataset(path) as ds:
            ds.load()
            runs.append((Path(path), ds))
    return runs


def run_label(ds):
    a = ds.attrs
    zeta = float(a.get("option_bulk_viscosity", 0.0))
    return (f"{a['scheme']}, {int(a['n_fluid'])} particles, c0 = {a['c0']:g}, "
            f"{_shifting_label(a)} shifting" + (f", zeta/rho0 = {zeta:g}" if zeta else "")
            + (f", acoustic damping {_acoustic(a):g}" if _acoustic(a) else "")
            + (f", beta_t = {float(a['option_beta_t']):g}"
               if float(a.get("option_beta_t", 0.25)) != 0.25 else "")
            + (", viscous wall pressure" if _viscous_wall_pressure(a) else "")
            + (f", {a['pressure_evaluation']} surface pressure"
               if a.get("pressure_evaluation", "shepard") != "shepard" else ""))


def _acoustic(attrs):
    """The damping ratio of the acoustic damper (0: off, and in files from before it)."""
    return float(attrs.get("option_acoustic_damping", 0.0))


def _viscous_wall_pressure(attrs):
    return str(attrs.get("option_viscous_wall_pressure", "False")).lower() in ("true", "1")


def _wall_pressure(attrs):
    """The wall-pressure condition and the force's surface pressure: 'eq. 37, shepard'
    (the default), 'viscous, ...' with SolverOptions.viscous_wall_pressure, '..., linear'
    for spheric6.py --pressure linear."""
    return (("viscous" if _viscous_wall_pressure(attrs) else "eq. 37") + ", "
            + str(attrs.get("pressure_evaluation", "shepard")))


def _short_status(status):
    """'complete', or 'diverged at t = ... s: <reason>' without the particle details."""
    import re
    m = re.search(r"t = ([0-9.eE+-]+) s: (.*?)(?: \(fluid particle.*)?$", str(status))
    if str(status).startswith("diverged") and m:
        return f"diverged at t = {float(m.group(1)):.2f} s: {m.group(2)}"
    return str(status)


def _shifting_label(attrs):
    """'paper', or 'fickian (A 2)' with the fickian form's coefficient."""
    form = shifting_form_of(attrs)
    if form == "fickian":
        a = attrs.get("option_fickian_a", attrs.get("fickian_a"))
        if a is not None:
            return f"fickian (A {float(a):g})"
    return form


def table_rows(runs, refs, s6):
    rows = []
    for path, ds in runs:
        a = ds.attrs
        row = dict(file=path.name, re=float(a["re"]), scheme=a["scheme"],
                   particles=int(a["n_fluid"]), dx=float(a["dx"]), c0=float(a["c0"]),
                   shifting=float(a.get("shifting", float("nan"))),
                   shifting_form=_shifting_label(a),
                   beta_t=float(a.get("option_beta_t", a.get("beta_t", float("nan")))),
                   watchdog=float(a.get("option_max_density_error", 0.05)),
                   bulk_viscosity=float(a.get("option_bulk_viscosity", 0.0)),
                   acoustic_damping=_acoustic(a),
                   acoustic_modes=int(a.get("option_acoustic_modes", 0)) if _acoustic(a) else 0,
                   wall_pressure=_wall_pressure(a),
                   wall_clearance=float(a.get("option_wall_clearance", 0.0)),
                   status=_short_status(a.get("status", "")),
                   t_final=float(ds["time"].values[-1]), steps=int(a["steps"]),
                   wall_time_s=float(a["wall_time_s"]))
        ref = refs[int(round(a["re"]))]
        try:
            row.update(s6.metrics(ds, ref))
        except ValueError:      # a run that stopped early: metrics over what it covers
            t_hi = row["t_final"]
            if t_hi > s6.WINDOW[0] + 0.3:
                win = (s6.WINDOW[0], t_hi)
                row.update(s6.metrics(ds, ref, win))
                row["status"] += f" (metrics over [1.5, {t_hi:.2f}])"
        if all(k in row for k in s6.noise_share_keys()):   # one cell "a / b / c / d"
            row["noise_shares"] = " / ".join(f"{row[k]:.2f}" for k in s6.noise_share_keys())
        rows.append(row)
    rows.sort(key=lambda r: (r["re"], r["scheme"], r["particles"], r["c0"], r["beta_t"],
                             r["bulk_viscosity"], r["acoustic_damping"], r["acoustic_modes"],
                             r["watchdog"], r["shifting_form"], r["wall_pressure"],
                             r["wall_clearance"]))
    return rows


COLUMNS = [("re", "Re", "{:g}"), ("scheme", "scheme", "{}"), ("particles", "particles", "{:d}"),
           ("c0", "c0", "{:g}"), ("beta_t", "beta_t", "{:g}"),
           ("bulk_viscosity", "zeta/rho0", "{:g}"),
           ("acoustic_damping", "acoustic damping", "{:g}"),
           ("acoustic_modes", "acoustic modes", "{:d}"),
           ("watchdog", "watchdog", "{:g}"),
           ("shifting_form", "shifting", "{}"), ("wall_pressure", "wall pressure", "{}"),
           ("wall_clearance", "wall clearance [dx]", "{:g}"),
           ("mad_percent", "MAD C_D [%]", "{:.1f}"),
           ("mad_raw_percent", "MAD vs raw ref [%]", "{:.1f}"),
           ("mad_lowpass_percent", "MAD of 0.5 s avg [%]", "{:.1f}"), ("noise", "noise", "{:.3f}"),
           ("noise_fast", "fast noise", "{:.3f}"),
           ("noise_box_mode_share", "noise share at c0 / 20 Hz", "{:.2f}"),
           ("noise_shares", "noise shares by band [Hz]", "{}"),   # spheric6.NOISE_BANDS
           ("mean_cd", "mean C_D", "{:.3f}"), ("mean_cd_reference", "ref mean", "{:.3f}"),
           ("mad_no_bulk_percent", "MAD without bulk stress [%]", "{:.1f}"),
           ("noise_no_bulk", "noise without bulk stress", "{:.3f}"),
           ("noise_fast_no_bulk", "fast noise without bulk stress", "{:.3f}"),
           ("mean_cd_no_bulk", "mean C_D without bulk stress", "{:.3f}"),
           ("mean_cd_pressure", "mean C_D,p", "{:.3f}"),
           ("mean_cd_pressure_reference", "ref C_D,p", "{:.3f}"),
           ("mean_cd_viscous", "mean C_D,v", "{:.3f}"),
           ("mean_cd_viscous_reference", "ref C_D,v", "{:.3f}"),
           ("wall_time_s", "wall time [s]", "{:.0f}"), ("steps", "steps", "{:d}"),
           ("status", "status", "{}")]


def write_tables(rows, refs, s6, out_dir):
    import csv
    keys = ["file", "re", "scheme", "particles", "dx", "c0", "beta_t", "bulk_viscosity",
            "acoustic_damping", "acoustic_modes", "shifting",
            "shifting_form", "wall_pressure", "wall_clearance",
            "watchdog", "mad_percent",
            "mad_raw_percent", "mad_lowpass_percent", "mad_pressure_percent", "noise", "noise_fast",
            "noise_box_mode_share", *s6.noise_share_keys(),
            "mean_cd", "mean_cd_reference",
            "mean_cd_pressure", "mean_cd_pressure_reference",
            "mean_cd_viscous", "mean_cd_viscous_reference", "mad_no_bulk_percent",
            "noise_no_bulk", "noise_fast_no_bulk", "mean_cd_no_bulk", "wall_time_s", "steps", "t_final",
            "status"]
    with open(out_dir / "spheric6_table.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k, "") for k in keys})
    lines = ["# SPHERIC test 6: drag coefficient against the benchmark reference", "",
             "Window t in [1.5, 8] s. MAD = mean |C_D - C_D,ref| / mean C_D,ref, the reference "
             "smoothed by a centred 0.1 s moving average (its wiggles are numerical); "
             "'vs raw ref' uses the raw records. noise = RMS of (C_D - its 0.5 s centred "
             "moving average) (issue 14's definition); fast noise: the same with a 0.1 s "
             "average (above about 10 Hz). watchdog: the run's bound on |rho/rho0 - 1|. 'MAD of 0.5 s avg': MAD of the 0.5 s moving average of C_D (bias and "
             "slow drift only). 'noise shares by band': the shares of the noise's power "
             "(Hann-windowed periodogram of the 0.01 s samples) in "
             + ", ".join(f"{a:g}-{b:g}" for a, b in zip(s6.NOISE_BANDS[:-1], s6.NOISE_BANDS[1:]))
             + f" and above {s6.NOISE_BANDS[-1]:g} Hz (at c0 = 40 the acoustic damper's "
             "cut-off is 10, 20 and 40 Hz with 5, 10 and 20 modes). "
             "Reference noise by the same measure: "
             + ", ".join(f"Re {re}: {s6.noise(r['t'], r['cd']):.3f} "
                         f"(fast {s6.noise(r['t'], r['cd'], width=s6.FAST_NOISE_WIDTH):.3f})"
                         for re, r in sorted(refs.items()))
             + ".", "",
             "| " + " | ".join(c[1] for c in COLUMNS) + " |",
             "|" + "|".join("---" for _ in COLUMNS) + "|"]
    for r in rows:
        cells = []
        for key, _, fmt in COLUMNS:
            v = r.get(key, "")
            try:
                cells.append(fmt.format(v) if v != "" else "")
            except (ValueError, TypeError):
                cells.append(str(v))
        lines.append("| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |")
    (out_dir / "spheric6_table.md").write_text("\n".join(lines) + "\n")


def plot_cd(runs, refs, s6, out_dir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    res = sorted(refs)
    fig, axes = plt.subplots(len(res), 1, figsize=(9, 2.8 * len(res)), sharex=True, squeeze=False)
    for ax, re in zip(axes[:, 0], res):
        ref = refs[re]
        ax.plot(ref["t"], ref["cd"], "k-", lw=1.2, label="reference (SPHERIC, FD)")
        for scheme in ("recoupled", "standard"):
            cand = [(p, d) for p, d in runs if int(round(d.attrs["re"])) == re
                    and d.attrs["scheme"] == scheme]
            if not cand:
                continue
            # the finest run that got furthest; among equals the shortest file name
            # (a folder's base run: its variants add a suffix)
            best = max(cand, key=lambda pd: (pd[1].attrs["n_fluid"],
                                             round(float(pd[1]["time"].values[-1]), 3),
                                             -len(pd[0].name), pd[0].name))
            d = best[1]
            ax.plot(d["time"], d["cd"], "-", color=COLOURS[scheme], lw=0.7,
                    label=run_label(d))
        ax.set_ylim(-1, 10)
        ax.set_ylabel("$C_D$")
        ax.set_title(f"Re = {re}", fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper right")
    axes[-1, 0].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(out_dir / "spheric6_cd.png", dpi=130)
    plt.close(fig)


def plot_resolution(runs, refs, s6, out_dir, re=150):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    cand = [(p, d) for p, d in runs if int(round(d.attrs["re"])) == re
            and d.attrs["scheme"] == "recoupled"]
    if not cand or re not in refs:
        return
    cand.sort(key=lambda pd: (pd[1].attrs["n_fluid"], pd[1].attrs["c0"]))
    fig, ax = plt.subplots(figsize=(9, 3.5))
    ref = refs[re]
    ax.plot(ref["t"], ref["cd"], "k-", lw=1.4, label="reference")
    for _, d in cand:
        t = d["time"].values
        ax.plot(t, s6.moving_average(t, d["cd"].values, s6.LOWPASS), lw=1.0,
                label=run_label(d))
    ax.set_ylim(-1, 10)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("$C_D$")
    ax.set_title(f"Re = {re}, recoupled: resolution and sound speed "
                 f"({s6.LOWPASS:g} s moving averages of C_D)", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out_dir / "spheric6_resolution.png", dpi=130)
    plt.close(fig)


def plot_velocity(runs, out_dir, re=150):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    panels = []
    for scheme in ("recoupled", "standard"):
        cand = [d for _, d in runs if int(round(d.attrs["re"])) == re
                and d.attrs["scheme"] == scheme and "snapshot_x" in d]
        if cand:
            panels.append(max(cand, key=lambda d: (d.attrs["n_fluid"], d["time"].values[-1])))
    if not panels:
        return
    fig, axes = plt.subplots(len(panels), 1, figsize=(9, 2.9 * len(panels)), squeeze=False)
    for ax, d in zip(axes[:, 0], panels):
        x, y = d["snapshot_x"].values, d["snapshot_y"].values
        sp = np.hypot(d["snapshot_u"].values, d["snapshot_v"].values)
        dx = float(d.attrs["dx"])
        sc = ax.scatter(x, y, c=sp, s=(72.0 * dx * 0.9 * 2.2) ** 2 / 4, marker="s",
                        cmap="jet", vmin=0.0, vmax=1.6, linewidths=0)
        cx = float(d["body_x"].values[-1])
        L = float(d.attrs["L"])
        ax.add_patch(plt.Rectangle((cx - L / 2, d.attrs["square_y0"]), L, L, color="0.3"))
        ax.set_xlim(0, d.attrs["box_x"])
        ax.set_ylim(0, d.attrs["box_y"])
        ax.set_aspect("equal")
        ax.set_title(f"|u| at t = {float(d['snapshot_time']):.2f} s, Re = {re}, {run_label(d)}",
                     fontsize=9)
        fig.colorbar(sc, ax=ax, label="|u| [m/s]", shrink=0.9)
    fig.tight_layout()
    fig.savefig(out_dir / "spheric6_velocity.png", dpi=130)
    plt.close(fig)


def main(argv=None):
    args = build_parser().parse_args(argv)
    from sphsolver.studies import spheric6 as s6
    if args.reference_dir is None:   # the copies shipped in the package
        args.reference_dir = s6.DEFAULT_REFERENCE
    if not args.reference_dir.is_dir():
        print(f"spheric6_report.py: error: reference folder {args.reference_dir} not found. "
              "The SPHERIC test 6 reference (Force_Re050/100/150.dat) is published with the "
              "SPHERIC validation tests (test 6); pass its folder with --reference-dir.",
              file=sys.stderr)
        return 2
    paths = args.inputs or sorted(Path(p) for p in glob.glob(str(args.output_dir / "spheric6_*.nc")))
    if not paths:
        print(f"spheric6_report.py: error: no run files (looked for "
              f"{args.output_dir}/spheric6_*.nc)", file=sys.stderr)
        return 2
    runs = load_runs(paths)
    refs = {}
    for _, d in runs:
        re = int(round(d.attrs["re"]))
        if re not in refs:
            refs[re] = s6.read_reference(args.reference_dir, re)
    args.output_dir.mkdir(parents=True, exist_ok=True)
    rows = table_rows(runs, refs, s6)
    write_tables(rows, refs, s6, args.output_dir)
    plot_cd(runs, refs, s6, args.output_dir)
    plot_resolution(runs, refs, s6, args.output_dir)
    plot_velocity(runs, args.output_dir)
    print((args.output_dir / "spheric6_table.md").read_text())
    return 0


if __name__ == "__main__":
    sys.exit(main())
