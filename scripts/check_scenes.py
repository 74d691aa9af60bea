#!/usr/bin/env python3
"""Certify every example scene's reference route with the independent Python checker.

    /usr/bin/python3 scripts/check_scenes.py [--scenes DIR] [--python /usr/bin/python3] [--markdown]

For every examples/scenes/<name>.json:
  * feasible scenes must have routes/<name>.route.json with status "solved", first pose ==
    start and last pose == goal exactly, and tests/oracle/validate_path.py must exit 0;
  * "infeasible" must have no route;
  * the Table I scenes must have their exact edge counts (obstacle edges + boundary edges)
    and "tightfit": {"robot_points": N}.
  * scenes with a "corpus" object (scripts/make_user_scenes.py) must match what it states:
    the edge count, the robot's vertex count and diameter, the family's minimum sizes, the
    clearance at each of its tight poses (the robot there keeps >= g from everything, and
    shifting it by (1 - 1 %) g either way across the passage stays free while (1 + 1 %) g
    collides), and the witness route must keep >= 0.97 g (the checker's min_clearance).
    With --tightfit BIN every route must also pass `BIN validate`.
Prints a table; exits 1 if anything fails.
"""

import argparse
import json
import math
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
# corpus families: (least robot vertices, least arc edges)
FAMILY_MIN = {"curved_rail": (40, 80), "keyhole": (25, 80), "maze": (3, 0), "open_room": (3, 0)}
TIGHT_EPS = 0.01
ROOM_MIN_DIAMETERS = 50


def placed(robot, q):
    c, s = math.cos(q[2]), math.sin(q[2])
    return [(c * x - s * y + q[0], s * x + c * y + q[1]) for x, y in robot]


def diameter(pts):
    return max(math.hypot(a[0] - b[0], a[1] - b[1]) for a in pts for b in pts)


def corpus_problems(scene):
    """What in the scene's "corpus" object does not hold (an empty list when all does)."""
    from shapely.geometry import Polygon
    from shapely.ops import unary_union
    c, probs = scene["corpus"], []
    robot = [tuple(p) for p in scene["robot"]]
    if c.get("edges") != edges(scene):
        probs.append("edges %d, corpus says %s" % (edges(scene), c.get("edges")))
    if c.get("robot_vertices") != len(robot):
        probs.append("robot vertices %d, corpus says %s" % (len(robot), c.get("robot_vertices")))
    D = diameter(robot)
    if abs(c.get("diameter", 0) - D) > 1e-8 * D:
        probs.append("diameter %.9g, corpus says %s" % (D, c.get("diameter")))
    fam = c.get("family")
    if fam not in FAMILY_MIN:
        return probs + ["unknown family %r" % fam]
    least_v, least_arcs = FAMILY_MIN[fam]
    if len(robot) < least_v:
        probs.append("%s robot has %d vertices, fewer than %d" % (fam, len(robot), least_v))
    if (c.get("arc_edges") or 0) < least_arcs:
        probs.append("%s has %s arc edges, fewer than %d" % (fam, c.get("arc_edges"), least_arcs))
    if fam == "open_room":
        b = scene["boundary"]
        side = min(math.hypot(b[i][0] - b[i - 1][0], b[i][1] - b[i - 1][1]) for i in range(len(b)))
        if side < ROOM_MIN_DIAMETERS * D:
            probs.append("room side %.3g < %d robot diameters" % (side, ROOM_MIN_DIAMETERS))
        st, go = scene["start"], scene["goal"]
        if math.hypot(go[0] - st[0], go[1] - st[1]) < 0.5 * side:
            probs.append("start and goal less than half the room apart")
        if c.get("straight_line_blocked") is not True:
            probs.append("the straight line from start to goal is not blocked")
    if abs(c["gap"] - 0.5 * c["clearance"] * D) > 1e-6 * D:
        probs.append("gap %.9g != clearance * D / 2" % c["gap"])
    walls = unary_union([Polygon(o) for o in scene["obstacles"]] + [Polygon(scene["boundary"]).exterior])
    inside = Polygon(scene["boundary"])
    g = c["gap"]

    def free_at(q):
        rp = Polygon(placed(robot, q))
        return inside.contains(rp) and rp.intersection(walls).area == 0.0, rp.distance(walls)

    for k, t in enumerate(c.get("tight_poses", [])):
        q, n = t["pose"], t["across"]
        ok, d = free_at(q)
        if not ok or d < g * (1 - 1e-6):
            probs.append("tight pose %d: distance %.6g < gap %.6g" % (k, d, g))
        for sgn in (1, -1):
            for f, want_free in ((1 - TIGHT_EPS, True), (1 + TIGHT_EPS, False)):
                s_ = sgn * f * g
                if free_at((q[0] + s_ * n[0], q[1] + s_ * n[1], q[2]))[0] != want_free:
                    probs.append("tight pose %d shifted by %+.4g g: %s" % (
                        k, sgn * f, "collides" if want_free else "still free"))
    return probs


def nominal_clearance(name, scene=None):
    if scene is not None and "corpus" in scene:
        return "%g%%" % (100 * scene["corpus"]["clearance"])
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
    ap.add_argument("--tightfit", help="also check every route with TIGHTFIT validate")
    a = ap.parse_args(argv)
    names = sorted((f[:-5] for f in os.listdir(a.scenes) if f.endswith(".json")), key=order_key)
    rows, failures = [], []
    for name in names:
        sp = os.path.join(a.scenes, name + ".json")
        rp = os.path.join(a.scenes, "routes", name + ".route.json")
        with open(sp) as f:
            scene = json.load(f)
        row = {"scene": name, "edges": edges(scene), "robot": len(scene["robot"]),
               "clearance": nominal_clearance(name, scene), "valid": "-", "min_clear": "-",
               "time": "-", "checker_s": "-", "note": ""}
        probs = []
        if name in TABLE:
            want_e, want_p, _ = TABLE[name]
            if row["edges"] != want_e:
                probs.append("edges %d != %d" % (row["edges"], want_e))
            if (scene.get("tightfit") or {}).get("robot_points") != want_p:
                probs.append("tightfit.robot_points != %d" % want_p)
        if "corpus" in scene:
            probs += corpus_problems(scene)
            # shipped curved scenes are named <family>_<clearance in percent>
            fam, pct = scene["corpus"]["family"], "%g" % (100 * scene["corpus"]["clearance"])
            suffix = name[len(fam) + 1:] if name.startswith(fam + "_") else None
            if fam in ("curved_rail", "keyhole") and suffix and "_" not in suffix and suffix != pct:
                probs.append("the name says %s%%, the corpus %s%%" % (suffix, pct))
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
            if "corpus" in scene and ok and out["min_clearance"] < 0.97 * scene["corpus"]["gap"]:
                probs.append("the witness comes %.6g close, under 0.97 gap" % out["min_clearance"])
            if a.tightfit:
                v = subprocess.run([a.tightfit, "validate", sp, rp], capture_output=True, text=True)
                row["note"] = "tightfit validate exit %d" % v.returncode
                if v.returncode != 0:
                    probs.append("tightfit validate exit %d: %s" % (v.returncode, v.stdout.strip()))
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
