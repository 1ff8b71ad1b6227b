# The ring-and-card scene of the paper (two-level manipulation planning, section III).
# Units: metres and radians. Quaternions are [w, x, y, z]. Format: docs/scene-format.md.
#
# Sizes, and why:
# - Ring R = 35 mm, r = 2.5 mm, gap 15 deg (as suggested). The gap's chord at the wire's
#   inner side is 2 * 32.5 * sin(7.5 deg) = 8.5 mm; the card is 4 mm thick, so the card
#   passes the gap with about 2.2 mm on either side: the narrow passage.
# - Card 160 x 80 x 4 mm, holes of 12 mm radius. The hole centres sit 35 mm either side of
#   the middle (not nearer the short edges): the bridge between the holes is then 46 mm and
#   the strip under each hole 28 mm, both well inside the ring's 65 mm inner diameter, so
#   the ring can hook through one hole around the bottom edge and through both holes around
#   the bridge; a 24 mm hole leaves room for the 5 mm wire crossing the card at an angle.
# - The card stands upright, 0.50 m in front of the robot's base, its face toward the robot,
#   its centre at 1.05 m (4 cm below the shoulders for a torso height of 0.3 m), carried by
#   a thin post from the table under the middle of its bottom edge (clear of the hooks).
#   That height is measured, not taste: the hooked ring hangs 25 cm above the table, so a
#   gripper can take it from below with its forearm clear of the table (at 0.90 m the best
#   grasp followed TakeOut's path for 12 states of 194, elbows and wrists on the table). At
#   0.55 m CenterHook's last states, on the card's far side, were out of the arms' reach.
format: tangle-scene
version: 1
name: ring_card

robot: pr2_dual_arm     # a bundled robot (robots/pr2_dual_arm.urdf + .srdf); `tangle plan --robot` overrides it

reference_frame: card   # the object roadmap lives in the card's frame
roadmap: roadmap.json   # grown with: tangle roadmap grow scene.yaml key_configurations.yaml -o roadmap.json
# The automatic builder samples the split ring in its threading coordinates (src/tangle/plugins/split_ring).
sampling: {plugin: split_ring_threading}
contact_tests: [split_ring_plate]

obstacles:
  - name: card
    fixture: true       # the roadmap is validated against the card; the rest is checked at query time
    shape:
      type: card
      width: 0.16         # along the card's x
      height: 0.08        # along the card's y (up in the world)
      thickness: 0.004    # along the card's z (toward the robot is -z)
      holes:
        - {center: [-0.035, 0.0], radius: 0.012}   # hole A
        - {center: [0.035, 0.0], radius: 0.012}    # hole B
    # card x -> world y, card y -> world z (up), card z -> world x (away from the robot)
    pose: {position: [0.50, 0.0, 1.050], orientation: [0.5, 0.5, 0.5, 0.5]}

  - name: post
    fixture: true       # the card's stand: it moves with the card, and the roadmap must avoid it
    shape: {type: box, size: [0.004, 0.016, 0.29]}
    pose: {position: [0.50, 0.0, 0.865]}

  - name: table
    shape: {type: box, size: [0.60, 1.00, 0.04]}
    pose: {position: [0.65, 0.0, 0.70]}   # top surface at z = 0.72

object:
  name: ring
  grasps: ring_grasps.yaml   # the paper's 24 grasps (scripts/make_ring_grasps.py)
  shape:
    type: ring            # ring frame: centre at the origin, ring in its x-y plane,
    major_radius: 0.035   # the missing arc centred on its +x axis
    minor_radius: 0.0025
    gap_angle: 0.2618     # 15 degrees

# Named object poses. Without `frame` they are in the reference frame (the card), so they
# move with the card; table poses name the table's frame.
poses:
  # Hanging through one hole around the bottom edge: the wire rests on the bottom of the
  # hole, the ring hangs in the plane through the hole's centre, square to the card, the
  # gap toward the robot. "flipped" is the same hang turned 180 deg about the vertical.
  hooked_a:         {position: [-0.0350, -0.0437, 0.0], orientation: [0.70711, 0.0, 0.70711, 0.0]}
  hooked_a_flipped: {position: [-0.0350, -0.0437, 0.0], orientation: [0.70711, 0.0, -0.70711, 0.0]}
  hooked_b:         {position: [0.0350, -0.0437, 0.0], orientation: [0.70711, 0.0, 0.70711, 0.0]}
  hooked_b_flipped: {position: [0.0350, -0.0437, 0.0], orientation: [0.70711, 0.0, -0.70711, 0.0]}
  # Through both holes around the bridge (the wire crosses the card 33 mm either side of
  # the middle), hanging from the bottoms of the holes with 0.8 mm to spare, leaning 50 deg
  # out toward the robot. Flipped: leaning out on the far side with the ring turned over, so
  # it runs through the holes the other way round. (A hang merely mirrored to the far side
  # runs the same way round, and the ring swings there in place about the line through its
  # two crossings: no flip at all.)
  center_hook:         {position: [0.0, -0.0135, -0.00893], orientation: [0.29884, -0.64086, 0.64086, 0.29884]}
  center_hook_flipped: {position: [0.0, -0.0135, 0.00893], orientation: [0.29884, 0.64086, -0.64086, 0.29884]}
  # Resting free on the table, flat, over its near edge (x = 0.35 m): the centre 1.5 cm
  # inside (stable), the wire 2 cm out, where the grasps 30 deg either side of the point nearest the robot take it without the
  # fingers touching the table. The gap points away from the robot and 45 deg outward.
  table_right: {frame: table, position: [-0.285, -0.20, 0.0228], orientation: [0.92388, 0.0, 0.0, -0.38268]}
  table_left:  {frame: table, position: [-0.285, 0.20, 0.0228], orientation: [0.92388, 0.0, 0.0, 0.38268]}
  # The ring 8 cm in front of the card and above it (the key configuration ch_front, a roadmap
  # vertex): CenterHook passes it, so that the ring leaves the card before it comes back turned
  # over, as the paper poses the task ("taken out, flipped, and reinserted").
  off_card:    {position: [-0.01278, 0.07610, -0.08162], orientation: [0.404047, 0.218861, -0.704044, -0.541450]}
