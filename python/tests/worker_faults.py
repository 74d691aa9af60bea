"""Plan functions for the Dask tests, importable by the workers (this folder is on their PYTHONPATH)."""

import os
import signal

import tightfit


def plan_killing_worker_once(scene, marker=None, **kwargs):
    """tightfit.plan, except that the first call (no marker file yet) kills its own worker process
    with SIGKILL, as a crash or the OOM killer would: Dask must run the task again elsewhere."""
    if marker is not None and not os.path.exists(marker):
        with open(marker, "w", encoding="utf-8") as f:
            f.write(str(os.getpid()))
        os.kill(os.getpid(), signal.SIGKILL)
    return tightfit.plan(scene, **kwargs)
