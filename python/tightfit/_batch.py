"""tightfit.batch: many scenes planned as tasks on a Dask cluster (dask.distributed), results in order.

Dask does the distribution, the scheduling and the recovery: a task whose worker dies is run again on
another worker (up to the scheduler's `distributed.scheduler.allowed-failures`, default 3), so a
killed worker loses no scene.  The planner is deterministic, so a result does not depend on where or
how often its task ran.
"""

from __future__ import annotations

import os
from typing import Any, Callable, Iterable, List, Optional


def _plan_task(scene: Any, time_limit: Optional[float], settings: dict, plan_function: Optional[Callable]):
    """Runs on a worker: the worker imports tightfit itself (it must be on the worker's PYTHONPATH)."""
    import tightfit

    function = plan_function if plan_function is not None else tightfit.plan
    return function(scene, time_limit=time_limit, **settings)


def batch(client, scenes: Iterable[Any], time_limit: Optional[float] = None, *,
          plan_function: Optional[Callable] = None, timeout: Optional[float] = None,
          **settings: Any) -> List[Any]:
    """Plans every scene as one Dask task and returns the PlanResults in the order of `scenes`.

    client: a dask.distributed.Client.  scenes: dicts in the scene-file format or scene-file paths (as
    the workers see them; tightfit.Scene objects also work: they pickle as their JSON).  time_limit and
    settings are passed to tightfit.plan for every scene.  plan_function: what the workers run instead
    of tightfit.plan, called as plan_function(scene, time_limit=..., **settings) (it must be importable
    on the workers).  timeout: seconds to wait for all results (None: no limit); a task that failed
    raises its exception here, as client.gather does.  A scene's bad input is raised as its SceneError
    when gathered; check the scenes first (tightfit.as_scene) to keep one bad scene from ending the wait.
    """
    scenes = [os.fspath(s) if isinstance(s, os.PathLike) else s for s in scenes]
    futures = [
        client.submit(_plan_task, scene, time_limit, settings, plan_function, pure=False)
        for scene in scenes
    ]
    return client.gather(futures) if timeout is None else _gather_within(client, futures, timeout)


def _gather_within(client, futures, timeout: float):
    from distributed import wait

    wait(futures, timeout=timeout)  # raises TimeoutError when some task is still running
    return client.gather(futures)
