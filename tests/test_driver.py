"""The study driver's progress lines: by fraction of the run, and by time."""

import logging
import time

from sphsolver.studies.driver import Run


class _Clock:
    """A stand-in for a Simulation: steps to each target, 2 ms of wall time each."""

    def __init__(self):
        self.t, self.nstep = 0.0, 0

    def run_until(self, target):
        time.sleep(0.002)
        self.t, self.nstep = target, self.nstep + 10


def _lines(caplog, **kw):
    caplog.clear()
    with caplog.at_level(logging.INFO, logger="sphsolver"):
        Run(_Clock(), [0.1 * (k + 1) for k in range(10)], lambda sim, k: {"x": sim.t},
            **kw).execute()
    return [r for r in caplog.records if "ETA" in r.getMessage()]


def test_progress_lines_follow_the_fraction(caplog):
    # every half of the run: after samples 1 (10 %), 6 (60 %) and the last
    assert len(_lines(caplog, progress_every=0.5, progress_minutes=60.0)) == 3


def test_a_slow_run_reports_on_time_too(caplog):
    # 2 ms per sample against a limit of 0.6 ms: a line after every sample
    assert len(_lines(caplog, progress_every=0.5, progress_minutes=1e-5)) == 10


def test_no_progress_means_none(caplog):
    assert _lines(caplog, progress_every=0.0, progress_minutes=1e-5) == []


def test_progress_minutes_zero_means_no_timed_lines(caplog):
    # as checkpoint_minutes = 0 means no timed checkpoints
    assert len(_lines(caplog, progress_every=0.5, progress_minutes=0.0)) == 3
