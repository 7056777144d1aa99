"""Numba's thread count for a run (imports no Numba itself, so a script can call it
before anything else does)."""

import os
import sys

from .errors import UserError


def use_threads(n):
    """Run Numba on n threads from here on.

    Before numba is imported, NUMBA_NUM_THREADS sizes its pool.  After it, the
    variable must not change: the pool was launched at the size Numba read, and
    every later compile re-reads the variable and refuses a different value
    ("Cannot set NUMBA_NUM_THREADS ... once the threads have been launched"),
    so a run whose cache misses one function stopped there.  Then only
    numba.set_num_threads, up to the pool's size.
    """
    n = int(n)
    if "numba" not in sys.modules:
        os.environ["NUMBA_NUM_THREADS"] = str(n)
        return
    import numba
    pool = numba.config.NUMBA_NUM_THREADS
    if not 1 <= n <= pool:
        raise UserError(f"--threads: {n} is not in 1..{pool} (the threads Numba has here)")
    numba.set_num_threads(n)


def threads_in_use():
    """The threads Numba runs on now (for the provenance of a result)."""
    import numba
    return int(numba.get_num_threads())
