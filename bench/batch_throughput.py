#!/usr/bin/python3
"""Batch throughput on this machine: scenes per second planning the whole corpus (examples/scenes),
with `tightfit batch --jobs N` and with tightfit.batch on a Dask LocalCluster of N worker processes,
N = 1 and 2.  Prints a table; asserts nothing (speed is measured, never tested).

    PYTHONPATH=build/python /usr/bin/python3 bench/batch_throughput.py [--build build] [--repeat 3]

Each figure is the best of --repeat runs (the machine may be shared); the Dask runs exclude the
cluster's start.
"""

import argparse
import os
import pathlib
import subprocess
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]


def cli_rate(tightfit: pathlib.Path, scenes, jobs: int, repeat: int) -> float:
    best = float("inf")
    for _ in range(repeat):
        with tempfile.TemporaryDirectory() as tmp:
            listing = pathlib.Path(tmp) / "list.txt"
            listing.write_text("".join(f"{s}\n" for s in scenes), encoding="utf-8")
            started = time.perf_counter()
            subprocess.run([str(tightfit), "batch", str(listing), "-o", f"{tmp}/results.jsonl", "--jobs", str(jobs)],
                           check=True, capture_output=True)
            best = min(best, time.perf_counter() - started)
    return len(scenes) / best


def dask_rate(scenes, workers: int, repeat: int) -> float:
    import distributed
    import tightfit

    package_parent = str(pathlib.Path(tightfit.__file__).resolve().parents[1])
    os.environ["PYTHONPATH"] = package_parent  # the worker processes import tightfit from there
    with distributed.LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                  dashboard_address=None, silence_logs=40) as cluster, \
            distributed.Client(cluster) as client:
        client.wait_for_workers(workers, timeout=120)
        best = float("inf")
        for _ in range(repeat):
            started = time.perf_counter()
            results = tightfit.batch(client, [str(s) for s in scenes], timeout=600)
            best = min(best, time.perf_counter() - started)
            assert len(results) == len(scenes)
    return len(scenes) / best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default=str(ROOT / "build"), help="build folder (default build/)")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    scenes = sorted((ROOT / "examples" / "scenes").glob("*.json"))
    tightfit = pathlib.Path(args.build) / "tightfit"
    print(f"{len(scenes)} scenes (examples/scenes/*.json), best of {args.repeat}, load average "
          f"{os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    print("| engine | N | scenes/s |")
    print("|---|---|---|")
    for n in (1, 2):
        print(f"| tightfit batch --jobs N | {n} | {cli_rate(tightfit, scenes, n, args.repeat):.2f} |", flush=True)
    for n in (1, 2):
        print(f"| tightfit.batch, Dask LocalCluster, N workers | {n} | {dask_rate(scenes, n, args.repeat):.2f} |",
              flush=True)


if __name__ == "__main__":
    main()
