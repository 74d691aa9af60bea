#!/usr/bin/python3
"""Path quality: tightfit's shortened path against its raw cell steps, and a length lower bound.

Usage:
    /usr/bin/python3 scripts/path_quality.py [--tightfit build/tightfit] [--omplapp DIR]
                                             [--time-limit S] [--bound NAME,...] SCENE.json ...

For each scene, runs `tightfit plan SCENE -o ...` (shortening on, the default) and prints one
markdown table row from the path file's stats: raw and shortened length in (x, y, R theta), their
ratio, rotation, poses, the time spent shortening and the whole solve, and, for the scenes named
by --bound, a lower bound of the length of ANY collision-free path (below), with its parts.  With --omplapp DIR, OMPL.app's planar problems (the
.cfg files of DIR) are imported with `tightfit import omplapp` into a temporary folder first and
planned the same way (never written into the repository).

The lower bound.  Paths are polylines in (x, y, theta), theta a real number (the goal's theta is
matched modulo 2 pi, as validate_path matches it); a segment's length is sqrt(dxy^2 + (R dtheta)^2),
R the robot radius (the largest vertex distance from the frame origin).  By Minkowski's inequality
for the 2-vectors (|dxy_i|, R |dtheta_i|), a path's length is at least sqrt(L^2 + (R T)^2), L the
length of the origin's (x, y) path and T = sum |dtheta_i| its total rotation.  So any lower bounds
L_xy <= L and Theta <= T of every collision-free path give the bound sqrt(L_xy^2 + (R Theta)^2).

L_xy.  Let r be the radius of the largest disc centred on the frame origin that lies inside the
robot (0 when the origin is not inside).  Touching is allowed and overlap is not, so at every pose
the origin is at distance >= r from every obstacle and from the outside of the boundary: it stays
in the free space eroded by r, F.  L_xy is the shortest path from the start's to the goal's position
in a superset of F, so it stays a lower bound: shapely's negative buffer approximates the arcs
around convex obstacle corners by chords whose ends lie on the arc (the region cut away is smaller
than the disc), r is shrunk by 1e-9 relative, and the visibility test of a segment is made against
the region grown by 1e-9.  The shortest path in a polygonal region with holes is a polyline through
its vertices: Dijkstra on the visibility graph.

Theta, the rotation the passages force.  F is cut into rooms (its opening by a disc of radius
0.1 R) and corridors (the rest; corridors that touch are merged), each grown by tau = 1e-7 so
that they cover F (checked).  Consider the origin's path.  Each maximal time interval it spends
outside the rooms lies in one corridor C, and begins on a room A and ends on a room B (closed sets).
If A != B: cover C by grid cells of side h = 0.005 R and give each cell its breadth-first level
from the cells that meet A (8-neighbours; the origin moves between cells that touch, so the level
changes by at most 1).  The path starts the interval in a level-0 cell and ends it in a cell that
meets B, of level >= d_B, so it is at some moment in a cell of level d = floor(d_B / 2) (the cut,
used for both directions).  At that moment theta lies in the set I_C of orientations at which a
pose with its origin in a cut cell is not PROVEN to collide.  A pose box (cell x theta interval) is
proven to collide when one point of the robot's boundary (its vertices and points every 0.02 R
along its edges) lies, for every pose of the box, strictly inside (margin 1e-9) a convex obstacle
or strictly outside a convex boundary: the rotated point's x and y ranges over the theta interval
are exact (cos over an interval: its ends and the multiples of pi inside), added to the cell's
ranges, and the resulting box is tested against the obstacle's half-planes.  A point of the
robot's boundary inside an obstacle's interior makes the interiors overlap, so the pose is a
collision.  Theta intervals proven at 10 degrees are proven for their parts; the others are split
into 1 degree and then 0.1 degree intervals and tried again; non-convex obstacles prove nothing (a
weaker, still valid bound).  So the rooms visited, in order, form a walk from a room holding the
start to one holding the goal; each step between different rooms through a corridor constrains
theta to I_C at some moment, in order of time, and rooms that touch are joined without a
constraint.  The least total rotation that meets such a sequence of interval constraints is found
by moving theta, at each constraint, to the nearest point of one of the interval's lifts theta +
2 pi m (for a fixed sequence of intervals this lazy move is optimal: the least cost of ending at x
stays of the form c + |x - s|); Dijkstra over (room, theta) finds the least over all walks and
choices of lift, ending at the goal's theta modulo 2 pi.  Walks that turn more than 4 pi are cut:
the bound is the least of that search and 4 pi.  Theta is then at least |theta_goal - theta_start|
(mod 2 pi) as well.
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

import numpy as np
from shapely.geometry import LineString, Point, Polygon, box
from shapely.ops import unary_union
from shapely.prepared import prep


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


TWO_PI = 2.0 * math.pi


def convex_halfplanes(ring):
    """Outward unit normals n and offsets d of a convex polygon (n.q <= d inside), or None if not convex."""
    pts = [tuple(p) for p in ring]
    if pts[0] == pts[-1]:
        pts = pts[:-1]
    area = sum(pts[i][0] * pts[(i + 1) % len(pts)][1] - pts[(i + 1) % len(pts)][0] * pts[i][1] for i in range(len(pts)))
    if area < 0:
        pts = pts[::-1]
    n = len(pts)
    normals = []
    for i in range(n):
        (ax, ay), (bx, by), (cx, cy) = pts[i], pts[(i + 1) % n], pts[(i + 2) % n]
        if (bx - ax) * (cy - by) - (by - ay) * (cx - bx) < 0:
            return None  # a reflex vertex
        ex, ey = bx - ax, by - ay
        ln = math.hypot(ex, ey)
        if ln == 0:
            continue
        nx, ny = ey / ln, -ex / ln
        normals.append((nx, ny, nx * ax + ny * ay))
    return np.array(normals)


def robot_samples(robot, spacing):
    pts = []
    for i, a in enumerate(robot):
        b = robot[(i + 1) % len(robot)]
        k = max(1, math.ceil(math.dist(a, b) / spacing))
        for j in range(k):
            pts.append((a[0] + (b[0] - a[0]) * j / k, a[1] + (b[1] - a[1]) * j / k))
    return np.array(pts)


def rotated_ranges(pts, lo, hi):
    """Exact ranges over theta in [lo_k, hi_k] (hi - lo < pi) of the rotated points' x and y offsets."""
    rho = np.hypot(pts[:, 0], pts[:, 1])[None, :]
    alpha = np.arctan2(pts[:, 1], pts[:, 0])[None, :]
    a = lo[:, None] + alpha
    b = hi[:, None] + alpha

    def cos_range(a, b):
        ca, cb = np.cos(a), np.cos(b)
        mn, mx = np.minimum(ca, cb), np.maximum(ca, cb)
        # cos = 1 at 2 pi m, -1 at pi + 2 pi m
        has_max = np.floor(b / TWO_PI) >= np.ceil(a / TWO_PI)
        has_min = np.floor((b - math.pi) / TWO_PI) >= np.ceil((a - math.pi) / TWO_PI)
        return np.where(has_min, -1.0, mn), np.where(has_max, 1.0, mx)

    xmn, xmx = cos_range(a, b)
    ymn, ymx = cos_range(a - math.pi / 2, b - math.pi / 2)  # sin t = cos(t - pi/2)
    return rho * xmn, rho * xmx, rho * ymn, rho * ymx


class Prover:
    """Proves that every pose with its origin in an axis-aligned cell and theta in an interval collides:
    some point of the robot's boundary lies strictly inside a convex obstacle, or strictly outside a
    convex boundary, for all such poses (interval bounds of the rotated point; margin 1e-9)."""

    def __init__(self, scene, spacing):
        self.pts = robot_samples(scene["robot"], spacing)
        self.R = max(math.hypot(x, y) for x, y in scene["robot"])
        self.obstacles = []
        for o in scene["obstacles"]:
            hp = convex_halfplanes(o)
            if hp is not None:
                self.obstacles.append((Polygon(o).bounds, hp))
        self.boundary = convex_halfplanes(scene["boundary"]) if scene.get("boundary") else None
        self.margin = 1e-9

    def proven(self, cell, lo, hi):
        """cell = (x0, y0, x1, y1); lo, hi: arrays of theta intervals.  Boolean array: all poses collide."""
        x0, y0, x1, y1 = cell
        xmn, xmx, ymn, ymx = rotated_ranges(self.pts, lo, hi)
        cx = 0.5 * (x0 + x1) + 0.5 * (xmn + xmx)
        cy = 0.5 * (y0 + y1) + 0.5 * (ymn + ymx)
        hx = 0.5 * (x1 - x0) + 0.5 * (xmx - xmn)
        hy = 0.5 * (y1 - y0) + 0.5 * (ymx - ymn)
        out = np.zeros(len(lo), dtype=bool)
        reach = self.R + (x1 - x0) + (y1 - y0)
        for (bx0, by0, bx1, by1), hp in self.obstacles:
            if bx0 > x1 + reach or bx1 < x0 - reach or by0 > y1 + reach or by1 < y0 - reach:
                continue
            inside = np.ones(cx.shape, dtype=bool)
            for nx, ny, d in hp:
                inside &= nx * cx + ny * cy + abs(nx) * hx + abs(ny) * hy < d - self.margin
            out |= inside.any(axis=1)
        if self.boundary is not None:
            for nx, ny, d in self.boundary:
                out |= (nx * cx + ny * cy - abs(nx) * hx - abs(ny) * hy > d + self.margin).any(axis=1)
        return out

    def allowed(self, cell, splits=(36, 10, 10)):
        """Theta bins of [0, 2 pi), of width 2 pi / prod(splits), not proven colliding: bins proven at
        a coarse level are proven for all their sub-bins, the others are split and tried again."""
        width = TWO_PI / splits[0]
        lo = np.arange(splits[0]) * width
        lo = lo[~self.proven(cell, lo, lo + width)]
        for k in splits[1:]:
            width /= k
            lo = (lo[:, None] + np.arange(k)[None, :] * width).ravel()
            if len(lo):
                lo = lo[~self.proven(cell, lo, lo + width)]
        return lo, width

def pieces(region, neck):
    """Rooms (the opening of `region` by a disc of radius `neck`) and corridors (the rest), as lists
    of polygons."""
    def parts(g):
        if g.is_empty:
            return []
        return [g] if g.geom_type == "Polygon" else [p for p in g.geoms if p.geom_type == "Polygon"]
    opened = region.buffer(-neck, resolution=16).buffer(neck, resolution=16).intersection(region)
    rooms = parts(opened)
    return rooms, parts(region.difference(opened))


def intervals_from_bins(lo, width):
    """Closed intervals (a, b) of [0, 2 pi] covering the bins [lo_i, lo_i + width]."""
    if len(lo) == 0:
        return []
    ks = np.sort(np.unique(np.round(lo / width).astype(np.int64)))
    out = []
    start = prev = ks[0]
    for k in ks[1:]:
        if k != prev + 1:
            out.append((start * width, (prev + 1) * width))
            start = k
        prev = k
    out.append((start * width, (prev + 1) * width))
    return out


def cut_cells(corridor, room_a, room_b, h, tau):
    """Grid cells (size h) meeting the corridor, BFS levels (8-neighbours) from the cells meeting room_a;
    returns the cells of level floor(d_b / 2), d_b the smallest level of a cell meeting room_b."""
    gc = prep(corridor.buffer(tau))
    ga, gb = prep(room_a.buffer(tau)), prep(room_b.buffer(tau))
    x0, y0, x1, y1 = corridor.buffer(tau).bounds
    nx, ny = math.ceil((x1 - x0) / h), math.ceil((y1 - y0) / h)
    cells = {}
    for i in range(nx):
        for j in range(ny):
            c = box(x0 + i * h, y0 + j * h, x0 + (i + 1) * h, y0 + (j + 1) * h)
            if gc.intersects(c):
                cells[(i, j)] = c
    level = {}
    frontier = [k for k, c in cells.items() if ga.intersects(c)]
    for k in frontier:
        level[k] = 0
    while frontier:
        nxt = []
        for (i, j) in frontier:
            for di in (-1, 0, 1):
                for dj in (-1, 0, 1):
                    q = (i + di, j + dj)
                    if q in cells and q not in level:
                        level[q] = level[(i, j)] + 1
                        nxt.append(q)
        frontier = nxt
    at_b = [level[k] for k, c in cells.items() if k in level and gb.intersects(c)]
    if not at_b:
        return None
    d = min(at_b) // 2
    return [cells[k].bounds for k in cells if level.get(k) == d]


def lift(intervals, lo, hi):
    """The intervals + 2 pi m that meet [lo, hi]."""
    out = []
    for m in range(math.floor((lo - TWO_PI) / TWO_PI), math.ceil(hi / TWO_PI) + 1):
        for a, b in intervals:
            if b + m * TWO_PI >= lo and a + m * TWO_PI <= hi:
                out.append((a + m * TWO_PI, b + m * TWO_PI))
    return out


def min_rotation(scene, region, r_neck, h, spacing, splits=(36, 10, 10), log=None):
    """A lower bound of the total rotation of any collision-free path (see path_quality's docstring)."""
    R = max(math.hypot(x, y) for x, y in scene["robot"])
    tau = 1e-7 * max(1.0, math.sqrt(region.area))
    rooms, corridors = pieces(region, r_neck)
    grown_rooms = [prep(p.buffer(tau)) for p in rooms]
    # Grown corridors that meet are one corridor: the origin can pass from one to the other.
    grown = unary_union([p.buffer(tau) for p in corridors])
    grown_corr = [] if grown.is_empty else [grown] if grown.geom_type == "Polygon" else list(grown.geoms)
    corridors = grown_corr
    cover = unary_union([p.buffer(tau) for p in rooms] + grown_corr)
    if not cover.buffer(tau).contains(region):
        raise RuntimeError("rooms and corridors do not cover the free space")
    s, g = scene["start"], scene["goal"]
    start_rooms = [i for i, p in enumerate(grown_rooms) if p.intersects(Point(s[0], s[1]))]
    goal_rooms = [i for i, p in enumerate(grown_rooms) if p.intersects(Point(g[0], g[1]))]
    if not start_rooms or not goal_rooms:
        return 0.0
    # Room graph: direct contacts (no constraint) and corridor crossings (a constraint each).
    edges = {i: [] for i in range(len(rooms))}
    for i in range(len(rooms)):
        for j in range(len(rooms)):
            if i != j and grown_rooms[i].intersects(rooms[j].buffer(tau)):
                edges[i].append((j, None))
    prover = Prover(scene, spacing)
    for ci, c in enumerate(corridors):
        gc = prep(grown_corr[ci])
        touching = [i for i in range(len(rooms)) if gc.intersects(rooms[i].buffer(tau))]
        for ia, a in enumerate(touching):
            for b in touching[ia + 1:]:
                # One cut serves both directions: a crossing from b to a passes it too.
                cut = cut_cells(c, rooms[a], rooms[b], h, tau)
                if not cut:
                    edges[a].append((b, None))
                    edges[b].append((a, None))
                    continue
                allowed = set()
                width = TWO_PI / math.prod(splits)
                for cell in cut:
                    lo, width = prover.allowed(cell, splits)
                    allowed.update(np.round(lo / width).astype(np.int64).tolist())
                iv = intervals_from_bins(np.array(sorted(allowed), dtype=float) * width, width)
                if log:
                    log("corridor %d between rooms %d and %d: %d cut cells, allowed theta %s" % (
                        ci, a, b, len(cut), ", ".join("[%.3f, %.3f]" % v for v in iv)))
                edges[a].append((b, iv))
                edges[b].append((a, iv))
    # Dijkstra over (room, theta): entering a constraint set, theta moves to the nearest point of one
    # of its intervals (lazy clipping is optimal for a fixed sequence of intervals).
    cap = 2.0 * TWO_PI
    t0 = s[2]
    best = {}
    heap = [(0.0, t0, i) for i in start_rooms]
    answer = cap
    while heap:
        cost, th, room = heapq.heappop(heap)
        if cost >= answer:
            break
        key = (room, round(th, 12))
        if key in best:
            continue
        best[key] = cost
        if room in goal_rooms:
            dg = abs(math.remainder(g[2] - th, TWO_PI))
            answer = min(answer, cost + dg)
        for nb, iv in edges[room]:
            if iv is None:
                cands = [th]
            else:
                cands = []
                for a, b in lift(iv, t0 - cap, t0 + cap):
                    cands.append(min(max(th, a), b))
            for t2 in cands:
                c2 = cost + abs(t2 - th)
                if c2 < answer and (nb, round(t2, 12)) not in best:
                    heapq.heappush(heap, (c2, t2, nb))
    return answer


def lower_bound(scene, log=None):
    """(bound, r, L_xy, Theta): the length bound sqrt(L_xy^2 + (R Theta)^2) of the docstring."""
    R = robot_radius(scene["robot"])
    r = inscribed_radius_at_origin(scene["robot"])
    region = eroded_free_space(scene, r)
    lxy = shortest_xy(region, tuple(scene["start"][:2]), tuple(scene["goal"][:2]))
    theta = min_rotation(scene, region, 0.1 * R, 0.005 * R, 0.02 * R, log=log)
    return math.hypot(lxy, R * theta), r, lxy, theta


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
                lb, _, lxy, theta = lower_bound(scene)
                bound = "%.3f (L_xy %.3f, Theta %.3f)" % (lb, lxy, theta)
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
