# A key on a split key ring (the paper's Fig. 1: "a key on a keychain"). The key ring is the
# fixture, hung from a rod; the key is the object, threaded on the ring through its hole.
# Units: metres and radians. Quaternions are [w, x, y, z]. Format: docs/scene-format.md.
#
# Sizes, and why:
# - Key ring R = 15 mm, wire r = 1.2 mm (a common 30 mm key ring), gap 0.30 rad: the gap's
#   chord at the wire's inner side is 2 * 13.8 mm * sin(0.15) = 4.1 mm, so the 2 mm key passes
#   it with about 1 mm on either side: the narrow passage (the paper's ring passes the 4 mm
#   card with 2.2 mm).
# - Key 50 x 20 x 2 mm (a flat key's bow and blade as one plate), its hole of 5 mm radius
#   centred 17 mm from the middle: 3 mm of material between the hole and the key's end, the
#   strip that must pass the ring's gap. The hole is far wider than the wire, so the key
#   swings and slides freely along the ring, as a key does.
# - The ring hangs in a vertical plane facing the robot, 0.50 m in front of it at 1.00 m (the
#   card's place in the ring-and-card scene, measured there to be within both arms' reach),
#   its gap to the robot's left (the ring's +x), held at its top by a thin rod from above.
format: tangle-scene
version: 1
name: keychain

robot: pr2_dual_arm

reference_frame: keyring   # the roadmap lives in the key ring's frame
roadmap: roadmap.json      # built with: tangle roadmap build scene.yaml -o roadmap.json
# The automatic builder samples the split ring in its threading coordinates (src/tangle/plugins/split_ring).
sampling: {plugin: split_ring_threading}
contact_tests: [split_ring_plate]

obstacles:
  - name: keyring
    fixture: true
    shape:
      type: ring             # ring frame: centre at the origin, ring in its x-y plane,
      major_radius: 0.015    # the missing arc centred on its +x axis
      minor_radius: 0.0012
      gap_angle: 0.30
    # ring x -> world y (the gap to the robot's left), ring y -> world z (up), ring z -> world x
    pose: {position: [0.50, 0.0, 1.00], orientation: [0.5, 0.5, 0.5, 0.5]}

  - name: rod
    fixture: true            # it holds the ring: it moves with it, and the roadmap must avoid it
    shape: {type: box, size: [0.004, 0.004, 0.30]}
    pose: {position: [0.50, 0.0, 1.1645]}   # from the wire's top (1.0147 m) up 30 cm

  - name: table
    shape: {type: box, size: [0.60, 1.00, 0.04]}
    pose: {position: [0.65, 0.0, 0.70]}   # top surface at z = 0.72

object:
  name: key
  grasps: key_grasps.yaml    # generated: tangle grasps generate scene.yaml
  shape:
    type: card               # key frame: centre of the plate, length along x, hole at -x
    width: 0.05
    height: 0.02
    thickness: 0.002
    holes:
      - {center: [-0.017, 0.0], radius: 0.005}

# Named key poses. Without `frame` they are in the key ring's frame.
poses:
  # Hanging from the ring's bottom: the wire through the hole, resting 0.3 mm inside the
  # hole's upper edge, the key's hole axis along the wire, its blade straight down.
  # "flipped" is the same hang turned half a turn about the vertical.
  hung:         {position: [0.0, -0.0355, 0.0], orientation: [0.5, -0.5, 0.5, -0.5]}
  hung_flipped: {position: [0.0, -0.0355, 0.0], orientation: [0.5, 0.5, -0.5, -0.5]}
  # Flat on the table over its near edge (x = 0.35 m): the hole end on the table, its centre
  # 2 mm inside the edge (it stays), 23 mm of the blade out over the edge toward the robot,
  # where fingers can close on it from above and below or from the sides (a hand's fingertips
  # reach 10 mm past its tool point).
  table_right: {frame: table, position: [-0.298, -0.20, 0.0213], orientation: [0.0, 0.0, 0.0, 1.0]}
  table_left:  {frame: table, position: [-0.298, 0.20, 0.0213], orientation: [0.0, 0.0, 0.0, 1.0]}
