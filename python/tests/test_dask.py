"""tightfit.batch on a Dask LocalCluster of two worker processes: the results equal a serial run's,
and a worker killed while running a task loses nothing (Dask runs the task again).  Bounded: every
wait has a timeout, and the cluster is closed whatever happens."""

import json
import os

import pytest

import tightfit
from conftest import pythonpath_env

distributed = pytest.importorskip("distributed")
import dask  # noqa: E402  (after the skip: python3-distributed brings it)

SCENES = ["wrench", "fish", "maze", "peg_slot_0.5", "bend_1", "open_room"]
TIMEOUT_S = 180


@pytest.fixture(scope="module")
def client():
    # The workers are new processes: they find tightfit (and worker_faults) through PYTHONPATH.
    os.environ["PYTHONPATH"] = pythonpath_env()["PYTHONPATH"]
    with dask.config.set({"distributed.scheduler.allowed-failures": 3,
                          "distributed.comm.timeouts.connect": "60s"}):
        cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                           dashboard_address=None, silence_logs=40)
        client = distributed.Client(cluster, timeout=TIMEOUT_S)
        try:
            client.wait_for_workers(2, timeout=TIMEOUT_S)
            yield client
        finally:
            client.close()
            cluster.close()


def scene_inputs(scenes_dir):
    """Half the scenes as dicts, half as file paths: both forms go to the workers."""
    out = []
    for i, name in enumerate(SCENES):
        path = scenes_dir / f"{name}.json"
        if i % 2:
            out.append(str(path))
        else:
            with open(path, encoding="utf-8") as f:
                out.append(json.load(f))
    return out


def assert_same(results, serial):
    assert len(results) == len(serial)
    for name, got, want in zip(SCENES, results, serial):
        assert isinstance(got, tightfit.PlanResult)
        assert got.status == "solved", (name, got.reason)
        assert got.same_outcome(want), name
        assert got.path.shape == want.path.shape and got.path.dtype == want.path.dtype


def test_batch_equals_a_serial_run(client, scenes_dir):
    scenes = scene_inputs(scenes_dir)
    serial = [tightfit.plan(s, time_limit=60) for s in scenes]
    results = tightfit.batch(client, scenes, time_limit=60, timeout=TIMEOUT_S)
    assert_same(results, serial)
    # The work really ran in both worker processes' reach: two workers served the cluster.
    assert len(client.scheduler_info()["workers"]) == 2


def test_killed_worker_loses_nothing(client, scenes_dir, tmp_path):
    scenes = scene_inputs(scenes_dir)
    serial = [tightfit.plan(s, time_limit=60) for s in scenes]
    from worker_faults import plan_killing_worker_once

    marker = tmp_path / "killed_once"

    def plan_function(scene, **kwargs):
        return plan_killing_worker_once(scene, marker=str(marker), **kwargs)

    results = tightfit.batch(client, scenes, time_limit=60, plan_function=plan_function, timeout=TIMEOUT_S)
    # One task killed its worker process (the marker names it) and still has its result: Dask ran it
    # again in a live worker.
    assert marker.exists(), "no task killed its worker"
    assert int(marker.read_text(encoding="utf-8")) > 0
    assert_same(results, serial)
    client.wait_for_workers(2, timeout=TIMEOUT_S)  # the nanny restarted the killed worker
