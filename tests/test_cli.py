"""The command line as a user meets it: one-line errors, exit codes, Ctrl-C, the entry points.

Exit codes (sphsolver.errors): 2 bad input, 3 stopped by the watchdog, 130
interrupted.  Every error ends in one line on stderr that names the key or the
cause, with no traceback unless --debug is given.
"""

import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from sphsolver import errors
from sphsolver.scenes import SCENES

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "workflow" / "scripts" / "run_case.py"
CASE = ["--geometry", "circular", "--rotation", "co", "--re", "3.94", "--particles", "800"]


def run(*args, timeout=300, **kw):
    env = dict(os.environ, MPLBACKEND="Agg")
    return subprocess.run([sys.executable, str(SCRIPT), *map(str, args)], cwd=kw.get("cwd", ROOT),
                          env=env, capture_output=True, text=True, timeout=timeout)


def last_line(r):
    lines = [l for l in r.stderr.splitlines() if l.strip()]
    return lines[-1] if lines else ""


def assert_one_line_error(r, code, *words):
    assert r.returncode == code, r.stderr
    assert "Traceback" not in r.stderr, r.stderr
    line = last_line(r)
    assert line.startswith("run_case.py: "), line
    for w in words:
        assert w in line, line
    return line


# --------------------------------------------------------------------------- bad input (2)
def test_scene_schema_error_is_one_line(tmp_path):
    scene = tmp_path / "bad.yaml"
    scene.write_text("name: mine\nchamber: {type: circle, centre: [0, 0], radius: 1.2}\n"
                     "bodies:\n  - {name: b, type: blade, centre: [0, 0], length: 1.0, "
                     "widht: 0.1}\n")
    r = run("--scene", scene, "--rotation", "co", "--re", "3.94", "--output", tmp_path / "o.nc")
    assert_one_line_error(r, errors.EXIT_USAGE, "bodies[0].widht", "unknown key", "width")
    assert r.stderr.count("\n") == 1
    assert not list(tmp_path.glob("*.nc"))


def test_debug_shows_the_traceback(tmp_path):
    scene = tmp_path / "bad.yaml"
    scene.write_text("name: mine\nchamber: {type: circel}\nbodies: []\n")
    r = run("--scene", scene, "--rotation", "co", "--re", "3.94", "--output", tmp_path / "o.nc",
            "--debug")
    assert r.returncode == errors.EXIT_USAGE
    assert "Traceback" in r.stderr and "SceneError" in r.stderr
    assert "chamber.type" in last_line(r) and "circle" in last_line(r)


def test_broken_yaml_names_the_line(tmp_path):
    scene = tmp_path / "broken.yaml"
    scene.write_text("name: mine\nchamber: [unclosed\n")
    r = run("--scene", scene, "--rotation", "co", "--re", "3.94", "--output", tmp_path / "o.nc")
    assert_one_line_error(r, errors.EXIT_USAGE, "not valid YAML", "line 3")


def test_missing_and_unreadable_scene_files(tmp_path):
    r = run("--scene", tmp_path / "nowhere.yaml", "--rotation", "co", "--re", "3.94",
            "--output", tmp_path / "o.nc")
    assert_one_line_error(r, errors.EXIT_USAGE, "--scene", "nowhere.yaml", "not an existing file")
    binary = tmp_path / "binary.yaml"
    binary.write_bytes(b"\xff\xfe\x00name: \x80\x81")
    r = run("--scene", binary, "--rotation", "co", "--re", "3.94", "--output", tmp_path / "o.nc")
    assert_one_line_error(r, errors.EXIT_USAGE, "binary.yaml", "cannot be read")


def test_output_folder_that_cannot_be_written(tmp_path):
    (tmp_path / "a_file").write_text("")
    r = run(*CASE, "--output", tmp_path / "a_file" / "case.nc")
    assert_one_line_error(r, errors.EXIT_USAGE, "--output", "a_file", "not a folder")


def test_geometry_or_scene_is_required(tmp_path):
    r = run("--rotation", "co", "--re", "3.94", "--output", tmp_path / "o.nc")
    assert_one_line_error(r, errors.EXIT_USAGE, "--geometry", "--scene", "circular, twin")
    assert not (tmp_path / "o.nc").exists()


def test_several_bad_options_on_one_line(tmp_path):
    r = run("--geometry", "twin", "--rotation", "co", "--re", "-1", "--particles", "10",
            "--output", tmp_path / "o.txt")
    line = assert_one_line_error(r, errors.EXIT_USAGE, "--re", "--particles", "--output")
    assert "a number > 0" in line and ">= 200" in line and ".nc" in line


def test_bad_solver_options_are_one_line_and_write_nothing(tmp_path):
    out = tmp_path / "o.nc"
    r = run(*CASE, "--option", "bulk_viscosty=1", "--output", out)
    line = assert_one_line_error(r, errors.EXIT_USAGE, "--option", "bulk_viscosty",
                                 "bulk_viscosity")
    r = run(*CASE, "--option", "scheme=standard", "--option", "bulk_viscosity=-1",
            "--output", out)
    assert_one_line_error(r, errors.EXIT_USAGE, "--option", "bulk_viscosity: must be >= 0")
    r = run(*CASE, "--option", "viscous=implicit", "--output", out)
    assert_one_line_error(r, errors.EXIT_USAGE, "viscous has its own flag; use --viscous")
    assert not list(tmp_path.iterdir())


def test_solver_option_reaches_the_run(tmp_path):
    out = tmp_path / "zeta.nc"
    r = run(*CASE, "--revolutions", "0.02", "--option", "bulk_viscosity=2.5e-9",
            "--option", "corrected=false", "--output", out)
    assert r.returncode == 0, r.stderr
    with xr.open_dataset(out) as ds:
        assert ds.attrs["option_bulk_viscosity"] == 2.5e-9
        assert ds.attrs["option_corrected"] == 0      # bool as int (io)
        assert ds.attrs["status"] == "complete"


# --------------------------------------------------------------------------- a scene file alone
def test_scene_file_makes_geometry_unnecessary(tmp_path):
    text = (ROOT / "config" / "scenes" / "twin.yaml").read_text().replace("name: twin",
                                                                          "name: my_twin")
    scene = tmp_path / "my_twin.yaml"
    scene.write_text(text)
    out = tmp_path / "mine.nc"
    r = run("--scene", scene, "--rotation", "co", "--re", "3.94", "--particles", "800",
            "--revolutions", "0.05", "--output", out)
    assert r.returncode == 0, r.stderr
    with xr.open_dataset(out) as ds:
        assert ds.attrs["geometry"] == "my_twin"
        assert ds.attrs["scene_file"] == str(scene)
        assert ds.attrs["status"] == "complete"


# --------------------------------------------------------------------------- watchdog (3)
def test_diverged_run_keeps_a_partial_file(tmp_path):
    out = tmp_path / "case.nc"
    r = run(*CASE, "--revolutions", "0.1", "--beta-t", "1.5", "--output", out)
    line = assert_one_line_error(r, errors.EXIT_DIVERGED, "stopped by the watchdog", "step",
                                 "t = ", "density error", "fluid particle")
    partial = tmp_path / "case.partial.nc"
    assert str(partial) in line
    assert not out.exists() and partial.exists()
    with xr.open_dataset(partial) as ds:
        assert ds.attrs["status"].startswith("diverged: simulation diverged at step")
        assert ds.sizes["time"] >= 1


# --------------------------------------------------------------------------- Ctrl-C (130)
def _interrupt_after_progress(args, timeout=120):
    """Start a case, send SIGINT once it has passed revolution 0.5; (returncode, stderr)."""
    env = dict(os.environ, MPLBACKEND="Agg")
    p = subprocess.Popen([sys.executable, str(SCRIPT), *map(str, args)], cwd=ROOT, env=env,
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    seen = []
    t0 = time.time()
    for line in p.stderr:
        seen.append(line)
        m = re.search(r"revolution (\d+\.\d+)/", line)
        if m and float(m.group(1)) >= 0.5:
            p.send_signal(signal.SIGINT)
            break
        assert time.time() - t0 < timeout, "".join(seen)
    rest = p.stderr.read()
    p.wait(timeout=timeout)
    return p.returncode, "".join(seen) + rest


def test_ctrl_c_checkpoints_and_resume_matches_an_uninterrupted_run(tmp_path):
    args = [*CASE, "--revolutions", "2", "--checkpoint-minutes", "0"]
    ref = tmp_path / "ref.nc"
    assert run(*args, "--output", ref).returncode == 0

    out = tmp_path / "case.nc"
    code, stderr = _interrupt_after_progress([*args, "--output", out])
    ckpt = Path(str(out) + ".ckpt.npz")
    assert code == errors.EXIT_INTERRUPTED, stderr
    line = [l for l in stderr.splitlines() if l.strip()][-1]
    assert "interrupted at revolution" in line and "--resume" in line and str(ckpt) in line
    assert "(step " in line
    assert "Traceback" not in stderr
    assert ckpt.exists() and not out.exists()

    # a resume with other parameters is refused and names the parameter
    r = run(*args, "--shifting", "0.1", "--resume", "--output", out)
    assert_one_line_error(r, errors.EXIT_USAGE, "--resume", "other parameters", "shifting")
    assert ckpt.exists()

    r = run(*args, "--resume", "--output", out)
    assert r.returncode == 0, r.stderr
    assert not ckpt.exists()
    with xr.open_dataset(out) as a, xr.open_dataset(ref) as b:
        assert a.attrs["steps"] == b.attrs["steps"]
        np.testing.assert_array_equal(a["mixing_index"].values, b["mixing_index"].values)
        np.testing.assert_array_equal(a["snapshot_x"].values, b["snapshot_x"].values)


# --------------------------------------------------------------------------- entry points
def test_console_command_is_installed():
    exe = shutil.which("sphsolver-case", path=str(Path(sys.executable).parent)) \
        or shutil.which("sphsolver-case")
    assert exe, "sphsolver-case is not on PATH: install the package (pip install -e .)"
    r = subprocess.run([exe, "--help"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0 and "--geometry" in r.stdout and "exit status" in r.stdout.lower()
    r = subprocess.run([exe, "--rotation", "co", "--re", "1", "--output", "x.nc"],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == errors.EXIT_USAGE and r.stderr.startswith("sphsolver-case: error:")


def test_python_m_sphsolver_lists_version_and_scenes():
    from sphsolver import __version__
    r = subprocess.run([sys.executable, "-m", "sphsolver"], capture_output=True, text=True,
                       timeout=120, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    assert f"sphsolver {__version__}" in r.stdout
    for name in SCENES:
        assert f"  {name} " in r.stdout


THREADS_AFTER_IMPORT = """
import os, numba
from sphsolver.threads import use_threads

@numba.njit(parallel=True)
def launch(a):
    for i in numba.prange(a.size):
        a[i] += 1.0

launch(__import__("numpy").zeros(8))   # the pool runs (as when a cached kernel launches it)
before = os.environ.get("NUMBA_NUM_THREADS")
use_threads(1)
assert os.environ.get("NUMBA_NUM_THREADS") == before, "the variable changed after import"

@numba.njit
def later(x):                           # a compile after the launch: a cache miss
    return x + 1

assert later(1) == 2 and numba.get_num_threads() == 1
print("ok")
"""


def test_threads_set_after_numba_is_imported_survive_a_later_compile():
    """--threads after numba's import: set_num_threads, never NUMBA_NUM_THREADS, which
    Numba re-reads at each compile and refuses once its pool runs (a run with one
    function missing from the cache used to stop at that function's compile)."""
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_NUM_THREADS"}
    out = subprocess.run([sys.executable, "-c", THREADS_AFTER_IMPORT], env=env,
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0 and "ok" in out.stdout, out.stderr[-2000:]


def test_threads_beyond_the_pool_are_refused():
    import numba
    from sphsolver.threads import use_threads
    with pytest.raises(errors.UserError, match="--threads"):
        use_threads(numba.config.NUMBA_NUM_THREADS + 1)
