#!/usr/bin/env python
"""Does the mixer need a solver option? Its mixing index with and without it (issue 14).

    python workflow/scripts/mixer_option.py --option acoustic_damping \\
        --runs mix_n800_xi0.nc mix_n800_xi0.5.nc ... --out-dir results/mixer_acoustic

Runs (run_case.py files) that differ only in the option and the particle
count: per particle count, the run whose option is at its SolverOptions
default is the baseline, and each row gives D at revolutions 1, 2 and 5
(the mixing index, eq. 42, interpolated on the samples), the change of the
last in % of the baseline's, the largest density error, steps and wall time.
Writes option.csv and option.md into --out-dir.
"""

import argparse
import dataclasses
import sys
from pathlib import Path

import checkout  # noqa: E402,F401  (this folder: the checkout's sphsolver)

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import xarray as xr  # noqa: E402

REVOLUTIONS = (1.0, 2.0, 5.0)


def rows(paths, option):
    from sphsolver.numerics.simulation import SolverOptions
    fields = {f.name: f.default for f in dataclasses.fields(SolverOptions)}
    if option not in fields:
        raise SystemExit(f"mixer_option.py: --option {option!r} is not a SolverOptions field; "
                         f"allowed: {', '.join(sorted(fields))}")
    out = []
    for p in paths:
        with xr.open_dataset(p) as ds:
            a = ds.attrs
            rev = ds["revolution"].values
            D = ds["mixing_index"].values
            if rev[-1] < REVOLUTIONS[-1] - 1e-9:
                raise SystemExit(f"mixer_option.py: {p} ends at revolution {rev[-1]:.2f}, "
                                 f"before {REVOLUTIONS[-1]:g}")
            row = dict(run=Path(p).stem, n_fluid=int(a["n_fluid_particles"]),
                       **{option: a[f"option_{option}"]},
                       **{f"D_rev{r:g}": float(np.interp(r, rev, D)) for r in REVOLUTIONS},
                       max_density_error=float(np.max(ds["max_density_error"].values)),
                       steps=int(a["steps"]), wall_time_s=float(a["wall_time_s"]),
                       version=a["sphsolver_version"])
        row["baseline"] = bool(row[option] == fields[option])
        out.append(row)
    df = pd.DataFrame(out).sort_values(["n_fluid", option])
    last = f"D_rev{REVOLUTIONS[-1]:g}"
    for n, g in df.groupby("n_fluid"):
        base = g[g["baseline"]]
        if base.empty:
            raise SystemExit(f"mixer_option.py: no run at {n} fluid particles with {option} = "
                             f"{fields[option]!r} (the default) to compare against")
        df.loc[g.index, f"{last}_change_percent"] = 100.0 * (g[last] / base[last].iloc[0] - 1.0)
    return df


def main(argv=None):
    ap = argparse.ArgumentParser(prog="mixer_option.py", description=__doc__.splitlines()[0])
    ap.add_argument("--option", required=True, help="the SolverOptions field the runs differ in")
    ap.add_argument("--runs", nargs="+", required=True)
    ap.add_argument("--out-dir", type=Path, required=True)
    a = ap.parse_args(argv)
    df = rows(a.runs, a.option)
    a.out_dir.mkdir(parents=True, exist_ok=True)
    df.to_csv(a.out_dir / "option.csv", index=False)
    md = df.to_markdown(index=False, floatfmt=".4g")
    (a.out_dir / "option.md").write_text(
        f"# The mixer with and without {a.option}\n\n{md}\n\nsphsolver {df['version'].iloc[0]}\n")
    print(md)


if __name__ == "__main__":
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    main()
