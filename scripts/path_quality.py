#!/usr/bin/python3
"""Path quality: tightfit's shortened path against its raw cell steps, and a length lower bound.

Usage:
    /usr/bin/python3 scripts/path_quality.py [--tightfit build/tightfit] [--omplapp DIR]
                                             [--time-limit S] [--bound NAME,...] SCENE.json ...

For each scene, runs `tightfit plan SCENE -o ...` (shortening on, the default) and prints one
markdown table row from the path file's stats: raw and shortened length in (x, y, R theta), their
ratio, rotation, poses, the time spent shortening and the whole solve, and a lower bound of the
length of ANY collision-free path (below).  With --omplapp DIR, OMPL.app's planar problems (the
.cfg files of DIR) are imported with `tightfit import omplapp` into a temporary folder first and
planned the same way (never written into the repository).

The lower bound.  Let r be the radius of the largest disc centred on the robot's frame origin that
lies inside the robot (0 when the origin is not inside), R the robot radius (the largest vertex
distance from the origin: the metric's weight of theta).  Touching is allowed and overlap is not, so
at every pose the origin is at distance >= r from every obstacle and from the outside of the
boundary: it stays in the free space eroded by r.  So the origin's (x, y) path is at least the
shortest path L_xy from the start's to the goal's position in that eroded region, and the path's
length in (x, y, R theta), the integral of |(|dxy|, R |dtheta|)|, is at least
|(integral |dxy|, integral R |dtheta|)| >= sqrt(L_xy^2 + (R |theta_goal - theta_start|)^2).
L_xy is computed on a superset of the eroded region, so it stays a lower bound: shapely's negative
buffer approximates the arcs around convex obstacle corners by chords whose ends lie on the arc
(the region cut away is smaller than the disc), r is shrunk by 1e-9 relative, and the visibility
test of a segment is made against the region grown by 1e-9.  The shortest path in a polygonal
region with holes is a polyline through its vertices: Dijkstra on the visibility graph.
"""
import argparse
import glob
import heapq
import json
import math
import os
import subprocess
import sys
import tempfile

from shapely.geometry import LineString, Point, Polygon
from shapely.ops import unary_union


def robot_radius(robot):
    return max(math.hypot(x, y) for x, y in robot)


def inscribed_radius_at_origin(robot):
    poly = Polygon(robot)
    origin = Point(0.0, 0.0)
    if not poly.contains(origin):
        return 0.0
    return poly.exterior.distance(origin)


def eroded_free_space(scene, r):
    xs = [p[0] for o in scene["obstacles"] for p in o] + [scene["start"][0], scene["goal"][0]]
    ys = [p[1] for o in scene["obstacles"] for p in o] + [scene["start"][1], scene["goal"][1]]
    if scene.get("boundary"):
        outer = Polygon(scene["boundary"])
    else:
        pad = 10.0 * (max(xs) - min(xs) + max(ys) - min(ys) + 1.0)
        outer = Polygon([(min(xs) - pad, min(ys) - pad), (max(xs) + pad, min(ys) - pad),
                         (max(xs) + pad, max(ys) + pad), (min(xs) - pad, max(ys) + pad)])
    free = outer.difference(unary_union([Polygon(o) for o in scene["obstacles"]]))
    return free.buffer(-r * (1.0 - 1e-9), resolution=16) if r > 0 else free


def region_vertices(region):
    polys = [region] if region.geom_type == "Polygon" else list(region.geoms)
    out = []
    for p in polys:
        for ring in [p.exterior] + list(p.interiors):
            out.extend(list(ring.coords)[:-1])
    return out


def shortest_xy(region, a, b):
    """Dijkstra over the visibility graph of `region`'s vertices plus a and b; inf if disconnected."""
    loose = region.buffer(1e-9 * max(1.0, math.sqrt(region.area)))
    nodes = [a, b] + region_vertices(region)
    dist = [math.inf] * len(nodes)
    dist[0] = 0.0
    heap = [(0.0, 0)]
    done = [False] * len(nodes)
    while heap:
        d, i = heapq.heappop(heap)
        if done[i]:
            continue
        done[i] = True
        if i == 1:
            return d
        for j in range(len(nodes)):
            if done[j] or j == i:
                continue
            nd = d + math.dist(nodes[i], nodes[j])
            if nd >= dist[j]:
                continue
            if loose.covers(LineString([nodes[i], nodes[j]])):
                dist[j] = nd
                heapq.heappush(heap, (nd, j))
    return math.inf


def lower_bound(scene):
    R = robot_radius(scene["robot"])
    r = inscribed_radius_at_origin(scene["robot"])
    region = eroded_free_space(scene, r)
    lxy = shortest_xy(region, tuple(scene["start"][:2]), tuple(scene["goal"][:2]))
    dth = abs(scene["goal"][2] - scene["start"][2])
    return math.hypot(lxy, R * dth), r, lxy


def plan(tightfit, scene_file, out_dir, time_limit):
    out = os.path.join(out_dir, os.path.basename(scene_file) + ".path.json")
    cmd = [tightfit, "plan", scene_file, "-o", out, "--time-limit", str(time_limit)]
    subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)
    with open(out) as f:
        return json.load(f)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenes", nargs="*")
    ap.add_argument("--tightfit", default="build/tightfit")
    ap.add_argument("--omplapp", default="")
    ap.add_argument("--time-limit", type=float, default=60.0)
    ap.add_argument("--bound", default="", help="comma-separated scene names (file stems) to compute the lower "
                    "bound for (a visibility graph in Python: seconds on fish, slow on scenes with many vertices)")
    a = ap.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="tightfit-quality-") as tmp:
        scenes = list(a.scenes)
        if a.omplapp:
            for cfg in sorted(glob.glob(os.path.join(a.omplapp, "*.cfg"))):
                dst = os.path.join(tmp, os.path.splitext(os.path.basename(cfg))[0] + ".json")
                rc = subprocess.run([a.tightfit, "import", "omplapp", cfg, "-o", dst],
                                    stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode
                if rc == 0:
                    scenes.append(dst)
        print("| scene | status | raw length | length | length / raw | raw rotation | rotation | raw poses | poses "
              "| shorten s | solve s | lower bound | length / bound |")
        print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
        for sf in scenes:
            with open(sf) as f:
                scene = json.load(f)
            p = plan(a.tightfit, sf, tmp, a.time_limit)
            name = os.path.splitext(os.path.basename(sf))[0]
            s = p["stats"]
            bound = "–"
            ratio_b = "–"
            if name in a.bound.split(","):
                lb, _, _ = lower_bound(scene)
                bound = "%.3f" % lb
                if p["status"] == "solved" and lb > 0:
                    ratio_b = "%.3f" % (s["length"] / lb)
            if p["status"] != "solved":
                print("| %s | %s | – | – | – | – | – | – | – | – | %.3f | %s | – |" % (name, p["status"], s["time_s"], bound))
                continue
            print("| %s | solved | %.3f | %.3f | %.3f | %.2f | %.2f | %d | %d | %.3f | %.3f | %s | %s |" % (
                name, s["raw_length"], s["length"], s["length"] / s["raw_length"], s["raw_rotation"], s["rotation"],
                s["raw_poses"], s["poses"], s["shorten_time_s"], s["time_s"], bound, ratio_b), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
