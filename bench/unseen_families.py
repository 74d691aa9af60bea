#!/usr/bin/python3
"""Issue 8's curved-family targets on scenes nobody tuned the planner on: generates keyholes and
curved rails at 10 % and 0.5 % clearance for each seed (scripts/make_user_scenes.py), plans each
with `tightfit plan --raw-path --json`, and prints one row per pair with the time to the first
path at both clearances and their ratio, then a summary: scenes not solved or slower than 1 s,
pairs with time(0.5 %) / time(10 %) above 2.  Asserts nothing (speed is measured, never tested).

    /usr/bin/python3 bench/unseen_families.py [--build build] [--seeds 101-110] [--count 4]
                                              [--kinds keyhole curved_rail] [--time-limit 60]

Time to the first path is PlanStats::time_s with --raw-path (cover, search and certification,
no shortening), as bench/ompl_compare reports it.  One plan at a time: the machine's other load
moves a 50 ms figure by tens of percent, so quote ratios near 2 with care (or rerun).
"""

import argparse
import json
import pathlib
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[1]
CLEARANCES = ("10", "0.5")


def seed_list(text: str):
    seeds = []
    for part in text.split(","):
        lo, _, hi = part.partition("-")
        seeds.extend(range(int(lo), int(hi or lo) + 1))
    return seeds


def plan(tightfit: pathlib.Path, scene: pathlib.Path, out: pathlib.Path, time_limit: float) -> dict:
    r = subprocess.run([str(tightfit), "plan", str(scene), "-o", str(out), "--raw-path", "--json", "--quiet",
                        "--time-limit", str(time_limit)], capture_output=True, text=True)
    if r.returncode not in (0, 1) or not r.stdout.strip():
        return {"status": f"exit {r.returncode}", "closed": 0, "time": float("nan")}
    d = json.loads(r.stdout.splitlines()[0])
    s = d["stats"]
    return {"status": d["status"], "closed": s["closed_nodes"], "time": s["time_s"] - s["shorten_time_s"],
            "from_goal": s.get("searched_from_goal", False)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default=str(ROOT / "build"), help="build folder (default build/)")
    parser.add_argument("--seeds", default="101-110", help="seeds, e.g. 101-110 or 7,11,23 (default 101-110)")
    parser.add_argument("--count", type=int, default=4, help="scenes per kind and seed (default 4)")
    parser.add_argument("--kinds", nargs="+", default=["keyhole", "curved_rail"], choices=["keyhole", "curved_rail"])
    parser.add_argument("--time-limit", type=float, default=60.0, help="per plan, seconds (default 60)")
    args = parser.parse_args()
    tightfit = pathlib.Path(args.build) / "tightfit"
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        folder = pathlib.Path(tmp)
        for seed in seed_list(args.seeds):
            subprocess.run([sys.executable, str(ROOT / "scripts" / "make_user_scenes.py"), "--out", str(folder),
                            "--seed", str(seed), "--count", str(args.count), "--kinds", *args.kinds,
                            "--clearances", *CLEARANCES], check=True, capture_output=True)
            for kind in args.kinds:
                for i in range(args.count):
                    name = f"{kind}_s{seed}_{i}"
                    r = {c: plan(tightfit, folder / f"{name}_{c}.json", folder / "path.json", args.time_limit)
                         for c in CLEARANCES}
                    rows.append((name, r))
                    print(f"  {name}: {r['10']['time']:.3f} s / {r['0.5']['time']:.3f} s", file=sys.stderr)

    print(f"## Curved families on unseen scenes: seeds {args.seeds}, {args.count} per kind and seed\n")
    print("| scene | 10 %: status | closed | s | 0.5 %: status | closed | s | time(0.5) / time(10) |")
    print("|---|---|---|---|---|---|---|---|")
    slow, unsolved, over = [], [], []
    for name, r in rows:
        a, b = r["10"], r["0.5"]
        ratio = b["time"] / a["time"] if a["time"] > 0 else float("nan")
        for c in CLEARANCES:
            if r[c]["status"] != "solved":
                unsolved.append(f"{name}_{c}")
            elif r[c]["time"] > 1.0:
                slow.append(f"{name}_{c} ({r[c]['time']:.2f} s)")
        if ratio > 2.0:
            over.append(f"{name} ({ratio:.2f})")
        print(f"| {name} | {a['status']} | {a['closed']} | {a['time']:.3f} | {b['status']} | {b['closed']} | "
              f"{b['time']:.3f} | {ratio:.2f} |")
    times = [r[c]["time"] for _, r in rows for c in CLEARANCES if r[c]["status"] == "solved"]
    print(f"\n{2 * len(rows)} scenes, {len(rows)} pairs; slowest solved {max(times):.3f} s")
    print(f"not solved: {len(unsolved)} {' '.join(unsolved)}")
    print(f"slower than 1 s: {len(slow)} {' '.join(slow)}")
    print(f"pairs above 2: {len(over)} {' '.join(over)}")


if __name__ == "__main__":
    main()
