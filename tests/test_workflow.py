"""Tests of the Snakemake workflow, its configuration schema and its scripts.

The solver itself is needed only by `test_quick_pipeline` (the quick
configuration end to end) and `test_failed_case_log_ends_in_the_error`.
"""

import importlib.util
import math
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

ROOT = Path(__file__).resolve().parents[1]
SCRIPTS = ROOT / "workflow" / "scripts"
HAVE_SNAKEMAKE = importlib.util.find_spec("snakemake") is not None
needs_snakemake = pytest.mark.skipif(not HAVE_SNAKEMAKE, reason="snakemake not installed")


def _env():
    """Environment for subprocesses: this interpreter's bin directory first."""
    env = dict(os.environ)
    env["PATH"] = str(Path(sys.executable).parent) + os.pathsep + env.get("PATH", "")
    env.setdefault("MPLBACKEND", "Agg")
    return env


def snakemake(*args, timeout=300):
    return subprocess.run([sys.executable, "-m", "snakemake", *args], cwd=ROOT, env=_env(),
                          capture_output=True, text=True, timeout=timeout)


def dry_run(tmp_path, target, config_text):
    """`snakemake -n -p TARGET` with a config file holding config_text, results into a
    folder never written; returns the printed plan (asserting the dry run succeeded)."""
    cfg = tmp_path / f"{target}.yaml"
    cfg.write_text(config_text)
    r = snakemake("-n", "-p", target, "--configfile", str(cfg),
                  "--config", f"results_dir={tmp_path}/never-written")
    out = r.stdout + r.stderr
    assert r.returncode == 0, out
    return out


def load_script(name):
    """The script as a module, with its folder on sys.path as `python script.py` has it
    (its siblings: checkout, table)."""
    if str(SCRIPTS) not in sys.path:
        sys.path.insert(0, str(SCRIPTS))
    spec = importlib.util.spec_from_file_location(name, SCRIPTS / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


# --------------------------------------------------------------------------- workflow
@needs_snakemake
def test_snakemake_lint_is_clean():
    r = snakemake("--lint")
    out = r.stdout + r.stderr
    assert r.returncode == 0, out
    assert "Lints for" not in out, out


@needs_snakemake
@pytest.mark.parametrize("text, message", [
    # a misspelt top-level key (the schema)
    ("partcles: 800\n", "partcles"),
    # a value outside an axis' allowed values (the axes table)
    ("sweep: {geometry: [circular, square], re: [3.94]}\n",
     "sweep.geometry: 'square' is not allowed; allowed: circular, twin"),
    # a misspelt sweep axis
    ("sweep: {geometry: [circular], rotation: [co], re: [3.94], partcles: [800]}\n",
     "sweep.partcles: unknown axis; allowed: geometry, rotation, re, particles"),
    # a bad value in the second block of a list of blocks
    ("sweep: [{geometry: [twin], rotation: [co], re: [3.94]},\n"
     "        {geometry: [twin], rotation: [co], re: [-1]}]\n",
     "sweep[1].re: -1 is not allowed; allowed: a number > 0"),
], ids=["misspelt-key", "value-out-of-range", "misspelt-axis", "bad-value-in-a-block"])
def test_bad_config_is_rejected_naming_the_key(tmp_path, text, message):
    bad = tmp_path / "bad.yaml"
    bad.write_text(text)
    r = snakemake("-n", "--configfile", str(bad))
    out = r.stdout + r.stderr
    assert r.returncode != 0, out
    assert message in out, out


@needs_snakemake
def test_dry_run_plans_one_job_per_case(tmp_path):
    r = snakemake("-n", "-p", "--configfile", "config/quick.yaml",
                  "--config", f"results_dir={tmp_path}/never-written")
    out = r.stdout + r.stderr
    assert r.returncode == 0, out
    assert out.count("workflow/scripts/run_case.py") == 4, out  # 2 geometries x 2 rotations x 1 Re
    assert "--particles 800" in out and "--revolutions 0.5" in out


@needs_snakemake
def test_sweep_axes_enter_case_names_only_when_swept(tmp_path):
    cfg = tmp_path / "sweep.yaml"
    cfg.write_text("sweep:\n  geometry: [circular, twin]\n  rotation: [co, counter]\n"
                   "  re: [3.94]\n  particles: [3100, 6200]\n  scheme: [recoupled]\n")
    r = snakemake("-n", "-p", "--configfile", str(cfg), "--config", f"results_dir={tmp_path}/never-written")
    out = r.stdout + r.stderr
    assert r.returncode == 0, out
    assert "circular-co-re3.94-n3100.nc" in out and "twin-counter-re3.94-n6200.nc" in out
    assert "recoupled.nc" not in out


@needs_snakemake
def test_sweep_blocks_join_their_cases(tmp_path):
    """A list of blocks runs the union of their products; an axis that differs anywhere is named."""
    cfg = tmp_path / "blocks.yaml"
    cfg.write_text("sweep:\n"
                   "  - {geometry: [twin], rotation: [counter], re: [3.94], hub_separation: [1.0]}\n"
                   "  - {geometry: [twin], rotation: [co, counter], re: [2.5],"
                   " speed_ratio: [2.0], hub_separation: [1.25]}\n")
    r = snakemake("-n", "-p", "--configfile", str(cfg),
                  "--config", f"results_dir={tmp_path}/never-written")
    out = r.stdout + r.stderr
    assert r.returncode == 0, out
    cmds = [l for l in out.splitlines() if "workflow/scripts/run_case.py" in l]
    names = {c.split("--output ")[1].split()[0].rsplit("/", 1)[1] for c in cmds}
    assert names == {"twin-counter-re3.94-sr1-hs1.nc", "twin-co-re2.5-sr2-hs1.25.nc",
                     "twin-counter-re2.5-sr2-hs1.25.nc"}, out
    line = next(c for c in cmds if "twin-counter-re3.94-sr1-hs1.nc" in c)
    assert "--speed-ratio 1 " in line and "--hub-separation 1 " in line
    # the error-bar sweep of a blocked study: the particle code in its place
    r = snakemake("-n", "-p", "errorbars", "--configfile", str(cfg),
                  "--config", f"results_dir={tmp_path}/never-written", "error_bar_particles=1500")
    out = r.stdout + r.stderr
    assert r.returncode == 0, out
    assert "cases/twin-co-re2.5-n1500-sr2-hs1.25.nc" in out, out


@needs_snakemake
def test_factorial_limit_runs_fine_levels_with_defaults_only(tmp_path):
    out = dry_run(tmp_path, "front",
                  "sweep:\n  geometry: [circular]\n  rotation: [co]\n  re: [3.94]\n"
                  "  particles: [800, 1600]\n  scheme: [recoupled, standard]\n"
                  "  beta_t: [0.4, 0.25]\nfactorial_max_particles: 800\nkeep_diverged: true\n")
    names = {w for w in out.split() if w.startswith(f"{tmp_path}/never-written/cases/")}
    stems = {Path(n.rstrip(",")).name for n in names}
    # 2 x 2 at 800 particles, only the first values (recoupled, beta_t 0.4) at 1600
    assert stems == {f"circular-co-re3.94-n800-{s}-bt{b}.nc" for s in ("recoupled", "standard")
                     for b in ("0.25", "0.4")} | {"circular-co-re3.94-n1600-recoupled-bt0.4.nc"}
    assert out.count("--keep-diverged") == 5, out


@needs_snakemake
def test_spheric6_front_keeps_c0_on_the_fine_levels_and_the_physics(tmp_path):
    """spheric6_front: the factorial up to factorial_max_particles, above it the first
    scheme, beta_t and form at every c0; each run gets its c0 and the physics options
    (the validation set's unless the front names its own)."""
    out = dry_run(tmp_path, "spheric6_front",
                  "spheric6_front:\n  re: 100\n  resolutions: [1000, 2000]\n"
                  "  schemes: [recoupled, standard]\n  beta_ts: [0.25]\n  c0s: [20, 40]\n"
                  "  physics: {bulk_viscosity: 0.0}\n"
                  "  factorial_max_particles: 1000\n  t_end: 1.0\n")
    cmds = [l for l in out.splitlines() if "workflow/scripts/spheric6.py" in l]
    stems = {re.search(r"--output \S+/(spheric6_Re100_\S+)\.nc", c).group(1) for c in cmds}
    assert stems == ({f"spheric6_Re100_{s}_n1000_bt0.25_c{c}_fickian"
                      for s in ("recoupled", "standard") for c in (20, 40)}
                     | {f"spheric6_Re100_recoupled_n2000_bt0.25_c{c}_fickian" for c in (20, 40)})
    for c in cmds:
        c0 = re.search(r"_c(\d+)_fickian", c).group(1)
        assert f"--c0 {c0} " in c and "--option bulk_viscosity=0.0" in c, c
        assert "acoustic_damping" not in c and "--wall-clearance" not in c, c


@needs_snakemake
def test_errorbars_target_runs_the_sweep_at_the_coarse_resolution(tmp_path):
    r = snakemake("-n", "-p", "errorbars", "--config", f"results_dir={tmp_path}/never-written",
                  "error_bar_particles=1500")
    out = r.stdout + r.stderr
    assert r.returncode == 0, out
    for g in ("circular", "twin"):
        for rot in ("co", "counter"):
            for re_value in ("3.94", "5.91", "7.88"):
                assert f"cases/{g}-{rot}-re{re_value}-n1500.nc" in out, out
                assert f"cases/{g}-{rot}-re{re_value}.nc" in out
    assert out.count("--particles 1500") == 12 and out.count("--particles 6200") == 12
    # a diverged coarse run is a finding of the study (no bar), the sweep's runs must complete
    cmds = [l for l in out.splitlines() if "workflow/scripts/run_case.py" in l]
    assert len(cmds) == 24, out
    assert all(("--keep-diverged" in c) == ("--particles 1500" in c) for c in cmds), out


@needs_snakemake
def test_default_target_does_not_run_the_error_bar_sweep(tmp_path):
    r = snakemake("-n", "-p", "--config", f"results_dir={tmp_path}/never-written")
    out = r.stdout + r.stderr
    assert r.returncode == 0, out
    assert "-n3100.nc" not in out and out.count("workflow/scripts/run_case.py") == 12


DUMMY_AXIS = ("extra_axes:\n  - {name: dummy, option: --dummy, type: integer, minimum: 1, "
              "code: dm, in_name: swept, role: paired, help: a test axis}\n")


@needs_snakemake
def test_a_new_axis_needs_only_its_declaration(tmp_path):
    """An axis declared in the config alone enters the names, the commands and the pairing."""
    cfg = tmp_path / "dummy.yaml"
    cfg.write_text(DUMMY_AXIS + "sweep:\n  geometry: [circular, twin]\n  rotation: [co]\n"
                   "  re: [3.94]\n  dummy: [1, 2]\n")
    r = snakemake("-n", "-p", "--configfile", str(cfg), "--config",
                  f"results_dir={tmp_path}/never-written")
    out = r.stdout + r.stderr
    assert r.returncode == 0, out
    cmds = [l for l in out.splitlines() if "workflow/scripts/run_case.py" in l]
    assert len(cmds) == 4, out
    for g in ("circular", "twin"):
        for d in (1, 2):
            name = f"{g}-co-re3.94-dm{d}"
            line = next(c for c in cmds if f"/{name}.nc" in c)
            assert f" --dummy {d} " in line
    # the table pairs by every paired axis, the new one included
    table = next(l for l in out.splitlines() if "workflow/scripts/table.py" in l)
    assert ("--paired-axes re,particles,scheme,beta_t,shifting,shifting_form,fickian_a,sc,"
            "speed_ratio,hub_separation,blade_phases,outline,fillet,spin_up_revolutions,"
            "transport,viscous,dummy") in table

    cfg.write_text(DUMMY_AXIS + "sweep:\n  geometry: [circular]\n  rotation: [co]\n"
                   "  re: [3.94]\n  dummy: [0]\n")
    r = snakemake("-n", "--configfile", str(cfg))
    assert r.returncode != 0
    assert "sweep.dummy: 0 is not allowed; allowed: an integer >= 1" in r.stdout + r.stderr


def test_reference_pairing_follows_the_axes(tmp_path):
    """With the dummy axis the table pairs each case with its own reference;
    without it the two references are ambiguous and the table refuses, in one line."""
    files = []
    for g, r in (("circular", "co"), ("twin", "co")):
        for d in (1, 2):
            path = tmp_path / f"{g}-{r}-re3.94-dm{d}.nc"
            write_synthetic_case(path, g, r, 3.94)
            import xarray as xr
            with xr.open_dataset(path) as ds:
                ds = ds.load()
            ds.attrs["dummy"] = d
            ds["mixing_index"] = ds["mixing_index"] ** d   # a different D per dummy value
            ds.to_netcdf(path)
            files.append(path)
    keys = "re,particles,scheme,beta_t,shifting,sc"
    out = tmp_path / "out"
    r = run_script("table.py", "--cases", *files, "--table-csv", out / "t.csv",
                   "--table-md", out / "t.md", "--paired-axes", keys + ",dummy")
    assert r.returncode == 0, r.stderr
    t = pd.read_csv(out / "t.csv")
    assert set(t.dummy) == {1, 2}
    for row in t.itertuples():
        assert row.reference_case == f"circular-co-re3.94-dm{row.dummy}"
    r = run_script("table.py", "--cases", *files, "--table-csv", out / "u.csv",
                   "--table-md", out / "u.md", "--paired-axes", keys)
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in r.stderr
    assert "cannot identify the reference" in lines[0] and "dm1" in lines[0]
    assert not (out / "u.csv").exists()


# --------------------------------------------------------------------------- run_case.py
GOOD = ["--geometry", "twin", "--rotation", "co", "--re", "3.94"]


@pytest.mark.parametrize(
    "args, option",
    [
        (["--geometry", "twin", "--rotation", "co", "--re", "-1"], "--re"),
        (["--geometry", "square", "--rotation", "co", "--re", "3.94"], "--geometry"),
        (GOOD + ["--particles", "100"], "--particles"),
        (GOOD + ["--beta-t", "2.5"], "--beta-t"),
        (GOOD + ["--shifting", "-0.1"], "--shifting"),
        (GOOD + ["--revolutions", "2", "--snapshots", "0,1,4"], "--snapshots"),
        (GOOD + ["--scheme", "implicit"], "--scheme"),
        (GOOD + ["--shifting-form", "fick"], "--shifting-form"),
        (GOOD + ["--mach", "0"], "--mach"),
    ],
)
def test_run_case_rejects_bad_values(tmp_path, args, option):
    output = tmp_path / "out" / "case.nc"
    r = subprocess.run([sys.executable, str(SCRIPTS / "run_case.py"), *args, "--output", str(output)],
                       cwd=ROOT, env=_env(), capture_output=True, text=True, timeout=60)
    assert r.returncode == 2, r.stderr
    assert option in r.stderr and r.stderr.count("\n") == 1 and "Traceback" not in r.stderr
    assert "allowed" in r.stderr or "choose from" in r.stderr
    assert not output.exists() and not output.parent.exists()


def test_run_case_validation_function():
    from sphsolver import cli as rc
    args = rc.build_parser().parse_args(GOOD + ["--output", "x.nc"])
    assert rc.validate_args(args) == []
    assert args.particles == 6200 and args.revolutions == 15 and args.sc == 1000
    # (the defaults agree with the workflow's: tests/test_defaults.py)
    args.re, args.particles, args.output = -1.0, 10, Path("x.txt")
    errors = rc.validate_args(args)
    assert any("--re" in e for e in errors)
    assert any("--particles" in e and "200" in e for e in errors)
    assert any("--output" in e and ".nc" in e for e in errors)
    parsed = rc.parse_args(GOOD + ["--output", "x.nc", "--snapshots", "4,0,1,1"])
    assert parsed.snapshots == (0.0, 1.0, 4.0)
    assert rc.parse_args(GOOD + ["--output", "x.nc"]).snapshots == (0, 1, 2, 4, 8, 15)
    assert rc.parse_args(GOOD + ["--output", "x.nc", "--revolutions", "3"]).snapshots == (0, 1, 2, 3)


def test_run_case_help_documents_every_option():
    from sphsolver import cli as rc
    text = rc.build_parser().format_help()
    for option in ["--geometry", "--rotation", "--re", "--sc", "--particles", "--revolutions",
                   "--scheme", "--beta-t", "--shifting", "--scene", "--samples-per-revolution",
                   "--snapshots", "--checkpoint-minutes", "--resume", "--vtk",
                   "--transport", "--blade-phases", "--outline", "--fillet",
                   "--spin-up-revolutions", "--viscous", "--threads", "--output", "--debug",
                   "--keep-diverged"]:
        assert option in text
    for action in rc.build_parser()._actions:
        assert action.help, action.option_strings


# --------------------------------------------------------------------------- table.py, figures.py
GEOMETRIES = ("circular", "twin")
ROTATIONS = ("co", "counter")
RES = (3.94, 5.91, 7.88)


def decay_rate(geometry, rotation, re_value):
    """A distinct, known decay rate per case for the synthetic D(rev) = exp(-k rev)."""
    base = {("circular", "co"): 0.05, ("circular", "counter"): 0.08,
            ("twin", "counter"): 0.11, ("twin", "co"): 0.13}[(geometry, rotation)]
    return base * (1.0 + 0.1 * RES.index(re_value))


def synthetic_revolutions(revolutions, step=0.07):
    # 15 is not on this grid, so table.py must interpolate.
    rev = np.arange(0.0, revolutions, step)
    return np.append(rev, revolutions)


def write_synthetic_case(path, geometry, rotation, re_value, revolutions=15.0, wall=100.0,
                         power=None):
    """A case file with D = exp(-k rev); ``power`` [W/m]: a constant power, E = P t."""
    import xarray as xr

    rev = synthetic_revolutions(revolutions)
    omega = 2 * re_value * 1e-6 / 0.00035**2
    t = rev * 2 * np.pi / omega
    D = np.exp(-decay_rate(geometry, rotation, re_value) * rev)

    # Particles on a lattice in a disc, without a slot where a blade would be.
    g = np.linspace(-1, 1, 24)
    X, Y = np.meshgrid(g, g)
    keep = (X**2 + Y**2 < 1) & ~((np.abs(Y) < 0.1) & (np.abs(X + 0.4) < 0.35))
    x0, y0 = X[keep] * 4.2e-4, Y[keep] * 4.2e-4
    n = x0.size
    snaps = np.array([0.0, 1.0, 2.0, 4.0, 8.0, 15.0])
    snaps = snaps[snaps <= revolutions]
    S = snaps.size
    ang = np.array([0.3 * s for s in snaps])[:, None]
    sx = x0 * np.cos(ang) - y0 * np.sin(ang)
    sy = x0 * np.sin(ang) + y0 * np.cos(ang)
    half = (y0 > 0).astype(np.int8)
    C = np.clip(0.5 + (half - 0.5) * np.exp(-0.2 * snaps)[:, None], 0, 1)
    ds = xr.Dataset(
        {
            "mixing_index": ("time", D),
            "kinetic_energy": ("time", np.ones_like(D)),
            "max_density_error": ("time", np.full_like(D, 1e-3)),
            "total_concentration": ("time", np.full_like(D, 0.5 * n)),
            "dt": ("time", np.full_like(D, 1e-5)),
            "snapshot_x": (("snapshot", "particle"), sx),
            "snapshot_y": (("snapshot", "particle"), sy),
            "snapshot_u": (("snapshot", "particle"), -omega * sy),
            "snapshot_v": (("snapshot", "particle"), omega * sx),
            "snapshot_p": (("snapshot", "particle"), np.zeros((S, n))),
            "snapshot_C": (("snapshot", "particle"), C),
            # The initial half is constant: accept it with and without the snapshot dim.
            "initial_half": (("snapshot", "particle"), np.broadcast_to(half, (S, n)).copy())
            if geometry == "circular" else ("particle", half),
            **({"energy_input": ("time", power * t)} if power is not None else {}),
        },
        coords={"time": t, "revolution": ("time", rev), "snapshot_revolution": ("snapshot", snaps)},
        attrs=dict(geometry=geometry, rotation=rotation, re=re_value, sc=1000.0, particles=6200,
                   scheme="recoupled", beta_t=0.25, shifting=0.05, revolutions=revolutions,
                   omega=omega, L=0.00035, sphsolver_version="0.1.0", n_fluid_particles=n,
                   n_total_particles=n + 100, steps=1000, wall_time_s=wall),
    )
    ds.to_netcdf(path)
    return rev, D


def power_of(geometry, rotation, re_value):
    """A distinct constant power per case [W/m], for the energy columns."""
    return 1e-6 * (1 + GEOMETRIES.index(geometry) + 2 * ROTATIONS.index(rotation)) * re_value


def make_synthetic_study(tmp_path, short=None, with_power=False):
    """12 cases; `short` = (geometry, rotation, re, revolutions) for one shorter case."""
    cases_dir = tmp_path / "cases"
    cases_dir.mkdir()
    series, files = {}, []
    for g in GEOMETRIES:
        for r in ROTATIONS:
            for re_value in RES:
                revs = 15.0
                if short is not None and short[:3] == (g, r, re_value):
                    revs = short[3]
                name = f"{g}-{r}-re{re_value:g}"
                path = cases_dir / f"{name}.nc"
                series[name] = write_synthetic_case(
                    path, g, r, re_value, revolutions=revs, wall=10.0 * (len(files) + 1),
                    power=power_of(g, r, re_value) if with_power else None)
                files.append(path)
    return files, series


PAPER = {
    ("circular", "counter"): {7.88: 37.04, 5.91: 35.24, 3.94: 34.96},
    ("twin", "counter"): {7.88: 53.28, 5.91: 56.29, 3.94: 60.0},
    ("twin", "co"): {7.88: 65.18, 5.91: 62.3, 3.94: 65.63},
}


def run_script(name, *argv):
    return subprocess.run([sys.executable, str(SCRIPTS / name), *map(str, argv)], cwd=ROOT,
                          env=_env(), capture_output=True, text=True, timeout=600)


def run_table(tmp_path, files):
    out = tmp_path / "out"
    r = run_script("table.py", "--cases", *files, "--table-csv", out / "table.csv",
                   "--table-md", out / "table.md")
    assert r.returncode == 0, r.stdout + r.stderr
    return out, pd.read_csv(out / "table.csv", keep_default_na=True)


def test_table_eps_matches_formula(tmp_path):
    files, series = make_synthetic_study(tmp_path)
    out, table = run_table(tmp_path, files)

    expected_columns = {"case", "geometry", "rotation", "re", "at_revolution", "mixing_index",
                        "mixing_index_ref", "eps", "eps_percent", "eps_paper_percent",
                        "diff_percent", "wall_time_s", "note"}
    assert expected_columns <= set(table.columns)
    assert len(table) == 12

    def D15(name):
        rev, D = series[name]
        return float(np.interp(15.0, rev, D))

    for row in table.itertuples():
        name = f"{row.geometry}-{row.rotation}-re{row.re:g}"
        ref = f"circular-co-re{row.re:g}"
        d, d_ref = D15(name), D15(ref)
        eps = (d_ref - d) / d_ref
        assert row.at_revolution == 15.0
        assert abs(row.mixing_index - d) <= 1e-12
        assert abs(row.mixing_index_ref - d_ref) <= 1e-12
        assert abs(row.eps - eps) <= 1e-12
        # and the closed form of the synthetic series, D = exp(-k rev)
        k = decay_rate(row.geometry, row.rotation, row.re)
        assert abs(d - math.exp(-15 * k)) < 1e-3 * math.exp(-15 * k)
        assert abs(row.eps_percent - 100 * eps) <= 1e-10
        paper = PAPER.get((row.geometry, row.rotation), {}).get(round(row.re, 2))
        if paper is None:
            assert row.eps == 0.0 and math.isnan(row.eps_paper_percent)
        else:
            assert row.eps_paper_percent == paper
            assert abs(row.diff_percent - (100 * eps - paper)) <= 1e-10

    md = (out / "table.md").read_text()
    assert md.count("\n| ") == 1 + 12  # header + 12 rows
    assert "sphsolver" in md and f"{sum(10.0 * i for i in range(1, 13)):.1f} s" in md


def test_table_energy_and_design_columns_follow_their_formulas(tmp_path):
    """D = exp(-k rev) and E = P t: every energy, power and equal-power column in closed form."""
    files, _ = make_synthetic_study(tmp_path, with_power=True)
    out, table = run_table(tmp_path, files)
    k = {row.case: decay_rate(row.geometry, row.rotation, row.re) for row in table.itertuples()}
    d_star = max(math.exp(-15 * v) for v in k.values())        # the worst case's D at 15
    p_star = min(power_of(g, r, x) for g in GEOMETRIES for r in ROTATIONS for x in RES)
    for row in table.itertuples():
        omega = 2 * row.re * 1e-6 / 0.00035**2
        P = power_of(row.geometry, row.rotation, row.re)
        t_of = lambda rev: rev * 2 * np.pi / omega               # noqa: E731
        assert row.mean_power_W_per_m == pytest.approx(P, rel=1e-12)
        assert row.energy_J_per_m == pytest.approx(P * t_of(15), rel=1e-12)
        # linear interpolation of exp(-k rev) on a 0.07-revolution grid: < 1e-4 relative
        rev_star = -math.log(d_star) / k[row.case]
        assert row.target_D == pytest.approx(d_star, rel=1e-4)
        assert row.revolutions_to_target_D == pytest.approx(rev_star, rel=1e-4)
        assert row.time_to_target_D_s == pytest.approx(t_of(rev_star), rel=1e-4)
        assert row.energy_to_target_D_J_per_m == pytest.approx(P * t_of(rev_star), rel=1e-4)
        assert row.re_at_equal_power == pytest.approx(row.re * math.sqrt(p_star / P), rel=1e-12)
        assert row.time_to_target_D_at_equal_power_s == pytest.approx(
            t_of(rev_star) * math.sqrt(P / p_star), rel=1e-4)
        # against the circular-co reference at the same Re: D_ref(15) reached at
        # 15 k_ref / k revolutions; at equal energy the reference has turned
        # rev_e = 15 P / P_ref revolutions
        ref = f"circular-co-re{row.re:g}"
        P_ref = power_of("circular", "co", row.re)
        rev_same_d = 15 * k[ref] / k[row.case]
        assert row.energy_to_reference_D_J_per_m == pytest.approx(P * t_of(rev_same_d), rel=1e-4)
        rev_e = 15 * P / P_ref
        if rev_e <= 15:
            d_ref_e = math.exp(-k[ref] * rev_e)
            eps_e = (d_ref_e - math.exp(-15 * k[row.case])) / d_ref_e
            assert row.eps_equal_energy_percent == pytest.approx(100 * eps_e, rel=1e-3, abs=1e-3)
        else:       # the reference never put in that much energy
            assert math.isnan(row.eps_equal_energy_percent)
    md = (out / "table.md").read_text()
    assert f"common D* = {d_star:.4f}" in md and md.count("\n| twin-co-re7.88 |") == 2


def test_figures_writes_the_expected_pngs(tmp_path):
    files, _ = make_synthetic_study(tmp_path)
    out = tmp_path / "figures"
    r = run_script("figures.py", "--cases", *files, "--figures", out)
    assert r.returncode == 0, r.stdout + r.stderr
    assert f"wrote {2 + 2 * 12} figures" in r.stdout
    expected = {"mixing_index_vs_revolution.png", "fig10_twin_co.png"}
    expected |= {f"{kind}_{f.stem}.png" for kind in ("snapshots", "contours") for f in files}
    assert {p.name for p in out.iterdir()} == expected
    for name in expected:
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", name


def test_table_short_case_uses_last_revolution(tmp_path):
    files, series = make_synthetic_study(tmp_path, short=("twin", "counter", 5.91, 9.5))
    _, table = run_table(tmp_path, files)
    row = table[table.case == "twin-counter-re5.91"].iloc[0]
    assert row.at_revolution == 9.5
    assert "9.5" in row.note
    rev, D = series["twin-counter-re5.91"]
    rev_ref, D_ref = series["circular-co-re5.91"]
    d, d_ref = D[-1], float(np.interp(9.5, rev_ref, D_ref))
    assert abs(row.mixing_index - d) <= 1e-12
    assert abs(row.eps - (d_ref - d) / d_ref) <= 1e-12
    others = table[table.case != "twin-counter-re5.91"]
    assert (others.at_revolution == 15.0).all()


@pytest.mark.parametrize("script, outputs", [
    ("table.py", {"--table-csv": "t.csv", "--table-md": "t.md"}),
    ("figures.py", {"--figures": "figures"}),
], ids=["table", "figures"])
def test_table_and_figures_refuse_a_diverged_case(tmp_path, script, outputs):
    files, _ = make_synthetic_study(tmp_path)
    _set_attrs(files[3], status="diverged: simulation diverged at step 7, t = 0.1 s: ...")
    out = tmp_path / "out"
    r = run_script(script, "--cases", *files,
                   *[a for option, name in outputs.items() for a in (option, out / name)])
    assert r.returncode != 0
    assert "did not complete" in r.stderr and files[3].name in r.stderr
    assert not out.exists()


def _set_attrs(path, **attrs):
    import xarray as xr
    with xr.open_dataset(path) as ds:
        ds = ds.load()
    ds.attrs.update(attrs)
    ds.to_netcdf(path)


def test_errorbars_script_bar_follows_the_formula(tmp_path):
    (tmp_path / "fine").mkdir()
    fine, series = make_synthetic_study(tmp_path / "fine")
    coarse_dir = tmp_path / "coarse" / "cases"
    coarse_dir.mkdir(parents=True)
    coarse, cseries = [], {}
    for g in GEOMETRIES:
        for r in ROTATIONS:
            for re_value in RES:
                path = coarse_dir / f"{g}-{r}-re{re_value:g}-n3100.nc"
                rev = synthetic_revolutions(15.0)
                cseries[path.stem] = write_synthetic_case(path, g, r, re_value)
                k = 1.1 if (g, r) != ("circular", "co") else 1.0   # coarse: a known change
                import xarray as xr
                with xr.open_dataset(path) as ds:
                    ds = ds.load()
                ds["mixing_index"] = ("time", np.exp(-k * decay_rate(g, r, re_value) * rev))
                ds.attrs.update(particles=3100, n_fluid_particles=3100)
                ds.to_netcdf(path)
                coarse.append(path)
    for f in fine:
        _set_attrs(f, n_fluid_particles=6200)
    # a coarse run the watchdog stopped (kept by --keep-diverged): no bar, a note
    _set_attrs(coarse_dir / "twin-counter-re7.88-n3100.nc",
               status="diverged: simulation diverged at step 617, t = 0.0132 s: density error "
                      "|rho/rho0 - 1| = 0.112 above 0.1 (fluid particle 777 at x = 0, y = 0)")
    es = load_script("errorbars")
    out = tmp_path / "eb"
    es.main(["--fine", *map(str, fine), "--coarse", *map(str, coarse), "--out-md",
             str(out) + ".md", "--out-csv", str(out) + ".csv"])
    df = pd.read_csv(str(out) + ".csv")
    assert len(df) == 12
    factor = 1.0 / (math.sqrt(2.0) - 1.0)
    for row in df.itertuples():
        g, rot, _ = row.case.split("-")
        if row.case == "twin-counter-re7.88":
            assert np.isnan(row.eps_bar_percent) and "step 617" in row.note
            assert "fluid particle" not in row.note
            continue
        kf, kr = decay_rate(g, rot, row.re), decay_rate("circular", "co", row.re)
        e_f = 100 * (1 - math.exp(-15 * kf) / math.exp(-15 * kr))
        kc = kf * (1.1 if (g, rot) != ("circular", "co") else 1.0)
        e_c = 100 * (1 - math.exp(-15 * kc) / math.exp(-15 * kr))
        assert abs(row.eps_percent - e_f) < 0.05 * abs(e_f) + 1e-9
        assert abs(row.eps_bar_percent - abs(e_f - e_c) * factor) < 0.05 * abs(e_f - e_c) * factor + 1e-9
    md = open(str(out) + ".md").read()
    assert "0 (reference)" in md and "no bar: coarse run diverged" in md


def test_front_script_measures_error_and_pareto_set(tmp_path):
    rows = [(800, "recoupled", 0.4, 0.30, 10.0), (800, "recoupled", 0.25, 0.29, 16.0),
            (1600, "recoupled", 0.4, 0.26, 40.0), (3200, "recoupled", 0.4, 0.25, 160.0),
            (800, "standard", 0.4, None, 5.0)]
    files = []
    for n, scheme, bt, d15, wall in rows:
        path = tmp_path / f"c-n{n}-{scheme}-bt{bt}.nc"
        write_synthetic_case(path, "circular", "co", 3.94, wall=wall)
        import xarray as xr
        with xr.open_dataset(path) as ds:
            ds = ds.load()
        rev = ds["revolution"].values
        ds["mixing_index"] = ("time", np.full(rev.size, d15 if d15 else 0.5))
        ds.attrs.update(n_fluid_particles=n, scheme=scheme, beta_t=bt)
        if d15 is None:
            ds.attrs["status"] = ("diverged: simulation diverged at step 9, t = 0.25 s: density "
                                  "error |rho/rho0 - 1| = 0.2 above 0.1 (fluid particle 3 at ...)")
        ds.to_netcdf(path)
        files.append(path)
    fr = load_script("front")
    out = tmp_path / "front"
    fr.main(["mixer", "--cases", *map(str, files), "--revolution", "15", "--out-md",
             f"{out}.md", "--out-csv", f"{out}.csv", "--out-png", f"{out}.png"])
    df = pd.read_csv(f"{out}.csv").set_index("case")
    ref = 0.25
    for n, scheme, bt, d15, _ in rows:
        r = df.loc[f"c-n{n}-{scheme}-bt{bt}"]
        if d15 is None:
            assert np.isnan(r.error) and not r.pareto and r.status.startswith("diverged at t = 0.25")
        else:
            assert abs(r.error - 100 * abs(d15 / ref - 1)) < 1e-9
    # (800, 0.25) is beaten by (800, 0.4)? no: more accurate but slower -> on the front
    assert set(df.index[df.pareto]) == {"c-n800-recoupled-bt0.4", "c-n800-recoupled-bt0.25",
                                        "c-n1600-recoupled-bt0.4", "c-n3200-recoupled-bt0.4"}
    md = open(f"{out}.md").read()
    assert "\\|rho/rho0 - 1\\|" in md  # pipes escaped inside the table cell
    # ladder 0.30, 0.26, 0.25 at 800, 1600, 3200: dD = -0.04, -0.01, ratio of dx sqrt(2)
    p = math.log(4.0) / math.log(math.sqrt(2.0))
    d_inf = 0.25 - 0.01 / (math.sqrt(2.0) ** p - 1.0)
    assert f"observed order {p:.2f}" in md and f"D_inf = {d_inf:.4f}" in md
    assert (tmp_path / "front.png").stat().st_size > 1000


# --------------------------------------------------------------------------- pipeline
@pytest.mark.slow
@needs_snakemake
def test_quick_pipeline(tmp_path):
    results, logs = tmp_path / "results", tmp_path / "logs"
    r = snakemake("--cores", "2", "--configfile", "config/quick.yaml",
                  "--config", f"results_dir={results}", f"logs_dir={logs}", timeout=900)
    assert r.returncode == 0, r.stdout[-4000:] + r.stderr[-4000:]

    cases = sorted((results / "cases").glob("*.nc"))
    assert [p.stem for p in cases] == ["circular-co-re7.88", "circular-counter-re7.88",
                                      "twin-co-re7.88", "twin-counter-re7.88"]
    import xarray as xr

    for path in cases:
        with xr.open_dataset(path) as ds:
            D = ds["mixing_index"].values
            rev = ds["revolution"].values
            # Two equal halves with C = 1 and 0 start at D = 1 (eq. 43); stirring
            # and diffusion can only lower it.
            assert abs(D[0] - 1.0) < 0.05
            assert np.all(np.isfinite(D)) and D[-1] <= D[0] + 1e-9
            assert abs(rev[-1] - 0.5) < 1e-6
            assert list(ds["snapshot_revolution"].values) == [0.0, 0.25, 0.5]
    table = pd.read_csv(results / "table.csv")
    assert len(table) == 4 and (table.at_revolution == 0.5).all()
    ref = table[(table.geometry == "circular") & (table.rotation == "co")]
    assert (ref.eps == 0).all()
    assert (results / "table.md").is_file()
    assert len(list((results / "figures").glob("*.png"))) == 3 + 2 * 4   # D(rev), fig10, D(E)
    assert len(list((results / "benchmarks" / "cases").glob("*.tsv"))) == 4
    assert len(list((logs / "cases").glob("*.log"))) == 4


@needs_snakemake
def test_failed_case_log_ends_in_the_error(tmp_path):
    """A case the watchdog stops fails its job, and its log ends in the one-line diagnosis."""
    results, logs = tmp_path / "results", tmp_path / "logs"
    target = results / "cases" / "circular-co-re3.94.nc"
    cfg = tmp_path / "unstable.yaml"
    cfg.write_text(f"results_dir: {results}\nlogs_dir: {logs}\n"
                   "sweep: {geometry: [circular], rotation: [co], re: [3.94], beta_t: [1.5],"
                   " particles: [800]}\n"
                   "revolutions: 0.1\nsnapshot_revolutions: [0]\ncheckpoint_minutes: 0\n")
    r = snakemake(str(target), "--cores", "1", "--configfile", str(cfg), timeout=600)
    assert r.returncode != 0
    log = logs / "cases" / "circular-co-re3.94.log"
    assert str(log) in r.stdout + r.stderr     # snakemake points the user to the log
    last = log.read_text().strip().splitlines()[-1]
    assert last.startswith("run_case.py: stopped by the watchdog: simulation diverged at step")
    assert "circular-co-re3.94.partial.nc" in last
    assert not target.exists() and (results / "cases" / "circular-co-re3.94.partial.nc").exists()


@needs_snakemake
def test_speed_ratio_study_plans_six_signed_ratios(tmp_path):
    """config/speed_ratio.yaml: co/counter x |omega2/omega1| 0.5, 1, 2, hubs 1.25 L apart."""
    r = snakemake("-n", "-p", "--configfile", "config/speed_ratio.yaml",
                  "--config", f"results_dir={tmp_path}/never-written")
    out = r.stdout + r.stderr
    assert r.returncode == 0, out
    cmds = [l for l in out.splitlines() if "workflow/scripts/run_case.py" in l]
    assert len(cmds) == 6, out
    for rot in ("co", "counter"):
        for sr in ("0.5", "1", "2"):
            line = next(c for c in cmds if f"/twin-{rot}-re3.94-sr{sr}.nc" in c)
            assert f"--speed-ratio {sr} " in line and "--hub-separation 1.25 " in line


# --------------------------------------------------------------------------- numerics
def _numerics_row(geometry, rotation, D, **changes):
    row = dict(geometry=geometry, rotation=rotation, re=3.94, particles=3100, beta_t=0.4,
               density_variation=0.01, mach=math.nan, shifting=0.05, shifting_form="paper",
               scheme="recoupled", fickian_a=2.0, viscous="explicit", speed_ratio=1.0,
               c0_criterion="lubrication", mach_run=0.04, n_fluid=3100, D=D,
               max_density_error=0.01, steps=1, wall_time_s=1.0, file="x.nc")
    row.update(changes)
    row["case"] = f"{geometry}-{rotation}-re3.94"
    return row


def test_numerics_labels_each_change_and_measures_it_against_the_defaults():
    """eps (eq. 44) within each set; d eps and d D against the default set's same case."""
    numerics = load_script("numerics")
    rows = [_numerics_row("circular", "co", 0.2), _numerics_row("twin", "co", 0.1),
            _numerics_row("circular", "co", 0.25, beta_t=0.2),
            _numerics_row("twin", "co", 0.1, beta_t=0.2),
            _numerics_row("circular", "co", 0.2, density_variation=math.nan, mach=0.1),
            _numerics_row("twin", "co", 0.104, density_variation=math.nan, mach=0.1)]
    df = numerics.build(rows, 3100).set_index(["case", "parameter"])
    assert df.loc[("twin-co-re3.94", "default"), "eps_percent"] == pytest.approx(50.0)
    bt = df.loc[("twin-co-re3.94", "beta_t")]
    assert bt["value"] == 0.2 and bt["eps_percent"] == pytest.approx(60.0)
    assert bt["eps_change_points"] == pytest.approx(10.0) and not bt["converged"]
    ma = df.loc[("twin-co-re3.94", "mach")]
    assert ma["D_change_percent"] == pytest.approx(4.0) and not ma["converged"]
    assert ma["eps_change_points"] == pytest.approx(-2.0)
    # two parameters changed at once: refused
    with pytest.raises(SystemExit, match="one parameter at a time"):
        numerics.build(rows + [_numerics_row("circular", "co", 0.2, beta_t=0.2, particles=1500)],
                       3100)


def test_findings_reads_the_papers_five_claims_off_the_curves():
    findings = load_script("findings")
    R = findings.REVS
    cur = {}
    for re, t_rev, lead in ((3.94, 0.1, 0.01), (7.88, 0.05, 0.001)):
        cur[("circular", "co", re)] = (0.9 - 0.04 * R, t_rev)
        cur[("circular", "counter", re)] = (0.9 - 0.05 * R, t_rev)
        # counter ahead early, co ahead from revolution 8 on
        cur[("twin", "counter", re)] = (0.9 - 0.05 * R, t_rev)
        cur[("twin", "co", re)] = (0.9 - 0.05 * R - lead * (R - 8.0), t_rev)
    lines, verdicts = findings.check(cur)
    # 3: at Re 7.88 twin co is best but only 52 % better (eps 73 % at Re 3.94);
    # 5: the twin co curves of the two Re differ by up to 57 % of their mean
    assert verdicts == {1: True, 2: True, 3: False, 4: True, 5: False}
    assert "twin co 57 %" in lines[4] and "circular co 0 %" in lines[4]
    assert "twin co eps = 73.3 %" in lines[2] and "twin co eps = 52.3 %" in lines[2]
    assert "co ahead from revolution 8.25 on" in lines[3]


@pytest.mark.parametrize("name", ["sensitivity.yaml", "convergence_numerics.yaml",
                                  "low_re.yaml"])
def test_every_case_of_the_study_configs_builds(name):
    """Each case's scene passes the geometry checks (no blades that collide, no gap under
    2 dx) at the config's resolution."""
    import yaml
    from sphsolver.studies import sweep
    from sphsolver.studies.mixer import DEFAULTS, case_scene
    cfg = yaml.safe_load((ROOT / "config" / name).read_text())
    axes = sweep.load_axes(cfg.get("extra_axes", []))
    cases = sweep.build_cases(sweep.sweep_values(cfg["sweep"], axes, DEFAULTS), axes)
    shape = ("geometry", "rotation", "re", "sc", "particles", "speed_ratio", "hub_separation",
             "blade_phases", "outline", "fillet", "spin_up_revolutions", "density_variation")
    for case in cases.values():
        sc = case_scene(**{k: v for k, v in case.items() if k in shape})
        assert sc.n_fluid > 0.9 * case["particles"]


def test_low_re_script_reports_cost_ratios_and_pe(tmp_path):
    """Each run's steps and wall time per revolution over its geometry's Re 3.94 case's,
    Pe = Re Sc, and D read off the curve at revolution 1."""
    files = []
    for g, re_value, sc, wall, steps in [("circular", 3.94, 1000.0, 10.0, 1000),
                                         ("circular", 0.1, 1000.0, 70.0, 4000),
                                         ("circular", 0.1, 39400.0, 50.0, 4000),
                                         ("twin", 3.94, 1000.0, 20.0, 1200)]:
        path = tmp_path / f"{g}-co-re{re_value:g}-sc{sc:g}.nc"
        write_synthetic_case(path, g, "co", 3.94, revolutions=5.0, wall=wall)
        _set_attrs(path, re=re_value, sc=sc, steps=steps, mach=0.01, c0_criterion="lubrication",
                   viscous="auto")
        files.append(path)
    out = tmp_path / "out"
    r = run_script("low_re.py", "--cases", *files, "--out-csv", out / "low_re.csv",
                   "--out-md", out / "low_re.md", "--out-png", out / "low_re.png")
    assert r.returncode == 0, r.stdout + r.stderr
    df = pd.read_csv(out / "low_re.csv").set_index("case")
    row = df.loc["circular-co-re0.1-sc1000"]
    assert row["cost_ratio"] == pytest.approx((70.0 / 5) / (10.0 / 5), rel=1e-12)
    assert row["steps_ratio"] == pytest.approx(4.0, rel=1e-12)
    assert df.loc["circular-co-re0.1-sc39400", "pe"] == pytest.approx(3940.0, rel=1e-12)
    assert df.loc["twin-co-re3.94-sc1000", "cost_ratio"] == 1.0
    # the synthetic curve depends on geometry only (its Re argument is fixed at 3.94)
    rev, D = write_synthetic_case(tmp_path / "c.nc", "circular", "co", 3.94, revolutions=5.0)
    assert row["D_rev1"] == pytest.approx(np.interp(1.0, rev, D), rel=1e-12)
    assert (out / "low_re.png").stat().st_size > 0


def test_spheric6_script_defaults_are_the_study_defaults():
    """spheric6.py with no options runs the study's settings (its flags' defaults are
    SOLVER's, or None: the study's)."""
    from sphsolver.studies import spheric6 as s6
    args = load_script("spheric6").build_parser().parse_args(["--output", "x.nc"])
    for key in ("c0", "beta_t", "shifting", "max_density_error"):
        assert getattr(args, key) == s6.SOLVER[key], key
    for key in ("particles", "wall_clearance", "shifting_form", "fickian_a"):
        assert getattr(args, key) is None, key
    assert args.option == []


def test_spheric6_front_measures_against_a_second_solution(tmp_path):
    """front.py spheric6 --second-solution: a run equal to 1.1 x a second solution has an
    MAD of exactly 10 % against it; the reference sampled as a run is within the
    reference's smoothing of it."""
    import xarray as xr
    from sphsolver.studies import spheric6 as s6
    ref = s6.read_reference(None, 100)
    t = np.arange(0.0, 8.0 + 1e-9, 0.01)
    cd = {k: np.interp(t, ref["t"], ref[k]) for k in ("cd", "cd_pressure", "cd_viscous")}
    run = tmp_path / "spheric6_Re100_recoupled_n1000_bt0.25_c20_fickian.nc"
    xr.Dataset({k: ("time", v) for k, v in cd.items()}, coords={"time": t}, attrs=dict(
        reynolds_number=100.0, n_fluid=1000, scheme="recoupled", beta_t=0.25, c0=20.0,
        box_x=10.0, shifting_form="fickian", steps=10, wall_time_s=1.0,
        status="complete")).to_netcdf(run)
    second = tmp_path / "fd.nc"
    xr.Dataset({"cd": ("time", cd["cd"] / 1.1)}, coords={"time": t}).to_netcdf(second)
    out = tmp_path / "front"
    load_script("front").main(["spheric6", "--cases", str(run), "--second-solution", str(second),
                               "--out-md", f"{out}.md", "--out-csv", f"{out}.csv",
                               "--out-png", f"{out}.png"])
    r = pd.read_csv(f"{out}.csv").iloc[0]
    assert r.mad_second == pytest.approx(10.0, rel=1e-3)
    assert r.c0 == 20.0 and r.error < 2.0        # the run is the reference, sampled at 0.01 s
    assert "MAD vs second solution [%]" in open(f"{out}.md").read()
