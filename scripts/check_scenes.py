#!/usr/bin/env python3
"""Certify every example scene's reference route with the independent Python checker.

    /usr/bin/python3 scripts/check_scenes.py [--scenes DIR] [--python /usr/bin/python3] [--markdown]

For every examples/scenes/<name>.json:
  * feasible scenes must have routes/<name>.route.json with status "solved", first pose ==
    start and last pose == goal exactly, and tests/oracle/validate_path.py must exit 0;
  * "infeasible" must have no route;
  * the Table I scenes must have their exact edge counts (obstacle edges + boundary edges)
    and "tightfit": {"robot_points": N}.
Prints a table; exits 1 if anything fails.
"""

import argparse
import json
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

# Table I sizes (edges incl. boundary, robot_points) and nominal clearances
TABLE = {
    "wrench": (46, 103, 5), "feeder": (102, 26, 3), "rail": (106, 18, 3),
    "rail_6": (106, 18, 6), "rail_2": (106, 18, 2), "fish": (74, 12, 5),
}
INFEASIBLE = {"infeasible"}


def nominal_clearance(name):
    if name in TABLE:
        return "%g%%" % TABLE[name][2]
    for fam in ("peg_slot_", "bend_"):
        if name.startswith(fam):
            return name[len(fam):] + "%"
    if name == "infeasible":
        return "-2%"
    return "?"


def edges(scene):
    return sum(len(o) for o in scene["obstacles"]) + len(scene.get("boundary") or [])


def order_key(name):
    fixed = list(TABLE) + ["infeasible"]
    if name in fixed:
        return (0, fixed.index(name), 0.0)
    fam, _, c = name.rpartition("_")
    try:
        return (1, fam, -float(c))
    except ValueError:
        return (2, name, 0.0)


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--scenes", default=os.path.join(ROOT, "examples", "scenes"))
    ap.add_argument("--python", default="/usr/bin/python3")
    ap.add_argument("--checker", default=os.path.join(ROOT, "tests", "oracle", "validate_path.py"))
    ap.add_argument("--markdown", action="store_true", help="print a markdown table")
    a = ap.parse_args(argv)
    names = sorted((f[:-5] for f in os.listdir(a.scenes) if f.endswith(".json")), key=order_key)
    rows, failures = [], []
    for name in names:
        sp = os.path.join(a.scenes, name + ".json")
        rp = os.path.join(a.scenes, "routes", name + ".route.json")
        with open(sp) as f:
            scene = json.load(f)
        row = {"scene": name, "edges": edges(scene), "robot": len(scene["robot"]),
               "clearance": nominal_clearance(name), "valid": "-", "min_clear": "-",
               "time": "-", "checker_s": "-", "note": ""}
        probs = []
        if name in TABLE:
            want_e, want_p, _ = TABLE[name]
            if row["edges"] != want_e:
                probs.append("edges %d != %d" % (row["edges"], want_e))
            if (scene.get("tightfit") or {}).get("robot_points") != want_p:
                probs.append("tightfit.robot_points != %d" % want_p)
        if name in INFEASIBLE:
            if os.path.exists(rp):
                probs.append("infeasible scene has a route")
            row["valid"] = "n/a"
            row["note"] = "infeasible by construction"
        elif not os.path.exists(rp):
            probs.append("no reference route")
        else:
            with open(rp) as f:
                route = json.load(f)
            path = route.get("path") or []
            if route.get("status") != "solved":
                probs.append("status %r" % route.get("status"))
            if not path or path[0] != scene["start"]:
                probs.append("first pose != start")
            if not path or path[-1] != scene["goal"]:
                probs.append("last pose != goal")
            t0 = time.time()
            p = subprocess.run([a.python, a.checker, sp, rp], capture_output=True, text=True)
            wall = time.time() - t0
            try:
                out = json.loads(p.stdout.strip().splitlines()[-1])
            except (ValueError, IndexError):
                out = {"valid": False, "errors": [p.stdout + p.stderr]}
            ok = p.returncode == 0 and out.get("valid") is True
            row["valid"] = "yes" if ok else "NO"
            row["min_clear"] = "%.4g" % out["min_clearance"] if out.get("min_clearance") is not None else "-"
            row["checker_s"] = "%.3f" % out.get("time_s", float("nan"))
            row["time"] = "%.2f" % wall
            row["poses"] = len(path)
            if not ok:
                probs.append("checker: %s" % (out.get("errors") or out.get("error")))
        if probs:
            failures.append((name, probs))
            row["note"] = "; ".join(probs)
        rows.append(row)
    cols = [("scene", "scene"), ("edges", "edges"), ("robot", "robot vertices"),
            ("clearance", "clearance"), ("valid", "route valid"), ("min_clear", "route min clearance"),
            ("checker_s", "checker s"), ("time", "wall s"), ("note", "note")]
    if a.markdown:
        print("| " + " | ".join(h for _, h in cols) + " |")
        print("|" + "---|" * len(cols))
        for r in rows:
            print("| " + " | ".join(str(r[k]) for k, _ in cols) + " |")
    else:
        w = [max(len(h), *(len(str(r[k])) for r in rows)) for k, h in cols]
        print("  ".join(h.ljust(n) for (_, h), n in zip(cols, w)))
        for r in rows:
            print("  ".join(str(r[k]).ljust(n) for (k, _), n in zip(cols, w)))
    if failures:
        print("\nFAILED: %d scene(s)" % len(failures))
        for n, p in failures:
            print("  %s: %s" % (n, "; ".join(p)))
        return 1
    print("\nall %d scenes OK (%d routes certified valid)" % (len(rows), sum(r["valid"] == "yes" for r in rows)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
