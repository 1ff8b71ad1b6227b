#!/usr/bin/env python3
"""An S-shaped wire (a tube bent into two half circles), closed and wound outward, as an OBJ
file with a one-rod scene beside it: an object of many triangles for timing grasp generation
(docs/benchmarks.md).

    scripts/make_s_wire.py OUT_DIR [--around 25] [--along 99]

writes OUT_DIR/s_wire.obj (2 * around * (along + 1) triangles: 5,000 for the defaults) and
OUT_DIR/scene.yaml.
"""
import argparse
import math
import os

WIRE_RADIUS = 0.002   # a 4 mm wire
BEND_RADIUS = 0.02    # each half circle: 40 mm across, the S 80 mm long

SCENE = """\
# Written by scripts/make_s_wire.py: an S-shaped wire beside a rod.
format: tangle-scene
version: 1
name: s_wire
robot: pr2_dual_arm
reference_frame: rod
roadmap: roadmap.json
obstacles:
  - name: rod
    fixture: true
    shape: {type: cylinder, radius: 0.006, length: 0.3}
    pose: {position: [0.6, 0.0, 1.1], orientation: [0.70711, 0.70711, 0.0, 0.0]}
object:
  name: s_wire
  grasps: s_wire_grasps.yaml
  shape: {type: mesh, file: s_wire.obj}
poses:
  free: {position: [0.0, 0.0, -0.2]}
"""


def centre_line(along):
    # Two half circles in the x-z plane, tangent where they meet: (R, 0) over the top to (-R, 0),
    # then under the bottom around (-2R, 0) to (-3R, 0).
    points = []
    for i in range(along + 1):
        t = i / along
        if t <= 0.5:
            a = math.pi * t / 0.5
            points.append((BEND_RADIUS * math.cos(a), 0.0, BEND_RADIUS * math.sin(a)))
        else:
            a = math.pi * (t - 0.5) / 0.5
            points.append((-2 * BEND_RADIUS + BEND_RADIUS * math.cos(a), 0.0, -BEND_RADIUS * math.sin(a)))
    return points


def unit(v):
    n = math.sqrt(sum(x * x for x in v))
    return tuple(x / n for x in v)


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def tube(around, along):
    line = centre_line(along)
    vertices, faces = [], []
    for i, p in enumerate(line):
        tangent = unit(tuple(line[min(i + 1, along)][k] - line[max(i - 1, 0)][k] for k in range(3)))
        n1 = (0.0, 1.0, 0.0)  # the S lies in the x-z plane: y is normal to it everywhere
        n2 = cross(tangent, n1)
        for j in range(around):
            a = 2 * math.pi * j / around
            vertices.append(tuple(p[k] + WIRE_RADIUS * (math.cos(a) * n1[k] + math.sin(a) * n2[k]) for k in range(3)))
    for i in range(along):
        for j in range(around):
            a, b = i * around + j, i * around + (j + 1) % around
            c, d = a + around, b + around
            faces += [(a, b, c), (b, d, c)]  # counter-clockwise seen from outside
    for end, first in ((0, True), (along, False)):
        centre = len(vertices)
        vertices.append(line[end])
        for j in range(around):
            a, b = end * around + j, end * around + (j + 1) % around
            faces.append((centre, b, a) if first else (centre, a, b))
    return vertices, faces


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out")
    parser.add_argument("--around", type=int, default=25)
    parser.add_argument("--along", type=int, default=99)
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    vertices, faces = tube(args.around, args.along)
    with open(os.path.join(args.out, "s_wire.obj"), "w") as f:
        f.write("# an S-shaped 4 mm wire, written by scripts/make_s_wire.py\n")
        for v in vertices:
            f.write("v %.7f %.7f %.7f\n" % v)
        for t in faces:
            f.write("f %d %d %d\n" % (t[0] + 1, t[1] + 1, t[2] + 1))
    with open(os.path.join(args.out, "scene.yaml"), "w") as f:
        f.write(SCENE)
    print(f"wrote {args.out}/s_wire.obj ({len(faces)} triangles) and {args.out}/scene.yaml")


if __name__ == "__main__":
    main()
