#!/usr/bin/env python3
"""Places the key configurations of the ring-and-card scene, as a person would in the viewer,
and writes problems/ring_card/key_configurations.yaml (the input of `tangle roadmap grow`).

A person sees that the ring comes off the card only where its missing arc straddles the card,
and places poses along those passages. This script writes down that reasoning instead of
clicking: a ring pose is built from the two points where the ring's centreline crosses the
card's plane, the tilt of the ring's plane, and where the gap sits. Every pose is checked with
`build/tangle scene pose` (against the whole scene) and the script stops on one in collision.

Card frame: x along the card's width, y up, z toward the far side (the robot is at -z).
Hole A at x = -35 mm, hole B at x = +35 mm, both 12 mm in radius, the bottom edge at y = -40 mm.
Usage: scripts/place_key_configurations.py [build/tangle]
"""
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from rotations import cross, quaternion  # noqa: E402

TANGLE = sys.argv[1] if len(sys.argv) > 1 else "build/tangle"
SCENE = "problems/ring_card/scene.yaml"
OUT = "problems/ring_card/key_configurations.yaml"
R = 0.035  # ring major radius


def add(a, b): return [x + y for x, y in zip(a, b)]
def sub(a, b): return [x - y for x, y in zip(a, b)]
def mul(k, a): return [k * x for x in a]
def dot(a, b): return sum(x * y for x, y in zip(a, b))
def norm(a): return math.sqrt(dot(a, a))
def unit(a): return mul(1.0 / norm(a), a)


X, Y, Z = [1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]


class Pose:
    def __init__(self, centre, xr, zr):
        self.c, self.x, self.z = centre, unit(xr), unit(zr)
        self.y = cross(self.z, self.x)

    def moved(self, d): return Pose(add(self.c, d), self.x, self.z)

    def turned_about_vertical(self, angle):
        """Rotated about the card's vertical (y) axis through the ring's centre."""
        def ry(v): return [math.cos(angle) * v[0] + math.sin(angle) * v[2], v[1], -math.sin(angle) * v[0] + math.cos(angle) * v[2]]
        return Pose(self.c, ry(self.x), ry(self.z))

    def mirrored(self):
        """The same hang on the other side: turned 180 deg about the card's vertical axis."""
        def ry(v): return [-v[0], v[1], -v[2]]
        return Pose(ry(self.c), ry(self.x), ry(self.z))

    def turned_over(self):
        """Turned 180 deg about its own gap axis: the same space taken, the ring upside down
        (it runs through the holes the other way round, so no motion in place gets there)."""
        return Pose(self.c, self.x, mul(-1, self.z))

    def yaml(self):
        q = quaternion(self.x, self.y, self.z)
        return "{position: [%.5f, %.5f, %.5f], orientation: [%.6f, %.6f, %.6f, %.6f]}" % (*self.c, *q)

    def yaml_on_table(self):
        """The pose in the table's frame (the scene's table: centre [0.65, 0, 0.70], not
        turned; the card's x, y, z are the world's y, z, x), so that it stays with the table
        when a changed scene moves the card (the roadmap attaches its vertex to the table)."""
        def world(v): return [v[2], v[0], v[1]]
        c = world(self.c)
        c = [c[0] + 0.50 - 0.65, c[1], c[2] + 1.05 - 0.70]
        x, z = world(self.x), world(self.z)
        q = quaternion(x, cross(z, x), z)
        return "{frame: table, position: [%.5f, %.5f, %.5f], orientation: [%.6f, %.6f, %.6f, %.6f]}" % (*c, *q)

    def args(self):
        q = quaternion(self.x, self.y, self.z)
        return ["%.6f" % v for v in self.c + q]


def through(p1, p2, tilt_deg, gap):
    """A ring whose centreline crosses the card plane at p1 and p2 (x, y in the card), its plane
    tilted by tilt_deg from square to the card, the long arc hanging down toward the robot.
    gap: 'p1' or 'p2' puts the missing arc at that crossing, 'far' at the long arc's far end,
    'near' in the middle of the short arc between the crossings."""
    a, b = [p1[0], p1[1], 0.0], [p2[0], p2[1], 0.0]
    d = unit(sub(b, a))
    c = norm(sub(b, a))
    h = math.sqrt(R * R - c * c / 4)
    w = cross(Z, d)
    t = math.radians(tilt_deg)
    u = add(mul(-math.cos(t), w), mul(-math.sin(t), Z))
    centre = add(mul(0.5, add(a, b)), mul(h, u))
    zr = cross(d, u)
    target = {"p1": a, "p2": b, "far": add(centre, mul(R, u)), "near": sub(centre, mul(R, u))}[gap]
    return Pose(centre, sub(target, centre), zr)


def free(pose):
    return subprocess.run([TANGLE, "scene", "pose", SCENE, "--"] + pose.args(), capture_output=True).returncode == 0


poses, pairs = {}, []


def place(name, pose):
    if not free(pose):
        sys.exit("key configuration %s is in collision: %s" % (name, pose.yaml()))
    poses[name] = pose


def chain(names, keep=False):
    pairs.extend((a, b, "keep") if keep else (a, b) for a, b in zip(names[:-1], names[1:]))


# --- Hooked through one hole around the bottom edge --------------------------------------
# The ring hangs in the plane square to the card through the hole's centre. Turning it in its
# own plane brings the gap to the crossing in the hole, square to the card; sliding it down
# then passes the 28 mm strip under the hole through the gap (2.2 mm to spare on each side).
for side, x in (("a", -0.035), ("b", 0.035)):
    hooked = Pose([x, -0.0437, 0.0], [0, 0, -1], X)          # = scene pose hooked_<side>
    gap_up = Pose(hooked.c, Y, X)
    flipped_gap_up = Pose(hooked.c, Y, [-1, 0, 0])
    place("%s_gap_up" % side, gap_up)
    place("%s_flipped_gap_up" % side, flipped_gap_up)
    slide = ["%s_gap_up" % side]
    slide_flipped = ["%s_flipped_gap_up" % side]
    for k, dy in enumerate((-0.008, -0.016, -0.024, -0.032, -0.040), 1):
        place("%s_slide_%d" % (side, k), gap_up.moved([0, dy, 0]))
        place("%s_flipped_slide_%d" % (side, k), flipped_gap_up.moved([0, dy, 0]))
        slide.append("%s_slide_%d" % (side, k))
        slide_flipped.append("%s_flipped_slide_%d" % (side, k))
    below = gap_up.moved([0, -0.040, 0])
    # Free in front of the card, clear of the stand; there it can be turned over.
    front = below.moved([0, 0, -0.06])
    place("%s_front" % side, front)
    place("%s_front_quarter" % side, front.turned_about_vertical(math.pi / 2))
    place("%s_front_flipped" % side, front.turned_about_vertical(math.pi))
    chain(["hooked_%s" % side] + slide + ["%s_front" % side, "%s_front_quarter" % side, "%s_front_flipped" % side,
                                          slide_flipped[-1]])
    chain(list(reversed(slide_flipped)) + ["hooked_%s_flipped" % side])
    # A second place to turn the ring over, further out from the middle and lower.
    out = front.moved([0.045 if side == "b" else -0.045, -0.03, 0])
    place("%s_out" % side, out)
    place("%s_out_quarter" % side, out.turned_about_vertical(math.pi / 2))
    place("%s_out_flipped" % side, out.turned_about_vertical(math.pi))
    chain(["%s_front" % side, "%s_out" % side, "%s_out_quarter" % side, "%s_out_flipped" % side,
           "%s_front_flipped" % side], keep=True)

# Between the holes in front of the card, and down to the table.
pairs.append(("a_front", "b_front"))
pairs.append(("a_front_flipped", "b_front_flipped"))

# --- Through both holes around the bridge ------------------------------------------------
# The gap clears the 4 mm card only where the ring's tangent is within about 35 deg of square
# to the card: the chord between the two crossings must stay above about 60 mm and the ring's
# plane near square to the card. And the ring must leave over the top edge: a ring that leaves
# the card's bottom edge while one crossing is in a hole ends up around the stand.
# So: stand the ring up square to the card (crossings fixed), turn the gap to the crossing in
# hole B, swing that crossing up through the card above hole B and out of the top edge while
# the other stays in hole A (the ring then hooks hole A around the top edge), turn the gap to
# hole A and lift the ring off.
p1, c = (-0.033, -0.006), 0.066
sequence = ["center_hook"]
print("center_hook_flipped:", through(p1, (0.033, -0.006), 50, "far").mirrored().turned_over().yaml())
for tilt in (60, 70, 80):
    name = "ch_stand_%d" % tilt
    place(name, through(p1, (0.033, -0.006), tilt, "far"))
    sequence.append(name)
TILT = 85
place("ch_gap_b", through(p1, (0.033, -0.006), TILT, "p2"))
sequence.append("ch_gap_b")
steps, swing = 9, math.radians(54)
for k in range(1, steps + 1):
    phi = swing * k / steps
    p2 = (p1[0] + c * math.cos(phi), p1[1] + c * math.sin(phi))
    name = "ch_swing_%d" % k
    place(name, through(p1, p2, TILT, "p2"))
    sequence.append(name)
p2 = (p1[0] + c * math.cos(swing), p1[1] + c * math.sin(swing))
# Rolling the gap from one crossing to the other is 141 deg: place the halfway roll.
place("ch_top_roll", through(p1, p2, TILT, "near"))
sequence.append("ch_top_roll")
top_gap_a = through(p1, p2, TILT, "p1")
place("ch_top_gap_a", top_gap_a)
sequence.append("ch_top_gap_a")
for k in range(1, 8):
    name = "ch_lift_%d" % k
    place(name, top_gap_a.moved([0, 0.008 * k, 0]))
    sequence.append(name)
place("ch_front", top_gap_a.moved([0, 0.056, -0.07]))
sequence.append("ch_front")
chain(sequence)
# The flipped hang leans out on the far side of the card with the ring turned over. (Only
# mirrored, it would run through the holes the same way round as the start, and the ring
# could swing there in place about the line through its two crossings; turned over, it
# runs the other way round and must come off the card.) Same manoeuvre, mirrored.
mirror = {"center_hook": "center_hook_flipped"}
for n in sequence[1:]:
    mirror[n] = n + "_flipped"
    place(mirror[n], poses[n].mirrored().turned_over())
chain([mirror[n] for n in sequence])
# The far side's free pose joins the near side around the card's short edge.
place("side_a_far", Pose([-0.13, 0.0, 0.06], Y, X))
place("side_a_near", Pose([-0.13, 0.0, -0.06], Y, X))
pairs.append(("ch_front_flipped", "side_a_far"))
pairs.append(("side_a_far", "side_a_near"))
pairs.append(("side_a_near", "ch_front"))
pairs.append(("ch_front", "a_front"))
# A second way from hole A's side to hole B's: behind the card (redundancy for changed scenes).
place("side_b_far", Pose([0.13, 0.0, 0.06], Y, X))
place("side_b_near", Pose([0.13, 0.0, -0.06], Y, X))
chain(["b_front", "side_b_near", "side_b_far", "side_a_far"], keep=True)

# Down to the table (goal poses are on the table).
place("above_table_right", Pose([-0.18 + 0.0, -0.177 + 0.03, -0.10 - 0.0], Z, Y).moved([0, 0, 0]))
pairs.append(("a_front", "above_table_right"))
place("above_table_left", Pose([0.22, -0.147, -0.10], Z, Y))
pairs.append(("b_front", "above_table_left"))
# Since the card was raised to 1.05 m the two poses above sit 18 cm over the table, and the
# goals lie over the table's near edge (the wire overhangs it so that fingers can take it).
# A slanted last motion would sweep the fingers through the table's top, so the roadmap
# also keeps a pose 5 cm straight over each goal, turned as the goal is (gap 45 deg outward),
# written in the table's frame like the goals: when the card moves, the way down stays
# straight over the goal.
TABLE_RING_Y = 0.7228 - 1.05  # the resting ring's centre height in the card's frame
TABLE_RING_Z = 0.365 - 0.50   # and its distance in front of the card (card at x = 0.50 m)
H = math.sqrt(0.5)
place("over_table_right", Pose([-0.20, TABLE_RING_Y + 0.05, TABLE_RING_Z], [-H, 0, H], Y))
pairs.append(("above_table_right", "over_table_right", "keep"))
pairs.append(("over_table_right", "table_right", "keep"))
place("over_table_left", Pose([0.20, TABLE_RING_Y + 0.05, TABLE_RING_Z], [H, 0, H], Y))
pairs.append(("above_table_left", "over_table_left", "keep"))
pairs.append(("over_table_left", "table_left", "keep"))

ON_TABLE = {"over_table_right", "over_table_left"}

with open(OUT, "w") as f:
    f.write("# Key configurations of the ring-and-card scene: the start/goal pairs a person placed to\n")
    f.write("# grow the object roadmap (the paper's Algorithm 1). Written by\n")
    f.write("# scripts/place_key_configurations.py, which says why each pose is where it is.\n")
    f.write("# Poses are in the card's frame unless they name another; names not defined here are the\n")
    f.write("# scene's poses.\n")
    f.write("# Grow: build/tangle roadmap grow problems/ring_card/scene.yaml problems/ring_card/key_configurations.yaml\n")
    f.write("format: tangle-key-configurations\nversion: 1\nposes:\n")
    for name, pose in poses.items():
        f.write("  %s: %s\n" % (name, pose.yaml_on_table() if name in ON_TABLE else pose.yaml()))
    f.write("pairs:\n")
    for pair in pairs:
        f.write("  - [%s]\n" % ", ".join(pair))
print("placed %d key configurations, %d pairs -> %s" % (len(poses), len(pairs), OUT))
