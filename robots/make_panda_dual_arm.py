#!/usr/bin/env python3
"""Writes robots/panda_dual_arm.urdf and .srdf: two 7-DOF arms after the Franka Emika Panda
on a fixed torso, each with a parallel-jaw hand. Run from robots/.

Numbers and their sources (all public):
- Kinematics: the Panda's modified Denavit-Hartenberg parameters (Craig's convention) from
  Franka's documentation ("Robot and interface specifications", frankaemika.github.io/docs/
  control_parameters.html), the same as franka_description's URDF:
      joint  a [m]     d [m]   alpha [rad]
        1    0         0.333    0
        2    0         0        -pi/2
        3    0         0.316    pi/2
        4    0.0825    0        pi/2
        5   -0.0825    0.384    -pi/2
        6    0         0        pi/2
        7    0.088     0        pi/2
    flange   0         0.107    0
  A joint's URDF origin from (a, d, alpha) of Craig's convention: xyz = (a, -d sin(alpha),
  d cos(alpha)), rpy = (alpha, 0, 0), axis z.
- Joint limits [rad] and velocities [rad/s] from the same page: q1, q3, q5, q7 +-2.8973;
  q2 +-1.7628; q4 -3.0718 .. -0.0698; q6 -0.0175 .. 3.7525; 2.175 for joints 1-4, 2.61 for 5-7.
- The hand (Franka Hand): mounted on the flange turned -45 deg about its axis; the tool
  centre point 0.1034 m from the flange; two fingers of 0 .. 0.04 m each (0.08 m open), the
  second mimics the first; the fingers' joints 0.0584 m from the flange.
- Collision shapes are our own primitives: each link a capsule (a cylinder with spheres at
  its ends) from its joint to the next one, radius 6 cm for links 1-4 (the Panda's links are
  about 12 cm thick), 5 cm for 5-6, 4.5 cm for 7; the hand a 6 x 20 x 6 cm box, each finger
  a 2 x 1.5 x 5 cm box.
- The mounting is ours: both arms upright on a torso 0.80 m high, 0.25 m either side of the
  middle, facing +x: the shoulders (joint 2) stand at 1.133 m, about the height of the PR2's
  (1.09 m), so the bundled scenes are at a reach like the PR2's.

Tool frame (`r_tool_frame`): x along the approach (the hand's z), y the fingers' closing
direction, as the PR2's tool frame, so grasp files mean the same for both robots."""
import math

PI = math.pi
HALF_PI = PI / 2
DH = [(0.0, 0.333, 0.0), (0.0, 0.0, -HALF_PI), (0.0, 0.316, HALF_PI), (0.0825, 0.0, HALF_PI),
      (-0.0825, 0.384, -HALF_PI), (0.0, 0.0, HALF_PI), (0.088, 0.0, HALF_PI)]
FLANGE_D = 0.107
LIMITS = [(-2.8973, 2.8973), (-1.7628, 1.7628), (-2.8973, 2.8973), (-3.0718, -0.0698),
          (-2.8973, 2.8973), (-0.0175, 3.7525), (-2.8973, 2.8973)]
VELOCITY = [2.175] * 4 + [2.61] * 3
RADIUS = [0.06, 0.06, 0.06, 0.06, 0.05, 0.05, 0.045]
TORSO_TOP = 0.80
SHOULDER_Y = 0.25
TCP = 0.1034
FINGER_Z = 0.0584
FINGER_TRAVEL = 0.04

out = []
w = out.append


def fmt(v): return " ".join("%.10g" % (x + 0.0) for x in v)


def origin_of(a, d, alpha): return (a, -d * math.sin(alpha), d * math.cos(alpha)), (alpha, 0.0, 0.0)


def capsule(p, q, r, start=True):
    """A cylinder from p to q with spheres at both ends (without the one at p when `start` is
    false: the link before ends in a sphere there), as URDF collision shapes."""
    v = [q[i] - p[i] for i in range(3)]
    length = math.sqrt(sum(x * x for x in v))
    shapes = [("sphere", r, p, (0, 0, 0))] if start else []
    if length > 1e-9:
        mid = [(p[i] + q[i]) / 2 for i in range(3)]
        # rpy turning z onto v: pitch about y, then yaw about z
        yaw = math.atan2(v[1], v[0])
        pitch = math.atan2(math.hypot(v[0], v[1]), v[2])
        shapes += [("cylinder", (r, length), mid, (0.0, pitch, yaw)), ("sphere", r, q, (0, 0, 0))]
    return shapes


def link(name, shapes=()):
    w('  <link name="%s">' % name)
    for kind, dims, xyz, rpy in shapes:
        w('    <collision><origin xyz="%s" rpy="%s"/><geometry>' % (fmt(xyz), fmt(rpy)))
        if kind == "box":
            w('      <box size="%s"/>' % fmt(dims))
        if kind == "cylinder":
            w('      <cylinder radius="%.10g" length="%.10g"/>' % dims)
        if kind == "sphere":
            w('      <sphere radius="%.10g"/>' % dims)
        w('    </geometry></collision>')
    w('  </link>')


def joint(name, kind, parent, child, xyz, rpy=(0, 0, 0), axis=None, limits=None, velocity=None, mimic=None):
    w('  <joint name="%s" type="%s">' % (name, kind))
    w('    <parent link="%s"/><child link="%s"/>' % (parent, child))
    w('    <origin xyz="%s" rpy="%s"/>' % (fmt(xyz), fmt(rpy)))
    if axis:
        w('    <axis xyz="%s"/>' % fmt(axis))
    if kind in ("revolute", "prismatic"):
        w('    <limit lower="%.10g" upper="%.10g" effort="87" velocity="%.10g"/>' % (limits[0], limits[1], velocity))
    if mimic:
        w('    <mimic joint="%s" multiplier="1"/>' % mimic)
    w('  </joint>')


def urdf():
    w('<?xml version="1.0"?>')
    w('<!-- Two arms after the Franka Emika Panda on a fixed torso, written by')
    w('     robots/make_panda_dual_arm.py from public numbers (sources there). Collision shapes')
    w('     are our own primitives. -->')
    w('<robot name="panda_dual_arm">')
    link("base_link", [("box", (0.30, 0.80, TORSO_TOP), (-0.05, 0, TORSO_TOP / 2), (0, 0, 0))])
    for side, sign in (("r", -1), ("l", 1)):
        p = side + "_"
        link(p + "link0", [("cylinder", (0.07, 0.10), (0, 0, 0.05), (0, 0, 0))])
        joint(p + "mount", "fixed", "base_link", p + "link0", (0.0, sign * SHOULDER_Y, TORSO_TOP))
        parent = p + "link0"
        for i, (a, d, alpha) in enumerate(DH):
            n = i + 1
            nxt = origin_of(*DH[i + 1])[0] if i + 1 < len(DH) else (0.0, 0.0, FLANGE_D)
            # link 1 reaches down to the base; the others from their joint to the next one;
            # link 4 (the forearm) stops short of the wrist, which link 5's sphere covers
            if n == 1:
                shapes = capsule((0, 0, -0.23), (0, 0, -0.05), RADIUS[0])
            elif n == 4:
                shapes = capsule((0, 0, 0), [0.7 * v for v in nxt], RADIUS[i])
            else:
                # links 3, 4, 6 and 7 start where the link before ends in a sphere as large
                shapes = capsule((0, 0, 0), nxt, RADIUS[i], start=n not in (3, 4, 6, 7))
            link(p + "link%d" % n, shapes)
            xyz, rpy = origin_of(a, d, alpha)
            joint(p + "joint%d" % n, "revolute", parent, p + "link%d" % n, xyz, rpy, (0, 0, 1), LIMITS[i], VELOCITY[i])
            parent = p + "link%d" % n
        link(p + "hand", [("box", (0.06, 0.20, 0.058), (0, 0, 0.029), (0, 0, 0))])
        joint(p + "hand_joint", "fixed", parent, p + "hand", (0, 0, FLANGE_D), (0, 0, -PI / 4))
        link(p + "tool_frame")
        joint(p + "tool_joint", "fixed", p + "hand", p + "tool_frame", (0, 0, TCP), (0, -HALF_PI, 0))
        # fingers: each moves 0 .. 0.04 m from the middle along the hand's y; pads to z = 0.1084
        link(p + "finger_l", [("box", (0.02, 0.015, 0.05), (0, 0.0075, 0.025), (0, 0, 0))])
        joint(p + "finger_l_joint", "prismatic", p + "hand", p + "finger_l", (0, 0, FINGER_Z), axis=(0, 1, 0),
              limits=(0, FINGER_TRAVEL), velocity=0.1)
        link(p + "finger_r", [("box", (0.02, 0.015, 0.05), (0, -0.0075, 0.025), (0, 0, 0))])
        joint(p + "finger_r_joint", "prismatic", p + "hand", p + "finger_r", (0, 0, FINGER_Z), axis=(0, -1, 0),
              limits=(0, FINGER_TRAVEL), velocity=0.1, mimic=p + "finger_l_joint")
    w('</robot>')
    return "\n".join(out) + "\n"


# Named states: q1..q7 per arm, the left arm's the right one's with q1, q3, q5, q7 negated
# (a mirror image about the x-z plane for these joints' axes).
HOME = [-0.5, -0.3, 0.0, -2.2, 0.0, 1.9, 0.785]     # forearm up and forward, the hand down and out
TUCKED = [-1.6, -0.6, 0.0, -2.7, 0.0, 2.1, 0.785]   # folded beside the torso, out of the way


def mirrored(q): return [(-v if i in (0, 2, 4, 6) else v) for i, v in enumerate(q)]


def srdf():
    s = ['<?xml version="1.0"?>',
         '<!-- MoveIt semantic description of robots/panda_dual_arm.urdf (robots/make_panda_dual_arm.py). -->',
         '<robot name="panda_dual_arm">',
         '  <group name="right_arm"><chain base_link="base_link" tip_link="r_tool_frame"/></group>',
         '  <group name="left_arm"><chain base_link="base_link" tip_link="l_tool_frame"/></group>',
         '  <group name="right_gripper"><joint name="r_finger_l_joint"/></group>',
         '  <group name="left_gripper"><joint name="l_finger_l_joint"/></group>',
         '  <group name="arms"><group name="right_arm"/><group name="left_arm"/></group>',
         '  <end_effector name="right_hand" parent_link="r_hand" group="right_gripper" parent_group="right_arm"/>',
         '  <end_effector name="left_hand" parent_link="l_hand" group="left_gripper" parent_group="left_arm"/>']

    def state(name, q_right, comment):
        s.append('  <!-- %s -->' % comment)
        s.append('  <group_state name="%s" group="arms">' % name)
        for side, q in (("r", q_right), ("l", mirrored(q_right))):
            s.append('    ' + "".join('<joint name="%s_joint%d" value="%g"/>' % (side, i + 1, v) for i, v in enumerate(q)))
        s.append('  </group_state>')

    state("home", HOME, "Forearms raised, hands down and out to the sides: clear of the bundled fixtures (tests/robot).")
    state("tucked", TUCKED, "Folded beside the torso: out of the object's way.")
    for side in ("right", "left"):
        j = side[0] + "_finger_l_joint"
        s.append('  <group_state name="open" group="%s_gripper"><joint name="%s" value="%g"/></group_state>' % (side, j, FINGER_TRAVEL))
        s.append('  <group_state name="closed" group="%s_gripper"><joint name="%s" value="0"/></group_state>' % (side, j))
    s.append('  <!-- Adjacent links and links that cannot meet. -->')
    pairs = []
    for p in ("r_", "l_"):
        chain = ["base_link"] + [p + "link%d" % i for i in range(8)] + [p + "hand"]
        for i in range(len(chain) - 1):
            pairs.append((chain[i], chain[i + 1], "Adjacent"))
        for i in range(len(chain) - 2):
            pairs.append((chain[i], chain[i + 2], "Never"))
        pairs += [("base_link", p + "link2", "Never"), (p + "link0", p + "link3", "Never"),
                  (p + "link5", p + "hand", "Never"), (p + "link6", p + "finger_l", "Never"), (p + "link6", p + "finger_r", "Never"),
                  (p + "link7", p + "finger_l", "Never"), (p + "link7", p + "finger_r", "Never"),
                  (p + "hand", p + "finger_l", "Adjacent"), (p + "hand", p + "finger_r", "Adjacent"),
                  (p + "finger_l", p + "finger_r", "Never")]
    pairs += [("r_link0", "l_link0", "Never"), ("r_link1", "l_link0", "Never"), ("l_link1", "r_link0", "Never")]
    seen = set()
    for a, b, why in pairs:
        if (a, b) in seen or (b, a) in seen or a == b:
            continue
        seen.add((a, b))
        s.append('  <disable_collisions link1="%s" link2="%s" reason="%s"/>' % (a, b, why))
    s.append('</robot>')
    return "\n".join(s) + "\n"


if __name__ == "__main__":
    with open("panda_dual_arm.urdf", "w") as f:
        f.write(urdf())
    with open("panda_dual_arm.srdf", "w") as f:
        f.write(srdf())
    print("wrote panda_dual_arm.urdf, panda_dual_arm.srdf")
