"""One source of defaults: the study's DEFAULTS and SolverOptions; everything else reads them.

The command line takes its defaults from sphsolver.studies.mixer.DEFAULTS and
the axes table, so they are checked here only where a copy exists: the
config schema and config.yaml (which Snakemake reads without the package), the
README, and the names of the schemes wherever a file lists them.
"""

import re
from pathlib import Path

import yaml

from sphsolver import cli
from sphsolver.numerics.options import SCHEMES, TRANSPORTS, SolverOptions
from sphsolver.scenes.scene import H_OVER_DX
from sphsolver.studies import sweep
from sphsolver.studies import mixer
from sphsolver.studies.mixer import DEFAULTS

ROOT = Path(__file__).resolve().parents[1]
CONFIG = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
SCHEMA = yaml.safe_load((ROOT / "config" / "schema" / "config.schema.yaml").read_text())
README = (ROOT / "README.md").read_text()

# config key -> DEFAULTS key, for the keys that are not sweep axes
CONFIG_KEYS = {"revolutions": "revolutions", "samples_per_revolution": "samples_per_revolution",
               "snapshot_revolutions": "snapshots", "checkpoint_minutes": "checkpoint_minutes"}


def test_cli_defaults_are_the_study_defaults():
    args = cli.build_parser().parse_args(["--geometry", "twin", "--rotation", "co", "--re", "3.94",
                                          "--output", "x.nc"])
    for key, value in DEFAULTS.items():
        if key in ("snapshots", "spin_up_revolutions", "max_density_error"):
            continue   # snapshots are fitted to --revolutions; the other two are not options
        assert getattr(args, key) == value, key
    assert cli.parse_args(["--geometry", "twin", "--rotation", "co", "--re", "3.94",
                           "--output", "x.nc"]).snapshots == DEFAULTS["snapshots"]


def test_run_case_signature_is_the_study_defaults():
    import inspect
    sig = inspect.signature(mixer.run_case)
    for key, value in DEFAULTS.items():
        assert sig.parameters[key].default == value, key


def test_config_and_schema_defaults_are_the_study_defaults():
    props = SCHEMA["properties"]
    for key, dkey in CONFIG_KEYS.items():
        want = list(DEFAULTS[dkey]) if isinstance(DEFAULTS[dkey], tuple) else DEFAULTS[dkey]
        assert props[key]["default"] == want, key
        assert CONFIG[key] == want, key


def test_config_sweep_comments_show_the_study_defaults():
    """config.yaml lists the axes it leaves out as comments with their default."""
    text = (ROOT / "config" / "config.yaml").read_text()
    for axis in sweep.load_axes():
        if axis.name in CONFIG["sweep"]:
            continue
        m = re.search(rf"^  # {axis.name}: \[([^\]]+)\]", text, re.M)
        assert m, f"config.yaml does not show the default of sweep axis {axis.name}"
        shown = yaml.safe_load(f"[{m.group(1)}]")[0]
        assert shown == DEFAULTS[axis.name], axis.name


def test_sweep_axes_without_a_value_take_the_study_default():
    axes = sweep.load_axes()
    values = sweep.sweep_values(CONFIG["sweep"], axes, DEFAULTS)
    for axis in axes:
        if axis.name not in CONFIG["sweep"]:
            assert values[axis.name] == [DEFAULTS[axis.name]]


def test_the_mixer_departs_from_solver_options_only_where_it_says():
    base = SolverOptions()
    assert base.scheme == DEFAULTS["scheme"] == next(iter(SCHEMES))
    assert base.shifting == DEFAULTS["shifting"]
    assert (base.shifting_form, base.fickian_a) == (DEFAULTS["shifting_form"], DEFAULTS["fickian_a"])
    # measured reasons next to DEFAULTS in studies/mixer.py
    assert (base.beta_t, DEFAULTS["beta_t"]) == (0.25, 0.4)
    assert TRANSPORTS[DEFAULTS["transport"]] and not base.conservative_diffusion


def test_the_default_blade_phases_are_the_geometry_defaults():
    from sphsolver.scenes.mixer import BLADE_PHASES, GEOMETRY_DEFAULTS
    g = GEOMETRY_DEFAULTS
    assert BLADE_PHASES[DEFAULTS["blade_phases"]] == (g["phase_left_deg"], g["phase_right_deg"])


def test_scheme_names_come_from_one_registry():
    from sphsolver.numerics import schemes
    assert list(schemes.SCHEMES) == list(SCHEMES)
    scheme_axis = next(a for a in sweep.load_axes() if a.name == "scheme")
    assert list(scheme_axis.allowed) == list(SCHEMES)
    front = SCHEMA["properties"]["spheric6_front"]["properties"]["schemes"]["items"]["enum"]
    assert front == list(SCHEMES)
    # no workflow file writes the list out by hand
    literal = "|".join(SCHEMES)
    for f in (ROOT / "workflow").rglob("*.smk"):
        assert literal not in f.read_text(), f


def test_one_place_for_the_support_radius():
    hits = [str(p.relative_to(ROOT)) for p in (ROOT / "src").rglob("*.py")
            if re.search(r"^H_OVER_DX\s*=", p.read_text(), re.M)]
    assert hits == ["src/sphsolver/scenes/scene.py"] and H_OVER_DX == 2.5


def test_readme_states_the_defaults():
    """The README's statements of the mixer defaults match DEFAULTS."""
    assert f"beta_t = {DEFAULTS['beta_t']:g} (eq. 28)" in README
    assert f"{DEFAULTS['particles']:,} particles" in README


def test_spheric6_validation_runs_the_study_defaults():
    """The config's SPHERIC validation set (which Snakemake reads without the package) and
    spheric6.py's defaults are the study's SOLVER and PARTICLES: a run by hand with no
    options is a run of the validation set."""
    from sphsolver.studies import spheric6 as s6
    v = SCHEMA["properties"]["spheric6_validation"]["default"]
    assert v["particles"] == s6.PARTICLES
    for key in ("c0", "wall_clearance", "bulk_viscosity", "acoustic_damping", "acoustic_modes"):
        assert v[key] == s6.SOLVER[key], key
    import inspect
    sig = inspect.signature(s6.run_case).parameters
    assert sig["particles"].default == s6.PARTICLES
    assert sig["wall_clearance"].default == s6.SOLVER["wall_clearance"]
    assert sig["c0"].default == s6.SOLVER["c0"]
