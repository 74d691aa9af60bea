#!/usr/bin/python3
"""Scenes that look like users' scenes, each built around a certified witness route.

    /usr/bin/python3 scripts/make_user_scenes.py --shipped [--out DIR]  # examples/scenes/ (fixed)
    /usr/bin/python3 scripts/make_user_scenes.py --out DIR --seed N --count K [--kinds ...]
                                                 [--check] [--tightfit build/tightfit]

--shipped writes the corpus scenes (curved_rail_<c>, keyhole_<c>, maze, open_room) and their
witness routes (routes/<name>.route.json) into examples/scenes/, deterministically.
--out writes K new variants of every kind in --kinds (default: all four) into DIR, their
parameters drawn from --seed: clearance, arc radius and angle, robot vertex count, arc edge
count, maze size, room size, obstacle count... are all varied, so the variants are scenes nobody
tuned the planner on.  --check then certifies every witness route with the independent checker
(tests/oracle/validate_path.py) and, with --tightfit, with `tightfit validate`.

Kinds (all lengths are in scene units; D = the robot's diameter, the largest distance between
two robot vertices; clearance c = (narrowest passage - robot width across it) / D, so a centred
route keeps c*D/2 = g from each wall; examples/scenes/README.md has the pictures in words):

* curved_rail: a U-shaped cart (an annular-sector body with a curved slot, 4k+4-2e vertices)
  must slide onto a free-standing curved rail (an annular sector whose two long sides are arcs
  of n edges each) and along it until the rail's end nearly reaches the slot's bottom.  The
  slot is g wider than the rail on each side.  Every arc is a polygon on one common angular
  grid, its vertices placed so that the rail lies inside its nominal band and the slot's walls
  outside theirs (chords tangent to the nominal circle on the side that must stay free), so a
  concentric cart keeps exactly g from the rail at every angle on the grid.  The witness
  slides the cart about the rail's centre in steps of a quarter grid step (the straight-line
  interpolation between two poses leaves the circle by at most |C| (1 - cos(step/2)) < g/50).
* keyhole: a key (bow, shaft, slanted bits, pointed tip; about 30 vertices) in a room above a
  lock block must go down a straight slot into a round cavity (a polygon of n edges
  circumscribing the circle of radius R_key + g, R_key = the key's swing radius about its
  rotation point), turn 90 degrees in it and leave through a slot to the side into a second
  room.  Both slots are the key's width + c*D wide; the rooms are connected only through the
  lock.
* maze: a perfect grid maze (randomized depth-first search from the seed) whose corridors are
  the robot's width + c*D wide (c = 15 % unless given); an L-shaped robot crosses it from a
  2x2-cell room in one corner to a 2x2-cell room in the opposite corner, where it must turn to
  the goal orientation.  The witness runs cell centre to cell centre at a fixed orientation.
* open_room: a square room at least 50 robot diameters across with scattered random polygons;
  the start and goal are near opposite corners and the straight line between them is blocked.
  The witness is a polyline through random waypoints (pure translations, rotations in place);
  every obstacle keeps at least `margin` from the robot's swept region along it.

Each scene carries a top-level "corpus" object (tightfit and the checker ignore unknown
top-level keys) that states its family, parameters, edge count, robot vertex count, clearance
and "tight_poses": poses on the witness where the robot can move exactly g across the passage
("across" is that direction) and no further; scripts/check_scenes.py checks all of these.
"""

import argparse
import json
import math
import os
import random
import subprocess
import sys

import numpy as np
from shapely.geometry import Polygon, box
from shapely.ops import unary_union

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from make_scenes import area_centroid, assert_simple, ccw, diameter, poly_out, pose_out, r9  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENES = os.path.join(ROOT, "examples", "scenes")
CHECKER = os.path.join(ROOT, "tests", "oracle", "validate_path.py")
SHIPPED_CLEARANCES = ["10", "5", "2", "1", "0.5"]   # percent
KINDS = ("curved_rail", "keyhole", "maze", "open_room")


# ----------------------------------------------------------------------------- geometry


def rot(theta, p):
    c, s = math.cos(theta), math.sin(theta)
    return (c * p[0] - s * p[1], s * p[0] + c * p[1])


def placed(robot, q):
    """The robot polygon placed at pose q (a list of points)."""
    c, s = math.cos(q[2]), math.sin(q[2])
    return [(c * x - s * y + q[0], s * x + c * y + q[1]) for x, y in robot]


def pose_for(anchor_robot, anchor_world, theta):
    """The pose at orientation theta that puts robot-frame point anchor_robot at anchor_world."""
    ax, ay = rot(theta, anchor_robot)
    return (anchor_world[0] - ax, anchor_world[1] - ay, theta)


def turn_about(anchor_robot, anchor_world, th0, th1, max_dev):
    """Poses (th0 excluded, th1 included) that turn the robot about anchor_robot held at
    anchor_world.  Poses are joined by straight lines in (x, y, theta), so between two of them
    the anchor leaves its place by |anchor_robot| (1 - cos(step / 2)); steps keep that below
    max_dev."""
    r = math.hypot(*anchor_robot)
    step = math.pi / 8
    while r * (1 - math.cos(step / 2)) > max_dev:
        step /= 2
    k = max(1, int(math.ceil(abs(th1 - th0) / step)))
    return [pose_for(anchor_robot, anchor_world, th0 + (th1 - th0) * j / k) for j in range(1, k + 1)]


def centred(poly):
    """Shift so the robot frame origin is the (rounded) area centroid; returns (robot, shift)."""
    _, (cx, cy) = area_centroid(poly)
    cx, cy = round(cx, 3), round(cy, 3)
    return ccw([(x - cx, y - cy) for x, y in poly]), (cx, cy)


def polar(r, phi):
    return (r * math.cos(phi), r * math.sin(phi))


def swing_centre(robot, y):
    """The point (x, y) on the horizontal line y that minimises the largest distance to a robot
    vertex (ternary search: that distance is convex in x); returns (point, radius)."""
    P = np.array(robot)

    def f(x):
        return float(np.sqrt(((P - (x, y)) ** 2).sum(1)).max())

    lo, hi = float(P[:, 0].min()), float(P[:, 0].max())
    for _ in range(200):
        m1, m2 = lo + (hi - lo) / 3, hi - (hi - lo) / 3
        if f(m1) < f(m2):
            hi = m2
        else:
            lo = m1
    x = 0.5 * (lo + hi)
    return (x, y), f(x)


def edge_count(obstacles, boundary):
    return sum(len(o) for o in obstacles) + len(boundary)


def rings_of(geom):
    """Exterior rings (without the closing point) of a (Multi)Polygon without holes."""
    parts = [geom] if geom.geom_type == "Polygon" else list(geom.geoms)
    out = []
    for p in parts:
        assert len(p.interiors) == 0, "an obstacle with a hole"
        out.append(ccw(list(p.exterior.coords)[:-1]))
    return out


def min_distance_along(robot, route, obstacles, boundary, step):
    """Smallest distance from the placed robot to the obstacles and the boundary ring, sampled
    along the route with at most `step` of motion (|dp| + R |dtheta|) between samples.  The
    generator uses it to reject bad constructions early; the certification is the checkers'."""
    R = max(math.hypot(x, y) for x, y in robot)
    walls = unary_union([Polygon(o) for o in obstacles] + [Polygon(boundary).exterior])
    inside = Polygon(boundary)
    best = math.inf
    for q0, q1 in zip(route[:-1], route[1:]):
        L = math.hypot(q1[0] - q0[0], q1[1] - q0[1]) + R * abs(q1[2] - q0[2])
        k = max(1, int(math.ceil(L / step)))
        for j in range(k + 1):
            t = j / k
            q = tuple(q0[d] + t * (q1[d] - q0[d]) for d in range(3))
            rp = Polygon(placed(robot, q))
            if not inside.contains(rp):
                return -1.0
            d = rp.distance(walls)
            if d == 0.0 and rp.intersection(walls).area > 0:
                return -1.0
            best = min(best, d)
    return best


# ------------------------------------------------------------------------------ output


def write_scene(out_dir, name, robot, obstacles, boundary, route, corpus):
    """Writes DIR/<name>.json and DIR/routes/<name>.route.json (coordinates rounded to 1e-9, as
    the other example scenes) and returns the scene dict as written."""
    # rounded first (as written), then checked: what tightfit reads is what is counted
    rounded = lambda poly: drop_collinear([(r9(x), r9(y)) for x, y in poly])
    robot, boundary = rounded(robot), rounded(boundary)
    obstacles = [rounded(o) for o in obstacles]
    for i, o in enumerate(obstacles):
        assert_simple(o, "%s obstacle %d" % (name, i))
    assert_simple(robot, name + " robot")
    assert_simple(boundary, name + " boundary")
    path = [pose_out(q) for q in route]
    corpus = dict(corpus)
    corpus["edges"] = edge_count(obstacles, boundary)
    corpus["robot_vertices"] = len(robot)
    corpus["diameter"] = r9(diameter(robot))
    corpus["route_poses"] = len(path)
    corpus["generator"] = "scripts/make_user_scenes.py"
    scene = {"name": name, "robot": poly_out(robot), "obstacles": [poly_out(o) for o in obstacles],
             "boundary": poly_out(boundary), "start": path[0], "goal": path[-1], "corpus": corpus}
    os.makedirs(os.path.join(out_dir, "routes"), exist_ok=True)
    with open(os.path.join(out_dir, name + ".json"), "w") as f:
        json.dump(scene, f, indent=1)
        f.write("\n")
    with open(os.path.join(out_dir, "routes", name + ".route.json"), "w") as f:
        json.dump({"status": "solved", "path": path,
                   "stats": {"source": "scripts/make_user_scenes.py witness route"}}, f)
        f.write("\n")
    return scene


def tight(pose, across):
    n = math.hypot(across[0], across[1])
    return {"pose": pose_out(pose), "across": [r9(across[0] / n), r9(across[1] / n)]}


# --------------------------------------------------------------------------- curved rail


def cart_polygon(R0, R1, R2, R3, beta, k, e, delta):
    """The U-shaped cart in polar coordinates about its arc centre (the origin here): body
    r in [R0, R3], phi in [-beta, beta]; slot r in [R1, R2], phi in [-beta + e*delta, beta],
    open at phi = +beta.  The slot's outer wall has its vertices at R2 / cos(delta/2), so its
    chords stay outside the circle R2; every other arc has its vertices on its circle."""
    grid = [-beta + j * delta for j in range(k + 1)]
    slot = grid[e:]
    R2v = R2 / math.cos(delta / 2)
    pts = [polar(R3, a) for a in grid]                 # outer side, -beta -> beta
    pts += [polar(R2v, a) for a in reversed(slot)]     # outer leg tip, slot's outer wall
    pts += [polar(R1, a) for a in slot]                # slot bottom, slot's inner wall
    pts += [polar(R0, a) for a in reversed(grid)]      # inner leg tip, inner side
    return pts


def curved_rail(name, clearance, rail_radius=6.0, rail_width=0.5, leg=0.35, cart_angle=50.0,
                cart_segments=15, base_steps=2, rail_segments=50, approach_turn=0.6,
                approach=1.2):
    """Builds a curved-rail scene (see the module docstring); returns write_scene's arguments."""
    beta = math.radians(cart_angle) / 2
    k, e, n = cart_segments, base_steps, rail_segments
    delta = 2 * beta / k
    a, b = rail_radius - rail_width / 2, rail_radius + rail_width / 2
    # D depends on g (the slot widens the cart) and g = c D / 2: iterate to the fixed point
    g = 0.0
    for _ in range(60):
        shape = cart_polygon(a - g - leg, a - g, b + g, b + g + leg, beta, k, e, delta)
        g = 0.5 * clearance * diameter(shape)
    robot, shift = centred(shape)
    arc_centre = (-shift[0], -shift[1])                # the cart's arc centre in the robot frame
    g = 0.5 * clearance * diameter(robot)
    # the rail: phi in [phi_a, phi_a + n delta]; the inner side's vertices at a / cos(delta/2)
    # keep its chords outside the circle a
    phi_a = 0.0
    rail_out = [polar(b, phi_a + j * delta) for j in range(n + 1)]
    rail_in = [polar(a / math.cos(delta / 2), phi_a + j * delta) for j in range(n, -1, -1)]
    rail = ccw(rail_out + rail_in)
    # cart at rail angle psi: the cart's own angle phi maps to psi + phi.  The slot's vertices
    # lie on the rail's grid when psi - beta + e delta = phi_a + delta/2 (mod delta).
    def on_grid(psi):
        base = phi_a + delta / 2 + beta - e * delta
        return base + round((psi - base) / delta) * delta

    def concentric(psi):
        return pose_for(arc_centre, (0.0, 0.0), psi)

    # goal: the rail's end a quarter of the leg thickness (and at least 2 g) short of the slot's
    # bottom; before the slide the leg tips are `approach_gap` short of the rail's end
    end_gap = max(2 * g, 0.25 * leg) / rail_radius
    psi_goal = on_grid(phi_a + beta - e * delta - end_gap - delta / 2)
    while psi_goal - beta + e * delta > phi_a - end_gap:
        psi_goal -= delta
    approach_gap = 0.4 / rail_radius
    psi_pre = on_grid(phi_a - beta - approach_gap - delta / 2)
    while psi_pre + beta > phi_a - approach_gap:
        psi_pre -= delta
    steps = int(math.ceil((psi_goal - psi_pre) / (delta / 4)))
    slide = [concentric(psi_pre + (psi_goal - psi_pre) * j / steps) for j in range(steps + 1)]
    # the approach: the cart backs away from the rail's end along its tangent, turned
    pre = slide[0]
    tx, ty = math.sin(psi_pre), -math.cos(psi_pre)     # away from the rail (decreasing angle)
    D = diameter(robot)
    back = (pre[0] + approach * D * tx, pre[1] + approach * D * ty, pre[2])
    start = (back[0], back[1], pre[2] + approach_turn)
    route = [start, back] + slide
    pts = rail + [p for q in route for p in placed(robot, q)]
    xs, ys = [p[0] for p in pts], [p[1] for p in pts]
    m = 0.3 * D
    boundary = ccw([(min(xs) - m, min(ys) - m), (max(xs) + m, min(ys) - m),
                    (max(xs) + m, max(ys) + m), (min(xs) - m, max(ys) + m)])
    corpus = {
        "family": "curved_rail", "clearance": clearance, "gap": r9(g),
        "params": {"rail_radius": rail_radius, "rail_width": rail_width, "leg": leg,
                   "cart_angle_deg": cart_angle, "cart_segments": k, "base_steps": e,
                   "rail_segments": n, "rail_angle_deg": r9(math.degrees(n * delta)),
                   "slide_deg": r9(math.degrees(psi_goal - psi_pre))},
        "arc_edges": 2 * n,
        "passage": "the cart's slot (radial width %.6f) around the rail (radial width %.6f)"
                   % (rail_width + 2 * g, rail_width),
        "tight_poses": [tight(route[-1], (math.cos(psi_goal), math.sin(psi_goal)))],
    }
    return name, robot, [rail], boundary, route, corpus


# ------------------------------------------------------------------------------ keyhole


KEY = dict(bow_radius=0.36, bow_vertices=16, shaft_half=0.11, bow_centre=-1.05, shaft_end=1.55,
           tip=0.16, bits=((0.2, 0.28, 0.15), (0.62, 0.26, 0.1), (1.0, 0.3, 0.17)))


def key_polygon(bow_radius, bow_vertices, shaft_half, bow_centre, shaft_end, tip, bits):
    """A key with its axis along +x: a bow (a polygon on a circle, with a vertex at its top and
    bottom so that its width is exactly 2 bow_radius), a shaft with slanted bits hanging below
    it (each bit: (x start, length, depth)), and a pointed tip."""
    rb, hw = bow_radius, shaft_half
    a0 = math.asin(hw / rb)
    # the bow's arc from a0 to 2 pi - a0, with vertices at pi/2 and 3 pi/2 among them
    na = max(2, (bow_vertices - 2) // 2)
    upper = [a0 + (math.pi / 2 - a0) * j / (na // 2) for j in range(na // 2)]
    upper += [math.pi / 2 + (math.pi - math.pi / 2) * j / (na - na // 2) for j in range(na - na // 2)]
    angles = upper + [math.pi] + [2 * math.pi - u for u in reversed(upper)]
    pts = [(bow_centre + rb * math.cos(t), rb * math.sin(t)) for t in angles]
    for x0, length, depth in bits:
        s = 0.25 * length
        pts += [(x0, -hw), (x0 + s, -hw - depth), (x0 + length - s, -hw - depth), (x0 + length, -hw)]
    pts += [(shaft_end, -hw), (shaft_end + tip, 0.0), (shaft_end, hw)]
    return pts


def keyhole(name, clearance, ring_edges=128, wall=1.0, key=None, start_theta=0.0,
            goal_theta=0.0, room_margin=0.35):
    """Builds a keyhole scene (see the module docstring); returns write_scene's arguments."""
    key_params = dict(KEY, **(key or {}))
    shape = key_polygon(**key_params)
    robot, shift = centred(shape)
    ys = [p[1] for p in robot]
    width = max(ys) - min(ys)
    # the tight poses put the bow in the middle of a slot: it must be what sets the key's width
    assert abs(width - 2 * key_params["bow_radius"]) < 1e-9, "the bow is not the widest part"
    D = diameter(robot)
    g = 0.5 * clearance * D
    w = width + clearance * D                          # both slots
    pivot, R = swing_centre(robot, 0.5 * (max(ys) + min(ys)))
    Rc = R + g                                         # the cavity's inscribed circle
    half = 0.5 * w
    ysb = math.sqrt(Rc * Rc - half * half)            # where a slot wall meets the circle
    H = Rc + max(wall, 2 * max(ys) + 0.3)              # the lock block is [-H, H]^2
    room = 2 * R + 2 * room_margin                     # the rooms' depth
    s = 0.5                                            # the solid corner between the rooms
    B = (-H, -H, H + room, H + room)                   # the boundary rectangle
    ring = [polar(Rc / math.cos(math.pi / ring_edges), (j + 0.5) * 2 * math.pi / ring_edges)
            for j in range(ring_edges)]
    free = unary_union([
        Polygon(ring),
        box(-half, 0.0, half, H), box(0.0, -half, H, half),              # the two slots
        box(-H, H, H - s, H + room), box(H, -H, H + room, H - s)])       # the two rooms
    solid = box(*B).difference(free)
    obstacles = rings_of(solid)
    boundary = ccw([(B[0], B[1]), (B[2], B[1]), (B[2], B[3]), (B[0], B[3])])
    # the witness: (pivot position, theta) waypoints
    down, right = -math.pi / 2, 0.0
    xmax = max(p[0] for p in robot) - pivot[0]         # tip side, from the pivot
    xmin = pivot[0] - min(p[0] for p in robot)         # bow side
    top_c = (0.5 * (-H + H - s), H + 0.5 * room)       # the top room's centre
    above = (0.0, H + xmax + 0.5 * room_margin)        # vertical, the tip just above the slot
    out_c = (H + 0.5 * room, 0.5 * (-H + H - s))       # the side room's centre
    beyond = (H + xmin + 0.5 * room_margin, 0.0)       # horizontal, the bow just out of the slot
    waypoints = [(top_c, start_theta), (top_c, down), (above, down), ((0.0, 0.0), down),
                 ((0.0, 0.0), right), (beyond, right), (out_c, right), (out_c, goal_theta)]
    route = [pose_for(pivot, waypoints[0][0], waypoints[0][1])]
    for (p0, th0), (p1, th1) in zip(waypoints[:-1], waypoints[1:]):
        if th1 != th0:
            assert p1 == p0
            route += turn_about(pivot, p0, th0, th1, g / 50)
        elif p1 != p0:
            route.append(pose_for(pivot, p1, th1))
    # tight poses: the bow in the middle of each slot
    bow_x = min(p[0] for p in robot) + key_params["bow_radius"]
    mid_top = (0.0, 0.5 * (ysb + H) + (bow_x - pivot[0]))       # pivot when bow centre mid-slot
    mid_side = (0.5 * (ysb + H) - (bow_x - pivot[0]), 0.0)
    corpus = {
        "family": "keyhole", "clearance": clearance, "gap": r9(g),
        "params": {"ring_edges": ring_edges, "wall": wall, "key": key or {},
                   "start_theta": start_theta, "goal_theta": goal_theta},
        "arc_edges": None,
        "passage": "slots %.6f wide for a key %.6f wide; cavity radius %.6f for a swing radius %.6f"
                   % (w, width, Rc, R),
        "tight_poses": [tight(pose_for(pivot, mid_top, down), (1.0, 0.0)),
                        tight(pose_for(pivot, mid_side, right), (0.0, 1.0))],
    }
    # the cavity's edges: obstacle edges with both ends on the ring (between its inscribed
    # circle and its vertices' circle)
    rv = Rc / math.cos(math.pi / ring_edges)
    on = lambda p: Rc * (1 - 1e-9) <= math.hypot(p[0], p[1]) <= rv * (1 + 1e-9)
    corpus["arc_edges"] = sum(on(o[i]) and on(o[(i + 1) % len(o)])
                              for o in obstacles for i in range(len(o)))
    return name, robot, obstacles, boundary, route, corpus


# --------------------------------------------------------------------------------- maze


def drop_collinear(ring):
    """Removes vertices exactly on the line through their neighbours (shapely's unions leave
    them where rectangles meet); tightfit would drop them and the counts must agree."""
    pts = list(ring)
    changed = True
    while changed and len(pts) > 3:
        changed = False
        for i in range(len(pts)):
            a, b, c = pts[i - 1], pts[i], pts[(i + 1) % len(pts)]
            if (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]) == 0.0:
                del pts[i]
                changed = True
                break
    return pts


def l_robot(arm_x=1.0, arm_y=1.0, thickness=0.35):
    return [(0.0, 0.0), (arm_x, 0.0), (arm_x, thickness), (thickness, thickness), (thickness, arm_y),
            (0.0, arm_y)]


def grid_maze(cols, rows, rng):
    """A perfect maze: the set of open walls ((i, j), (i', j')) of a spanning tree of the grid,
    from a randomized depth-first search."""
    seen, opened = {(0, 0)}, set()
    stack = [(0, 0)]
    while stack:
        i, j = stack[-1]
        nb = [(i + di, j + dj) for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1))
              if 0 <= i + di < cols and 0 <= j + dj < rows and (i + di, j + dj) not in seen]
        if not nb:
            stack.pop()
            continue
        n = nb[rng.randrange(len(nb))]
        seen.add(n)
        opened.add(frozenset(((i, j), n)))
        stack.append(n)
    return opened


def maze(name, seed=1, cols=12, rows=12, clearance=0.15, arm_x=1.0, arm_y=1.0, thickness=0.35,
         wall=0.3, start_theta=0.6, goal_theta=math.pi / 2):
    """Builds a maze scene (see the module docstring); returns write_scene's arguments."""
    rng = random.Random(seed)
    robot, shift = centred(l_robot(arm_x, arm_y, thickness))
    D = diameter(robot)
    g = 0.5 * clearance * D
    W = max(arm_x, arm_y) + clearance * D              # corridor width
    p = W + wall                                        # cell pitch
    bb = (0.5 * arm_x - shift[0], 0.5 * arm_y - shift[1])   # the robot's box centre, robot frame
    opened = grid_maze(cols, rows, rng)
    rooms = [[(0, 0), (1, 0), (0, 1), (1, 1)],
             [(cols - 2, rows - 2), (cols - 1, rows - 2), (cols - 2, rows - 1), (cols - 1, rows - 1)]]
    for room in rooms:
        for u in room:
            for v in room:
                if abs(u[0] - v[0]) + abs(u[1] - v[1]) == 1:
                    opened.add(frozenset((u, v)))
    # cell i spans [lo(i), hi(i)]; every coordinate comes from these two, so walls that meet
    # share their coordinates bit for bit
    lo = lambda i: i * p
    hi = lambda i: i * p + W
    X, Y = hi(cols - 1), hi(rows - 1)
    walls = []
    for i in range(cols):
        for j in range(rows):
            if i + 1 < cols and frozenset(((i, j), (i + 1, j))) not in opened:
                walls.append(box(hi(i), hi(j - 1) if j > 0 else 0.0, lo(i + 1),
                                 lo(j + 1) if j + 1 < rows else Y))
            if j + 1 < rows and frozenset(((i, j), (i, j + 1))) not in opened:
                walls.append(box(hi(i - 1) if i > 0 else 0.0, hi(j), lo(i + 1) if i + 1 < cols else X,
                                 lo(j + 1)))
    obstacles = [drop_collinear(r) for r in rings_of(unary_union(walls))]
    boundary = ccw([(0.0, 0.0), (X, 0.0), (X, Y), (0.0, Y)])
    # the witness: breadth-first search from the start room's cells; the goal room's cell found
    # first ends the shortest path between the rooms
    prev = {u: None for u in rooms[0]}
    order = list(rooms[0])
    for u in order:                                     # grows while it is walked
        for d in ((1, 0), (-1, 0), (0, 1), (0, -1)):
            v = (u[0] + d[0], u[1] + d[1])
            if v not in prev and frozenset((u, v)) in opened:
                prev[v] = u
                order.append(v)
    end = next(u for u in order if u in rooms[1])
    cells = []
    while end is not None:
        cells.append(end)
        end = prev[end]
    cells.reverse()
    centre = lambda u: (u[0] * p + 0.5 * W, u[1] * p + 0.5 * W)
    room_c = [(0.5 * hi(1), 0.5 * hi(1)), (0.5 * (lo(cols - 2) + X), 0.5 * (lo(rows - 2) + Y))]
    pts = [room_c[0]] + [centre(u) for u in cells] + [room_c[1]]
    keep = [pts[0]]                                     # drop the middles of straight runs
    for a, b, c in zip(pts[:-2], pts[1:-1], pts[2:]):
        if (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]) != 0.0:
            keep.append(b)
    keep.append(pts[-1])
    route = [pose_for(bb, keep[0], start_theta)] + turn_about(bb, keep[0], start_theta, 0.0, g / 50)
    route += [pose_for(bb, c, 0.0) for c in keep[1:]]
    route += turn_about(bb, keep[-1], 0.0, goal_theta, g / 50)
    # tight poses: cells between two closed walls across the robot's longer arm's direction (the
    # corridor is exactly that arm + 2 g wide there), those on the route first
    def walled(u, d):
        sides = [(u[0] + d[0], u[1] + d[1]), (u[0] - d[0], u[1] - d[1])]
        return all(0 <= v[0] < cols and 0 <= v[1] < rows and frozenset((u, v)) not in opened
                   for v in sides)

    across = [d for d, arm in (((0, 1), arm_y), ((1, 0), arm_x)) if arm == max(arm_x, arm_y)]
    on_route = set(cells)
    candidates = sorted(((u not in on_route, u, d) for u in prev for d in across if walled(u, d)))
    tights = [tight(pose_for(bb, centre(u), 0.0), d) for _, u, d in candidates[:3]]
    assert tights, "no corridor cell between two walls"
    corpus = {
        "family": "maze", "clearance": clearance, "gap": r9(g),
        "params": {"seed": seed, "cols": cols, "rows": rows, "arm_x": arm_x, "arm_y": arm_y,
                   "thickness": thickness, "wall": wall, "start_theta": start_theta,
                   "goal_theta": goal_theta},
        "passage": "corridors %.6f wide for an L %.6f x %.6f; path of %d cells" % (W, arm_x, arm_y, len(cells)),
        "tight_poses": tights[:3],
    }
    return name, robot, obstacles, boundary, route, corpus


# ---------------------------------------------------------------------------- open room


def polar_ring(c, r, n):
    """A regular n-gon circumscribing the circle of radius r about c."""
    rv = r / math.cos(math.pi / n)
    return [(c[0] + rv * math.cos(2 * math.pi * j / n), c[1] + rv * math.sin(2 * math.pi * j / n))
            for j in range(n)]


def star_polygon(rng, n, r_lo, r_hi):
    """A random star-shaped polygon about the origin (angles jittered, radii in [r_lo, r_hi])."""
    angles = sorted(2 * math.pi * (j + rng.uniform(-0.3, 0.3)) / n for j in range(n))
    return [polar(rng.uniform(r_lo, r_hi), a) for a in angles]


def room_robot():
    """A boomerang (chevron) with a notch: non-convex, 10 vertices, diameter about 1."""
    return [(-0.5, -0.05), (-0.1, -0.3), (0.1, -0.3), (0.45, -0.1), (0.5, 0.05), (0.3, 0.05),
            (0.08, -0.1), (-0.05, -0.1), (-0.3, 0.1), (-0.5, 0.1)]


def open_room(name, seed=1, size=60.0, obstacles_per_100=3.0, margin=0.25, robot=None,
              waypoints=2, blockers=4):
    """Builds an open-room scene (see the module docstring); returns write_scene's arguments.
    size and margin are in robot diameters."""
    rng = random.Random(seed)
    robot, _ = centred(robot or room_robot())
    D = diameter(robot)
    S, m = size * D, margin * D
    R = max(math.hypot(x, y) for x, y in robot)
    boundary = ccw([(0.0, 0.0), (S, 0.0), (S, S), (0.0, S)])
    e = R + m + 0.5 * D
    start_xy, goal_xy = (e + 2 * D, e), (S - e - 2 * D, S - e)
    # waypoints well off the diagonal, alternately on either side of it
    pts = [start_xy]
    for k in range(waypoints):
        t = (k + 1) / (waypoints + 1) + rng.uniform(-0.08, 0.08)
        off = (1 if k % 2 == 0 else -1) * rng.uniform(0.15, 0.3) * S
        x = t * (goal_xy[0] - start_xy[0]) + start_xy[0] + off / math.sqrt(2)
        y = t * (goal_xy[1] - start_xy[1]) + start_xy[1] - off / math.sqrt(2)
        pts.append((min(max(x, e), S - e), min(max(y, e), S - e)))
    pts.append(goal_xy)
    thetas = [rng.uniform(-math.pi, math.pi) for _ in range(len(pts) + 1)]
    route = [(pts[0][0], pts[0][1], thetas[0])]
    for k, q in enumerate(pts):
        if k > 0:
            route.append((q[0], q[1], thetas[k]))       # translate, holding the leg's orientation
        route.append((q[0], q[1], thetas[k + 1]))       # turn in place (about the frame origin)
    # the region the obstacles must keep `m` from: the robot's hull along each translation and
    # its disc around each turn
    zone = []
    for q0, q1 in zip(route[:-1], route[1:]):
        if q0[:2] == q1[:2]:
            zone.append(Polygon(polar_ring(q0[:2], R, 64)))
        else:
            zone.append(Polygon(placed(robot, q0) + placed(robot, q1)).convex_hull)
    zone = unary_union(zone).buffer(m, 16)
    obstacles, shapes = [], []
    # blockers on the straight line start -> goal first, then scattered polygons
    target = int(round(obstacles_per_100 * (S / D) ** 2 / 100))
    tries = 0
    while len(obstacles) < target and tries < 200 * target:
        tries += 1
        if len(obstacles) < blockers and tries < 100 * blockers:
            t = rng.uniform(0.2, 0.8)
            c = (start_xy[0] + t * (goal_xy[0] - start_xy[0]), start_xy[1] + t * (goal_xy[1] - start_xy[1]))
        else:
            c = (rng.uniform(0, S), rng.uniform(0, S))
        shape = [(c[0] + x, c[1] + y) for x, y in
                 star_polygon(rng, rng.randint(4, 9), rng.uniform(0.3, 1.0) * D, rng.uniform(1.0, 2.5) * D)]
        P = Polygon(shape)
        if not P.is_valid or not box(0, 0, S, S).buffer(-0.05 * D).contains(P):
            continue
        if P.intersects(zone) or any(P.distance(o) < 0.05 * D for o in shapes):
            continue
        shapes.append(P)
        obstacles.append(ccw(shape))
    line = Polygon(placed(robot, route[0]) + placed(robot, (goal_xy[0], goal_xy[1], route[0][2]))).convex_hull
    corpus = {
        "family": "open_room", "clearance": 2 * margin, "gap": r9(m),
        "params": {"seed": seed, "size_diameters": size, "margin_diameters": margin,
                   "obstacles_per_100": obstacles_per_100, "waypoints": waypoints},
        "straight_line_blocked": any(line.intersects(o) for o in shapes),
        "passage": "%.1f x %.1f room (%.0f robot diameters), %d obstacles; the witness keeps %.4f "
                   "from every obstacle" % (S, S, size, len(obstacles), m),
        "tight_poses": [],
    }
    return name, robot, obstacles, boundary, route, corpus


# ------------------------------------------------------------------------------- spin


def spun(args, spin):
    """The scene turned by `spin` radians about the origin (poses, the boundary and the tight
    poses' directions included): the same problem with no axis-aligned edge."""
    if spin == 0.0:
        return args
    name, robot, obstacles, boundary, route, corpus = args
    turn = lambda pts: [rot(spin, p) for p in pts]
    tq = lambda q: rot(spin, q[:2]) + (q[2] + spin,)
    corpus = dict(corpus)
    corpus["params"] = dict(corpus["params"], spin=spin)
    corpus["tight_poses"] = [tight(tq(t["pose"]), rot(spin, t["across"])) for t in corpus["tight_poses"]]
    return name, robot, [turn(o) for o in obstacles], turn(boundary), [tq(q) for q in route], corpus


# ------------------------------------------------------------------------- shipped / CLI


def build_shipped(kinds):
    out = []
    for c in SHIPPED_CLEARANCES:
        if "curved_rail" in kinds:
            out.append(curved_rail("curved_rail_" + c, float(c) / 100))
        if "keyhole" in kinds:
            out.append(keyhole("keyhole_" + c, float(c) / 100))
    if "maze" in kinds:
        out.append(maze("maze"))
    if "open_room" in kinds:
        out.append(open_room("open_room"))
    return out


def check_route(args, gap):
    """Sampled sanity check while generating (the checkers certify afterwards)."""
    name, robot, obstacles, boundary, route, _ = args
    d = min_distance_along(robot, route, obstacles, boundary, step=max(gap, 1e-3) / 4)
    assert d >= 0.9 * gap, "%s: the witness comes %.3g close, wanted %.3g" % (name, d, gap)
    return d


def certify(out_dir, name, tightfit=None):
    """Runs the independent checker (and tightfit validate) on one written scene; returns the
    checker's summary and tightfit's exit code (None without --tightfit)."""
    sp = os.path.join(out_dir, name + ".json")
    rp = os.path.join(out_dir, "routes", name + ".route.json")
    p = subprocess.run(["/usr/bin/python3", CHECKER, sp, rp], capture_output=True, text=True)
    summary = json.loads(p.stdout.strip().splitlines()[-1])
    rc = None
    if tightfit:
        rc = subprocess.run([tightfit, "validate", sp, rp], capture_output=True, text=True).returncode
    return summary, rc


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--shipped", action="store_true",
                    help="write the shipped corpus (into examples/scenes unless --out is given)")
    ap.add_argument("--out", help="folder to write to (new variants unless --shipped)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--count", type=int, default=1, help="variants of each kind")
    ap.add_argument("--kinds", nargs="+", default=list(KINDS), choices=KINDS)
    ap.add_argument("--clearances", nargs="+", default=SHIPPED_CLEARANCES, metavar="PERCENT",
                    help="clearances of the curved kinds' variants (default: 10 5 2 1 0.5)")
    ap.add_argument("--check", action="store_true", help="certify every route with the checker")
    ap.add_argument("--tightfit", help="also run TIGHTFIT validate on every route (with --check)")
    a = ap.parse_args(argv)
    if a.shipped:
        out_dir, built = a.out or SCENES, build_shipped(a.kinds)
    elif not a.out:
        ap.error("give --shipped or --out DIR")
    else:
        out_dir, built = a.out, build_variants(a.seed, a.count, a.kinds, a.clearances)
    failed = 0
    for args in built:
        d = check_route(args, args[5]["gap"])
        write_scene(out_dir, *args)
        name, robot, obstacles, boundary, route, corpus = args
        line = "%-22s edges %4d  robot vertices %3d  clearance %6.2f%%  poses %4d  sampled min distance %.4g" % (
            name, edge_count(obstacles, boundary), len(robot), 100 * corpus["clearance"], len(route), d)
        if a.check:
            summary, rc = certify(out_dir, name, a.tightfit)
            ok = summary.get("valid") is True and rc in (None, 0)
            failed += not ok
            line += "  checker %s%s" % ("valid" if summary.get("valid") else "INVALID",
                                        "" if rc is None else "  tightfit validate exit %d" % rc)
        print(line)
    return 1 if failed else 0


def variant_params(kind, rng):
    """Random parameters of one variant of `kind` (everything but the clearance)."""
    if kind == "curved_rail":
        k = rng.randint(11, 20)                        # cart vertices 4k + 4 - 2e >= 40
        step = math.radians(rng.uniform(2.0, 4.5))     # the common angular grid
        n = rng.randint(max(40, int(math.ceil(math.radians(100) / step))),
                        int(math.radians(230) / step))  # rail arc: >= 80 edges, 100-230 degrees
        return dict(rail_radius=rng.uniform(4.0, 9.0), rail_width=rng.uniform(0.3, 0.8),
                    leg=rng.uniform(0.25, 0.5), cart_angle=math.degrees(k * step), cart_segments=k,
                    base_steps=rng.randint(1, 3), rail_segments=n,
                    approach_turn=rng.uniform(-1.5, 1.5), approach=rng.uniform(0.8, 1.5))
    if kind == "keyhole":
        nbits = rng.randint(2, 5)
        shaft_end = rng.uniform(1.2, 2.0)
        span = shaft_end - 0.1
        bow, half = rng.uniform(0.28, 0.45), rng.uniform(0.08, 0.14)
        bits = []
        for j in range(nbits):                         # the bow stays the key's widest part
            x0 = 0.1 + span * j / nbits
            bits.append((x0, rng.uniform(0.5, 0.9) * span / nbits,
                         rng.uniform(0.06, min(0.2, bow - half - 0.03))))
        key = dict(bow_radius=bow, bow_vertices=10, shaft_half=half, bow_centre=-rng.uniform(0.8, 1.3),
                   shaft_end=shaft_end, tip=rng.uniform(0.08, 0.25), bits=tuple(bits))
        want = rng.randint(25, 36)                     # key vertices
        while len(key_polygon(**dict(KEY, **key))) < want:
            key["bow_vertices"] += 2
        return dict(ring_edges=rng.randint(120, 170), wall=rng.uniform(0.6, 1.5), key=key,
                    start_theta=rng.uniform(-math.pi, math.pi), goal_theta=rng.uniform(-math.pi, math.pi))
    if kind == "maze":
        return dict(seed=rng.randrange(1 << 30), cols=rng.randint(6, 16), rows=rng.randint(6, 16),
                    clearance=rng.uniform(0.08, 0.3), arm_x=rng.uniform(0.8, 1.2),
                    arm_y=rng.uniform(0.8, 1.2), thickness=rng.uniform(0.25, 0.45),
                    wall=rng.uniform(0.15, 0.5), start_theta=rng.uniform(-math.pi, math.pi),
                    goal_theta=rng.uniform(-math.pi, math.pi))
    while True:                                        # a non-convex star
        robot = star_polygon(rng, rng.randint(6, 12), 0.2, 0.6)
        if Polygon(robot).convex_hull.area > Polygon(robot).area * (1 + 1e-6):
            break
    return dict(seed=rng.randrange(1 << 30), size=rng.uniform(50.0, 80.0),
                obstacles_per_100=rng.uniform(1.5, 4.0), margin=rng.uniform(0.1, 0.4), robot=robot,
                waypoints=rng.randint(1, 4), blockers=rng.randint(2, 6))


BUILDERS = {"curved_rail": curved_rail, "keyhole": keyhole, "maze": maze, "open_room": open_room}


def build_variants(seed, count, kinds, clearances):
    """count variants of every kind from `seed`; the curved kinds are built at every clearance
    in `clearances` (percent) from the same geometry, so time(0.5 %) / time(10 %) can be
    measured per geometry.  Every variant is also turned by a random angle."""
    rng = random.Random(seed)
    out = []
    for i in range(count):
        for kind in kinds:
            params = variant_params(kind, rng)
            spin = rng.uniform(-math.pi, math.pi)
            stem = "%s_s%d_%d" % (kind, seed, i)
            if kind in ("curved_rail", "keyhole"):
                for c in clearances:
                    out.append(spun(BUILDERS[kind](stem + "_" + c, float(c) / 100, **params), spin))
            else:
                out.append(spun(BUILDERS[kind](stem, **params), spin))
    return out


if __name__ == "__main__":
    sys.exit(main())
