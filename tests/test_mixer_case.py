"""The per-case mixer run (issue 5): output format, conservation, resume, bad input."""

import os
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

from sphsolver.scenes.mixer import build_mixer
from sphsolver.studies import mixer as mixer_case

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
COARSE = dict(particles=800, revolutions=0.2, samples_per_revolution=20,
              snapshots=(0, 0.1, 0.2), checkpoint_minutes=0)


@pytest.fixture(scope="module")
def coarse_case(tmp_path_factory):
    out = tmp_path_factory.mktemp("case") / "circular-co.nc"
    mixer_case.run_case("circular", "co", 7.88, str(out), transport="conservative", **COARSE)
    return xr.open_dataset(out)


def test_output_format(coarse_case):
    ds = coarse_case
    assert ds["time"].attrs["units"] == "s"
    assert ds.sizes["time"] == 5  # 0.2 revolution at 20 samples per revolution, plus t = 0
    for v in ("mixing_index", "kinetic_energy", "max_density_error", "total_concentration", "dt"):
        assert ds[v].dims == ("time",) and "units" in ds[v].attrs and "long_name" in ds[v].attrs
    assert np.allclose(ds["revolution"].values, np.linspace(0, 0.2, 5), atol=1e-12)
    assert ds["snapshot_x"].shape == (3, ds.attrs["n_fluid_particles"])
    for k in ("sphsolver_version", "n_fluid_particles", "n_total_particles", "steps",
              "wall_time_s", "re", "scheme", "beta_t", "Conventions"):
        assert k in ds.attrs
    assert ds.attrs["status"] == "complete"


def test_mixing_index_starts_at_one(coarse_case):
    assert abs(float(coarse_case["mixing_index"][0]) - 1.0) < 1e-12


def test_particles_stay_in_chamber(coarse_case):
    """Every snapshot particle lies inside the chamber of radius 1.2 L."""
    L = coarse_case.attrs["L"] if "L" in coarse_case.attrs else coarse_case.attrs["scene_L"]
    r = np.hypot(coarse_case["snapshot_x"].values, coarse_case["snapshot_y"].values)
    assert np.all(r < 1.2 * L)


def test_conservative_diffusion_conserves_concentration(coarse_case):
    """Pairwise antisymmetric diffusion without Taylor correction of C: total C to 1e-10."""
    tc = coarse_case["total_concentration"].values
    assert np.max(np.abs(tc / tc[0] - 1.0)) < 1e-10
    assert coarse_case.attrs["total_concentration_drift"] < 1e-10


def test_resume_equals_uninterrupted(tmp_path, monkeypatch):
    kw = dict(COARSE, revolutions=0.1, checkpoint_minutes=1e-9)
    ref = tmp_path / "ref.nc"
    mixer_case.run_case("twin", "counter", 3.94, str(ref), **kw)
    out = tmp_path / "resumed.nc"
    real = mixer_case._sample
    calls = {"n": 0}

    def interrupted(*a, **k):
        calls["n"] += 1
        if calls["n"] == 2:  # killed after the first sample's checkpoint
            raise KeyboardInterrupt
        return real(*a, **k)

    monkeypatch.setattr(mixer_case, "_sample", interrupted)
    with pytest.raises(KeyboardInterrupt):
        mixer_case.run_case("twin", "counter", 3.94, str(out), **kw)
    assert not out.exists() and os.path.exists(str(out) + ".ckpt.npz")
    monkeypatch.setattr(mixer_case, "_sample", real)
    mixer_case.run_case("twin", "counter", 3.94, str(out), resume=True, **kw)
    a, b = xr.open_dataset(ref), xr.open_dataset(out)
    for v in ("mixing_index", "kinetic_energy", "max_density_error", "snapshot_x", "snapshot_C"):
        np.testing.assert_array_equal(a[v].values, b[v].values)
    assert a.attrs["steps"] == b.attrs["steps"]


def test_resume_refuses_other_parameters(tmp_path, monkeypatch):
    out = tmp_path / "case.nc"
    kw = dict(COARSE, revolutions=0.1, checkpoint_minutes=1e-9)
    real = mixer_case._sample
    calls = {"n": 0}

    def interrupted(*a, **k):
        calls["n"] += 1
        if calls["n"] == 2:
            raise KeyboardInterrupt
        return real(*a, **k)

    monkeypatch.setattr(mixer_case, "_sample", interrupted)
    with pytest.raises(KeyboardInterrupt):
        mixer_case.run_case("circular", "co", 7.88, str(out), **kw)
    monkeypatch.setattr(mixer_case, "_sample", real)
    with pytest.raises(ValueError, match="resume"):
        mixer_case.run_case("circular", "co", 7.88, str(out), resume=True,
                            **dict(kw, beta_t=0.2))


def test_vtk_snapshots(tmp_path):
    vtk = tmp_path / "vtk"
    mixer_case.run_case("circular", "counter", 7.88, str(tmp_path / "c.nc"), vtk=str(vtk),
                        **dict(COARSE, revolutions=0.05, snapshots=(0, 0.05)))
    files = sorted(p.name for p in vtk.iterdir())
    assert files == ["snapshot_rev0.05.vtu", "snapshot_rev0.vtu"]
    assert (vtk / "snapshot_rev0.vtu").stat().st_size > 1000


def test_divergence_keeps_partial_result(tmp_path):
    """A run the watchdog stops writes <stem>.partial.nc with its diagnosis, never the output."""
    from sphsolver.numerics.simulation import SimulationDiverged
    out = tmp_path / "bad.nc"
    with pytest.raises(SimulationDiverged):
        mixer_case.run_case("circular", "co", 7.88, str(out), beta_t=3.0,
                            **dict(COARSE, revolutions=0.05))
    assert not out.exists()
    part = xr.open_dataset(tmp_path / "bad.partial.nc")
    assert part.attrs["status"].startswith("diverged")
    assert part.sizes["time"] >= 1


def test_keep_diverged_writes_the_output_with_its_diagnosis(tmp_path):
    """For studies in which a diverged run is a result (the front): the output
    file itself, status 'diverged: ...', no exception, no .partial.nc."""
    out = tmp_path / "bad.nc"
    ds = mixer_case.run_case("circular", "co", 7.88, str(out), beta_t=3.0, keep_diverged=True,
                             **dict(COARSE, revolutions=0.05))
    assert ds.attrs["status"].startswith("diverged")
    assert not (tmp_path / "bad.partial.nc").exists()
    with xr.open_dataset(out) as f:
        assert f.attrs["status"] == ds.attrs["status"]
        assert f.sizes["time"] >= 1 and np.all(np.isfinite(f["mixing_index"].values))


@pytest.mark.parametrize("args, key", [
    (["--geometry", "square"], "--geometry"),
    (["--re", "-1"], "--re"),
    (["--particles", "10"], "--particles"),
    (["--rotation", "both"], "--rotation"),
])
def test_cli_bad_input(tmp_path, args, key):
    out = tmp_path / "x.nc"
    base = {"--geometry": "circular", "--rotation": "co", "--re": "3.94"}
    for k, v in zip(args[::2], args[1::2]):
        base[k] = v
    cmd = [sys.executable, os.path.join(ROOT, "workflow", "scripts", "run_case.py"),
           "--output", str(out)] + [x for kv in base.items() for x in kv]
    p = subprocess.run(cmd, capture_output=True, text=True)
    assert p.returncode != 0
    assert key in p.stderr
    assert not out.exists()


def test_bad_scene_file(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nchamber: {type: circle, centre: [0, 0], radius: 1.2}\n"
                   "bodies: []\nconcentration: []\ncolour: red\n")
    from sphsolver.scenes.scenefile import SceneError
    with pytest.raises(SceneError, match="colour"):
        build_mixer(scene_file=str(bad))


def assert_data_sheet(ds):
    """CF-style: units and long_name on every variable, standard_name on time, global attrs."""
    for name, var in ds.variables.items():
        assert "units" in var.attrs and var.attrs.get("long_name"), name
    assert ds["time"].attrs["standard_name"] == "time" and ds["time"].attrs["axis"] == "T"
    for key in ("Conventions", "title", "summary", "source", "history", "parameter_units",
                "git_commit", "sphsolver_version"):
        assert ds.attrs.get(key), key
    assert ds.attrs["Conventions"].startswith("CF-")


def test_case_file_reads_like_a_data_sheet(coarse_case):
    assert_data_sheet(coarse_case)
    units = coarse_case.attrs["parameter_units"]
    for entry in ("omega [s-1]", "scene_L [m]", "scene_nu [m2 s-1]", "scene_c0 [m s-1]",
                  "scene_blade_left_phase_deg [degree]"):
        assert entry in units


def test_checkpoint_without_a_later_option_takes_its_earlier_value():
    """A checkpoint made before a solver option existed resumes a run with that option
    at the value the code had then, refuses one that sets it otherwise, and keeps
    every option it does record."""
    import dataclasses
    import json

    from sphsolver.numerics.options import SolverOptions
    from sphsolver.studies.driver import differences, params_json, with_later_options
    options = dataclasses.asdict(SolverOptions(beta_t=0.125))
    now = json.loads(params_json({f"option_{k}": v for k, v in options.items()} | {"re": 0.01}))
    old = {k: v for k, v in now.items() if k != "option_viscous_wall_pressure"}
    assert differences(with_later_options(old), now) == ""
    changed = dict(now, option_viscous_wall_pressure=True)
    assert "option_viscous_wall_pressure" in differences(with_later_options(old), changed)
    # recorded values win over the earlier ones
    assert differences(with_later_options(old), dict(now, option_beta_t=0.25)) != ""
    # before the conditioning bound there was none: today's default 5 does not match
    no_bound = {k: v for k, v in now.items() if k != "option_condition_limit"}
    assert "option_condition_limit" in differences(with_later_options(no_bound), now)
    assert with_later_options({"re": 0.01}) == {"re": 0.01}  # not a solver run: as stored
