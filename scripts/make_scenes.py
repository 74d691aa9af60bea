#!/usr/bin/env python3
"""Generate the tightfit example scenes and their hand-constructed reference routes.

    /usr/bin/python3 scripts/make_scenes.py   # writes examples/scenes/*.json
                                               # and examples/scenes/routes/*.route.json

Deterministic; python3 standard library + numpy only.  Every feasible scene gets a route
(a path file, status "solved", first pose == start, last pose == goal) built geometrically
from the scene's own construction; scripts/check_scenes.py certifies all of them with
tests/oracle/validate_path.py.

Conventions
-----------
* A pose (x, y, theta) maps robot point r to Rot(theta) r + (x, y).
* Robot diameter D = largest distance between two robot vertices (as the checker).
* Clearance c = (narrowest passage width - robot width across it) / D.  A centred route
  therefore keeps c*D/2 from each wall of the narrowest passage.
* Edge count = sum of the obstacle polygons' edges + the boundary polygon's edges.

Two kinds of construction are used:
* "rooms and slots" (peg_slot_*, bend_*, infeasible, fish): rectangles and chamfer
  polygons; the route translates along passage centre lines and rotates in place in rooms.
* "route first, walls from the swept envelope" (wrench, feeder, rail*): the route is fixed
  first (straight runs along a centre line, circular fillets at bends with the robot tangent
  to them, pivots about a wheel for the rail's hump); along the straight runs the walls are
  the exact offset lines at (robot half width + c*D/2); around each bend/pivot ("zone") each
  wall is an x-monotone polyline on the free side of the robot's sampled swept region dilated
  by a disc of radius c*D/2 (a wall above that envelope keeps >= c*D/2 from every sample;
  next to a zone end up to 1/4 of that margin is conceded to sampling noise).  Its vertices
  are placed greedily (Douglas-Peucker) over all zones of both walls until the edge count is
  exactly the target, then lifted to feasibility.  So the narrowest passage is the straight
  run and the elbows are only as roomy as the route needs, plus the same margin.
"""

import json
import math
import os
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "examples", "scenes")
ROUTES = os.path.join(OUT, "routes")

# Table I targets (obstacle edges incl. boundary edges, planner sample points).
TABLE = {
    "wrench": (46, 103, 0.05),
    "feeder": (102, 26, 0.03),
    "rail": (106, 18, 0.03),
    "rail_6": (106, 18, 0.06),
    "rail_2": (106, 18, 0.02),
    "fish": (74, 12, 0.05),
}
FAMILY_CLEARANCES = ["10", "5", "3", "2", "1", "0.5"]   # percent

# metadata collected while building (read by check_scenes.py and the README writer)
META = {}


# ----------------------------------------------------------------------------- geometry


def rot(theta, p):
    c, s = math.cos(theta), math.sin(theta)
    return (c * p[0] - s * p[1], s * p[0] + c * p[1])


def area_centroid(poly):
    a = cx = cy = 0.0
    n = len(poly)
    for i in range(n):
        x0, y0 = poly[i]
        x1, y1 = poly[(i + 1) % n]
        cr = x0 * y1 - x1 * y0
        a += cr
        cx += (x0 + x1) * cr
        cy += (y0 + y1) * cr
    a *= 0.5
    return a, (cx / (6 * a), cy / (6 * a))


def ccw(poly):
    a, _ = area_centroid(poly)
    return list(poly) if a > 0 else list(poly)[::-1]


def centre_robot(poly, digits=3):
    """Shift so the robot frame origin is at the (rounded) area centroid."""
    _, (cx, cy) = area_centroid(poly)
    cx, cy = round(cx, digits), round(cy, digits)
    return ccw([(x - cx, y - cy) for x, y in poly])


def diameter(poly):
    P = np.array(poly)
    d = P[:, None, :] - P[None, :, :]
    return float(np.sqrt((d ** 2).sum(-1)).max())


def rmax(poly):
    return max(math.hypot(x, y) for x, y in poly)


def rect(x0, y0, x1, y1):
    return [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]


def segments_intersect(p1, p2, p3, p4):
    def orient(a, b, c):
        v = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
        return (v > 1e-15) - (v < -1e-15)
    o1, o2, o3, o4 = orient(p1, p2, p3), orient(p1, p2, p4), orient(p3, p4, p1), orient(p3, p4, p2)
    return o1 * o2 < 0 and o3 * o4 < 0


def assert_simple(poly, what):
    n = len(poly)
    assert n >= 3, what
    for i in range(n):
        a, b = poly[i], poly[(i + 1) % n]
        assert a != b, "%s: repeated vertex" % what
        for j in range(i + 2, n):
            if i == 0 and j == n - 1:
                continue
            c, d = poly[j], poly[(j + 1) % n]
            assert not segments_intersect(a, b, c, d), "%s: self-intersection %d %d" % (what, i, j)
    a, _ = area_centroid(poly)
    assert abs(a) > 1e-9, what


def boundary_samples(poly, ds):
    pts = []
    n = len(poly)
    for i in range(n):
        a, b = np.array(poly[i]), np.array(poly[(i + 1) % n])
        k = max(1, int(math.ceil(np.linalg.norm(b - a) / ds)))
        t = np.arange(k)[:, None] / k
        pts.append(a + t * (b - a))
    return np.vstack(pts)


def place(pts, q):
    c, s = math.cos(q[2]), math.sin(q[2])
    P = np.asarray(pts, dtype=float)
    return np.stack([c * P[:, 0] - s * P[:, 1] + q[0], s * P[:, 0] + c * P[:, 1] + q[1]], axis=1)


def pivot_pose(pivot_world, r_pivot, theta):
    """Pose at orientation theta that puts robot point r_pivot at pivot_world."""
    rx, ry = rot(theta, r_pivot)
    return (pivot_world[0] - rx, pivot_world[1] - ry, theta)


# ------------------------------------------------------------------------------ output


def r9(v):
    return round(float(v), 9) + 0.0


def poly_out(poly):
    return [[r9(x), r9(y)] for x, y in poly]


def pose_out(q):
    return [r9(q[0]), r9(q[1]), r9(q[2])]


def edge_count(scene):
    return sum(len(o) for o in scene["obstacles"]) + len(scene.get("boundary") or [])


def write_scene(name, robot, obstacles, boundary, route, tightfit=None, meta=None, start=None,
                goal=None):
    fl = lambda poly: [(float(x), float(y)) for x, y in poly]
    robot, obstacles = fl(robot), [fl(o) for o in obstacles]
    boundary = fl(boundary) if boundary is not None else None
    for i, o in enumerate(obstacles):
        assert_simple(o, "%s obstacle %d" % (name, i))
    assert_simple(robot, name + " robot")
    if boundary is not None:
        assert_simple(boundary, name + " boundary")
    path = [pose_out(q) for q in route] if route else None
    scene = {"name": name, "robot": poly_out(robot), "obstacles": [poly_out(o) for o in obstacles]}
    if boundary is not None:
        scene["boundary"] = poly_out(boundary)
    scene["start"] = path[0] if path else pose_out(start)
    scene["goal"] = path[-1] if path else pose_out(goal)
    if tightfit:
        scene["tightfit"] = tightfit
    os.makedirs(ROUTES, exist_ok=True)
    with open(os.path.join(OUT, name + ".json"), "w") as f:
        json.dump(scene, f, indent=1)
        f.write("\n")
    rpath = os.path.join(ROUTES, name + ".route.json")
    if path:
        with open(rpath, "w") as f:
            json.dump({"status": "solved", "path": path,
                       "stats": {"source": "scripts/make_scenes.py reference route"}}, f)
            f.write("\n")
    elif os.path.exists(rpath):
        os.remove(rpath)
    m = dict(meta or {})
    m.update(edges=edge_count(scene), robot_vertices=len(robot), diameter=diameter(robot),
             feasible=bool(path))
    if name in TABLE:
        assert m["edges"] == TABLE[name][0], "%s: %d edges, want %d" % (name, m["edges"], TABLE[name][0])
    META[name] = m
    return scene


# --------------------------------------------------------------------- robot shapes


def wrench_robot():
    # open-end wrench: long handle, wider head with a slanted open jaw at +x
    raw = [(-3.6, -0.15), (-3.4, -0.3), (1.2, -0.3), (1.6, -0.8), (2.5, -0.8), (3.0, -0.45),
           (3.0, -0.25), (2.2, -0.32), (2.2, 0.32), (3.0, 0.25), (3.0, 0.45), (2.5, 0.8),
           (1.6, 0.8), (1.2, 0.3), (-3.4, 0.3), (-3.6, 0.15)]
    return centre_robot(raw)


def bullet_robot():
    raw = [(-1.0, -0.4), (1.0, -0.4), (1.35, -0.28), (1.6, 0.0), (1.35, 0.28), (1.0, 0.4),
           (-1.0, 0.4)]
    return centre_robot(raw)


def cart_robot():
    # a cart seen from the side: deck on top, two legs with chamfered feet (wheels)
    raw = [(-1.5, -0.5), (-1.4, -0.6), (-1.2, -0.6), (-1.1, -0.5), (-1.1, 0.0), (1.1, 0.0),
           (1.1, -0.5), (1.2, -0.6), (1.4, -0.6), (1.5, -0.5), (1.5, 0.6), (-1.5, 0.6)]
    return centre_robot(raw)


def fish_robot():
    raw = [(1.25, 0.0), (1.0, 0.25), (0.55, 0.42), (0.0, 0.45), (-0.45, 0.33), (-0.8, 0.1),
           (-1.2, 0.42), (-1.05, 0.0), (-1.2, -0.42), (-0.8, -0.1), (-0.45, -0.33), (0.0, -0.45),
           (0.55, -0.42), (1.0, -0.25)]
    return centre_robot(raw)


def y_extent(poly):
    ys = [p[1] for p in poly]
    return min(ys), max(ys)


# ------------------------------------------------------- envelope-built channel walls


class Channel:
    """x-monotone channel between a lower and an upper wall built around a fixed route.

    route: list of poses; kinds[i] describes segment i (route[i] -> route[i+1]):
      ("strip", phi): pure translation of the robot held at orientation phi along a straight
                      section; its swept band is bounded exactly by two lines.
      ("special",):   anything else (rotation, bends); its sweep is sampled.
    analytic(x, side): the nominal wall (offset line of the straight section at x), side +1/-1.
    """

    def __init__(self, robot, route, kinds, gap, analytic, x_lo, x_hi, ds=0.01, hb=0.005,
                 m_special=None, pad=0.3):
        self.robot, self.route, self.kinds = robot, route, kinds
        self.gap, self.analytic = gap, analytic
        self.x_lo, self.x_hi, self.hb = x_lo, x_hi, hb
        self.m = m_special if m_special is not None else gap
        self.tol_end = 0.25 * self.m
        nb = int(math.ceil((x_hi - x_lo) / hb)) + 1
        self.xs = x_lo + hb * np.arange(nb)
        up = np.full(nb, -np.inf)
        lo = np.full(nb, np.inf)
        samples = boundary_samples(robot, ds)
        R = rmax(robot)
        zones = []
        req_up = np.full(nb, -np.inf)
        req_lo = np.full(nb, np.inf)
        for i, kind in enumerate(kinds):
            q0, q1 = route[i], route[i + 1]
            if kind[0] == "strip":
                # translation along the section: the swept region's top (bottom) is the line
                # through the robot's top (bottom) support edge between its copies at both
                # ends, plus the robot's own profile at the two end poses (sampled below)
                phi = kind[1]
                assert abs(q0[2] - phi) < 1e-12 and abs(q1[2] - phi) < 1e-12
                nrm = (-math.sin(phi), math.cos(phi))
                offs = [p[1] for p in robot]   # robot-frame y = offset along the rotated normal
                for side, off, arr in ((1, max(offs), req_up), (-1, min(offs), req_lo)):
                    sup = [p for p in robot if abs(p[1] - off) < 1e-12]
                    xx = np.concatenate([place(sup, q0)[:, 0], place(sup, q1)[:, 0]])
                    sel = (self.xs >= xx.min()) & (self.xs <= xx.max())
                    x = self.xs[sel]
                    c = nrm[0] * q0[0] + nrm[1] * q0[1] + off + side * gap
                    y = (c - nrm[0] * x) / nrm[1]
                    if side > 0:
                        arr[sel] = np.maximum(arr[sel], y)
                    else:
                        arr[sel] = np.minimum(arr[sel], y)
                for q in (q0, q1):
                    P = place(samples, q)
                    b = np.clip(np.round((P[:, 0] - x_lo) / hb).astype(int), 0, nb - 1)
                    np.maximum.at(up, b, P[:, 1])
                    np.minimum.at(lo, b, P[:, 1])
                continue
            L = math.hypot(q1[0] - q0[0], q1[1] - q0[1]) + R * abs(q1[2] - q0[2])
            k = max(1, int(math.ceil(L / ds)))
            xa, xb = np.inf, -np.inf
            for j in range(k + 1):
                t = j / k
                q = tuple(q0[d] + t * (q1[d] - q0[d]) for d in range(3))
                P = place(samples, q)
                b = np.clip(np.round((P[:, 0] - x_lo) / hb).astype(int), 0, nb - 1)
                np.maximum.at(up, b, P[:, 1])
                np.minimum.at(lo, b, P[:, 1])
                xa, xb = min(xa, P[:, 0].min()), max(xb, P[:, 0].max())
            zones.append([xa - pad - self.m, xb + pad + self.m])
        # dilate the sampled envelope by a disc of radius m: the requirement is the upper
        # envelope of discs of radius m around the sampled robot points, so a wall above it
        # keeps a Euclidean distance >= m from each sample (for a straight edge of any slope
        # this is exactly the parallel line at distance m, i.e. the nominal wall)
        kk = int(math.floor(self.m / hb))
        dup = np.full(nb, -np.inf)
        dlo = np.full(nb, np.inf)
        for s in range(-kk, kk + 1):
            hgt = math.sqrt(max(self.m ** 2 - (s * hb) ** 2, 0.0))
            if s >= 0:
                dup[s:] = np.maximum(dup[s:], up[:nb - s] + hgt)
                dlo[s:] = np.minimum(dlo[s:], lo[:nb - s] - hgt)
            else:
                dup[:s] = np.maximum(dup[:s], up[-s:] + hgt)
                dlo[:s] = np.minimum(dlo[:s], lo[-s:] - hgt)
        self.req_up = np.maximum(req_up, dup)
        self.req_lo = np.minimum(req_lo, dlo)
        # merge zones
        zones.sort()
        merged = []
        for z in zones:
            if merged and z[0] <= merged[-1][1]:
                merged[-1][1] = max(merged[-1][1], z[1])
            else:
                merged.append(list(z))
        self.zones = merged
        self.fit_errors = []
        for z in merged:
            assert x_lo < z[0] and z[1] < x_hi, ("zone outside the channel", z, x_lo, x_hi)

    def _zone_state(self, z, side):
        x0, x1 = z
        req = self.req_up if side > 0 else -self.req_lo
        sel = np.nonzero((self.xs > x0 + 2 * self.hb) & (self.xs < x1 - 2 * self.hb)
                         & np.isfinite(req))[0]
        return {"X": self.xs[sel], "Q": req[sel], "vx": [x0, x1], "used": set(),
                "vy": [side * self.analytic(x0, side), side * self.analytic(x1, side)]}

    @staticmethod
    def _candidate(st):
        """Largest deviation |requirement - polyline| (Douglas-Peucker) and its bin."""
        X, Q = st["X"], st["Q"]
        viol = np.abs(Q - np.interp(X, st["vx"], st["vy"]))
        for u in st["used"]:
            viol[max(0, u - 2):u + 3] = -np.inf
        b = int(np.argmax(viol))
        return float(viol[b]), b

    @staticmethod
    def _insert(st, b):
        st["used"].add(b)
        x = float(st["X"][b])
        pos = int(np.searchsorted(st["vx"], x))
        st["vx"].insert(pos, x)
        st["vy"].insert(pos, float(st["Q"][b]))

    def _finish(self, st, side):
        """Lift to feasibility: each segment needs a lift delta_s of both its ends; a vertex
        is lifted by the larger need of its two segments (no cascade).  Zone ends stay fixed
        on the nominal wall (a segment next to one lifts its free end by the needed ratio)."""
        X, Q, vx, vy = st["X"], st["Q"], st["vx"], [float(v) for v in st["vy"]]
        nv = len(vx)
        lift = [0.0] * nv
        for s in range(nv - 1):
            m = (X >= vx[s]) & (X <= vx[s + 1])
            if not m.any():
                continue
            t = (X[m] - vx[s]) / (vx[s + 1] - vx[s])
            viol = Q[m] - (vy[s] + t * (vy[s + 1] - vy[s]))
            if viol.max() <= 1e-9:
                continue
            fixed0, fixed1 = s == 0, s + 1 == nv - 1
            # next to a fixed zone end, violations below tol_end (sampling noise) are accepted:
            # the clearance there is still >= margin - tol_end > 0
            bad = viol > (self.tol_end if (fixed0 or fixed1) else 1e-9)
            if not bad.any():
                continue
            if not fixed0 and not fixed1:
                d = float(viol.max())
                lift[s] = max(lift[s], d)
                lift[s + 1] = max(lift[s + 1], d)
            elif fixed0 and not fixed1:
                lift[s + 1] = max(lift[s + 1], float((viol[bad] / np.maximum(t[bad], 1e-12)).max()))
            elif fixed1 and not fixed0:
                lift[s] = max(lift[s], float((viol[bad] / np.maximum(1 - t[bad], 1e-12)).max()))
            else:
                raise AssertionError("zone without interior vertices is violated")
        vy = [v + d for v, d in zip(vy, lift)]
        line = np.interp(X, vx, vy)
        assert (line - Q).min() >= -self.tol_end - 1e-9, ("requirement violated", (line - Q).min())
        return [(x, side * y) for x, y in zip(vx, vy)]

    def walls(self, total, y_bot, y_top):
        """Both wall chains.  Each is the nominal straight runs between zones and, in the
        zones, an x-monotone polyline; `total` interior vertices in all are placed greedily,
        one at a time, where a polyline deviates most from its requirement."""
        sides = (+1, -1)
        states = [(side, self._zone_state(z, side)) for side in sides for z in self.zones]
        errs = []
        for _ in range(total):
            cands = [self._candidate(st) for _, st in states]
            k = max(range(len(states)), key=lambda i: cands[i][0])
            errs.append(cands[k][0])
            self._insert(states[k][1], cands[k][1])
        self.fit_errors = errs
        chains = {}
        for side in sides:
            pts = [(self.x_lo, self.analytic(self.x_lo, side))]
            for sd, st in states:
                if sd == side:
                    pts.extend(self._finish(st, side))
            pts.append((self.x_hi, self.analytic(self.x_hi, side)))
            chains[side] = pts
        up, lo = chains[1], chains[-1]
        # the channel stays open: upper wall above lower wall everywhere
        xs = self.xs
        gap = np.interp(xs, [p[0] for p in up], [p[1] for p in up]) - \
            np.interp(xs, [p[0] for p in lo], [p[1] for p in lo])
        assert gap.min() > 0
        upper_poly = up + [(self.x_hi, y_top), (self.x_lo, y_top)]
        lower_poly = [(self.x_lo, y_bot), (self.x_hi, y_bot)] + lo[::-1]
        return upper_poly, lower_poly

    def vertex_budget(self, target_edges):
        """Interior zone vertices that give `target_edges` obstacle+boundary edges: boundary
        rectangle 4, two wall polygons closed along the boundary (3 edges each), each chain
        1 + 2*zones edges without interior vertices."""
        n = target_edges - 4 - 6 - 2 * (1 + 2 * len(self.zones))
        assert n >= 0
        return n


def fillet_path(corners, rho, step_deg=1.0):
    """Centre line through `corners` with circular fillets of radius rho at the inner
    corners.  Returns a list of (point, heading, kind) nodes: consecutive nodes are joined by
    straight runs ("strip") or by arc chords ("special")."""
    nodes = [(corners[0], math.atan2(corners[1][1] - corners[0][1], corners[1][0] - corners[0][0]),
              "strip")]
    for i in range(1, len(corners) - 1):
        a, b, c = map(np.array, (corners[i - 1], corners[i], corners[i + 1]))
        h0 = math.atan2(*(b - a)[::-1])
        h1 = math.atan2(*(c - b)[::-1])
        turn = h1 - h0
        d = rho * math.tan(abs(turn) / 2)
        u0, u1 = (b - a) / np.linalg.norm(b - a), (c - b) / np.linalg.norm(c - b)
        t0, t1 = b - d * u0, b + d * u1
        side = 1 if turn > 0 else -1
        centre = t0 + side * rho * np.array([-u0[1], u0[0]])
        nodes.append((tuple(t0), h0, "special"))
        k = max(2, int(math.ceil(abs(math.degrees(turn)) / step_deg)))
        for j in range(1, k):
            h = h0 + turn * j / k
            p = centre + rho * np.array([math.sin(h), -math.cos(h)]) * side
            nodes.append((tuple(p), h, "special"))
        nodes.append((tuple(t1), h1, "strip"))
    return nodes


def polyline_y(corners, x):
    for (x0, y0), (x1, y1) in zip(corners[:-1], corners[1:]):
        if x0 - 1e-12 <= x <= x1 + 1e-12:
            return y0 + (y1 - y0) * (x - x0) / (x1 - x0), math.atan2(y1 - y0, x1 - x0)
    raise ValueError(x)


def centre_line_route(corners, rho, robot, end_gap=0.4, step_deg=1.0):
    """Route along the filleted centre line: the middle of the robot's cross extent rides on
    the centre line, the robot tangent to it.  Returns (route, kinds, pose) where pose(p, h)
    is the robot pose for centre-line point p and heading h."""
    ylo, yhi = y_extent(robot)
    ymid = 0.5 * (ylo + yhi)
    xmin = min(p[0] for p in robot)
    xmax = max(p[0] for p in robot)
    nodes = fillet_path(corners, rho, step_deg)
    sx = corners[0][0] - xmin + end_gap
    gx = corners[-1][0] - xmax - end_gap
    sy, _ = polyline_y(corners, sx)
    gy, _ = polyline_y(corners, gx)

    def pose(p, h):
        ox, oy = rot(h, (0.0, ymid))
        return (p[0] - ox, p[1] - oy, h)

    pts = [((sx, sy), nodes[0][1], "strip")] + nodes[1:] + [((gx, gy), nodes[-1][1], None)]
    route = [pose(p, h) for p, h, _ in pts]
    kinds = []
    for i in range(len(pts) - 1):
        if pts[i][2] == "strip" and abs(pts[i][1] - pts[i + 1][1]) < 1e-12:
            kinds.append(("strip", pts[i][1]))
        else:
            kinds.append(("special",))
    return route, kinds, pose


def track_scene(name, robot, corners, clearance, route, kinds, target_edges, tightfit, meta,
                y_margin=3.0):
    """Channel around a route along the centre-line polyline `corners` (x-monotone)."""
    D = diameter(robot)
    ylo, yhi = y_extent(robot)
    w = yhi - ylo
    gap = 0.5 * clearance * D
    half = 0.5 * w + gap
    x_lo, x_hi = corners[0][0], corners[-1][0]

    def analytic(x, side):
        y, phi = polyline_y(corners, x)
        return y + side * half / math.cos(phi)

    ch = Channel(robot, route, kinds, gap, analytic, x_lo, x_hi, m_special=gap)
    for z0, z1 in zip(ch.zones[:-1], ch.zones[1:]):   # straight runs between zones
        _, pa = polyline_y(corners, z0[1])
        _, pb = polyline_y(corners, z1[0])
        assert abs(pa - pb) < 1e-12, "a straight run between zones crosses a bend"
    ys = [p[1] for p in corners]
    y_bot, y_top = min(ys) - y_margin, max(ys) + y_margin
    upper, lower = ch.walls(ch.vertex_budget(target_edges), y_bot, y_top)
    boundary = rect(x_lo, y_bot, x_hi, y_top)
    meta = dict(meta, clearance=clearance, passage=2 * half, robot_width=w,
                zones=len(ch.zones), last_fit_error=ch.fit_errors[-1])
    write_scene(name, robot, [ccw(upper), ccw(lower)], boundary, route, tightfit, meta)
    return ch, upper, lower


def make_wrench():
    robot = wrench_robot()
    a = math.radians(30)
    x1, x2 = -5.5, 5.5
    y1 = -0.5 * (x2 - x1) * math.tan(a)
    corners = [(-17.0, y1), (x1, y1), (x2, -y1), (17.0, -y1)]
    route, kinds, _ = centre_line_route(corners, 4.0, robot)
    track_scene("wrench", robot, corners, 0.05, route, kinds, TABLE["wrench"][0],
                {"robot_points": 103},
                dict(definition="pipe width in the straight runs (perpendicular to the pipe) "
                                "minus the wrench's head width (its extent across its axis)",
                     hard="long non-convex wrench (open jaw, head 2.7x as wide as the handle) "
                          "in a pipe with 5% clearance and two 30-degree bends; the elbows are "
                          "only as wide as the tangent-following motion needs, so the wrench "
                          "must translate and rotate together, and the middle run is "
                          "not axis-aligned"))


def make_feeder():
    robot = bullet_robot()
    a = math.radians(30)
    run = 4.6
    dy = run * math.tan(a)
    corners = [(-17.0, 0.0)]
    x, y = -17.0 + 5.2, 0.0
    corners.append((x, y))
    for k in range(3):
        x, y = x + run, y - dy
        corners.append((x, y))
        x = x + run if k < 2 else 17.0
        corners.append((x, y))
    shift = -0.5 * (corners[0][1] + corners[-1][1])
    corners = [(cx, cy + shift) for cx, cy in corners]
    route, kinds, _ = centre_line_route(corners, 1.0, robot)
    track_scene("feeder", robot, corners, 0.03, route, kinds, TABLE["feeder"][0],
                {"robot_points": 26},
                dict(definition="track width in the straight runs (perpendicular) minus the "
                                "bullet's body width",
                     hard="bullet-shaped part on a stepped feeder track: three steps = six "
                          "30-degree turns alternating right/left, 3% clearance in every "
                          "straight run; each turn needs a coordinated translate+rotate "
                          "through a barely widened elbow"))


def rail_scene(name, clearance):
    robot = cart_robot()
    # side view: the track climbs a 12-degree ramp to a plateau and comes down again; on the
    # plateau the rail has a hump that only fits between the cart's legs
    s = math.tan(math.radians(12.0))
    yp = 5.5 * s
    corners = [(-20.0, 0.0), (-13.5, 0.0), (-8.0, yp), (8.0, yp), (13.5, 0.0), (20.0, 0.0)]
    shift = -0.5 * yp
    corners = [(x, y + shift) for x, y in corners]
    yp += shift
    route, kinds, pose = centre_line_route(corners, 3.0, robot)
    # find the plateau run (heading 0, y = yp) and replace it by the straddling manoeuvre
    k = next(i for i, kd in enumerate(kinds)
             if kd[0] == "strip" and kd[1] == 0.0 and abs(route[i][1] - route[i + 1][1]) < 1e-12
             and route[i][0] > corners[2][0] - 3 and route[i + 1][0] < corners[3][0] + 3)
    a, b = route[k], route[k + 1]
    bottom = min(p[1] for p in robot)
    feet = sorted(p for p in robot if abs(p[1] - bottom) < 1e-12)
    rear, front = feet[0], feet[-1]          # rear-most and front-most bottom vertices
    phi = math.radians(8.0)
    X1, X2, X3, X4 = -2.3, -0.3, 0.0, 2.5
    man, mk = [pose((X1, yp), 0.0)], []

    def pivot(r, th0, th1, steps=16):
        pw = place([r], man[-1])[0]
        for j in range(1, steps + 1):
            man.append(pivot_pose(pw, r, th0 + (th1 - th0) * j / steps))
            mk.append(("special",))

    def translate(dx):
        q = man[-1]
        man.append((q[0] + dx, q[1], q[2]))
        mk.append(("special",))

    pivot(rear, 0.0, phi)                     # nose up about the rear wheel
    translate(X2 - X1)                        # front wheel over the hump
    pivot(rear, phi, 0.0)                     # front wheel down beyond the hump
    translate(X3 - X2)                        # straddling the hump
    pivot(front, 0.0, -phi)                   # tail up about the front wheel
    translate(X4 - X3)                        # rear wheel over the hump
    pivot(front, -phi, 0.0)                   # rear wheel down
    lv = pose((X4, yp), 0.0)
    assert max(abs(man[-1][i] - lv[i]) for i in range(3)) < 1e-9
    man[-1] = lv
    assert a[0] < man[0][0] and man[-1][0] < b[0]
    route = route[:k + 1] + man + route[k + 1:]
    kinds = kinds[:k] + [("strip", 0.0)] + mk + [("strip", 0.0)] + kinds[k + 1:]
    assert len(kinds) == len(route) - 1
    D = diameter(robot)
    ch, upper, lower = track_scene(
        name, robot, corners, clearance, route, kinds, TABLE[name][0], {"robot_points": 18},
        dict(definition="track height (rail to guide, perpendicular) on the straight parts "
                        "minus the cart's height"))
    lo = [p for p in ccw(lower)]
    hump = max(p[1] for p in lo if corners[2][0] < p[0] < corners[3][0]) - (yp - 0.5 * (
        y_extent(robot)[1] - y_extent(robot)[0]) - 0.5 * clearance * D)
    META[name]["hard"] = (
        "side view: a U-shaped cart (deck, two legs with chamfered wheels) between the rail "
        "(floor) and a guide (ceiling) with %g%% clearance; it must pitch over two 12-degree "
        "slope changes up onto a plateau and two down, and on the plateau the rail has a hump "
        "%.2f high that fits only between the legs: the cart pitches nose-up about its rear "
        "wheel, creeps forward, settles straddling the hump, pitches tail-up about its front "
        "wheel, creeps on and settles (four pivots)" % (100 * clearance, hump))


def make_fish():
    robot = fish_robot()
    D = diameter(robot)
    ylo, yhi = y_extent(robot)
    w = yhi - ylo
    W = w + 0.05 * D
    S, t = 3.0, 1.0                    # room side, wall thickness (corridor length)
    P = S + t
    c = [-P, 0.0, P]                   # room centre coordinates
    E = P + S / 2                      # boundary half size
    assert rmax(robot) < S / 2 - 0.1
    h = W / 2
    obst = []
    # vertical wall lines x = -P/2 (col 0|1) and +P/2 (col 1|2); gaps by row
    for xw, open_rows in ((-P / 2, [1, 2]), (P / 2, [0, 2])):
        y = -E
        for r in open_rows:
            obst.append(rect(xw - t / 2, y, xw + t / 2, c[r] - h))
            y = c[r] + h
        obst.append(rect(xw - t / 2, y, xw + t / 2, E))
    # horizontal wall lines y = -P/2 (row 0|1), +P/2 (row 1|2); gaps by column
    for yw, open_cols in ((-P / 2, [0, 1]), (P / 2, [0, 2])):
        x = -E
        for k in open_cols:
            obst.append(rect(x, yw - t / 2, c[k] - h, yw + t / 2))
            x = c[k] + h
        obst.append(rect(x, yw - t / 2, E, yw + t / 2))
    # chamfer triangles / a rock in room corners (outside every room's rotation disc)
    a = 0.6

    def tri(cx, cy, sx, sy):
        X, Y = cx + sx * S / 2, cy + sy * S / 2
        return ccw([(X, Y), (X - sx * a, Y), (X, Y - sy * a)])

    obst.append(tri(c[1], c[1], 1, 1))      # dead-end rooms get the decoration
    obst.append(tri(c[1], c[0], -1, -1))
    obst.append(tri(c[2], c[0], 1, -1))
    obst.append(tri(c[0], c[2], -1, 1))
    obst.append(tri(c[2], c[2], 1, 1))
    obst.append(tri(c[0], c[0], -1, -1))
    X, Y = c[2] + S / 2, c[0] + S / 2        # rock (quadrilateral) in the dead-end room (2,0)
    obst.append(ccw([(X, Y), (X - 0.7, Y), (X - 0.42, Y - 0.42), (X, Y - 0.7)]))
    boundary = rect(-E, -E, E, E)
    q = [(c[0], c[1], 0.0)]

    def go(x, y):
        q.append((x, y, q[-1][2]))

    def turn(th):
        q.append((q[-1][0], q[-1][1], th))

    turn(math.pi / 2)
    go(c[0], c[2])
    turn(0.0)
    go(c[1], c[2])
    go(c[2], c[2])
    turn(-math.pi / 2)
    go(c[2], c[1])
    turn(0.0)
    meta = dict(clearance=0.05, passage=W, robot_width=w,
                definition="corridor (door) width %.4f, fish width %.4f (body, across its axis)"
                           % (W, w),
                hard="3x3 maze of rooms joined by 5%-clearance doors; the start faces the goal and "
                     "the straight line leads into a three-room dead-end pocket (middle, bottom "
                     "middle, bottom right) whose last room is walled off from the goal room, so "
                     "a greedy search must back out and go round the top; every turn is a "
                     "rotation in a room")
    write_scene("fish", robot, obst, boundary, q, {"robot_points": 12}, meta)


def peg_scene(name, clearance, feasible=True):
    w, L = 1.0, 4.0
    robot = ccw(rect(-L / 2, -w / 2, L / 2, w / 2))
    D = diameter(robot)
    s = w + clearance * D                # slot width
    B = 5.0
    Y = 6.0
    t = 1.0
    left = [(-s / 2, -t / 2), (-s / 2, t / 2), (-B, t / 2), (-B, -t / 2)]
    right = [(s / 2, -t / 2), (B, -t / 2), (B, t / 2), (s / 2, t / 2)]
    boundary = rect(-B, -Y, B, Y)
    yc = -(Y + t / 2) / 2
    start = (-2.5, yc, 0.0)
    goal = (1.5, -yc, math.pi / 2)
    route = None
    if feasible:
        route = [start, (0.0, yc, 0.0), (0.0, yc, math.pi / 2), (0.0, -yc, math.pi / 2), goal]
    pct = ("%g" % (100 * clearance))
    meta = dict(clearance=clearance, passage=s, robot_width=w,
                definition="slot width %.4f, peg width %.4f (its short side)" % (s, w),
                hard=("peg must turn 90 deg in the first chamber, then thread a %s%%-clearance "
                      "slot (wall thickness %.1f)" % (pct, t)) if feasible else
                     "slot 2% narrower than the peg: the horizontal line through the slot's middle "
                     "cuts the peg (when its centre is on it) in a chord >= its width 1.0 > slot "
                     "width, so no path exists; the planner must exhaust and report no_path")
    write_scene(name, robot, [left, right], boundary, route, None, meta, start=start, goal=goal)


def bend_scene(name, clearance):
    w, L = 1.0, 3.5
    robot = ccw(rect(-L / 2, -w / 2, L / 2, w / 2))
    D = diameter(robot)
    W = w + clearance * D
    hw = W / 2
    h = 2.2                # turning room [-h,h]^2, needs > D/2 = 1.82
    A = 4.5                # arm length
    tw = 0.5               # wall thickness outside the room
    ci, co = 0.7, 1.2      # chamfers: inner corners, outer corner
    assert (2 * h - co) / math.sqrt(2) > D / 2 + 0.3
    xl, yt = -h - A, h + A
    inner = [(xl, hw), (-h, hw), (-h, h - ci), (-h + ci, h), (-hw, h), (-hw, yt), (xl, yt)]
    outer = [(xl, -hw), (xl, -h - tw), (h + tw, -h - tw), (h + tw, yt), (hw, yt), (hw, h),
             (h - ci, h), (h, h - ci), (h, -h + co), (h - co, -h), (-h + ci, -h), (-h, -h + ci),
             (-h, -hw)]
    boundary = rect(xl, -h - tw, h + tw, yt)
    sx = xl + L / 2 + 0.3
    start = (sx, 0.0, 0.0)
    goal = (0.0, -sx, math.pi / 2)
    route = [start, (0.0, 0.0, 0.0), (0.0, 0.0, math.pi / 2), goal]
    meta = dict(clearance=clearance, passage=W, robot_width=w,
                definition="corridor width %.4f, bar width %.4f" % (W, w),
                hard="bar (3.5 x 1) must leave a %g%%-clearance corridor, turn 90 deg in the "
                     "chamfered turning room at the corner and enter the perpendicular "
                     "corridor exactly aligned" % (100 * clearance))
    write_scene(name, robot, [ccw(inner), ccw(outer)], boundary, route, None, meta)


def main():
    os.makedirs(ROUTES, exist_ok=True)
    make_wrench()
    make_feeder()
    rail_scene("rail", 0.03)
    rail_scene("rail_6", 0.06)
    rail_scene("rail_2", 0.02)
    make_fish()
    for c in FAMILY_CLEARANCES:
        peg_scene("peg_slot_" + c, float(c) / 100)
    for c in FAMILY_CLEARANCES:
        bend_scene("bend_" + c, float(c) / 100)
    peg_scene("infeasible", -0.02, feasible=False)
    for name, m in META.items():
        print("%-14s edges %4d  robot vertices %3d  clearance %5.1f%%  route %s"
              % (name, m["edges"], m["robot_vertices"], 100 * m["clearance"],
                 "yes" if m["feasible"] else "no (infeasible)"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
