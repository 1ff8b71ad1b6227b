#!/usr/bin/env python3
"""Writes problems/coat_hanger/hanger.obj and problems/coat_hanger/scene.yaml: a wire coat
hanger (the paper's Fig. 1) hung on a closet rail under a shelf, beside a second hanger.

The hanger is one steel wire swept along a centreline: the hook (an arc), the neck down to
the twist, the right shoulder, the bottom bar, the left shoulder back up to the twist. Every
corner is rounded. Sizes, and why:

- Wire radius 1.5 mm: a sturdy 3 mm steel hanger (cheap ones are 2.3-2.8 mm).
- Hook: its centreline an arc of radius 17.5 mm (16 mm inside, so it takes rails up to 32 mm)
  from 20 deg below horizontal on the tip's side over the top to 200 deg on the neck's side.
  With the rail's 12.5 mm radius, the hook sits on it with its centre 3.5 mm below the rail's
  centre, and it comes off only one way: lifted about 20 mm while moved towards its neck's
  side, the rail passing below the tip with 1-3 mm to spare (the narrow passage).
- Neck 60 mm from the hook's centre down to the twist, shoulders out to +-200 mm and down to
  215 mm below the hook's centre: a common 40 cm shirt hanger.
- Rail radius 12.5 mm (a 25 mm closet rod), 1.20 m up (the PR2's shoulders are at 1.04 m;
  the hanger's shoulders then hang at 1.0-1.2 m, where both arms reach).
- Shelf 55 mm above the rail's centre: the hook can be lifted off (it needs about 20 mm) with
  about 10 mm to spare, not lifted freely.
- The rail runs away from the robot, from a bracket at 0.40 m to a wall at 0.82 m; the
  hangers hang facing the robot, ours at 0.48 m, the other one at 0.58 m. Taking ours past
  the other one (to 0.68 m) means taking it off the rail and putting it back behind the other.
- Table top 0.72 m (as in the ring-and-card scene), under the rail: the hanger taken off
  lies on it flat, its hook over the front edge (fingers cannot close on a wire lying on the
  table: they would have to reach below its top).

No numpy on the machines here: plain Python."""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from rotations import cross, quaternion  # noqa: E402

OUT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "problems", "coat_hanger"))

WIRE = 0.0015
HOOK_R = 0.0175
HOOK_FROM, HOOK_TO = math.radians(-20.0), math.radians(200.0)
TWIST = (0.0, -0.060)
SHOULDER = (0.200, -0.215)
CORNER_R = 0.015
TWIST_R = 0.004
SIDES = 10

RAIL_R = 0.0125
RAIL_Z = 1.20
RAIL_X = (0.40, 0.82)
SHELF_GAP = 0.055
TABLE_TOP = 0.72
CLEARANCE = 0.0003   # named poses rest this far from what they lie on
HUNG_X = {"hung_a": 0.48, "hung_b": 0.58, "hung_c": 0.68}


def add(a, b): return [a[i] + b[i] for i in range(len(a))]
def sub(a, b): return [a[i] - b[i] for i in range(len(a))]
def mul(a, s): return [v * s for v in a]
def dot(a, b): return sum(a[i] * b[i] for i in range(len(a)))
def norm(a): return math.sqrt(dot(a, a))
def unit(a): return mul(a, 1.0 / norm(a))


def filleted(points, radius, step):
    """The polyline through `points` with every inner corner rounded by an arc of `radius`,
    sampled about every `step` along the arcs (straight runs are one segment)."""
    out = [points[0]]
    for i in range(1, len(points) - 1):
        p, c, n = points[i - 1], points[i], points[i + 1]
        u, v = unit(sub(p, c)), unit(sub(n, c))
        half = math.acos(max(-1.0, min(1.0, dot(u, v)))) / 2.0
        r = radius[i] if isinstance(radius, dict) else radius
        back = r / math.tan(half)
        a, b = add(c, mul(u, back)), add(c, mul(v, back))
        centre = add(c, mul(unit(add(u, v)), r / math.sin(half)))
        sweep = math.pi - 2.0 * half
        count = max(2, int(math.ceil(r * sweep / step)))
        ea = unit(sub(a, centre))
        eb = unit(sub(b, centre))
        for k in range(count + 1):
            t = k / count
            # slerp between the two radial directions
            ang = math.acos(max(-1.0, min(1.0, dot(ea, eb))))
            w1, w2 = math.sin((1 - t) * ang) / math.sin(ang), math.sin(t * ang) / math.sin(ang)
            out.append(add(centre, mul(add(mul(ea, w1), mul(eb, w2)), r)))
    out.append(points[-1])
    return out


def centreline():
    """The wire's centreline in the hanger's frame: its x-z plane, z up, the hook's centre at
    the origin, the hook's tip on the +x side."""
    step = 0.002
    arc = []
    count = int(math.ceil(HOOK_R * (HOOK_TO - HOOK_FROM) / step))
    for k in range(count + 1):
        a = HOOK_FROM + (HOOK_TO - HOOK_FROM) * k / count
        arc.append([HOOK_R * math.cos(a), 0.0, HOOK_R * math.sin(a)])
    twist = [TWIST[0], 0.0, TWIST[1]]
    right, left = [SHOULDER[0], 0.0, SHOULDER[1]], [-SHOULDER[0], 0.0, SHOULDER[1]]
    # neck, right shoulder, bar, left shoulder, ending at the twist again (its end cap is
    # inside the neck's wire there, as the real twist's wraps are)
    body = filleted([arc[-1], twist, right, left, add(twist, [-0.0005, 0.0, 0.0])],
                    {1: TWIST_R, 2: CORNER_R, 3: CORNER_R}, step)
    return arc + body[1:]


def tube(line):
    """Vertices and triangles of a tube of radius WIRE along `line`, capped at both ends,
    every triangle's normal pointing out of the wire."""
    tangents = []
    for i in range(len(line)):
        a, b = line[max(0, i - 1)], line[min(len(line) - 1, i + 1)]
        tangents.append(unit(sub(b, a)))
    n = [0.0, 1.0, 0.0]   # the hanger's plane normal is perpendicular to every tangent
    verts, tris = [], []
    for p, t in zip(line, tangents):
        b = unit(cross(t, n))
        for s in range(SIDES):
            a = 2.0 * math.pi * s / SIDES
            verts.append(add(p, add(mul(n, WIRE * math.cos(a)), mul(b, WIRE * math.sin(a)))))

    def outward(tri, direction):
        a, b, c = (verts[i] for i in tri)
        return tri if dot(cross(sub(b, a), sub(c, a)), direction) >= 0 else (tri[0], tri[2], tri[1])

    for i in range(len(line) - 1):
        centre = mul(add(line[i], line[i + 1]), 0.5)
        for s in range(SIDES):
            a0, a1 = i * SIDES + s, i * SIDES + (s + 1) % SIDES
            b0, b1 = a0 + SIDES, a1 + SIDES
            for tri in ((a0, b0, b1), (a0, b1, a1)):
                mid = mul(add(add(verts[tri[0]], verts[tri[1]]), verts[tri[2]]), 1.0 / 3.0)
                tris.append(outward(tri, sub(mid, centre)))
    for end, direction in ((0, mul(tangents[0], -1.0)), (len(line) - 1, tangents[-1])):
        verts.append(line[end])
        c = len(verts) - 1
        for s in range(SIDES):
            tris.append(outward((c, end * SIDES + s, end * SIDES + (s + 1) % SIDES), direction))
    return verts, tris


def write_obj(path, verts, tris):
    with open(path, "w") as f:
        f.write("# A wire coat hanger, written by scripts/make_coat_hanger.py (sizes there).\n")
        f.write("# Frame: the hook's centre at the origin, the hanger in the x-z plane, z up.\n")
        for v in verts:
            f.write("v %.6f %.6f %.6f\n" % tuple(v))
        for t in tris:
            f.write("f %d %d %d\n" % (t[0] + 1, t[1] + 1, t[2] + 1))


# --- poses -------------------------------------------------------------------------------

def matrix(xr, yr, zr): return [[xr[i], yr[i], zr[i]] for i in range(3)]
def transpose(m): return [[m[j][i] for j in range(3)] for i in range(3)]
def apply(m, v): return [dot(m[i], v) for i in range(3)]
def compose(a, b): return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
def columns(m): return [[m[i][j] for i in range(3)] for j in range(3)]


RAIL_ROT = matrix([0, 0, -1], [0, 1, 0], [1, 0, 0])   # rail z (its axis) along world x
RAIL_CENTRE = [(RAIL_X[0] + RAIL_X[1]) / 2.0, 0.0, RAIL_Z]


def in_rail(position, rot):
    """World pose -> the rail's frame (the reference frame)."""
    rt = transpose(RAIL_ROT)
    return apply(rt, sub(position, RAIL_CENTRE)), compose(rt, rot)


def fmt(v): return "[" + ", ".join("%.5f" % (x + 0.0) for x in v) + "]"


def pose_line(name, position, rot, frame=None):
    q = quaternion(*columns(rot))
    head = "{frame: %s, " % frame if frame else "{"
    return "  %s %sposition: %s, orientation: %s}" % ((name + ":").ljust(14), head, fmt(position), fmt(q))


def scene_text():
    hung_z = RAIL_Z + RAIL_R + CLEARANCE - (HOOK_R - WIRE)
    facing = matrix([0, 1, 0], [-1, 0, 0], [0, 0, 1])      # hanger x -> world y: the tip to the left
    turned = matrix([0, -1, 0], [1, 0, 0], [0, 0, 1])      # turned round the vertical: tip to the right
    flat = matrix([0, 1, 0], [0, 0, -1], [-1, 0, 0])       # lying, the hook towards the robot
    poses = []
    for name, x in HUNG_X.items():
        if name == "hung_b":
            continue
        p, r = in_rail([x, 0.0, hung_z], facing)
        poses.append(pose_line(name, p, r))
        p, r = in_rail([x, 0.0, hung_z], turned)
        poses.append(pose_line(name + "_turned", p, r))
    table_centre = [0.575, 0.0, TABLE_TOP - 0.02]
    # lying flat, its hook over the table's front edge (x = 0.35): a hand cannot close on a
    # wire that lies on the table, but it can on the hook that sticks out
    lying = [0.32, -0.25, TABLE_TOP + WIRE + CLEARANCE]
    poses.append(pose_line("on_table", sub(lying, table_centre), flat, frame="table"))
    other, other_rot = [HUNG_X["hung_b"], 0.0, hung_z], facing
    other_q = quaternion(*columns(other_rot))
    rail_len = RAIL_X[1] - RAIL_X[0]
    shelf_z = RAIL_Z + SHELF_GAP + 0.01
    bracket_h = SHELF_GAP + RAIL_R + 0.005
    return f"""# A wire coat hanger on a closet rail (the paper's Fig. 1: "a coat hanger"), written by
# scripts/make_coat_hanger.py: the sizes and their reasons are there; edit it, not this file.
# Units: metres and radians. Quaternions are [w, x, y, z]. Format: docs/scene-format.md.
format: tangle-scene
version: 1
name: coat_hanger

robot: pr2_dual_arm

reference_frame: rail    # the roadmap lives in the rail's frame
roadmap: roadmap.json    # built with: tangle roadmap build scene.yaml (problems/coat_hanger/README.md)

obstacles:
  - name: rail
    fixture: true
    shape: {{type: cylinder, radius: {RAIL_R}, length: {rail_len:.3f}}}
    # the cylinder's axis (its z) along the world's x: away from the robot
    pose: {{position: {fmt(RAIL_CENTRE)}, orientation: {fmt(quaternion(*columns(RAIL_ROT)))}}}

  - name: shelf
    fixture: true            # above the rail: the hook cannot be lifted far
    shape: {{type: box, size: [{rail_len + 0.02:.3f}, 0.30, 0.02]}}
    pose: {{position: [{RAIL_CENTRE[0]:.3f}, 0.0, {shelf_z:.4f}]}}

  - name: bracket
    fixture: true            # holds the rail's near end from the shelf
    shape: {{type: box, size: [0.01, 0.03, {bracket_h:.4f}]}}
    pose: {{position: [{RAIL_X[0] - 0.005:.3f}, 0.0, {RAIL_Z + SHELF_GAP - bracket_h / 2:.4f}]}}

  - name: wall
    fixture: true            # the rail's far end is in it
    shape: {{type: box, size: [0.02, 0.80, 0.60]}}
    pose: {{position: [{RAIL_X[1] + 0.01:.3f}, 0.0, 1.05]}}

  - name: other_hanger
    fixture: true            # hangs on the rail beside ours
    shape: {{type: mesh, file: hanger.obj}}
    pose: {{position: {fmt(other)}, orientation: {fmt(other_q)}}}

  - name: table
    shape: {{type: box, size: [0.45, 1.00, 0.04]}}
    pose: {{position: {fmt(table_centre)}}}   # top surface at z = {TABLE_TOP}

object:
  name: hanger
  grasps: hanger_grasps.yaml   # generated: tangle grasps generate scene.yaml
  shape: {{type: mesh, file: hanger.obj}}   # frame: the hook's centre, the hanger in its x-z plane, z up

# Named hanger poses. Without `frame` they are in the rail's frame. Hung: the hook's inside
# {CLEARANCE * 1000:.1f} mm above the rail's top, the hanger facing the robot, its tip to the robot's left
# (turned: to its right); a: 8 cm from the bracket, c: behind the other hanger.
poses:
""" + "\n".join(poses) + "\n"


def main():
    os.makedirs(OUT, exist_ok=True)
    line = centreline()
    verts, tris = tube(line)
    write_obj(os.path.join(OUT, "hanger.obj"), verts, tris)
    with open(os.path.join(OUT, "scene.yaml"), "w") as f:
        f.write(scene_text())
    print("wrote %s: %d vertices, %d triangles; scene.yaml" % (os.path.join(OUT, "hanger.obj"), len(verts), len(tris)))


if __name__ == "__main__":
    main()
