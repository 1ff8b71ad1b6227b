#!/usr/bin/env python3
"""Writes problems/ring_card/ring_grasps.yaml: the paper's 24 grasps of the ring (Fig. 6).

Six positions along the ring, away from the missing arc (centred on the ring's +x axis, 15 deg
wide): 30, 90, ..., 330 deg. At each, the gripper is either sideways (its approach axis in the
ring's plane, coming in from outside, the fingers closing along the ring's normal) or aligned
(its approach axis along the ring's normal, the fingers closing across the wire), and each of
those regular or flipped (turned 180 deg about the approach axis). A grasp is the tool frame's
pose in the ring's frame: the tool point on the wire's centreline, tool x the approach
direction, tool y the fingers' closing direction (PR2 convention).

The fingers' pads are straight (20 mm wide across the closing direction). Sideways, the pads
meet the wire's flanks where the ring is flat: closed 0.5 mm into the wire. Aligned, one pad
sits inside the ring and one outside, and the wire curves along them: the inner pad's ends
would press 1.5 mm deeper than its middle. So an aligned grasp's tool point sits half that
nearer the ring's centre and its fingers close less (its own finger_closed): the outer pad
0.5 mm into the wire at its middle, the inner pad 0.5 mm at its ends (measured with
`tangle grasps check`)."""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from rotations import cross, quaternion as quat  # noqa: E402

R = 0.035           # the ring's major radius [m]
WIRE = 0.0025       # its wire radius [m]
SQUEEZE = 0.0005    # closed pads this far into the wire [m]
PAD = 0.020         # the pads' width across the closing direction [m]
CURVE = 0.0015      # how much deeper the inner pad's ends reach than its middle, aligned [m]
SHIFT = CURVE / 2   # aligned: the tool point moved toward the ring's centre [m]
out = ["# The ring's grasps (the paper's Fig. 6), written by scripts/make_ring_grasps.py.",
       "# Each grasp: the gripper tool frame's pose in the ring's frame (position, orientation w x y z);",
       "# tool x is the approach direction, tool y the fingers' closing direction.",
       "format: tangle-grasps", "version: 1", "object: ring",
       "pre_grasp_distance: 0.08   # the approach starts this far back along tool x [m]",
       "finger_open: 0.015         # finger joint when open: a 30 mm opening for the 5 mm wire, narrow enough for two hands at one ring [m]",
       "finger_closed: 0.002       # finger joint when closed on the 5 mm wire: 0.5 mm of squeeze [m]",
       "# Openings tried for an approach or a release, widest first: fully open; a third of the way",
       "# down; just clear of the wire (4 mm past closed), for when the card leaves no more room.",
       "finger_openings: [0.015, 0.006333333333333333, 0.006]",
       "# Aligned grasps: the tool point %.2f mm nearer the ring's centre and their own finger_closed, for the" % (1e3 * SHIFT),
       "# wire curves along the straight pads (scripts/make_ring_grasps.py says how).",
       "grasps:"]


def neg(a): return [-v for v in a]


for deg in (30, 90, 150, 210, 270, 330):
    phi = math.radians(deg)
    er, t, n = [math.cos(phi), math.sin(phi), 0.0], [-math.sin(phi), math.cos(phi), 0.0], [0.0, 0.0, 1.0]
    kinds = {"sideways": (neg(er), n, R, None), "aligned": (neg(n), er, R - SHIFT, WIRE - SQUEEZE + SHIFT)}
    for kind, (x, y, radius, closed) in kinds.items():
        p = [radius * er[0], radius * er[1], 0.0]
        for flip in ("regular", "flipped"):
            yy = y if flip == "regular" else neg(y)
            z = cross(x, yy)
            q = quat(x, yy, z)
            own = "" if closed is None else ", finger_closed: %.5f" % closed
            out.append("  - {name: %s_%03d_%s, position: [%.9f, %.9f, %.9f], orientation: [%.9f, %.9f, %.9f, %.9f]%s}"
                       % (kind, deg, flip, p[0], p[1], p[2], *q, own))
with open("problems/ring_card/ring_grasps.yaml", "w") as f:
    f.write("\n".join(out) + "\n")
print("wrote problems/ring_card/ring_grasps.yaml (24 grasps)")
