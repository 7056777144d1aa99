"""The run driver every study uses: sample, report, checkpoint, resume, stop cleanly.

A study supplies its Simulation, the sample targets and what it measures at
each; the driver advances the run from target to target and does the rest
the same way for all of them:

* the sampling loop (``advance`` to each target, then ``measure``), so that
  every series has one row per target;
* progress lines with the rate and the ETA (``logging``, logger ``sphsolver``);
* checkpoints every few minutes of wall time, at a sample (a consistent state),
  and a resume that continues bit for bit, refused if the parameters differ;
* the first Ctrl-C stops at the next sample with a checkpoint
  (:class:`~sphsolver.errors.RunInterrupted`), a second one at once;
* the watchdog's :class:`~sphsolver.numerics.simulation.SimulationDiverged` ends the
  loop with what was recorded and the diagnosis as ``status``;
* :func:`write` stores the Dataset atomically (``io.write_atomic``), a stopped
  run as ``<stem>.partial.nc`` unless the study keeps it as a result.

The study builds the Dataset from :attr:`Outcome.series` (its variables, its
attributes; ``io.global_attrs`` adds version, git commit and parameters).
"""

import contextlib
import json
import logging
import math
import os
import signal
import threading
import time
from dataclasses import dataclass, field

import numpy as np

from .. import io
from ..errors import ResumeMismatch, RunInterrupted

log = logging.getLogger("sphsolver")


@dataclass
class Outcome:
    """What a run produced: the series (name -> list, one entry per sample taken)."""

    series: dict
    status: str = "complete"        # or "diverged: <the watchdog's diagnosis>"
    failure: Exception = None       # the SimulationDiverged, if any
    wall_time_s: float = 0.0        # including the time before a resume
    resumed_at: float = None        # sim.t of the checkpoint a resume started from

    @property
    def complete(self):
        return self.status == "complete"


@dataclass
class Run:
    """One run of a study; :meth:`execute` does it.

    sim: the Simulation.  targets: sample targets (times, increasing).
    measure(sim, k) -> dict: the sample's values (plain floats).
    advance(sim, k, target): bring sim to the target (default ``sim.run_until``).
    progress_every: a progress line each time this fraction of the targets is
    passed (0: none), and at the first sample after progress_minutes without
    one (0: no such lines; a 15-revolution run at Re 0.01 takes ~20 min per 5 %).
    describe(sample) -> str: the study's part of the line.
    checkpoint: path of the checkpoint file (None: no checkpoints, no resume).
    state: an object with ``to_arrays()`` and ``from_arrays(d)`` holding what
    the study keeps besides the series (the mixer's snapshots), checkpointed too.
    params: the run's parameters; a resume from a checkpoint made with others
    is refused.
    """

    sim: object
    targets: list
    measure: object
    advance: object = None
    label: str = ""
    progress_every: float = 0.05
    progress_minutes: float = 5.0
    describe: object = None
    checkpoint: str = None
    checkpoint_minutes: float = 0.0
    state: object = None
    params: dict = field(default_factory=dict)

    def execute(self, resume=False):
        from ..numerics.simulation import SimulationDiverged
        sim = self.sim
        series = {}
        wall_before, resumed_at = 0.0, None
        if resume and self.checkpoint and os.path.exists(self.checkpoint):
            series, wall_before = self._restore()
            resumed_at = sim.t
        done = len(next(iter(series.values()), []))
        n = len(self.targets)
        t_start = last_ckpt = last_report = time.time()
        steps0, done0 = sim.nstep, done
        next_report = 0.0
        out = Outcome(series, resumed_at=resumed_at)
        try:
            with _interrupt_flag() as interrupt:
                for k in range(done, n):
                    if self.advance is None:
                        sim.run_until(self.targets[k])
                    else:
                        self.advance(sim, k, self.targets[k])
                    for key, value in self.measure(sim, k).items():
                        series.setdefault(key, []).append(value)
                    frac = (k + 1) / n
                    late = bool(self.progress_minutes) and \
                        time.time() - last_report > 60.0 * self.progress_minutes
                    if self.progress_every and (frac >= next_report or k == n - 1 or late):
                        self._report(k, n, frac, series, t_start, steps0, done0)
                        last_report = time.time()
                        if frac >= next_report:
                            next_report = frac + self.progress_every
                    more = k < n - 1
                    if interrupt["set"] and more and self.checkpoint:
                        self._save(series, wall_before + time.time() - t_start)
                        raise RunInterrupted(self.checkpoint, f"{self._where(k, n, series)} "
                                                              f"(step {sim.nstep})")
                    if (self.checkpoint and self.checkpoint_minutes and more
                            and time.time() - last_ckpt > 60.0 * self.checkpoint_minutes):
                        self._save(series, wall_before + time.time() - t_start)
                        last_ckpt = time.time()
        except SimulationDiverged as exc:
            out.failure, out.status = exc, f"diverged: {exc}"
            log.error("%s", exc)
        out.wall_time_s = wall_before + time.time() - t_start
        return out

    # ----------------------------------------------------------------- helpers
    def _where(self, k, n, series):
        """Where the run stands: the study's description of the last sample, or the time."""
        if self.describe is not None:
            return self.describe({key: v[-1] for key, v in series.items()})
        return f"sample {k + 1} of {n}, t = {self.sim.t:.6g} s"

    def _report(self, k, n, frac, series, t_start, steps0, done0):
        el = time.time() - t_start
        rate = (self.sim.nstep - steps0) / el if el > 0 else 0.0
        eta = el / max(k + 1 - done0, 1) * (n - k - 1)
        extra = self._where(k, n, series)
        log.info("%s%s (%.0f%%), %.0f steps/s, ETA %.0f s", f"{self.label}: " if self.label
                 else "", extra, 100.0 * frac, rate, eta)

    def _save(self, series, wall):
        d = self.sim.checkpoint()
        d.update({"rec_" + k: np.asarray(v, float) for k, v in series.items()})
        if self.state is not None:
            d.update(self.state.to_arrays())
        d["wall_time_s"] = np.float64(wall)
        d["params_json"] = np.array(params_json(self.params))
        io.save_npz_atomic(self.checkpoint, d)

    def _restore(self):
        d = io.load_npz(self.checkpoint)
        stored = with_later_options(json.loads(str(d["params_json"]))
                                    if "params_json" in d else {})
        differ = differences(stored, json.loads(params_json(self.params)))
        if differ:
            raise ResumeMismatch(f"--resume: checkpoint {self.checkpoint} was made with other "
                                 f"parameters ({differ}); run with those, or delete it to "
                                 "start again")
        self.sim.restore(d)
        if self.state is not None:
            self.state.from_arrays(d)
        series = {k[4:]: list(v) for k, v in d.items() if k.startswith("rec_")}
        log.info("resumed from %s at t = %.6g s (step %d)", self.checkpoint, self.sim.t,
                 self.sim.nstep)
        return series, float(d["wall_time_s"])


def sample(sim, targets, measure, advance=None):
    """The sampling loop alone, for short runs (the analytical cases): name -> list.

    A run the watchdog stops raises its SimulationDiverged, as a test wants.
    """
    out = Run(sim, list(targets), measure, advance=advance, progress_every=0.0).execute()
    if not out.complete:
        raise out.failure
    return out.series


def write(ds, output, outcome, keep_diverged=False, checkpoint=None):
    """Write a run's Dataset; a stopped run goes to ``<stem>.partial.nc`` and re-raises.

    With ``keep_diverged`` (studies in which a stopped run is a result) it goes
    to ``output`` itself, its ``status`` attribute saying why.  A complete run
    removes its checkpoint.
    """
    if not outcome.complete and not keep_diverged:
        outcome.failure.partial = os.path.splitext(os.fspath(output))[0] + ".partial.nc"
        io.write_atomic(ds, outcome.failure.partial)
        raise outcome.failure
    io.write_atomic(ds, output)
    if checkpoint and os.path.exists(checkpoint):
        os.remove(checkpoint)


def checkpoint_path(output):
    """The checkpoint file of a run writing ``output``: ``<output>.ckpt.npz``."""
    return os.fspath(output) + ".ckpt.npz"


def params_json(params):
    """Parameters as JSON text (numpy scalars as numbers): stored in checkpoints."""
    return json.dumps(params, sort_keys=True, default=lambda v: v.item())


# Solver options added since result files began to record every option (option_*),
# at the value the code had before each existed (not always today's default: the
# conditioning bound came in at 5, before it there was none): a checkpoint that
# lacks one ran with that value.
BEFORE_THEY_EXISTED = {"viscous_wall_pressure": False, "condition_limit": math.inf,
                       "wall_clearance": 0.0, "density_diffusion": 0.0,
                       "bulk_viscosity": 0.0, "viscous": "explicit"}


def with_later_options(stored):
    """Stored parameters with each option of BEFORE_THEY_EXISTED that a solver run's
    checkpoint lacks, at the value it ran with."""
    if not any(k.startswith("option_") for k in stored):
        return stored
    before = json.loads(params_json({f"option_{k}": v for k, v in BEFORE_THEY_EXISTED.items()}))
    return {**before, **stored}


def differences(stored, params):
    """'re: 3.94 in the checkpoint, 5.91 now; ...' for the parameters that differ."""
    keys = sorted(set(stored) | set(params))
    return "; ".join(f"{k}: {stored.get(k, '(unset)')!r} in the checkpoint, "
                     f"{params.get(k, '(unset)')!r} now"
                     for k in keys if stored.get(k) != params.get(k))


@contextlib.contextmanager
def _interrupt_flag():
    """Turn the first Ctrl-C into a request to stop at the next sample (a consistent
    state to checkpoint); a second Ctrl-C interrupts at once."""
    flag = {"set": False}
    if threading.current_thread() is not threading.main_thread():
        yield flag
        return

    def handler(signum, frame):
        if flag["set"]:
            raise KeyboardInterrupt
        flag["set"] = True
        log.warning("interrupt: stopping at the next sample to write a checkpoint "
                    "(Ctrl-C again to stop at once, without one)")

    previous = signal.signal(signal.SIGINT, handler)
    try:
        yield flag
    finally:
        signal.signal(signal.SIGINT, previous)
