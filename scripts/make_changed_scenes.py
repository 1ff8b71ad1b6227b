#!/usr/bin/env python3
"""Writes the changed scenes of the ring-and-card class (problems/ring_card/changed/).

Each is the bundled scene (../scene.yaml) with one change a user makes to their own set-up:
the card and its stand moved, turned or tilted as one rigid body (the stored roadmap lives in
the card's frame, so it still serves), obstacles placed near the card or where the arms pass,
the table raised or lowered. `tangle bench scenes` plans the four problems in every one of
them; `tangle bench roadmap` queries the object level in them. The list below is the suite:
edit it and run this script again (it rewrites every file it names, and only those).

It also writes problems/ring_card/robot_elsewhere/: the bundled scene with the robot standing
somewhere else (the scene's `robot_pose`), where its arms do not reach the card from: not in the
suite above (the robot stands where the scene says unless a plan may move it), but what
`tangle bench scenes --scene ... --place-robot` measures the robot placement search on.

Usage: scripts/make_changed_scenes.py [OUT_DIR]
"""
import math
import os
import sys

from rotations import quaternion

CARD_CENTRE = (0.50, 0.0, 1.05)
CARD_Q = (0.5, 0.5, 0.5, 0.5)  # card x -> world y, card y -> world z, card z -> world x
POST_CENTRE = (0.50, 0.0, 0.865)
TABLE_CENTRE = (0.65, 0.0, 0.70)
TABLE_TOP = 0.72


def qmul(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw)


def axis_angle(axis, angle):
    s = math.sin(angle / 2)
    return (math.cos(angle / 2), axis[0] * s, axis[1] * s, axis[2] * s)


def rotate(q, v):
    w, x, y, z = q
    m = [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
         [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
         [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]
    return tuple(sum(m[i][j] * v[j] for j in range(3)) for i in range(3))


def fmt(values, digits=5):
    out = []
    for v in values:
        s = f"{v:.{digits}f}".rstrip("0")
        out.append(s + "0" if s.endswith(".") else s)
    return "[" + ", ".join(out) + "]"


def card_move(shift=(0, 0, 0), turn_deg=0.0, tilt_deg=0.0):
    """Card and post as one rigid body: rotated about the card's centre (turn about the
    vertical, then tilt about the world y axis: positive leans the top away from the robot),
    then shifted."""
    q = qmul(axis_angle((0, 1, 0), math.radians(tilt_deg)), axis_angle((0, 0, 1), math.radians(turn_deg)))
    # keep the quaternion's canonical form (w >= 0), as the scene format prints it
    card_q = qmul(q, CARD_Q)
    card_q = quaternion(*[[rotate(card_q, e)[i] for i in range(3)] for e in ((1, 0, 0), (0, 1, 0), (0, 0, 1))])

    def place(p):
        rel = tuple(p[i] - CARD_CENTRE[i] for i in range(3))
        r = rotate(q, rel)
        return tuple(CARD_CENTRE[i] + r[i] + shift[i] for i in range(3))

    post_q = quaternion(*[[rotate(q, e)[i] for i in range(3)] for e in ((1, 0, 0), (0, 1, 0), (0, 0, 1))])
    return {"card": (place(CARD_CENTRE), card_q), "post": (place(POST_CENTRE), post_q)}


def stand_shortened(by):
    """The card where it is, its stand `by` metres shorter from below (a fixture's geometry
    changed: the stored roadmap is revalidated in memory where it is loaded)."""
    move = card_move()
    post_p, post_q = move["post"]
    move["post"] = ((post_p[0], post_p[1], post_p[2] + by / 2), post_q)
    move["post_size"] = (0.004, 0.016, 0.29 - by)
    return move


def box(name, size, centre, why):
    return {"name": name, "size": size, "centre": centre, "why": why}


def on_table(name, size, x, y, why, table_top=TABLE_TOP):
    return box(name, size, (x, y, table_top + size[2] / 2), why)


# name -> (what changed, card move, table shift in z, extra obstacles)
SUITE = [
    ("card_moved", "the card and its stand moved 3 cm away, 5 cm left and 2 cm up", card_move((0.03, 0.05, 0.02)), 0.0, []),
    ("card_away_10", "the card and its stand moved 10 cm away from the robot", card_move((0.10, 0, 0)), 0.0, []),
    ("card_near_10", "the card and its stand moved 10 cm toward the robot", card_move((-0.10, 0, 0)), 0.0, []),
    ("card_left_10", "the card and its stand moved 10 cm to the robot's left", card_move((0, 0.10, 0)), 0.0, []),
    ("card_right_10", "the card and its stand moved 10 cm to the robot's right", card_move((0, -0.10, 0)), 0.0, []),
    ("card_up_10", "the card and its stand raised 10 cm, on a plinth", card_move((0, 0, 0.10)), 0.0,
     [on_table("plinth", (0.06, 0.06, 0.10), 0.50, 0.0, "carries the raised stand")]),
    ("card_down_10", "the card and its stand lowered 10 cm (the stand sunk into the table)", card_move((0, 0, -0.10)), 0.0, []),
    ("card_turned", "the card and its stand turned 30 deg about the vertical through the card's centre", card_move(turn_deg=30), 0.0, []),
    ("card_turned_45", "the card and its stand turned 45 deg (counter-clockwise seen from above)", card_move(turn_deg=45), 0.0, []),
    ("card_turned_-45", "the card and its stand turned 45 deg clockwise seen from above", card_move(turn_deg=-45), 0.0, []),
    ("card_tilted_back_15", "the card and its stand tilted 15 deg, the top away from the robot", card_move(tilt_deg=15), 0.0, []),
    ("card_tilted_forward_15", "the card and its stand tilted 15 deg, the top toward the robot", card_move(tilt_deg=-15), 0.0, []),
    ("extra_obstacle", "a block in front of the card's middle, where the roadmap's route between the two holes passes", card_move(), 0.0,
     [box("block", (0.04, 0.05, 0.06), (0.44, 0.0, 0.970), "in front of the card's middle, below the bridge")]),
    ("pillar_beside", "a thin pillar beside the card's left edge, a little in front of it", card_move(), 0.0,
     [on_table("pillar", (0.02, 0.02, 0.50), 0.47, 0.11, "beside hole B's side of the card")]),
    ("pillar_front", "a thin pillar 4 cm in front of the ring hanging in hole A", card_move(), 0.0,
     [on_table("pillar", (0.015, 0.015, 0.45), 0.42, -0.035, "in front of hole A, where hands reach for the hooked ring")]),
    ("box_arm_path", "a box on the table between the robot and the card, where the arms pass", card_move(), 0.0,
     [on_table("crate", (0.08, 0.12, 0.14), 0.40, 0.0, "in front of the stand, under the hooked rings")]),
    ("shelf_above", "a shelf board 10 cm above the card's top edge, over the card and the arms' way in", card_move(), 0.0,
     [box("shelf", (0.30, 0.50, 0.02), (0.55, 0.0, 1.20), "over the card")]),
    ("table_up_5", "the table raised 5 cm (its poses move with it; the card stays)", card_move(), 0.05, []),
    ("table_down_5", "the table lowered 5 cm (its poses move with it; the card stays)", card_move(), -0.05, []),
    ("stand_short_5", "the card's stand 5 cm shorter, from below (a fixture whose shape changed)", stand_shortened(0.05), 0.0, []),
]

HEADER = """\
# Changed scene of the ring-and-card class: {what}.
# Generated by scripts/make_changed_scenes.py from ../scene.yaml (sizes and their reasons are
# there); run it again rather than editing this file. Format: docs/scene-format.md.
format: tangle-scene
version: 1
name: ring_card_{name}

robot: pr2_dual_arm
reference_frame: card   # the stored roadmap lives in the card's frame, so it moves with it
roadmap: ../roadmap.json
# The automatic builder samples the split ring in its threading coordinates (src/tangle/plugins/split_ring).
sampling: {{plugin: split_ring_threading}}
contact_tests: [split_ring_plate]

obstacles:
  - name: card
    fixture: true
    shape:
      type: card
      width: 0.16
      height: 0.08
      thickness: 0.004
      holes:
        - {{center: [-0.035, 0.0], radius: 0.012}}   # hole A
        - {{center: [0.035, 0.0], radius: 0.012}}    # hole B
    pose: {{position: {card_p}, orientation: {card_q}}}

  - name: post
    fixture: true
    shape: {{type: box, size: {post_size}}}
    pose: {{position: {post_p}, orientation: {post_q}}}

  - name: table
    shape: {{type: box, size: [0.60, 1.00, 0.04]}}
    pose: {{position: {table_p}}}   # top surface at z = {table_top}
"""

FOOTER = """
object:
  name: ring
  grasps: ../ring_grasps.yaml
  shape: {type: ring, major_radius: 0.035, minor_radius: 0.0025, gap_angle: 0.2618}

# The bundled scene's poses: in the card's frame (they move with it) or the table's.
poses:
  hooked_a:         {position: [-0.0350, -0.0437, 0.0], orientation: [0.70711, 0.0, 0.70711, 0.0]}
  hooked_a_flipped: {position: [-0.0350, -0.0437, 0.0], orientation: [0.70711, 0.0, -0.70711, 0.0]}
  hooked_b:         {position: [0.0350, -0.0437, 0.0], orientation: [0.70711, 0.0, 0.70711, 0.0]}
  hooked_b_flipped: {position: [0.0350, -0.0437, 0.0], orientation: [0.70711, 0.0, -0.70711, 0.0]}
  center_hook:         {position: [0.0, -0.0135, -0.00893], orientation: [0.29884, -0.64086, 0.64086, 0.29884]}
  center_hook_flipped: {position: [0.0, -0.0135, 0.00893], orientation: [0.29884, 0.64086, -0.64086, 0.29884]}
  table_right: {frame: table, position: [-0.285, -0.20, 0.0228], orientation: [0.92388, 0.0, 0.0, -0.38268]}
  table_left:  {frame: table, position: [-0.285, 0.20, 0.0228], orientation: [0.92388, 0.0, 0.0, 0.38268]}
  off_card:    {position: [-0.01278, 0.07610, -0.08162], orientation: [0.404047, 0.218861, -0.704044, -0.541450]}   # out in front, above the card: CenterHook's via
"""


def scene_text(name, what, move, table_dz, extras):
    card_p, card_q = move["card"]
    post_p, post_q = move["post"]
    table_p = (TABLE_CENTRE[0], TABLE_CENTRE[1], TABLE_CENTRE[2] + table_dz)
    post_size = move.get("post_size", (0.004, 0.016, 0.29))
    text = HEADER.format(what=what, name=name, card_p=fmt(card_p), card_q=fmt(card_q), post_p=fmt(post_p),
                         post_q=fmt(post_q), post_size=fmt(post_size, 3), table_p=fmt(table_p),
                         table_top=f"{TABLE_TOP + table_dz:.2f}")
    for e in extras:
        text += f"\n  - name: {e['name']}   # {e['why']}\n"
        text += f"    shape: {{type: box, size: {fmt(e['size'])}}}\n"
        text += f"    pose: {{position: {fmt(e['centre'])}}}\n"
    return text + FOOTER


# name, what, robot position (x, y), heading [deg]
ROBOT_ELSEWHERE = [
    ("robot_back_45", "the robot stands 45 cm further back, 10 cm to its left, turned 20 deg left", (-0.45, 0.10), 20.0),
    ("robot_turned_60", "the robot turned 60 deg to its right where it stands", (0.0, 0.0), -60.0),
    ("robot_aside_50", "the robot stands 50 cm to its right, turned 25 deg towards the card", (-0.10, -0.50), 25.0),
    ("robot_back_30_turned", "the robot stands 30 cm back and turned 35 deg to its left", (-0.30, 0.0), 35.0),
]


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "problems", "ring_card", "changed")
    os.makedirs(out, exist_ok=True)
    for name, what, move, table_dz, extras in SUITE:
        with open(os.path.join(out, name + ".yaml"), "w") as f:
            f.write(scene_text(name, what, move, table_dz, extras))
    print(f"wrote {len(SUITE)} scenes to {os.path.normpath(out)}")
    elsewhere = os.path.join(os.path.dirname(os.path.normpath(out)), "robot_elsewhere")
    os.makedirs(elsewhere, exist_ok=True)
    for name, what, (x, y), heading in ROBOT_ELSEWHERE:
        text = scene_text(name, what, card_move(), 0.0, [])
        text = text.replace("# Changed scene of the ring-and-card class", "# The ring-and-card scene with the robot elsewhere")
        q = axis_angle((0, 0, 1), math.radians(heading))
        text = text.replace("robot: pr2_dual_arm\n", f"robot: pr2_dual_arm\nrobot_pose: {{position: {fmt((x, y, 0.0))}, orientation: {fmt(q)}}}   # heading {heading:+.0f} deg\n")
        with open(os.path.join(elsewhere, name + ".yaml"), "w") as f:
            f.write(text)
    print(f"wrote {len(ROBOT_ELSEWHERE)} scenes to {elsewhere}")


if __name__ == "__main__":
    main()
